// The linear cut: contact forces, momentum, energy, the moving window.
#include "sim/Cut.h"

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>

using namespace jetpick;

TEST_CASE("explore cut", "[cut][explore][.]") {
    SceneDesc s;
    s.pick.depth = 5e-3;
    s.pick.travel = 25e-3;
    s.rock.voxelSize = 1e-3;
    s.rock.bandDepths = 2.0;
    s.pick.speedUp = 300;
    CutSimulation cut(s);
    const auto t0 = std::chrono::steady_clock::now();
    size_t n = 0;
    while (!cut.done()) {
        cut.step();
        if (++n % 2000 == 0) {
            const auto& f = cut.history().back();
            std::printf("travel %.2f mm Fc %.1f Fn %.1f Fs %.1f cells %zu cand %zu eroded %zu\n",
                        f.travel * 1e3, f.fc, f.fn, f.fs, cut.rock().numCells, cut.contactCandidates(),
                        cut.rock().erodedCells);
        }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("steps %zu wall %.1f s, %.3g element-steps/s, rebuilds %zu\n", n, wall,
                cut.elementSteps() / wall, cut.windowRebuilds());
}
