// The rock as a wall for the water: which cells and points take part, erosion, and the load.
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
#include <memory>
#include <random>

using namespace jetpick;

namespace {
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

/// A 6 x 6 x 4 column of water over the middle of a 4 x 4 block of 1 mm cells (top at z = 0), coming
/// down at `speed` (m/s), its lowest layer compressed by `squeeze`.
void appendColumn(sph::WcsphFluid& fluid, double speed, double squeeze) {
    for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
            for (int k = 0; k < 4; ++k)
                fluid.particles().append(1.5e-3 + i * 0.2e-3, 1.5e-3 + j * 0.2e-3, (k + 0.6) * 0.2e-3, 0, 0,
                                         -speed, 1000.0 * (1.0 + squeeze * (k == 0)), 0.0);
}

/// A column of appendColumn() at `speed` over a 4 x 4 x 2 block of 1 mm cells and its wall, which
/// `setUp` configures before the first rebuild; the water's rates computed once, `fz` its force on the
/// wall along z.
struct ColumnOnBlock {
    template <class SetUp>
    ColumnOnBlock(double speed, double squeeze, SetUp setUp)
        : fp(fluidParamsFromScene(SceneDesc().water)), fluid(fp), rock(test::rockBlock(4, 4, 2, 1e-3)),
          wall(fp.spacing, fluid.kernel().support()) {
        setUp(wall);
        wall.rebuild(*rock, region, fluid.wall());
        appendColumn(fluid, speed, squeeze);
        fluid.computeRates();
        for (double f : fluid.wallForceZ()) fz += f;
    }
    sph::FluidParams fp;
    sph::WcsphFluid fluid;
    std::unique_ptr<RockModel> rock;
    const Box region{{-1, -1, -1}, {1, 1, 1}};
    RockWall wall;
    double fz = 0;
};

/// Distance of a point inside the block from its outer faces.
double toBlockFaces(double x, double y, double z, double lx, double ly, double lz) {
    return std::min({x, lx - x, y, ly - y, -z, z + lz});
}
} // namespace

TEST_CASE("the wall is the sub-lattice within one support of the block's surface", "[coupling]") {
    const double h = 1e-3, dx = 0.2e-3, reach = 0.48e-3;
    auto rock = test::rockBlock(4, 3, 3, h);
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
    auto rock = test::rockBlock(12, 4, 3, h);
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
    auto rock = test::rockBlock(6, 5, 5, h);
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
        auto rock = test::rockBlock(nx, ny, nz, h);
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
    auto rock = test::rockBlock(4, 4, 2, 1e-3);
    RockWall rw(fp.spacing, fluid.kernel().support());
    rw.rebuild(*rock, {{-1, -1, -1}, {1, 1, 1}}, fluid.wall());
    appendColumn(fluid, 100.0, 0.01);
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

TEST_CASE("the load cap: a cell takes at most the cap over its exposed faces, and the rest later",
          "[coupling][momentum]") {
    // The column of the test above, at 300 m/s: its hammer on the block's top cells is far above a
    // cap of 5 MPa, so the cap holds some of each cell's impulse and hands it on.
    const double h = 1e-3, cap = 5e6, dt = 5e-9;
    ColumnOnBlock column(300.0, 0.05, [&](RockWall& w) { w.setLoadCap(cap); });
    sph::WcsphFluid& fluid = column.fluid;
    auto& rock = column.rock;
    const Box& region = column.region;
    RockWall& rw = column.wall;
    const double fz = column.fz;
    REQUIRE(-fz > 4 * cap * h * h); // more than the cap allows any one cell
    rw.accumulate(fluid, dt);

    // Oracle: per cell, the force of its wall particles and its faces with no live neighbour.
    std::map<uint32_t, std::array<double, 3>> force;
    for (size_t p = 0; p < fluid.wall().size(); ++p) {
        auto& f = force[fluid.wall().owner[p]];
        f[0] += fluid.wallForceX()[p];
        f[1] += fluid.wallForceY()[p];
        f[2] += fluid.wallForceZ()[p];
    }
    const auto exposed = [&](uint32_t e) {
        const Ijk c = rock->topology.cellIjk[e];
        int n = 0;
        for (int a = 0; a < 3; ++a)
            for (int sgn = -1; sgn <= 1; sgn += 2) {
                Ijk nb = c;
                (a == 0 ? nb.i : a == 1 ? nb.j : nb.k) += sgn;
                n += !liveCell(*rock, nb);
            }
        return std::max(1, n);
    };
    double expectHeld = 0, expectDelivered = 0;
    for (const auto& [e, f] : force) {
        const double size = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
        const double most = cap * h * h * exposed(e);
        expectDelivered += std::min(size, most) * (f[2] / std::max(size, 1e-300));
        expectHeld += std::max(0.0, size - most) * dt;
    }
    REQUIRE(expectHeld > 0.0);

    std::vector<NodeLoad> loads;
    double delivered = rw.loads(*rock, dt, loads)[2];
    CHECK(delivered == Approx(expectDelivered).epsilon(1e-9));
    CHECK(rw.held() == Approx(expectHeld).epsilon(1e-9));
    // No cell's load is above the cap: a node's load is an eighth of each of its cells'.
    for (const auto& l : loads) CHECK(std::abs(l.f[2]) <= 8 * 0.125 * cap * h * h * 3 * (1 + 1e-12));

    // A rebuild of the same wall keeps what is held; later batches without water deliver it, at
    // most the cap each, until the impulse the water gave is all the rock's.
    rw.rebuild(*rock, region, fluid.wall());
    CHECK(rw.held() == Approx(expectHeld).epsilon(1e-12));
    rw.rebuild(*rock, region, fluid.wall()); // twice before a loads(): still held
    CHECK(rw.held() == Approx(expectHeld).epsilon(1e-12));
    double impulse = delivered * dt;
    for (int batch = 0; batch < 1000 && rw.held() > 0.0; ++batch) {
        const double f = rw.loads(*rock, dt, loads)[2];
        CHECK(std::abs(f) <= 32 * cap * h * h * 3 * (1 + 1e-12));
        impulse += f * dt;
    }
    CHECK(rw.held() == 0.0);
    CHECK(impulse == Approx(fz * dt).epsilon(1e-9));
    CHECK(rw.withheld() == 0.0);

    // What a cell holds when it leaves the wall goes to the cell behind it, the one the water now
    // presses on; with none there, it is counted as withheld, to the last bit.
    fluid.computeRates();
    rw.accumulate(fluid, dt);
    rw.loads(*rock, dt, loads);
    const double before = rw.held();
    REQUIRE(before > 0.0);
    const uint32_t gone = rock->index->cellIndex({2, 2, -1});
    const uint32_t below = rock->index->cellIndex({2, 2, -2});
    REQUIRE(gone != kNoIndex);
    REQUIRE(below != kNoIndex);
    rock->status[gone] = uint8_t(CellStatus::Eroded);
    rw.rebuild(*rock, region, fluid.wall());
    CHECK(rw.withheld() == 0.0);
    CHECK(rw.held() == Approx(before).epsilon(1e-12));
    rock->status[below] = uint8_t(CellStatus::Eroded); // the block is two cells deep: none behind it
    rw.rebuild(*rock, region, fluid.wall());
    CHECK(rw.withheld() > 0.0);
    CHECK(rw.held() + rw.withheld() == Approx(before).epsilon(1e-12));
}

TEST_CASE("the load filter: a cell's load follows the water's force with the filter's time, and the "
          "impulse is the rock's to the last bit",
          "[coupling][momentum]") {
    // The column of the tests above, one water state, its force given batch after batch: the load of
    // each cell rises as F (1 - exp(-t / tau)) (the oracle of a first-order filter of a step), and
    // once the water stops, what the filter held goes on to the rock until the whole impulse is there.
    const double h = 1e-3, dt = 5e-9, tau = 4e-8;
    ColumnOnBlock column(100.0, 0.01, [&](RockWall& w) { w.setLoadFilter(tau); });
    RockWall& rw = column.wall;
    const double fz = column.fz;
    REQUIRE(fz < 0.0);
    std::vector<NodeLoad> loads;
    double impulse = 0;
    const int rise = 12;
    for (int n = 1; n <= rise; ++n) {
        rw.accumulate(column.fluid, dt);
        const double f = rw.loads(*column.rock, dt, loads)[2];
        CHECK(f == Approx(fz * -std::expm1(-n * dt / tau)).epsilon(1e-9));
        impulse += f * dt;
    }
    // A rebuild keeps the filter's store; without water it drains at the same rate.
    const double store = rw.held();
    rw.rebuild(*column.rock, column.region, column.fluid.wall());
    CHECK(rw.held() == Approx(store).epsilon(1e-12));
    const double last = fz * -std::expm1(-rise * dt / tau);
    const double storeZ = rise * fz * dt - impulse; // what the filter holds, along z
    for (int n = 1; n <= 2000 && rw.held() > 1e-15 * std::abs(fz) * dt; ++n) {
        const double f = rw.loads(*column.rock, dt, loads)[2];
        if (n <= 3)
            CHECK(f ==
                  Approx(storeZ / dt * -std::expm1(-dt / tau) * std::exp(-(n - 1) * dt / tau)).epsilon(1e-9));
        CHECK(std::abs(f) <= std::abs(last) * (1 + 1e-12));
        impulse += f * dt;
    }
    CHECK(impulse == Approx(rise * fz * dt).epsilon(1e-9));
    CHECK(rw.withheld() == 0.0);

    // With the cap as well, no cell takes more than the cap, and the impulse still all arrives.
    RockWall capped(column.fp.spacing, column.fluid.kernel().support());
    capped.setLoadFilter(tau);
    capped.setLoadCap(2e5);
    capped.rebuild(*column.rock, column.region, column.fluid.wall());
    double total = 0;
    for (int n = 1; n <= 20000 && (n <= rise || capped.held() > 1e-15 * std::abs(fz) * dt); ++n) {
        if (n <= rise) capped.accumulate(column.fluid, dt);
        const double f = capped.loads(*column.rock, dt, loads)[2];
        for (const auto& l : loads) CHECK(std::abs(l.f[2]) <= 8 * 0.125 * 2e5 * h * h * 3 * (1 + 1e-12));
        total += f * dt;
    }
    CHECK(capped.cappedLoads() > 0);
    CHECK(total == Approx(rise * fz * dt).epsilon(1e-9));
}
