#pragma once
// Uniform cell list for the particle neighbour search (docs/theory.md §4).
//
// Cells have the edge of the kernel support in x and y and a quarter of it in z (`kZBins` per
// support), over the particles' bounding box with two supports of empty cells on every side: the
// first holds wall particles near the fluid (buildOnGrid), the second keeps the neighbour cells of
// any of them inside the grid. Cells are numbered (i, j, k) with k (z) fastest. Once
// the particles are sorted by cell, a particle's neighbours lie in nine contiguous index ranges:
// in each of the 3 x 3 columns around it, the cells from one support below its own to one support
// above (2.25 supports tall instead of the 3 of cubic cells, so a quarter fewer candidates). The
// fine z-order also keeps the particles of a range in height order, so that a group of consecutive
// candidates often all lie outside the support and are skipped together.
//
// build() is a stable counting sort (count, scan, place): `order()[n]` is the old index of the
// particle that goes to place n. After the caller permutes its particles with that order, the
// particles of cell c are [cellStart(c), cellStart(c + 1)).
//
// Thread safety: build() is serial and deterministic; the queries are const.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace jetpick::sph {

class CellList {
  public:
    /// Sorts n particles at (x, y, z) into cells for a support `cellSize` (m). Throws
    /// std::runtime_error when the bounding box would need more than `maxCells` cells.
    void build(const double* x, const double* y, const double* z, size_t n, double cellSize,
               size_t maxCells = size_t(1) << 27);

    /// Sorts n further particles (the wall's) into the cells of `grid`, keeping only those that
    /// can be within one support of a particle of `grid`; order() then lists the kept ones.
    void buildOnGrid(const CellList& grid, const double* x, const double* y, const double* z, size_t n);

    const std::vector<uint32_t>& order() const { return mOrder; }
    /// The cell of each sorted particle (of place n in order()).
    const std::vector<uint32_t>& sortedCell() const { return mSortedCell; }
    size_t cells() const { return mStart.empty() ? 0 : mStart.size() - 1; }
    std::array<int, 3> dims() const { return mDims; }

    /// The cell of a point inside the bounding box the list was built over.
    size_t cellOf(double x, double y, double z) const;

    static constexpr int kZBins = 4;     ///< cells per support along z
    static constexpr int kPadLayers = 2; ///< empty supports around the particles' bounding box

    /// The nine contiguous particle ranges [first, last) (sorted indices) that hold every particle
    /// within one support of a particle in `cell`; empty ranges have first == last.
    std::array<std::array<uint32_t, 2>, 9> neighbourRanges(size_t cell) const {
        std::array<std::array<uint32_t, 2>, 9> r;
        const size_t nz = size_t(mDims[2]), nyz = size_t(mDims[1]) * nz, b = size_t(kZBins);
        int n = 0;
        for (int di = -1; di <= 1; ++di)
            for (int dj = -1; dj <= 1; ++dj) {
                const size_t c = cell + size_t(di) * nyz + size_t(dj) * nz; // wraps, then lands in range
                r[size_t(n++)] = {mStart[c - b], mStart[c + b + 1]};
            }
        return r;
    }

    /// Start of cell c's particles (sorted indices); cellStart(cells()) is the particle count.
    uint32_t cellStart(size_t c) const { return mStart[c]; }

  private:
    /// The cell of a point at least `margin` supports inside the grid's edge; false outside.
    bool rawCell(double x, double y, double z, int margin, size_t& cell) const;
    void countingSort(size_t n);

    std::array<double, 3> mLow{};
    std::array<double, 3> mInvSize{};
    std::array<int, 3> mDims{};
    std::vector<uint32_t> mStart; ///< cells() + 1 entries
    std::vector<uint32_t> mOrder;
    std::vector<uint32_t> mCellOfParticle;
    std::vector<uint32_t> mSortedCell;
};

} // namespace jetpick::sph
