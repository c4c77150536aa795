// Pore pressure: where the water in the cracks goes, what it pushes, its momentum and energy books.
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
    auto rock = test::rockBlock(6, 3, 3, h); // cells i 0..5, j 0..2, k -3..-1 (top layer k = -1)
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
    auto rock = test::rockBlock(nx, ny, nz, h);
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
    auto rock = test::rockBlock(4, 4, 3, h);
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
    auto rock = test::rockBlock(2, 1, 1, 1e-3);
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
