// The water's equations of state against their Hugoniot and their isentropes.
#include "convert/FromScene.h"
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

TEST_CASE("Grueneisen EOS: the compressed branch reproduces its Hugoniot, branches meet at rest",
          "[sph][eos]") {
    const WaterEos eos = waterEosFromScene(WaterDesc{}); // the study's constants
    for (double up : {1.0, 50.0, 223.4, 282.5, 346.0, 600.0}) {
        const double us = eos.shockSpeed(up);
        // The shock speed solves its fit.
        CHECK(us == Approx(eos.c + eos.s1 * up + eos.s2 * up * up / us).epsilon(1e-13));
        // Mass and energy across the shock: rho/rho0 = Us/(Us - up), E = p mu / (2 (1 + mu)).
        const double mu = up / (us - up), pH = eos.rho0 * us * up;
        const double energy = 0.5 * pH * mu / (1.0 + mu);
        CHECK(eos.pressure(eos.rho0 * (1.0 + mu), energy) == Approx(pH).epsilon(1e-12));
    }
    // The water hammer pressures of REFERENCE.md (rho0 Us v).
    CHECK(eos.rho0 * eos.shockSpeed(282.5) * 282.5 * 1e-6 == Approx(618.0).epsilon(2e-3));
    CHECK(eos.rho0 * eos.shockSpeed(346.0) * 346.0 * 1e-6 == Approx(798.0).epsilon(2e-3));
    // Tension branch by hand, the floor, continuity and the sound speed at rest.
    const double k = eos.rho0 * eos.c * eos.c;
    CHECK(eos.pressureUnclamped(999.9, 50.0) == Approx(-1e-4 * k + 0.35 * 50.0).epsilon(1e-12));
    CHECK(eos.pressure(990.0, 0.0) == eos.cavitation);
    // Both branches start with the slope rho0 C^2: p is continuous and smooth through mu = 0.
    const double pPlus = eos.pressure(1000.0 * (1 + 1e-7), 0.0),
                 pMinus = eos.pressure(1000.0 * (1 - 1e-7), 0.0);
    CHECK(pPlus - pMinus == Approx(2e-7 * k).epsilon(1e-5));
    CHECK(eos.soundSpeed(1000.0, 0.0) == Approx(eos.c).epsilon(1e-12));
}

TEST_CASE("EOS sound speed is the slope of the isentrope", "[sph][eos]") {
    WaterEos tait = waterEosFromScene(WaterDesc{});
    tait.kind = WaterEos::Kind::Tait;
    for (const WaterEos& eos : {waterEosFromScene(WaterDesc{}), tait})
        for (double ratio : {1.001, 1.05, 1.2}) {
            // Along an isentrope de = p/rho^2 drho (E = rho0 e): integrate E over a small step both ways.
            const double rho = eos.rho0 * ratio, drho = 1e-4 * rho, e0 = 2e3;
            const double p0 = eos.pressure(rho, eos.rho0 * e0);
            const double eUp = e0 + p0 / (rho * rho) * drho, eDown = e0 - p0 / (rho * rho) * drho;
            const double slope =
                (eos.pressure(rho + drho, eos.rho0 * eUp) - eos.pressure(rho - drho, eos.rho0 * eDown)) /
                (2.0 * drho);
            const double c = eos.soundSpeed(rho, eos.rho0 * e0);
            CHECK(c * c == Approx(slope).epsilon(1e-5));
        }
    // Tait's shock speed: p(mu) mu = rho0 up^2 (1 + mu) behind a shock that moves at Us.
    const double up = 282.5, us = tait.shockSpeed(up), mu = up / (us - up);
    CHECK(tait.pressure(tait.rho0 * (1 + mu), 0.0) == Approx(tait.rho0 * us * up).epsilon(1e-9));
}
