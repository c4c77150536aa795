// The pick as a wall for the water: its steel and bore, the water's push on it, the pick's push on the
// water.
#include "convert/FromScene.h"
#include "coupling/JetCut.h"
#include "coupling/PickWall.h"
#include "coupling/RockWall.h"
#include "scene/Fidelity.h"
#include "sim/Cut.h"
#include "sim/JetPlate.h"
#include "sim/Specimen.h"
#include "support/TestSupport.h"
#include "support/WaterSupport.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

using namespace jetpick;

namespace {
double pickDistance(const PickGeometry& pick, const Vec3& p) {
    Vec3 n;
    return pick.signedDistance(p, {0.0, 0.0, 0.0}, n);
}
} // namespace

TEST_CASE("the pick's wall: its steel within one support of the surface, the bore left open",
          "[coupling][pick]") {
    SceneDesc s;
    s.jet.mode = "JCP";
    const JetLayout L = jetLayout(s);
    const PickGeometry pick(pickShapeFromScene(s.pick));
    const double dx = 0.2e-3, reach = 0.48e-3;
    const Box region{{-4e-3, -3e-3, -1e-3}, {4e-3, 3e-3, 6e-3}};
    const PickWall wall(pick, L, region, dx, reach);
    REQUIRE(wall.size() > 1000);
    const Vec3& e = L.direction;
    auto boreDistance = [&](const Vec3& p, double& along) {
        const Vec3 q{p[0] - L.exit[0], p[1] - L.exit[1], p[2] - L.exit[2]};
        along = q[0] * e[0] + q[1] * e[1] + q[2] * e[2];
        return std::sqrt(std::max(0.0, q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - along * along));
    };
    for (const Vec3& p : wall.offsets()) {
        const double sd = pickDistance(pick, p);
        REQUIRE(sd < 0.0);
        REQUIRE(sd >= -reach);
        REQUIRE(region.contains(p));
        double along;
        const double r = boreDistance(p, along);
        REQUIRE((along > 0.0 || r >= L.radius)); // nothing inside the bore
    }
    // Brute-force coverage: every point just under the pick's surface in the region, away from
    // the bore, has a wall particle within a lattice diagonal (the lattice point nearest to the
    // point half a diagonal deeper is inside the steel).
    size_t checked = 0;
    for (double x = -3.5e-3; x <= 3.5e-3; x += 0.37e-3)
        for (double y = -2.5e-3; y <= 2.5e-3; y += 0.41e-3)
            for (double z = -0.5e-3; z <= 5.5e-3; z += 0.013e-3) {
                const Vec3 p{x, y, z};
                const double sd = pickDistance(pick, p);
                if (sd > -0.02e-3 || sd < -0.06e-3) continue;
                double along;
                if (boreDistance(p, along) < L.radius + 1.5 * dx && along < dx) continue;
                double best = 1e30;
                for (const Vec3& q : wall.offsets())
                    best = std::min(best, std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
                REQUIRE(best <= std::sqrt(3.0) * dx);
                ++checked;
            }
    CHECK(checked > 200);
}

TEST_CASE("water thrown at the pick stays out of its steel and pushes it, equal and opposite",
          "[coupling][pick]") {
    SceneDesc s;
    s.jet.mode = "JFP";
    const JetLayout L = jetLayout(s);
    const PickGeometry pick(pickShapeFromScene(s.pick));
    struct Outcome {
        std::vector<double> x, vz;
        Vec3 force;
        double time;
        size_t inSteel, activeAtStart, steps, missed;
    };
    auto run = [&](bool culling) {
        sph::FluidParams fp = fluidParamsFromScene(s.water);
        fp.wallCulling = culling;
        sph::WcsphFluid fluid(fp);
        const double dx = fp.spacing;
        PickWall wall(pick, L, {{-4e-3, -3e-3, -1e-3}, {5e-3, 3e-3, 6e-3}}, dx, fluid.kernel().support());
        // A block of water ahead of the rake face, thrown back at it at 60 m/s.
        for (int i = 0; i < 6; ++i)
            for (int j = 0; j < 8; ++j)
                for (int k = 0; k < 8; ++k)
                    fluid.particles().append(2.6e-3 + i * dx, (j - 3.5) * dx, 2.2e-3 + k * dx, -60.0, 0.0,
                                             0.0, 1000.0, 0.0);
        for (const auto& x : fluid.particles().x) REQUIRE(x - 1.5e-3 > 0.0);
        const auto before = fluid.totals().momentum;
        wall.place(fluid.wall(), 0, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
        Outcome o{{}, {}, {}, 0.0, 0, 0, 0, 0};
        while (o.time < 40e-6) {
            fluid.computeRates();
            if (o.time == 0.0) o.activeAtStart = fluid.activeWalls().size();
            // Brute force, now and then: every wall particle within reach of the water is active.
            if (culling && ++o.steps % 50 == 0) {
                const auto& p = fluid.particles();
                const auto& w = fluid.wall();
                std::vector<uint8_t> active(w.size(), 0);
                for (const uint32_t a : fluid.activeWalls()) active[a] = 1;
                const double s2 = std::pow(fluid.kernel().support(), 2);
                for (size_t k = 0; k < w.size(); ++k)
                    for (size_t i = 0; i < p.size() && !active[k]; ++i)
                        o.missed += std::pow(w.x[k] - p.x[i], 2) + std::pow(w.y[k] - p.y[i], 2) +
                                        std::pow(w.z[k] - p.z[i], 2) <
                                    s2;
            }
            const double dt = fluid.stableTimeStep();
            fluid.advance(dt);
            wall.accumulate(fluid, 0, dt);
            o.time += dt;
            const auto& p = fluid.particles();
            for (size_t i = 0; i < p.size(); ++i) o.inSteel += wall.inSteel({p.x[i], p.y[i], p.z[i]}, dx);
        }
        o.force = wall.meanForce(o.time);
        const auto after = fluid.totals().momentum;
        const double blow = fluid.mass() * 384 * 60.0;
        CHECK(o.force[0] < -0.5 * blow / o.time); // the pick took at least half the blow
        for (size_t a = 0; a < 3; ++a) {
            INFO("component " << a);
            CHECK(std::abs((after[a] - before[a]) + o.force[a] * o.time) < 1e-12 * blow);
        }
        o.x = fluid.particles().x;
        o.vz = fluid.particles().vz;
        REQUIRE(wall.size() > 0);
        if (!culling) CHECK(o.activeAtStart == wall.size());
        return o;
    };
    const Outcome culled = run(true), full = run(false);
    CHECK(culled.inSteel == 0);
    CHECK(culled.missed == 0);
    CHECK(culled.steps > 200);
    // Culling leaves out most of the wall at first, and changes nothing, to the bit.
    CHECK(culled.activeAtStart < full.activeAtStart / 2);
    CHECK(culled.time == full.time);
    // The same to round-off: only the lanes the pairs fall into change.
    REQUIRE(culled.x.size() == full.x.size());
    for (size_t i = 0; i < culled.x.size(); ++i) {
        REQUIRE(std::abs(culled.x[i] - full.x[i]) < 1e-12 * 1e-3);
        REQUIRE(std::abs(culled.vz[i] - full.vz[i]) < 1e-10 * 60.0);
    }
    for (size_t a = 0; a < 3; ++a)
        CHECK(culled.force[a] == Approx(full.force[a]).epsilon(1e-10).margin(1e-12));
}

TEST_CASE("the pick pushes the water at its face out ahead of it, equal and opposite", "[coupling][pick]") {
    SceneDesc s;
    s.jet.mode = "JCP";
    const JetLayout L = jetLayout(s);
    const PickGeometry pick(pickShapeFromScene(s.pick));
    const double dx = s.water.particleSpacing;
    PickWall wall(pick, L, {{-4e-3, -4e-3, -1e-3}, {5e-3, 4e-3, 6e-3}}, dx, 3 * dx);
    // Water just inside the steel (the pick moved onto it), and some outside and in the bore.
    const Vec3 tip{2e-3, 1e-3, -5e-3}, velocity{10.0, 0.0, 0.0};
    sph::ParticleSet water;
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3e-3, 3e-3), depth(0.0, 20e-6);
    size_t inSteel = 0;
    while (water.size() < 400) {
        Vec3 p{u(rng), u(rng), u(rng) + 3e-3}, n;
        const double d = pick.signedDistance(p, {0.0, 0.0, 0.0}, n);
        if (std::abs(d) > 0.5e-3) continue;
        const double move = (water.size() % 2 == 0 ? -depth(rng) : depth(rng)) - d; // onto a thin shell
        for (size_t a = 0; a < 3; ++a) p[a] += move * n[a];
        inSteel += wall.inSteel(p);
        water.append(tip[0] + p[0], tip[1] + p[1], tip[2] + p[2], -30.0, 5.0, 20.0, 1000.0, 0.0);
    }
    REQUIRE(inSteel > 100);
    const double mass = 1e-8;
    std::array<double, 3> before{0, 0, 0}, after{0, 0, 0};
    for (size_t i = 0; i < water.size(); ++i) {
        before[0] += mass * water.vx[i];
        before[1] += mass * water.vy[i];
        before[2] += mass * water.vz[i];
    }
    double farthest = 0;
    CHECK(wall.pushOut(water, mass, tip, velocity, farthest) == inSteel);
    CHECK(farthest <= 20e-6 + 1e-9);
    for (size_t i = 0; i < water.size(); ++i) {
        const Vec3 rel{water.x[i] - tip[0], water.y[i] - tip[1], water.z[i] - tip[2]};
        CHECK_FALSE(wall.inSteel(rel));
        after[0] += mass * water.vx[i];
        after[1] += mass * water.vy[i];
        after[2] += mass * water.vz[i];
    }
    // The pick's impulse is the opposite of the water's momentum change.
    const Vec3 impulse = wall.meanForce(1.0);
    for (size_t a = 0; a < 3; ++a) CHECK(impulse[a] == Approx(-(after[a] - before[a])).epsilon(1e-12));
    CHECK(after[0] == Approx(before[0] + mass * double(inSteel) * (10.0 + 30.0)).epsilon(1e-12));
}
