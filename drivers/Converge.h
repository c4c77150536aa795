#pragma once
// `jetpick converge`: a scene at a ladder of fidelities, each level's quantities against the
// finest level's, and what each level costs (docs/interface.md; docs/theory.md §7).
//
// The folder holds `scenes/NAME.toml` and `runs/NAME/` for every run (NAME is `LEVEL-rK`, with
// `LEVEL-rK-alone` beside it for the pick-alone twin when the scene has a jet), `converge.csv`
// (one row per level: `level,wall_s,<quantity>...,<quantity>_err_rel...`, then the level's knobs,
// the standard errors over the repeats and the error's own standard error), `converge.json` (the
// same with every repeat's value) and, with --plots, `converge.png`.
//
// Repeats: one cut is one sample of a chaotic chip sequence (its mean force scatters by ~10 % from
// a cutting depth 0.5 % away), so `--repeats N` runs each level N times at depths spaced 0.5 %
// apart around the scene's, and reports means and standard errors. An error smaller than its
// standard error is not resolved.

#include <string>
#include <vector>

namespace jetpick::driver {

struct ConvergeOptions {
    std::string scene;               ///< scene file, or "" for the built-in default
    std::vector<std::string> sets;   ///< overrides for every level (a resolution knob set here is pinned)
    std::string out;                 ///< the converge folder
    std::vector<std::string> levels; ///< coarsest first; the last is the reference ("" = all presets)
    int repeats = 1;                 ///< runs per level
    int jobs = 1;                    ///< processes at once
    int threads = 0;                 ///< threads in all (0: all cores), split between the jobs
    bool resume = false;             ///< skip runs whose summary says completed
    bool quiet = false;
    bool plots = false; ///< draw converge.png (tools/plot_converge.py)
};

/// Runs the ladder; returns the exit code (2 for bad input, 3 if any run failed).
int convergeCommand(const ConvergeOptions& opt);

/// The depths of `repeats` runs around `depth`: spaced 0.5 % apart, centred on it.
std::vector<double> repeatDepths(double depth, int repeats);

} // namespace jetpick::driver
