#pragma once
// Sparse voxel topology of the rock on OpenVDB grids, and the flat index tables built from it.
//
// OpenVDB holds which cells exist and maps a cell or node coordinate to its flat index; the hot
// loops never touch it. This header does not include OpenVDB (it is slow to compile): the grids
// live behind a pointer to an implementation.
//
// Thread safety: lookups are read-only and may be called from several threads.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace jetpick {

/// Integer cell or node coordinate (voxel units). Node (i, j, k) sits at (i h, j h, k h).
struct Ijk {
    int32_t i = 0, j = 0, k = 0;
    bool operator==(const Ijk& o) const { return i == o.i && j == o.j && k == o.k; }
};

constexpr uint32_t kNoIndex = 0xffffffffu;

/// A 64-bit key of a coordinate with |i|, |j|, |k| below 2^20 (21 bits each), for hashing and sorting.
inline uint64_t ijkKey(const Ijk& c) {
    const auto u = [](int32_t v) {
        return static_cast<uint64_t>(static_cast<uint32_t>(v + (1 << 20))) & 0x1fffffu;
    };
    return (u(c.i) << 42) | (u(c.j) << 21) | u(c.k);
}

/// Every cell of the box lo <= (i, j, k) < hi, k fastest.
std::vector<Ijk> boxCells(const Ijk& lo, const Ijk& hi);

/// Cells (i, j, k0 .. k0 + length - 1) at the consecutive indices first .. first + length - 1, and
/// the nodes on their four vertical edges: edge c = dx + 2 dy holds node (i + dx, j + dy, k0 + r) at
/// index nodeBase[c] + r for r = 0 .. length.
struct CellRun {
    uint32_t first = 0, length = 0;
    uint32_t nodeBase[4] = {};
};

/// Nodes (i, j, k0 .. k0 + length - 1) at the consecutive indices first .. first + length - 1 whose
/// four cell columns c = sx + 2 sy (cells at i - 1 + sx, j - 1 + sy) either hold both the cell below
/// and the cell above every node or neither: node r's cell below is cellBase[c] + r and its cell
/// above cellBase[c] + r + 1. A column without cells has cellBase = the first zero pad cell
/// (RockTopology::numPadCells). A node at the end of a column (a cell below but none above, or the
/// reverse) is a segment of its own with `indexed` set: its cells come from nodeCells, from the
/// layers it has cells in (bit 0: the cells below it, slots 0-3; bit 1: those above, slots 4-7),
/// so that the top and the bottom of a column read four cells, not eight.
struct NodeSegment {
    uint32_t first = 0, length = 0;
    uint32_t cellBase[4] = {};
    bool indexed = false;
    uint8_t layers = 3;
};

/// Flat topology built from a set of cells. Cells and nodes are numbered in (i, j, k) order, k
/// fastest, so a vertical column of cells or nodes sits at consecutive indices: the solver's loops
/// run along such columns with unit-stride loads.
struct RockTopology {
    std::vector<Ijk> cellIjk;        ///< per cell
    std::vector<Ijk> nodeIjk;        ///< per node
    std::vector<uint32_t> cellNodes; ///< 8 per cell, local node a = ix + 2 iy + 4 iz
    /// 8 per node: slot s = sx + 2 sy + 4 sz holds the cell at node + (sx - 1, sy - 1, sz - 1),
    /// in which this node is local node 7 - s; numCells marks "no cell" (a zero dummy cell).
    std::vector<uint32_t> nodeCells;
    std::vector<CellRun> cellRuns;         ///< every cell once, in index order
    std::vector<NodeSegment> nodeSegments; ///< every node once, in index order
    /// Cell arrays carry this many zero cells after the last one (the first is the dummy of
    /// nodeCells): enough for the longest node segment to read a missing column as zeros.
    size_t numPadCells = 1;
};

class VoxelIndex {
  public:
    /// Builds the cell and node grids from `cells` (duplicates allowed) and fills `topology`.
    VoxelIndex(const std::vector<Ijk>& cells, RockTopology& topology);
    ~VoxelIndex();
    VoxelIndex(const VoxelIndex&) = delete;
    VoxelIndex& operator=(const VoxelIndex&) = delete;

    /// Flat index of the cell at `c`, or kNoIndex.
    uint32_t cellIndex(const Ijk& c) const;
    /// Flat index of the node at `n`, or kNoIndex.
    uint32_t nodeIndex(const Ijk& n) const;
    /// Bytes held by the OpenVDB grids.
    size_t memoryBytes() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace jetpick
