// The nozzle: the mass flow it emits and the buffer it holds.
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

TEST_CASE("the nozzle emits rho0 pi R^2 v and holds its buffer", "[sph][nozzle]") {
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
    fp.spacing = 0.2e-3;
    WcsphFluid fluid(fp);
    NozzleDesc nd;
    nd.exit = {0.0, 0.0, 0.0};
    nd.axis = {0.0, 0.6, -0.8};
    nd.radius = 1e-3;
    nd.speed = 282.5;
    Nozzle nozzle(nd, fp.spacing);
    CHECK(nozzle.massFlow(1000.0) == Approx(1000.0 * M_PI * 1e-6 * 282.5).epsilon(1e-12));
    nozzle.prime(fluid);
    const size_t primed = fluid.particles().size();
    CHECK(primed == size_t(nd.bufferLayers) * nozzle.particlesPerLayer());
    double t = 0;
    const std::array<double, 3> frame{10.0, 0.0, 0.0}; // the pick's speed
    while (t < 20e-6) {
        fluid.computeRates();
        nozzle.constrain(fluid);
        const double dt = fluid.stableTimeStep();
        fluid.advance(dt);
        nozzle.emit(fluid, dt, frame);
        t += dt;
    }
    // Mass out of the exit = mass flow x time, to within one layer.
    const double emitted = double(fluid.particles().size() - primed) * fluid.mass();
    CHECK(std::abs(emitted - nozzle.massFlow(1000.0) * t) <=
          double(nozzle.particlesPerLayer()) * fluid.mass());
    // The nozzle moved with its frame, and the water outside it flies at the jet's velocity.
    CHECK(nozzle.desc().exit[0] == Approx(10.0 * t));
    const auto& p = fluid.particles();
    size_t free = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        if (nozzle.inBuffer(p.x[i], p.y[i], p.z[i])) continue;
        ++free;
        CHECK(p.vx[i] == Approx(10.0).margin(1.0));
        CHECK(p.vy[i] == Approx(0.6 * 282.5).margin(1.0));
        CHECK(p.vz[i] == Approx(-0.8 * 282.5).margin(1.0));
    }
    CHECK(free > 10 * nozzle.particlesPerLayer());
}
