#include "sim/CutReport.h"

namespace jetpick {

CutReport analyseCut(const CutSimulation& cut, double depth, double voxelSize) {
    CutReport r;
    const auto& history = cut.history();
    const double from = steadyStart(history, cut.entryTravel(), depth);
    const double to = history.empty() ? 0.0 : history.back().travel;
    r.force = forceStatistics(history, from, to, 0.5 * voxelSize);
    r.removed = cut.removedCells();
    // Travel t puts the tip at x = start + t: the groove under the steady part.
    const double startX = cut.tip()[0] - to;
    r.groove = grooveProfile(r.removed, voxelSize, startX + from, startX + to);
    r.specificEnergy = r.groove.area > 0 ? r.force.cuttingMean / r.groove.area : 0.0;
    const double sieve = kChipSieveDepths * depth;
    r.chips = chipStatistics(cut.chips(), from, to, sieve * sieve * sieve, kChipEventDepths * depth, 0.0);
    // The share of the removed volume: every fragment of the cut over every cell it removed.
    const ChipStatistics whole = chipStatistics(cut.chips(), 0.0, to, 0.0, 0.0, r.groove.volume);
    r.chips.removedShare = whole.removedShare;
    return r;
}

} // namespace jetpick
