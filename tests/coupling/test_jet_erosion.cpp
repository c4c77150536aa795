// The jet's surface erosion: the rate law on the physical clock, the threshold and the cap, the
// pressure filter, a cell reaching its edge and the rest going inward, the energy it takes, and the
// state across a window's renumbering.
#include "coupling/JetErosion.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace jetpick;

namespace {
constexpr double h = 1e-3;

JetErosionLaw law(double threshold = 10e6, double rate = 1e-9, double cap = 1e300, double filter = 0.0) {
    JetErosionLaw l;
    l.threshold = threshold;
    l.rate = rate;
    l.cap = cap;
    l.filterTime = filter;
    return l;
}

uint32_t cellAt(const RockModel& rock, const Ijk& c) {
    const uint32_t e = rock.index->cellIndex(c);
    REQUIRE(e != kNoIndex);
    return e;
}
} // namespace

TEST_CASE("jet erosion: the depth grows at K (p - p_th) on the physical clock, however the time is cut",
          "[coupling][jet-erosion]") {
    const Ijk top{1, 1, -1};
    const double p = 40e6, K = 1e-9, pth = 10e6, T = 0.01; // 0.03 m/s: 0.3 mm in T
    for (int pieces : {1, 7, 100}) {
        auto rock = test::rockBlock(4, 4, 4, h);
        JetErosion jet(law(pth, K));
        jet.sample(*rock, {{cellAt(*rock, top), p}}, 1e-6);
        for (int i = 0; i < pieces; ++i) jet.advance(*rock, T / pieces);
        CAPTURE(pieces);
        CHECK(jet.depth(top) == Approx(K * (p - pth) * T).epsilon(1e-12));
        // The cell has lost the eroded share of its strength, and nothing else has changed.
        CHECK(rock->strength[cellAt(*rock, top)] == Approx(1.0 - K * (p - pth) * T / h).epsilon(1e-6));
        CHECK(rock->strength[cellAt(*rock, {1, 1, -2})] == 1.0f);
        CHECK(rock->erodedByJet == 0);
    }
}

TEST_CASE("jet erosion: nothing below the threshold; the pressure is capped at the stagnation pressure",
          "[coupling][jet-erosion]") {
    const Ijk top{1, 1, -1};
    auto rock = test::rockBlock(4, 4, 4, h);
    JetErosion below(law(10e6, 1e-9));
    below.sample(*rock, {{cellAt(*rock, top), 9.9e6}}, 1e-6);
    below.advance(*rock, 1.0);
    CHECK(below.depth(top) == 0.0);
    CHECK(rock->strength[cellAt(*rock, top)] == 1.0f);

    JetErosion capped(law(10e6, 1e-9, 50e6));
    capped.sample(*rock, {{cellAt(*rock, top), 100e6}}, 1e-6);
    CHECK(capped.pressure(top) == 50e6);
    capped.advance(*rock, 0.01);
    CHECK(capped.depth(top) == Approx(1e-9 * 40e6 * 0.01).epsilon(1e-12));
}

TEST_CASE("jet erosion: the pressure filter is exponential in water time, however the batches fall",
          "[coupling][jet-erosion]") {
    const Ijk top{1, 1, -1};
    const double tau = 2e-6, p = 40e6;
    auto rock = test::rockBlock(4, 4, 4, h);
    const uint32_t e = cellAt(*rock, top);
    JetErosion one(law(10e6, 1e-9, 1e300, tau)), many(law(10e6, 1e-9, 1e300, tau));
    one.sample(*rock, {{e, p}}, 3e-6);
    for (int i = 0; i < 30; ++i) many.sample(*rock, {{e, p}}, 1e-7);
    const double expected = p * (1.0 - std::exp(-3e-6 / tau));
    CHECK(one.pressure(top) == Approx(expected).epsilon(1e-12));
    CHECK(many.pressure(top) == Approx(expected).epsilon(1e-12));
    // A water hammer of ten times the pressure for a hundredth of the filter time moves it by a tenth
    // of the pressure; then the water leaves and it decays.
    JetErosion spike(law(10e6, 1e-9, 1e300, tau));
    spike.sample(*rock, {{e, 10 * p}}, tau / 100);
    CHECK(spike.pressure(top) == Approx(10 * p * -std::expm1(-0.01)).epsilon(1e-12));
    spike.sample(*rock, {}, tau);
    CHECK(spike.pressure(top) == Approx(10 * p * -std::expm1(-0.01) * std::exp(-1.0)).epsilon(1e-12));
}

TEST_CASE("jet erosion: a cell at its edge erodes and the rest goes on behind its exposed face",
          "[coupling][jet-erosion]") {
    const Ijk top{1, 1, -1}, below{1, 1, -2}, beside{2, 1, -1};
    auto rock = test::rockBlock(4, 4, 4, h);
    // A stress in the cell that goes: uniaxial, its energy sigma^2 / (2 E) per volume.
    const double s = 5e6;
    rock->sxx[cellAt(*rock, top)] = s;
    JetErosion jet(law(10e6, 1e-9));
    jet.sample(*rock, {{cellAt(*rock, top), 40e6}}, 1e-6);
    const double T = 1.5 * h / (1e-9 * 30e6); // to 1.5 cell edges
    jet.advance(*rock, T);
    CHECK(rock->erodedByJet == 1);
    CHECK(rock->erodedCells == 1);
    CHECK(rock->status[cellAt(*rock, top)] == static_cast<uint8_t>(CellStatus::Eroded));
    CHECK(rock->energy.eroded == Approx(s * s / (2.0 * rock->material.youngs) * h * h * h).epsilon(1e-12));
    // Only the top face was exposed: the half edge left goes down, and the cell below, under the
    // same water, is half gone.
    CHECK(jet.depth(below) == Approx(0.5 * h).epsilon(1e-9));
    CHECK(rock->strength[cellAt(*rock, below)] == Approx(0.5).epsilon(1e-6));
    CHECK(jet.pressure(below) == 40e6);
    CHECK(jet.depth(beside) == 0.0);
    CHECK(rock->strength[cellAt(*rock, beside)] == 1.0f);
    // The water keeps eroding it: another half edge takes it too.
    jet.advance(*rock, T / 3.0);
    CHECK(rock->erodedByJet == 2);
    CHECK(rock->status[cellAt(*rock, below)] == static_cast<uint8_t>(CellStatus::Eroded));
}

TEST_CASE("jet erosion: an edge cell passes its rest inward through each exposed face",
          "[coupling][jet-erosion]") {
    // The corner cell (0, 0, -1) has three exposed faces: -x, -y and +z; its rest goes to (1, 0, -1),
    // (0, 1, -1) and (0, 0, -2).
    auto rock = test::rockBlock(3, 3, 3, h);
    const Ijk corner{0, 0, -1};
    JetErosion jet(law(0.0, 1e-9));
    jet.sample(*rock, {{cellAt(*rock, corner), 10e6}}, 1e-6);
    jet.advance(*rock, 1.25 * h / (1e-9 * 10e6));
    CHECK(rock->erodedByJet == 1);
    for (const Ijk& c : {Ijk{1, 0, -1}, Ijk{0, 1, -1}, Ijk{0, 0, -2}})
        CHECK(jet.depth(c) == Approx(0.25 * h));
    CHECK(jet.depth({1, 1, -1}) == 0.0);
    CHECK(jet.depth({1, 0, -2}) == 0.0);
}

TEST_CASE("jet erosion: the state follows its cells into a new window, and drops those left behind",
          "[coupling][jet-erosion]") {
    auto rock = test::rockBlock(4, 4, 4, h);
    const Ijk keep{2, 1, -1}, leave{0, 1, -1};
    JetErosion jet(law(10e6, 1e-9));
    jet.sample(*rock, {{cellAt(*rock, keep), 40e6}, {cellAt(*rock, leave), 40e6}}, 1e-6);
    jet.advance(*rock, 0.01);
    const double d = jet.depth(keep);
    REQUIRE(d > 0.0);
    // The window moves on by one column: the cells i = 0 go, a column i = 4 comes.
    auto moved = rebuildRockModel(*rock, boxCells({1, 0, -4}, {5, 4, 0}));
    jet.renumber(*moved);
    CHECK(jet.depth(keep) == d);
    CHECK(jet.depth(leave) == 0.0);
    CHECK(jet.tracked() == 1);
    CHECK(moved->strength[cellAt(*moved, keep)] == rock->strength[cellAt(*rock, keep)]);
    jet.advance(*moved, 0.01);
    CHECK(jet.depth(keep) == Approx(2.0 * d).epsilon(1e-12));
}

TEST_CASE("jet erosion: the kerf's bottom recedes at K (cap - p_th) S / f on the water's clock",
          "[coupling][jet-erosion]") {
    // 0.8 mm/s per MPa, 50 MPa above the threshold: 40 mm/s of physical time; 3000 units of physical
    // time in one of water time at S = 300, f = 0.1.
    CHECK(bedSpeedOnWaterClock(law(10e6, 0.8e-9, 60e6), 300.0, 0.1) == Approx(120.0).epsilon(1e-12));
    CHECK(bedSpeedOnWaterClock(law(10e6, 0.8e-9, 60e6), 300.0, 1.0) == Approx(12.0).epsilon(1e-12));
    CHECK(bedSpeedOnWaterClock(law(70e6, 0.8e-9, 60e6), 300.0, 0.1) == 0.0); // the cap below the threshold
    CHECK(bedSpeedOnWaterClock(law(10e6, 0.8e-9), 300.0, 0.1) == 0.0);       // no cap: no bound to give
}

namespace {
/// Oracle: K times the integral over [0, T] of max(A exp(-t / tau) - p_th, 0), by the midpoint rule.
double poreOracle(double K, double A, double pth, double tau, double T) {
    const int n = 200000;
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += std::max(A * std::exp(-(i + 0.5) * T / n / tau) - pth, 0.0);
    return K * sum * T / n;
}

JetErosionLaw poreLaw(double threshold, double rate, double fill) {
    JetErosionLaw l = law(threshold, rate);
    l.poreFill = fill;
    return l;
}
} // namespace

TEST_CASE(
    "jet erosion with filling pores: the drive is the pressure above the pores', however the time is cut",
    "[coupling][jet-erosion]") {
    const Ijk top{1, 1, -1};
    const double p = 40e6, K = 1e-9, pth = 10e6, tau = 5e-3;
    for (const double T : {2e-3, 1e-2}) { // inside and past t* = tau ln(p / p_th) = 6.9 ms
        for (int pieces : {1, 7, 100}) {
            auto rock = test::rockBlock(4, 4, 4, h);
            JetErosion jet(poreLaw(pth, K, tau));
            jet.sample(*rock, {{cellAt(*rock, top), p}}, 1e-6);
            for (int i = 0; i < pieces; ++i) jet.advance(*rock, T / pieces);
            CAPTURE(T, pieces);
            CHECK(jet.depth(top) == Approx(poreOracle(K, p, pth, tau, T)).epsilon(1e-8));
            CHECK(jet.pore(top) == Approx(p * -std::expm1(-T / tau)).epsilon(1e-12));
        }
    }
    // Standing water: the pores fill and the depth stops at K tau (p - p_th (1 + ln(p / p_th))).
    auto rock = test::rockBlock(4, 4, 4, h);
    JetErosion jet(poreLaw(pth, K, tau));
    jet.sample(*rock, {{cellAt(*rock, top), p}}, 1e-6);
    jet.advance(*rock, 0.2);
    const double full = K * tau * (p - pth * (1.0 + std::log(p / pth)));
    CHECK(jet.depth(top) == Approx(full).epsilon(1e-12));
    jet.advance(*rock, 1.0);
    CHECK(jet.depth(top) == Approx(full).epsilon(1e-12));
    // The water leaves: the filtered pressure falls to nothing, the pores drain, and water that comes
    // back drives the erosion again.
    jet.sample(*rock, {}, 1.0);
    CHECK(jet.pressure(top) == 0.0);
    jet.advance(*rock, tau);
    CHECK(jet.pore(top) == Approx(p * std::exp(-1.0)).epsilon(1e-6));
    jet.advance(*rock, 0.2);
    CHECK(jet.pore(top) < 1e-9 * p);
    jet.sample(*rock, {{cellAt(*rock, top), p}}, 1e-6);
    jet.advance(*rock, 0.2);
    CHECK(jet.depth(top) == Approx(2.0 * full).epsilon(1e-6));
}

TEST_CASE(
    "jet erosion with filling pores: a cell that goes hands its pores on, so a standing jet's depth does "
    "not depend on the cell size",
    "[coupling][jet-erosion]") {
    // A standing pressure on one column: the depth it erodes, the cells gone and the partial one,
    // tends to the standing-water closed form at cells of 1 mm and of 0.5 mm alike.
    const double p = 40e6, K = 1e-8, pth = 10e6, tau = 0.02;
    const double full = K * tau * (p - pth * (1.0 + std::log(p / pth))); // 3.2 mm
    for (const double edge : {1e-3, 0.5e-3}) {
        const int n = int(std::lround(8e-3 / edge));
        auto rock = test::rockBlock(3, 3, n, edge);
        JetErosion jet(poreLaw(pth, K, tau));
        const Ijk top{1, 1, -1};
        jet.sample(*rock, {{cellAt(*rock, top), p}}, 1e-6);
        int step = 0;
        for (; step < 2000 && rock->erodedByJet == 0; ++step) jet.advance(*rock, 1e-4);
        // The first cell gone: the cells beside it and below it took its pores.
        REQUIRE(rock->erodedByJet == 1);
        CHECK(jet.pore({0, 1, -1}) > 0.0);
        CHECK(jet.pore({0, 1, -1}) == jet.pore({1, 1, -2}));
        CHECK(jet.pore({1, 2, -1}) == jet.pore({1, 1, -2}));
        for (; step < 2000; ++step) jet.advance(*rock, 1e-4);
        double partial = 0;
        for (const auto& c : jet.trackedCells())
            if (c.ijk.i == 1 && c.ijk.j == 1) partial += c.depth;
        const double depth = double(rock->erodedByJet) * edge + partial;
        CAPTURE(edge, rock->erodedByJet);
        REQUIRE(rock->erodedByJet >= 2);
        CHECK(depth == Approx(full).epsilon(1e-6));
    }
}
