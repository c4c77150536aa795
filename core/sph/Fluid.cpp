#include "sph/Fluid.h"

#include "sph/PairLanes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>

namespace jetpick::sph {

using lanes::VecD;

WcsphFluid::WcsphFluid(const FluidParams& params) : mParams(params) {
    if (!(params.spacing > 0.0) || !(params.smoothingRatio > 0.0))
        throw std::invalid_argument("water: particle spacing and smoothing ratio must be positive");
    mKernel = Kernel(params.kernel, params.smoothingRatio * params.spacing);
    mMass = params.eos.rho0 * params.spacing * params.spacing * params.spacing;
    mMinDensity = 0.9 * params.eos.rho0;
    mCullMargin = 0.25 * mKernel.support();
}

void WcsphFluid::cullWalls() {
    const ParticleSet& p = mParticles;
    const size_t n = p.size(), nw = mWall.size();
    mActive.clear();
    mCulledVersion = mWall.version;
    mCulledSize = nw;
    mDrift = 0.0;
    mWallSpeed = 0.0;
    for (size_t w = 0; w < nw; ++w)
        mWallSpeed = std::max(mWallSpeed, std::sqrt(mWall.vx[w] * mWall.vx[w] + mWall.vy[w] * mWall.vy[w] +
                                                    mWall.vz[w] * mWall.vz[w]));
    if (n == 0 || nw == 0) return;
    if (!mParams.wallCulling) {
        for (size_t w = 0; w < nw; ++w) mActive.push_back(uint32_t(w));
        return;
    }
    // The walls within support + margin of a water particle, exactly: a cell list of that edge.
    const double reach = mKernel.support() + mCullMargin, reach2 = reach * reach;
    CellList grid, walls;
    grid.build(p.x.data(), p.y.data(), p.z.data(), n, reach);
    walls.buildOnGrid(grid, mWall.x.data(), mWall.y.data(), mWall.z.data(), nw);
    const std::vector<uint32_t>& order = grid.order();
    std::vector<uint8_t> near(nw, 0);
#pragma omp parallel for schedule(dynamic, 256)
    for (size_t k = 0; k < walls.order().size(); ++k) {
        const size_t w = walls.order()[k];
        bool found = false;
        for (const auto& range : grid.neighbourRanges(walls.sortedCell()[k])) {
            for (uint32_t f = range[0]; f < range[1] && !found; ++f) {
                const size_t i = order[f];
                const double dx = mWall.x[w] - p.x[i], dy = mWall.y[w] - p.y[i], dz = mWall.z[w] - p.z[i];
                found = dx * dx + dy * dy + dz * dz <= reach2;
            }
            if (found) break;
        }
        near[w] = found;
    }
    for (size_t w = 0; w < nw; ++w)
        if (near[w]) mActive.push_back(uint32_t(w));
}

namespace {

using pairlanes::VecP;

/// What water particle i brings to its water pairs, in single precision: its position from the
/// water's float origin (the arrays' first particle), its velocity, its density less rho0, p/rho^2,
/// alpha c / 2 and 1 / (2 rho).
struct SelfF {
    float x, y, z, vx, vy, vz, rho, pr, alphaC, halfInvRho;
};

/// The gathered water arrays in single precision (GatheredF).
struct NeighboursF {
    const float *x, *y, *z, *vx, *vy, *vz, *rho, *vol, *pr, *alphaC, *halfInvRho;
};

/// Particle i's water-pair sums. The pair forces' terms are summed in double (pairlanes::
/// addWidened), so that the two sides of a pair cancel exactly; the rates' in float lanes. All are
/// without the kernel's gradScale (the sums times gradScale are the sums with F).
struct SumsF {
    VecP drho{}, diffusion{}, de{};
    VecP packing{};        ///< sum_j V_j W_ij / norm, the water pairs' only (WcsphFluid::packing())
    VecD fx{}, fy{}, fz{}; ///< sum_j coef_ij x_ij, the negated accelerations over m gradScale
    /// The wall pairs' density and energy rates, summed in double as well: the wall particles in
    /// reach, and with them the lanes their terms fall into, change with the walls' culling, and
    /// in double that changes the result by the double sums' round-off only.
    VecD drhoWide{}, deWide{};
};

struct ConstantsF {
    float support2, invH, h, eta2, beta;
};

/// Adds the pairs (i, j..j + pairlanes::kWidth - 1); with Masked, lanes at or past `end` are left
/// out. Without Viscous the pairs carry no artificial viscosity and no density diffusion: the
/// walls' pairs (a wall particle has no volume; n.rho, n.vol, n.alphaC and n.halfInvRho are not
/// read). Without Quadratic, beta = 0 and its term is left out. The same operations on the same
/// float inputs from both sides of a pair give its force term exactly negated (wallForceSums is
/// the other side of the wall pairs).
template <KernelKind K, bool Masked, bool Viscous, bool Quadratic>
[[gnu::always_inline]] inline void addPairs(const SelfF& s, const NeighboursF& n, size_t j, size_t end,
                                            const Kernel& kernel, const ConstantsF& k, SumsF& sum) {
    using T = VecP;
    const T dx = s.x - pairlanes::load(n.x + j), dy = s.y - pairlanes::load(n.y + j),
            dz = s.z - pairlanes::load(n.z + j);
    const T r2 = dx * dx + dy * dy + dz * dz;
    // Lanes outside the support contribute nothing: skip a chunk that has none inside.
    if (!pairlanes::anyLess(r2, k.support2)) return;
    const T q = pairlanes::vsqrt(r2) * k.invH;
    T f = kernel.gradientShapeAt<K>(q); // the self pair: x_ij = 0
    if constexpr (Masked) {
        f = pairlanes::firstLanes(f, int(end - j));
    } else {
        (void)end;
    }
    const T dvx = s.vx - pairlanes::load(n.vx + j), dvy = s.vy - pairlanes::load(n.vy + j),
            dvz = s.vz - pairlanes::load(n.vz + j);
    const T vdotx = dvx * dx + dvy * dy + dvz * dz;
    if constexpr (Viscous)
        sum.drho += vdotx * f;
    else
        pairlanes::addWidened(sum.drhoWide, T(vdotx * f));
    T coef = s.pr + pairlanes::load(n.pr + j);
    if constexpr (Viscous) {
        // The self pair's lane counts here (W(0) V_i): packing is the SPH sum of the volumes.
        T value = kernel.valueShapeAt<K>(q);
        if constexpr (Masked) value = pairlanes::firstLanes(value, int(end - j));
        const T vol = pairlanes::load(n.vol + j);
        sum.packing += vol * value;
        sum.diffusion += vol * (pairlanes::load(n.rho + j) - s.rho) * f;
        const T mu = k.h * vdotx / (r2 + k.eta2);
        // Pi = (-alpha cbar mu + beta mu^2) <1/rho>, with cbar and <1/rho> the means of the pair's
        // sound speeds and 1/rho (the halves are in the gathered arrays).
        T viscous = -(s.alphaC + pairlanes::load(n.alphaC + j)) * mu;
        if constexpr (Quadratic) viscous += k.beta * mu * mu;
        viscous *= s.halfInvRho + pairlanes::load(n.halfInvRho + j);
        coef += vdotx < 0.0f ? viscous : T{};
    }
    coef *= f;
    pairlanes::addWidened(sum.fx, T(coef * dx));
    pairlanes::addWidened(sum.fy, T(coef * dy));
    pairlanes::addWidened(sum.fz, T(coef * dz));
    if constexpr (Viscous)
        sum.de += coef * vdotx;
    else
        pairlanes::addWidened(sum.deWide, T(coef * vdotx));
}

/// Particle i's sums over the particles of `cells` in its nine neighbour ranges; returns the pairs
/// evaluated.
template <KernelKind K, bool Viscous, bool Quadratic>
size_t sumPairs(const SelfF& self, const CellList& cells, uint32_t cell, const NeighboursF& neighbours,
                const Kernel& kernel, const ConstantsF& constants, SumsF& sums) {
    // Local copies: the sums stay in registers and the array pointers need no reload after each
    // update (through references the compiler must assume they alias).
    const SelfF s = self;
    const NeighboursF nb = neighbours;
    const ConstantsF k = constants;
    SumsF v = sums;
    size_t pairs = 0;
    for (const auto& range : cells.neighbourRanges(cell)) {
        const size_t first = range[0], last = range[1];
        size_t j = first;
        for (; j + pairlanes::kWidth <= last; j += pairlanes::kWidth)
            addPairs<K, false, Viscous, Quadratic>(s, nb, j, last, kernel, k, v);
        if (j < last) addPairs<K, true, Viscous, Quadratic>(s, nb, j, last, kernel, k, v);
        pairs += last - first;
    }
    sums = v;
    return pairs;
}

/// Calls visit(j, dx, dy, dz, q, valid) for each group of pairlanes::kWidth water particles in the
/// nine neighbour ranges of `cell` with any lane inside the support of the point (x, y, z) (float,
/// from the water's origin): x less the particles' positions, q = r/h, and the lanes of the range
/// (1..kWidth; the others belong to the next range or the padding).
template <class Visit>
[[gnu::always_inline]] inline void forEachGroup(const CellList& cells, uint32_t cell, float x, float y,
                                                float z, const NeighboursF& n, const ConstantsF& k,
                                                Visit&& visit) {
    for (const auto& range : cells.neighbourRanges(cell)) {
        const size_t last = range[1];
        for (size_t j = range[0]; j < last; j += pairlanes::kWidth) {
            const VecP dx = x - pairlanes::load(n.x + j), dy = y - pairlanes::load(n.y + j),
                       dz = z - pairlanes::load(n.z + j);
            const VecP r2 = dx * dx + dy * dy + dz * dz;
            if (!pairlanes::anyLess(r2, k.support2)) continue;
            visit(j, dx, dy, dz, VecP(pairlanes::vsqrt(r2) * k.invH),
                  int(std::min<size_t>(last - j, pairlanes::kWidth)));
        }
    }
}

/// The Shepard sums of the water's pressure around a wall particle at (x, y, z): sum_f p_f W and
/// sum_f W, with W / norm for W (the norm cancels in the ratio).
template <KernelKind K>
std::array<double, 2> shepardSums(const Kernel& kernel, const CellList& cells, uint32_t cell, float x,
                                  float y, float z, const NeighboursF& n, const float* pressure,
                                  const ConstantsF& k) {
    VecP pw{}, w{};
    forEachGroup(cells, cell, x, y, z, n, k, [&](size_t j, VecP, VecP, VecP, VecP q, int valid) {
        const VecP value = pairlanes::firstLanes(kernel.valueShapeAt<K>(q), valid);
        pw += pairlanes::load(pressure + j) * value;
        w += value;
    });
    return {pairlanes::sum(pw), pairlanes::sum(w)};
}

/// The wall particle's side of its pairs with the water: sum_f (P_w + P_f) F' x_wf, x_wf the
/// wall's position less the water's, F' the kernel's gradient shape, P = p / rho^2; the same float
/// terms as the water's addPairs, negated, summed in double.
template <KernelKind K>
std::array<double, 3> wallForceSums(const Kernel& kernel, const CellList& cells, uint32_t cell, float x,
                                    float y, float z, float prWall, const NeighboursF& n,
                                    const ConstantsF& k) {
    VecD fx{}, fy{}, fz{};
    forEachGroup(cells, cell, x, y, z, n, k, [&](size_t j, VecP dx, VecP dy, VecP dz, VecP q, int valid) {
        const VecP f = pairlanes::firstLanes(kernel.gradientShapeAt<K>(q), valid);
        const VecP coef = (prWall + pairlanes::load(n.pr + j)) * f;
        pairlanes::addWidened(fx, VecP(coef * dx));
        pairlanes::addWidened(fy, VecP(coef * dy));
        pairlanes::addWidened(fz, VecP(coef * dz));
    });
    return {lanes::sum(fx), lanes::sum(fy), lanes::sum(fz)};
}

} // namespace

void WcsphFluid::GatheredF::resize(size_t n) {
    // Every entry below n is written by the fetch; the spare lanes are zero.
    for (std::vector<float>* g : {&x, &y, &z, &vx, &vy, &vz, &rho, &vol, &pr, &alphaC, &halfInvRho, &p}) {
        g->resize(n + size_t(pairlanes::kWidth));
        std::fill(g->begin() + std::ptrdiff_t(n), g->end(), 0.0f);
    }
}

void WcsphFluid::computeRates() {
    ParticleSet& p = mParticles;
    const size_t n = p.size();
    const WaterEos& eos = mParams.eos;
    const double h = mKernel.h;
    const ConstantsF k{float(mKernel.support2), float(1.0 / h), float(h), float(0.01 * h * h),
                       float(mParams.beta)};
    // Water-wall pairs are inviscid (sumPairs<K, false>): the wall is free-slip (water's own
    // viscosity is negligible at these Reynolds numbers, and the artificial viscosity of a
    // sliding pair has a normal part that lifts the film off the wall).
    const bool wendland = mKernel.kind == KernelKind::WendlandC2, quadratic = mParams.beta != 0.0;

    // Sort the water by cell; sort the wall particles within reach into the same cells.
    mCells.build(p.x.data(), p.y.data(), p.z.data(), n, mKernel.support());
    p.permute(mCells.order(), mScratch);
    const std::vector<uint32_t>& fluidCell = mCells.sortedCell();
    if (mWall.version != mCulledVersion || mWall.size() != mCulledSize || mDrift > mCullMargin) cullWalls();
    const size_t na = mActive.size();
    mActiveX.resize(na);
    mActiveY.resize(na);
    mActiveZ.resize(na);
    for (size_t a = 0; a < na; ++a) {
        mActiveX[a] = mWall.x[mActive[a]];
        mActiveY[a] = mWall.y[mActive[a]];
        mActiveZ[a] = mWall.z[mActive[a]];
    }
    mWallCells.buildOnGrid(mCells, mActiveX.data(), mActiveY.data(), mActiveZ.data(), na);
    const std::vector<uint32_t>& wallCell = mWallCells.sortedCell();
    const size_t nw = mWallCells.order().size();

    // Fetch the water: EOS and the single-precision arrays of the pairs, positions from the first
    // particle's (so that a float keeps 1e-7 of the cloud's size, not of the coordinates).
    GatheredF& g = mFluidF;
    g.resize(n);
    mPressure.resize(n);
    const std::array<double, 3> origin =
        n > 0 ? std::array<double, 3>{p.x[0], p.y[0], p.z[0]} : std::array<double, 3>{};
    double maxSound = 0;
#pragma omp parallel for schedule(static) reduction(max : maxSound)
    for (size_t i = 0; i < n; ++i) {
        const double rho = p.rho[i], energyPerVolume = eos.rho0 * p.energy[i];
        double pressure, c;
        eos.state(rho, energyPerVolume, pressure, c);
        mPressure[i] = pressure;
        g.x[i] = float(p.x[i] - origin[0]);
        g.y[i] = float(p.y[i] - origin[1]);
        g.z[i] = float(p.z[i] - origin[2]);
        g.vx[i] = float(p.vx[i]);
        g.vy[i] = float(p.vy[i]);
        g.vz[i] = float(p.vz[i]);
        g.rho[i] = float(rho - eos.rho0);
        g.vol[i] = float(mMass / rho);
        g.pr[i] = float(pressure / (rho * rho));
        g.alphaC[i] = float(0.5 * mParams.alpha * c);
        g.halfInvRho[i] = float(0.5 / rho);
        g.p[i] = float(pressure);
        maxSound = std::max(maxSound, c);
    }
    mMaxSound = maxSound;
    const NeighboursF fluid{g.x.data(),  g.y.data(),      g.z.data(),         g.vx.data(),
                            g.vy.data(), g.vz.data(),     g.rho.data(),       g.vol.data(),
                            g.pr.data(), g.alphaC.data(), g.halfInvRho.data()};

    // Fetch the walls: the Shepard average of the water's pressure around each (Adami et al.),
    // then the water's force on each: the same float pair terms as the water's loop below from
    // the wall's side, so that the force on the wall is the opposite of the force on the water,
    // pair by pair, to the double sums' round-off.
    GatheredF& wg = mWallF;
    wg.resize(nw);
    mWallPosition.resize(3 * nw);
    for (std::vector<double>* r : {&mWallFx, &mWallFy, &mWallFz, &mWallP}) r->assign(mWall.size(), 0.0);
    const double forceScale = mMass * mMass * mKernel.gradScale; // m^2 gradScale: a pair sum to N
    size_t wallPairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : wallPairs)
    for (size_t w = 0; w < nw; ++w) {
        const size_t o = mActive[mWallCells.order()[w]];
        mWallPosition[3 * w] = mWall.x[o];
        mWallPosition[3 * w + 1] = mWall.y[o];
        mWallPosition[3 * w + 2] = mWall.z[o];
        const float x = float(mWall.x[o] - origin[0]), y = float(mWall.y[o] - origin[1]),
                    z = float(mWall.z[o] - origin[2]);
        const std::array<double, 2> shepard =
            wendland ? shepardSums<KernelKind::WendlandC2>(mKernel, mCells, wallCell[w], x, y, z, fluid,
                                                           g.p.data(), k)
                     : shepardSums<KernelKind::CubicSpline>(mKernel, mCells, wallCell[w], x, y, z, fluid,
                                                            g.p.data(), k);
        const bool wet = shepard[1] > 0.0; // any water within the support
        const double pw = wet ? std::max(shepard[0] / shepard[1], eos.cavitation) : 0.0;
        const double rho = wet ? eos.densityAt(pw) : eos.rho0;
        // The inviscid wall pairs read the wall's position, velocity and p/rho^2 (no density
        // diffusion across a wall, no artificial viscosity).
        wg.x[w] = x;
        wg.y[w] = y;
        wg.z[w] = z;
        wg.vx[w] = float(mWall.vx[o]);
        wg.vy[w] = float(mWall.vy[o]);
        wg.vz[w] = float(mWall.vz[o]);
        wg.pr[w] = float(pw / (rho * rho));
        if (!wet) continue; // no water within reach: no force
        for (const auto& range : mCells.neighbourRanges(wallCell[w])) wallPairs += range[1] - range[0];
        const std::array<double, 3> sums =
            wendland ? wallForceSums<KernelKind::WendlandC2>(mKernel, mCells, wallCell[w], x, y, z, wg.pr[w],
                                                             fluid, k)
                     : wallForceSums<KernelKind::CubicSpline>(mKernel, mCells, wallCell[w], x, y, z, wg.pr[w],
                                                              fluid, k);
        mWallFx[o] = -forceScale * sums[0];
        mWallFy[o] = -forceScale * sums[1];
        mWallFz[o] = -forceScale * sums[2];
        mWallP[o] = pw;
    }
    const NeighboursF walls{wg.x.data(), wg.y.data(), wg.z.data(),  wg.vx.data(), wg.vy.data(), wg.vz.data(),
                            nullptr,     nullptr,     wg.pr.data(), nullptr,      nullptr};

    for (std::vector<double>* r : {&mAx, &mAy, &mAz, &mDrho, &mDe, &mPacking})
        r->resize(n); // each written below

    // Loop over the water: each particle sums its water pairs and its wall pairs.
    const double diffusionScale = 2.0 * mParams.delta * h * eos.c, mg = mMass * mKernel.gradScale;
    size_t pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
    for (size_t i = 0; i < n; ++i) {
        const SelfF s{g.x[i],  g.y[i],   g.z[i],  g.vx[i],     g.vy[i],
                      g.vz[i], g.rho[i], g.pr[i], g.alphaC[i], g.halfInvRho[i]};
        SumsF v, vw; // the water pairs, the wall pairs
        const uint32_t cell = fluidCell[i];
        if (quadratic)
            pairs +=
                wendland
                    ? sumPairs<KernelKind::WendlandC2, true, true>(s, mCells, cell, fluid, mKernel, k, v)
                    : sumPairs<KernelKind::CubicSpline, true, true>(s, mCells, cell, fluid, mKernel, k, v);
        else
            pairs +=
                wendland
                    ? sumPairs<KernelKind::WendlandC2, true, false>(s, mCells, cell, fluid, mKernel, k, v)
                    : sumPairs<KernelKind::CubicSpline, true, false>(s, mCells, cell, fluid, mKernel, k, v);
        if (nw > 0)
            pairs += wendland ? sumPairs<KernelKind::WendlandC2, false, false>(s, mWallCells, cell, walls,
                                                                               mKernel, k, vw)
                              : sumPairs<KernelKind::CubicSpline, false, false>(s, mWallCells, cell, walls,
                                                                                mKernel, k, vw);
        // Combine. The work of a water pair is shared by its two particles; that of a wall pair
        // goes to the water particle alone (the wall has no energy), see the header.
        mDrho[i] = mg * (pairlanes::sum(v.drho) + lanes::sum(vw.drhoWide)) -
                   diffusionScale * mKernel.gradScale * pairlanes::sum(v.diffusion);
        mAx[i] = -mg * (lanes::sum(v.fx) + lanes::sum(vw.fx));
        mAy[i] = -mg * (lanes::sum(v.fy) + lanes::sum(vw.fy));
        mAz[i] = -mg * (lanes::sum(v.fz) + lanes::sum(vw.fz));
        mDe[i] = mg * (0.5 * pairlanes::sum(v.de) + lanes::sum(vw.deWide));
        mPacking[i] = mKernel.norm * pairlanes::sum(v.packing);
    }

    pairs += wallPairs;
    mPairs = pairs;
    if (!eos.needsEnergy()) std::fill(mDe.begin(), mDe.end(), 0.0);
}

size_t WcsphFluid::removeOverpacked(double maxPacking, double minDistance) {
    ParticleSet& p = mParticles;
    const size_t n = std::min(p.size(), mPacking.size());
    // Most steps have none: count before allocating anything.
    const size_t any = size_t(std::count_if(mPacking.begin(), mPacking.begin() + std::ptrdiff_t(n),
                                            [maxPacking](double v) { return v > maxPacking; }));
    if (any < 2) return 0;
    std::vector<uint8_t> over(n), remove(p.size(), 0);
    for (size_t i = 0; i < n; ++i) over[i] = mPacking[i] > maxPacking;
    // The particles are still in the cells of the last rates, moved by one step since (a few
    // per cent of the support), so the neighbour ranges of the rates hold every pair closer than
    // minDistance (well inside the support).
    const double d2 = minDistance * minDistance;
    const std::vector<uint32_t>& cell = mCells.sortedCell();
    for (size_t i = 0; i < n; ++i) {
        if (!over[i] || remove[i]) continue;
        for (const auto& range : mCells.neighbourRanges(cell[i]))
            for (uint32_t j = range[0]; j < range[1]; ++j) {
                if (j == i || !over[j] || remove[j]) continue;
                const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], dz = p.z[j] - p.z[i];
                remove[j] = dx * dx + dy * dy + dz * dz < d2;
            }
    }
    // The packing follows the particles it stays with.
    size_t kept = 0;
    for (size_t i = 0; i < n; ++i)
        if (!remove[i]) mPacking[kept++] = mPacking[i];
    mPacking.resize(kept);
    return p.eraseFlagged(remove);
}

size_t WcsphFluid::removeOutside(const std::array<double, 3>& lo, const std::array<double, 3>& hi) {
    ParticleSet& p = mParticles;
    std::vector<uint8_t> remove(p.size(), 0);
    for (size_t i = 0; i < p.size(); ++i)
        remove[i] = !(p.x[i] >= lo[0] && p.x[i] <= hi[0] && p.y[i] >= lo[1] && p.y[i] <= hi[1] &&
                      p.z[i] >= lo[2] && p.z[i] <= hi[2]);
    return p.eraseFlagged(remove);
}

double WcsphFluid::stableTimeStep() const {
    const ParticleSet& p = mParticles;
    double v2 = 0, a2 = 0;
#pragma omp parallel for schedule(static) reduction(max : v2, a2)
    for (size_t i = 0; i < p.size(); ++i) {
        v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
        a2 = std::max(a2, mAx[i] * mAx[i] + mAy[i] * mAy[i] + mAz[i] * mAz[i]);
    }
    const double vmax = std::sqrt(v2), amax = std::sqrt(a2), h = mKernel.h;
    const double s = std::max(mMaxSound, mParams.eos.shockSpeed(vmax));
    double dt = h / (s + vmax);
    if (amax > 0.0) dt = std::min(dt, std::sqrt(h / amax));
    return mParams.cfl * dt;
}

void WcsphFluid::advance(double dt) {
    ParticleSet& p = mParticles;
    const size_t n = p.size();
    const bool solid = bool(mSolid);
    mEntered.assign(solid ? n : 0, 0);
    double v2 = 0;
#pragma omp parallel for schedule(static) reduction(max : v2)
    for (size_t i = 0; i < n; ++i) {
        p.vx[i] += mAx[i] * dt;
        p.vy[i] += mAy[i] * dt;
        p.vz[i] += mAz[i] * dt;
        const double x = p.x[i] + p.vx[i] * dt, y = p.y[i] + p.vy[i] * dt, z = p.z[i] + p.vz[i] * dt;
        // A move that would end in a solid does not happen (the stop below).
        if (solid && mSolid(x, y, z)) {
            mEntered[i] = 1;
        } else {
            p.x[i] = x;
            p.y[i] = y;
            p.z[i] = z;
        }
        v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
        // Spray: below 0.9 rho0 the density stops falling (p is at the cavitation floor long
        // before; p/rho^2 would grow without bound and pull the spray into clumps).
        p.rho[i] = std::max(p.rho[i] + mDrho[i] * dt, mMinDensity);
        p.energy[i] += mDe[i] * dt;
    }
    // The stops: each particle takes (some of) the velocity of its nearest wall particle, in
    // parallel; that wall particle takes the opposite impulse, summed in particle order so that
    // the forces are the same on any thread count.
    if (solid) {
        std::vector<uint32_t>& list = mStopList;
        list.clear();
        for (size_t i = 0; i < n; ++i)
            if (mEntered[i]) list.push_back(uint32_t(i));
        const size_t ns = list.size();
        constexpr uint32_t kNone = ~uint32_t(0);
        mStopWall.assign(ns, kNone);
        mStopDv.assign(3 * ns, 0.0);
        mStopLost.assign(ns, 0.0);
        const std::vector<uint32_t>& cell = mCells.sortedCell();
#pragma omp parallel for schedule(dynamic, 16)
        for (size_t k = 0; k < ns; ++k) {
            const size_t i = list[k];
            double best = std::numeric_limits<double>::infinity();
            size_t nearest = 0;
            for (const auto& range : mWallCells.neighbourRanges(cell[i]))
                for (uint32_t f = range[0]; f < range[1]; ++f) {
                    const double dx = mWallPosition[3 * f] - p.x[i], dy = mWallPosition[3 * f + 1] - p.y[i],
                                 dz = mWallPosition[3 * f + 2] - p.z[i];
                    const double r2 = dx * dx + dy * dy + dz * dz;
                    if (r2 < best) {
                        best = r2;
                        nearest = mActive[mWallCells.order()[f]];
                    }
                }
            // No wall within reach to take an impulse: the particle keeps its velocity.
            if (best == std::numeric_limits<double>::infinity()) continue;
            const size_t w = nearest;
            const std::array<double, 3> wall{mWall.vx[w], mWall.vy[w], mWall.vz[w]};
            const std::array<double, 3> from{p.x[i], p.y[i], p.z[i]}, before{p.vx[i], p.vy[i], p.vz[i]};
            // Axis by axis: a component whose move alone ends in the solid takes the wall's; the
            // others slide on (free slip on the faces of the rock's cells and of a plate). If the
            // slide still ends in the solid (a corner, a slanted face), a full stop.
            std::array<double, 3> v = before;
            for (size_t a = 0; a < 3; ++a) {
                std::array<double, 3> trial = from;
                trial[a] += v[a] * dt;
                if (mSolid(trial[0], trial[1], trial[2])) v[a] = wall[a];
            }
            std::array<double, 3> to{from[0] + v[0] * dt, from[1] + v[1] * dt, from[2] + v[2] * dt};
            if (mSolid(to[0], to[1], to[2])) {
                v = wall;
                to = from;
            }
            double lost = 0;
            for (size_t a = 0; a < 3; ++a)
                lost += 0.5 *
                        ((before[a] - wall[a]) * (before[a] - wall[a]) - (v[a] - wall[a]) * (v[a] - wall[a]));
            mStopLost[k] = lost;
            p.x[i] = to[0];
            p.y[i] = to[1];
            p.z[i] = to[2];
            p.vx[i] = v[0];
            p.vy[i] = v[1];
            p.vz[i] = v[2];
            mStopWall[k] = uint32_t(w);
            for (size_t a = 0; a < 3; ++a) mStopDv[3 * k + a] = v[a] - before[a];
        }
        // The water's force on the wall over the step: minus its own momentum change.
        for (size_t k = 0; k < ns; ++k) {
            ++mStopped;
            const uint32_t w = mStopWall[k];
            if (w == kNone) continue;
            mStopHeat += mMass * mStopLost[k];
            mWallFx[w] -= mMass * mStopDv[3 * k] / dt;
            mWallFy[w] -= mMass * mStopDv[3 * k + 1] / dt;
            mWallFz[w] -= mMass * mStopDv[3 * k + 2] / dt;
        }
    }
    mDrift += (std::sqrt(v2) + mWallSpeed) * dt;
}

void WcsphFluid::carry(const std::array<double, 3>& d, double wallTime) {
    carryJet(d, wallTime, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, -std::numeric_limits<double>::infinity());
}

void WcsphFluid::carryJet(const std::array<double, 3>& d, double wallTime, const std::array<double, 3>& axis,
                          const std::array<double, 3>& frame, double minSpeed) {
    ParticleSet& p = mParticles;
    const bool solid = bool(mSolid);
#pragma omp parallel for schedule(static)
    for (size_t i = 0; i < p.size(); ++i) {
        const double along =
            (p.vx[i] - frame[0]) * axis[0] + (p.vy[i] - frame[1]) * axis[1] + (p.vz[i] - frame[2]) * axis[2];
        if (!(along >= minSpeed)) continue;
        const double x = p.x[i] + d[0], y = p.y[i] + d[1], z = p.z[i] + d[2];
        if (solid && mSolid(x, y, z)) continue;
        p.x[i] = x;
        p.y[i] = y;
        p.z[i] = z;
    }
    moved(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), wallTime);
}

FluidTotals WcsphFluid::totals() const {
    const ParticleSet& p = mParticles;
    FluidTotals t;
    for (size_t i = 0; i < p.size(); ++i) {
        t.momentum[0] += mMass * p.vx[i];
        t.momentum[1] += mMass * p.vy[i];
        t.momentum[2] += mMass * p.vz[i];
        t.kinetic += 0.5 * mMass * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
        t.internal += mMass * p.energy[i];
    }
    t.stopHeat = mStopHeat;
    return t;
}

} // namespace jetpick::sph
