// `verify jet-kerf`: the jet alone slotting the rock (sim/Kerf.h), its kerf on the physical clock
// (coupling/JetErosion.h, docs/theory.md §5.4).
#include "sim/Kerf.h"
#include "sim/VerificationChecks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace jetpick::verify {
namespace {

struct KerfRun {
    double depth = 0, width = 0; ///< m
};

/// The kerf of the scene's jet at `pressure` (Pa), physical traverse `speed` (m/s), speed-up and
/// coupling rate, on cells of half the jet's radius over ten radii of travel.
KerfRun kerfRun(const SceneDesc& base, double pressure, double speed, double speedUp, double coupling) {
    SceneDesc s = base;
    s.type = "kerf";
    if (s.jet.mode == "none") s.jet.mode = "JFP";
    s.jet.pressure = pressure;
    s.jet.couplingRate = coupling;
    s.pick.speed = speed;
    s.pick.speedUp = speedUp;
    s.rock.voxelSize = 0.5 * s.jet.radius;
    s.water.particleSpacing = std::min(s.water.particleSpacing, s.rock.voxelSize / 2.0);
    s.pick.travel = 10.0 * s.jet.radius;
    KerfSimulation kerf(s);
    while (!kerf.done()) kerf.step();
    const KerfProfile p = kerf.profile();
    return {p.maxDepth, p.width};
}

std::string mm(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v * 1e3);
    return b;
}

} // namespace

std::vector<CheckResult> verifyJetKerf(const SceneDesc& base) {
    std::vector<CheckResult> out;
    const double v2 = 2.0 / 60.0, p60 = 60e6; // 2 m/min, 60 MPa
    // The simulated traverse speed is kept at 10 m/s (2 m/min at a speed-up of 300) below: a slower
    // physical traverse takes a larger speed-up.
    const double simulated = v2 * 300.0;

    // 1. Clock invariance: the same physical traverse on the rock's clock sped up 30, 100 and 300
    // times, and the water's clock at 0.05, 0.1 and 0.2 of the rock's.
    struct Clock {
        double speedUp, coupling;
    };
    const Clock clocks[] = {{300, 0.1}, {100, 0.1}, {30, 0.1}, {300, 0.05}, {300, 0.2}};
    std::vector<KerfRun> runs;
    double meanDepth = 0, meanWidth = 0;
    for (const Clock& c : clocks) {
        runs.push_back(kerfRun(base, p60, v2, c.speedUp, c.coupling));
        meanDepth += runs.back().depth / 5.0;
        meanWidth += runs.back().width / 5.0;
    }
    for (size_t i = 0; i < runs.size(); ++i) {
        const std::string tag = "s" + std::to_string(int(clocks[i].speedUp)) + "_f" +
                                std::to_string(int(std::lround(clocks[i].coupling * 100))) + "pct";
        out.push_back(check("jet-kerf.clock_depth_" + tag, meanDepth > 0 ? runs[i].depth / meanDepth : 0.0,
                            1.0, 0.1, "-",
                            "kerf depth " + mm(runs[i].depth) + " mm over the mean of the five clocks, " +
                                mm(meanDepth) + " mm"));
        out.push_back(check("jet-kerf.clock_width_" + tag, meanWidth > 0 ? runs[i].width / meanWidth : 0.0,
                            1.0, 0.1, "-",
                            "kerf width " + mm(runs[i].width) + " mm over the mean of the five clocks, " +
                                mm(meanWidth) + " mm"));
    }

    // 2. The pressure series: depth against the pressure, a straight line through the points with a
    // kerf; its intercept is the threshold.
    const double threshold = base.rock.jetThreshold;
    std::vector<double> ps, hs;
    for (double mpa : {10.0, 20.0, 30.0, 40.0, 50.0}) {
        const KerfRun r = kerfRun(base, mpa * 1e6, v2, 300, 0.1);
        if (!(r.depth > 0.0)) continue;
        ps.push_back(mpa * 1e6);
        hs.push_back(r.depth);
    }
    ps.push_back(p60);
    hs.push_back(runs[0].depth);
    double intercept = 0;
    if (ps.size() >= 2) {
        const double n = double(ps.size());
        double mp = 0, mh = 0;
        for (size_t i = 0; i < ps.size(); ++i) {
            mp += ps[i] / n;
            mh += hs[i] / n;
        }
        double num = 0, den = 0;
        for (size_t i = 0; i < ps.size(); ++i) {
            num += (ps[i] - mp) * (hs[i] - mh);
            den += (ps[i] - mp) * (ps[i] - mp);
        }
        const double slope = den > 0 ? num / den : 0.0;
        intercept = slope > 0 ? mp - mh / slope : 0.0;
    }
    out.push_back(check("jet-kerf.threshold_intercept", intercept * 1e-6, threshold * 1e-6, 10.0, "MPa",
                        "the pressure where the straight line of kerf depth against pressure (" +
                            std::to_string(ps.size()) + " pressures with a kerf, 10..60 MPa) meets zero"));

    // 3. The traverse series at 60 MPa: d ln h / d ln v at high and low speeds, at one physical time
    // per water time, 300, where the kerf is the same across speed-ups (the series is not to mix the
    // speed with that ratio, on which the kerf depends: docs/decisions/jet-erosion-clock.md). The
    // speed-up is the simulated speed over the physical one, at most 300 (a coupling rate of 1).
    const double speeds[] = {1.0 / 60.0, v2, 8.0 / 60.0, 16.0 / 60.0};
    constexpr double perWater = 300.0;
    double h[4];
    double w[4];
    for (int i = 0; i < 4; ++i) {
        const double speedUp = std::min(perWater, simulated / speeds[i]);
        const KerfRun r = kerfRun(base, p60, speeds[i], speedUp, speedUp / perWater);
        h[i] = r.depth;
        w[i] = r.width;
    }
    const auto slope = [&](int a, int b) {
        return h[a] > 0 && h[b] > 0 ? std::log(h[b] / h[a]) / std::log(speeds[b] / speeds[a]) : 0.0;
    };
    const double high = slope(2, 3), low = slope(0, 1);
    out.push_back(
        check("jet-kerf.traverse_slope_high", high, -1.0, 0.25, "-",
              "d ln h / d ln v between 8 and 16 m/min (depths " + mm(h[2]) + ", " + mm(h[3]) + " mm)"));
    out.push_back(within("jet-kerf.traverse_flattening", low - high, 0.1, 1.0, "-",
                         "d ln h / d ln v between 1 and 2 m/min (" + std::to_string(low) +
                             ") less steep than at 8..16 m/min (depths " + mm(h[0]) + ", " + mm(h[1]) +
                             " mm)"));

    // 4. The width: 1.5..3 jet diameters, not growing with the dwell.
    const double diameter = 2.0 * base.jet.radius;
    out.push_back(within("jet-kerf.width_diameters", runs[0].width / diameter, 1.5, 3.0, "-",
                         "kerf width at 60 MPa, 2 m/min over the jet's diameter"));
    out.push_back(within(
        "jet-kerf.width_dwell", w[3] > 0 ? w[0] / w[3] : std::numeric_limits<double>::infinity(), 0.0, 1.25,
        "-", "kerf width at 1 m/min (" + mm(w[0]) + " mm) over that at 16 m/min (" + mm(w[3]) + " mm)"));
    return out;
}

} // namespace jetpick::verify
