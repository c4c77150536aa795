#include "analysis/CutAnalysis.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace jetpick {

double steadyStart(const std::vector<ForceSample>& h, double entry, double depth) {
    if (h.empty()) return 0.0;
    const double end = h.back().travel, half = 0.5 * (entry + end);
    double sum = 0;
    size_t count = 0;
    for (const ForceSample& s : h)
        if (s.travel >= half) {
            sum += s.fc;
            ++count;
        }
    const double reference = count ? sum / double(count) : 0.0;
    // Moving mean over the preceding depth, by a running window.
    size_t lo = 0;
    double window = 0;
    for (size_t i = 0; i < h.size(); ++i) {
        window += h[i].fc;
        while (h[lo].travel < h[i].travel - depth) window -= h[lo++].fc;
        if (h[i].travel < entry + depth) continue;
        if (h[i].travel >= half) break;
        if (window / double(i - lo + 1) >= 0.5 * reference && reference > 0) return h[i].travel;
    }
    return half;
}

ForceStatistics forceStatistics(const std::vector<ForceSample>& h, double from, double to, double smoothing) {
    ForceStatistics st;
    st.steadyFrom = from;
    st.steadyTo = to;
    double sc = 0, sc2 = 0, sn = 0, ss = 0;
    size_t n = 0;
    for (const ForceSample& s : h) {
        if (s.travel < from || s.travel > to) continue;
        sc += s.fc;
        sc2 += s.fc * s.fc;
        sn += s.fn;
        ss += s.fs;
        st.cuttingMax = std::max(st.cuttingMax, s.fc);
        ++n;
    }
    if (n == 0) return st;
    st.cuttingMean = sc / double(n);
    st.cuttingStd = std::sqrt(std::max(sc2 / double(n) - st.cuttingMean * st.cuttingMean, 0.0));
    st.normalMean = sn / double(n);
    st.lateralMean = ss / double(n);

    // Chips on the smoothed force: after a valley, the running maximum ends when the force falls
    // below half of it; it is a chip when it reached the steady mean. Then the valley is followed
    // down to its bottom before the next rise starts.
    size_t lo = 0;
    double window = 0, candidate = std::numeric_limits<double>::infinity(), candidateTravel = 0, peakSum = 0;
    bool falling = true;
    for (size_t i = 0; i < h.size(); ++i) {
        window += h[i].fc;
        while (h[lo].travel < h[i].travel - smoothing) window -= h[lo++].fc;
        if (h[i].travel < from || h[i].travel > to) continue;
        const double f = window / double(i - lo + 1);
        if (falling) {
            falling = f <= candidate;
            candidate = f;
            candidateTravel = h[i].travel;
        } else if (f > candidate) {
            candidate = f;
            candidateTravel = h[i].travel;
        } else if (f < 0.5 * candidate) {
            if (candidate >= st.cuttingMean && candidate > 0) {
                peakSum += candidate;
                st.loadDropTravel.push_back(candidateTravel);
                ++st.loadDrops;
            }
            candidate = f;
            falling = true;
        }
    }
    if (st.loadDrops > 1)
        st.loadDropSpacing =
            (st.loadDropTravel.back() - st.loadDropTravel.front()) / double(st.loadDrops - 1);
    st.cuttingPeak = st.loadDrops ? peakSum / double(st.loadDrops) : st.cuttingMax;
    return st;
}

GrooveProfile grooveProfile(const std::vector<Ijk>& removed, double h, double xFrom, double xTo) {
    GrooveProfile g;
    g.volume = double(removed.size()) * h * h * h;
    const int iFrom = static_cast<int>(std::ceil(xFrom / h - 0.5)),
              iTo = static_cast<int>(std::floor(xTo / h - 0.5));
    if (iTo < iFrom) return g;
    g.slices = size_t(iTo - iFrom + 1);
    std::map<int, size_t> perColumn; // j -> removed cells over the slices
    int jMin = 0, jMax = -1;
    for (const Ijk& c : removed) {
        if (c.i < iFrom || c.i > iTo) continue;
        ++perColumn[c.j];
        if (jMax < jMin) {
            jMin = jMax = c.j;
        } else {
            jMin = std::min(jMin, c.j);
            jMax = std::max(jMax, c.j);
        }
    }
    if (perColumn.empty()) return g;
    int wFrom = jMax + 1, wTo = jMin - 1;
    for (int j = jMin - 1; j <= jMax + 1; ++j) {
        const auto it = perColumn.find(j);
        const double depth = it == perColumn.end() ? 0.0 : double(it->second) * h / double(g.slices);
        g.y.push_back((j + 0.5) * h);
        g.z.push_back(-depth);
        g.area += depth * h;
        g.depth = std::max(g.depth, depth);
        if (depth >= 0.5 * h) {
            wFrom = std::min(wFrom, j);
            wTo = std::max(wTo, j);
        }
    }
    g.width = wTo >= wFrom ? double(wTo - wFrom + 1) * h : 0.0;
    return g;
}

} // namespace jetpick
