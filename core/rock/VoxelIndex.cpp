#include "rock/VoxelIndex.h"

#include "rock/Hex.h"

#include <algorithm>
#include <openvdb/openvdb.h>
#include <stdexcept>

namespace jetpick {

struct VoxelIndex::Impl {
    openvdb::Int32Grid::Ptr cells;
    openvdb::Int32Grid::Ptr nodes;
};

namespace {
openvdb::Coord toCoord(const Ijk& c) {
    return openvdb::Coord(c.i, c.j, c.k);
}

bool columnOrder(const Ijk& a, const Ijk& b) {
    if (a.i != b.i) return a.i < b.i;
    if (a.j != b.j) return a.j < b.j;
    return a.k < b.k;
}

/// Lists the grid's active voxels in (i, j, k) order into `ijk` and stores each one's rank as its
/// value.
void numberInColumnOrder(openvdb::Int32Grid& grid, std::vector<Ijk>& ijk) {
    ijk.clear();
    ijk.reserve(grid.activeVoxelCount());
    for (auto it = grid.tree().cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        ijk.push_back({c.x(), c.y(), c.z()});
    }
    std::sort(ijk.begin(), ijk.end(), columnOrder);
    auto acc = grid.getAccessor();
    for (size_t n = 0; n < ijk.size(); ++n) acc.setValueOnly(toCoord(ijk[n]), static_cast<int32_t>(n));
}

/// Vertical runs of cells, each with the nodes of its four vertical edges.
void buildCellRuns(RockTopology& topo) {
    const size_t nc = topo.cellIjk.size();
    topo.cellRuns.clear();
    for (size_t e = 0; e < nc;) {
        const Ijk& c = topo.cellIjk[e];
        size_t end = e + 1;
        while (end < nc && topo.cellIjk[end].i == c.i && topo.cellIjk[end].j == c.j &&
               topo.cellIjk[end].k == c.k + int32_t(end - e))
            ++end;
        CellRun run;
        run.first = static_cast<uint32_t>(e);
        run.length = static_cast<uint32_t>(end - e);
        for (int col = 0; col < 4; ++col) run.nodeBase[col] = topo.cellNodes[hex::kNodes * e + col];
        topo.cellRuns.push_back(run);
        e = end;
    }
}

/// Segments of nodes whose cell columns are each full or empty around them, and the indexed rest.
void buildNodeSegments(RockTopology& topo) {
    const size_t nn = topo.nodeIjk.size(), nc = topo.cellIjk.size();
    const auto cell = [&](size_t n, int slot) { return topo.nodeCells[hex::kNodes * n + slot]; };
    const auto regular = [&](size_t n) {
        for (int col = 0; col < 4; ++col)
            if ((cell(n, col) == nc) != (cell(n, col + 4) == nc)) return false;
        return true;
    };
    topo.nodeSegments.clear();
    size_t longest = 0;
    for (size_t n = 0; n < nn;) {
        if (!regular(n)) {
            NodeSegment loose;
            loose.first = static_cast<uint32_t>(n);
            loose.length = 1;
            loose.indexed = true;
            loose.layers = 0;
            for (int slot = 0; slot < hex::kNodes; ++slot)
                if (cell(n, slot) != nc) loose.layers |= uint8_t(slot < 4 ? 1 : 2);
            topo.nodeSegments.push_back(loose);
            ++n;
            continue;
        }
        const Ijk& p = topo.nodeIjk[n];
        size_t end = n + 1;
        const auto sameColumns = [&](size_t m) {
            for (int col = 0; col < 4; ++col)
                if ((cell(m, col) == nc) != (cell(n, col) == nc)) return false;
            return true;
        };
        while (end < nn && topo.nodeIjk[end].i == p.i && topo.nodeIjk[end].j == p.j &&
               topo.nodeIjk[end].k == p.k + int32_t(end - n) && regular(end) && sameColumns(end))
            ++end;
        NodeSegment seg;
        seg.first = static_cast<uint32_t>(n);
        seg.length = static_cast<uint32_t>(end - n);
        for (int col = 0; col < 4; ++col)
            seg.cellBase[col] = cell(n, col) == nc ? uint32_t(nc + 1) : cell(n, col);
        topo.nodeSegments.push_back(seg);
        longest = std::max(longest, end - n);
        n = end;
    }
    // The dummy cell, then the zero cells a segment reads for an empty column (its cells below
    // and above: length + 1 of them).
    topo.numPadCells = 1 + longest + 1;
}
} // namespace

VoxelIndex::VoxelIndex(const std::vector<Ijk>& cells, RockTopology& topo) : mImpl(std::make_unique<Impl>()) {
    openvdb::initialize(); // registers grid types; idempotent and guarded by OpenVDB's own lock
    mImpl->cells = openvdb::Int32Grid::create(-1);
    mImpl->nodes = openvdb::Int32Grid::create(-1);
    {
        auto cellAcc = mImpl->cells->getAccessor();
        auto nodeAcc = mImpl->nodes->getAccessor();
        for (const Ijk& c : cells) {
            cellAcc.setValueOn(toCoord(c), 0);
            for (int a = 0; a < hex::kNodes; ++a)
                nodeAcc.setValueOn(openvdb::Coord(c.i + hex::offX(a), c.j + hex::offY(a), c.k + hex::offZ(a)),
                                   0);
        }
    }
    const auto numCells = mImpl->cells->activeVoxelCount();
    const auto numNodes = mImpl->nodes->activeVoxelCount();
    if (numCells >= static_cast<openvdb::Index64>(kNoIndex) ||
        numNodes >= static_cast<openvdb::Index64>(kNoIndex))
        throw std::length_error("rock: too many cells for 32-bit indices");

    // Number cells and nodes in (i, j, k) order: the columns the solver runs along are then
    // consecutive, and the neighbouring columns near in memory.
    numberInColumnOrder(*mImpl->cells, topo.cellIjk);
    numberInColumnOrder(*mImpl->nodes, topo.nodeIjk);

    const size_t nc = topo.cellIjk.size(), nn = topo.nodeIjk.size();
    topo.cellNodes.assign(nc * hex::kNodes, 0);
    topo.nodeCells.assign(nn * hex::kNodes, static_cast<uint32_t>(nc));
    auto nodeAcc = mImpl->nodes->getConstAccessor();
    auto cellAcc = mImpl->cells->getConstAccessor();
    for (size_t e = 0; e < nc; ++e) {
        const Ijk& c = topo.cellIjk[e];
        for (int a = 0; a < hex::kNodes; ++a) {
            const int32_t n =
                nodeAcc.getValue(openvdb::Coord(c.i + hex::offX(a), c.j + hex::offY(a), c.k + hex::offZ(a)));
            topo.cellNodes[e * hex::kNodes + a] = static_cast<uint32_t>(n);
        }
    }
    for (size_t n = 0; n < nn; ++n) {
        const Ijk& p = topo.nodeIjk[n];
        for (int s = 0; s < hex::kNodes; ++s) {
            const openvdb::Coord c(p.i + hex::offX(s) - 1, p.j + hex::offY(s) - 1, p.k + hex::offZ(s) - 1);
            int32_t e;
            if (cellAcc.probeValue(c, e)) topo.nodeCells[n * hex::kNodes + s] = static_cast<uint32_t>(e);
        }
    }
    buildCellRuns(topo);
    buildNodeSegments(topo);
}

VoxelIndex::~VoxelIndex() = default;

std::vector<Ijk> boxCells(const Ijk& lo, const Ijk& hi) {
    std::vector<Ijk> cells;
    if (hi.i <= lo.i || hi.j <= lo.j || hi.k <= lo.k) return cells;
    cells.reserve(size_t(hi.i - lo.i) * size_t(hi.j - lo.j) * size_t(hi.k - lo.k));
    for (int i = lo.i; i < hi.i; ++i)
        for (int j = lo.j; j < hi.j; ++j)
            for (int k = lo.k; k < hi.k; ++k) cells.push_back({i, j, k});
    return cells;
}

uint32_t VoxelIndex::cellIndex(const Ijk& c) const {
    int32_t v;
    return mImpl->cells->tree().probeValue(toCoord(c), v) ? static_cast<uint32_t>(v) : kNoIndex;
}

uint32_t VoxelIndex::nodeIndex(const Ijk& n) const {
    int32_t v;
    return mImpl->nodes->tree().probeValue(toCoord(n), v) ? static_cast<uint32_t>(v) : kNoIndex;
}

size_t VoxelIndex::memoryBytes() const {
    return static_cast<size_t>(mImpl->cells->memUsage() + mImpl->nodes->memUsage());
}

} // namespace jetpick
