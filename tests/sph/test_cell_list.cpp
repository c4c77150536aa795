// The cell list against brute force, and what it refuses.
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

TEST_CASE("cell list neighbour ranges hold exactly the brute-force neighbours", "[sph][cells]") {
    ParticleSet p = randomBlock(9, 0.1e-3, 0.45, 0.0, 7);
    // Scatter some particles far out so that the box has empty cells and long gaps.
    for (size_t i = 0; i < p.size(); i += 17) p.x[i] += 3e-3;
    const double support = 0.24e-3;
    CellList cells;
    cells.build(p.x.data(), p.y.data(), p.z.data(), p.size(), support);
    std::vector<double> scratch;
    ParticleSet sorted = p;
    sorted.permute(cells.order(), scratch);
    // Each particle's cell, from the ranges.
    std::vector<size_t> cellOfSorted(p.size());
    for (size_t c = 0; c < cells.cells(); ++c)
        for (uint32_t i = cells.cellStart(c); i < cells.cellStart(c + 1); ++i) cellOfSorted[i] = c;
    size_t checked = 0;
    for (size_t i = 0; i < sorted.size(); ++i) {
        CHECK(cellOfSorted[i] == cells.cellOf(sorted.x[i], sorted.y[i], sorted.z[i]));
        std::set<size_t> fromRanges, brute;
        for (const auto& r : cells.neighbourRanges(cellOfSorted[i]))
            for (uint32_t j = r[0]; j < r[1]; ++j) {
                const double dx = sorted.x[i] - sorted.x[j], dy = sorted.y[i] - sorted.y[j],
                             dz = sorted.z[i] - sorted.z[j];
                if (dx * dx + dy * dy + dz * dz < support * support) fromRanges.insert(j);
            }
        for (size_t j = 0; j < sorted.size(); ++j) {
            const double dx = sorted.x[i] - sorted.x[j], dy = sorted.y[i] - sorted.y[j],
                         dz = sorted.z[i] - sorted.z[j];
            if (dx * dx + dy * dy + dz * dz < support * support) brute.insert(j);
        }
        if (fromRanges != brute) FAIL("particle " << i << ": neighbour sets differ");
        checked += brute.size();
    }
    CHECK(checked > 20 * p.size());
    // The permutation is a permutation.
    std::vector<uint32_t> o = cells.order();
    std::sort(o.begin(), o.end());
    for (size_t i = 0; i < o.size(); ++i) REQUIRE(o[i] == i);
}

TEST_CASE("a particle position that is not finite is reported, not sorted", "[sph][cells]") {
    ParticleSet p = randomBlock(4, 0.1e-3, 0.1, 0.0, 3);
    p.y[17] = std::nan("");
    CellList cells;
    CHECK_THROWS_AS(cells.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.24e-3), std::runtime_error);
}
