// The water's SPH: kernel properties, the EOS against its Hugoniot, the cell list against brute
// force, and the rates against a direct O(N^2) evaluation of the same equations.
#include "WaterSupport.h"
#include "sph/CellList.h"
#include "sph/Eos.h"
#include "sph/Fluid.h"
#include "sph/Kernel.h"
#include "sph/Nozzle.h"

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

namespace {

/// A jittered lattice of n^3 particles of spacing dx with random velocities and densities.
ParticleSet randomBlock(int n, double dx, double jitter, double speed, unsigned seed) {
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

} // namespace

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

TEST_CASE("kernels integrate to one, have compact support and the gradient of their value", "[sph][kernel]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        const double h = 0.12e-3;
        const Kernel w(kind, h);
        // Radial integral 4 pi int W r^2 dr by Simpson's rule over [0, 2h] in 2000 intervals; the
        // cubic spline's kink at q = 1 falls on a node.
        const int m = 2000;
        double integral = 0;
        for (int s = 0; s <= m; ++s) {
            const double r = 2.0 * h * s / m, weight = (s == 0 || s == m) ? 1.0 : (s % 2 ? 4.0 : 2.0);
            integral += weight * w.value(r * r) * r * r;
        }
        integral *= 4.0 * M_PI * (2.0 * h / m) / 3.0;
        CHECK(integral == Approx(1.0).epsilon(1e-9));
        // Compact support and sign.
        CHECK(w.value(4.0 * h * h) == Approx(0.0).margin(1e-12 * w.value(0.0)));
        CHECK(w.value(4.5 * h * h) == 0.0);
        CHECK(w.gradientFactor(4.5 * h * h) == 0.0);
        CHECK(w.value(3.9 * h * h) > 0.0);
        CHECK(w.gradientFactor(3.9 * h * h) < 0.0);
        // F r = dW/dr, by central differences at points on both sides of the cubic's kink.
        for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
            const double r = q * h, e = 1e-6 * h;
            const double dwdr = (w.value((r + e) * (r + e)) - w.value((r - e) * (r - e))) / (2.0 * e);
            CHECK(w.gradientFactor(r * r) * r == Approx(dwdr).epsilon(1e-6));
        }
        // The lanes give the scalar values, at points from 0 to past the support (2.1 h).
        lanes::VecD r2;
        for (int l = 0; l < lanes::kWidth; ++l) {
            const double r = 2.1 * h * l / (lanes::kWidth - 1);
            r2[l] = r * r;
        }
        const lanes::VecD wv = w.value(r2), fv = w.gradientFactor(r2);
        for (int l = 0; l < lanes::kWidth; ++l) {
            CHECK(wv[l] == w.value(r2[l]));
            CHECK(fv[l] == w.gradientFactor(r2[l]));
        }
    }
}

TEST_CASE("kernel sums on a lattice: the value sums to one and the gradient to zero", "[sph][kernel]") {
    const double dx = 0.1e-3;
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        const Kernel w(kind, 1.2 * dx);
        double sum = 0, gx = 0, gy = 0, gz = 0, scale = 0;
        const double c[3] = {0.3 * dx, -0.2 * dx, 0.1 * dx}; // an off-lattice point
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j)
                for (int k = -4; k <= 4; ++k) {
                    const double x = i * dx - c[0], y = j * dx - c[1], z = k * dx - c[2],
                                 r2 = x * x + y * y + z * z;
                    sum += w.value(r2) * dx * dx * dx;
                    const double f = w.gradientFactor(r2);
                    gx += x * f;
                    gy += y * f;
                    gz += z * f;
                    scale += std::abs(x * f);
                }
        CHECK(sum == Approx(1.0).epsilon(1e-2));
        // At a lattice site the gradient sums cancel pairwise; off the lattice they are small.
        double sx = 0, sAbs = 0;
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j)
                for (int k = -4; k <= 4; ++k) {
                    const double x = i * dx, y = j * dx, z = k * dx,
                                 f = w.gradientFactor(x * x + y * y + z * z);
                    sx += x * f;
                    sAbs += std::abs(x * f);
                }
        CHECK(std::abs(sx) < 1e-14 * sAbs);
        CHECK(std::abs(gx) < 0.05 * scale);
        CHECK(std::abs(gy) < 0.05 * scale);
        CHECK(std::abs(gz) < 0.05 * scale);
    }
}

TEST_CASE("Grueneisen EOS: the compressed branch reproduces its Hugoniot, branches meet at rest",
          "[sph][eos]") {
    const WaterEos eos; // the study's constants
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
    WaterEos tait;
    tait.kind = WaterEos::Kind::Tait;
    for (const WaterEos& eos : {WaterEos{}, tait})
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

namespace {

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
double gradientMagnitude(const Kernel& w, double r2) {
    constexpr double d = 1e-6; // a relative step in r^2, 2d in q
    return std::abs(w.gradientFactor(r2)) +
           std::abs(w.gradientFactor(r2 * (1.0 + d)) - w.gradientFactor(r2 * (1.0 - d))) / d;
}

/// The equations of Fluid.h evaluated over all pairs, in plain scalar code.
DirectRates directRates(const ParticleSet& p, const FluidParams& fp) {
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
std::vector<size_t> matchByPosition(const ParticleSet& sorted, const ParticleSet& original) {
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
void checkRatesAgainst(WcsphFluid& fluid, const ParticleSet& start, const DirectRates& direct) {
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

} // namespace

TEST_CASE("SPH rates equal a direct O(N^2) evaluation of the equations", "[sph][fluid]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        FluidParams fp;
        fp.kernel = kind;
        fp.spacing = 0.1e-3;
        fp.beta = 1.0;
        WcsphFluid fluid(fp);
        const ParticleSet start = randomBlock(8, fp.spacing, 0.3, 50.0, 11);
        fluid.particles() = start;
        fluid.computeRates();
        const DirectRates direct = directRates(start, fp);
        checkRatesAgainst(fluid, start, direct);
    }
}

TEST_CASE("SPH conserves momentum to round-off and does not depend on the thread count", "[sph][fluid]") {
    FluidParams fp;
    fp.spacing = 0.1e-3;
    const ParticleSet start = randomBlock(10, fp.spacing, 0.3, 20.0, 5);
    std::vector<ParticleSet> results;
    const int saved = omp_get_max_threads();
    for (int threads : {1, 2}) {
        omp_set_num_threads(threads);
        WcsphFluid fluid(fp);
        fluid.particles() = start;
        const FluidTotals before = fluid.totals();
        double impulseScale = 0;
        for (int step = 0; step < 20; ++step) {
            fluid.computeRates();
            const double dt = fluid.stableTimeStep();
            for (size_t i = 0; i < fluid.particles().size(); ++i)
                impulseScale += fluid.mass() * std::abs(fluid.accelerationX()[i]) * dt;
            fluid.advance(dt);
        }
        const FluidTotals after = fluid.totals();
        for (int a = 0; a < 3; ++a)
            CHECK(std::abs(after.momentum[size_t(a)] - before.momentum[size_t(a)]) < 1e-12 * impulseScale);
        results.push_back(fluid.particles());
    }
    omp_set_num_threads(saved);
    REQUIRE(results[0].size() == results[1].size());
    bool same = true;
    for (size_t i = 0; i < results[0].size(); ++i)
        same = same && results[0].x[i] == results[1].x[i] && results[0].vz[i] == results[1].vz[i] &&
               results[0].rho[i] == results[1].rho[i] && results[0].energy[i] == results[1].energy[i];
    CHECK(same);
}

TEST_CASE(
    "packing: the SPH sum of the neighbours' volumes, about one at any compression, doubled by duplicates",
    "[sph][fluid][packing]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        FluidParams fp;
        fp.kernel = kind;
        fp.spacing = 0.1e-3;
        const Kernel w(fp.kernel, fp.smoothingRatio * fp.spacing);
        const double m = fp.eos.rho0 * std::pow(fp.spacing, 3);
        // A jittered block against the direct sum over all pairs.
        {
            WcsphFluid fluid(fp);
            const ParticleSet start = randomBlock(8, fp.spacing, 0.3, 50.0, 17);
            fluid.particles() = start;
            fluid.computeRates();
            const std::vector<size_t> from = matchByPosition(fluid.particles(), start);
            double worst = 0;
            for (size_t k = 0; k < from.size(); ++k) {
                const size_t i = from[k];
                double direct = 0;
                for (size_t j = 0; j < start.size(); ++j) {
                    const double dx = start.x[i] - start.x[j], dy = start.y[i] - start.y[j],
                                 dz = start.z[i] - start.z[j];
                    direct += m / start.rho[j] * w.value(dx * dx + dy * dy + dz * dz);
                }
                worst = std::max(worst, std::abs(fluid.packing()[k] - direct) / direct);
            }
            CHECK(worst < 1e-5); // float pairs
        }
        // A lattice at rest density, then the same lattice compressed by 10 % in length at the
        // density that compression gives, then every particle doubled: at an interior particle
        // the packing is the lattice sum of dx^3 W (1 to the kernel's quadrature error), the same
        // compressed, and twice that doubled.
        const int n = 9, centre = n / 2;
        for (const double squeeze : {1.0, 1.1}) {
            for (const int copies : {1, 2}) {
                WcsphFluid fluid(fp);
                const double dx = fp.spacing / squeeze, rho = fp.eos.rho0 * std::pow(squeeze, 3);
                for (int c = 0; c < copies; ++c)
                    for (int i = 0; i < n; ++i)
                        for (int j = 0; j < n; ++j)
                            for (int k = 0; k < n; ++k)
                                fluid.particles().append((i + 0.05 * c) * dx, j * dx, k * dx, 0, 0, 0, rho,
                                                         0);
                fluid.computeRates();
                const ParticleSet& p = fluid.particles();
                double inner = 0;
                for (size_t i = 0; i < p.size(); ++i)
                    if (std::abs(p.x[i] - centre * dx) < 0.01 * dx &&
                        std::abs(p.y[i] - centre * dx) < 0.01 * dx &&
                        std::abs(p.z[i] - centre * dx) < 0.01 * dx)
                        inner = fluid.packing()[i];
                INFO("kernel " << int(kind) << ", squeeze " << squeeze << ", copies " << copies);
                CHECK(inner == Approx(copies).epsilon(0.03));
            }
        }
    }
}

TEST_CASE("over-packed water is thinned by the greedy rule; resolved water is left alone",
          "[sph][fluid][packing]") {
    FluidParams fp;
    fp.spacing = 0.1e-3;
    const double dx = fp.spacing, minDistance = 0.8 * dx, maxPacking = 2.0;
    // Resolved water: a jittered block at rest density. Nothing is over-packed, nothing goes.
    {
        WcsphFluid fluid(fp);
        fluid.particles() = randomBlock(10, dx, 0.2, 10.0, 23);
        fluid.computeRates();
        double most = 0;
        for (const double v : fluid.packing()) most = std::max(most, v);
        CHECK(most < 1.3);
        CHECK(fluid.removeOverpacked(maxPacking, minDistance) == 0);
        CHECK(fluid.particles().size() == 1000);
    }
    // The same block with a clump in its middle: each particle of a 4^3 corner of it has three
    // more within a fifth of a spacing, as the stops and the carry leave them.
    WcsphFluid fluid(fp);
    fluid.particles() = randomBlock(10, dx, 0.2, 10.0, 23);
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    {
        ParticleSet& p = fluid.particles();
        const size_t n0 = p.size();
        for (size_t i = 0; i < n0; ++i) {
            const bool clump = p.x[i] > 2.5 * dx && p.x[i] < 6.5 * dx && p.y[i] > 2.5 * dx &&
                               p.y[i] < 6.5 * dx && p.z[i] > 2.5 * dx && p.z[i] < 6.5 * dx;
            if (!clump) continue;
            for (int c = 0; c < 3; ++c)
                p.append(p.x[i] + u(rng) * dx, p.y[i] + u(rng) * dx, p.z[i] + u(rng) * dx, p.vx[i], p.vy[i],
                         p.vz[i], p.rho[i], p.energy[i]);
        }
    }
    fluid.computeRates();
    fluid.advance(0.2 * fluid.stableTimeStep());
    // The oracle: the over-packed particles in the fluid's order; each one not yet removed removes
    // the later ones of them within minDistance (over all pairs, no cell list); the earlier ones
    // that kept it were farther than that.
    const ParticleSet before = fluid.particles();
    const size_t n = before.size();
    std::vector<uint8_t> over(n), gone(n, 0);
    size_t overCount = 0;
    for (size_t i = 0; i < n; ++i) overCount += over[i] = fluid.packing()[i] > maxPacking;
    for (size_t i = 0; i < n; ++i) {
        if (!over[i] || gone[i]) continue;
        for (size_t j = i + 1; j < n; ++j) {
            const double ddx = before.x[j] - before.x[i], ddy = before.y[j] - before.y[i],
                         ddz = before.z[j] - before.z[i];
            if (over[j] && !gone[j] && ddx * ddx + ddy * ddy + ddz * ddz < minDistance * minDistance)
                gone[j] = 1;
        }
    }
    size_t expected = 0;
    for (const uint8_t g : gone) expected += g;
    CHECK(overCount > 150); // the clump, 256 particles, and its rim
    CHECK(expected > 100);
    const size_t removed = fluid.removeOverpacked(maxPacking, minDistance);
    CHECK(removed == expected);
    const ParticleSet& after = fluid.particles();
    REQUIRE(after.size() == n - expected);
    bool same = true;
    for (size_t i = 0, k = 0; i < n; ++i) {
        if (gone[i]) continue;
        same = same && after.x[k] == before.x[i] && after.y[k] == before.y[i] && after.z[k] == before.z[i];
        ++k;
    }
    CHECK(same);
    // Thinned: one more pass of the rates finds the clump's packing back near the block's.
    fluid.computeRates();
    double most = 0;
    for (const double v : fluid.packing()) most = std::max(most, v);
    CHECK(most < maxPacking);
}

namespace {

/// Three layers of wall particles below z = 0 over the square |x|, |y| < half, spacing dx.
void addPlate(WcsphFluid& fluid, double half, double dx) {
    const int m = int(half / dx);
    for (int i = -m; i < m; ++i)
        for (int j = -m; j < m; ++j)
            for (int l = 0; l < 3; ++l)
                fluid.wall().append((i + 0.5) * dx, (j + 0.5) * dx, -(l + 0.5) * dx, uint32_t(l));
}

/// A water cylinder of radius r and length len above the plate, moving down at speed v.
void addColumn(WcsphFluid& fluid, double r, double len, double gap, double v, double dx) {
    const int m = int(r / dx);
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j) {
            if ((i * i + j * j) * dx * dx > r * r) continue;
            for (int k = 0; k * dx < len; ++k)
                fluid.particles().append(i * dx, j * dx, gap + k * dx, 0.0, 0.0, -v, 1000.0, 0.0);
        }
}

} // namespace

TEST_CASE("water by a wall: the wall's pressure, its force and the water's rates equal a direct evaluation",
          "[sph][fluid][wall]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        FluidParams fp;
        fp.kernel = kind;
        fp.spacing = 0.1e-3;
        fp.wallCulling = false;
        WcsphFluid fluid(fp);
        // A jittered block of moving water over a plate of walls that slide along x.
        ParticleSet start = randomBlock(7, fp.spacing, 0.3, 20.0, 23);
        for (size_t i = 0; i < start.size(); ++i) start.z[i] += 0.4 * fp.spacing;
        fluid.particles() = start;
        addPlate(fluid, 0.45e-3, fp.spacing);
        WallParticles& wall = fluid.wall();
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (size_t w = 0; w < wall.size(); ++w) wall.vx[w] = 5.0 + 2.0 * u(rng);
        fluid.computeRates();

        // The direct answer: every water-wall pair, scalar code, Fluid.h's equations.
        const Kernel kern(fp.kernel, fp.smoothingRatio * fp.spacing);
        const double m = fp.eos.rho0 * std::pow(fp.spacing, 3), support2 = 4.0 * kern.h * kern.h;
        const size_t n = start.size(), nw = wall.size();
        std::vector<double> pf(n), Pf(n);
        for (size_t i = 0; i < n; ++i) {
            pf[i] = fp.eos.pressure(start.rho[i], fp.eos.rho0 * start.energy[i]);
            Pf[i] = pf[i] / (start.rho[i] * start.rho[i]);
        }
        // With the sums of the terms' magnitudes: the pairs are evaluated in single precision.
        std::vector<double> pw(nw, 0.0), Pw(nw, 0.0), fx(nw, 0.0), fy(nw, 0.0), fz(nw, 0.0), pMag(nw, 0.0),
            fMag(nw, 0.0);
        size_t wet = 0;
        for (size_t w = 0; w < nw; ++w) {
            double sumPW = 0, sumW = 0;
            for (size_t i = 0; i < n; ++i) {
                const double dx = wall.x[w] - start.x[i], dy = wall.y[w] - start.y[i],
                             dz = wall.z[w] - start.z[i];
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 >= support2) continue;
                sumPW += pf[i] * kern.value(r2);
                pMag[w] += std::abs(pf[i]) * kern.value(r2);
                sumW += kern.value(r2);
            }
            if (sumW == 0.0) continue;
            ++wet;
            pw[w] = std::max(sumPW / sumW, fp.eos.cavitation);
            pMag[w] /= sumW;
            const double rho = fp.eos.densityAt(pw[w]);
            Pw[w] = pw[w] / (rho * rho);
            for (size_t i = 0; i < n; ++i) {
                const double dx = wall.x[w] - start.x[i], dy = wall.y[w] - start.y[i],
                             dz = wall.z[w] - start.z[i];
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 >= support2) continue;
                const double coef = m * m * (Pw[w] + Pf[i]) * kern.gradientFactor(r2);
                fx[w] -= coef * dx;
                fy[w] -= coef * dy;
                fz[w] -= coef * dz;
                fMag[w] +=
                    m * m * (std::abs(Pw[w]) + std::abs(Pf[i])) * gradientMagnitude(kern, r2) * std::sqrt(r2);
            }
        }
        REQUIRE(wet > 20);
        REQUIRE(wet < nw); // some walls dry: they must carry no force
        // Each wall's pressure and force to 32 float epsilons of its terms' magnitudes (as the
        // water's rates in checkRatesAgainst); a dry wall's exactly zero.
        const double eps = std::numeric_limits<float>::epsilon();
        double worstP = 0, worstF = 0, scaleF = 0;
        for (size_t w = 0; w < nw; ++w) {
            const double errF =
                std::max({std::abs(fluid.wallForceX()[w] - fx[w]), std::abs(fluid.wallForceY()[w] - fy[w]),
                          std::abs(fluid.wallForceZ()[w] - fz[w])});
            if (pMag[w] == 0.0) {
                CHECK(fluid.wallPressure()[w] == 0.0);
                CHECK(errF == 0.0);
                continue;
            }
            worstP = std::max(worstP, std::abs(fluid.wallPressure()[w] - pw[w]) / (eps * pMag[w]));
            worstF = std::max(worstF, errF / (eps * fMag[w]));
            scaleF = std::max({scaleF, std::abs(fx[w]), std::abs(fy[w]), std::abs(fz[w])});
        }
        CHECK(scaleF > 0);
        CHECK(worstP < 32.0);
        CHECK(worstF < 32.0);
        UNSCOPED_INFO("walls' worst errors in float epsilons of the terms: p " << worstP << ", force "
                                                                               << worstF);

        // The water's rates: its own pairs (directRates) plus the inviscid wall pairs.
        DirectRates direct = directRates(start, fp);
        for (size_t i = 0; i < n; ++i)
            for (size_t w = 0; w < nw; ++w) {
                const double dx = start.x[i] - wall.x[w], dy = start.y[i] - wall.y[w],
                             dz = start.z[i] - wall.z[w];
                const double r2 = dx * dx + dy * dy + dz * dz;
                if (r2 >= support2) continue;
                const double f = kern.gradientFactor(r2);
                const double vdotx = (start.vx[i] - wall.vx[w]) * dx + (start.vy[i] - wall.vy[w]) * dy +
                                     (start.vz[i] - wall.vz[w]) * dz;
                const double coef = m * (Pf[i] + Pw[w]) * f;
                direct.ax[i] -= coef * dx;
                direct.ay[i] -= coef * dy;
                direct.az[i] -= coef * dz;
                direct.drho[i] += m * vdotx * f;
                direct.de[i] += coef * vdotx;
                const double g = gradientMagnitude(kern, r2), pij = m * (std::abs(Pf[i]) + std::abs(Pw[w]));
                direct.aMag[i] += pij * g * std::sqrt(r2);
                direct.drhoMag[i] += std::abs(m * vdotx) * g;
                direct.deMag[i] += pij * std::abs(vdotx) * g;
            }
        checkRatesAgainst(fluid, start, direct);
    }
}

TEST_CASE("water on a wall: the wall's force is the water's momentum change, and no water passes",
          "[sph][wall]") {
    FluidParams fp;
    fp.spacing = 0.1e-3;
    WcsphFluid fluid(fp);
    const double dx = fp.spacing, v = 346.0; // the 60 MPa jet
    addPlate(fluid, 1.5e-3, dx);
    addColumn(fluid, 0.4e-3, 1.0e-3, 0.6 * dx, v, dx);
    const FluidTotals before = fluid.totals();
    double lowest = 1.0;
    // The column's length / v is 2.9 us: all of it has turned by 6 us.
    const test::WallImpulse walls = test::stepAgainstWalls(fluid, 6e-6, [&](const ParticleSet& p) {
        for (size_t i = 0; i < p.size(); ++i)
            if (std::abs(p.x[i]) < 1.4e-3 && std::abs(p.y[i]) < 1.4e-3) lowest = std::min(lowest, p.z[i]);
    });
    const std::array<double, 3>& impulse = walls.impulse;
    const double impulseScale = walls.scale;
    const FluidTotals after = fluid.totals();
    // The water's momentum change plus the wall's impulse is zero, to round-off.
    REQUIRE(impulseScale > 0.5 * before.momentum[2] * -1.0);
    for (size_t a = 0; a < 3; ++a)
        CHECK(std::abs(after.momentum[a] - before.momentum[a] + impulse[a]) < 1e-12 * impulseScale);
    // The wall stopped the column: the water moves out sideways, not down.
    CHECK(after.momentum[2] > -0.05 * std::abs(before.momentum[2]));

    // No water passed the wall's first layer of particles (half a spacing below its surface); the
    // water that falls past the plate's edge is not counted.
    CHECK(lowest > -0.5 * dx);
}

TEST_CASE("a wall at rest does no work on the water: its energy is kept to the time step's order",
          "[sph][wall]") {
    // The column of the test above, shorter, until it has mostly turned: its kinetic energy goes
    // into internal energy (compression, artificial viscosity) and, with the solid behind the
    // plate, into the stops' heat; the sum is kept but for the first-order error of the time
    // integration, which halves with the step. (Had the water taken only half of a wall pair's
    // work, 7 % of the kinetic energy would be lost at any step. The stops take little here, half
    // a percent, as the walls' pressure holds the water; the test below checks their heat.)
    auto energyError = [](double cfl, bool solid) {
        FluidParams fp;
        fp.spacing = 0.1e-3;
        fp.cfl = cfl;
        WcsphFluid fluid(fp);
        const double dx = fp.spacing;
        addPlate(fluid, 1.2e-3, dx);
        if (solid)
            fluid.setSolid([](double x, double y, double z) {
                return z < 0.0 && std::abs(x) < 1.2e-3 && std::abs(y) < 1.2e-3;
            });
        addColumn(fluid, 0.3e-3, 0.6e-3, 0.6 * dx, 346.0, dx);
        const FluidTotals before = fluid.totals();
        for (double t = 0; t < 3e-6;) {
            fluid.computeRates();
            const double dt = fluid.stableTimeStep();
            fluid.advance(dt);
            t += dt;
        }
        const FluidTotals after = fluid.totals();
        INFO("cfl " << cfl << (solid ? ", solid" : "") << ": kinetic " << before.kinetic << " -> "
                    << after.kinetic << " J, internal " << before.internal << " -> " << after.internal
                    << " J, stops' heat " << after.stopHeat << " J after " << fluid.stoppedAtWall()
                    << " stops");
        CHECK(after.internal > 0.1 * before.kinetic); // the collision happened
        CHECK(before.stopHeat == 0.0);
        if (solid)
            CHECK(after.stopHeat > 0.002 * before.kinetic);
        else
            CHECK(after.stopHeat == 0.0);
        return (after.kinetic + after.internal + after.stopHeat - before.kinetic - before.internal) /
               before.kinetic;
    };
    for (const bool solid : {false, true}) {
        const double coarse = energyError(0.1, solid), fine = energyError(0.05, solid);
        INFO("relative energy error " << coarse << " at cfl 0.1, " << fine << " at 0.05"
                                      << (solid ? ", solid" : ""));
        CHECK(std::abs(coarse) < 0.03);
        CHECK(std::abs(fine) < 0.6 * std::abs(coarse) + 1e-3);
    }
}

TEST_CASE("water driven into a solid stops at its face, slides along it, and the wall takes the impulse",
          "[sph][wall]") {
    // Drops of spray sliding at 200 m/s just above a plate, pressed into it by a body force (1e10
    // m/s^2) that the wall's pressure cannot hold; with and without the solid behind the plate.
    FluidParams fp;
    fp.spacing = 0.1e-3;
    const double dx = fp.spacing, v = 200.0, g = 1e10;
    struct Outcome {
        double lowest = 1.0, time = 0;
        test::WallImpulse walls;
        std::array<double, 3> external{0, 0, 0};
        FluidTotals before, after;
        size_t stopped = 0;
    };
    auto run = [&](bool solid) {
        WcsphFluid fluid(fp);
        addPlate(fluid, 1.5e-3, dx);
        if (solid)
            fluid.setSolid([](double x, double y, double z) {
                return z < 0.0 && std::abs(x) < 1.5e-3 && std::abs(y) < 1.5e-3;
            });
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 6; ++j)
                fluid.particles().append((2 * i - 12) * dx, (2 * j - 5) * dx, 0.6 * dx, v, 0.0, 0.0,
                                         0.9 * fp.eos.rho0, 0.0);
        Outcome o;
        o.before = fluid.totals();
        while (o.time < 2e-6) {
            fluid.computeRates();
            for (double& a : fluid.accelerationZ()) a -= g;
            const double dt = std::min(fluid.stableTimeStep(), 2e-9);
            o.external[2] -= fluid.mass() * g * double(fluid.particles().size()) * dt;
            fluid.advance(dt);
            test::addWallImpulse(o.walls, fluid, dt);
            const auto& p = fluid.particles();
            for (size_t i = 0; i < p.size(); ++i)
                if (std::abs(p.x[i]) < 1.4e-3 && std::abs(p.y[i]) < 1.4e-3)
                    o.lowest = std::min(o.lowest, p.z[i]);
            o.time += dt;
        }
        o.after = fluid.totals();
        o.stopped = fluid.stoppedAtWall();
        return o;
    };
    const Outcome open = run(false), held = run(true);
    // Without the solid the wall's pressure lets them into it (their centres pass its face).
    CHECK(open.lowest < -0.2 * dx);
    CHECK(open.stopped == 0);
    // With it, none is ever inside, and the stops keep momentum to round-off: the water's change
    // is the body force's impulse less the wall's.
    CHECK(held.lowest >= 0.0);
    CHECK(held.stopped > 0);
    REQUIRE(held.walls.scale > 0.5 * std::abs(held.external[2]));
    for (size_t a = 0; a < 3; ++a) {
        INFO("component " << a);
        CHECK(std::abs(held.after.momentum[a] - held.before.momentum[a] + held.walls.impulse[a] -
                       held.external[a]) < 1e-12 * held.walls.scale);
    }
    // The stop takes the normal velocity only: the drops slide on with their tangential momentum
    // (what the pairs change of it is small), and do not fall.
    CHECK(held.after.momentum[0] == Approx(held.before.momentum[0]).epsilon(0.05));
    CHECK(std::abs(held.after.momentum[2]) < 0.05 * std::abs(held.external[2]));
}

TEST_CASE("a stop takes the normal motion into the solid as heat, not as internal energy", "[sph][wall]") {
    // Drops thrown at 45 degrees at a plate at rest with the solid behind it, a tenth of a spacing
    // above its face, and one step long enough to carry them a spacing into it. Each takes the
    // wall's normal velocity (zero) and slides on: the stops' heat is, to round-off, the kinetic
    // energy of the normal velocity after the step's kick, summed over the drops whose normal move
    // alone ends in the solid; their internal energy changes by the rate only.
    FluidParams fp;
    fp.spacing = 0.1e-3;
    const double dx = fp.spacing, v = 200.0;
    WcsphFluid fluid(fp);
    addPlate(fluid, 1.5e-3, dx);
    const auto solid = [](double x, double y, double z) {
        return z < 0.0 && std::abs(x) < 1.5e-3 && std::abs(y) < 1.5e-3;
    };
    fluid.setSolid(solid);
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j)
            fluid.particles().append((3 * i - 9) * dx, (3 * j - 6) * dx, 0.1 * dx, v / std::sqrt(2.0), 0.0,
                                     -v / std::sqrt(2.0), 0.9 * fp.eos.rho0, 1e3 * (i + j));
    fluid.computeRates();
    const double dt = dx / v;
    const ParticleSet before = fluid.particles();
    const FluidTotals t0 = fluid.totals();
    double expected = 0;
    size_t stops = 0;
    for (size_t i = 0; i < before.size(); ++i) {
        const double vz = before.vz[i] + fluid.accelerationZ()[i] * dt;
        const double vx = before.vx[i] + fluid.accelerationX()[i] * dt;
        const double vy = before.vy[i] + fluid.accelerationY()[i] * dt;
        const double x = before.x[i] + vx * dt, y = before.y[i] + vy * dt, z = before.z[i] + vz * dt;
        if (!solid(x, y, z)) continue;
        REQUIRE(solid(before.x[i], before.y[i], z)); // the normal move alone enters it
        REQUIRE_FALSE(solid(x, y, before.z[i]));     // the slide does not
        expected += 0.5 * fluid.mass() * vz * vz;
        ++stops;
    }
    const std::vector<double> de = fluid.energyRate();
    fluid.advance(dt);
    const ParticleSet& after = fluid.particles();
    REQUIRE(stops == before.size()); // every drop went into the solid
    CHECK(fluid.stoppedAtWall() == stops);
    CHECK(fluid.totals().stopHeat == Approx(expected).epsilon(1e-12));
    CHECK(t0.stopHeat == 0.0);
    CHECK(expected > 0.3 * t0.kinetic); // half the kinetic energy was normal, less what the pairs took
    for (size_t i = 0; i < after.size(); ++i) {
        CHECK(after.vz[i] == 0.0);
        CHECK(after.z[i] >= 0.0);
        CHECK(after.energy[i] == Approx(before.energy[i] + de[i] * dt).epsilon(1e-14).margin(1e-9));
    }
}

TEST_CASE("the nozzle emits rho0 pi R^2 v and holds its buffer", "[sph][nozzle]") {
    FluidParams fp;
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

TEST_CASE("a particle position that is not finite is reported, not sorted", "[sph][cells]") {
    ParticleSet p = randomBlock(4, 0.1e-3, 0.1, 0.0, 3);
    p.y[17] = std::nan("");
    CellList cells;
    CHECK_THROWS_AS(cells.build(p.x.data(), p.y.data(), p.z.data(), p.size(), 0.24e-3), std::runtime_error);
}
