// The water's checks: the equation of state, a jet on a plate, the water hammer, the momentum a jet
// gives a free block.
#include "convert/FromScene.h"
#include "sim/JetPlate.h"
#include "sim/VerificationChecks.h"
#include "sph/Eos.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace jetpick::verify {
/// The water's Grueneisen EOS: (1) the implementation against the LS-DYNA formula written out
/// directly in long double, over both branches; (2) the compressed branch on its own Hugoniot,
/// where it must give p = rho0 Us up; (3) the water hammer pressure of REFERENCE.md at 60 MPa.
std::vector<CheckResult> verifyGruneisen(const SceneDesc& scene) {
    const sph::WaterEos eos = waterEosFromScene([&] {
        WaterDesc w = scene.water;
        w.eos = "gruneisen";
        return w;
    }());
    // (1) The formula as docs/theory.md §4 prints it.
    const auto formula = [&](long double mu, long double e) {
        const long double r0 = eos.rho0, c = eos.c, g = eos.gamma0, a = eos.a;
        if (mu <= 0) return r0 * c * c * mu + (g + a * mu) * e;
        const long double d = 1 - (eos.s1 - 1) * mu - eos.s2 * mu * mu / (mu + 1) -
                              eos.s3 * mu * mu * mu / ((mu + 1) * (mu + 1));
        return r0 * c * c * mu * (1 + (1 - g / 2) * mu - a / 2 * mu * mu) / (d * d) + (g + a * mu) * e;
    };
    std::mt19937 rng(1u);
    std::uniform_real_distribution<double> muDist(-0.05, 0.3), eDist(0.0, 1e8);
    double worstFormula = 0;
    for (int n = 0; n < 2000; ++n) {
        const double mu = muDist(rng), e = eDist(rng);
        const long double ref = formula(mu, e);
        const double p = eos.pressureUnclamped(eos.rho0 * (1.0 + mu), e);
        worstFormula = std::max(worstFormula, double(std::abs((p - ref) / ref)));
    }
    // (2) The Hugoniot: rho/rho0 = Us/(Us - up), E = p mu / (2 (1 + mu)).
    double worstHugoniot = 0;
    for (int n = 1; n <= 60; ++n) {
        const double up = 10.0 * n, us = eos.shockSpeed(up);
        const double mu = up / (us - up), pH = eos.rho0 * us * up;
        const double p = eos.pressureUnclamped(eos.rho0 * (1.0 + mu), 0.5 * pH * mu / (1.0 + mu));
        worstHugoniot = std::max(worstHugoniot, std::abs(p - pH) / pH);
    }
    const double v60 = scene.jet.velocityCoefficient * std::sqrt(60.0);
    const double hammer = eos.rho0 * eos.shockSpeed(v60) * v60 * 1e-6;
    char d1[160], d2[160], d3[160];
    std::snprintf(d1, sizeof d1,
                  "largest relative difference from the formula over 2000 states, mu in [-0.05, 0.3]");
    std::snprintf(d2, sizeof d2,
                  "largest relative error of p(mu_H, E_H) against rho0 Us up, up = 10..600 m/s");
    std::snprintf(d3, sizeof d3, "rho0 Us v at v = %.1f m/s (60 MPa), Us = %.1f m/s", v60,
                  eos.shockSpeed(v60));
    return {check("gruneisen.formula", worstFormula, 0.0, 1e-12, "-", d1),
            check("gruneisen.hugoniot", worstHugoniot, 0.0, 1e-12, "-", d2),
            check("gruneisen.water_hammer_60MPa", hammer, 798.0, 8.0, "MPa", d3),
            check("gruneisen.sound_speed", eos.soundSpeed(eos.rho0, 0.0), eos.c, 1e-9 * eos.c, "m/s",
                  "sound speed at rest equals C")};
}

/// A steady jet on a rigid plate at 25, 40 and 60 MPa: the force is rho0 A v^2 +- 5 % and the
/// pressure on the axis 1/2 rho0 v^2 +- 10 % (REFERENCE.md).
std::vector<CheckResult> verifyJetPlate(const SceneDesc& scene) {
    std::vector<CheckResult> out;
    // Ten particles across the jet's radius: at five (the default 0.2 mm) the axis pressure is 12 %
    // low and the check could not tell a model error from resolution (docs/decisions/pick-evans-cells.md).
    SceneDesc fine = scene;
    fine.water.particleSpacing = std::min(scene.water.particleSpacing, 0.1 * scene.jet.radius);
    for (double mpa : {25.0, 40.0, 60.0}) {
        const JetPlateResult r = runJetPlate(fine, mpa * 1e6, 5.0 * scene.jet.radius);
        const double rho0 = scene.water.density, area = M_PI * scene.jet.radius * scene.jet.radius;
        const double force = rho0 * area * r.speed * r.speed, stagnation = 0.5 * rho0 * r.speed * r.speed;
        char d1[200], d2[200];
        std::snprintf(d1, sizeof d1,
                      "v = %.1f m/s, dx = %.2f mm, mean over %.0f..%.0f us; %zu steps, up to %zu particles",
                      r.speed, fine.water.particleSpacing * 1e3, r.averageFrom * 1e6, r.averageTo * 1e6,
                      r.steps, r.particlesMax);
        std::snprintf(d2, sizeof d2,
                      "water pressure within R/4 of the axis and dx of the plate; water hammer peak %.0f MPa",
                      r.hammerPressure * 1e-6);
        const std::string name = "jet-plate." + std::to_string(int(mpa)) + "MPa";
        out.push_back(check(name + ".force", r.force, force, 0.05 * force, "N", d1));
        out.push_back(check(name + ".stagnation", r.stagnationPressure * 1e-6, stagnation * 1e-6,
                            0.1 * stagnation * 1e-6, "MPa", d2));
    }
    return out;
}

/// A water column onto a free rock block: the momentum the water loses is what the rock gains.
std::vector<CheckResult> verifyMomentum(const SceneDesc& scene) {
    const JetBlockResult r = runJetOnBlock(scene, 40e6, 3e-3);
    // (1) The coupling: what the water lost is the impulse handed to the rock (round-off).
    // (2) The rock: its momentum change is that impulse, to the rock solver's own conservation,
    //     which the float storage of the hourglass forces limits to about 1e-9 of the impulse.
    double coupling = 0, rock = 0;
    for (size_t a = 0; a < 3; ++a) {
        coupling = std::max(coupling, std::abs(r.waterChange[a] + r.impulseToRock[a]));
        rock = std::max(rock, std::abs(r.rockChange[a] - r.impulseToRock[a]));
    }
    char d1[240], d2[160];
    std::snprintf(
        d1, sizeof d1,
        "|water momentum change + impulse to the rock| over the impulse; water dz %.6g kg m/s; %zu rock "
        "steps, %zu water steps, %zu wall particles, %zu cells eroded",
        r.waterChange[2], r.rockSteps, r.waterSteps, r.wallParticles, r.erodedCells);
    std::snprintf(d2, sizeof d2, "|rock momentum change - impulse| over the impulse; rock dz %.6g kg m/s",
                  r.rockChange[2]);
    return {check("momentum.coupling", coupling / r.impulseScale, 0.0, 1e-12, "-", d1),
            check("momentum.rock", rock / r.impulseScale, 0.0, 1e-8, "-", d2)};
}

/// Water hammer: a wide slab at the jet's speed on a rigid plate; behind the shock p = rho0 Us v
/// with Us from the EOS (REFERENCE.md: 618 MPa at 40 MPa, 798 MPa at 60 MPa).
std::vector<CheckResult> verifyWaterHammer(const SceneDesc& scene) {
    std::vector<CheckResult> out;
    for (double mpa : {40.0, 60.0}) {
        const WaterHammerResult r = runWaterHammer(scene, mpa * 1e6, 4e-3, 3e-3);
        char d1[200], d2[160];
        std::snprintf(
            d1, sizeof d1,
            "mean pressure behind the shock within 0.8 mm of the axis, %.2f..%.2f us after impact; v = "
            "%.1f m/s, dx = %.2f mm, %zu particles",
            r.windowFrom * 1e6, r.windowTo * 1e6, r.speed, scene.water.particleSpacing * 1e3, r.particles);
        std::snprintf(d2, sizeof d2, "shock front speed up the column plus v, least squares over the window");
        const std::string name = "water-hammer." + std::to_string(int(mpa)) + "MPa";
        out.push_back(check(name + ".pressure", r.plateauPressure * 1e-6, r.expectedPressure * 1e-6,
                            0.05 * r.expectedPressure * 1e-6, "MPa", d1));
        out.push_back(check(name + ".shock_speed", r.shockSpeed, r.expectedShockSpeed,
                            0.02 * r.expectedShockSpeed, "m/s", d2));
    }
    return out;
}

} // namespace jetpick::verify
