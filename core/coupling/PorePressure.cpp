#include "coupling/PorePressure.h"

#include "rock/Hex.h"

#include <algorithm>
#include <climits>

namespace jetpick {

void PorePressure::loads(const RockModel& rock, const std::vector<WetCell>& wet, std::vector<NodeLoad>& out) {
    if (mPressure.size() != rock.numCells)
        mPressure.assign(rock.numCells, -1.0);
    else
        for (const uint32_t e : mReached) mPressure[e] = -1.0;
    mReached.clear();
    mMaxEffective = 0;

    const auto live = [&](uint32_t e) { return rock.status[e] == uint8_t(CellStatus::Active); };
    const auto crackDamage = [&](uint32_t e) { return tensileDamage(rock.material, rock.crackStrain[e]); };
    // The highest pressure first: a cell is reached once, by the highest source that reaches it
    // (pressures do not fall on the way), and what lies beyond it was reached from it then.
    std::vector<WetCell> sources;
    sources.reserve(wet.size());
    for (const WetCell& w : wet)
        if (w.pressure > 0.0 && w.cell < rock.numCells && live(w.cell))
            sources.push_back({w.cell, std::min(w.pressure, mCap)});
    std::sort(sources.begin(), sources.end(), [](const WetCell& a, const WetCell& b) {
        return a.pressure != b.pressure ? a.pressure > b.pressure : a.cell < b.cell;
    });
    const auto reach = [&](uint32_t e, double p) {
        mPressure[e] = p;
        mReached.push_back(e);
        if (crackDamage(e) >= 1.0) mQueue.push_back(e);
    };
    static constexpr int kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    if (mFlow) flow(rock, sources);
    for (const WetCell& s : sources) {
        if (mFlow) break; // the flow has set the pressures
        if (mPressure[s.cell] >= 0.0 || crackDamage(s.cell) <= 0.0) continue;
        mQueue.clear();
        reach(s.cell, s.pressure);
        for (size_t q = 0; q < mQueue.size(); ++q) {
            const Ijk& c = rock.topology.cellIjk[mQueue[q]];
            for (const auto& f : kFace) {
                const uint32_t n = rock.index->cellIndex({c.i + f[0], c.j + f[1], c.k + f[2]});
                if (n == kNoIndex || n >= rock.numCells || !live(n) || mPressure[n] >= 0.0) continue;
                if (crackDamage(n) <= 0.0) continue;
                reach(n, s.pressure);
            }
        }
    }

    // The loads in cell order, so that they do not depend on the order the water came in.
    std::sort(mReached.begin(), mReached.end());

    const double quarterFace = 0.25 * rock.dynamics.voxel * rock.dynamics.voxel;
    for (const uint32_t e : mReached) {
        const double effective = crackDamage(e) * mPressure[e];
        mMaxEffective = std::max(mMaxEffective, effective);
        const double f = effective * quarterFace;
        for (int a = 0; a < 8; ++a)
            out.push_back({rock.topology.cellNodes[8 * size_t(e) + size_t(a)],
                           {f * hex::xi(a), f * hex::eta(a), f * hex::zeta(a)}});
    }
}

void PorePressure::flow(const RockModel& rock, const std::vector<WetCell>& sources) {
    const auto live = [&](uint32_t e) { return rock.status[e] == uint8_t(CellStatus::Active); };
    const auto cracked = [&](uint32_t e) { return live(e) && rock.crackStrain[e] > 0.0; };
    const double h = rock.dynamics.voxel;
    const RockMaterial& mat = rock.material;
    const double storage = h * h * h * (1.0 - mat.poisson * mat.poisson) / mat.youngs; // S, m^3/Pa
    const auto conductance = [&](uint32_t e) {                                         // c, m^3/(Pa s)
        const double w = rock.crackStrain[e] * h;
        return w * w * w / (12.0 * kWaterViscosity);
    };
    const double dt = mState.empty() || !(rock.time > mStateTime) ? rock.dt : rock.time - mStateTime;

    if (&rock != mBoxRock || rock.numCells != mBoxCells) {
        // A new model (or the first): its box, and fresh per-cell tables.
        mBoxRock = &rock;
        mBoxCells = rock.numCells;
        mSource.assign(rock.numCells, -1.0);
        mUnknownOf.assign(rock.numCells, -1);
        mBoxLo = {INT32_MAX, INT32_MAX, INT32_MAX};
        mBoxHi = {INT32_MIN, INT32_MIN, INT32_MIN};
        for (size_t e = 0; e < rock.numCells; ++e) {
            const Ijk& c = rock.topology.cellIjk[e];
            mBoxLo = {std::min(mBoxLo.i, c.i), std::min(mBoxLo.j, c.j), std::min(mBoxLo.k, c.k)};
            mBoxHi = {std::max(mBoxHi.i, c.i), std::max(mBoxHi.j, c.j), std::max(mBoxHi.k, c.k)};
        }
    }
    const auto inBox = [&](const Ijk& c) {
        return c.i >= mBoxLo.i && c.i <= mBoxHi.i && c.j >= mBoxLo.j && c.j <= mBoxHi.j && c.k >= mBoxLo.k &&
               c.k <= mBoxHi.k;
    };
    static constexpr int kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

    // The unknowns: the cracked cells the water of the sources or of the last call can reach
    // through cracked cells, with their pressures of the last call as the old values.
    std::vector<double> old;
    mUnknownCells.clear();
    const auto add = [&](uint32_t e, double p) {
        mUnknownOf[e] = int32_t(mUnknownCells.size());
        mUnknownCells.push_back(e);
        old.push_back(p);
    };
    for (const WetCell& w : sources) {
        mSource[w.cell] = std::max(mSource[w.cell], w.pressure);
        if (mUnknownOf[w.cell] < 0 && cracked(w.cell)) add(w.cell, 0.0);
    }
    for (const auto& [c, p] : mState) {
        const uint32_t e = rock.index->cellIndex(c);
        if (e == kNoIndex || e >= rock.numCells || !cracked(e)) continue; // eroded or out of the window
        if (mUnknownOf[e] < 0)
            add(e, p);
        else
            old[size_t(mUnknownOf[e])] = p;
    }
    for (size_t q = 0; q < mUnknownCells.size(); ++q) {
        const Ijk& c = rock.topology.cellIjk[mUnknownCells[q]];
        for (const auto& f : kFace) {
            const uint32_t m = rock.index->cellIndex({c.i + f[0], c.j + f[1], c.k + f[2]});
            if (m != kNoIndex && m < rock.numCells && mUnknownOf[m] < 0 && cracked(m)) add(m, 0.0);
        }
    }

    // Backward Euler: (S/dt + sum C) p - sum C_f p_f = S/dt p_old + c p_water per face on the water.
    const size_t n = mUnknownCells.size();
    mNeighbours.assign(n, {-1, -1, -1, -1, -1, -1});
    mConductance.assign(n, {0, 0, 0, 0, 0, 0});
    mDiagonal.assign(n, storage / dt);
    mRhs.resize(n);
    for (size_t u = 0; u < n; ++u) {
        const uint32_t e = mUnknownCells[u];
        const Ijk& c = rock.topology.cellIjk[e];
        const double ce = conductance(e), water = mSource[e];
        int links = 0, open = 0;
        for (const auto& f : kFace) {
            const Ijk q{c.i + f[0], c.j + f[1], c.k + f[2]};
            const uint32_t m = rock.index->cellIndex(q);
            const bool outside = m == kNoIndex || m >= rock.numCells;
            if (outside ? (inBox(q) || q.k > mBoxHi.k) : !live(m)) {
                ++open; // a void: the water outside, or nothing
            } else if (!outside && mUnknownOf[m] >= 0) {
                const double cm = conductance(m);
                const double cf = ce + cm > 0.0 ? 2.0 * ce * cm / (ce + cm) : 0.0;
                mNeighbours[u][size_t(links)] = mUnknownOf[m];
                mConductance[u][size_t(links++)] = cf;
                mDiagonal[u] += cf;
            }
        }
        mRhs[u] = storage / dt * old[u];
        if (water >= 0.0) {
            // A wetted cell draws on the water through its crack's mouth (at least one face).
            const double cw = ce * std::max(open, 1);
            mDiagonal[u] += cw;
            mRhs[u] += cw * water;
        } else {
            mDiagonal[u] += ce * open; // out to the void
        }
    }

    // Conjugate gradients with the diagonal as preconditioner, from the old pressures.
    std::vector<double> x(old), r(n), z(n), d(n), ad(n);
    const auto apply = [&](const std::vector<double>& v, std::vector<double>& out) {
        for (size_t u = 0; u < n; ++u) {
            double sum = mDiagonal[u] * v[u];
            for (size_t l = 0; l < 6 && mNeighbours[u][l] >= 0; ++l)
                sum -= mConductance[u][l] * v[size_t(mNeighbours[u][l])];
            out[u] = sum;
        }
    };
    apply(x, ad);
    double rz = 0, rr = 0, bb = 0;
    for (size_t u = 0; u < n; ++u) {
        r[u] = mRhs[u] - ad[u];
        z[u] = r[u] / mDiagonal[u];
        d[u] = z[u];
        rz += r[u] * z[u];
        rr += r[u] * r[u];
        bb += mRhs[u] * mRhs[u];
    }
    const double tolerance2 = 1e-24 * bb; // a relative residual of 1e-12
    mIterations = 0;
    for (size_t it = 0; it < 4 * n + 100 && rr > tolerance2; ++it) {
        apply(d, ad);
        double dad = 0;
        for (size_t u = 0; u < n; ++u) dad += d[u] * ad[u];
        const double alpha = rz / dad;
        double rzNew = 0;
        rr = 0;
        for (size_t u = 0; u < n; ++u) {
            x[u] += alpha * d[u];
            r[u] -= alpha * ad[u];
            z[u] = r[u] / mDiagonal[u];
            rzNew += r[u] * z[u];
            rr += r[u] * r[u];
        }
        const double beta = rzNew / rz;
        rz = rzNew;
        for (size_t u = 0; u < n; ++u) d[u] = z[u] + beta * d[u];
        ++mIterations;
    }

    // The cells at pressure, and the state for the next call.
    mState.clear();
    for (size_t u = 0; u < n; ++u) {
        const uint32_t e = mUnknownCells[u];
        mUnknownOf[e] = -1;
        const double p = std::min(std::max(x[u], 0.0), mCap);
        if (!(p > 0.0)) continue;
        mPressure[e] = p;
        mReached.push_back(e);
        mState.push_back({rock.topology.cellIjk[e], p});
    }
    for (const WetCell& w : sources) mSource[w.cell] = -1.0;
    mStateTime = rock.time;
}

std::vector<WetCell> PorePressure::loaded() const {
    std::vector<WetCell> cells;
    cells.reserve(mReached.size());
    for (const uint32_t e : mReached) cells.push_back({e, mPressure[e]});
    return cells;
}

} // namespace jetpick
