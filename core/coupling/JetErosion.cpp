#include "coupling/JetErosion.h"

#include <algorithm>
#include <cmath>

namespace jetpick {
namespace {

bool live(const RockModel& rock, uint32_t e) {
    return e < rock.numCells && rock.status[e] == static_cast<uint8_t>(CellStatus::Active);
}

/// The live cell at `c`, or kNoIndex.
uint32_t liveAt(const RockModel& rock, const Ijk& c) {
    const uint32_t e = rock.index->cellIndex(c);
    return e != kNoIndex && live(rock, e) ? e : kNoIndex;
}

constexpr int kFace[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};

} // namespace

double erodedDepth(const JetErosionLaw& law, double pressure, double pore, double time) {
    if (!(law.poreFill > 0.0)) return law.rate * std::max(pressure - law.threshold, 0.0) * time;
    const double a = pressure - pore;
    if (!(a > law.threshold)) return 0.0;
    // The drive a exp(-t / tau) - p_th stays positive until t* = tau ln(a / p_th) (for ever at p_th = 0).
    const double tau = law.poreFill;
    const double until = law.threshold > 0.0 ? std::min(time, tau * std::log(a / law.threshold)) : time;
    return law.rate * (tau * a * -std::expm1(-until / tau) - law.threshold * until);
}

double filledPores(const JetErosionLaw& law, double pressure, double pore, double time) {
    if (!(law.poreFill > 0.0)) return 0.0;
    return pressure - (pressure - pore) * std::exp(-time / law.poreFill);
}

JetErosion::State& JetErosion::track(const RockModel& rock, uint32_t cell, const Ijk& c) {
    const auto [it, made] = mState.try_emplace(ijkKey(c));
    State& s = it->second;
    s.cell = cell;
    s.ijk = c;
    if (made) s.strength = rock.strength[cell];
    return s;
}

void JetErosion::weaken(RockModel& rock, const State& s) const {
    if (!mLaw.weakening) return;
    rock.strength[s.cell] = static_cast<float>(s.strength * (1.0 - s.depth / rock.dynamics.voxelSize));
}

void JetErosion::sample(const RockModel& rock, const std::vector<WetCell>& wet, double waterTime) {
    if (!enabled() || !(waterTime > 0.0)) return;
    const double w = mLaw.filterTime > 0.0 ? -std::expm1(-waterTime / mLaw.filterTime) : 1.0;
    // Every tracked cell first relaxes towards 0; a wetted one then gets the same weight of its
    // pressure: together p^ + w (p - p^).
    for (auto& [key, s] : mState) s.pressure -= w * s.pressure;
    for (const WetCell& c : wet) {
        if (!live(rock, c.cell)) continue;
        State& s = track(rock, c.cell, rock.topology.cellIjk[c.cell]);
        s.pressure += w * std::min(c.pressure, mLaw.cap);
        mPressureMax = std::max(mPressureMax, s.pressure);
    }
    // Cells the water has left, with nothing eroded, are forgotten once their pressure and their
    // pores' are gone.
    const double gone = 1e-6 * std::max(mLaw.threshold, 1.0);
    for (auto it = mState.begin(); it != mState.end();) {
        const State& s = it->second;
        it = s.depth == 0.0 && s.pressure < gone && s.pore < gone ? mState.erase(it) : ++it;
    }
}

size_t JetErosion::advance(RockModel& rock, double physicalTime) {
    if (!enabled() || !(physicalTime > 0.0)) return 0;
    const double h = rock.dynamics.voxelSize;
    mErode.clear();
    for (auto& [key, s] : mState) {
        if (!live(rock, s.cell)) continue;
        const double de = erodedDepth(mLaw, s.pressure, s.pore, physicalTime);
        s.pore = filledPores(mLaw, s.pressure, s.pore, physicalTime);
        if (!(de > 0.0)) continue;
        s.depth += de;
        if (s.depth >= h)
            mErode.push_back(s.cell);
        else
            weaken(rock, s);
    }
    size_t eroded = 0;
    // A cell at the edge goes, and its rest goes on inward; a rest of more than an edge takes the
    // next cell too (not at the rates of a jet on rock, but the law allows it).
    while (!mErode.empty()) {
        std::vector<uint32_t> batch;
        batch.swap(mErode);
        std::sort(batch.begin(), batch.end());
        std::vector<std::pair<uint32_t, State>> gone;
        for (uint32_t e : batch) {
            auto it = mState.find(ijkKey(rock.topology.cellIjk[e]));
            if (it == mState.end() || !live(rock, e)) continue;
            gone.emplace_back(e, it->second);
            mState.erase(it);
        }
        std::vector<uint32_t> cells;
        for (const auto& g : gone) cells.push_back(g.first);
        eroded += erodeByJet(rock, cells);
        for (const auto& [e, s] : gone) {
            const double rest = s.depth - h;
            // Its pores are the rock's behind it: a live face neighbour's are at least as full.
            if (s.pore > 0.0)
                for (int f = 0; f < 6; ++f) {
                    const Ijk nb{s.ijk.i + kFace[f][0], s.ijk.j + kFace[f][1], s.ijk.k + kFace[f][2]};
                    const uint32_t n = liveAt(rock, nb);
                    if (n == kNoIndex) continue;
                    State& t = track(rock, n, nb);
                    t.pore = std::max(t.pore, s.pore);
                }
            for (int f = 0; f < 6; ++f) {
                const Ijk out{s.ijk.i + kFace[f][0], s.ijk.j + kFace[f][1], s.ijk.k + kFace[f][2]};
                if (liveAt(rock, out) != kNoIndex) continue; // not an exposed face
                const Ijk in{s.ijk.i - kFace[f][0], s.ijk.j - kFace[f][1], s.ijk.k - kFace[f][2]};
                const uint32_t n = liveAt(rock, in);
                if (n == kNoIndex) continue;
                State& t = track(rock, n, in);
                t.pressure = std::max(t.pressure, s.pressure);
                if (!(rest > t.depth)) continue;
                t.depth = rest;
                if (rest >= h)
                    mErode.push_back(n);
                else
                    weaken(rock, t);
            }
        }
    }
    return eroded;
}

void JetErosion::renumber(const RockModel& rock) {
    for (auto it = mState.begin(); it != mState.end();) {
        const uint32_t e = liveAt(rock, it->second.ijk);
        if (e == kNoIndex) {
            it = mState.erase(it);
        } else {
            it->second.cell = e;
            ++it;
        }
    }
}

double JetErosion::depth(const Ijk& c) const {
    const auto it = mState.find(ijkKey(c));
    return it == mState.end() ? 0.0 : it->second.depth;
}

double JetErosion::pore(const Ijk& c) const {
    const auto it = mState.find(ijkKey(c));
    return it == mState.end() ? 0.0 : it->second.pore;
}

double JetErosion::pressure(const Ijk& c) const {
    const auto it = mState.find(ijkKey(c));
    return it == mState.end() ? 0.0 : it->second.pressure;
}

std::vector<JetErosion::Tracked> JetErosion::trackedCells() const {
    std::vector<Tracked> out;
    out.reserve(mState.size());
    for (const auto& [key, s] : mState) out.push_back({s.ijk, s.depth, s.pressure, s.pore});
    return out;
}

double JetErosion::partialVolume(double cellEdge) const {
    double v = 0;
    for (const auto& [key, s] : mState) v += s.depth * cellEdge * cellEdge;
    return v;
}

} // namespace jetpick
