// Groove geometry, its mesh and files, and the force statistics of a cut.
#include "GrooveMesh.h"
#include "analysis/Chips.h"
#include "analysis/CutAnalysis.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <map>

using namespace jetpick;

TEST_CASE("groove mesh of a box of removed cells is closed, outward and holds the volume", "[groove]") {
    const double h = 1e-3;
    const auto cells = boxCells({0, -4, -6}, {10, 4, 0});
    const TriangleMesh mesh = grooveMesh(cells, h);
    REQUIRE(!mesh.triangles.empty());
    // Closed: every edge is shared by exactly two triangles, in opposite directions.
    std::map<std::pair<uint32_t, uint32_t>, int> edges;
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    for (const auto& [e, n] : edges) {
        CHECK(n == 1);
        CHECK(edges.count({e.second, e.first}) == 1);
    }
    // The isosurface sits on the cell faces and cuts the box's edges and corners: it holds a little
    // less than the box, and the shortfall is an edge effect: relative to the volume it falls as
    // 1 / size^2 (edge length over volume), so doubling the box divides it by about 4.
    const double box = 10 * 8 * 6 * h * h * h;
    const double v1 = mesh.enclosedVolume();
    CHECK(v1 < box);
    CHECK(v1 > 0.95 * box);
    const double v2 = grooveMesh(boxCells({0, -8, -12}, {20, 8, 0}), h).enclosedVolume();
    const double loss1 = 1.0 - v1 / box, loss2 = 1.0 - v2 / (8 * box);
    CHECK(loss1 / loss2 > 3.2);
    CHECK(loss1 / loss2 < 4.8);
}

TEST_CASE("groove PLY and STL read back with meshio", "[groove][io]") {
    const auto dir = test::tempDir("groove");
    const double h = 0.5e-3;
    const TriangleMesh mesh = grooveMesh(boxCells({0, -3, -4}, {8, 3, 0}), h);
    writePly((dir / "g.ply").string(), mesh);
    writeStl((dir / "g.stl").string(), mesh);
    const double volumeMm3 = mesh.enclosedVolume() * 1e9;
    for (const char* name : {"g.ply", "g.stl"}) {
        const std::string cmd =
            fmt::format("/usr/bin/python3 {}/tests/checks/check_mesh.py {} {} {} 1e-4", JETPICK_SOURCE_DIR,
                        (dir / name).string(), mesh.triangles.size(), volumeMm3);
        CHECK(test::shell(cmd) == 0);
    }
    std::filesystem::remove_all(dir);
}

TEST_CASE("groove profile of a known V groove", "[groove]") {
    // Removed cells: at column j the groove is 6 - |j| cells deep, over slices i = 0..19.
    const double h = 1e-3;
    std::vector<Ijk> cells;
    for (int i = 0; i < 20; ++i)
        for (int j = -5; j <= 5; ++j)
            for (int k = -(6 - std::abs(j)); k < 0; ++k) cells.push_back({i, j, k});
    // Slices 5..14 (x centres 5.5 .. 14.5 mm).
    const GrooveProfile g = grooveProfile(cells, h, 5e-3, 15e-3);
    CHECK(g.slices == 10);
    CHECK(g.depth == Approx(6 * h));
    CHECK(g.width == Approx(11 * h));
    CHECK(g.area == Approx(36 * h * h)); // 6 + 2 (5 + 4 + 3 + 2 + 1)
    CHECK(g.volume == Approx(20 * 36 * h * h * h));
    // The profile includes one empty column either side.
    REQUIRE(g.y.size() == 13);
    CHECK(g.y.front() == Approx(-5.5 * h));
    CHECK(g.z[6] == Approx(-6 * h));
    CHECK(g.z.front() == Approx(0.0));
}

TEST_CASE("force statistics of a sawtooth: mean, spread, chips and their peaks", "[groove][force]") {
    // Teeth of length 4 mm rising linearly from 0 to a peak that alternates 100 / 200 N, then
    // dropping to 0: a chip each.
    std::vector<ForceSample> h;
    const double step = 1e-6;
    for (double x = 0; x < 40e-3; x += step) {
        const int tooth = int(x / 4e-3);
        const double peak = tooth % 2 ? 200.0 : 100.0, phase = std::fmod(x, 4e-3) / 4e-3;
        h.push_back({x, x, peak * phase, 0.3 * peak * phase, 0.0});
    }
    const ForceStatistics s = forceStatistics(h, 8e-3, 40e-3 - step, 0.1e-3);
    // Teeth 2..9 in range: four of each peak.
    CHECK(s.cuttingMean == Approx(75.0).epsilon(1e-3));
    CHECK(s.normalMean == Approx(22.5).epsilon(1e-3));
    // Var of a ramp 0..P: P^2 / 3 mean square.
    const double meanSquare = (100.0 * 100.0 + 200.0 * 200.0) / 2.0 / 3.0;
    CHECK(s.cuttingStd == Approx(std::sqrt(meanSquare - 75.0 * 75.0)).epsilon(2e-3));
    // Teeth 2..8 complete a chip inside the range (peaks 100, 200, ..., 100); tooth 9 has not
    // dropped by its end, and the range opens on the fall of tooth 1, which is a valley.
    CHECK(s.loadDrops == 7);
    CHECK(s.loadDropSpacing == Approx(4e-3).epsilon(1e-3));
    // The smoothing (a trailing mean over 0.1 mm) lowers each ramp's top by slope x 0.05 mm.
    CHECK(s.cuttingPeak == Approx((4 * 100.0 + 3 * 200.0) / 7 * (1.0 - 0.05 / 4)).epsilon(1e-3));
    CHECK(s.cuttingMax == Approx(200.0).epsilon(1e-3));
    // The steady start waits for the force to build up: a history that is zero for 10 mm.
    std::vector<ForceSample> late = h;
    for (auto& f : late)
        if (f.travel < 10e-3) f.fc = 0;
    const double from = steadyStart(late, 1e-3, 2e-3);
    CHECK(from > 10e-3);
    CHECK(from < 14e-3);
}

TEST_CASE("chatter after a chip is not a chip", "[groove][force]") {
    // Teeth of 4 mm: a 3 mm ramp from 0 to 300 N, then 1 mm of chatter between 0 and 20 N with a
    // period of 0.2 mm (five rises that each fall below half of their top). Only the teeth are chips.
    std::vector<ForceSample> h;
    const double step = 1e-6, pi = 3.14159265358979;
    for (double x = 0; x < 40e-3; x += step) {
        const double phase = std::fmod(x, 4e-3);
        const double fc =
            phase < 3e-3 ? 300.0 * phase / 3e-3 : 10.0 * (1.0 - std::cos(2.0 * pi * (phase - 3e-3) / 0.2e-3));
        h.push_back({x, x, fc, 0.0, 0.0});
    }
    const ForceStatistics s = forceStatistics(h, 8e-3, 40e-3 - step, 0.01e-3);
    CHECK(s.loadDrops == 8);
    CHECK(s.loadDropSpacing == Approx(4e-3).epsilon(1e-3));
    CHECK(s.cuttingPeak == Approx(300.0).epsilon(2e-3));
}

TEST_CASE("chip statistics: the sieve, events merged, spacing from the releases, the removed share",
          "[chips]") {
    const auto chip = [](double travel, double volume) {
        ChipRecord c;
        c.travel = travel;
        c.volume = volume;
        return c;
    };
    // Chips of 10 at 20, 40, 60 (two pieces 0.5 apart at 40: one event), fines of 1 everywhere, a chip
    // outside the range.
    const std::vector<ChipRecord> chips = {chip(5, 10),   chip(20, 10), chip(21, 1),  chip(40, 10),
                                           chip(40.5, 6), chip(50, 1),  chip(60, 10), chip(90, 10)};
    const ChipStatistics s = chipStatistics(chips, 10, 80, 5, 1.0, 100);
    CHECK(s.fragments == 6);
    CHECK(s.count == 4);
    CHECK(s.events == 3);
    CHECK(s.eventTravel == std::vector<double>{20, 40, 60});
    CHECK(s.meanSpacing == Approx(20.0));
    CHECK(s.meanVolume == Approx(36.0 / 4.0));
    CHECK(s.largestVolume == 10.0);
    CHECK(s.volume == Approx(38.0));
    CHECK(s.chipVolume == Approx(36.0));
    CHECK(s.removedShare == Approx(0.38));
    // One event has no spacing.
    CHECK(chipStatistics(chips, 10, 30, 5, 1.0, 0).meanSpacing == 0.0);
}
