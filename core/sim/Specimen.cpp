#include "sim/Specimen.h"

#include "convert/FromScene.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jetpick {

SpecimenTest::SpecimenTest(const SpecimenDesc& spec, const RockDesc& rockDesc) {
    const double h = rockDesc.voxelSize;
    const int nx = std::max(2, static_cast<int>(std::lround(spec.length / h)));
    const int nw = std::max(1, static_cast<int>(std::lround(spec.width / h)));
    mTension = spec.test == "tension";
    mLength = nx * h;
    mArea = double(nw) * nw * h * h;
    mFinalStrain = spec.finalStrain;

    mRock = buildRockModel(boxCells({0, 0, 0}, {nx, nw, nw}), rockMaterialFromScene(rockDesc, h),
                           rockDynamicsFromScene(rockDesc));
    RockModel& m = *mRock;

    if (mTension && spec.strongerOutside != 1.0) {
        const int layer = nx / 2;
        for (size_t e = 0; e < m.numCells; ++e)
            if (m.topology.cellIjk[e].i != layer) m.strength[e] = static_cast<float>(spec.strongerOutside);
    }

    VelocityBoundary fixedEnd{"x0", {}, 0, 0.0, 0.0, 0.0};
    VelocityBoundary platen{"platen", {}, 0, 0.0, 0.0, 0.0};
    VelocityBoundary symY{"y0", {}, 1, 0.0, 0.0, 0.0};
    VelocityBoundary symZ{"z0", {}, 2, 0.0, 0.0, 0.0};
    for (size_t n = 0; n < m.numNodes; ++n) {
        const Ijk& p = m.topology.nodeIjk[n];
        const auto id = static_cast<uint32_t>(n);
        if (p.i == 0) fixedEnd.nodes.push_back(id);
        if (p.i == nx) platen.nodes.push_back(id);
        if (p.j == 0) symY.nodes.push_back(id);
        if (p.k == 0) symZ.nodes.push_back(id);
    }
    const double speed = spec.strainRate * mLength;
    platen.velocity = mTension ? speed : -speed;
    platen.rampTime = 10.0 * mLength / m.pWaveSpeed;
    mPlatenNodes = platen.nodes;
    m.velocityBoundaries = {fixedEnd, platen, symY, symZ};

    // Platen travel = ramp (half speed) + constant speed.
    const double duration = mFinalStrain * mLength / speed + 0.5 * platen.rampTime;
    mPlannedSteps = static_cast<size_t>(std::ceil(duration / m.dt));
}

double SpecimenTest::strain() const {
    double sum = 0;
    for (uint32_t n : mPlatenNodes) sum += mRock->ux[n];
    return sum / double(mPlatenNodes.size()) / mLength;
}

double SpecimenTest::stress() const {
    return mRock->velocityBoundaries[1].reaction / mArea;
}

void SpecimenTest::step() {
    rockStep(*mRock);
    const double s = stress();
    if (std::abs(s) > mPeak) {
        mPeak = std::abs(s);
        mStrainAtPeak = strain();
    }
}

bool SpecimenTest::done() const {
    if (std::abs(strain()) >= mFinalStrain) return true;
    if (mRock->step >= 4 * mPlannedSteps) return true; // the platen cannot keep up: stop anyway
    // A tension test is over once the bar has separated: the crack layer has eroded through.
    if (mTension && mPeak > 0 && std::abs(stress()) < 1e-3 * mPeak && mRock->erodedCells > 0) return true;
    return false;
}

double SpecimenTest::progress() const {
    return std::min(
        1.0, std::max(std::abs(strain()) / mFinalStrain, double(mRock->step) / double(4 * mPlannedSteps)));
}

} // namespace jetpick
