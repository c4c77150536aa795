#pragma once
// The groove surface: the boundary of the removed cells, meshed with OpenVDB's volume-to-mesh, and
// its PLY and STL writers.

#include "rock/VoxelIndex.h"

#include <array>
#include <string>
#include <vector>

namespace jetpick {

struct TriangleMesh {
    std::vector<std::array<float, 3>> points;       ///< m
    std::vector<std::array<uint32_t, 3>> triangles; ///< counter-clockwise seen from outside
    /// Volume enclosed (divergence theorem), m^3; positive when the triangles face outwards.
    double enclosedVolume() const;
};

/// The surface between removed and intact cells (cells of edge h; cell (i, j, k) spans
/// [i h, (i + 1) h] etc.), as the 0.5 isosurface of the removed cells' indicator. Normals point out
/// of the removed region (into the rock).
TriangleMesh grooveMesh(const std::vector<Ijk>& removed, double h);

/// ASCII PLY (vertex x y z in mm, face lists). Throws IoError.
void writePly(const std::string& path, const TriangleMesh& mesh);
/// Binary STL (mm). Throws IoError.
void writeStl(const std::string& path, const TriangleMesh& mesh);

} // namespace jetpick
