#pragma once
// One sample of a cut's force history: what the cut records every step (sim/Cut.h) and what the
// analysis of the history reads (analysis/CutAnalysis.h).

#include <array>

namespace jetpick {

struct ForceSample {
    double travel;                       ///< pick travel from the start, m
    double time;                         ///< simulated time, s
    double fc, fn, fs;                   ///< force on the pick (rock contact and water), along -x, z and y, N
    double jetFx = 0;                    ///< force of the water on the rock along the cut, N
    double jetFy = 0;                    ///< sideways force of the water on the rock, N
    double jetFz = 0;                    ///< vertical force of the water on the rock (down is negative), N
    double fcWater = 0;                  ///< the water's part of fc, N
    std::array<double, 3> nozzle{};      ///< force of the water on the nozzle's buffer, N
    std::array<double, 3> waterOnPick{}; ///< force of the water on the pick (x, y, z), N
};

} // namespace jetpick
