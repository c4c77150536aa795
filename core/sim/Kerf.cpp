#include "sim/Kerf.h"

#include "convert/FromScene.h"
#include "rock/Band.h"
#include "scene/SceneError.h"

#include <algorithm>
#include <cmath>

namespace jetpick {
namespace {

/// The block's extent in cells, [lo, hi): it holds the water's region (jetWaterRegion()) at every
/// point of the travel and a cell beyond it on every side but the top, and at least x from 4 R before
/// the start to 4 R past the travel, y within 5 R of the axis, z from 8 R down to the surface (R the
/// jet's radius). The block's faces stand for rock that goes on: the water must leave its region
/// over the rock's surface, not fall from the block's edge and load its side faces.
struct KerfBlock {
    int iLo, iHi, jLo, jHi, kLo;
};

KerfBlock kerfBlock(const SceneDesc& s) {
    const double h = s.rock.voxelSize, R = s.jet.radius;
    const Box region = jetWaterRegion(jetLayout(s), 0.0);
    const auto cellsTo = [h](double reach) { return int(std::ceil(reach / h)) + 1; };
    return {-cellsTo(std::max(4.0 * R, -region.lo[0])),
            int(std::ceil(s.pick.travel / h)) + cellsTo(std::max(4.0 * R, region.hi[0])),
            -cellsTo(std::max(5.0 * R, -region.lo[1])), cellsTo(std::max(5.0 * R, region.hi[1])),
            -cellsTo(std::max(8.0 * R, -region.lo[2]))};
}

} // namespace

void checkKerfScene(const SceneDesc& s) {
    const auto fail = [](const std::string& key, const std::string& why) { throw SceneError(key, why); };
    if (s.jet.mode == "none")
        fail("jet.mode", "a kerf scene needs a jet (any mode but \"none\": the jet is vertical)");
    const double R = s.jet.radius, h = s.rock.voxelSize;
    if (s.pick.travel < 8.0 * R)
        fail("pick.travel_mm", "a kerf needs a travel of at least 8 jet radii (jet.radius_mm): its second "
                               "half, short of the last 2 radii, is what is measured");
    if (h > R)
        fail("rock.voxel_mm", "the rock's cells must not be larger than the jet's radius (jet.radius_mm) to "
                              "resolve its kerf");
    if (s.water.particleSpacing > h)
        fail("water.particle_spacing_mm",
             "the water's spacing must not exceed the rock's cell (rock.voxel_mm)");
    const KerfBlock b = kerfBlock(s);
    const double cells = double(b.iHi - b.iLo) * double(b.jHi - b.jLo) * double(-b.kLo);
    if (cells > 5.0e7) fail("rock.voxel_mm", "the kerf's block would need more than 5e7 cells");
}

KerfSimulation::KerfSimulation(const SceneDesc& scene) : mScene(scene) {
    checkKerfScene(scene);
    const double h = scene.rock.voxelSize;
    const KerfBlock b = kerfBlock(scene);
    RockDynamics dyn = rockDynamicsFromScene(scene.rock);
    dyn.voxelSize = h;
    mRock = buildRockModel(boxCells({b.iLo, b.jLo, b.kLo}, {b.iHi, b.jHi, 0}),
                           rockMaterialFromScene(scene.rock, h), dyn);
    mTop = -1;
    mBottom = b.kLo;
    mJLo = b.jLo;
    mJHi = b.jHi;
    // The block stands for a half-space: its faces but the top are the scene's boundary (absorbing
    // dashpots with the springs of the rock beyond, at rock.boundary_spring_depths jet radii).
    CutBand band;
    band.lo = {b.iLo, b.jLo, b.kLo};
    band.hi = {b.iHi, b.jHi, 0};
    band.blockFace[5] = true;
    applyBandBoundary(*mRock, band, scene.rock.boundary, scene.rock.springDepths * scene.jet.radius);
    mSpeed = scene.pick.speed * scene.pick.speedUp;
    mJet = std::make_unique<JetCut>(scene, Vec3{0.0, 0.0, 0.0});
    // About 400 samples of the kerf under the axis over the run.
    const double steps = scene.pick.travel / (mSpeed * mRock->dt);
    mSampleEvery = std::max<size_t>(1, size_t(steps / 400.0));
}

void KerfSimulation::step() {
    RockModel& m = *mRock;
    const Vec3 carrier{mTravel, 0.0, 0.0}, velocity{mSpeed, 0.0, 0.0};
    m.nodeLoads.clear();
    const JetStepReport r = mJet->step(m, carrier, velocity, false);
    mWaterSteps += r.waterSteps;
    rockStep(m);
    mImpulseDown -= r.forceOnRock[2] * m.dt;
    mTravel += mSpeed * m.dt;
    if (m.step % mSampleEvery == 0) mHistory.push_back(underAxis());
}

double KerfSimulation::columnDepth(int i, int j) const {
    const double h = mRock->dynamics.voxelSize;
    for (int k = mTop; k >= mBottom; --k) {
        const Ijk c{i, j, k};
        const uint32_t e = mRock->index->cellIndex(c);
        if (e != kNoIndex && mRock->status[e] == static_cast<uint8_t>(CellStatus::Active))
            return double(mTop - k) * h + mJet->erosion().depth(c);
    }
    return double(mTop - mBottom + 1) * h;
}

KerfSample KerfSimulation::underAxis() const {
    const double h = mRock->dynamics.voxelSize;
    const int i = int(std::floor(mTravel / h));
    KerfSample s;
    s.travel = mTravel;
    // The two columns either side of the axis (y = 0): the deeper one.
    for (int j : {-1, 0}) {
        const double d = columnDepth(i, j);
        if (d < s.depth) continue;
        s.depth = d;
        const int k = mTop - int(std::floor(d / h + 1e-9));
        s.pressure = mJet->erosion().pressure({i, j, k});
    }
    return s;
}

KerfProfile KerfSimulation::profile() const {
    const double h = mRock->dynamics.voxelSize, R = mScene.jet.radius;
    KerfProfile p;
    p.from = 0.5 * mTravel;
    p.to = mTravel - 2.0 * R;
    const int i0 = int(std::ceil(p.from / h)), i1 = int(std::floor(p.to / h)); // whole cells inside
    for (int j = mJLo; j < mJHi; ++j) {
        double sum = 0;
        int n = 0;
        for (int i = i0; i < i1; ++i, ++n) sum += columnDepth(i, j);
        p.y.push_back((j + 0.5) * h);
        p.depth.push_back(n ? sum / n : 0.0);
    }
    for (double d : p.depth) {
        p.maxDepth = std::max(p.maxDepth, d);
        p.area += d * h;
    }
    // The width: between the outermost columns deeper than a tenth of the deepest, each counted whole.
    int lo = -1, hi = -1;
    for (size_t j = 0; j < p.depth.size(); ++j)
        if (p.maxDepth > 0.0 && p.depth[j] > 0.1 * p.maxDepth) {
            if (lo < 0) lo = int(j);
            hi = int(j);
        }
    p.width = lo < 0 ? 0.0 : double(hi - lo + 1) * h;
    return p;
}

KerfSimulation::AxisDepth KerfSimulation::axisDepth(double from, double to) const {
    AxisDepth a;
    double sum = 0, sum2 = 0;
    for (const KerfSample& s : mHistory) {
        if (s.travel < from || s.travel > to) continue;
        ++a.samples;
        sum += s.depth;
        sum2 += s.depth * s.depth;
    }
    if (a.samples == 0) return a;
    const double n = double(a.samples);
    a.mean = sum / n;
    a.sd = a.samples > 1 ? std::sqrt(std::max(0.0, (sum2 - n * a.mean * a.mean) / (n - 1.0))) : 0.0;
    return a;
}

double KerfSimulation::removedVolume() const {
    const double h = mRock->dynamics.voxelSize;
    size_t gone = 0;
    for (size_t e = 0; e < mRock->numCells; ++e)
        gone += mRock->status[e] != static_cast<uint8_t>(CellStatus::Active);
    return double(gone) * h * h * h + mJet->erosion().partialVolume(h);
}

} // namespace jetpick
