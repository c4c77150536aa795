#include "coupling/RockWall.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <unordered_map>

namespace jetpick {
namespace {

/// Mean displacement and velocity of a cell's eight nodes.
void cellMotion(const RockModel& rock, uint32_t cell, double u[3], double v[3]) {
    u[0] = u[1] = u[2] = v[0] = v[1] = v[2] = 0.0;
    for (int a = 0; a < 8; ++a) {
        const uint32_t n = rock.topology.cellNodes[8 * size_t(cell) + size_t(a)];
        u[0] += rock.ux[n];
        u[1] += rock.uy[n];
        u[2] += rock.uz[n];
        v[0] += rock.vx[n];
        v[1] += rock.vy[n];
        v[2] += rock.vz[n];
    }
    for (int c = 0; c < 3; ++c) {
        u[c] *= 0.125;
        v[c] *= 0.125;
    }
}

/// The codes (a n + b) n + q of the points ((a, b, q) + 1/2) h / n of a cell (offsets from its
/// origin) within `reach` of one of the `dead` cells (offsets in cells).
void pointsNearDead(const std::vector<std::array<int, 3>>& dead, int n, double h, double reach,
                    std::vector<uint32_t>& out) {
    const double s = h / n;
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            for (int q = 0; q < n; ++q) {
                const double off[3] = {(a + 0.5) * s, (b + 0.5) * s, (q + 0.5) * s};
                // Distance to the nearest dead cell (the box [o h, (o + 1) h] per axis).
                double nearest2 = 1e300;
                for (const auto& o : dead) {
                    double d2 = 0;
                    for (int ax = 0; ax < 3; ++ax) {
                        const double lo = o[size_t(ax)] * h, hi = lo + h;
                        const double g = off[ax] < lo ? lo - off[ax] : (off[ax] > hi ? off[ax] - hi : 0.0);
                        d2 += g * g;
                    }
                    nearest2 = std::min(nearest2, d2);
                }
                if (nearest2 <= reach * reach) out.push_back(uint32_t((a * n + b) * n + q));
            }
}

/// 1 where a cell of the dense box `live` (dims, k fastest) has a cell that is not live within one
/// cell along every axis (one of its 26 neighbours or itself), 0 elsewhere; cells past the box's
/// faces count as live. The dead cells dilated by one along k, then j, then i.
std::vector<uint8_t> nearDead(const std::vector<uint8_t>& live, const std::array<int, 3>& dims) {
    const size_t ni = size_t(dims[0]), nj = size_t(dims[1]), nk = size_t(dims[2]);
    std::vector<uint8_t> a(live.size()), b(live.size());
    // Along k, dead from live.
    for (size_t r = 0; r < ni * nj; ++r) {
        const uint8_t* in = live.data() + r * nk;
        uint8_t* out = b.data() + r * nk;
        for (size_t k = 0; k < nk; ++k)
            out[k] = uint8_t((in[k] == 0) | (k > 0 && in[k - 1] == 0) | (k + 1 < nk && in[k + 1] == 0));
    }
    // Along j, then along i: whole rows of k at a time.
    const auto dilate = [&](const std::vector<uint8_t>& from, std::vector<uint8_t>& to, size_t n,
                            size_t stride, size_t outer) {
        for (size_t o = 0; o < outer; ++o)
            for (size_t m = 0; m < n; ++m) {
                const size_t row = (o * n + m) * stride;
                const uint8_t* mid = from.data() + row;
                const uint8_t* lo = m > 0 ? mid - stride : mid;
                const uint8_t* hi = m + 1 < n ? mid + stride : mid;
                uint8_t* out = to.data() + row;
                for (size_t c = 0; c < stride; ++c) out[c] = uint8_t(mid[c] | lo[c] | hi[c]);
            }
    };
    dilate(b, a, nj, nk, ni);
    dilate(a, b, ni, nj * nk, 1);
    return b;
}

/// The coordinates of an ijkKey().
Ijk ijkOfKey(uint64_t key) {
    const auto v = [&](int shift) { return int32_t((key >> shift) & 0x1fffffu) - (1 << 20); };
    return {v(42), v(21), v(0)};
}

} // namespace

void RockWall::rebuild(const RockModel& rock, const Box& region, sph::WallParticles& wall) {
    // What the cap and the filter hold goes to the same cells in the new wall (the rock may have
    // been renumbered since loads(), so by their voxel coordinates).
    std::vector<std::pair<uint64_t, std::array<double, 3>>> held;
    held.swap(mHeld);
    wall.clear();
    mCells.clear();
    mFaces.clear();
    mOffset.clear();
    mSlot.clear();
    const double h = rock.dynamics.voxelSize;
    const int n = std::max(1, int(std::lround(h / mSpacing)));
    const double s = h / n;
    // Cells within `reach` of a point of a cell lie within `layers` cells of it.
    const int layers = std::max(1, int(std::ceil(mReach / h - 1e-9)));
    // Grow the region by a cell so that cells straddling its edge take part.
    Box grown = region;
    for (size_t a = 0; a < 3; ++a) {
        grown.lo[a] -= h;
        grown.hi[a] += h;
    }
    // The live cells that can carry wall particles: inside the grown region.
    std::vector<uint32_t> candidates;
    std::array<int, 3> boxLo{INT32_MAX, INT32_MAX, INT32_MAX}, boxHi{INT32_MIN, INT32_MIN, INT32_MIN};
    for (size_t e = 0; e < rock.numCells; ++e) {
        if (rock.status[e] != uint8_t(CellStatus::Active)) continue;
        const Ijk& c = rock.topology.cellIjk[e];
        if (!grown.contains({(c.i + 0.5) * h, (c.j + 0.5) * h, (c.k + 0.5) * h})) continue;
        candidates.push_back(uint32_t(e));
        const int ijk[3] = {c.i, c.j, c.k};
        for (size_t a = 0; a < 3; ++a) {
            boxLo[a] = std::min(boxLo[a], ijk[a] - layers);
            boxHi[a] = std::max(boxHi[a], ijk[a] + layers);
        }
    }
    // The live cells around them (`layers` deep) as a dense box: the neighbour tests below are
    // then array reads, not tree lookups.
    std::array<int, 3> dims{0, 0, 0};
    if (!candidates.empty())
        for (size_t a = 0; a < 3; ++a) dims[a] = boxHi[a] - boxLo[a] + 1;
    const size_t boxCells =
        static_cast<size_t>(dims[0]) * static_cast<size_t>(dims[1]) * static_cast<size_t>(dims[2]);
    std::vector<uint8_t> liveBox(boxCells, 0);
    const auto boxIndex = [&](const Ijk& c, size_t& at) {
        const int i = c.i - boxLo[0], j = c.j - boxLo[1], k = c.k - boxLo[2];
        if (i < 0 || j < 0 || k < 0 || i >= dims[0] || j >= dims[1] || k >= dims[2]) return false;
        at = (size_t(i) * size_t(dims[1]) + size_t(j)) * size_t(dims[2]) + size_t(k);
        return true;
    };
    // The live cells of the box are all the wall depends on: intact() watches them.
    mWatched.clear();
    for (size_t e = 0; e < rock.numCells; ++e) {
        size_t at = 0;
        if (rock.status[e] == uint8_t(CellStatus::Active) && boxIndex(rock.topology.cellIjk[e], at)) {
            liveBox[at] = 1;
            mWatched.push_back(uint32_t(e));
        }
    }
    const auto live = [&](const Ijk& c) {
        size_t at = 0;
        return boxIndex(c, at) ? liveBox[at] != 0 : liveCell(rock, c);
    };
    // Each candidate's absent or eroded neighbours, in parallel. With one layer they are a 26-bit
    // mask, and the points that a mask leaves in reach are worked out once per mask for the run
    // (a surface has few kinds of cells: faces, edges, corners); with more layers, per cell.
    // Then the points are appended in cell order, so the wall is the same on any thread count.
    const bool masked = layers == 1;
    if (mMaskVoxel != h) {
        mPointsOfMask.clear();
        mMaskVoxel = h;
    }
    // The neighbour offsets; with one layer, bit b of a mask stands for around[b].
    std::vector<std::array<int, 3>> around;
    for (int a = -layers; a <= layers; ++a)
        for (int b = -layers; b <= layers; ++b)
            for (int q = -layers; q <= layers; ++q)
                if (a || b || q) around.push_back({a, b, q});
    std::vector<uint32_t> mask(candidates.size(), 0);
    std::vector<std::vector<uint32_t>> points(masked ? 0 : candidates.size());
    // The candidates with no dead cell among their neighbours (most of them: the rock inside its
    // surface) are found by one dilation of the dead cells over the box, not by 26 lookups each.
    // A candidate's neighbours lie inside the box (it is `layers` wider than the candidates).
    const std::vector<uint8_t> nearAny = masked ? nearDead(liveBox, dims) : std::vector<uint8_t>{};
#pragma omp parallel
    {
        std::vector<std::array<int, 3>> dead;
#pragma omp for schedule(dynamic, 64)
        for (size_t k = 0; k < candidates.size(); ++k) {
            const Ijk& c = rock.topology.cellIjk[candidates[k]];
            if (masked) {
                size_t at = 0;
                if (boxIndex(c, at) && !nearAny[at]) continue; // mask[k] stays 0
            }
            dead.clear();
            uint32_t bits = 0;
            for (size_t b = 0; b < around.size(); ++b) {
                const auto& o = around[b];
                if (live({c.i + o[0], c.j + o[1], c.k + o[2]})) continue;
                if (masked)
                    bits |= uint32_t(1) << b;
                else
                    dead.push_back(o);
            }
            // Without a mask, any nonzero value says that the cell has a dead neighbour.
            mask[k] = masked ? bits : uint32_t(!dead.empty());
            if (!masked && !dead.empty()) pointsNearDead(dead, n, h, mReach, points[k]);
        }
    }
    const auto pointsOf = [&](size_t k) -> const std::vector<uint32_t>& {
        if (!masked) return points[k];
        auto it = mPointsOfMask.find(mask[k]);
        if (it == mPointsOfMask.end()) {
            std::vector<std::array<int, 3>> dead;
            for (size_t b = 0; b < around.size(); ++b)
                if (mask[k] & (uint32_t(1) << b)) dead.push_back(around[b]);
            std::vector<uint32_t> found;
            pointsNearDead(dead, n, h, mReach, found);
            it = mPointsOfMask.emplace(mask[k], std::move(found)).first;
        }
        return it->second;
    };
    for (size_t k = 0; k < candidates.size(); ++k) {
        if (mask[k] == 0) continue;
        const std::vector<uint32_t>& found = pointsOf(k);
        if (found.empty()) continue;
        const uint32_t e = candidates[k], slot = uint32_t(mCells.size());
        const Ijk& c = rock.topology.cellIjk[e];
        double u[3], v[3];
        cellMotion(rock, e, u, v);
        for (const uint32_t code : found) {
            const int a = int(code) / (n * n), b = (int(code) / n) % n, q = int(code) % n;
            const double off[3] = {(a + 0.5) * s, (b + 0.5) * s, (q + 0.5) * s};
            mOffset.push_back({off[0], off[1], off[2]});
            mSlot.push_back(slot);
            wall.append(c.i * h + off[0] + u[0], c.j * h + off[1] + u[1], c.k * h + off[2] + u[2], e, v[0],
                        v[1], v[2]);
        }
        mCells.push_back(e);
        uint8_t faces = 0;
        for (int f = 0; f < 6; ++f) {
            Ijk nb = c;
            (f < 2 ? nb.i : f < 4 ? nb.j : nb.k) += f % 2 ? 1 : -1;
            faces += uint8_t(!live(nb));
        }
        mFaces.push_back(faces);
    }
    mImpulse.assign(mCells.size(), {0.0, 0.0, 0.0});
    // Each held impulse goes to its cell; a cell that has left the wall (eroded) hands it to the
    // cell behind it along the impulse's largest component, the rock the water now presses on, when
    // that one is in the wall, and else it is lost. In mHeld's order, so runs repeat exactly.
    if (!held.empty()) {
        std::unordered_map<uint64_t, size_t> slotOf;
        for (size_t k = 0; k < mCells.size(); ++k)
            slotOf.emplace(ijkKey(rock.topology.cellIjk[mCells[k]]), k);
        std::vector<uint8_t> holds(mCells.size(), 0);
        for (const auto& [key, j] : held) {
            auto it = slotOf.find(key);
            if (it == slotOf.end()) {
                const int a = std::abs(j[0]) >= std::max(std::abs(j[1]), std::abs(j[2])) ? 0
                              : std::abs(j[1]) >= std::abs(j[2])                         ? 1
                                                                                         : 2;
                Ijk behind = ijkOfKey(key);
                (a == 0 ? behind.i : a == 1 ? behind.j : behind.k) += j[size_t(a)] > 0.0 ? 1 : -1;
                it = slotOf.find(ijkKey(behind));
            }
            if (it == slotOf.end()) {
                mWithheld += std::sqrt(j[0] * j[0] + j[1] * j[1] + j[2] * j[2]);
                continue;
            }
            for (size_t c = 0; c < 3; ++c) mImpulse[it->second][c] += j[c];
            holds[it->second] = 1;
        }
        // A rebuild before the next loads() hands it on again.
        for (size_t k = 0; k < mCells.size(); ++k)
            if (holds[k]) mHeld.push_back({ijkKey(rock.topology.cellIjk[mCells[k]]), mImpulse[k]});
    }
    mPressureTime.assign(mTrackPressure ? mCells.size() : 0, 0.0);
    mWetTime.assign(mTrackPressure ? mCells.size() : 0, 0.0);
}

double RockWall::held() const {
    double sum = 0;
    for (const auto& j : mImpulse) sum += std::sqrt(j[0] * j[0] + j[1] * j[1] + j[2] * j[2]);
    return sum;
}

bool RockWall::intact(const RockModel& rock) const {
    for (const uint32_t e : mWatched)
        if (e >= rock.numCells || rock.status[e] != uint8_t(CellStatus::Active)) return false;
    return true;
}

void RockWall::follow(const RockModel& rock, sph::WallParticles& wall) const {
    const double h = rock.dynamics.voxelSize;
    std::vector<std::array<double, 6>> motion(mCells.size());
#pragma omp parallel
    {
#pragma omp for schedule(static)
        for (size_t k = 0; k < mCells.size(); ++k) {
            double u[3], v[3];
            cellMotion(rock, mCells[k], u, v);
            motion[k] = {u[0], u[1], u[2], v[0], v[1], v[2]};
        }
#pragma omp for schedule(static)
        for (size_t p = 0; p < mSlot.size(); ++p) {
            const Ijk& c = rock.topology.cellIjk[wall.owner[p]];
            const auto& m = motion[mSlot[p]];
            wall.x[p] = c.i * h + mOffset[p][0] + m[0];
            wall.y[p] = c.j * h + mOffset[p][1] + m[1];
            wall.z[p] = c.k * h + mOffset[p][2] + m[2];
            wall.vx[p] = m[3];
            wall.vy[p] = m[4];
            wall.vz[p] = m[5];
        }
    }
}

bool liveCell(const RockModel& rock, const Ijk& c) {
    const uint32_t idx = rock.index->cellIndex(c);
    return idx != kNoIndex && rock.status[idx] == uint8_t(CellStatus::Active);
}

bool inIntactRock(const RockModel& rock, double x, double y, double z) {
    const double inv = 1.0 / rock.dynamics.voxelSize;
    return liveCell(rock, {int(std::floor(x * inv)), int(std::floor(y * inv)), int(std::floor(z * inv))});
}

void RockWall::accumulate(const sph::WcsphFluid& fluid, double dt) {
    const auto& fx = fluid.wallForceX();
    const auto& fy = fluid.wallForceY();
    const auto& fz = fluid.wallForceZ();
    for (const uint32_t p : fluid.activeWalls()) {
        if (p >= mSlot.size()) continue; // not the rock's
        auto& j = mImpulse[mSlot[p]];
        j[0] += fx[p] * dt;
        j[1] += fy[p] * dt;
        j[2] += fz[p] * dt;
    }
    if (!mTrackPressure) return;
    const auto& pressure = fluid.wallPressure();
    for (const uint32_t p : fluid.activeWalls()) {
        if (p >= mSlot.size() || !(pressure[p] > 0.0)) continue;
        mPressureTime[mSlot[p]] += pressure[p] * dt;
        mWetTime[mSlot[p]] += dt;
    }
}

std::array<double, 3> RockWall::loads(const RockModel& rock, double duration, std::vector<NodeLoad>& out,
                                      std::vector<WetCell>* wet) {
    out.clear();
    if (wet) wet->clear();
    if (mTrackPressure)
        for (size_t k = 0; k < mCells.size(); ++k) {
            if (wet && mWetTime[k] > 0.0) wet->push_back({mCells[k], mPressureTime[k] / mWetTime[k]});
            mPressureTime[k] = mWetTime[k] = 0.0;
        }
    std::array<double, 3> total{0, 0, 0};
    // One load per node, summed over its wetted cells in a fixed order; the node's entry through a
    // table over the nodes that is all kNone between calls.
    constexpr uint32_t kNone = ~uint32_t(0);
    if (mNodeSlot.size() < rock.numNodes) mNodeSlot.assign(rock.numNodes, kNone);
    mHeld.clear();
    const double face = rock.dynamics.voxelSize * rock.dynamics.voxelSize;
    // The filter delivers this share of each cell's store over the batch (all of it without one).
    const double share = mFilter > 0.0 ? -std::expm1(-duration / mFilter) : 1.0;
    for (size_t k = 0; k < mCells.size(); ++k) {
        double f[3] = {share * mImpulse[k][0] / duration, share * mImpulse[k][1] / duration,
                       share * mImpulse[k][2] / duration};
        if (f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0) continue;
        std::array<double, 3> keep{(1.0 - share) * mImpulse[k][0], (1.0 - share) * mImpulse[k][1],
                                   (1.0 - share) * mImpulse[k][2]};
        bool held = share < 1.0;
        if (mCap > 0.0) {
            const double most = mCap * face * std::max(1, int(mFaces[k]));
            const double size = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
            if (size > most) {
                const double scale = most / size;
                for (int c = 0; c < 3; ++c) {
                    keep[size_t(c)] += f[c] * (1.0 - scale) * duration;
                    f[c] *= scale;
                }
                held = true;
                ++mCappedLoads;
            }
        }
        if (held) mHeld.push_back({ijkKey(rock.topology.cellIjk[mCells[k]]), keep});
        ++mCellLoads;
        mDelivered += std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) * duration;
        for (int a = 0; a < 8; ++a) {
            const uint32_t n = rock.topology.cellNodes[8 * size_t(mCells[k]) + size_t(a)];
            uint32_t& slot = mNodeSlot[n];
            if (slot == kNone) {
                slot = uint32_t(out.size());
                out.push_back({n, {0.0, 0.0, 0.0}});
            }
            for (int c = 0; c < 3; ++c) out[slot].f[c] += 0.125 * f[c];
        }
        for (int c = 0; c < 3; ++c) total[size_t(c)] += f[c];
        mImpulse[k] = keep;
    }
    for (const NodeLoad& l : out) mNodeSlot[l.node] = kNone;
    return total;
}

} // namespace jetpick
