#pragma once
// A steady water jet on a rigid flat plate (`verify jet-plate`, docs/theory.md §8).
//
// The nozzle sits `standoff` above the plate (the plane z = 0, filled below with three layers of
// wall particles) and fires straight down. Once the jet has hit, the force on the plate and the
// pressure on its axis settle to rho0 A v^2 and about 1/2 rho0 v^2 (REFERENCE.md); the water that
// has spread past the plate's edge is removed. Physics only: returns numbers.

#include "scene/SceneDesc.h"

#include <array>
#include <vector>

namespace jetpick {

struct JetPlateResult {
    double speed = 0; ///< jet speed, m/s
    double force = 0; ///< mean force on the plate over the averaging window, N
    double stagnationPressure =
        0; ///< mean water pressure within R/4 of the axis and dx of the plate over the window, Pa
    double hammerPressure = 0;             ///< largest axis pressure in the first R/v after impact, Pa
    double averageFrom = 0, averageTo = 0; ///< s
    size_t steps = 0, particlesMax = 0;
    double particleSteps = 0;
};

/// Runs the jet of `scene` (its water and jet radius, speed coefficient and standoff) at pump
/// pressure `pressure` (Pa) onto a plate of radius `plateRadius` (m).
JetPlateResult runJetPlate(const SceneDesc& scene, double pressure, double plateRadius);

/// Water hammer: a wide slab of water (radius `slabRadius`, `length` tall) at the jet's speed for
/// `pressure` hits the rigid plate. Near the axis the flow stays one-dimensional until the release
/// wave from the slab's edge arrives; there the shock stands behind the plate at p = rho0 Us v.
struct WaterHammerResult {
    double speed = 0;           ///< impact speed v, m/s
    double plateauPressure = 0; ///< mean water pressure behind the shock near the axis, Pa
    double shockSpeed = 0;      ///< measured Us: the front's speed up the column plus v, m/s
    double expectedShockSpeed = 0, expectedPressure = 0; ///< from the EOS, m/s and Pa
    double windowFrom = 0, windowTo = 0;                 ///< s after impact
    size_t particles = 0, steps = 0;
};
WaterHammerResult runWaterHammer(const SceneDesc& scene, double pressure, double slabRadius, double length);

/// A water column (the jet's radius and speed at `pressure`, `length` long) fired straight down
/// onto a free rock block of the scene's rock: the momentum the water loses against what the rock
/// gains, through the coupling of coupling/RockWall.h with water substeps in each rock step (and,
/// with scene.jet.pore_pressure, the pore pressure of coupling/PorePressure.h).
struct JetBlockResult {
    std::array<double, 3> waterChange{}, rockChange{}; ///< momentum changes over the run, kg m/s
    std::array<double, 3> impulseToRock{};             ///< the loads the rock was given times dt, N s
    double impulseScale = 0;                           ///< sum of |impulse| on the rock, N s
    size_t rockSteps = 0, waterSteps = 0, wallParticles = 0, erodedCells = 0;
    size_t poreCellsMax = 0; ///< with scene.jet.pore_pressure: the most cells at pore pressure at once
};
/// The run lasts length / v + `settle` R / v.
JetBlockResult runJetOnBlock(const SceneDesc& scene, double pressure, double length, double settle = 20.0);

} // namespace jetpick
