#include "Sweep.h"

#include "Output.h"
#include "Plots.h"
#include "RunCommon.h"
#include "SceneFile.h"
#include "StudyCommon.h"
#include "SweepFile.h"
#include "scene/Fidelity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace jetpick::driver {
namespace {

namespace fs = std::filesystem;

struct SweepRun : StudyRun {
    bool baseline = false;           ///< added as another run's pick alone
    std::vector<std::string> values; ///< the swept values ("" for an added baseline)
    int baselineOf = -1;             ///< index of its pick-alone run; -1 without a jet
};

/// --resume after the sweep's runs were renumbered (a value added to a list, a list reordered, more
/// repeats): a completed run folder whose scene the sweep now plans under another name moves to
/// that name, with its log, instead of being run again; its manifest keeps the command line it ran
/// with. A folder whose scene no run plans is left alone unless a moved run takes its name, as a
/// rerun would overwrite it. Folders move through a staging folder, so that two runs can swap
/// names; a move that was stopped leaves its runs staged, and the next resume takes them from
/// there. Returns the moves made (from, relative to runs/, and to).
std::vector<std::pair<std::string, std::string>> moveRenumberedRuns(const std::string& out,
                                                                    const std::vector<SweepRun>& runs) {
    const fs::path dir = fs::path(out) / "runs";
    std::vector<std::pair<std::string, std::string>> made;
    if (!fs::is_directory(dir)) return made;
    const std::string stagePrefix = ".renumbered-";
    std::vector<bool> inPlace(runs.size());
    std::set<std::string> kept;
    for (size_t k = 0; k < runs.size(); ++k) {
        const std::string d = (dir / runs[k].name).string();
        inPlace[k] = completedOnScene(d, runs[k].resolvedText);
        if (inPlace[k]) kept.insert(runs[k].name);
    }
    // The completed folders not kept in place and those a stopped move left staged, by scene (the
    // first by path for equal scenes).
    std::vector<fs::path> folders;
    for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory()) continue;
        if (name.rfind(stagePrefix, 0) == 0) {
            for (const fs::directory_entry& staged : fs::directory_iterator(e.path()))
                if (staged.is_directory()) folders.push_back(staged.path());
        } else if (name[0] != '.' && !kept.count(name)) {
            folders.push_back(e.path());
        }
    }
    std::sort(folders.begin(), folders.end());
    std::map<std::string, fs::path> byScene;
    for (const fs::path& folder : folders) {
        if (!runCompleted(folder.string())) continue;
        if (const std::optional<std::string> scene = resolvedSceneIn(folder.string()))
            byScene.emplace(*scene, folder);
    }
    std::vector<std::pair<fs::path, std::string>> moves;
    for (size_t k = 0; k < runs.size(); ++k) {
        if (inPlace[k]) continue;
        const auto found = byScene.find(runs[k].resolvedText);
        if (found == byScene.end()) continue;
        moves.emplace_back(found->second, runs[k].name);
        byScene.erase(found);
    }
    if (moves.empty()) return made;
    int free = 0;
    while (fs::exists(dir / (stagePrefix + std::to_string(free)))) ++free;
    const fs::path stage = dir / (stagePrefix + std::to_string(free));
    fs::create_directory(stage);
    const auto log = [](const fs::path& run) { return fs::path(run.string() + ".log"); };
    const auto moveRun = [&](const fs::path& from, const fs::path& to) {
        fs::rename(from, to);
        if (fs::exists(log(from))) fs::rename(log(from), log(to));
    };
    for (size_t m = 0; m < moves.size(); ++m) {
        made.emplace_back(fs::relative(moves[m].first, dir).string(), moves[m].second);
        moveRun(moves[m].first, stage / std::to_string(m));
    }
    for (size_t m = 0; m < moves.size(); ++m) {
        const fs::path to = dir / moves[m].second;
        fs::remove_all(to);
        fs::remove(log(to));
        moveRun(stage / std::to_string(m), to);
    }
    // The stages emptied, this one's and a stopped move's.
    std::vector<fs::path> empty;
    for (const fs::directory_entry& e : fs::directory_iterator(dir))
        if (e.is_directory() && e.path().filename().string().rfind(stagePrefix, 0) == 0 &&
            fs::is_empty(e.path()))
            empty.push_back(e.path());
    for (const fs::path& e : empty) fs::remove(e);
    return made;
}

/// What decides a run's pick-alone twin: the scene with the water and the jet left out.
std::string aloneKey(SceneDesc scene) {
    scene.jet = JetDesc{};
    scene.water = WaterDesc{};
    scene.jet.mode = "none";
    return sceneToToml(scene, false);
}

/// The `jetpick run` arguments of a run, with paths under `root` ("" for relative ones).
/// results.csv from the runs' summaries.
void writeResults(const std::string& out, const SweepPlan& plan, const std::vector<SweepRun>& runs,
                  const std::map<std::string, std::string>& failures) {
    std::ostringstream os;
    os << "run,kind,status";
    for (const std::string& key : plan.keys) os << "," << csvField(key);
    os << ",mode,pressure_MPa,depth_mm,distance_mm,fidelity,Fc_mean_N,Fc_std_N,Fc_peak_N,Fc_max_N,"
          "Fn_mean_N,Fs_mean_N,chips,chip_spacing_mm,groove_area_mm2,groove_width_mm,groove_depth_mm,"
          "groove_volume_mm3,specific_energy_MJ_per_m3,dominant_freq_per_mm,dominant_freq_Hz,"
          "chip_band_power_fraction,jet_force_on_rock_N,wall_s,baseline,"
          "decrease_rate_pct\n";
    std::vector<json> summaries;
    for (const SweepRun& r : runs)
        summaries.push_back(readSummary(out + "/runs/" + r.name + "/summary.json"));
    auto meanFc = [&](size_t k) -> double {
        const json& s = summaries[k];
        if (!summaryCompleted(s)) return std::nan("");
        return s["force"].value("cutting_mean_N", std::nan(""));
    };
    for (size_t k = 0; k < runs.size(); ++k) {
        const SweepRun& r = runs[k];
        const json& s = summaries[k];
        std::string status = s.is_object() ? s.value("status", "unknown") : "missing";
        if (auto f = failures.find(r.name); f != failures.end()) status = f->second;
        os << r.name << "," << (r.baseline ? "baseline" : "run") << "," << csvField(status);
        for (const std::string& v : r.values) os << "," << csvField(v);
        const json& force = jsonBlock(s, "force");
        const json& groove = jsonBlock(s, "groove");
        const json& jet = jsonBlock(s, "jet");
        const json& timing = jsonBlock(s, "timing");
        const json& spectrum = jsonBlock(s, "spectrum");
        os << "," << (s.is_object() ? csvField(s.value("mode", "")) : "") << ","
           << jsonNumber(s, "pressure_MPa") << "," << jsonNumber(s, "depth_mm") << ","
           << jsonNumber(s, "distance_mm") << "," << (s.is_object() ? csvField(s.value("fidelity", "")) : "")
           << "," << jsonNumber(force, "cutting_mean_N") << "," << jsonNumber(force, "cutting_std_N") << ","
           << jsonNumber(force, "cutting_peak_N") << "," << jsonNumber(force, "cutting_max_N") << ","
           << jsonNumber(force, "normal_mean_N") << "," << jsonNumber(force, "lateral_mean_N") << ","
           << jsonNumber(force, "chips") << "," << jsonNumber(force, "chip_spacing_mm") << ","
           << jsonNumber(groove, "area_mm2") << "," << jsonNumber(groove, "width_mm") << ","
           << jsonNumber(groove, "depth_mm") << "," << jsonNumber(groove, "volume_mm3") << ","
           << jsonNumber(s, "specific_energy_MJ_per_m3") << ","
           << jsonNumber(spectrum, "dominant_freq_per_mm") << "," << jsonNumber(spectrum, "dominant_freq_Hz")
           << "," << jsonNumber(spectrum, "chip_band_power_fraction") << ","
           << jsonNumber(jet, "force_on_rock_mean_N") << "," << jsonNumber(timing, "wall_s") << ",";
        if (r.baselineOf >= 0) {
            os << runs[size_t(r.baselineOf)].name << ",";
            const double rate = decreaseRatePct(meanFc(size_t(r.baselineOf)), meanFc(k));
            if (std::isfinite(rate)) os << fmt::format("{}", rate);
        } else {
            os << ",";
        }
        os << "\n";
    }
    writeTextAtomic(out + "/results.csv", os.str());
}

} // namespace

int sweepCommand(const SweepOptions& opt) {
    // 1. The plan and every run's scene, checked before anything is written.
    SweepPlan plan;
    std::vector<SweepRun> runs;
    try {
        plan = readSweepFile(opt.file);
        if (!opt.fidelity.empty()) {
            SceneDesc probe;
            try {
                applyFidelity(probe, opt.fidelity);
            } catch (const std::invalid_argument& e) {
                std::cerr << "jetpick: --fidelity: " << e.what() << "\n";
                return kBadInput;
            }
        }
        if (!checkProcessCounts("sweep", opt.jobs, opt.threads)) return kBadInput;
        // The base scene, read once: its errors name its own file and line.
        const SceneDesc base = plan.baseScene.empty() ? SceneDesc{} : readSceneFile(plan.baseScene);
        const std::vector<SweepPoint> points = sweepPoints(plan);
        std::map<std::string, int> alone; // aloneKey -> run index
        std::vector<std::string> keys;
        std::vector<bool> withJet;
        for (size_t k = 0; k < points.size(); ++k) {
            SweepRun r;
            r.name = fmt::format("run-{:04d}", k + 1);
            r.fidelity = opt.fidelity;
            r.sets = points[k].overrides;
            r.values = points[k].values;
            SceneDesc scene;
            try {
                scene = resolveScene(base, r.sets, opt.fidelity);
                validateScene(scene, opt.file);
                r.sceneText = sceneToToml(resolveScene(base, r.sets, ""), false);
                r.resolvedText = resolvedSceneText(scene);
            } catch (const InputError& e) {
                std::string values;
                for (size_t a = 0; a < plan.keys.size(); ++a)
                    if (!r.values[a].empty())
                        values += (values.empty() ? "" : ", ") + plan.keys[a] + " = " + r.values[a];
                throw InputError(opt.file, 0, e.key, r.name + " (" + values + "): " + e.reason);
            }
            keys.push_back(aloneKey(scene));
            withJet.push_back(scene.jet.mode != "none");
            if (!withJet.back()) alone.emplace(keys.back(), int(k));
            runs.push_back(std::move(r));
        }
        // The pick alone for each run with a jet: one of the sweep's own runs, or one added.
        int added = 0;
        const size_t swept = runs.size();
        for (size_t k = 0; k < swept; ++k) {
            if (!withJet[k]) continue;
            auto it = alone.find(keys[k]);
            if (it == alone.end()) {
                SweepRun b;
                b.name = fmt::format("alone-{:04d}", ++added);
                b.fidelity = opt.fidelity;
                b.baseline = true;
                b.sets = runs[k].sets;
                b.sets.push_back("jet.mode=none");
                // The run's values but its jet's: what the baseline shares with the runs it serves.
                b.values = runs[k].values;
                for (size_t a = 0; a < plan.keys.size(); ++a)
                    if (plan.keys[a].rfind("jet.", 0) == 0 || plan.keys[a].rfind("water.", 0) == 0)
                        b.values[a].clear();
                b.sceneText = sceneToToml(resolveScene(base, b.sets, ""), false);
                b.resolvedText = resolvedSceneText(resolveScene(base, b.sets, opt.fidelity));
                it = alone.emplace(keys[k], int(runs.size())).first;
                runs.push_back(std::move(b));
            }
            runs[k].baselineOf = it->second;
        }
    } catch (const InputError& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kBadInput;
    }

    const auto [exe, threads] = studyProcesses(opt.threads, opt.jobs);

    // 2. The run list: index, scenes, command lines, the job array.
    const std::string out = opt.out;
    try {
        makeDirectory(out + "/scenes");
        makeDirectory(out + "/runs");
        std::ostringstream index, commands;
        index << "run,kind";
        for (const std::string& key : plan.keys) index << "," << csvField(key);
        index << ",baseline,scene,out\n";
        for (const SweepRun& r : runs) {
            writeTextAtomic(out + "/scenes/" + r.name + ".toml",
                            "# " + r.name + " of sweep " + opt.file + ": base scene and overrides, resolved" +
                                (opt.fidelity.empty() ? "" : " (the preset goes on the command line)") +
                                ".\n" + r.sceneText);
            index << r.name << "," << (r.baseline ? "baseline" : "run");
            for (const std::string& v : r.values) index << "," << csvField(v);
            index << "," << (r.baselineOf >= 0 ? runs[size_t(r.baselineOf)].name : "") << ",scenes/" << r.name
                  << ".toml,runs/" << r.name << "\n";
            std::string line;
            for (const std::string& a : studyRunArguments(exe, r, "", threads))
                line += (line.empty() ? "" : " ") + shellQuote(a);
            commands << line << " > runs/" << r.name << ".log 2>&1\n";
        }
        writeTextAtomic(out + "/index.csv", index.str());
        writeTextAtomic(out + "/commands.txt", commands.str());
        writeTextAtomic(out + "/slurm.sh",
                        fmt::format("#!/bin/bash\n"
                                    "# The sweep as a Slurm job array: task i runs line i of commands.txt.\n"
                                    "# Submit from anywhere: sbatch {0}/slurm.sh. Then `jetpick sweep ... "
                                    "--resume` in place collects results.csv without rerunning.\n"
                                    "#SBATCH --job-name=jetpick-sweep\n"
                                    "#SBATCH --array=1-{1}\n"
                                    "#SBATCH --cpus-per-task={2}\n"
                                    "cd {3}\n"
                                    "eval \"$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" commands.txt)\"\n",
                                    out, runs.size(), threads, shellQuote(fs::absolute(out).string())));
        fs::permissions(out + "/slurm.sh",
                        fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                        fs::perm_options::add);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    const size_t baselines =
        size_t(std::count_if(runs.begin(), runs.end(), [](const SweepRun& r) { return r.baseline; }));
    if (opt.expand) {
        std::cout << fmt::format("{}: {} runs ({} of them the pick alone, added) in {}: index.csv, scenes/, "
                                 "commands.txt (cd {} && parallel -j {} < commands.txt), slurm.sh\n",
                                 opt.file, runs.size(), baselines, out, out, opt.jobs);
        return kOk;
    }

    // 3. The runs, `jobs` processes at once.
    if (opt.resume) {
        try {
            for (const auto& [from, to] : moveRenumberedRuns(out, runs))
                if (!opt.quiet)
                    std::cout << to << ": completed as " << from
                              << " on the same scene; moved, not run again\n";
        } catch (const std::exception& e) {
            std::cerr << "jetpick: sweep --resume: " << e.what() << "\n";
            return kIo;
        }
    }
    const std::string root = fs::absolute(out).string();
    std::vector<const StudyRun*> all;
    for (const SweepRun& r : runs) all.push_back(&r);
    const std::vector<ChildRun> children = pendingRuns(all, exe, root, threads, opt.resume, opt.quiet);
    if (!opt.quiet)
        std::cout << fmt::format(
                         "{}: {} runs ({} added pick-alone), {} to run, {} at a time on {} thread{} each\n",
                         opt.file, runs.size(), baselines, children.size(), opt.jobs, threads,
                         threads == 1 ? "" : "s")
                  << std::flush;
    const std::map<std::string, std::string> failures = runChildren(children, opt.jobs, opt.quiet);

    // 4. The results, from the summaries alone.
    try {
        writeResults(out, plan, runs, failures);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    if (reportFailures("sweep", failures)) return kNumerical;
    if (!opt.quiet) std::cout << "results: " << out << "/results.csv\n";
    if (opt.plots && !drawPictures("plot_sweep.py", {out})) return kIo;
    return kOk;
}

} // namespace jetpick::driver
