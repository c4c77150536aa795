#pragma once
// What a cut reports (docs/theory.md §6): the steady part of the force history, its statistics, the mean
// groove cross-section and the specific energy. Pure functions of the recorded history and the
// removed cells.
//
// Steady part: the cut is taken as steady from the first travel, at least one cutting depth past
// the entry, where the mean cutting force over the preceding depth d reaches half the mean force of
// the last half of the cut; it ends at the end of the cut. If that never happens, the steady part
// is the second half.
//
// Load drops: the cutting force is smoothed over `smoothing` of travel; a load drop is a rise to a
// maximum at or above the steady mean force followed by a fall below half of that maximum (what a
// chip breaking off does to the force). Rises that fall back before reaching the mean are wiggles:
// they would otherwise count the near-zero chatter after a big drop. The mean peak force is the
// mean of the drops' maxima (the cutting maximum when no drop completed). The chips themselves
// are counted where they leave the rock (analysis/Chips.h), not here.
//
// Units: SI in, SI out.

#include "analysis/ForceSample.h"
#include "rock/VoxelIndex.h"

#include <vector>

namespace jetpick {

struct ForceStatistics {
    double steadyFrom = 0, steadyTo = 0; ///< travel, m
    double cuttingMean = 0, cuttingStd = 0, cuttingPeak = 0, cuttingMax = 0;
    double normalMean = 0, lateralMean = 0;
    size_t loadDrops = 0;
    double loadDropSpacing = 0;         ///< mean travel between successive drops' maxima, m (0: < 2)
    std::vector<double> loadDropTravel; ///< travel of each drop's maximum, m
};

/// Start of the steady part of a force history (see above), m of travel.
double steadyStart(const std::vector<ForceSample>& history, double entry, double depth);

/// Statistics over [from, to] of travel.
ForceStatistics forceStatistics(const std::vector<ForceSample>& history, double from, double to,
                                double smoothing);

struct GrooveProfile {
    std::vector<double> y, z;    ///< mean bottom of the groove at each cell column centre y (z <= 0), m
    double width = 0, depth = 0; ///< m
    double area = 0;             ///< mean cross-section, m^2
    double volume = 0;           ///< every removed cell, m^3
    size_t slices = 0;           ///< cell slices averaged
};

/// The mean cross-section of the removed cells whose x-centre lies in [xFrom, xTo], voxel h. The
/// width spans the columns whose mean removed depth is at least half a cell.
GrooveProfile grooveProfile(const std::vector<Ijk>& removed, double h, double xFrom, double xTo);

} // namespace jetpick
