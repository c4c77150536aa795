// jetpick: rock breaking by a conical pick assisted by a high-pressure water jet.
//
// Sample runs:
//   jetpick run                                   # the built-in default scene
//   jetpick run --set specimen.test=tension --out runs/tension
//   jetpick run scene.toml --set rock.voxel_mm=1 --threads 2 --quiet
//   jetpick verify                                # every verification case
//   jetpick verify ucs wave --json
//   jetpick verify --stability                    # the stiff and extreme cases, at the fast preset
//   jetpick bench --json
//   jetpick sweep study.toml --out runs/study --fidelity fast --jobs 2
//   jetpick converge --set pick.travel_mm=40 --levels coarse,fast,standard --repeats 3 --out runs/conv
//   jetpick spectrum runs/cut/force.csv --depth-mm 10
//   jetpick groove runs/jsp2 runs/jsp15 --out runs/grooves
//   jetpick scene --print-defaults
//
// Exit codes: 0 success, 1 failed verification, 2 bad input, 3 numerical failure, 4 I/O error.

#include "Commands.h"
#include "Converge.h"
#include "Groove.h"
#include "Sweep.h"
#include "jetpick_version.h"

#include <CLI/CLI.hpp>
#include <sstream>

using namespace jetpick::driver;

int main(int argc, char** argv) {
    CLI::App app{"jetpick: rock cutting by a conical pick assisted by a high-pressure water jet"};
    app.require_subcommand(1);
    app.set_version_flag("--version",
                         std::string("jetpick ") + JETPICK_GIT_HASH + (JETPICK_GIT_DIRTY ? "-dirty" : ""));

    RunOptions run;
    auto* runCmd = app.add_subcommand("run", "run one scene (the built-in default without a file)");
    runCmd->add_option("scene", run.scene, "scene file (TOML)");
    runCmd->add_option("--set", run.overrides, "override a scene key: key=value (file units)")->take_all();
    runCmd->add_option("--out", run.out, "output folder (default runs/<timestamp>)");
    runCmd->add_option("--threads", run.threads, "OpenMP threads (0: all)");
    runCmd->add_flag("--quiet", run.quiet, "no progress output");
    runCmd->add_flag("--plots", run.plots,
                     "draw force.png, spectrum.png and chips.png of a cut (needs matplotlib)");
    runCmd->add_option("--fidelity", run.fidelity,
                       "resolution preset from the depth: coarse, fast, standard or fine (under --set)");

    std::vector<std::string> verifyNames, verifyOverrides;
    bool verifyList = false, verifyJson = false, verifyStability = false;
    int verifyThreads = 0;
    auto* verifyCmd = app.add_subcommand("verify", "run the built-in verification cases");
    verifyCmd->add_option("names", verifyNames, "cases to run (default: all)");
    verifyCmd->add_flag("--list", verifyList, "list the cases");
    verifyCmd->add_flag("--json", verifyJson, "print a JSON array");
    verifyCmd->add_flag("--stability", verifyStability,
                        "run the stiff and extreme cases (stability-*, or those named) at the fast preset");
    verifyCmd->add_option("--set", verifyOverrides, "override a scene key for the cases")->take_all();
    verifyCmd->add_option("--threads", verifyThreads, "OpenMP threads (0: all)");

    bool benchJson = false;
    int benchThreads = 0, benchSize = 60, benchSteps = 100;
    auto* benchCmd = app.add_subcommand("bench", "fixed-size throughput kernels");
    benchCmd->add_flag("--json", benchJson, "print JSON");
    benchCmd->add_option("--threads", benchThreads, "OpenMP threads (0: all)");
    benchCmd->add_option("--size", benchSize, "rock block edge in cells (default 60: 216000 cells)");
    benchCmd->add_option("--steps", benchSteps, "steps per repeat (default 100)");

    SweepOptions sweep;
    auto* sweepCmd = app.add_subcommand("sweep", "run a parameter study from a sweep file");
    sweepCmd->add_option("file", sweep.file, "sweep file (TOML)")->required();
    sweepCmd->add_option("--out", sweep.out, "sweep folder")->required();
    sweepCmd->add_option("--fidelity", sweep.fidelity,
                         "resolution preset for every run (under the sweep's keys)");
    sweepCmd->add_option("--jobs", sweep.jobs,
                         "runs at once (default 1); the threads are split between them");
    sweepCmd->add_option("--threads", sweep.threads, "threads in all (0: all cores)");
    sweepCmd->add_flag("--resume", sweep.resume, "skip runs whose summary.json says completed");
    sweepCmd->add_flag("--expand", sweep.expand,
                       "write index.csv, the scenes, commands.txt (GNU parallel) and slurm.sh, run nothing");
    sweepCmd->add_flag("--quiet", sweep.quiet, "no progress output");
    sweepCmd->add_flag("--plots", sweep.plots, "draw the decrease rates and spectra (needs matplotlib)");

    ConvergeOptions conv;
    std::string convLevels;
    auto* convCmd =
        app.add_subcommand("converge", "a cut at a ladder of fidelities: error against wall time");
    convCmd->add_option("scene", conv.scene, "scene file (TOML; default: the built-in scene)");
    convCmd->add_option("--set", conv.sets, "override a scene key for every level: key=value")->take_all();
    convCmd->add_option("--out", conv.out, "converge folder")->required();
    convCmd->add_option("--levels", convLevels,
                        "presets, coarsest first, comma-separated; the last is the reference "
                        "(default: coarse,fast,standard,fine)");
    convCmd->add_option("--repeats", conv.repeats, "runs per level at depths 0.5 % apart (default 1)");
    convCmd->add_option("--jobs", conv.jobs, "runs at once (default 1); the threads are split between them");
    convCmd->add_option("--threads", conv.threads, "threads in all (0: all cores)");
    convCmd->add_flag("--resume", conv.resume, "skip runs whose summary.json says completed");
    convCmd->add_flag("--quiet", conv.quiet, "no progress output");
    convCmd->add_flag("--plots", conv.plots, "draw converge.png (needs matplotlib)");

    std::vector<std::string> grooveRuns;
    std::string grooveOut;
    auto* grooveCmd = app.add_subcommand("groove", "overlay the mean groove cross-sections of cut runs");
    grooveCmd->add_option("runs", grooveRuns, "run folders")->required();
    grooveCmd->add_option("--out", grooveOut, "output folder (default: the current one)");

    SpectrumOptions spec;
    auto* spectrumCmd = app.add_subcommand("spectrum", "Welch power spectral density of a force history");
    spectrumCmd->add_option("file", spec.file, "force.csv (columns travel_mm, Fc_N, Fn_N, Fs_N)")->required();
    spectrumCmd->add_option("--out", spec.out, "output folder (default: the file's folder)");
    spectrumCmd->add_option("--from-mm", spec.from, "start of the travel range (default: the first sample)");
    spectrumCmd->add_option("--to-mm", spec.to, "end of the travel range (default: the last sample)");
    spectrumCmd->add_option("--segment-mm", spec.segment, "segment length (default: a quarter of the range)");
    spectrumCmd->add_option("--overlap", spec.overlap, "overlap of successive segments (default 0.5)");
    spectrumCmd->add_option("--speed-m-per-min", spec.speed, "physical traverse speed for Hz (default 2)");
    spectrumCmd->add_option("--depth-mm", spec.depth, "cutting depth d: power in the chip band 1/(3d)..1/d");

    SceneOptions sceneOpt;
    auto* sceneCmd = app.add_subcommand("scene", "scene keys and checks");
    sceneCmd->add_flag("--print-defaults", sceneOpt.printDefaults,
                       "print every key with its default, unit, range and doc");
    sceneCmd->add_option("--check", sceneOpt.checkFile, "check a scene file and print it resolved");
    sceneCmd->add_flag("--layouts", sceneOpt.printLayouts,
                       "print the four jet layouts and the pick's outline as JSON, for the scene of "
                       "--check or the default (tools/plot_layouts.py draws them)");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = app.exit(e);
        return rc == 0 ? kOk : kBadInput;
    }

    try {
        if (runCmd->parsed()) {
            for (int i = 0; i < argc; ++i) run.commandLine += (i ? " " : "") + std::string(argv[i]);
            return runCommand(run);
        }
        if (verifyCmd->parsed())
            return verifyCommand(verifyNames, verifyList, verifyJson, verifyStability, verifyOverrides,
                                 verifyThreads);
        if (benchCmd->parsed()) return benchCommand(benchJson, benchThreads, benchSize, benchSteps);
        if (sweepCmd->parsed()) return sweepCommand(sweep);
        if (spectrumCmd->parsed()) return spectrumCommand(spec);
        if (convCmd->parsed()) {
            std::stringstream ss(convLevels);
            for (std::string l; std::getline(ss, l, ',');) conv.levels.push_back(l);
            return convergeCommand(conv);
        }
        if (grooveCmd->parsed()) return grooveCommand(grooveRuns, grooveOut);
        if (sceneCmd->parsed()) return sceneCommand(sceneOpt);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: internal error: " << e.what() << "\n";
        return kNumerical;
    }
    return kOk;
}
