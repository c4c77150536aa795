#pragma once
// The active band of a linear cut: only the cells a cut at depth d along x can reach exist, not the
// whole experimental block (docs/theory.md §2.1). Its faces are either faces of the real block (free
// surfaces; the bottom rests on the rig and is fixed) or truncation faces inside the block, which get
// the scene's boundary: Lysmer dashpots (absorbing) or fixed nodes.
//
// Geometry: the virgin surface is z = 0, rock below; the pick enters the block at its x = 0 face
// and cuts along the block's centre line y = 0. Units: SI.

#include "rock/RockModel.h"

#include <array>
#include <string>
#include <unordered_map>
#include <vector>

namespace jetpick {

/// No defaults: a cut's comes from its scene (sim/Cut.cpp).
struct BandSpec {
    double voxelSize = 0;   ///< cell edge h, m
    double depth = 0;       ///< cutting depth d, m
    double travel = 0;      ///< length of the cut, m
    double bandDepths = 0;  ///< margin around the cut, in cutting depths
    double blockLength = 0; ///< m
    double blockWidth = 0;  ///< m
    double blockHeight = 0; ///< m
    /// A box (m, in the band's frame) the band must cover as well, clipped to the block: where a
    /// jet's water reaches the rock beside, ahead of or below the cut's margin. Unused unless
    /// coverHi > coverLo along every axis.
    std::array<double, 3> coverLo{}, coverHi{};
};

/// Cell index box [lo, hi) and which of its faces are real block faces.
struct CutBand {
    Ijk lo, hi;
    /// Per face: 0 -x, 1 +x, 2 -y, 3 +y, 4 -z (bottom), 5 +z (top): true when it is a face of the
    /// real block. The top is always the free surface.
    bool blockFace[6] = {};
};

/// The band for a cut: x from the entry face to the end of the cut plus the margin, |y| up to the
/// margin, z from the surface down to the cut depth plus the margin, grown to hold the spec's cover
/// box; all clipped to the block.
CutBand cutBand(const BandSpec& spec);

/// The cells of the band.
std::vector<Ijk> bandCells(const CutBand& band);

/// Boundary of the band on `rock`: `kind` "absorbing" puts Lysmer dashpots (rho c_p normal,
/// rho c_s tangential, times the node's share of the face) on the truncation faces, "fixed" fixes
/// their nodes. With `springDistance` R > 0 the absorbing faces also get the springs of a
/// viscous-spring boundary (Liu et al. 2006): k = alpha G A / R with alpha = 4/3 normal and 2/3
/// tangential, the static stiffness of the rock beyond a face at distance R from the load. A spring
/// starts unloaded at the node's current displacement.
/// A bottom that is the real block's bottom is fixed (the block rests on the rig).
/// Replaces any boundary conditions set before.
void applyBandBoundary(RockModel& rock, const CutBand& band, const std::string& kind,
                       double springDistance = 0.0);

/// The springs of a window's faces as they stand before the window moves: each by its node's
/// coordinate (ijkKey()), and the energy they store, J.
struct WindowSprings {
    std::unordered_map<uint64_t, Dashpot> byNode;
    double stored = 0;
};
WindowSprings windowSprings(const RockModel& rock);

/// The boundary of a window that moved (`rock` rebuilt by rebuildRockModel() from the window whose
/// springs were `before`): applyBandBoundary(), and the springs on nodes that stay on a face keep
/// their rest positions. The energy books follow: what the springs stored before leaves with the
/// window (from energy.springs to energy.frozen), and what the springs that stay store comes back.
void moveBandBoundary(RockModel& rock, const CutBand& band, const std::string& kind, double springDistance,
                      const WindowSprings& before);

} // namespace jetpick
