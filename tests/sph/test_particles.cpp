// The particle set: removal rules erase what they flag and keep the others' order.
#include "sph/CellList.h"
#include "sph/Eos.h"
#include "sph/Fluid.h"
#include "sph/Kernel.h"
#include "sph/Nozzle.h"
#include "support/WaterSupport.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <omp.h>
#include <random>
#include <set>
#include <vector>

using namespace jetpick;
using namespace jetpick::sph;
using namespace jetpick::sph::oracle;

TEST_CASE("a removal rule erases exactly the flagged particles and keeps the others' order", "[sph]") {
    ParticleSet p = randomBlock(5, 1e-3, 0.2, 1.0, 7);
    const ParticleSet before = p;
    std::vector<uint8_t> flags{9, 9, 9}; // reused storage, resized and overwritten
    const auto odd = [&](size_t i) { return before.x[i] > before.x[0] && i % 3 == 1; };
    size_t expected = 0;
    for (size_t i = 0; i < before.size(); ++i) expected += odd(i);
    REQUIRE(expected > 10);
    CHECK(p.eraseWhere(odd, flags) == expected);
    REQUIRE(p.size() == before.size() - expected);
    size_t k = 0;
    for (size_t i = 0; i < before.size(); ++i) {
        if (odd(i)) continue;
        CHECK(p.x[k] == before.x[i]);
        CHECK(p.energy[k] == before.energy[i]);
        ++k;
    }
    // Nothing flagged: nothing moves.
    const ParticleSet kept = p;
    CHECK(p.eraseWhere([](size_t) { return false; }, flags) == 0);
    CHECK(p.x == kept.x);
}
