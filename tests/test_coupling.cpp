// The rock as a wall for the water: which cells and points take part, erosion, and the load.
#include "WaterSupport.h"
#include "convert/FromScene.h"
#include "coupling/JetCut.h"
#include "coupling/PickWall.h"
#include "coupling/RockWall.h"
#include "scene/Fidelity.h"
#include "sim/Cut.h"
#include "sim/JetPlate.h"
#include "sim/Specimen.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <random>

using namespace jetpick;

namespace {
std::unique_ptr<RockModel> block(int nx, int ny, int nz, double h) {
    const RockDesc rd;
    RockDynamics dyn = rockDynamicsFromScene(rd);
    dyn.voxelSize = h;
    return buildRockModel(boxCells({0, 0, -nz}, {nx, ny, 0}), rockMaterialFromScene(rd, h), dyn);
}
/// Oracle: the sub-lattice points (spacing dx) of an nx x ny x nz block of cells h (top at z = 0)
/// whose distance to the rock's surface is within `reach`; `distance` gives that distance for a
/// point, or a negative value for a point that is not in the rock.
template <class Distance>
size_t pointsWithinReach(int nx, int ny, int nz, double h, double dx, double reach, Distance distance) {
    const int n = int(std::lround(h / dx));
    size_t count = 0;
    for (int i = 0; i < nx * n; ++i)
        for (int j = 0; j < ny * n; ++j)
            for (int k = 0; k < nz * n; ++k) {
                const double d = distance((i + 0.5) * dx, (j + 0.5) * dx, -(k + 0.5) * dx);
                count += d >= 0.0 && d <= reach;
            }
    return count;
}

/// Distance of a point inside the block from its outer faces.
double toBlockFaces(double x, double y, double z, double lx, double ly, double lz) {
    return std::min({x, lx - x, y, ly - y, -z, z + lz});
}
} // namespace

TEST_CASE("the wall is the sub-lattice within one support of the block's surface", "[coupling]") {
    const double h = 1e-3, dx = 0.2e-3, reach = 0.48e-3;
    auto rock = block(4, 3, 3, h);
    RockWall rw(dx, reach);
    sph::WallParticles wall;
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, wall);
    // Oracle: every sub-lattice point of the block within `reach` of its outer surface.
    const size_t expected = pointsWithinReach(4, 3, 3, h, dx, reach, [](double x, double y, double z) {
        return toBlockFaces(x, y, z, 4e-3, 3e-3, 3e-3);
    });
    CHECK(wall.size() == expected);
    CHECK(rw.cells() == 4 * 3 * 3 - 2 * 1 * 1); // all but the two interior cells

    // Erode a top cell: its neighbours' faces towards it become free and gain particles.
    const size_t before = wall.size();
    const uint32_t top = rock->index->cellIndex({1, 1, -1});
    rock->status[top] = uint8_t(CellStatus::Eroded);
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, wall);
    for (size_t p = 0; p < wall.size(); ++p) REQUIRE(wall.owner[p] != top);
    CHECK(wall.size() > before - 5 * 5 * 5); // lost at most the eroded cell's points, gained others
    const uint32_t below = rock->index->cellIndex({1, 1, -2});
    size_t belowCount = 0;
    for (size_t p = 0; p < wall.size(); ++p) belowCount += wall.owner[p] == below;
    CHECK(belowCount == 5 * 5 * 2); // now on the surface: the two sub-layers within reach of its top
    // The points a cell keeps are remembered per pattern of absent neighbours from one rebuild to
    // the next: a fresh wall, which works each pattern out anew, is the same.
    RockWall fresh(dx, reach);
    sph::WallParticles again;
    fresh.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, again);
    REQUIRE(again.size() == wall.size());
    for (size_t p = 0; p < wall.size(); ++p) {
        REQUIRE(again.owner[p] == wall.owner[p]);
        REQUIRE(again.x[p] == wall.x[p]);
        REQUIRE(again.z[p] == wall.z[p]);
    }
}

TEST_CASE("erosion out of the wall's reach leaves it intact; a rebuild gives the same wall", "[coupling]") {
    // A 12-cell-long block, the wall's region over its first four cells only.
    const double h = 1e-3, dx = 0.25e-3, reach = 0.6e-3;
    auto rock = block(12, 4, 3, h);
    const Box region{{0.0, -1.0, -1.0}, {4e-3, 1.0, 1.0}};
    RockWall rw(dx, reach);
    sph::WallParticles wall;
    rw.rebuild(*rock, region, wall);
    REQUIRE(rw.intact(*rock));
    // The grown region reaches the cells up to x = 5 mm, their neighbours one more: a top cell at
    // x = 8..9 mm is out of reach.
    rock->status[rock->index->cellIndex({8, 1, -1})] = uint8_t(CellStatus::Eroded);
    CHECK(rw.intact(*rock));
    sph::WallParticles again;
    RockWall fresh(dx, reach);
    fresh.rebuild(*rock, region, again);
    REQUIRE(again.size() == wall.size());
    for (size_t p = 0; p < wall.size(); ++p) {
        REQUIRE(again.owner[p] == wall.owner[p]);
        REQUIRE(again.x[p] == wall.x[p]);
        REQUIRE(again.y[p] == wall.y[p]);
        REQUIRE(again.z[p] == wall.z[p]);
    }
    // A top cell next to the region's last cells changes the wall, and intact() says so.
    rock->status[rock->index->cellIndex({5, 1, -1})] = uint8_t(CellStatus::Eroded);
    CHECK_FALSE(rw.intact(*rock));
    fresh.rebuild(*rock, region, again);
    CHECK(again.size() != wall.size());
}

TEST_CASE("a support longer than a cell: the wall reaches into the cells below the surface", "[coupling]") {
    // 0.5 mm cells, 0.25 mm water (support 0.6 mm): the wall is two cells deep.
    const double h = 0.5e-3, dx = 0.25e-3, reach = 0.6e-3;
    auto rock = block(6, 5, 5, h);
    RockWall rw(dx, reach);
    sph::WallParticles wall;
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, wall);
    CHECK(wall.size() == pointsWithinReach(6, 5, 5, h, dx, reach, [](double x, double y, double z) {
              return toBlockFaces(x, y, z, 3e-3, 2.5e-3, 2.5e-3);
          }));
    // Erode a corner cell of the top: the points under its edges and its corner are at the
    // Euclidean distance from it, not at a face's.
    rock->status[rock->index->cellIndex({0, 0, -1})] = uint8_t(CellStatus::Eroded);
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, wall);
    CHECK(wall.size() == pointsWithinReach(6, 5, 5, h, dx, reach, [&](double x, double y, double z) {
              if (x < h && y < h && z > -h) return -1.0; // in the eroded cell
              const double gx = std::max(0.0, x - h), gy = std::max(0.0, y - h), gz = std::max(0.0, -h - z);
              return std::min(toBlockFaces(x, y, z, 3e-3, 2.5e-3, 2.5e-3),
                              std::sqrt(gx * gx + gy * gy + gz * gz));
          }));
}

TEST_CASE("a rock eroded at random: the wall is every point of a live cell within reach of a dead one",
          "[coupling]") {
    // Oracle: for each live cell, each sub-lattice point's Euclidean distance to the nearest cell
    // that is eroded or outside the block, over a cube of cells around it; no masks, no box.
    const double h = 1e-3;
    const int nx = 9, ny = 7, nz = 6;
    std::mt19937 rng(7);
    for (const double reach : {0.45e-3, 1.3e-3}) { // one layer of neighbours (masks), then two
        auto rock = block(nx, ny, nz, h);
        // A third of the cells eroded: single cells inside the rock whose only dead neighbours
        // are diagonal ones are common, and edges and corners of every kind.
        std::bernoulli_distribution erode(0.3);
        for (size_t e = 0; e < rock->numCells; ++e)
            if (erode(rng)) rock->status[e] = uint8_t(CellStatus::Eroded);
        const double dx = 0.25e-3;
        RockWall rw(dx, reach);
        sph::WallParticles wall;
        rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, wall);

        const auto liveAt = [&](int i, int j, int k) {
            if (i < 0 || j < 0 || k < -nz || i >= nx || j >= ny || k >= 0) return false;
            return rock->status[rock->index->cellIndex({i, j, k})] == uint8_t(CellStatus::Active);
        };
        const int n = int(std::lround(h / dx)), span = int(std::ceil(reach / h));
        std::map<uint32_t, size_t> expected; // points per owning cell
        size_t total = 0;
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
                for (int k = -nz; k < 0; ++k) {
                    if (!liveAt(i, j, k)) continue;
                    size_t count = 0;
                    for (int a = 0; a < n; ++a)
                        for (int b = 0; b < n; ++b)
                            for (int q = 0; q < n; ++q) {
                                const double p[3] = {(i + (a + 0.5) / n) * h, (j + (b + 0.5) / n) * h,
                                                     (k + (q + 0.5) / n) * h};
                                double best = 1e300;
                                for (int u = i - span; u <= i + span; ++u)
                                    for (int v = j - span; v <= j + span; ++v)
                                        for (int w = k - span; w <= k + span; ++w) {
                                            if (liveAt(u, v, w)) continue;
                                            const double lo[3] = {u * h, v * h, w * h};
                                            double d2 = 0;
                                            for (int c = 0; c < 3; ++c) {
                                                const double g =
                                                    std::max({0.0, lo[c] - p[c], p[c] - lo[c] - h});
                                                d2 += g * g;
                                            }
                                            best = std::min(best, d2);
                                        }
                                count += best <= reach * reach;
                            }
                    if (count) expected[rock->index->cellIndex({i, j, k})] = count;
                    total += count;
                }
        std::map<uint32_t, size_t> got;
        for (size_t p = 0; p < wall.size(); ++p) ++got[wall.owner[p]];
        INFO("reach " << reach * 1e3 << " mm");
        CHECK(wall.size() == total);
        CHECK(got == expected);
        CHECK(rw.cells() == expected.size());
    }
}

TEST_CASE("the water's force goes to the cells' nodes in equal parts and adds up", "[coupling]") {
    // A column of water at 100 m/s on a small block, one water step: the loads carry its force.
    SceneDesc s;
    const sph::FluidParams fp = fluidParamsFromScene(s.water);
    sph::WcsphFluid fluid(fp);
    auto rock = block(4, 4, 2, 1e-3);
    RockWall rw(fp.spacing, fluid.kernel().support());
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, fluid.wall());
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 4; ++k)
                fluid.particles().append(1.5e-3 + i * 0.2e-3, 1.5e-3 + j * 0.2e-3, (k + 0.6) * 0.2e-3, 0, 0,
                                         -100.0, 1000.0 * (1.0 + 0.01 * (k == 0)), 0.0);
    fluid.computeRates();
    double fz = 0;
    for (double f : fluid.wallForceZ()) fz += f;
    REQUIRE(fz < 0.0); // pressed down
    rw.accumulate(fluid, 2e-9);
    rw.accumulate(fluid, 3e-9);
    std::vector<NodeLoad> loads;
    const auto total = rw.loads(*rock, 5e-9, loads);
    CHECK(total[2] == Approx(fz).epsilon(1e-12));
    double sum = 0;
    for (const auto& l : loads) sum += l.f[2];
    CHECK(sum == Approx(fz).epsilon(1e-12));
    // Cleared after use.
    CHECK(rw.loads(*rock, 5e-9, loads)[2] == 0.0);
}

TEST_CASE("a water column on a free block: what the water loses the rock gains", "[coupling][momentum]") {
    SceneDesc s;
    const JetBlockResult r = runJetOnBlock(s, 40e6, 1e-3, 1.0);
    REQUIRE(r.rockSteps > 10);
    CHECK(r.rockChange[2] < 0.0); // pushed down
    for (size_t a = 0; a < 3; ++a) {
        INFO("component " << a);
        // The coupling is exact: the water's loss is the impulse the rock was given.
        CHECK(std::abs(r.waterChange[a] + r.impulseToRock[a]) < 1e-12 * r.impulseScale);
        // The rock turns it into momentum to its own conservation (float hourglass forces).
        CHECK(std::abs(r.rockChange[a] - r.impulseToRock[a]) < 1e-8 * r.impulseScale);
    }
}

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
                auto rock = block(8, 8, 6, h);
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

namespace {
/// Sets a cell's tensile damage (crack strain over the crack band's full-damage strain).
void setDamage(RockModel& rock, const Ijk& c, double damage) {
    const uint32_t e = rock.index->cellIndex(c);
    REQUIRE(e != kNoIndex);
    rock.crackStrain[e] = damage * rock.material.crackStrainFull;
}
/// The load on each node, summed over the entries (the loads add, as addNodeLoads() merges them).
std::map<uint32_t, std::array<double, 3>> summedLoads(const std::vector<NodeLoad>& loads) {
    std::map<uint32_t, std::array<double, 3>> sum;
    for (const NodeLoad& l : loads)
        for (size_t c = 0; c < 3; ++c) sum[l.node][c] += l.f[c];
    return sum;
}
} // namespace

TEST_CASE("pore pressure: the water fills the open cracks it wets and stops at intact rock",
          "[coupling][pore]") {
    const double h = 1e-3, p = 40e6;
    auto rock = block(6, 3, 3, h); // cells i 0..5, j 0..2, k -3..-1 (top layer k = -1)
    // A crack network: open cells (D = 1) carry the water on, partly cracked ones take it and stop
    // it, intact ones stop it; a cracked cell out of the network's reach stays dry.
    const std::map<std::array<int, 3>, double> damage = {
        {{0, 1, -1}, 1.0}, // the wetted source, open
        {{1, 1, -1}, 1.0}, // open: passes it on
        {{2, 1, -1}, 0.5}, // cracked: takes it, stops it
        {{3, 1, -1}, 1.0}, // open but behind the partial crack: dry
        {{1, 1, -2}, 0.3}, // below the open cell: takes it
        {{1, 1, -3}, 1.0}, // below the partial crack: dry
        {{5, 2, -3}, 1.0}, // elsewhere: dry
    };
    for (const auto& [c, d] : damage) setDamage(*rock, {c[0], c[1], c[2]}, d);
    const std::map<std::array<int, 3>, double> expected = {
        {{0, 1, -1}, 1.0}, {{1, 1, -1}, 1.0}, {{2, 1, -1}, 0.5}, {{1, 1, -2}, 0.3}};

    // Wetted: the open source, an intact surface cell (no crack, no water inside), and a second,
    // weaker source on the partial crack (the larger pressure wins there).
    const auto cellAt = [&](int i, int j, int k) { return rock->index->cellIndex({i, j, k}); };
    std::vector<WetCell> wet = {
        {cellAt(0, 1, -1), p}, {cellAt(4, 0, -1), 2 * p}, {cellAt(2, 1, -1), 0.5 * p}};
    PorePressure pore;
    std::vector<NodeLoad> loads;
    pore.loads(*rock, wet, loads);
    REQUIRE(pore.cells() == expected.size());
    for (const WetCell& w : pore.loaded()) {
        const Ijk& c = rock->topology.cellIjk[w.cell];
        INFO("cell " << c.i << " " << c.j << " " << c.k);
        REQUIRE(expected.count({c.i, c.j, c.k}) == 1);
        CHECK(w.pressure == p);
    }
    CHECK(pore.maxEffective() == Approx(p));
    REQUIRE(loads.size() == 8 * expected.size());

    // Each loaded cell pushes its eight nodes away from its centre with D p h^2 / 4 per axis: the
    // pressure D p on its six faces. Oracle from the node positions.
    std::map<uint32_t, std::array<double, 3>> oracle;
    for (const auto& [c, d] : expected) {
        const uint32_t e = cellAt(c[0], c[1], c[2]);
        for (int a = 0; a < 8; ++a) {
            const uint32_t n = rock->topology.cellNodes[8 * size_t(e) + size_t(a)];
            double x[3];
            nodePosition(*rock, n, x);
            for (size_t ax = 0; ax < 3; ++ax) {
                const double centre = (c[ax] + 0.5) * h;
                oracle[n][ax] += d * p * 0.25 * h * h * (x[ax] > centre ? 1.0 : -1.0);
            }
        }
    }
    const auto got = summedLoads(loads);
    REQUIRE(got.size() == oracle.size());
    std::array<double, 3> total{0, 0, 0};
    for (const auto& [n, f] : oracle)
        for (size_t ax = 0; ax < 3; ++ax) {
            INFO("node " << n << " axis " << ax);
            CHECK(got.at(n)[ax] == Approx(f[ax]).margin(1e-9 * p * h * h));
            total[ax] += got.at(n)[ax];
        }
    // Self-equilibrated: the water's push on the rock stays what the wall gives.
    for (size_t ax = 0; ax < 3; ++ax) CHECK(std::abs(total[ax]) < 1e-12 * p * h * h);

    // The same loads in any order of the wetted cells.
    std::vector<NodeLoad> again;
    std::reverse(wet.begin(), wet.end());
    pore.loads(*rock, wet, again);
    REQUIRE(again.size() == loads.size());
    for (size_t k = 0; k < loads.size(); ++k) {
        CHECK(again[k].node == loads[k].node);
        for (int c = 0; c < 3; ++c) CHECK(again[k].f[c] == loads[k].f[c]);
    }

    // Intact rock takes none: with no crack anywhere nothing is loaded.
    for (const auto& [c, d] : damage) setDamage(*rock, {c[0], c[1], c[2]}, 0.0);
    pore.loads(*rock, wet, again);
    CHECK(pore.cells() == 0);
    CHECK(again.size() == loads.size()); // appended nothing
}

TEST_CASE("pore pressure through a fully cracked block acts on the block's outer faces", "[coupling][pore]") {
    // Inside, the cells' face pressures cancel node by node; what is left is the pressure p on the
    // block's boundary: on its x = L face p times the face's area, pointing out.
    const double h = 0.5e-3, p = 25e6;
    const int nx = 5, ny = 4, nz = 3;
    auto rock = block(nx, ny, nz, h);
    for (int i = 0; i < nx; ++i)
        for (int j = 0; j < ny; ++j)
            for (int k = -nz; k < 0; ++k) setDamage(*rock, {i, j, k}, 1.0);
    PorePressure pore;
    std::vector<NodeLoad> loads;
    pore.loads(*rock, {{rock->index->cellIndex({2, 1, -1}), p}}, loads);
    REQUIRE(pore.cells() == size_t(nx * ny * nz));
    double onFace = 0, interior = 0;
    for (const auto& [n, f] : summedLoads(loads)) {
        double x[3];
        nodePosition(*rock, n, x);
        const bool boundary = std::abs(x[0]) < 1e-12 || std::abs(x[0] - nx * h) < 1e-12 ||
                              std::abs(x[1]) < 1e-12 || std::abs(x[1] - ny * h) < 1e-12 ||
                              std::abs(x[2]) < 1e-12 || std::abs(x[2] + nz * h) < 1e-12;
        if (!boundary) interior = std::max({interior, std::abs(f[0]), std::abs(f[1]), std::abs(f[2])});
        if (std::abs(x[0] - nx * h) < 1e-12) onFace += f[0];
    }
    CHECK(interior < 1e-9 * p * h * h);
    CHECK(onFace == Approx(p * (ny * h) * (nz * h)).epsilon(1e-12));
}

TEST_CASE("a water column on a cracking block with pore pressure: momentum still balances",
          "[coupling][pore][momentum]") {
    SceneDesc s;
    s.jet.porePressure = true;
    const JetBlockResult r = runJetOnBlock(s, 60e6, 1e-3, 1.0);
    REQUIRE(r.rockSteps > 10);
    REQUIRE(r.poreCellsMax > 0); // the impact cracked cells that the water then filled
    for (size_t a = 0; a < 3; ++a) {
        INFO("component " << a);
        CHECK(std::abs(r.waterChange[a] + r.impulseToRock[a]) < 1e-12 * r.impulseScale);
        CHECK(std::abs(r.rockChange[a] - r.impulseToRock[a]) < 1e-8 * r.impulseScale);
    }
}

TEST_CASE("pore pressure's work is external work: the energy account of a cracked block it pushes apart",
          "[coupling][pore][energy]") {
    // A cracked free block with water at 10 MPa in its cracks (erosion off): the pore loads push
    // its cells apart. Their work must equal what the rock stores, moves and dissipates. Leapfrog's
    // account is exact for linear steps but lags by half a step where a load starts: the error
    // falls as the work grows.
    const double h = 0.5e-3, p = 10e6;
    auto rock = block(4, 4, 3, h);
    rock->material.erosionCrackStrain = 1e9;
    rock->material.erosionPlasticStrain = 1e9;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = -3; k < 0; ++k) setDamage(*rock, {i, j, k}, 1.0);
    PorePressure pore;
    const std::vector<WetCell> wet = {{rock->index->cellIndex({1, 1, -1}), p}};
    std::vector<NodeLoad> loads;
    const double bound[3] = {1e-2, 1e-4, 1e-4}; // after 40, 120, 280 steps
    for (int stage = 0; stage < 3; ++stage) {
        const int n = 40 * (1 << stage);
        for (int s = 0; s < n; ++s) {
            loads.clear();
            pore.loads(*rock, wet, loads);
            REQUIRE(pore.cells() == 48);
            rock->nodeLoads.clear();
            addNodeLoads(*rock, loads);
            rockStep(*rock);
        }
        updateEnergy(*rock);
        INFO("step " << rock->step << ": work " << rock->energy.externalWork << " J, internal "
                     << rock->energy.internal << " J, kinetic " << rock->energy.kinetic << " J, dissipated "
                     << rock->energy.dissipated() << " J");
        CHECK(rock->energy.externalWork > 0.0);
        CHECK(rock->energy.balanceErrorRel() < bound[stage]);
    }
}

TEST_CASE("pore pressure is capped: a source above the cap takes the cap", "[coupling][pore]") {
    auto rock = block(2, 1, 1, 1e-3);
    setDamage(*rock, {0, 0, -1}, 1.0);
    setDamage(*rock, {1, 0, -1}, 0.5);
    PorePressure pore;
    pore.setCap(60e6);
    std::vector<NodeLoad> loads;
    pore.loads(*rock, {{rock->index->cellIndex({0, 0, -1}), 800e6}}, loads);
    REQUIRE(pore.cells() == 2);
    for (const WetCell& w : pore.loaded()) CHECK(w.pressure == 60e6);
    CHECK(pore.maxEffective() == 60e6);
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
