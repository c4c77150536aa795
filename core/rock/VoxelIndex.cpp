#include "rock/VoxelIndex.h"

#include "rock/Hex.h"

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

    // Number cells and nodes in the grids' own (leaf-by-leaf) order: neighbours in space are
    // then mostly neighbours in memory.
    topo.cellIjk.clear();
    topo.cellIjk.reserve(numCells);
    int32_t next = 0;
    for (auto it = mImpl->cells->tree().beginValueOn(); it; ++it) {
        it.setValue(next++);
        const openvdb::Coord c = it.getCoord();
        topo.cellIjk.push_back({c.x(), c.y(), c.z()});
    }
    topo.nodeIjk.clear();
    topo.nodeIjk.reserve(numNodes);
    next = 0;
    for (auto it = mImpl->nodes->tree().beginValueOn(); it; ++it) {
        it.setValue(next++);
        const openvdb::Coord c = it.getCoord();
        topo.nodeIjk.push_back({c.x(), c.y(), c.z()});
    }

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
