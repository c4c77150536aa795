// The SPH rates against a direct O(N^2) evaluation of the same equations, momentum, threads, the
// packing and the thinning of over-packed water.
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

TEST_CASE("SPH rates equal a direct O(N^2) evaluation of the equations", "[sph][fluid]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
        FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
