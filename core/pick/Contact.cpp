#include "pick/Contact.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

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

PickContact::PickContact(const PickGeometry& geometry, double stiffness, double friction, int faceRows,
                         bool constraint)
    : mGeometry(geometry), mStiffness(stiffness), mFriction(friction), mFaceRows(faceRows),
      mConstraint(constraint) {
    if (constraint && faceRows > 0)
        throw std::invalid_argument("the constraint contact acts on the nodes only");
}

void PickContact::refresh(const RockModel& m, const Vec3& tip, double surfaceZ, double reach) {
    mCandidates.clear();
    mFaces.clear();
    Vec3 lo, hi;
    mGeometry.boxBelow(surfaceZ + reach - tip[2], reach, lo, hi);
    const double h = m.dynamics.voxelSize;
    int a[3], b[3];
    for (int i = 0; i < 3; ++i) {
        a[i] = static_cast<int>(std::floor((tip[i] + lo[i]) / h));
        b[i] = static_cast<int>(std::ceil((tip[i] + hi[i]) / h));
    }
    if (mFaceRows > 0) {
        // The six faces of every live cell in the box whose centre is within reach plus half the
        // face's diagonal; local node l = ix + 2 iy + 4 iz.
        const auto alive = [&](uint32_t e) {
            return e != kNoIndex && m.status[e] == static_cast<uint8_t>(CellStatus::Active);
        };
        for (int i = a[0] - 1; i <= b[0]; ++i)
            for (int j = a[1] - 1; j <= b[1]; ++j)
                for (int k = a[2] - 1; k <= b[2]; ++k) {
                    const uint32_t e = m.index->cellIndex({i, j, k});
                    if (!alive(e)) continue;
                    for (int axis = 0; axis < 3; ++axis)
                        for (int side = 0; side < 2; ++side) {
                            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
                            Face f{e, kNoIndex, {}};
                            Ijk across = {i, j, k};
                            (axis == 0 ? across.i : axis == 1 ? across.j : across.k) += side ? 1 : -1;
                            f.across = m.index->cellIndex(across);
                            Vec3 centre = {0, 0, 0};
                            for (int c = 0; c < 4; ++c) {
                                const int l = (side << axis) | ((c & 1) << u) | ((c >> 1) << w);
                                f.node[c] = m.topology.cellNodes[8 * size_t(e) + l];
                                const Ijk& p = m.topology.nodeIjk[f.node[c]];
                                const Vec3 x = {p.i * h + m.ux[f.node[c]], p.j * h + m.uy[f.node[c]],
                                                p.k * h + m.uz[f.node[c]]};
                                for (int d = 0; d < 3; ++d) centre[d] += 0.25 * x[d];
                            }
                            Vec3 normal;
                            if (mGeometry.signedDistance(centre, tip, normal) < reach + 0.75 * h)
                                mFaces.push_back(f);
                        }
                }
        return;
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

Vec3 PickContact::pointForce(const Vec3& normal, double fn, const Vec3& rel, double mass, double dt) {
    const double vn = rel[0] * normal[0] + rel[1] * normal[1] + rel[2] * normal[2];
    const Vec3 vt = {rel[0] - vn * normal[0], rel[1] - vn * normal[1], rel[2] - vn * normal[2]};
    const double speed = std::sqrt(vt[0] * vt[0] + vt[1] * vt[1] + vt[2] * vt[2]);
    const double ft = std::min(mFriction * fn, mass * speed / dt);
    mFrictionPower += ft * speed;
    Vec3 f;
    for (int i = 0; i < 3; ++i) f[i] = fn * normal[i] - (speed > 0 ? ft * vt[i] / speed : 0.0);
    return f;
}

Vec3 PickContact::apply(RockModel& m, const Vec3& tip, const Vec3& velocity) {
    mInContact = 0;
    mDeepest = 0;
    mFrictionPower = 0;
    mPenaltyEnergy = 0;
    const size_t before = m.nodeLoads.size();
    const Vec3 onPick = mFaceRows > 0 ? applyFaces(m, tip, velocity) : applyNodes(m, tip, velocity);
    mLoadsAppended = m.nodeLoads.size() - before;
    return onPick;
}

Vec3 PickContact::applyNodes(RockModel& m, const Vec3& tip, const Vec3& velocity) {
    const double h = m.dynamics.voxelSize, nodeShare = m.cellMass / 8.0;
    Vec3 onPick = {0, 0, 0};
    for (uint32_t n : mCandidates) {
        const int cells = m.nodeCellCount[n];
        if (cells == 0) continue;
        const Ijk& p = m.topology.nodeIjk[n];
        const Vec3 x = {p.i * h + m.ux[n], p.j * h + m.uy[n], p.k * h + m.uz[n]};
        Vec3 normal;
        double phi, fn;
        if (mConstraint) {
            // Where the node and the pick will be after the step if nothing else acts on the node.
            const Vec3 next = {x[0] + m.dt * m.vx[n], x[1] + m.dt * m.vy[n], x[2] + m.dt * m.vz[n]};
            const Vec3 tipNext = {tip[0] + m.dt * velocity[0], tip[1] + m.dt * velocity[1],
                                  tip[2] + m.dt * velocity[2]};
            phi = mGeometry.signedDistance(next, tipNext, normal);
            if (phi >= 0) continue;
            fn = cells * nodeShare * -phi / (m.dt * m.dt);
        } else {
            phi = mGeometry.signedDistance(x, tip, normal);
            if (phi >= 0) continue;
            fn = mStiffness * -phi;
        }
        const Vec3 rel = {m.vx[n] - velocity[0], m.vy[n] - velocity[1], m.vz[n] - velocity[2]};
        if (!mConstraint) mPenaltyEnergy += 0.5 * fn * -phi;
        NodeLoad load{n, {}};
        const Vec3 f = pointForce(normal, fn, rel, cells * nodeShare, m.dt);
        for (int i = 0; i < 3; ++i) {
            load.f[i] = f[i];
            onPick[i] -= f[i];
        }
        m.nodeLoads.push_back(load);
        ++mInContact;
        mDeepest = std::max(mDeepest, -phi);
    }
    return onPick;
}

Vec3 PickContact::applyFaces(RockModel& m, const Vec3& tip, const Vec3& velocity) {
    const double h = m.dynamics.voxelSize, nodeShare = m.cellMass / 8.0;
    const int q = mFaceRows;
    const double kPoint = mStiffness / double(q * q);
    const auto alive = [&](uint32_t e) {
        return e != kNoIndex && m.status[e] == static_cast<uint8_t>(CellStatus::Active);
    };
    if (mSlot.size() < m.numNodes) mSlot.assign(m.numNodes, kNoIndex);
    const size_t first = m.nodeLoads.size();
    Vec3 onPick = {0, 0, 0};
    for (const Face& f : mFaces) {
        if (!alive(f.cell) || alive(f.across)) continue;
        Vec3 x[4], v[4];
        double mass = 0;
        for (int c = 0; c < 4; ++c) {
            const uint32_t n = f.node[c];
            const Ijk& p = m.topology.nodeIjk[n];
            x[c] = {p.i * h + m.ux[n], p.j * h + m.uy[n], p.k * h + m.uz[n]};
            v[c] = {m.vx[n], m.vy[n], m.vz[n]};
            mass += 0.25 * m.nodeCellCount[n] * nodeShare;
        }
        // No point of the face is farther than its half-diagonal (and a little for a deformed
        // face) from its centre: a centre farther than that from the pick keeps them all out.
        Vec3 centre = {0, 0, 0}, normal;
        for (int c = 0; c < 4; ++c)
            for (int d = 0; d < 3; ++d) centre[d] += 0.25 * x[c][d];
        if (mGeometry.signedDistance(centre, tip, normal) > 0.75 * h) continue;
        const double pointMass = mass / double(q * q);
        for (int r = 0; r < q; ++r)
            for (int s = 0; s < q; ++s) {
                const double xi = (r + 0.5) / q, eta = (s + 0.5) / q;
                const double N[4] = {(1 - xi) * (1 - eta), xi * (1 - eta), (1 - xi) * eta, xi * eta};
                Vec3 xp = {0, 0, 0}, vp = {0, 0, 0};
                for (int c = 0; c < 4; ++c)
                    for (int d = 0; d < 3; ++d) {
                        xp[d] += N[c] * x[c][d];
                        vp[d] += N[c] * v[c][d];
                    }
                const double phi = mGeometry.signedDistance(xp, tip, normal);
                if (phi >= 0) continue;
                const double fn = kPoint * -phi;
                const Vec3 rel = {vp[0] - velocity[0], vp[1] - velocity[1], vp[2] - velocity[2]};
                mPenaltyEnergy += 0.5 * fn * -phi;
                const Vec3 fp = pointForce(normal, fn, rel, pointMass, m.dt);
                for (int d = 0; d < 3; ++d) onPick[d] -= fp[d];
                for (int c = 0; c < 4; ++c) {
                    uint32_t& slot = mSlot[f.node[c]];
                    if (slot == kNoIndex) {
                        slot = uint32_t(m.nodeLoads.size());
                        m.nodeLoads.push_back(NodeLoad{f.node[c], {0, 0, 0}});
                    }
                    for (int d = 0; d < 3; ++d) m.nodeLoads[slot].f[d] += N[c] * fp[d];
                }
                ++mInContact;
                mDeepest = std::max(mDeepest, -phi);
            }
    }
    for (size_t i = first; i < m.nodeLoads.size(); ++i) mSlot[m.nodeLoads[i].node] = kNoIndex;
    return onPick;
}

} // namespace jetpick
