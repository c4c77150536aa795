#pragma once
// Weakly compressible SPH water (docs/theory.md §4).
//
// Per particle i, summing over neighbours j (gather, so no atomics and no dependence on the thread
// count), with x_ij = x_i - x_j, v_ij = v_i - v_j, grad_i W_ij = x_ij F_ij (Kernel.h) and one mass m:
//   continuity (Monaghan 1992) with delta-SPH density diffusion (Molteni & Colagrossi 2009):
//     drho_i/dt = m sum_j v_ij . x_ij F_ij + 2 delta h C sum_j V_j (rho_j - rho_i) (-F_ij),
//   momentum with Monaghan's artificial viscosity Pi_ij (Monaghan 1992):
//     dv_i/dt  = -m sum_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) x_ij F_ij,
//     Pi_ij = (-alpha cbar mu_ij + beta mu_ij^2) <1/rho>_ij when v_ij . x_ij < 0, else 0,
//     with <1/rho>_ij = (1/rho_i + 1/rho_j)/2 (Monaghan's 1/rhobar to (drho/rho)^2, < 1e-3 in water),
//     mu_ij = h v_ij . x_ij / (r^2 + 0.01 h^2),
//   energy (only when the EOS needs it):
//     de_i/dt  = m/2 sum_j (p_i/rho_i^2 + p_j/rho_j^2 + Pi_ij) v_ij . x_ij F_ij
//              + m sum_w (p_i/rho_i^2 + p_w/rho_w^2) v_iw . x_iw F_iw   (wall particles w).
//   A water pair's work is shared by its two particles; a wall pair's goes to the water particle
//   alone, since the wall has no energy: the water's kinetic plus internal energy then changes by
//   the wall's force times the wall's velocity only, zero at a wall at rest. (With the half for a
//   wall pair too, half the compression work at a wall was lost, and a particle stopped at a wall
//   and pushed off it again gained energy at each bounce: a spray particle trapped under the pick
//   ran away to 4e6 m/s and the water's step to 1e-12 s.)
// The pair forces are antisymmetric, so the water's momentum changes only by external forces, to
// round-off.
//
// Precision: the pairs (water-water and water-wall, and the walls' sums) are evaluated in single
// precision, twice the lanes of a double register (sph/PairLanes.h), from float copies of the
// inputs (positions less the first water particle's, density less rho0). Each term then carries
// a few float epsilons of its size (tested against a direct double evaluation: the rates and the
// walls' forces to 1.4 epsilons of the sums of their terms' magnitudes, the kernel's slope
// counted, a wall's Shepard pressure to 10). A pair's force term is the same float computation
// from both sides, exactly negated, and the terms are summed in double, so the momentum keeps to
// double round-off; the wall pairs' density and energy rates are summed in double too, so that
// the walls' culling changes only round-off.
//
// Density does not fall below 0.9 rho0 (spray; the pressure sits at the cavitation floor from
// rho0 (1 - 4e-5) on). A floor at the cavitation density itself would ratchet: density noise could
// then only rise, and the film on a plate pushed 6 % harder than the jet's momentum.
//
// Time step: cfl * min(h / (s + |v|max), sqrt(h / |a|max)), s the larger of the largest sound speed
// and the EOS's shock speed at |v|max. Integration: symplectic Euler (v, then x with the new v).
//
// Walls are layers of boundary particles that fill the solid to at least one support below its
// surface (Adami, Hu & Adams 2012): each takes the Shepard average of the water pressure around
// it, p_w = sum_f p_f W_wf / sum_f W_wf, and the density that gives that pressure, and enters the
// water's continuity and momentum sums like a water particle at the wall's velocity (no density
// diffusion across the wall, and no artificial viscosity: the wall is free-slip). Each wall particle sums the
// same pair terms from its side, so the force on it is exactly the opposite of what it exerts on the water;
// its `owner` (a rock cell, a plate) collects the force.
//
// The solids behind the walls (setSolid()): a particle that a step would carry from outside into a
// solid stops at the wall instead. It keeps its position plus the nearest wall particle's motion
// over the step and takes that particle's velocity, and that particle takes the opposite impulse
// (its force over the step), so momentum is kept to round-off; the kinetic energy lost in the
// wall's frame leaves the water as heat of the stops (stopHeat()), counted but not put into the
// particles' internal energy: through the Grueneisen term it raised the pressure of the particle
// stopped, which pushed back harder into the wall and was stopped again, a runaway that collapsed
// the step (docs/decisions/stops-heat.md). The pressure of the walls stops
// the water; this stops spray, whose pressure is at the cavitation floor and which nothing else
// would hold back (stoppedAtWall() counts them). Where no wall particle is within reach, the
// solid has no wall to take the impulse and the particle moves on.
//
// A step is: computeRates(); external forces add to the accelerations; advance(dt). The wall
// forces of a step are complete after advance().
// computeRates() sorts the particles by cell first, so indices are valid from one computeRates()
// to the next. Wall particles keep their order.
//
// Units: SI.

#include "sph/CellList.h"
#include "sph/Eos.h"
#include "sph/Kernel.h"
#include "sph/Particles.h"

#include <algorithm>
#include <array>
#include <functional>
#include <vector>

namespace jetpick::sph {

/// Boundary particles of solid walls; positions in m, velocities in m/s.
struct WallParticles {
    std::vector<double> x, y, z, vx, vy, vz;
    std::vector<uint32_t> owner; ///< who receives the particle's force (caller's numbering)
    /// Changes whenever particles are added or removed (moving them in place does not change it).
    uint64_t version = 0;

    size_t size() const { return x.size(); }
    void clear() {
        for (auto* f : {&x, &y, &z, &vx, &vy, &vz}) f->clear();
        owner.clear();
        ++version;
    }
    /// Keeps the first n particles.
    void truncate(size_t n) {
        for (auto* f : {&x, &y, &z, &vx, &vy, &vz}) f->resize(std::min(n, f->size()));
        owner.resize(std::min(n, owner.size()));
        ++version;
    }
    void append(double px, double py, double pz, uint32_t who, double ux = 0, double uy = 0, double uz = 0) {
        ++version;
        x.push_back(px);
        y.push_back(py);
        z.push_back(pz);
        vx.push_back(ux);
        vy.push_back(uy);
        vz.push_back(uz);
        owner.push_back(who);
    }
};

/// The water's settings. No defaults but the quadratic viscosity's (no scene key): the scene's are the
/// only ones (fluidParamsFromScene(), convert/FromScene.h).
struct FluidParams {
    double spacing = 0;        ///< initial particle spacing dx, m (sets the mass rho0 dx^3)
    double smoothingRatio = 0; ///< h / dx, -
    KernelKind kernel = KernelKind::WendlandC2;
    double alpha = 0;  ///< artificial viscosity, linear term, -
    double beta = 0.0; ///< artificial viscosity, quadratic term, -
    double delta = 0;  ///< delta-SPH diffusion coefficient, -
    double cfl = 0;    ///< time step factor, -
    /// Only the wall particles near the water take part (activeWalls()); off: all of them. The
    /// results are the same to round-off (the lanes the pairs fall into change), so this is a
    /// switch for tests.
    bool wallCulling = true;
    WaterEos eos;
};

/// Sums over the water, for conservation checks and the energy account.
struct FluidTotals {
    std::array<double, 3> momentum{}; ///< kg m/s
    double kinetic = 0;               ///< J
    double internal = 0;              ///< J (m e summed)
    double stopHeat = 0;              ///< J, the kinetic energy the stops took so far (stopHeat())
};

class WcsphFluid {
  public:
    explicit WcsphFluid(const FluidParams& params);

    const FluidParams& params() const { return mParams; }
    const Kernel& kernel() const { return mKernel; }
    double mass() const { return mMass; } ///< of every particle, kg

    ParticleSet& particles() { return mParticles; }
    const ParticleSet& particles() const { return mParticles; }

    /// The walls; the caller may replace them between steps. Wall particles moved in place other
    /// than at their velocity through advance() must be declared with moved().
    WallParticles& wall() { return mWall; }
    const WallParticles& wall() const { return mWall; }

    /// Declares that, outside advance(), the water was moved by at most `distance` (m) and the
    /// walls by at most their speed times `wallTime` (s) plus `distance`.
    void moved(double distance, double wallTime) { mDrift += distance + mWallSpeed * wallTime; }

    /// Moves every particle by d (m) without changing its velocity, except those it would carry
    /// into a solid from outside, which stay; then declares the move with the walls' motion over
    /// `wallTime` (s), as moved() does.
    void carry(const std::array<double, 3>& d, double wallTime);
    /// carry() of only the particles whose velocity relative to `frame` (m/s) has at least
    /// `minSpeed` (m/s) along the unit vector `axis`: a free jet leaving a nozzle fixed to that frame.
    void carryJet(const std::array<double, 3>& d, double wallTime, const std::array<double, 3>& axis,
                  const std::array<double, 3>& frame, double minSpeed);

    /// The wall particles that can meet the water until the next computeRates(): those within one
    /// support plus a margin of a water particle when the list was drawn. Wall forces are zero
    /// on the others.
    const std::vector<uint32_t>& activeWalls() const { return mActive; }

    /// Sorts the particles by cell, evaluates the EOS and fills the rates below.
    void computeRates();

    /// Rates of the last computeRates(), in the particles' current order. External forces add to
    /// the accelerations before advance().
    std::vector<double>& accelerationX() { return mAx; }
    std::vector<double>& accelerationY() { return mAy; }
    std::vector<double>& accelerationZ() { return mAz; }
    const std::vector<double>& densityRate() const { return mDrho; }
    const std::vector<double>& energyRate() const { return mDe; }
    const std::vector<double>& pressure() const { return mPressure; } ///< Pa, of the last rates
    /// The particles' packing of the last rates: sum_j (m / rho_j) W_ij over the water, self
    /// included, the share of the space around i that its neighbours' volumes fill. About 1 in
    /// resolved water at any compression, below 1 at a free surface or a wall; well above 1
    /// where the water has been pushed together without the continuity equation seeing it.
    const std::vector<double>& packing() const { return mPacking; }

    /// Thins over-packed water: of the particles whose packing() exceeded `maxPacking` at the
    /// last rates, each one, in the cell order of those rates, removes the others of them closer
    /// than `minDistance` (m) that it meets before they are removed. Call after advance() and
    /// before particles are added. Returns how many were removed.
    size_t removeOverpacked(double maxPacking, double minDistance);

    /// Force of the water on each wall particle (N) and its pressure (Pa), in the wall's order;
    /// zero for wall particles out of the water's reach. The forces include the stops of the
    /// following advance().
    const std::vector<double>& wallForceX() const { return mWallFx; }
    const std::vector<double>& wallForceY() const { return mWallFy; }
    const std::vector<double>& wallForceZ() const { return mWallFz; }
    const std::vector<double>& wallPressure() const { return mWallP; }

    /// Holds particle i at velocity v (m/s) and density rho (kg/m^3) through the next advance():
    /// zero acceleration and density and energy rates. For the nozzle's buffer.
    void prescribe(size_t i, const std::array<double, 3>& v, double rho) {
        mParticles.vx[i] = v[0];
        mParticles.vy[i] = v[1];
        mParticles.vz[i] = v[2];
        mParticles.rho[i] = rho;
        mAx[i] = mAy[i] = mAz[i] = mDrho[i] = mDe[i] = 0.0;
    }

    /// Whether a point (m) is inside a solid behind the walls; called from several threads at
    /// once. Empty: no solid test (the walls' pressure alone holds the water).
    using SolidTest = std::function<bool(double, double, double)>;
    void setSolid(SolidTest inside) { mSolid = std::move(inside); }
    /// Particles stopped at a wall by advance() so far.
    size_t stoppedAtWall() const { return mStopped; }
    /// The kinetic energy, in the frame of the wall particle stopping them, that the stops took
    /// from the water so far (J): a dissipation, like the rock's plastic work.
    double stopHeat() const { return mStopHeat; }

    /// Removes the particles outside the box [lo, hi] (m); returns how many.
    size_t removeOutside(const std::array<double, 3>& lo, const std::array<double, 3>& hi);

    /// The stable step for the current state and accelerations, s.
    double stableTimeStep() const;

    /// Moves the particles by dt with the current rates; stops those that would enter a solid, and
    /// adds their impulses to the wall forces.
    void advance(double dt);

    FluidTotals totals() const;

    /// Pair interactions evaluated by the last computeRates() (lanes included, masked or not).
    size_t pairsEvaluated() const { return mPairs; }

  private:
    /// Redraws activeWalls() from the water's current positions.
    void cullWalls();

    FluidParams mParams;
    Kernel mKernel;
    double mMass = 0;
    double mMinDensity = 0; ///< density floor of spray, kg/m^3
    ParticleSet mParticles;
    CellList mCells;
    std::vector<double> mScratch;
    /// The gathers of the pairs, in single precision (PairLanes.h), with pairlanes::kWidth spare
    /// zero entries: position less the first water particle's, velocity, density less rho0,
    /// volume, p/rho^2, alpha c / 2 and 1 / (2 rho) (the artificial viscosity's halves), pressure.
    /// The walls' (in the wall cells' order) use only the position, velocity and p/rho^2.
    struct GatheredF {
        std::vector<float> x, y, z, vx, vy, vz, rho, vol, pr, alphaC, halfInvRho, p;
        void resize(size_t n);
    };
    GatheredF mFluidF, mWallF;
    std::vector<double> mWallPosition; ///< x, y, z of the walls in mWallF's order, for the stops
    WallParticles mWall;
    // Wall culling: the active list, the positions of its particles, and when to redraw it.
    std::vector<uint32_t> mActive;
    std::vector<double> mActiveX, mActiveY, mActiveZ;
    uint64_t mCulledVersion = ~uint64_t(0);
    size_t mCulledSize = 0;
    double mDrift = 0, mCullMargin = 0, mWallSpeed = 0;
    CellList mWallCells;
    std::vector<double> mWallFx, mWallFy, mWallFz, mWallP;
    std::vector<double> mPressure, mAx, mAy, mAz, mDrho, mDe, mPacking;
    double mMaxSound = 0;
    size_t mPairs = 0;
    SolidTest mSolid;
    std::vector<uint8_t> mEntered; ///< of the last advance(): particles that would have entered a solid
    // Scratch of the stops in advance(): the particles, their wall particles, their velocity changes.
    std::vector<uint32_t> mStopList, mStopWall;
    std::vector<double> mStopDv;
    std::vector<double> mStopLost; ///< per stop, J/kg
    size_t mStopped = 0;
    double mStopHeat = 0;
};

} // namespace jetpick::sph
