#include "sph/Fluid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace jetpick::sph {

using lanes::VecD;

FluidParams fluidParamsFromScene(const WaterDesc& w) {
    FluidParams p;
    p.spacing = w.particleSpacing;
    p.smoothingRatio = w.smoothingRatio;
    p.kernel = kernelKindFromName(w.kernel);
    p.alpha = w.artificialViscosity;
    p.delta = w.densityDiffusion;
    p.cfl = w.cfl;
    p.wallCulling = w.wallCulling;
    p.eos = WaterEos::fromDesc(w);
    return p;
}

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

/// What particle i brings to its sums.
struct Self {
    double x, y, z, vx, vy, vz, rho, pr, c, invRho;
};

/// The gathered neighbour arrays.
struct Neighbours {
    const double *x, *y, *z, *vx, *vy, *vz, *rho, *vol, *pr, *c, *invRho;
};

/// Sums of particle i, one lane set per lane type.
template <class T>
struct Sums {
    T drho{}, diffusion{}, ax{}, ay{}, az{}, de{};
};

struct Constants {
    Kernel kernel;
    double h, invH, eta2, tiny, alpha, beta, mass;
    double repel = 0, core2 = 0, coreCapInv = 0; ///< wall pairs: D / m, r0^2, 1 / (0.8 r0)
    bool waterIsSelf = true;                     ///< wall pairs: which side of the pair is the water
};

/// Adds the pairs (i, j..j+7); with Masked, lanes at or past `end` are left out.
template <KernelKind K, bool Masked, bool Wall>
[[gnu::always_inline]] inline void addPairs(const Self& s, const Neighbours& n, size_t j, size_t end,
                                            const Constants& k, Sums<VecD>& sum) {
    using T = VecD;
    const T xj = lanes::load<T>(n.x + j), yj = lanes::load<T>(n.y + j), zj = lanes::load<T>(n.z + j);
    const T dx = s.x - xj, dy = s.y - yj, dz = s.z - zj;
    const T r2 = dx * dx + dy * dy + dz * dz;
    // Lanes outside the support contribute nothing: skip a chunk that has none inside.
    if (!lanes::anyLess(r2, k.kernel.support2)) return;
    // q = r/h and 1/(r^2 + eta^2) through reciprocal square roots, not the divide unit; r^2 + tiny
    // keeps the self pair finite (its terms all carry x_ij = 0).
    const T rinv = lanes::rsqrt(T(r2 + k.tiny));
    T f = k.kernel.gradientFactorAt<K>(T(r2 * rinv * k.invH));
    T r2core = r2; // r^2 for the wall's core, out of reach on masked lanes
    if constexpr (Masked) {
        const VecD lane = {0, 1, 2, 3, 4, 5, 6, 7};
        const auto valid = lane + double(j) < double(end);
        f = valid ? f : VecD{};
        const T far = r2 + 1e300;
        r2core = valid ? r2 : far;
    } else {
        (void)end;
    }
    const T dvx = s.vx - lanes::load<T>(n.vx + j), dvy = s.vy - lanes::load<T>(n.vy + j),
            dvz = s.vz - lanes::load<T>(n.vz + j);
    const T vdotx = dvx * dx + dvy * dy + dvz * dz;
    const T rhoj = lanes::load<T>(n.rho + j);
    sum.drho += vdotx * f;
    sum.diffusion += lanes::load<T>(n.vol + j) * (rhoj - s.rho) * f;
    const T soft = lanes::rsqrt(T(r2 + k.eta2));
    const T mu = k.h * vdotx * soft * soft;
    // Pi = (-alpha cbar mu + beta mu^2) <1/rho>, with <1/rho> the mean of the pair's 1/rho.
    const T viscous = (-k.alpha * 0.5 * (s.c + lanes::load<T>(n.c + j)) * mu + k.beta * mu * mu) *
                      (0.5 * (s.invRho + lanes::load<T>(n.invRho + j)));
    const T pi = vdotx < 0.0 ? viscous : T{};
    T coef = (s.pr + lanes::load<T>(n.pr + j) + pi) * f;
    if constexpr (Wall) {
        // The hard core of a wall particle: D ((r0/rc)^12 - (r0/rc)^4) / rc inside r0, outward,
        // with rc = max(r, 0.8 r0): the force stops growing at 0.8 r0 (see computeRates).
        const T cap = rinv * 0.0 + k.coreCapInv;
        const T rcinv = lanes::vmin(rinv, cap);
        const T q2 = k.core2 * rcinv * rcinv, q4 = q2 * q2, q12 = q4 * q4 * q4;
        const T core = k.repel * (q12 - q4) * rcinv * rinv;
        // Only water without pressure (spray) feels it: compressed water is held by the pressure.
        const T waterPr = k.waterIsSelf ? T(lanes::load<T>(n.pr + j) * 0.0 + s.pr) : lanes::load<T>(n.pr + j);
        coef -= (r2core < k.core2) & (waterPr <= 0.0) ? core : T{};
    }
    sum.ax -= coef * dx;
    sum.ay -= coef * dy;
    sum.az -= coef * dz;
    sum.de += coef * vdotx;
}

/// Particle i's sums over its nine neighbour ranges, eight lanes at a time; returns the pairs
/// evaluated.
template <KernelKind K, bool Wall>
size_t sumParticle(const Self& self, const CellList& cells, uint32_t cell, const Neighbours& neighbours,
                   const Constants& constants, Sums<VecD>& sums) {
    // Local copies: the sums stay in registers and the array pointers need no reload after each
    // update (through references the compiler must assume they alias).
    const Self s = self;
    const Neighbours nb = neighbours;
    const Constants k = constants;
    Sums<VecD> v = sums;
    size_t pairs = 0;
    for (const auto& range : cells.neighbourRanges(cell)) {
        const size_t first = range[0], last = range[1];
        size_t j = first;
        for (; j + lanes::kWidth <= last; j += lanes::kWidth) addPairs<K, false, Wall>(s, nb, j, last, k, v);
        if (j < last) addPairs<K, true, Wall>(s, nb, j, last, k, v);
        pairs += last - first;
    }
    sums = v;
    return pairs;
}

} // namespace

void WcsphFluid::Gathered::resize(size_t n) {
    // Every entry below n is written by the fetch; the spare lanes are zero.
    for (std::vector<double>* g : {&x, &y, &z, &vx, &vy, &vz, &rho, &vol, &pr, &c, &invRho}) {
        g->resize(n + size_t(lanes::kWidth));
        std::fill(g->begin() + std::ptrdiff_t(n), g->end(), 0.0);
    }
}

namespace {

Neighbours view(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z,
                const std::vector<double>& vx, const std::vector<double>& vy, const std::vector<double>& vz,
                const std::vector<double>& rho, const std::vector<double>& vol, const std::vector<double>& pr,
                const std::vector<double>& c, const std::vector<double>& invRho) {
    return {x.data(),   y.data(),   z.data(),  vx.data(), vy.data(),    vz.data(),
            rho.data(), vol.data(), pr.data(), c.data(),  invRho.data()};
}

} // namespace

void WcsphFluid::computeRates() {
    ParticleSet& p = mParticles;
    const size_t n = p.size();
    const WaterEos& eos = mParams.eos;
    const double h = mKernel.h;
    const Constants k{mKernel, h, 1.0 / h, 0.01 * h * h, 1e-12 * h * h, mParams.alpha, mParams.beta, mMass};
    // Water-wall pairs are inviscid: the wall is free-slip (water's own viscosity is negligible at
    // these Reynolds numbers, and the artificial viscosity of a sliding pair has a normal part
    // that lifts the film off the wall).
    Constants kWall = k;
    kWall.alpha = kWall.beta = 0.0;
    // Spray (density at the floor, pressure at the cavitation floor) meets a wall with no pressure
    // to push it back and would fly through a wall one support thick. A hard core stops it: a
    // Lennard-Jones-like force (Monaghan 1994) inside r0 = dx / 2 of a wall particle, with
    // D = c0^2 / 20: its potential, about D (r0/r)^11 / 11, passes the kinetic energy per mass of
    // an 800 m/s jet (3.2e5 J/kg) at r = 0.7 r0. Water at rest on a wall sits about dx from it
    // and never feels the core, and only water at or below zero pressure feels it at all. Known
    // cost: the thin film far out on the jet-plate's plate is at zero pressure too, the core lifts
    // it, and the plate gets 8 % more than rho A v^2 (verify jet-plate fails its 5 %); a core of
    // 0.3 dx let spray into the rock again (244 of 3700 particles). Open (docs/decisions.md). The force stops
    // growing inside 0.8 r0, at 12 D / r0 (1.6e10 m/s^2 for 0.25 mm water), so that water squeezed between
    // two walls (the pick and the rock it presses) cannot drive the step to nothing; the work to go from 0.8
    // r0 to a wall particle is still 1.6e6 J/kg, the kinetic energy of water at 1800 m/s. Pair by pair, equal
    // and opposite, like the rest of the wall force.
    kWall.core2 = 0.25 * mParams.spacing * mParams.spacing;
    kWall.repel = 0.05 * eos.c * eos.c / mMass;
    kWall.coreCapInv = 1.0 / (0.8 * 0.5 * mParams.spacing);
    Constants kWallSide = kWall; // the same pairs summed from the wall's side
    kWallSide.waterIsSelf = false;
    const bool wendland = mKernel.kind == KernelKind::WendlandC2;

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

    // Fetch the water: EOS and the padded neighbour arrays.
    Gathered& g = mFluidG;
    g.resize(n);
    mPressure.resize(n);
    double maxSound = 0;
#pragma omp parallel for schedule(static) reduction(max : maxSound)
    for (size_t i = 0; i < n; ++i) {
        const double rho = p.rho[i], energyPerVolume = eos.rho0 * p.energy[i];
        double pressure, c;
        eos.state(rho, energyPerVolume, pressure, c);
        mPressure[i] = pressure;
        g.set(i, p.x[i], p.y[i], p.z[i], p.vx[i], p.vy[i], p.vz[i], rho, mMass / rho, pressure, c);
        maxSound = std::max(maxSound, c);
    }
    mMaxSound = maxSound;
    const Neighbours fluidNb = view(g.x, g.y, g.z, g.vx, g.vy, g.vz, g.rho, g.vol, g.pr, g.c, g.invRho);

    // Fetch the walls: the Shepard average of the water's pressure around each (Adami et al.).
    Gathered& wg = mWallG;
    wg.resize(nw);
    std::vector<double> wallP(nw, 0.0);
    std::vector<uint8_t> wet(nw, 0); // any water within the support
#pragma omp parallel for schedule(dynamic, 256)
    for (size_t w = 0; w < nw; ++w) {
        const size_t o = mActive[mWallCells.order()[w]];
        double sumPW = 0, sumW = 0;
        for (const auto& range : mCells.neighbourRanges(wallCell[w]))
            for (uint32_t f = range[0]; f < range[1]; ++f) {
                const double dx = mWall.x[o] - g.x[f], dy = mWall.y[o] - g.y[f], dz = mWall.z[o] - g.z[f];
                const double wv = mKernel.value(dx * dx + dy * dy + dz * dz);
                sumPW += mPressure[f] * wv;
                sumW += wv;
            }
        wet[w] = sumW > 0.0;
        const double pw = sumW > 0.0 ? std::max(sumPW / sumW, eos.cavitation) : 0.0;
        const double rho = sumW > 0.0 ? eos.densityAt(pw) : eos.rho0;
        wallP[w] = pw;
        // Volume 0: no density diffusion across a wall.
        wg.set(w, mWall.x[o], mWall.y[o], mWall.z[o], mWall.vx[o], mWall.vy[o], mWall.vz[o], rho, 0.0, pw,
               sumW > 0.0 ? eos.soundSpeed(rho, 0.0) : eos.c);
    }
    const Neighbours wallNb =
        view(wg.x, wg.y, wg.z, wg.vx, wg.vy, wg.vz, wg.rho, wg.vol, wg.pr, wg.c, wg.invRho);

    // Reset outputs.
    for (std::vector<double>* r : {&mAx, &mAy, &mAz, &mDrho, &mDe}) r->resize(n); // each written below
    for (std::vector<double>* r : {&mWallFx, &mWallFy, &mWallFz, &mWallP}) r->assign(mWall.size(), 0.0);

    // Loop over the water: each particle sums its water and wall neighbours, eight lanes at a time.
    const double diffusionScale = 2.0 * mParams.delta * h * eos.c;
    size_t pairs = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
    for (size_t i = 0; i < n; ++i) {
        const Self s{g.x[i],  g.y[i],   g.z[i],  g.vx[i], g.vy[i],
                     g.vz[i], g.rho[i], g.pr[i], g.c[i],  g.invRho[i]};
        Sums<VecD> v;
        const uint32_t cell = fluidCell[i];
        pairs += wendland ? sumParticle<KernelKind::WendlandC2, false>(s, mCells, cell, fluidNb, k, v)
                          : sumParticle<KernelKind::CubicSpline, false>(s, mCells, cell, fluidNb, k, v);
        if (nw > 0)
            pairs += wendland
                         ? sumParticle<KernelKind::WendlandC2, true>(s, mWallCells, cell, wallNb, kWall, v)
                         : sumParticle<KernelKind::CubicSpline, true>(s, mWallCells, cell, wallNb, kWall, v);
        // Combine.
        mDrho[i] = k.mass * lanes::sum(v.drho) - diffusionScale * lanes::sum(v.diffusion);
        mAx[i] = k.mass * lanes::sum(v.ax);
        mAy[i] = k.mass * lanes::sum(v.ay);
        mAz[i] = k.mass * lanes::sum(v.az);
        mDe[i] = 0.5 * k.mass * lanes::sum(v.de);
    }

    // Loop over the walls: the same pair terms from the wall's side, so that the force on the
    // wall is the opposite of the force on the water, pair by pair.
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : pairs)
    for (size_t w = 0; w < nw; ++w) {
        if (!wet[w]) continue; // no water within reach: no force
        const Self s{wg.x[w],  wg.y[w],   wg.z[w],  wg.vx[w], wg.vy[w],
                     wg.vz[w], wg.rho[w], wg.pr[w], wg.c[w],  wg.invRho[w]};
        Sums<VecD> v;
        pairs +=
            wendland
                ? sumParticle<KernelKind::WendlandC2, true>(s, mCells, wallCell[w], fluidNb, kWallSide, v)
                : sumParticle<KernelKind::CubicSpline, true>(s, mCells, wallCell[w], fluidNb, kWallSide, v);
        const size_t o = mActive[mWallCells.order()[w]];
        mWallFx[o] = k.mass * k.mass * lanes::sum(v.ax);
        mWallFy[o] = k.mass * k.mass * lanes::sum(v.ay);
        mWallFz[o] = k.mass * k.mass * lanes::sum(v.az);
        mWallP[o] = wallP[w];
    }
    mPairs = pairs;
    if (!eos.needsEnergy()) std::fill(mDe.begin(), mDe.end(), 0.0);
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
    double v2 = 0;
#pragma omp parallel for schedule(static) reduction(max : v2)
    for (size_t i = 0; i < n; ++i) {
        p.vx[i] += mAx[i] * dt;
        p.vy[i] += mAy[i] * dt;
        p.vz[i] += mAz[i] * dt;
        p.x[i] += p.vx[i] * dt;
        p.y[i] += p.vy[i] * dt;
        p.z[i] += p.vz[i] * dt;
        v2 = std::max(v2, p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
        // Spray: below 0.9 rho0 the density stops falling (p is at the cavitation floor long
        // before; p/rho^2 would grow without bound and pull the spray into clumps).
        p.rho[i] = std::max(p.rho[i] + mDrho[i] * dt, mMinDensity);
        p.energy[i] += mDe[i] * dt;
    }
    mDrift += (std::sqrt(v2) + mWallSpeed) * dt;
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
    return t;
}

} // namespace jetpick::sph
