#pragma once
// Pore pressure (docs/theory.md §2.5, optional, `jet.pore_pressure`): the jet's water enters the cracks of
// the rock it wets and pushes their walls apart, the way a water jet fractures rock below its
// compressive strength (hydraulic fracturing).
//
// Where the water goes. The sources are the rock's wetted cells (the cells of the rock's wall with
// water on them) at the mean pressure of that water. A source that is cracked takes its pressure;
// from a cell whose crack is open through (tensile damage D = 1) the water goes on to its six face
// neighbours, and so on: a reached cell with D > 0 takes the pressure, one with D = 1 passes it on,
// an intact one (D = 0) stops it. The pressure is capped (setCap(); in a cut, the jet's stagnation
// pressure). The water loses no pressure on the way (quasi-static, the cracks
// fill at once: at the model's speed-up the flow in the cracks is not resolved, so this is the
// upper bound of the effect). A cell reached from several sources takes the largest pressure.
//
// What it does. Biot's effective stress with the damage as Biot coefficient: the total stress of
// a cell at pore pressure p is sigma' - D p I, where sigma' is the stress of the rock's
// constitutive law (rock/Material.h), which then carries the tension that cracks the cell further.
// The term -D p I of a cube of edge h is the set of node forces D p h^2 / 4 (s_x, s_y, s_z), with
// s = +-1 pointing from the cell's centre to the node: a pressure on the cell's six faces. They sum
// to zero over each cell, so the water's momentum account (coupling/RockWall.h) is untouched, and
// their work counts as external work (rock/RockModel.h, node loads).
//
// Units: SI.

#include "rock/RockModel.h"

#include <cstdint>
#include <vector>

namespace jetpick {

/// A rock cell with water on it, and the water's pressure there, Pa.
struct WetCell {
    uint32_t cell;
    double pressure;
};

class PorePressure {
  public:
    /// The most pressure the water in a crack takes, Pa (the jet's stagnation pressure in a cut:
    /// the wall's transient pressures, the water hammer of an impact, last too short to fill a
    /// crack); unbounded by default.
    void setCap(double cap) { mCap = cap; }

    /// Appends the pore-pressure node loads of the cells the water of `wet` reaches to `out` (one
    /// entry per cell node: callers merge them, as addNodeLoads() does). Deterministic: the result
    /// does not depend on the order of `wet`.
    void loads(const RockModel& rock, const std::vector<WetCell>& wet, std::vector<NodeLoad>& out);

    /// Of the last loads(): the cells at pore pressure, and the largest pressure times damage, Pa.
    size_t cells() const { return mReached.size(); }
    double maxEffective() const { return mMaxEffective; }
    /// The cells at pore pressure in the last loads(), with their pressures (ascending cell index).
    std::vector<WetCell> loaded() const;

  private:
    std::vector<double> mPressure;  ///< per rock cell: the pressure reached, < 0 where none
    std::vector<uint32_t> mReached; ///< cells whose mPressure is set, in cell order after loads()
    std::vector<uint32_t> mQueue;
    double mMaxEffective = 0;
    double mCap = 1e300;
};

} // namespace jetpick
