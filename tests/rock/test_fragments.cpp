// Fragments and their release (rock/Fragments.h): the union-find against a breadth-first oracle on
// the cells' coordinates, a slab cut off by a crack, and the energy books of a release.
#include "rock/Band.h"
#include "rock/Fragments.h"
#include "rock/RockModel.h"
#include "support/TestSupport.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <map>
#include <queue>
#include <random>
#include <set>

using namespace jetpick;

namespace {

/// The rules of rock/Fragments.h, by breadth-first search over coordinates (no topology tables):
/// the cells of every group that moves, as a set of sorted cell lists.
std::set<std::vector<uint32_t>> oracleFragments(const RockModel& m) {
    std::map<uint64_t, uint32_t> at;
    for (size_t e = 0; e < m.numCells; ++e)
        if (m.status[e] == uint8_t(CellStatus::Active)) at[ijkKey(m.topology.cellIjk[e])] = uint32_t(e);
    std::set<uint32_t> heldNodes;
    for (const Dashpot& d : m.dashpots) heldNodes.insert(d.node);
    for (const VelocityBoundary& b : m.velocityBoundaries) heldNodes.insert(b.nodes.begin(), b.nodes.end());
    const auto neighbours = [&](uint32_t e) {
        std::vector<uint32_t> out;
        const Ijk p = m.topology.cellIjk[e];
        const int d[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& o : d) {
            auto it = at.find(ijkKey({p.i + o[0], p.j + o[1], p.k + o[2]}));
            if (it != at.end()) out.push_back(it->second);
        }
        return out;
    };
    const auto isOpen = [&](uint32_t e) { return crackOpen(m, e); };
    const auto isHeld = [&](uint32_t e) {
        for (int a = 0; a < 8; ++a)
            if (heldNodes.count(m.topology.cellNodes[8 * e + a])) return true;
        return false;
    };
    // Breadth-first components of the cells `member` admits.
    const auto components = [&](auto member) {
        std::map<uint32_t, int> comp;
        std::vector<std::vector<uint32_t>> out;
        for (const auto& [key, e0] : at) {
            if (!member(e0) || comp.count(e0)) continue;
            const int c = int(out.size());
            out.emplace_back();
            std::queue<uint32_t> q;
            q.push(e0);
            comp[e0] = c;
            while (!q.empty()) {
                const uint32_t e = q.front();
                q.pop();
                out[size_t(c)].push_back(e);
                for (uint32_t f : neighbours(e))
                    if (member(f) && !comp.count(f)) {
                        comp[f] = c;
                        q.push(f);
                    }
            }
        }
        return std::make_pair(comp, out);
    };
    // The bulk: intact components with a held cell.
    const auto [intactComp, intactGroups] = components([&](uint32_t e) { return !isOpen(e); });
    std::set<uint32_t> bulk;
    for (const auto& g : intactGroups) {
        bool anchored = false;
        for (uint32_t e : g) anchored = anchored || isHeld(e);
        if (anchored) bulk.insert(g.begin(), g.end());
    }
    // Open clusters that a boundary node holds or that touch the bulk stay.
    const auto [openComp, openGroups] = components([&](uint32_t e) { return isOpen(e); });
    std::set<int> keptClusters;
    for (size_t c = 0; c < openGroups.size(); ++c)
        for (uint32_t e : openGroups[c]) {
            bool keep = isHeld(e);
            for (uint32_t f : neighbours(e)) keep = keep || bulk.count(f) > 0;
            if (keep) keptClusters.insert(int(c));
        }
    const auto stays = [&](uint32_t e) {
        return isOpen(e) ? keptClusters.count(openComp.at(e)) > 0 : bulk.count(e) > 0;
    };
    const auto moving = components([&](uint32_t e) { return !stays(e); }).second;
    std::set<std::vector<uint32_t>> out;
    for (auto c : moving) {
        std::sort(c.begin(), c.end());
        out.insert(c);
    }
    return out;
}

std::set<std::vector<uint32_t>> found(const RockModel& m) {
    std::set<std::vector<uint32_t>> out;
    for (const Fragment& f : findFragments(m)) out.insert(f.cells);
    return out;
}

/// A block of cells of edge h with the band's absorbing boundary on all but its top (the sides and
/// bottom held), its top at z = 0.
std::unique_ptr<RockModel> heldBlock(int nx, int ny, int nz, double h) {
    auto m = test::rockBlock(nx, ny, nz, h);
    CutBand band;
    band.lo = {0, 0, -nz};
    band.hi = {nx, ny, 0};
    applyBandBoundary(*m, band, "absorbing", 0.0);
    return m;
}

/// An 8 x 6 x 5 block of cells of edge h whose faces are the real block's: free but for its fixed
/// bottom.
std::unique_ptr<RockModel> freeBlock(double h) {
    const int nx = 8, ny = 6, nz = 5;
    auto m = test::rockBlock(nx, ny, nz, h);
    CutBand band;
    band.lo = {0, 0, -nz};
    band.hi = {nx, ny, 0};
    for (int f = 0; f < 5; ++f) band.blockFace[f] = true;
    applyBandBoundary(*m, band, "absorbing", 0.0);
    return m;
}

} // namespace

TEST_CASE("intact rock held by its boundary has no fragment", "[fragments]") {
    auto m = heldBlock(6, 5, 4, 1e-3);
    CHECK(findFragments(*m).empty());
}

TEST_CASE("a slab above an open crack leaves as one fragment with the crack's cells kept", "[fragments]") {
    // The top layer of a block whose faces are all free but the bottom: a layer of open cells under
    // it, reaching the sides, cuts it off; the open layer lies on the anchored bulk and stays.
    const double h = 1e-3;
    auto m = freeBlock(h);
    std::vector<uint32_t> slab;
    for (size_t e = 0; e < m->numCells; ++e) {
        const Ijk& p = m->topology.cellIjk[e];
        if (p.k == -2) m->crackStrain[e] = m->material.crackStrainFull; // fully open
        if (p.k == -1) slab.push_back(uint32_t(e));
    }
    const std::vector<Fragment> f = findFragments(*m);
    REQUIRE(f.size() == 1);
    CHECK(f[0].intact);
    CHECK(f[0].cells == slab);
    // Half open is not open: nothing leaves.
    for (size_t e = 0; e < m->numCells; ++e)
        if (m->topology.cellIjk[e].k == -2) m->crackStrain[e] = 0.5 * m->material.crackStrainFull;
    CHECK(findFragments(*m).empty());
    // Two open layers: one crack on the bulk, it stays whole; the slab leaves alone.
    for (size_t e = 0; e < m->numCells; ++e) {
        const Ijk& p = m->topology.cellIjk[e];
        if (p.k == -2 || p.k == -3) m->crackStrain[e] = 1.5 * m->material.crackStrainFull;
    }
    const std::vector<Fragment> g = findFragments(*m);
    REQUIRE(g.size() == 1);
    CHECK(g[0].cells == slab);
    // An open cluster that touches neither the bulk nor the boundary leaves with what it touches: an
    // open cell of the slab over an eroded hole in the crack goes with the slab.
    for (size_t e = 0; e < m->numCells; ++e) {
        const Ijk& p = m->topology.cellIjk[e];
        if (p.k == -1 && p.i == 3 && p.j == 2) m->crackStrain[e] = 1.5 * m->material.crackStrainFull;
        if (p.k == -2 && p.i == 3 && p.j == 2) m->status[e] = uint8_t(CellStatus::Eroded);
    }
    const std::vector<Fragment> whole = findFragments(*m);
    REQUIRE(whole.size() == 1);
    CHECK(whole[0].cells == slab);
    CHECK(whole[0].intact);
}

TEST_CASE("fragments agree with a breadth-first oracle on random cracks and gaps", "[fragments]") {
    std::mt19937 rng(GENERATE(1u, 2u, 3u, 4u, 5u, 6u));
    const int nx = 9, ny = 7, nz = 6;
    auto m = heldBlock(nx, ny, nz, 1e-3);
    // The held faces only at the bottom and one side: more of the block can come loose.
    m->dashpots.erase(std::remove_if(m->dashpots.begin(), m->dashpots.end(),
                                     [&](const Dashpot& d) {
                                         const Ijk& p = m->topology.nodeIjk[d.node];
                                         return !(p.k == -nz || p.i == 0);
                                     }),
                      m->dashpots.end());
    const double openShare = std::uniform_real_distribution<double>(0.15, 0.3)(rng);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (size_t e = 0; e < m->numCells; ++e) {
        const double r = u(rng);
        if (r < 0.3)
            m->status[e] = uint8_t(CellStatus::Eroded);
        else if (r < 0.3 + openShare)
            m->crackStrain[e] = m->material.crackStrainFull * (1.0 + u(rng));
        else
            m->crackStrain[e] = 0.98 * m->material.crackStrainFull * u(rng);
    }
    const auto expected = oracleFragments(*m);
    CHECK(found(*m) == expected);
    CHECK(expected.size() > 2); // the draw made several fragments
}

TEST_CASE("a released fragment takes its energy to the chips' book and its nodes' mass",
          "[fragments][energy]") {
    const double h = 1e-3;
    auto m = freeBlock(h);
    // The slab above an open layer moves up as a whole at 1 m/s and is stressed uniformly.
    const double sigma = 2e6, v = 1.0;
    Fragment slab;
    for (size_t e = 0; e < m->numCells; ++e) {
        const Ijk& p = m->topology.cellIjk[e];
        if (p.k == -2) m->crackStrain[e] = m->material.crackStrainFull;
        if (p.k == -1) {
            slab.cells.push_back(uint32_t(e));
            m->sxx[e] = -sigma;
        }
    }
    std::set<uint32_t> slabNodes, lowerNodes;
    for (size_t e = 0; e < m->numCells; ++e)
        for (int a = 0; a < 8; ++a)
            (m->topology.cellIjk[e].k == -1 ? slabNodes : lowerNodes)
                .insert(m->topology.cellNodes[8 * e + a]);
    for (uint32_t n : slabNodes) m->vz[n] = v;
    updateEnergy(*m);
    const double before = m->energy.internal + m->energy.kinetic;
    // Expected: the slab's elastic energy sigma^2 / 2E per volume, and the kinetic energy of an
    // eighth of a cell's mass per cell corner.
    const double volume = double(slab.cells.size()) * h * h * h;
    const double stored = sigma * sigma / (2.0 * m->material.youngs) * volume;
    const double kinetic = 0.5 * (m->cellMass / 8.0) * 8.0 * double(slab.cells.size()) * v * v;
    const Release r = releaseFragment(*m, slab);
    CHECK(r.cells == slab.cells.size());
    CHECK(r.stored == Approx(stored).epsilon(1e-12));
    CHECK(r.kinetic == Approx(kinetic).epsilon(1e-12));
    CHECK(m->energy.chips == Approx(stored + kinetic).epsilon(1e-12));
    CHECK(m->chippedCells == slab.cells.size());
    // The top nodes went with the slab; the nodes it shared with the layer below stay.
    size_t removed = 0;
    for (uint32_t n : slabNodes) {
        if (lowerNodes.count(n))
            CHECK(int(m->nodeCellCount[n]) > 0);
        else {
            CHECK(int(m->nodeCellCount[n]) == 0);
            ++removed;
        }
    }
    CHECK(m->removedNodes == removed);
    updateEnergy(*m);
    // What the rock still holds plus what left closes the books: here the rest was at rest and
    // unstressed except the shared nodes' velocity, which stays with the layer below.
    CHECK(m->energy.internal + m->energy.chips + m->energy.kinetic == Approx(before).epsilon(1e-9));
    CHECK(findFragments(*m).empty());
}
