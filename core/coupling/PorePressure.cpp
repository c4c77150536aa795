#include "coupling/PorePressure.h"

#include "rock/Hex.h"

#include <algorithm>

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
    for (const WetCell& s : sources) {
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
    const double quarterFace = 0.25 * rock.dynamics.voxelSize * rock.dynamics.voxelSize;
    for (const uint32_t e : mReached) {
        const double effective = crackDamage(e) * mPressure[e];
        mMaxEffective = std::max(mMaxEffective, effective);
        const double f = effective * quarterFace;
        for (int a = 0; a < 8; ++a)
            out.push_back({rock.topology.cellNodes[8 * size_t(e) + size_t(a)],
                           {f * hex::xi(a), f * hex::eta(a), f * hex::zeta(a)}});
    }
}

std::vector<WetCell> PorePressure::loaded() const {
    std::vector<WetCell> cells;
    cells.reserve(mReached.size());
    for (const uint32_t e : mReached) cells.push_back({e, mPressure[e]});
    return cells;
}

} // namespace jetpick
