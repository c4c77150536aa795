// jetpick bench: the rock's and the water's kernels on fixed blocks (sim/Bench.h).
#include "Commands.h"
#include "sim/Bench.h"

#include <fmt/core.h>
#include <iostream>

namespace jetpick::driver {

int benchCommand(bool asJson, int threads, int size, int steps) {
    if (!setThreads(threads)) return kBadInput;
    if (size < 4 || size > 400 || steps < 1) {
        std::cerr << "jetpick: bench: --size must be in 4..400 and --steps positive\n";
        return kBadInput;
    }
    BenchOptions opt;
    opt.cellsPerEdge = size;
    opt.steps = steps;
    auto figures = benchRock(opt);
    const auto sph = benchSph(opt);
    figures.insert(figures.end() - 1, sph.begin(), sph.end()); // threads stays last
    if (asJson) {
        json j = json::object();
        for (const auto& f : figures) j[f.name] = f.value;
        j["version"] = versionJson();
        std::cout << j.dump(2) << "\n";
    } else {
        for (const auto& f : figures)
            std::cout << fmt::format("{:<32} {:>14.6g} {}\n", f.name, f.value, f.unit);
    }
    return kOk;
}

} // namespace jetpick::driver
