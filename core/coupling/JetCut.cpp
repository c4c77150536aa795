#include "coupling/JetCut.h"

#include "convert/FromScene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace jetpick {
namespace {

Vec3 plus(const Vec3& a, const Vec3& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}

/// How far the region reaches behind the tip or the aim point, whichever is farther back: the
/// water behind it runs off along the cut groove, where the pick no longer cuts.
constexpr double kBehind = 4e-3;
/// The free jet, carried with the pick below coupling rate 1: water moving along the jet's axis,
/// relative to the pick, at this fraction of the jet's speed or more.
constexpr double kFreeJet = 0.8;
/// How far round the nozzle's exit the region reaches: its buffer layers upstream (three spacings,
/// under a millimetre at every preset) and the jet's radius.
constexpr double kNozzleMargin = 2e-3;
/// A water step below this fraction of the free jet's is a runaway, not physics: the run stops.
constexpr double kCollapsedStep = 1e-3;
/// Water slower than this fraction of the free jet's speed and farther than kSettledDistance
/// from the aim point has settled into a film: it is removed.
constexpr double kSettledSpeed = 0.02;
constexpr double kSettledDistance = 4e-3;
/// Water packed tighter than this (sph::WcsphFluid::packing(): its neighbours' volumes fill more
/// than this share of the space around it) has been pushed together by the walls' stops, the carry
/// and the pick's push, none of which the continuity equation sees: water in a closing gap that
/// the particles cannot resolve. It is thinned to one particle per kThinning spacings and the rest
/// removed, as squeezed out of the gap.
constexpr double kMaxPacking = 2.0;
constexpr double kThinning = 0.8;
/// Spray rising faster than this fraction of the free jet's speed, at a pressure below this
/// fraction of the jet's stagnation pressure, cannot be turned back: the tension its neighbours
/// can pull with (the cavitation floor, 0.1 MPa, over a spacing) slows it by a few m/s over its
/// time in the region, and the fraction is 5-7 m/s at 25-60 MPa.
constexpr double kEscapeRise = 0.02;
constexpr double kEscapePressure = 0.01;

/// The scene's surface erosion law: the pressure capped at the jet's stagnation pressure and
/// filtered over the time sound takes to cross the jet twice (the back pressure's relaxation).
JetErosionLaw erosionLaw(const SceneDesc& scene, const JetLayout& layout) {
    JetErosionLaw law;
    law.threshold = scene.rock.jetThreshold;
    law.rate = scene.rock.jetErosionRate;
    law.weakening = scene.rock.jetWeakening;
    law.poreFill = scene.rock.jetPoreFill;
    law.cap = 0.5 * scene.water.density * layout.speed * layout.speed;
    law.filterTime = 4.0 * layout.radius / fluidParamsFromScene(scene.water).eos.c;
    return law;
}

} // namespace

JetCut::JetCut(const SceneDesc& scene, const Vec3& tip)
    : mScene(scene), mLayout(jetLayout(scene)), mWall(scene.water.particleSpacing, 0.0),
      mErosion(erosionLaw(scene, mLayout)) {
    mFluid = std::make_unique<sph::WcsphFluid>(fluidParamsFromScene(scene.water));
    mWall = RockWall(scene.water.particleSpacing, mFluid->kernel().support());
    mRate = scene.jet.couplingRate;
    mPick = scene.type != "kerf";
    mPore = scene.jet.porePressure;
    mWall.trackPressure(mPore || mErosion.enabled());
    // The water in a crack stands at most at the jet's stagnation pressure, the erosion law's cap
    // (coupling/PorePressure.h), and the jet's load on a cell goes no higher (coupling/RockWall.h).
    mPorePressure.setCap(mErosion.law().cap);
    if (scene.jet.loadCap) mWall.setLoadCap(mErosion.law().cap);
    // The rock takes the water's load filtered as the erosion law takes its pressure (coupling/RockWall.h).
    if (scene.jet.loadFilter) mWall.setLoadFilter(mErosion.law().filterTime);
    mCarryAll = scene.jet.carry == "all";
    sph::NozzleDesc nd;
    nd.exit = plus(tip, mLayout.exit);
    nd.axis = mLayout.direction;
    nd.radius = mLayout.radius;
    nd.speed = mLayout.speed;
    nd.pumpPressure = scene.jet.pressure;
    mNozzle = std::make_unique<sph::Nozzle>(nd, scene.water.particleSpacing);
    mNozzle->prime(*mFluid);
    mEmitted = mFluid->particles().size();
    mBackPressureTime = 4.0 * mLayout.radius / mFluid->params().eos.c;
    {
        const sph::FluidParams& fp = mFluid->params();
        const double v = mLayout.speed;
        mJetStep = fp.cfl * mFluid->kernel().h / (std::max(fp.eos.c, fp.eos.shockSpeed(v)) + v);
        // Behind a shock driven at up: rho / rho0 = Us / (Us - up). The hardest impact the jet
        // makes is its water hammer, the water stopped at once (up = v, 1.15 rho0 at 40 MPa);
        // water trapped under the pick goes further (1.26 rho0 in the default cut) and comes
        // back. The guard sits at a shock four times the jet's speed (1.43 rho0 at 40 MPa, 1.71
        // at 300 MPa, below the Grueneisen form's pole at 2.15 at any speed).
        const double up = 4.0 * v, us = fp.eos.shockSpeed(up);
        mCompressedDensity = us > up ? fp.eos.rho0 * us / (us - up) : 2.0 * fp.eos.rho0;
    }
    if (mPick) // else the default wall: no pick (PickWall.h)
        mPickWall = PickWall(PickGeometry(pickShapeFromScene(scene.pick)), mLayout, waterRegion(),
                             scene.water.particleSpacing, mFluid->kernel().support());
    // The solids behind the walls, where the walls are: the pick's steel, and the rock's live cells
    // outside the pick's outline (the pick has pushed the rock out of the cells it overlaps, and
    // its bore is open), inside the water's region (step() keeps the rock and the tip current).
    const Box region = waterRegion();
    mFluid->setSolid([this, region](double x, double y, double z) {
        const Vec3 rel{x - mTip[0], y - mTip[1], z - mTip[2]};
        if (!mRock || !region.contains(rel)) return false;
        const PickWall::Where w = mPickWall.where(rel);
        return w == PickWall::Where::Outside ? inIntactRock(*mRock, x, y, z) : w == PickWall::Where::Steel;
    });
}

Box jetWaterRegion(const JetLayout& layout, double d) {
    const Vec3& aim = layout.aim;
    const Vec3& exit = layout.exit;
    // The nozzle and its buffer: a JRP nozzle sits a standoff behind the tip, farther back than
    // kBehind, and water emitted outside the region would be removed at once.
    return {{std::min(std::min(aim[0], 0.0) - kBehind, exit[0] - kNozzleMargin),
             std::min(aim[1] - kJetRegion, exit[1] - kNozzleMargin), -kJetRegion},
            {std::max(aim[0], exit[0]) + kJetRegion, std::max(aim[1] + kJetRegion, exit[1] + kNozzleMargin),
             std::max(exit[2], d) + 2e-3}};
}

void JetCut::rebuildWall(const RockModel& rock, const Vec3& tip) {
    // The rock is the water's wall where the water lives.
    const Box region = waterRegion();
    mWall.rebuild(rock, {plus(tip, region.lo), plus(tip, region.hi)}, mFluid->wall());
    mEroded = rock.erodedCells;
    mWallTipX = tip[0];
}

size_t escapedSpray(const sph::ParticleSet& p, const EscapeTest& t, std::vector<uint8_t>& escaped) {
    escaped.assign(p.size(), 0);
    size_t count = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        const Vec3 u{p.vx[i] - t.pickVelocity[0], p.vy[i] - t.pickVelocity[1], p.vz[i] - t.pickVelocity[2]};
        if (!(p.z[i] > t.clear && u[2] > t.rise)) continue;
        if (!(t.eos->pressure(p.rho[i], p.energy[i]) < t.pressure)) continue;
        if (t.nozzle && t.nozzle->inBuffer(p.x[i], p.y[i], p.z[i])) continue;
        // Its straight path in the pick's frame, to where it leaves the region.
        const Vec3 rel{p.x[i] - t.tip[0], p.y[i] - t.tip[1], p.z[i] - t.tip[2]};
        double sMax = std::numeric_limits<double>::infinity();
        for (size_t a = 0; a < 3; ++a) {
            if (u[a] > 0.0) sMax = std::min(sMax, (t.region.hi[a] - rel[a]) / u[a]);
            if (u[a] < 0.0) sMax = std::min(sMax, (t.region.lo[a] - rel[a]) / u[a]);
        }
        if (t.pick && t.pick->segmentMayReach(rel, u, std::max(sMax, 0.0), t.margin)) continue;
        escaped[i] = 1;
        ++count;
    }
    return count;
}

void JetCut::removeEscaped(const Vec3& tip, const Vec3& pickVelocity) {
    EscapeTest t;
    t.tip = tip;
    t.pickVelocity = pickVelocity;
    t.region = waterRegion();
    // No rock wall particle is within a support of water above `clear`, nor will be while it
    // rises: the rock that enters the region as it moves is virgin rock, below z = 0.
    t.margin = mFluid->kernel().support() + mScene.water.particleSpacing;
    t.clear = mRockTop + t.margin;
    t.rise = kEscapeRise * mLayout.speed;
    t.pressure = kEscapePressure * 0.5 * mScene.water.density * mLayout.speed * mLayout.speed;
    t.pick = mPickWall.solid();
    t.eos = &mFluid->params().eos;
    t.nozzle = mNozzle.get();
    if (escapedSpray(mFluid->particles(), t, mFlags))
        mRemoved.escaped += mFluid->particles().eraseFlagged(mFlags);
}

void JetCut::removeCompressed() {
    auto& p = mFluid->particles();
    const size_t n = p.size();
    double densest = 0;
    for (size_t i = 0; i < n; ++i) densest = std::max(densest, p.rho[i]);
    mDensityMax = std::max(mDensityMax, densest);
    if (densest <= mCompressedDensity) return;
    mRemoved.compressed += p.eraseWhere([&](size_t i) { return p.rho[i] > mCompressedDensity; }, mFlags);
}

std::string JetCut::collapseReport() const {
    const auto& p = mFluid->particles();
    char buf[700];
    if (p.empty()) {
        std::snprintf(buf, sizeof buf, "water: the time step collapsed to %.3g s (the free jet's is %.3g s)",
                      mLastStable, mJetStep);
        return buf;
    }
    const auto& ax = mFluid->accelerationX();
    const auto& ay = mFluid->accelerationY();
    const auto& az = mFluid->accelerationZ();
    auto speed = [&](size_t i) {
        return std::sqrt(p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
    };
    size_t fastest = 0, pushed = 0;
    double a2 = -1;
    for (size_t i = 0; i < p.size(); ++i) {
        if (speed(i) > speed(fastest)) fastest = i;
        const double b2 = i < ax.size() ? ax[i] * ax[i] + ay[i] * ay[i] + az[i] * az[i] : 0.0;
        if (b2 > a2) {
            a2 = b2;
            pushed = i;
        }
    }
    // What surrounds the most accelerated particle: the water and the walls (rock, pick) within
    // the kernel's support, and the nearest wall particle.
    const auto& wall = mFluid->wall();
    const double support = mFluid->kernel().support();
    size_t water = 0, rockWalls = 0, pickWalls = 0;
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < p.size(); ++j) {
        const double dx = p.x[j] - p.x[pushed], dy = p.y[j] - p.y[pushed], dz = p.z[j] - p.z[pushed];
        water += j != pushed && dx * dx + dy * dy + dz * dz < support * support;
    }
    for (size_t w = 0; w < wall.size(); ++w) {
        const double dx = wall.x[w] - p.x[pushed], dy = wall.y[w] - p.y[pushed], dz = wall.z[w] - p.z[pushed];
        const double r2 = dx * dx + dy * dy + dz * dz;
        nearest = std::min(nearest, r2);
        if (r2 < support * support) (wall.owner[w] == kPickOwner ? pickWalls : rockWalls)++;
    }
    std::snprintf(buf, sizeof buf,
                  "water: the time step collapsed to %.3g s (the free jet's is %.3g s); the fastest of %zu "
                  "particles moves at %.4g m/s at (%.3f, %.3f, %.3f) mm from the tip, density %.1f kg/m^3; "
                  "the most accelerated, %.3g m/s^2 at (%.3f, %.3f, %.3f) mm, density %.1f kg/m^3, "
                  "moving at %.4g m/s, has %zu water, %zu rock-wall and %zu pick-wall particles within "
                  "the support (%.3f mm), the nearest wall particle %.4f mm away",
                  mLastStable, mJetStep, p.size(), speed(fastest), (p.x[fastest] - mTip[0]) * 1e3,
                  (p.y[fastest] - mTip[1]) * 1e3, (p.z[fastest] - mTip[2]) * 1e3, p.rho[fastest],
                  std::sqrt(std::max(a2, 0.0)), (p.x[pushed] - mTip[0]) * 1e3, (p.y[pushed] - mTip[1]) * 1e3,
                  (p.z[pushed] - mTip[2]) * 1e3, p.rho[pushed], speed(pushed), water, rockWalls, pickWalls,
                  support * 1e3, std::sqrt(nearest) * 1e3);
    return buf;
}

JetStepReport JetCut::step(RockModel& rock, const Vec3& tip, const Vec3& pickVelocity, bool rockChanged) {
    // The water's clock (see the header): a rock step in which the water owes nothing takes no
    // water step and carries the last mean load. The node numbers of a load hold only until the
    // rock is renumbered, so a renumbering, like the first call, takes a step.
    mOwed += mRate * rock.dt;
    // The jet's surface erosion runs on the physical clock: the rock's step times the pick's
    // speed-up, whatever the water's (coupling/JetErosion.h).
    if (mErosion.enabled()) {
        if (rockChanged) mErosion.renumber(rock);
        mErosion.advance(rock, rock.dt * mScene.pick.speedUp);
    }
    const bool water = mOwed > 0.0 || rockChanged || mWaterSteps == 0;
    if (water) placeWalls(rock, tip, pickVelocity, rockChanged);
    mRock = &rock;
    mTip = tip;
    pushAheadOfPick(rock, tip, pickVelocity);
    JetStepReport report;
    if (water) report.waterSteps = runWater(rock, pickVelocity);
    // Phase 4: the load, the last water steps' mean, held between them.
    report.forceOnRock = mLoad.forceOnRock;
    report.forceOnPick = mLoad.forceOnPick;
    report.forceOnNozzle = mLoad.forceOnNozzle;
    addNodeLoads(rock, mLoads); // merged with the pick's: one load per node
    carryWithPick(rock.dt, pickVelocity);
    removeStray(tip, pickVelocity);
    if (mCalls++ % 16 == 0) countLeaks(rock, tip);
    report.particles = mFluid->particles().size();
    mPeak = std::max(mPeak, report.particles);
    return report;
}

void JetCut::placeWalls(const RockModel& rock, const Vec3& tip, const Vec3& pickVelocity, bool rockChanged) {
    const double h = rock.dynamics.voxelSize;
    // Cells eroded out of the wall's reach leave it as it is (once there is a wall).
    const bool built = mEroded != ~size_t(0);
    if (built && !rockChanged && rock.erodedCells != mEroded && mWall.intact(rock))
        mEroded = rock.erodedCells;
    if (rockChanged || rock.erodedCells != mEroded || std::abs(tip[0] - mWallTipX) > 0.5 * h)
        rebuildWall(rock, tip);
    else
        mWall.follow(rock, mFluid->wall());
    mPickWall.place(mFluid->wall(), mWall.size(), tip, pickVelocity);
    const auto& wz = mFluid->wall().z;
    mRockTop = 0.0;
    for (size_t w = 0; w < mWall.size(); ++w)
        mRockTop = std::max(mRockTop, wz[w] + 0.5 * mScene.water.particleSpacing);
}

void JetCut::pushAheadOfPick(const RockModel& rock, const Vec3& tip, const Vec3& pickVelocity) {
    // The pick has moved by one step onto the water at its face: that water goes ahead of it.
    // Water that lands in the rock was caught where the pick presses the rock: it is squeezed
    // out of the closing gap, which the cells cannot resolve, and removed.
    double farthest = 0;
    auto& p = mFluid->particles();
    mPushedByPick += mPickWall.pushOut(p, mFluid->mass(), tip, pickVelocity, farthest, &mPushed);
    mFluid->moved(farthest, 0.0);
    if (mPushed.empty()) return;
    mFlags.assign(p.size(), 0);
    size_t any = 0;
    for (const uint32_t i : mPushed) {
        mFlags[i] = inIntactRock(rock, p.x[i], p.y[i], p.z[i]);
        any += mFlags[i];
    }
    if (any) mRemoved.squeezed += p.eraseFlagged(mFlags);
}

size_t JetCut::runWater(const RockModel& rock, const Vec3& pickVelocity) {
    // Water steps until the clock is paid; the nozzle moves with the pick meanwhile.
    const size_t pickFirst = mWall.size();
    // Owing several steps (f near 1), the last one lands on the rock's step, so that the water
    // and the rock share one clock exactly; owing less than that, the water takes whole steps.
    const bool land = mOwed >= 2.0 * mLastStable;
    double duration = 0;
    size_t steps = 0;
    std::array<double, 3> nozzleImpulse{0.0, 0.0, 0.0};
    do {
        mParticleSteps += double(mFluid->particles().size());
        try {
            mFluid->computeRates();
        } catch (const std::runtime_error& e) {
            throw NumericalError(std::string("water, ") + std::to_string(mFluid->particles().size()) +
                                     " particles: " + e.what(),
                                 rock.step, rock.time);
        }
        const std::array<double, 3> held = mNozzle->constrain(*mFluid);
        mLastStable = mFluid->stableTimeStep();
        if (!(mLastStable >= kCollapsedStep * mJetStep))
            throw NumericalError(collapseReport(), rock.step, rock.time);
        const double dt = land ? std::min(mLastStable, mOwed) : mLastStable;
        for (size_t a = 0; a < 3; ++a) nozzleImpulse[a] += held[a] * dt;
        // The pump cannot push against more than its pressure: the exit speed follows the
        // back pressure, relaxed over the time sound takes to cross the jet twice.
        mBackPressure +=
            (mNozzle->backPressure(held) - mBackPressure) * std::min(1.0, dt / mBackPressureTime);
        mNozzle->throttle(mBackPressure);
        mSpeedTime += mNozzle->speed() * dt;
        mFluid->advance(dt);
        mRemoved.overpacked +=
            mFluid->removeOverpacked(kMaxPacking, kThinning * mScene.water.particleSpacing);
        mWall.accumulate(*mFluid, dt);
        mPickWall.accumulate(*mFluid, pickFirst, dt);
        mEmitted += mNozzle->emit(*mFluid, dt, pickVelocity);
        removeCompressed();
        mOwed -= dt;
        duration += dt;
        ++steps;
    } while (mOwed > 0.0);
    mWaterSteps += steps;
    mWaterTime += duration;
    // The mean load of these steps, held until the next water step.
    const bool wetted = mPore || mErosion.enabled();
    mLoad.forceOnRock = mWall.loads(rock, duration, mLoads, wetted ? &mWet : nullptr);
    mErosion.sample(rock, mWet, duration);
    if (mPore) {
        // Self-equilibrated per cell: the force on the rock stays the wall's.
        mPorePressure.loads(rock, mWet, mLoads);
        mPoreCellsMax = std::max(mPoreCellsMax, mPorePressure.cells());
        mPoreCellSum += mPorePressure.cells();
        mPoreEffectiveMax = std::max(mPoreEffectiveMax, mPorePressure.maxEffective());
    }
    ++mBatches;
    mLoad.forceOnPick = mPickWall.meanForce(duration);
    for (size_t a = 0; a < 3; ++a) mLoad.forceOnNozzle[a] = nozzleImpulse[a] / duration;
    return steps;
}

void JetCut::carryWithPick(double rockDt, const Vec3& pickVelocity) {
    const double carry = (1.0 - mRate) * rockDt;
    if (!(carry > 0.0)) return;
    // The carry, and the rock's and the pick's walls over the whole step (the pick's wall is
    // placed once per water batch: it moves f dt |v|, a micrometre, during a step). Water
    // the carry would push into the rock stays at the rock.
    const std::array<double, 3> d{pickVelocity[0] * carry, pickVelocity[1] * carry, pickVelocity[2] * carry};
    if (mCarryAll)
        mFluid->carry(d, rockDt);
    else // the free jet only: water that has met a wall is the rock's, in the rock's frame
        mFluid->carryJet(d, rockDt, mLayout.direction, pickVelocity, kFreeJet * mNozzle->speed());
    mNozzle->shift(d);
}

void JetCut::removeStray(const Vec3& tip, const Vec3& pickVelocity) {
    // The region of interest moves with the pick; water that leaves it is gone.
    const Box region = waterRegion();
    mRemoved.outside += mFluid->removeOutside(plus(tip, region.lo), plus(tip, region.hi));
    // Water that has settled into a slow film far from the action carries no load worth its cost.
    auto& p = mFluid->particles();
    const Vec3 aim = plus(tip, mLayout.aim);
    const double slow2 = std::pow(kSettledSpeed * mLayout.speed, 2),
                 far2 = kSettledDistance * kSettledDistance;
    mRemoved.settled += p.eraseWhere(
        [&](size_t i) {
            const double dx = p.x[i] - aim[0], dy = p.y[i] - aim[1], dz = p.z[i] - aim[2];
            const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
            return v2 < slow2 && dx * dx + dy * dy + dz * dz > far2;
        },
        mFlags);
    removeEscaped(tip, pickVelocity);
}

void JetCut::countLeaks(const RockModel& rock, const Vec3& tip) {
    const double h = rock.dynamics.voxelSize;
    const auto& p = mFluid->particles();
    size_t inSteel = 0;
    for (size_t i = 0; i < p.size(); ++i)
        inSteel += mPickWall.inSteel({p.x[i] - tip[0], p.y[i] - tip[1], p.z[i] - tip[2]},
                                     mScene.water.particleSpacing);
    mInPickMax = std::max(mInPickMax, inSteel);
    // Water inside intact rock: in a live cell whose 26 neighbours are all live too, outside
    // the pick's outline.
    size_t inRock = 0;
    for (size_t i = 0; i < p.size(); ++i) {
        if (mPickWall.inOutline({p.x[i] - tip[0], p.y[i] - tip[1], p.z[i] - tip[2]})) continue;
        const Ijk c{int(std::floor(p.x[i] / h)), int(std::floor(p.y[i] / h)), int(std::floor(p.z[i] / h))};
        bool intact = true;
        for (int a = -1; a <= 1 && intact; ++a)
            for (int b = -1; b <= 1 && intact; ++b)
                for (int q = -1; q <= 1 && intact; ++q) intact = liveCell(rock, {c.i + a, c.j + b, c.k + q});
        inRock += intact;
    }
    mInRockMax = std::max(mInRockMax, inRock);
}

} // namespace jetpick
