#pragma once
// The jet alone slotting the rock, the scene type "kerf" (docs/theory.md §5.4).
//
// A vertical jet (the scene's jet: pressure, radius, speed coefficient, standoff, water, coupling
// rate) traverses a block of the scene's rock along x at the physical speed `pick.speed_m_per_min`
// times `pick.speed_up`, for `pick.travel_mm`, with no pick. Its water is coupling/JetCut.h's with the
// carrier point on the virgin surface; its surface erosion, coupling/JetErosion.h's, runs on the
// physical clock. The block holds the water's region (coupling/JetCut.h, jetWaterRegion()) at every
// point of the travel and a cell beyond it, and at least x from -4 R to the travel + 4 R, y within
// +-5 R, z from -8 R to 0 (R the jet's radius): the water leaves its region over the rock's surface
// and never falls from the block's edge. The block stands for a half-space: its faces but the top
// carry the scene's rock boundary (rock/Band.h: dashpots, and springs for the rock beyond at
// rock.boundary_spring_depths R).
//
// What it measures: the kerf's profile across the cut (the mean depth of each column of cells over
// the measured stretch, the cells gone and the depth eroded into the top live cell) and from it the
// kerf's depth (the profile's deepest), width (where the profile is deeper than a tenth of that) and
// cross-section; and, as the jet goes, the depth under its axis and the filtered water pressure on
// the cell at the bottom there. The measured stretch is the second half of the travel, short of the
// last 2 R, where the jet still stands: the kerf there is the steady kerf of a jet that has travelled
// past the start.
//
// Units: SI.

#include "coupling/JetCut.h"
#include "rock/RockModel.h"
#include "scene/SceneDesc.h"

#include <memory>
#include <vector>

namespace jetpick {

/// Throws SceneError naming the key when a kerf scene cannot run (no jet, a travel too short for the
/// measured stretch, cells too coarse for the jet, too many cells).
void checkKerfScene(const SceneDesc& scene);

/// One sample of the kerf under the jet's axis as it goes.
struct KerfSample {
    double travel = 0;   ///< m
    double depth = 0;    ///< the kerf's depth under the axis, m
    double pressure = 0; ///< the filtered water pressure on the bottom cell there, Pa
};

struct KerfProfile {
    std::vector<double> y, depth;             ///< column centres across the cut and their mean depths, m
    double maxDepth = 0, width = 0, area = 0; ///< m, m, m^2
    double from = 0, to = 0;                  ///< the measured stretch along x, m
};

class KerfSimulation {
  public:
    explicit KerfSimulation(const SceneDesc& scene);
    void step();
    bool done() const { return mTravel >= mScene.pick.travel; }
    double progress() const { return mTravel / mScene.pick.travel; }
    double travel() const { return mTravel; } ///< m
    double speed() const { return mSpeed; }   ///< simulated traverse speed, m/s
    const RockModel& rock() const { return *mRock; }
    RockModel& rock() { return *mRock; }
    const JetCut& jet() const { return *mJet; }
    const std::vector<KerfSample>& history() const { return mHistory; }
    /// The kerf's depth under the jet's axis now, and the filtered pressure on the bottom cell there.
    KerfSample underAxis() const;
    /// The kerf's profile over the measured stretch (see above).
    KerfProfile profile() const;
    /// The kerf the jet cuts as it passes: the mean and standard deviation (m) of the depth under its
    /// axis over the samples of history() whose travel lies in [from, to], and their count. The final
    /// profile adds what the water running and standing in the kerf erodes behind the jet.
    struct AxisDepth {
        double mean = 0, sd = 0;
        size_t samples = 0;
    };
    AxisDepth axisDepth(double from, double to) const;
    /// The volume removed by the jet: the cells gone and the depth eroded into live cells, m^3.
    double removedVolume() const;
    /// The mean push of the water on the rock over the run, N (along z, downward positive).
    double meanPush() const { return mRock->time > 0 ? mImpulseDown / mRock->time : 0.0; }
    size_t waterSteps() const { return mWaterSteps; }

  private:
    /// Depth of the kerf in the column of cells (i, j): the cells gone from the top and the eroded
    /// depth of the first live one, m.
    double columnDepth(int i, int j) const;

    SceneDesc mScene;
    std::unique_ptr<RockModel> mRock;
    std::unique_ptr<JetCut> mJet;
    double mSpeed = 0, mTravel = 0, mImpulseDown = 0;
    int mTop = 0, mBottom = 0, mJLo = 0, mJHi = 0; ///< k of the top and bottom cells, j range [lo, hi)
    size_t mWaterSteps = 0, mSampleEvery = 1;
    std::vector<KerfSample> mHistory;
};

} // namespace jetpick
