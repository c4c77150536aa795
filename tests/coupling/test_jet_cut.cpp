// The jet in a cut: no leak through intact rock, the presets' water on a plate, the water's region and
// the escaped spray.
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

TEST_CASE("no water passes through intact rock at the presets' particle-to-cell ratios", "[coupling][leak]") {
    // A water slab at the 60 MPa jet speed, straight down and at 45 degrees, onto a block; for the
    // ratios of the fidelity presets (cell over spacing: standard 5; fine 5 at d = 10 mm, 4 at 5 mm;
    // fast 3.75 at 10 mm, 3 at 5 mm); and spray (density at its floor,
    // pressure at the cavitation floor), which no pressure pushes back. The rock's live cells are
    // the solid behind the wall: no particle is ever inside one, and what the water loses the
    // wall takes.
    for (const double ratio : {5.0, 4.0, 3.75, 3.0})
        for (const double tilt : {0.0, 45.0})
            for (const double density : {1000.0, 900.0}) {
                const double dx = 0.25e-3, h = ratio * dx;
                SceneDesc s;
                s.water.particleSpacing = dx;
                sph::WcsphFluid fluid(fluidParamsFromScene(s.water));
                auto rock = test::rockBlock(8, 8, 6, h);
                RockWall rw(dx, fluid.kernel().support());
                rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, fluid.wall());
                fluid.setSolid([&](double x, double y, double z) { return inIntactRock(*rock, x, y, z); });
                const double v = 346.0, t = tilt * M_PI / 180.0;
                const double cx = 4 * h, cy = 4 * h;
                for (int i = 0; i < 8; ++i)
                    for (int j = 0; j < 8; ++j)
                        for (int k = 0; k < 8; ++k)
                            fluid.particles().append(cx + (i - 3.5) * dx, cy + (j - 3.5) * dx, (k + 1.0) * dx,
                                                     v * std::sin(t), 0.0, -v * std::cos(t), density, 0.0);
                const sph::FluidTotals before = fluid.totals();
                double deepest = 1.0;
                const test::WallImpulse walls =
                    test::stepAgainstWalls(fluid, 15e-6, [&](const sph::ParticleSet& p) {
                        for (size_t i = 0; i < p.size(); ++i)
                            if (p.x[i] > 0.0 && p.x[i] < 8 * h && p.y[i] > 0.0 &&
                                p.y[i] < 8 * h) // over the block
                                deepest = std::min(deepest, p.z[i]);
                    });
                const sph::FluidTotals after = fluid.totals();
                INFO("cell / spacing " << ratio << ", tilt " << tilt << ", density " << density
                                       << ": deepest " << deepest * 1e3 << " mm, stopped "
                                       << fluid.stoppedAtWall());
                CHECK(deepest >= 0.0);
                for (size_t a = 0; a < 3; ++a)
                    CHECK(std::abs(after.momentum[a] - before.momentum[a] + walls.impulse[a]) <
                          1e-12 * walls.scale);
            }
}

TEST_CASE("the coarse and fast presets' water still carries the jet's momentum onto a plate",
          "[coupling][sph]") {
    // The default scene at `fast` runs the water at a third of the jet's radius, at `coarse` at
    // R / 2.5; the jet-plate check of `verify` runs at a tenth. At the coarse spacings the force on
    // the plate is still rho0 A v^2 within 5 % (the emitted momentum flux); the axis pressure is
    // reported, not checked (it needs the finer spacing).
    for (const char* level : {"coarse", "fast"}) {
        SceneDesc scene;
        applyFidelity(scene, level);
        REQUIRE(scene.water.particleSpacing >= scene.jet.radius / 3.0 - 1e-12);
        const JetPlateResult r = runJetPlate(scene, 40e6, 5.0 * scene.jet.radius);
        const double area = M_PI * scene.jet.radius * scene.jet.radius;
        const double force = scene.water.density * area * r.speed * r.speed;
        INFO(level << ", dx " << scene.water.particleSpacing * 1e3 << " mm: force " << r.force
                   << " N against " << force << " N; axis pressure " << r.stagnationPressure * 1e-6
                   << " MPa against " << 0.5e-6 * scene.water.density * r.speed * r.speed << " MPa");
        CHECK(r.force == Approx(force).epsilon(0.05));
    }
}

TEST_CASE("the jet's water region holds the nozzle with its buffer and the impact point, for every mode",
          "[coupling][jet][layout]") {
    // Water emitted outside the region is removed at once: a region that missed the nozzle (the
    // JRP nozzle a standoff behind the tip) would run a jet that never leaves the nozzle.
    for (const std::string mode : {"JCP", "JFP", "JRP", "JSP"})
        for (double d : {0.5e-3, 5e-3, 10e-3, 20e-3, 40e-3})
            for (double l : {0.0, 2e-3, 15e-3})
                for (double standoff : {2e-3, 5e-3, 12e-3}) {
                    SceneDesc s;
                    s.jet.mode = mode;
                    s.jet.distance = l;
                    s.jet.standoff = standoff;
                    s.pick.depth = d;
                    const JetLayout L = jetLayout(s);
                    const Box region = jetWaterRegion(L, d);
                    // The buffer: three layers of the coarsest preset's water (R / 2.5) upstream,
                    // across the jet's radius.
                    const double upstream = 3.5 * 0.4e-3;
                    // Two unit vectors across the jet: e x y (or e x x when e is along y), and e x u.
                    const Vec3& e = L.direction;
                    const bool alongY = std::abs(e[1]) > 0.9;
                    Vec3 u = alongY ? Vec3{0, e[2], -e[1]} : Vec3{-e[2], 0, e[0]};
                    const double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
                    for (double& c : u) c /= nu;
                    const Vec3 v{e[1] * u[2] - e[2] * u[1], e[2] * u[0] - e[0] * u[2],
                                 e[0] * u[1] - e[1] * u[0]};
                    INFO(mode << " d = " << d << " l = " << l << " standoff " << standoff);
                    for (double a : {0.0, -upstream})
                        for (const auto& [cu, cv] :
                             {std::pair{0.0, 0.0}, {1.0, 0.0}, {-1.0, 0.0}, {0.0, 1.0}, {0.0, -1.0}}) {
                            Vec3 p;
                            for (int k = 0; k < 3; ++k)
                                p[k] = L.exit[k] + a * e[k] + L.radius * (cu * u[k] + cv * v[k]);
                            CHECK(region.contains(p));
                        }
                    CHECK(region.contains(L.aim));
                }
}

TEST_CASE("escaped spray: only water that rises clear of the rock on a path that misses the pick",
          "[coupling][jet][escape]") {
    // Particles all over a JFP region at random velocities; the test's flags against the rule
    // evaluated directly, and every flagged path marched through the region against the pick's
    // own surface: no flagged particle can come within the margin of the pick, and none is in the
    // nozzle's buffer, under the clearance, or under pressure.
    SceneDesc scene;
    scene.jet.mode = "JFP";
    scene.jet.distance = 5e-3;
    const JetLayout layout = jetLayout(scene);
    const PickGeometry pick(pickShapeFromScene(scene.pick));
    const sph::FluidParams fp = fluidParamsFromScene(scene.water);
    const Vec3 tip{0.02, 0.0, -5e-3}, pickVelocity{10.0, 0.0, 0.0};
    sph::NozzleDesc nd;
    nd.exit = {tip[0] + layout.exit[0], tip[1] + layout.exit[1], tip[2] + layout.exit[2]};
    nd.axis = layout.direction;
    nd.radius = layout.radius;
    nd.speed = layout.speed;
    const sph::Nozzle nozzle(nd, scene.water.particleSpacing);

    EscapeTest t;
    t.tip = tip;
    t.pickVelocity = pickVelocity;
    t.region = jetWaterRegion(layout, 5e-3);
    t.margin = 0.7e-3;
    t.clear = 0.2e-3 + t.margin;
    t.rise = 0.02 * layout.speed;
    t.pressure = 0.01 * 0.5 * fp.eos.rho0 * layout.speed * layout.speed;
    t.pick = &pick;
    t.eos = &fp.eos;
    t.nozzle = &nozzle;

    std::mt19937 rng(5);
    std::uniform_real_distribution<double> unit(0.0, 1.0), dir(-1.0, 1.0);
    sph::ParticleSet p;
    for (int n = 0; n < 4000; ++n) {
        Vec3 rel;
        for (size_t a = 0; a < 3; ++a)
            rel[a] = t.region.lo[a] + unit(rng) * (t.region.hi[a] - t.region.lo[a]);
        if (n % 10 == 0) // some in the buffer, moving up
            rel = {layout.exit[0], layout.exit[1], layout.exit[2] + 0.3e-3};
        const double speed = 400.0 * unit(rng);
        // a tenth compressed to about 3 MPa, the rest at 0.997 to 1.0003 rho0
        const double rho = n % 10 == 5 ? 1001.1 : 1000.0 * (0.997 + 0.0033 * unit(rng));
        p.append(tip[0] + rel[0], tip[1] + rel[1], tip[2] + rel[2], speed * dir(rng), speed * dir(rng),
                 speed * dir(rng), rho, 0.0);
    }
    std::vector<uint8_t> flags;
    const size_t count = escapedSpray(p, t, flags);
    REQUIRE(flags.size() == p.size());
    size_t flagged = 0, candidates = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        flagged += flags[i];
        const Vec3 u{p.vx[i] - pickVelocity[0], p.vy[i] - pickVelocity[1], p.vz[i] - pickVelocity[2]};
        const bool rule = p.z[i] > t.clear && u[2] > t.rise && fp.eos.pressure(p.rho[i], 0.0) < t.pressure &&
                          !nozzle.inBuffer(p.x[i], p.y[i], p.z[i]);
        candidates += rule;
        if (!rule) {
            CHECK_FALSE(flags[i]);
            continue;
        }
        // March the path in the pick's frame to the region's edge: the pick's distance.
        Vec3 q{p.x[i] - tip[0], p.y[i] - tip[1], p.z[i] - tip[2]};
        const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), ds = 0.02e-3 / speed;
        double nearest = 1.0;
        Vec3 normal;
        while (t.region.contains(q)) {
            nearest = std::min(nearest, pick.signedDistance(q, {0, 0, 0}, normal));
            for (size_t a = 0; a < 3; ++a) q[a] += u[a] * ds;
        }
        INFO("particle " << i << " at (" << p.x[i] - tip[0] << ", " << p.y[i] - tip[1] << ", "
                         << p.z[i] - tip[2] << ") from the tip: nearest the pick " << nearest * 1e3 << " mm");
        if (flags[i]) CHECK(nearest > t.margin);
        // A path that comes within the margin of the pick itself is never flagged (the converse,
        // a flag for every path clear of the pick, is not asked: the test bounds the pick by a cone).
        if (nearest <= t.margin) CHECK_FALSE(flags[i]);
    }
    CHECK(count == flagged);
    // The rule leaves some candidates for the pick and removes most of the rest.
    CHECK(flagged > 100);
    CHECK(flagged < candidates);
}
