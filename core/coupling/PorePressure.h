#pragma once
// Pore pressure (DESIGN §2.1, optional, `jet.pore_pressure`): the jet's water enters the cracks of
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
// Flow (setFlow(true), the default of a cut: `jet.pore_flow`). The upper bound above lets the
// pressure into any crack at once and through any length of open crack without loss, so a crack
// that opens anywhere takes the pump's pressure, opens further and takes its neighbours with it:
// in a cut it fractures the whole band. With flow, the water has to get into a crack through the
// crack itself. Each cracked cell holds water at its own pressure p, the state of the model, and
// exchanges it with its face neighbours through the cubic law of flow between parallel plates:
// a crack of opening w (the cell's crack strain times its edge, the crack band's opening) has the
// conductance c = w^3 / (12 mu) across a face (mu the water's viscosity; two cells in series, the
// harmonic mean), and stores S = h^3 / E' per pascal (the opening of a crack of the cell's size
// under its pressure, E' = E / (1 - nu^2)). A wetted cell draws on the water outside through its
// crack's mouth (conductance c to the water's pressure); a cracked cell's face on a void (an
// eroded cell, the air above the rock's top) that is not wetted lets the water out (to zero). So a
// crack fills in about tau = S / c = 12 mu h^3 / (E' w^3): at h = 0.625 mm and E' = 32 GPa, 4e-8 s
// when it is open through (w = 13 um), 1e-4 s at w = 1 um (the pick crosses the cell in 6e-5 s at
// 10 m/s), and a crack only starting to open takes none. The pressures advance by backward Euler
// over the rock's time between two calls (unconditionally stable: the open cells, far faster than
// a step, sit at their steady state). Faces on rock beyond the model's box (other than its top)
// pass nothing.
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

#include <array>
#include <cstdint>
#include <utility>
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
    /// Flow (see above) or the upper bound without loss (the default of the class).
    void setFlow(bool flow) { mFlow = flow; }
    static constexpr double kWaterViscosity = 1.0e-3; ///< Pa s, water at 20 C

    /// Appends the pore-pressure node loads of the cells the water of `wet` reaches to `out` (one
    /// entry per cell node: callers merge them, as addNodeLoads() does). Deterministic: the result
    /// does not depend on the order of `wet`.
    void loads(const RockModel& rock, const std::vector<WetCell>& wet, std::vector<NodeLoad>& out);

    /// Of the last loads(): the cells at pore pressure, and the largest pressure times damage, Pa.
    size_t cells() const { return mReached.size(); }
    double maxEffective() const { return mMaxEffective; }
    /// The cells at pore pressure in the last loads(), with their pressures (ascending cell index).
    std::vector<WetCell> loaded() const;

    /// Of the last loads() with flow: the conjugate-gradient iterations and the cells solved for.
    size_t iterations() const { return mIterations; }
    size_t unknowns() const { return mUnknownCells.size(); }

  private:
    /// The loads with flow: the cracked cells' pressures advanced to rock.time.
    void flow(const RockModel& rock, const std::vector<WetCell>& sources);

    std::vector<double> mPressure;  ///< per rock cell: the pressure reached, < 0 where none
    std::vector<uint32_t> mReached; ///< cells whose mPressure is set, in cell order after loads()
    std::vector<uint32_t> mQueue;
    double mMaxEffective = 0;
    double mCap = 1e300;
    bool mFlow = false;
    // With flow: the cracked cells' pressures of the last call by position (the rock's cells are
    // renumbered when its window moves) and its time; per cell the source pressure (< 0 where
    // none) and the unknown's number (-1 where none); the system's rows.
    std::vector<std::pair<Ijk, double>> mState;
    double mStateTime = 0;
    std::vector<double> mSource;
    std::vector<int32_t> mUnknownOf;
    std::vector<uint32_t> mUnknownCells;
    std::vector<std::array<int32_t, 6>> mNeighbours;
    std::vector<std::array<double, 6>> mConductance;
    std::vector<double> mDiagonal, mRhs;
    const RockModel* mBoxRock = nullptr;
    size_t mBoxCells = 0;
    Ijk mBoxLo{0, 0, 0}, mBoxHi{0, 0, 0};
    size_t mIterations = 0;
};

} // namespace jetpick
