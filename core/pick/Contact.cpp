#include "pick/Contact.h"

#include <algorithm>
#include <cmath>

namespace jetpick {

double contactStiffness(const RockModel& rock, double scale, double pickModulus) {
    const double h = rock.dynamics.voxelSize, k = scale * 0.1 * rock.material.pWaveModulus * h;
    return pickModulus > 0.0 ? std::min(k, pickModulus * h) : k;
}

double contactTimeStepFactor(const RockModel& rock, double k) {
    const double omegaRock = 2.0 / rock.criticalDt;
    const double nodeMass = rock.cellMass / 8.0;
    return 1.0 / std::sqrt(1.0 + k / nodeMass / (omegaRock * omegaRock));
}

PickContact::PickContact(const PickGeometry& geometry, double stiffness, double friction)
    : mGeometry(geometry), mStiffness(stiffness), mFriction(friction) {}

void PickContact::refresh(const RockModel& m, const Vec3& tip, double surfaceZ, double reach) {
    mCandidates.clear();
    Vec3 lo, hi;
    mGeometry.boxBelow(surfaceZ + reach - tip[2], reach, lo, hi);
    const double h = m.dynamics.voxelSize;
    int a[3], b[3];
    for (int i = 0; i < 3; ++i) {
        a[i] = static_cast<int>(std::floor((tip[i] + lo[i]) / h));
        b[i] = static_cast<int>(std::ceil((tip[i] + hi[i]) / h));
    }
    for (int i = a[0]; i <= b[0]; ++i)
        for (int j = a[1]; j <= b[1]; ++j)
            for (int k = a[2]; k <= b[2]; ++k) {
                const uint32_t n = m.index->nodeIndex({i, j, k});
                if (n == kNoIndex || m.nodeCellCount[n] == 0) continue;
                const Vec3 x = {i * h + m.ux[n], j * h + m.uy[n], k * h + m.uz[n]};
                Vec3 normal;
                if (mGeometry.signedDistance(x, tip, normal) < reach) mCandidates.push_back(n);
            }
}

Vec3 PickContact::apply(RockModel& m, const Vec3& tip, const Vec3& velocity) {
    mInContact = 0;
    mDeepest = 0;
    const double h = m.dynamics.voxelSize, nodeShare = m.cellMass / 8.0;
    Vec3 onPick = {0, 0, 0};
    for (uint32_t n : mCandidates) {
        const int cells = m.nodeCellCount[n];
        if (cells == 0) continue;
        const Ijk& p = m.topology.nodeIjk[n];
        const Vec3 x = {p.i * h + m.ux[n], p.j * h + m.uy[n], p.k * h + m.uz[n]};
        Vec3 normal;
        const double phi = mGeometry.signedDistance(x, tip, normal);
        if (phi >= 0) continue;
        const double fn = mStiffness * -phi;
        const Vec3 rel = {m.vx[n] - velocity[0], m.vy[n] - velocity[1], m.vz[n] - velocity[2]};
        const double vn = rel[0] * normal[0] + rel[1] * normal[1] + rel[2] * normal[2];
        const Vec3 vt = {rel[0] - vn * normal[0], rel[1] - vn * normal[1], rel[2] - vn * normal[2]};
        const double speed = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
        const double stick = cells * nodeShare * speed / m.dt;
        const double ft = std::min(mFriction * fn, stick);
        NodeLoad load{n, {}};
        for (int i = 0; i < 3; ++i) {
            load.f[i] = fn * normal[i] - (speed > 0 ? ft * vt[i] / speed : 0.0);
            onPick[i] -= load.f[i];
        }
        m.nodeLoads.push_back(load);
        ++mInContact;
        mDeepest = std::max(mDeepest, -phi);
    }
    return onPick;
}

} // namespace jetpick
