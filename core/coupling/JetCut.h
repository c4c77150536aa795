#pragma once
// The water jet in a cut: SPH water from a nozzle fixed to the pick, the rock's exposed surface as
// its wall, and the water's load on the rock (docs/theory.md §5).
//
// Coupling in time. The water needs a step about ten times shorter than the rock's. For every rock
// step of dt the water owes f dt of its own time (f = `jet.coupling_rate`) and takes steps while it
// owes any. Owing several steps' worth, the last step lands on the rock's step, so the two clocks
// meet exactly; owing less (f well below 1, where f dt is about one water step), it takes whole
// stable steps and runs ahead of f times the rock's clock by less than one step, and a rock step
// in which it owes nothing takes none. The rock carries the mean force of the last water steps
// until the next ones, filtered per cell over 4 R / c of the water's time (jet.load_filter,
// coupling/RockWall.h):
//   f = 1    both run on one clock: the impulse the water loses is the one the rock gains (later,
//            through the filter);
//   f < 1    the water runs on a slower clock. The free jet is quasi-steady in the pick's frame,
//            so it is carried along with the pick by (1 - f) of each rock step's travel (`jet.carry
//            = "jet"`: the water moving along the jet's axis at kFreeJet of its speed or more,
//            relative to the pick); the water that has met the rock lies or runs in the rock's
//            frame and is not (carrying it too, `jet.carry = "all"`, pushes the kerf's water
//            along with the jet into a cushion under it: docs/decisions/jet-erosion-clock.md). The
//            rock sees the jet's mean force all the time; what the water gives up per unit of its
//            time is then f of what the rock receives.
// Exposure under the pick speed-up: at every speed-up and coupling rate the rock sees the jet's
// full force, and its laws have no time in them; but the rock's dynamics do: the damage the jet's
// load does to a point grows with the rock's time under it (cracked cells opening, eroding, the
// next layer taking the load), which nothing scales (docs/decisions/jet-exposure.md). The jet's
// surface erosion (coupling/JetErosion.h) runs on the physical clock instead: each rock step
// advances it by the step times the speed-up, fed by the wall pressures of the water's batches.
//
// The pick is a wall for the water as well (coupling/PickWall.h): the water's force on it is part
// of the pick force. The nozzle's thrust is not: the pump, not the pick, accelerates the water.
//
// Units: SI.

#include "coupling/JetErosion.h"
#include "coupling/JetLayout.h"
#include "coupling/PickWall.h"
#include "coupling/RockWall.h"
#include "sph/Fluid.h"
#include "sph/Nozzle.h"

#include <array>
#include <memory>
#include <string>

namespace jetpick {

struct JetStepReport {
    std::array<double, 3> forceOnRock{};   ///< mean force of the water on the rock over the step, N
    std::array<double, 3> forceOnPick{};   ///< mean force of the water on the pick over the step, N
    std::array<double, 3> forceOnNozzle{}; ///< mean force of the water on the nozzle's buffer, N
    size_t particles = 0, waterSteps = 0;
};

/// The box where the jet's water lives, relative to the tip, for a cut of depth `depth`: the water
/// outside it is removed, and the rock inside it is the water's wall. It holds the impact point with
/// `kJetRegion` all round, the nozzle, and the groove behind the tip.
Box jetWaterRegion(const JetLayout& layout, double depth);

/// Half-size of the water's region around the aim point, m.
constexpr double kJetRegion = 8e-3;

/// The test for spray that cannot touch a solid again (WaterRemovals::escaped).
struct EscapeTest {
    Vec3 tip{}, pickVelocity{};         ///< the pick's tip (m) and velocity (m/s)
    Box region;                         ///< the water's region, relative to the tip
    double clear = 0;                   ///< the height (m) above which no rock is within `margin`
    double rise = 0;                    ///< the least rise speed relative to the pick, m/s
    double pressure = 0;                ///< the most pressure, Pa
    double margin = 0;                  ///< the least distance kept from the pick's bounding cone, m
    const PickGeometry* pick = nullptr; ///< null: no pick (a kerf scene)
    const sph::WaterEos* eos = nullptr;
    const sph::Nozzle* nozzle = nullptr; ///< its buffer is never spray (may be null)
};

/// Flags in `escaped` (resized to the particles) the particles that are higher than `clear`, rise
/// faster than `rise` relative to the pick, are at a pressure below `pressure`, are not in the
/// nozzle's buffer, and whose straight path in the pick's frame (at their velocity relative to
/// the pick) leaves the region without coming within `margin` of the pick's bounding cone
/// (PickGeometry::segmentMayReach()). Returns how many.
size_t escapedSpray(const sph::ParticleSet& p, const EscapeTest& test, std::vector<uint8_t>& escaped);

/// The water particles a cut has removed, by rule (JetCut::removed()): each rule flags particles and
/// erases them (sph::ParticleSet::eraseWhere()), and every particle the nozzle made is either live
/// or counted here once.
struct WaterRemovals {
    /// Out of the region of interest (jetWaterRegion(), moving with the pick).
    size_t outside = 0;
    /// Settled into a slow film: slower than 2 % of the free jet, farther than 4 mm from the aim point.
    size_t settled = 0;
    /// Put in the rock by the pick's push: caught between the two.
    size_t squeezed = 0;
    /// Compressed far beyond any impact of this jet (denser than behind a shock at four times the
    /// free jet's speed, JetCut::compressedDensity()): water trapped in a closing gap the cells
    /// cannot resolve, on its way to the Grueneisen form's pole (D = 0 at 2.15 rho0), where its
    /// pressure and sound speed diverge.
    size_t compressed = 0;
    /// Packed tighter than resolved water can be (sph::WcsphFluid::removeOverpacked()): pushed
    /// together in a closing gap by the stops, the carry and the pick's push.
    size_t overpacked = 0;
    /// Spray that has left every solid for good (escapedSpray()): rising clear of the rock, free
    /// of pressure, on a path that leaves the region clear of the pick.
    size_t escaped = 0;

    size_t total() const { return outside + settled + squeezed + compressed + overpacked + escaped; }
};

class JetCut {
  public:
    /// For the scene's jet (mode != "none") on a pick whose tip starts at `tip`; in a "kerf" scene
    /// the jet alone, carried by a point of the virgin surface that starts at `tip` (no pick wall, no
    /// push ahead of a pick, no water on a pick).
    JetCut(const SceneDesc& scene, const Vec3& tip);
    JetCut(const JetCut&) = delete; // the water's solid test refers to this object
    JetCut& operator=(const JetCut&) = delete;

    /// Advances the water over one rock step of the rock's dt with the pick moving at `pickVelocity`
    /// (m/s) from tip position `tip`, and merges its load into rock.nodeLoads (one load per node;
    /// the caller clears them once per rock step, before the pick's and the water's loads are added).
    /// `rockChanged` says that the rock's cells were renumbered (a new window) since the last call.
    /// The phases, in order: the walls (when the water steps), the pick's push, the water's steps,
    /// the load, the carry, the removal of stray water, the leak counts.
    JetStepReport step(RockModel& rock, const Vec3& tip, const Vec3& pickVelocity, bool rockChanged);

    const JetLayout& layout() const { return mLayout; }
    const sph::WcsphFluid& fluid() const { return *mFluid; }
    sph::WcsphFluid& fluid() { return *mFluid; }
    size_t peakParticles() const { return mPeak; }
    size_t wallParticles() const { return mFluid->wall().size(); }
    size_t pickWallParticles() const { return mPickWall.size(); }
    /// The most water particles found deeper than one spacing inside the pick's steel (sampled
    /// every 16 rock steps): water that went through the pick's wall.
    size_t particlesInPickMax() const { return mInPickMax; }
    /// The most water particles found inside intact rock (a live cell among 26 live ones, outside the
    /// pick's outline), sampled likewise: water that went through the rock's wall.
    size_t particlesInRockMax() const { return mInRockMax; }
    /// The particles removed so far, by rule.
    const WaterRemovals& removed() const { return mRemoved; }
    double compressedDensity() const { return mCompressedDensity; } ///< kg/m^3
    /// The largest water density of any step, before the removal above, kg/m^3.
    double densityMax() const { return mDensityMax; }
    /// Particles stopped at the wall of the rock or the pick (sph/Fluid.h): spray that the walls'
    /// pressure did not hold.
    size_t stoppedAtWall() const { return mFluid->stoppedAtWall(); }
    /// Particles the pick's face pushed ahead of it as it moved (PickWall::pushOut()).
    size_t pushedByPick() const { return mPushedByPick; }
    size_t emitted() const { return mEmitted; } ///< particles the nozzle made, the buffer's included
    double waterTime() const { return mWaterTime; }
    /// Mean exit speed over the water's time so far, m/s (below the free jet's under back pressure).
    double meanExitSpeed() const { return mWaterTime > 0.0 ? mSpeedTime / mWaterTime : mLayout.speed; }
    size_t waterSteps() const { return mWaterSteps; }
    /// Sum over the water's steps of the live particles: the work the SPH kernel did.
    double particleSteps() const { return mParticleSteps; }
    /// With `jet.pore_pressure`: the most cells at pore pressure in one water batch, the largest
    /// damage times pressure there (Pa), and the mean number of cells over the batches.
    size_t poreCellsMax() const { return mPoreCellsMax; }
    double poreEffectiveMax() const { return mPoreEffectiveMax; }
    /// The jet's surface erosion (its law, the cells it tracks, its partial cells' volume).
    const JetErosion& erosion() const { return mErosion; }
    /// The rock's wall for the water, with its load cap's books (RockWall::setLoadCap()).
    const RockWall& rockWall() const { return mWall; }
    double poreCellsMean() const { return mBatches ? double(mPoreCellSum) / double(mBatches) : 0.0; }

  private:
    /// Phase 1: the rock's wall rebuilt or followed, the pick's wall placed, the rock's top.
    void placeWalls(const RockModel& rock, const Vec3& tip, const Vec3& pickVelocity, bool rockChanged);
    /// Phase 2: the water at the pick's face goes ahead of it; what lands in the rock is squeezed
    /// out of the closing gap (WaterRemovals::squeezed).
    void pushAheadOfPick(const RockModel& rock, const Vec3& tip, const Vec3& pickVelocity);
    /// Phase 3: water steps until the clock is paid, then their mean load is held (mLoad, mLoads).
    /// Returns the number of water steps taken.
    size_t runWater(const RockModel& rock, const Vec3& pickVelocity);
    /// Phase 5: the rest of the rock step's travel carries the water field along with the pick.
    void carryWithPick(double rockDt, const Vec3& pickVelocity);
    /// Phase 6: water out of the region, settled water and escaped spray are removed.
    void removeStray(const Vec3& tip, const Vec3& pickVelocity);
    /// Phase 7 (every 16th step): the water inside the pick's steel and inside intact rock.
    void countLeaks(const RockModel& rock, const Vec3& tip);
    void rebuildWall(const RockModel& rock, const Vec3& tip);
    /// Removes the water denser than compressedDensity() (WaterRemovals::compressed).
    void removeCompressed();
    /// Removes the spray that cannot touch a solid again (WaterRemovals::escaped): escapedSpray()
    /// with `clear` a support and a spacing over the rock's highest wall particle and the virgin
    /// surface, the rise kEscapeRise of the free jet's speed, the pressure kEscapePressure of its
    /// stagnation pressure, and the margin a support and a spacing.
    void removeEscaped(const Vec3& tip, const Vec3& pickVelocity);
    /// The message of a collapsed water step: the step, the fastest particle, where it is.
    std::string collapseReport() const;
    Box waterRegion() const { return jetWaterRegion(mLayout, mPick ? mScene.pick.depth : 0.0); }

    SceneDesc mScene;
    JetLayout mLayout;
    std::unique_ptr<sph::WcsphFluid> mFluid;
    std::unique_ptr<sph::Nozzle> mNozzle;
    RockWall mWall;
    PickWall mPickWall;
    bool mPore = false;     ///< jet.pore_pressure
    bool mPick = true;      ///< false in a "kerf" scene: the jet alone, mPickWall the default (no pick)
    bool mCarryAll = false; ///< jet.carry = "all": every particle is carried, not the free jet alone
    PorePressure mPorePressure;
    JetErosion mErosion;       ///< the jet's surface erosion on the physical clock
    std::vector<WetCell> mWet; ///< scratch: the wetted cells of a water batch
    size_t mPoreCellsMax = 0, mPoreCellSum = 0, mBatches = 0;
    double mPoreEffectiveMax = 0;
    double mRate = 1.0;
    size_t mEroded = ~size_t(0);
    double mWallTipX = -1e30;
    double mParticleSteps = 0;
    size_t mPeak = 0, mWaterSteps = 0, mInPickMax = 0, mInRockMax = 0, mCalls = 0, mEmitted = 0,
           mPushedByPick = 0;
    WaterRemovals mRemoved;
    double mRockTop = 0; ///< the highest rock wall particle's z plus half a spacing, m (at least 0)
    double mCompressedDensity = 0, mDensityMax = 0;
    std::vector<uint8_t> mFlags;   ///< scratch: particles to remove
    std::vector<uint32_t> mPushed; ///< scratch: the particles the pick pushed in this step
    double mWaterTime = 0;
    const RockModel* mRock = nullptr; ///< the rock and tip of the current step, for the solid test
    Vec3 mTip{0.0, 0.0, 0.0};
    double mBackPressure = 0, mBackPressureTime = 1e-6, mSpeedTime = 0;
    double mOwed = 0;             ///< water time owed to the rock's clock, s (negative: the water is ahead)
    double mLastStable = 0;       ///< the water's last stable step, s
    double mJetStep = 0;          ///< the free jet's stable step, s: the scale of a collapse
    JetStepReport mLoad;          ///< the mean load of the last water steps, held between them
    std::vector<NodeLoad> mLoads; ///< its node loads
};

} // namespace jetpick
