#pragma once
// What a finished cut reports: the steady part of its force history and the statistics over it,
// the removed cells, the mean groove under the steady part and the specific energy
// (analysis/CutAnalysis.h holds the pure functions; this reads them off a CutSimulation).

#include "analysis/Chips.h"
#include "analysis/CutAnalysis.h"
#include "sim/Cut.h"

#include <vector>

namespace jetpick {

/// Everything a finished cut reports: its steady part, force statistics (smoothed over half a
/// cell), the removed cells, the mean groove under the steady part and the specific energy.
struct CutReport {
    ForceStatistics force;
    std::vector<Ijk> removed;
    GrooveProfile groove;
    double specificEnergy = 0; ///< mean cutting force over the mean groove area, J/m^3
    /// The chips released over the steady part (sieve kChipSieveDepths d, events kChipEventDepths d
    /// apart); their share of the removed volume over the whole cut.
    ChipStatistics chips;
};
CutReport analyseCut(const CutSimulation& cut, double depth, double voxelSize);

} // namespace jetpick
