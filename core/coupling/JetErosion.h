#pragma once
// The jet's surface erosion on the physical clock (docs/theory.md §5.4).
//
// A continuous water jet erodes rock as a rate process: the water driven into the pores at the
// wall's pressure tears grains out where it passes a threshold, so the kerf deepens at a rate that
// grows with the pressure above the rock's threshold pressure, for as long as the jet dwells on the
// point (Rehbinder's slotting model). Each exposed cell under water carries an eroded depth e, which
// grows at
//     de/dt = K max(p^ - p_th, 0),    K = rock.jet_erosion_rate, p_th = rock.jet_threshold_MPa,
// on the physical clock: t is the rock's time times the pick's speed-up, whatever the water's clock
// (jet.coupling_rate). p^ is the water's pressure on the cell (the mean over its wall particles with
// water in reach, coupling/RockWall.h), filtered over `filterTime` of water time so that an impact's
// spike does not drive it, and never above the jet's stagnation pressure. Filtered by the exact
// exponential weight 1 - exp(-dt / filterTime), the filter does not depend on how the water's time
// is cut into batches.
//
// Filled pores (poreFill = tau_f > 0, `rock.jet_pore_fill_ms`). The water tears grains out while it
// is being driven into the pores, not once they are full: what drives the erosion is the wall
// pressure above the pores' pressure p_f, which follows p^ on the physical clock,
//     de/dt = K max(p^ - p_f - p_th, 0),    dp_f/dt = (p^ - p_f) / tau_f,
// integrated in closed form over each step (erodedDepth(), filledPores()), so the depth does not
// depend on how the time is cut. Water that stands on a cell stops eroding it after a few tau_f; a
// jet that dwells long erodes a depth that no longer grows with the dwell. The pores of a cell that
// erodes are those of the rock behind it: its live face neighbours take its p_f where theirs is
// lower, so the depth does not restart at each cell (it does not depend on the cell's size).
//
// What the depth does. A cell with depth e has lost e / h of its strength factor (h the cell edge):
// its Drucker-Prager cohesion and tensile strength scale with it (rock/Material.h), so the jet's kerf
// weakens the rock beside and below it before it removes it. At e = h the cell erodes (erodeByJet(),
// rock.eroded_by_jet) and what is left, e - h, goes on inward: to each live face neighbour behind one
// of its exposed faces (the neighbour's depth becomes at least the rest), which then erodes under the
// same water until the wall is rebuilt round it.
//
// The state lives here, keyed by the cells' voxel coordinates, for the cells the water has reached
// and those with a depth: a window's renumbering keeps it (renumber()), a cell that leaves the window
// drops it.
//
// Units: SI.

#include "coupling/PorePressure.h"
#include "rock/RockModel.h"

#include <cstdint>
#include <map>
#include <vector>

namespace jetpick {

struct JetErosionLaw {
    double threshold = 0;  ///< p_th, Pa
    double rate = 0;       ///< K, m/s per Pa (0: no erosion)
    double cap = 1e300;    ///< the most pressure p^ takes: the jet's stagnation pressure, Pa
    double filterTime = 0; ///< of the pressure filter, s of water time (0: none)
    bool weakening = true; ///< a cell keeps 1 - e / h of its strength factor (else all of it until it goes)
    double poreFill = 0;   ///< tau_f, the pores' filling time, physical s (0: they stay dry)
};

/// The depth (m) the law erodes in `time` (physical s) at a constant filtered pressure `pressure`
/// (Pa) over pores at `pore` (Pa) that fill towards it (see JetErosion): K times the integral of
/// max(A exp(-t / tau_f) - p_th, 0), A = pressure - pore, in closed form; with tau_f = 0 the pores
/// stay dry, K max(pressure - p_th, 0) time.
double erodedDepth(const JetErosionLaw& law, double pressure, double pore, double time);
/// The pores' pressure after `time` (physical s) at a constant filtered pressure: pressure - A
/// exp(-time / tau_f) (0 with tau_f = 0).
double filledPores(const JetErosionLaw& law, double pressure, double pore, double time);

/// The fastest the kerf's bottom recedes on the water's clock, m/s: the law's largest rate,
/// K (cap - p_th), times the physical time in one unit of water time, speedUp / couplingRate. The
/// water settles on a receding bottom only while this is small against the jet's speed
/// (docs/decisions/jet-erosion-clock.md).
inline double bedSpeedOnWaterClock(const JetErosionLaw& law, double speedUp, double couplingRate) {
    const double excess = law.cap < 1e300 ? law.cap - law.threshold : 0.0;
    return couplingRate > 0.0 && excess > 0.0 ? law.rate * excess * speedUp / couplingRate : 0.0;
}

class JetErosion {
  public:
    explicit JetErosion(const JetErosionLaw& law) : mLaw(law) {}
    bool enabled() const { return mLaw.rate > 0.0; }
    const JetErosionLaw& law() const { return mLaw; }
    JetErosion(const JetErosion&) = delete;
    JetErosion& operator=(const JetErosion&) = delete;

    /// The water's pressures over `waterTime` (s) of its clock, one per wetted cell (as
    /// RockWall::loads() gives them): every tracked cell's filtered pressure moves towards its
    /// entry's pressure, or towards 0 when it has none.
    void sample(const RockModel& rock, const std::vector<WetCell>& wet, double waterTime);

    /// Advances every tracked cell's depth over `physicalTime` (s) of the physical clock and erodes the
    /// cells that reach the cell edge (see above). Returns the cells eroded.
    size_t advance(RockModel& rock, double physicalTime);

    /// After the rock has been renumbered (a new window): finds the tracked cells again by their voxel
    /// coordinates and drops those no longer live.
    void renumber(const RockModel& rock);

    /// The eroded depth (m) and filtered pressure (Pa) of the cell at `c` (0 when untracked).
    double depth(const Ijk& c) const;
    double pressure(const Ijk& c) const;
    size_t tracked() const { return mState.size(); }
    /// The pores' pressure p_f of the cell at `c` (0 when untracked), Pa.
    double pore(const Ijk& c) const;
    /// A tracked cell: its voxel coordinates, eroded depth (m), filtered pressure and pores' pressure (Pa).
    struct Tracked {
        Ijk ijk;
        double depth, pressure, pore;
    };
    /// Every tracked cell, in the order of their keys.
    std::vector<Tracked> trackedCells() const;
    /// The volume eroded in partial cells (sum of depth times the cell's face), m^3; the whole cells
    /// are rock.erodedByJet.
    double partialVolume(double cellEdge) const;
    /// The largest filtered pressure any cell has had, Pa.
    double pressureMax() const { return mPressureMax; }

  private:
    struct State {
        uint32_t cell = 0;   ///< flat index in the current numbering
        Ijk ijk{};           ///< voxel coordinates
        double pressure = 0; ///< p^, Pa
        double pore = 0;     ///< p_f, Pa
        double depth = 0;    ///< e, m
        float strength = 1;  ///< the cell's strength factor before the jet touched it
    };
    /// The state of cell `cell` at `c`, made when missing (with the cell's strength factor now).
    State& track(const RockModel& rock, uint32_t cell, const Ijk& c);
    /// Sets the cell's strength factor for its depth: its strength before, times 1 - depth / h.
    void weaken(RockModel& rock, const State& s) const;

    JetErosionLaw mLaw;
    std::map<uint64_t, State> mState; ///< by ijkKey(): a fixed order, so runs repeat exactly
    std::vector<uint32_t> mErode;     ///< scratch: the cells reaching the edge in one advance()
    double mPressureMax = 0;
};

} // namespace jetpick
