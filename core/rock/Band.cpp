#include "rock/Band.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace jetpick {

CutBand cutBand(const BandSpec& s) {
    if (!(s.voxelSize > 0.0)) throw std::invalid_argument("band: the cell edge (voxelSize) must be positive");
    const double h = s.voxelSize, margin = s.bandDepths * s.depth;
    auto cellsIn = [h](double length) {
        return std::max(1, static_cast<int>(std::floor(length / h + 1e-9)));
    };
    CutBand b;
    const int blockX = cellsIn(s.blockLength), halfY = cellsIn(0.5 * s.blockWidth),
              blockZ = cellsIn(s.blockHeight);
    const auto above = [h](double x) { return static_cast<int>(std::ceil(x / h - 1e-9)); };
    int wantX = above(s.travel + margin), wantLoY = above(margin), wantHiY = wantLoY;
    int wantZ = above(s.depth + margin);
    const bool cover =
        s.coverHi[0] > s.coverLo[0] && s.coverHi[1] > s.coverLo[1] && s.coverHi[2] > s.coverLo[2];
    if (cover) {
        wantX = std::max(wantX, above(s.coverHi[0]));
        wantLoY = std::max(wantLoY, above(-s.coverLo[1]));
        wantHiY = std::max(wantHiY, above(s.coverHi[1]));
        wantZ = std::max(wantZ, above(-s.coverLo[2]));
    }
    b.lo = {0, -std::min(wantLoY, halfY), -std::min(wantZ, blockZ)};
    b.hi = {std::min(wantX, blockX), std::min(wantHiY, halfY), 0};
    b.blockFace[0] = true; // the pick enters through the block's end face
    b.blockFace[1] = wantX >= blockX;
    b.blockFace[2] = wantLoY >= halfY;
    b.blockFace[3] = wantHiY >= halfY;
    b.blockFace[4] = wantZ >= blockZ;
    b.blockFace[5] = true;
    return b;
}

std::vector<Ijk> bandCells(const CutBand& b) {
    return boxCells(b.lo, b.hi);
}

void applyBandBoundary(RockModel& m, const CutBand& b, const std::string& kind, double springDistance) {
    if (kind != "absorbing" && kind != "fixed") throw std::invalid_argument("rock boundary '" + kind + "'");
    m.velocityBoundaries.clear();
    m.dashpots.clear();
    const int lo[3] = {b.lo.i, b.lo.j, b.lo.k}, hi[3] = {b.hi.i, b.hi.j, b.hi.k};
    const double h = m.dynamics.voxelSize;
    const double rho = m.material.density * m.dynamics.massScaling;
    const double nu = m.material.poisson;
    const double cp = m.pWaveSpeed, cs = cp * std::sqrt((1.0 - 2.0 * nu) / (2.0 * (1.0 - nu)));
    const double springPerArea = springDistance > 0 ? m.material.shear / springDistance : 0.0;

    // Which faces get which treatment.
    bool fixedFace[6] = {}, dashpotFace[6] = {};
    for (int f = 0; f < 5; ++f) { // the top (5) stays free
        if (b.blockFace[f])
            fixedFace[f] = f == 4;
        else
            (kind == "fixed" ? fixedFace : dashpotFace)[f] = true;
    }

    VelocityBoundary fixed[3] = {{"fixed_x", {}, 0, 0.0, 0.0, 0.0},
                                 {"fixed_y", {}, 1, 0.0, 0.0, 0.0},
                                 {"fixed_z", {}, 2, 0.0, 0.0, 0.0}};
    for (size_t n = 0; n < m.numNodes; ++n) {
        const Ijk& p = m.topology.nodeIjk[n];
        const int c[3] = {p.i, p.j, p.k};
        bool isFixed = false;
        double coeff[3] = {0, 0, 0}, stiff[3] = {0, 0, 0};
        for (int axis = 0; axis < 3; ++axis)
            for (int side = 0; side < 2; ++side) {
                const int f = 2 * axis + side;
                if (c[axis] != (side ? hi[axis] : lo[axis])) continue;
                if (fixedFace[f]) isFixed = true;
                if (!dashpotFace[f]) continue;
                // The node's share of the face: a quarter of each face cell it touches.
                const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
                int touching = 0;
                for (int d1 = -1; d1 <= 0; ++d1)
                    for (int d2 = -1; d2 <= 0; ++d2) {
                        const int q1 = c[a1] + d1, q2 = c[a2] + d2;
                        touching += (q1 >= lo[a1] && q1 < hi[a1] && q2 >= lo[a2] && q2 < hi[a2]) ? 1 : 0;
                    }
                const double area = touching * 0.25 * h * h;
                for (int i = 0; i < 3; ++i) {
                    coeff[i] += rho * (i == axis ? cp : cs) * area;
                    stiff[i] += (i == axis ? 4.0 / 3.0 : 2.0 / 3.0) * springPerArea * area;
                }
            }
        if (isFixed) {
            for (auto& g : fixed) g.nodes.push_back(static_cast<uint32_t>(n));
        } else if (coeff[0] + coeff[1] + coeff[2] > 0) {
            m.dashpots.push_back({static_cast<uint32_t>(n),
                                  {coeff[0], coeff[1], coeff[2]},
                                  {stiff[0], stiff[1], stiff[2]},
                                  {m.ux[n], m.uy[n], m.uz[n]}});
        }
    }
    for (auto& g : fixed)
        if (!g.nodes.empty()) m.velocityBoundaries.push_back(std::move(g));
}

namespace {

/// The energy a spring stores at its node's displacement, J.
double springEnergy(const RockModel& r, const Dashpot& dp) {
    const double u[3] = {r.ux[dp.node], r.uy[dp.node], r.uz[dp.node]};
    double e = 0;
    for (int i = 0; i < 3; ++i) e += 0.5 * dp.k[i] * (u[i] - dp.rest[i]) * (u[i] - dp.rest[i]);
    return e;
}

} // namespace

WindowSprings windowSprings(const RockModel& m) {
    WindowSprings s;
    for (const Dashpot& dp : m.dashpots) {
        s.byNode[ijkKey(m.topology.nodeIjk[dp.node])] = dp;
        s.stored += springEnergy(m, dp);
    }
    return s;
}

void moveBandBoundary(RockModel& m, const CutBand& b, const std::string& kind, double springDistance,
                      const WindowSprings& before) {
    m.energy.springs -= before.stored; // given back below for the springs that stay
    m.energy.frozen += before.stored;
    applyBandBoundary(m, b, kind, springDistance);
    for (Dashpot& dp : m.dashpots) {
        const auto it = before.byNode.find(ijkKey(m.topology.nodeIjk[dp.node]));
        if (it == before.byNode.end()) continue;
        for (int i = 0; i < 3; ++i) dp.rest[i] = it->second.rest[i];
        const double stored = springEnergy(m, dp);
        m.energy.springs += stored;
        m.energy.frozen -= stored;
    }
}

} // namespace jetpick
