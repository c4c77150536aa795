#pragma once
// Shared by the water's tests and the coupling's: the water stepped against its walls, with the
// impulse the walls took summed, the oracle of every momentum test (the water's momentum change
// plus the walls' impulse is zero to round-off).

#include "sph/Fluid.h"

#include <array>
#include <cmath>

namespace jetpick::test {

struct WallImpulse {
    std::array<double, 3> impulse{0, 0, 0}; ///< sum over steps and wall particles of force dt, N s
    double scale = 0; ///< the same sum of |Fz| dt: the size round-off is measured against
};

/// Adds the walls' impulse over a step of dt that `fluid` has just taken.
inline void addWallImpulse(WallImpulse& w, const sph::WcsphFluid& fluid, double dt) {
    for (size_t k = 0; k < fluid.wall().size(); ++k) {
        w.impulse[0] += fluid.wallForceX()[k] * dt;
        w.impulse[1] += fluid.wallForceY()[k] * dt;
        w.impulse[2] += fluid.wallForceZ()[k] * dt;
        w.scale += std::abs(fluid.wallForceZ()[k]) * dt;
    }
}

/// Steps `fluid` at its stable step until `duration` (s) of its time has passed, calling `watch` on
/// its particles after every step, and sums the walls' impulse.
template <class Watch>
WallImpulse stepAgainstWalls(sph::WcsphFluid& fluid, double duration, Watch watch) {
    WallImpulse w;
    for (double t = 0; t < duration;) {
        fluid.computeRates();
        const double dt = fluid.stableTimeStep();
        fluid.advance(dt);
        addWallImpulse(w, fluid, dt);
        watch(fluid.particles());
        t += dt;
    }
    return w;
}

} // namespace jetpick::test
