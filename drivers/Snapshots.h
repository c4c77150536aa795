#pragma once
// The VTK series a run writes as it goes (output.vtk_snapshots): the rock's cells and, with a jet, its
// water particles at the same time, under vtk/, listed in rock.pvd (parts 0 and 1).

#include "coupling/JetCut.h"
#include "rock/RockModel.h"

#include <string>
#include <utility>
#include <vector>

namespace jetpick::driver {

class SnapshotSeries {
  public:
    /// `count` snapshots over the run into `out`/vtk (0: none; makes the folder otherwise).
    SnapshotSeries(std::string out, int count);
    /// Writes a snapshot when the run's progress (0..1) has reached the next of the series.
    void maybe(double progress, const RockModel& rock, const JetCut* jet);
    /// Writes one now (the run's last state).
    void write(const RockModel& rock, const JetCut* jet);
    bool enabled() const { return mCount > 0; }
    double seconds() const { return mSeconds; } ///< wall time spent writing, s

  private:
    std::string mOut;
    int mCount = 0, mNext = 0;
    std::vector<std::pair<double, std::string>> mPvd;
    std::vector<int> mParts;
    double mSeconds = 0;
};

} // namespace jetpick::driver
