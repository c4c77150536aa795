#include "coupling/PickWall.h"

#include <algorithm>
#include <cmath>

namespace jetpick {

PickWall::PickWall(const PickGeometry& pick, const JetLayout& layout, const Box& region, double spacing,
                   double reach)
    : mPick(std::make_unique<PickGeometry>(pick)), mLayout(layout) {
    // Is the exit on the pick (a bored nozzle)? Then its bore is a hole in the wall.
    Vec3 n;
    mBored = pick.signedDistance(layout.exit, {0.0, 0.0, 0.0}, n) < spacing;
    mBoreRadius = layout.radius + 0.5 * spacing;
    mBoreLip = 0.5 * spacing;
    std::array<long, 3> lo{}, hi{};
    for (size_t a = 0; a < 3; ++a) {
        lo[a] = long(std::floor(region.lo[a] / spacing));
        hi[a] = long(std::ceil(region.hi[a] / spacing));
    }
    for (long i = lo[0]; i <= hi[0]; ++i)
        for (long j = lo[1]; j <= hi[1]; ++j)
            for (long k = lo[2]; k <= hi[2]; ++k) {
                const Vec3 p{(double(i) + 0.5) * spacing, (double(j) + 0.5) * spacing,
                             (double(k) + 0.5) * spacing};
                if (!region.contains(p)) continue;
                const double sd = pick.signedDistance(p, {0.0, 0.0, 0.0}, n);
                if (sd >= 0.0 || sd < -reach || inBore(p)) continue;
                mOffset.push_back(p);
            }
}

bool PickWall::inBore(const Vec3& p) const {
    if (!mBored) return false;
    const Vec3& e = mLayout.direction;
    const Vec3 q{p[0] - mLayout.exit[0], p[1] - mLayout.exit[1], p[2] - mLayout.exit[2]};
    const double s = q[0] * e[0] + q[1] * e[1] + q[2] * e[2];
    const double radial2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] - s * s;
    return s <= mBoreLip && radial2 < mBoreRadius * mBoreRadius;
}

bool PickWall::inSteel(const Vec3& p, double depth) const {
    if (!mPick) return false;
    Vec3 n;
    return mPick->signedDistance(p, {0.0, 0.0, 0.0}, n) < -depth && !inBore(p);
}

PickWall::Where PickWall::where(const Vec3& p) const {
    if (!mPick) return Where::Outside;
    if (inBore(p)) return Where::Bore;
    return mPick->contains(p, {0.0, 0.0, 0.0}) ? Where::Steel : Where::Outside;
}

void PickWall::place(sph::WallParticles& wall, size_t first, const Vec3& tip, const Vec3& velocity) const {
    if (wall.size() != first + mOffset.size()) {
        wall.truncate(first);
        for (size_t p = 0; p < mOffset.size(); ++p) wall.append(0.0, 0.0, 0.0, kPickOwner);
    }
    for (size_t p = 0; p < mOffset.size(); ++p) {
        const size_t w = first + p;
        wall.x[w] = tip[0] + mOffset[p][0];
        wall.y[w] = tip[1] + mOffset[p][1];
        wall.z[w] = tip[2] + mOffset[p][2];
        wall.vx[w] = velocity[0];
        wall.vy[w] = velocity[1];
        wall.vz[w] = velocity[2];
    }
}

size_t PickWall::pushOut(sph::ParticleSet& water, double mass, const Vec3& tip, const Vec3& velocity,
                         double& farthest, std::vector<uint32_t>* pushedIndices) {
    farthest = 0.0;
    if (pushedIndices) pushedIndices->clear();
    if (!mPick) return 0;
    // Which particles are in the steel (in parallel); the pushes in order, so that the impulse's
    // sum does not depend on the thread count.
    std::vector<uint8_t> inside(water.size(), 0);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < water.size(); ++i)
        inside[i] = inSteel({water.x[i] - tip[0], water.y[i] - tip[1], water.z[i] - tip[2]});
    size_t pushed = 0;
    for (size_t i = 0; i < water.size(); ++i) {
        if (!inside[i]) continue;
        const Vec3 rel{water.x[i] - tip[0], water.y[i] - tip[1], water.z[i] - tip[2]};
        Vec3 n;
        const double sd = mPick->signedDistance(rel, {0.0, 0.0, 0.0}, n);
        if (sd >= 0.0) continue;
        // Just outside the surface.
        const double move = -sd * (1.0 + 1e-9) + 1e-12;
        water.x[i] += move * n[0];
        water.y[i] += move * n[1];
        water.z[i] += move * n[2];
        mImpulse[0] -= mass * (velocity[0] - water.vx[i]);
        mImpulse[1] -= mass * (velocity[1] - water.vy[i]);
        mImpulse[2] -= mass * (velocity[2] - water.vz[i]);
        water.vx[i] = velocity[0];
        water.vy[i] = velocity[1];
        water.vz[i] = velocity[2];
        farthest = std::max(farthest, move);
        if (pushedIndices) pushedIndices->push_back(uint32_t(i));
        ++pushed;
    }
    return pushed;
}

void PickWall::accumulate(const sph::WcsphFluid& fluid, size_t first, double dt) {
    const auto& fx = fluid.wallForceX();
    const auto& fy = fluid.wallForceY();
    const auto& fz = fluid.wallForceZ();
    Vec3 sum{0.0, 0.0, 0.0};
    for (const uint32_t p : fluid.activeWalls()) {
        if (p < first || p >= first + mOffset.size()) continue;
        sum[0] += fx[p];
        sum[1] += fy[p];
        sum[2] += fz[p];
    }
    for (size_t c = 0; c < 3; ++c) mImpulse[c] += sum[c] * dt;
}

Vec3 PickWall::meanForce(double duration) {
    Vec3 f{0.0, 0.0, 0.0};
    if (duration > 0.0)
        for (size_t c = 0; c < 3; ++c) f[c] = mImpulse[c] / duration;
    mImpulse = {0.0, 0.0, 0.0};
    return f;
}

} // namespace jetpick
