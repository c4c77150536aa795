#pragma once
// The rock's exposed surface as a wall for the water, and the water's load on the rock
// (docs/theory.md §5, the coupling).
//
// Wall particles fill the live cells on a sub-lattice of the cell, n = round(h / dx) points a
// side, keeping the points within `reach` (one kernel support) of the rock's surface: the nearest
// absent or eroded cell, edges and corners included, searched ceil(reach / h) cells around. The
// water then sees the solid one support deep, as the Adami walls of sph/Fluid.h want, also where
// the support is longer than a cell. Only cells inside `region` take part. Each wall
// particle belongs to its cell; it moves with the cell (mean displacement and velocity of the
// cell's nodes). The water's force on a cell's particles goes to the cell's eight nodes in equal
// parts, so what the water loses the rock gains, to round-off.
//
// When cells erode, rebuild(): the wall follows at once and the water flows into the new space.
//
// Units: SI.

#include "coupling/PorePressure.h"
#include "rock/RockModel.h"
#include "sph/Fluid.h"

#include <array>
#include <unordered_map>
#include <vector>

namespace jetpick {

struct Box {
    std::array<double, 3> lo{}, hi{};
    bool contains(const std::array<double, 3>& p) const {
        return p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1] && p[2] >= lo[2] &&
               p[2] <= hi[2];
    }
};

/// Whether the point (x, y, z) (m) is in a live cell of the rock: the solid behind the rock's wall
/// (sph::WcsphFluid::setSolid). Safe to call from several threads.
bool inIntactRock(const RockModel& rock, double x, double y, double z);
/// Whether the cell at `c` exists and is live.
bool liveCell(const RockModel& rock, const Ijk& c);

class RockWall {
  public:
    /// Wall particles for water of particle spacing `spacing` and kernel support `reach`, m.
    RockWall(double spacing, double reach) : mSpacing(spacing), mReach(reach) {}

    /// Refills `wall` from the rock's live cells with a free face inside `region`; the rock's wall
    /// particles are the first size() entries.
    void rebuild(const RockModel& rock, const Box& region, sph::WallParticles& wall);
    /// Whether every live cell the last rebuild() read (the cells with wall particles and their
    /// neighbours within reach) is still live: if so, a rebuild over the same region gives the same
    /// wall, and erosion elsewhere needs none. The rock must not have been renumbered since.
    bool intact(const RockModel& rock) const;
    /// Moves the rock's wall particles with their cells (after a rock step).
    void follow(const RockModel& rock, sph::WallParticles& wall) const;

    /// Whether accumulate() also gathers the water's pressure on each cell (for the pore pressure,
    /// coupling/PorePressure.h); off by default. Set it before the first rebuild(), which sizes it.
    void trackPressure(bool on) { mTrackPressure = on; }
    /// The most pressure the water's load puts on a cell, Pa (a cut: the jet's stagnation pressure;
    /// unbounded by default). The force on a cell is then at most this times its exposed area,
    /// h^2 per face with no live neighbour (at least one face's). The impulse above that is held in
    /// the cell's account and delivered by the next loads(), and a rebuild() keeps it by the cell's
    /// voxel coordinates; a cell that leaves the wall hands what it holds to the live cell behind it
    /// along the impulse's largest component when that one is in the wall, or else it is counted in
    /// withheld(). Why:
    /// the SPH water's impacts reach ten to twenty times the stagnation pressure on a cell (the
    /// weakly compressible water's hammer, particle by particle); a continuous jet puts at most
    /// its stagnation pressure on the rock as a continuum, and the grain-scale work of its
    /// transients is the erosion law's (coupling/JetErosion.h, docs/decisions/jet-load-cap.md).
    void setLoadCap(double pressure) { mCap = pressure; }
    double loadCap() const { return mCap; }
    /// The water's load on the rock filtered over `time` (s of the water's clock; 0, the default: no
    /// filter). Each cell's impulse, what the water gave and what the cell still holds, is a store
    /// that loads() delivers at the rate store / time (the exact share 1 - exp(-duration / time) over
    /// a batch): a first-order filter of the water's force on the cell whose store is the held
    /// impulse above, so that the rock gets the water's whole impulse, later, but a load that
    /// fluctuates faster than `time` only as its mean. Why: the rock's cracking and plasticity have
    /// no time in them and follow a load's extremes, so the SPH water's fluctuations from particle to
    /// particle crack the rock more the more of the water's time there is per physical time
    /// (docs/decisions/jet-load-filter.md).
    void setLoadFilter(double time) { mFilter = time; }
    double loadFilter() const { return mFilter; }
    /// The impulse held back by the cap or the filter that never reached the rock (its cell left the
    /// wall with no cell behind it in the wall), N s.
    double withheld() const { return mWithheld; }
    /// The impulse held back by the cap and the filter now, to be delivered, N s.
    double held() const;
    /// Over all loads(): the impulse delivered to the rock (the cells' |force| times the duration),
    /// N s; the loads of a cell, and those at the cap.
    double delivered() const { return mDelivered; }
    size_t cellLoads() const { return mCellLoads; }
    size_t cappedLoads() const { return mCappedLoads; }

    /// Adds the wall particles' forces (N) times dt (s) to the impulse per cell (and, tracking the
    /// pressure, the positive pressures of its wall particles in the water's reach times dt).
    void accumulate(const sph::WcsphFluid& fluid, double dt);
    /// The mean force over `duration` (s) of what accumulate() gathered (and what the cap held
    /// before), as node loads (N) on the cells' nodes, each cell's at most the cap allows; clears the
    /// impulses but what the cap holds. Returns the total force, N. With `wet` (and the pressure
    /// tracked), also the cells the water touched and the mean pressure of the water on them (the
    /// time mean over their wall particles while those had water in reach), Pa.
    std::array<double, 3> loads(const RockModel& rock, double duration, std::vector<NodeLoad>& out,
                                std::vector<WetCell>* wet = nullptr);

    size_t cells() const { return mCells.size(); }
    size_t size() const { return mSlot.size(); }

  private:
    double mSpacing, mReach;
    std::vector<uint32_t> mCells;                ///< rock cells with wall particles
    std::vector<std::array<double, 3>> mOffset;  ///< of each wall particle from its cell's origin, m
    std::vector<uint32_t> mSlot;                 ///< of each wall particle: its cell in mCells
    std::vector<std::array<double, 3>> mImpulse; ///< per entry of mCells, N s
    std::vector<uint8_t> mFaces;                 ///< per entry of mCells: its faces with no live neighbour
    double mCap = 0;                             ///< the load cap, Pa (0: none)
    double mFilter = 0;                          ///< the load filter's time, s (0: none)
    double mWithheld = 0;                        ///< see withheld(), N s
    double mDelivered = 0;                       ///< see delivered(), N s
    size_t mCellLoads = 0, mCappedLoads = 0;
    /// What the cap held at the last loads(), by the cell's ijkKey(): a rebuild() hands it on.
    std::vector<std::pair<uint64_t, std::array<double, 3>>> mHeld;
    bool mTrackPressure = false;
    std::vector<double> mPressureTime, mWetTime; ///< per entry of mCells: sum of p dt (Pa s), of dt (s)
    std::vector<uint32_t> mWatched;              ///< the live cells the last rebuild read
    std::vector<uint32_t> mNodeSlot;             ///< scratch of loads(): per rock node, its load
    /// The points of a cell kept for each mask of absent neighbours (one layer), for voxel mMaskVoxel.
    std::unordered_map<uint32_t, std::vector<uint32_t>> mPointsOfMask;
    double mMaskVoxel = 0;
};

} // namespace jetpick
