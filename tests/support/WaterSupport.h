#pragma once
// The water's oracles, shared by the water's tests and the coupling's: a direct O(N^2) evaluation
// of the SPH equations (sph/Fluid.h) to check the pair loops against, random blocks of water, and
// the water stepped against its walls with the impulse the walls took summed (the oracle of every
// momentum test: the water's momentum change plus the walls' impulse is zero to round-off).

#include "sph/Fluid.h"
#include "sph/Kernel.h"

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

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

namespace jetpick::sph::oracle {

/// A jittered lattice of n^3 particles of spacing dx with random velocities and densities.
inline ParticleSet randomBlock(int n, double dx, double jitter, double speed, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    ParticleSet p;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                p.append((i + jitter * u(rng)) * dx, (j + jitter * u(rng)) * dx, (k + jitter * u(rng)) * dx,
                         speed * u(rng), speed * u(rng), speed * u(rng), 1000.0 * (1.0 + 0.002 * u(rng)),
                         100.0 * (1.0 + u(rng)));
    return p;
}

struct DirectRates {
    std::vector<double> ax, ay, az, drho, de;
    /// Per particle, the sums of its pair terms' magnitudes: |coef| r for each acceleration
    /// component, and the absolute terms of the density and energy rates. The water's own pairs
    /// are evaluated in single precision (sph/PairLanes.h), so their round-off is a few float
    /// epsilons of these sums, not of the rates, which cancel.
    std::vector<double> aMag, drhoMag, deMag;
};

/// What a float evaluation of F(r) can be off by, over a float epsilon: |F| plus its slope in
/// log q (q = r/h rounds to a float; near the support's edge F ~ (1 - q/2)^3 has a relative slope
/// that grows without bound, and there the error is the slope's, not F's).
inline double gradientMagnitude(const Kernel& w, double r2) {
    constexpr double d = 1e-6; // a relative step in r^2, 2d in q
    return std::abs(w.gradientFactor(r2)) +
           std::abs(w.gradientFactor(r2 * (1.0 + d)) - w.gradientFactor(r2 * (1.0 - d))) / d;
}

/// The equations of Fluid.h evaluated over all pairs, in plain scalar code.
inline DirectRates directRates(const ParticleSet& p, const FluidParams& fp) {
    const Kernel w(fp.kernel, fp.smoothingRatio * fp.spacing);
    const double m = fp.eos.rho0 * std::pow(fp.spacing, 3), h = w.h;
    const size_t n = p.size();
    std::vector<double> pr(n), c(n);
    for (size_t i = 0; i < n; ++i) {
        const double e = fp.eos.rho0 * p.energy[i];
        pr[i] = fp.eos.pressure(p.rho[i], e) / (p.rho[i] * p.rho[i]);
        c[i] = fp.eos.soundSpeed(p.rho[i], e);
    }
    DirectRates r;
    for (std::vector<double>* v : {&r.ax, &r.ay, &r.az, &r.drho, &r.de, &r.aMag, &r.drhoMag, &r.deMag})
        v->assign(n, 0.0);
    for (size_t i = 0; i < n; ++i)
        for (size_t j = 0; j < n; ++j) {
            const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
            const double r2 = dx * dx + dy * dy + dz * dz;
            if (r2 >= 4.0 * h * h) continue;
            const double f = w.gradientFactor(r2);
            const double vdotx =
                (p.vx[i] - p.vx[j]) * dx + (p.vy[i] - p.vy[j]) * dy + (p.vz[i] - p.vz[j]) * dz;
            double pi = 0;
            if (vdotx < 0) {
                const double mu = h * vdotx / (r2 + 0.01 * h * h);
                pi = (-fp.alpha * 0.5 * (c[i] + c[j]) * mu + fp.beta * mu * mu) * 0.5 *
                     (1.0 / p.rho[i] + 1.0 / p.rho[j]);
            }
            const double coef = m * (pr[i] + pr[j] + pi) * f;
            r.ax[i] -= coef * dx;
            r.ay[i] -= coef * dy;
            r.az[i] -= coef * dz;
            const double diffusion =
                2.0 * fp.delta * h * fp.eos.c * (m / p.rho[j]) * (p.rho[j] - p.rho[i]) * (-f);
            r.drho[i] += m * vdotx * f + diffusion;
            r.de[i] += 0.5 * coef * vdotx;
            // The terms with |F| and its slope for F (gradientMagnitude).
            const double g = gradientMagnitude(w, r2), pij = std::abs(m * (pr[i] + pr[j] + pi));
            r.aMag[i] += pij * g * std::sqrt(r2);
            r.drhoMag[i] += (std::abs(m * vdotx) + std::abs(diffusion / f)) * g;
            r.deMag[i] += 0.5 * pij * std::abs(vdotx) * g;
        }
    return r;
}

/// Index of each particle of `sorted` in `original`, matched by position.
inline std::vector<size_t> matchByPosition(const ParticleSet& sorted, const ParticleSet& original) {
    std::vector<size_t> idx(original.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
        return std::tie(original.x[a], original.y[a], original.z[a]) <
               std::tie(original.x[b], original.y[b], original.z[b]);
    });
    std::vector<size_t> out(sorted.size());
    for (size_t k = 0; k < sorted.size(); ++k) {
        const auto it = std::lower_bound(idx.begin(), idx.end(), k, [&](size_t a, size_t key) {
            return std::tie(original.x[a], original.y[a], original.z[a]) <
                   std::tie(sorted.x[key], sorted.y[key], sorted.z[key]);
        });
        out[k] = *it;
    }
    return out;
}

/// Checks the fluid's rates (its particles sorted by cell) against a direct answer for `start`
/// (in the original order): each rate of each particle to kFloatTerms float epsilons of the sum of
/// its terms' magnitudes, F counted with its slope (gradientMagnitude). The float pairs' inputs
/// are rounded too (positions to a float of their distance from the water's first particle, some
/// ten spacings here); with the twenty-odd operations of a term the worst seen is 1.4 epsilons (10
/// for a wall's Shepard pressure, below); a wrong term or a lost factor misses by the term itself.
inline void checkRatesAgainst(WcsphFluid& fluid, const ParticleSet& start, const DirectRates& direct) {
    constexpr double kFloatTerms = 32.0;
    const double eps = std::numeric_limits<float>::epsilon();
    const std::vector<size_t> from = matchByPosition(fluid.particles(), start);
    double worstA = 0, worstRho = 0, worstE = 0, scaleA = 0;
    for (size_t k = 0; k < from.size(); ++k) {
        const size_t i = from[k];
        const double errA = std::max({std::abs(fluid.accelerationX()[k] - direct.ax[i]),
                                      std::abs(fluid.accelerationY()[k] - direct.ay[i]),
                                      std::abs(fluid.accelerationZ()[k] - direct.az[i])});
        worstA = std::max(worstA, errA / (eps * direct.aMag[i]));
        worstRho =
            std::max(worstRho, std::abs(fluid.densityRate()[k] - direct.drho[i]) / (eps * direct.drhoMag[i]));
        worstE = std::max(worstE, std::abs(fluid.energyRate()[k] - direct.de[i]) / (eps * direct.deMag[i]));
        scaleA = std::max({scaleA, std::abs(direct.ax[i]), std::abs(direct.ay[i]), std::abs(direct.az[i])});
    }
    CHECK(scaleA > 0);
    CHECK(worstA < kFloatTerms);
    CHECK(worstRho < kFloatTerms);
    CHECK(worstE < kFloatTerms);
    UNSCOPED_INFO("rates' worst errors in float epsilons of the terms: a " << worstA << ", rho " << worstRho
                                                                           << ", e " << worstE);
}

} // namespace jetpick::sph::oracle
