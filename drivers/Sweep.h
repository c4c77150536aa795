#pragma once
// `jetpick sweep`: a parameter study from a sweep file (io/SweepFile.h), one `jetpick run` process
// per run (docs/interface.md).
//
// The sweep folder holds `index.csv` (one row per run: its name, kind, swept values and its
// pick-alone baseline), `scenes/NAME.toml` (the run's scene: base scene and overrides, resolved),
// `commands.txt` (one complete `jetpick run` command line per run, relative to the folder, for GNU
// parallel), `slurm.sh` (a job array over those lines), `runs/NAME/` (each run's folder),
// `runs/NAME.log` (its output) and, once runs have finished, `results.csv`. A run with a jet gets
// the pick alone on the same scene as its baseline (`decrease_rate_pct`); a baseline the sweep
// does not hold already is added as a run `alone-NNNN`.

#include <string>

namespace jetpick::driver {

struct SweepOptions {
    std::string file;     ///< the sweep file
    std::string out;      ///< the sweep folder
    std::string fidelity; ///< preset for every run, or ""
    int jobs = 1;         ///< processes at once
    int threads = 0;      ///< threads in all (0: all cores), split between the jobs
    bool resume = false;  ///< skip runs whose summary says completed
    bool expand = false;  ///< write the run list only
    bool quiet = false;
    bool plots = false; ///< draw the sweep's pictures (tools/plot_sweep.py) at the end
};

/// Runs the sweep; returns the exit code (2 for a bad sweep file, 3 if any run failed).
int sweepCommand(const SweepOptions& opt);

} // namespace jetpick::driver
