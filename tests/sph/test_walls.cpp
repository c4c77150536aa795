// The water's walls: their pressure and force against a direct evaluation, momentum against the
// walls' impulse, energy at a wall at rest, the solids behind the walls and their stops.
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
        FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
        FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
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
    FluidParams fp = fluidParamsFromScene(WaterDesc{});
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

TEST_CASE(
    "carrying the free jet: only the water moving along the axis fast enough moves, and none into a solid",
    "[sph][walls]") {
    SceneDesc s;
    WcsphFluid fluid(fluidParamsFromScene(s.water));
    // The jet along -z from a frame moving at 10 m/s along x; a solid below z = 0.
    const std::array<double, 3> axis{0.0, 0.0, -1.0}, frame{10.0, 0.0, 0.0}, d{1e-4, 0.0, 0.0};
    fluid.setSolid([](double, double, double z) { return z < 0.0; });
    auto& p = fluid.particles();
    p.append(0.0, 0.0, 2e-3, 10.0, 0.0, -300.0, 1000.0, 0.0); // the free jet: carried
    p.append(0.0, 0.0, 1e-3, 10.0, 0.0, -79.0, 1000.0, 0.0);  // slowed below 0.8 x 100 m/s: stays
    p.append(0.0, 0.0, 1e-3, -200.0, 0.0, 0.0, 1000.0, 0.0);  // deflected along the rock: stays
    p.append(0.0, 0.0, 1e-3, 0.0, 0.0, -90.0, 1000.0,
             0.0); // -90 along the axis, 10 m/s behind the frame: carried
    p.append(-0.5e-4, 0.0, -1e-9, 10.0, 0.0, -300.0, 1000.0,
             0.0); // fast, but the move ends in the solid: stays
    const std::vector<double> x0(p.x.begin(), p.x.begin() + 5), z0(p.z.begin(), p.z.begin() + 5);
    fluid.carryJet(d, 0.0, axis, frame, 80.0);
    CHECK(p.x[0] == x0[0] + d[0]);
    CHECK(p.x[1] == x0[1]);
    CHECK(p.x[2] == x0[2]);
    CHECK(p.x[3] == x0[3] + d[0]);
    CHECK(p.x[4] == x0[4]);
    for (size_t i = 0; i < 5; ++i) CHECK(p.z[i] == z0[i]); // the carry is along x only
}
