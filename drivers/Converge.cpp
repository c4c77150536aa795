#include "Converge.h"

#include "Output.h"
#include "Plots.h"
#include "SceneFile.h"
#include "StudyCommon.h"
#include "SweepFile.h"
#include "scene/Fidelity.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/core.h>
#include <iostream>
#include <map>
#include <sstream>

namespace jetpick::driver {
namespace {

namespace fs = std::filesystem;

/// One `jetpick run` of the ladder.
/// A run of the ladder: LEVEL-rK or LEVEL-rK-alone, its preset the level, its overrides the user's,
/// the repeat's depth and, for a twin, jet.mode=none.
using LadderRun = StudyRun;

/// What converge compares between levels: each taken from one run's summary, or (the decrease
/// rate) from a run and its pick-alone twin.
struct Quantity {
    const char* name;
    const char* block; ///< summary block ("" for the top level)
    const char* key;
    bool needsJet; ///< the decrease rate
};

constexpr Quantity kQuantities[] = {
    {"Fc_mean_N", "force", "cutting_mean_N", false},
    {"decrease_rate_pct", "", "", true},
    {"groove_area_mm2", "groove", "area_mm2", false},
    {"dominant_freq_per_mm", "spectrum", "dominant_freq_per_mm", false},
};

double summaryValue(const json& s, const Quantity& q) {
    const json& block = std::string(q.block).empty() ? s : jsonBlock(s, q.block);
    const std::string text = jsonNumber(block, q.key);
    return text.empty() ? std::nan("") : block[q.key].get<double>();
}

struct Stats {
    double mean = std::nan(""), se = std::nan("");
    std::vector<double> values;
};

Stats stats(const std::vector<double>& v) {
    Stats s;
    s.values = v;
    if (v.empty()) return s;
    double sum = 0.0;
    for (double x : v) sum += x;
    s.mean = sum / double(v.size());
    if (v.size() > 1) {
        double ss = 0.0;
        for (double x : v) ss += (x - s.mean) * (x - s.mean);
        s.se = std::sqrt(ss / double(v.size() - 1) / double(v.size()));
    } else {
        s.se = 0.0;
    }
    return s;
}

std::string num(double x) {
    return std::isfinite(x) ? fmt::format("{}", x) : "";
}

} // namespace

std::vector<double> repeatDepths(double depth, int repeats) {
    std::vector<double> d;
    for (const double f : repeatFactors(repeats)) d.push_back(depth * f);
    return d;
}

int convergeCommand(const ConvergeOptions& opt) {
    // 1. The ladder and every run's scene, checked before anything is written.
    std::vector<std::string> levels = opt.levels;
    if (levels.empty()) levels = fidelityLevels();
    const std::vector<std::string>& known = fidelityLevels();
    for (const std::string& l : levels)
        if (std::find(known.begin(), known.end(), l) == known.end()) {
            std::string names;
            for (const std::string& k : known) names += (names.empty() ? "" : ", ") + k;
            std::cerr << "jetpick: converge: --levels: unknown level '" << l << "' (" << names << ")\n";
            return kBadInput;
        }
    for (size_t a = 0; a < levels.size(); ++a)
        for (size_t b = a + 1; b < levels.size(); ++b)
            if (levels[a] == levels[b]) {
                std::cerr << "jetpick: converge: --levels: '" << levels[a] << "' appears twice\n";
                return kBadInput;
            }
    if (levels.size() < 2) {
        std::cerr << "jetpick: converge: --levels: need at least two levels (the last is the reference)\n";
        return kBadInput;
    }
    if (opt.repeats < 1 || opt.repeats > 100) {
        std::cerr << "jetpick: converge: --repeats: " << opt.repeats << " is not a repeat count (1..100)\n";
        return kBadInput;
    }
    if (!checkProcessCounts("converge", opt.jobs, opt.threads)) return kBadInput;

    std::vector<LadderRun> runs;
    std::map<std::string, SceneDesc> levelScene; // the scene at each level, at its own depth
    bool withJet = false;
    try {
        const SceneDesc base = opt.scene.empty() ? SceneDesc{} : readSceneFile(opt.scene);
        const std::string origin = opt.scene.empty() ? "--set" : opt.scene;
        const SceneDesc user = resolveScene(base, opt.sets, "");
        validateScene(user, origin);
        if (user.type != "cut") {
            std::cerr << "jetpick: converge: " << origin << ": scene.type is '" << user.type
                      << "': converge compares cuts\n";
            return kBadInput;
        }
        withJet = user.jet.mode != "none";
        const std::vector<double> depths = repeatDepths(user.pick.depth, opt.repeats);
        for (const std::string& level : levels) {
            levelScene.emplace(level, resolveScene(base, opt.sets, level));
            for (int k = 0; k < opt.repeats; ++k)
                for (int twin = 0; twin < (withJet ? 2 : 1); ++twin) {
                    LadderRun r;
                    r.name = fmt::format("{}-r{}{}", level, k + 1, twin ? "-alone" : "");
                    r.fidelity = level;
                    r.sets = opt.sets;
                    if (opt.repeats > 1)
                        r.sets.push_back(fmt::format("pick.depth_mm={}", depths[size_t(k)] * 1e3));
                    if (twin) r.sets.push_back("jet.mode=none");
                    SceneDesc scene = resolveScene(base, r.sets, level);
                    validateScene(scene, origin);
                    r.sceneText = sceneToToml(resolveScene(base, r.sets, ""), false);
                    r.resolvedText = resolvedSceneText(scene);
                    runs.push_back(std::move(r));
                }
        }
    } catch (const InputError& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kBadInput;
    }

    const auto [exe, threads] = studyProcesses(opt.threads, opt.jobs);
    const std::string out = opt.out;
    const std::string root = fs::absolute(out).string();

    // 2. The scenes, then the runs not already completed (--resume).
    std::vector<ChildRun> children;
    try {
        makeDirectory(out + "/scenes");
        makeDirectory(out + "/runs");
        for (const LadderRun& r : runs) {
            writeTextAtomic(out + "/scenes/" + r.name + ".toml",
                            "# " + r.name +
                                " of a converge ladder: scene and overrides, resolved (the "
                                "preset goes on the command line).\n" +
                                r.sceneText);
        }
        std::vector<const StudyRun*> all;
        for (const LadderRun& r : runs) all.push_back(&r);
        children = pendingRuns(all, exe, root, threads, opt.resume, opt.quiet);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    std::string ladder;
    for (const std::string& l : levels) ladder += (ladder.empty() ? "" : ", ") + l;
    if (!opt.quiet)
        std::cout << fmt::format("converge: {} levels ({}, the last the reference), {} repeat{}, {} runs, "
                                 "{} to run, {} at a time on {} thread{} each\n",
                                 levels.size(), ladder, opt.repeats, opt.repeats == 1 ? "" : "s", runs.size(),
                                 children.size(), opt.jobs, threads, threads == 1 ? "" : "s")
                  << std::flush;
    const std::map<std::string, std::string> failures = runChildren(children, opt.jobs, opt.quiet);

    // 3. Each level's quantities over its repeats, from the summaries alone.
    std::map<std::string, json> summaries;
    for (const LadderRun& r : runs)
        summaries[r.name] = readSummary(out + "/runs/" + r.name + "/summary.json");
    std::vector<const Quantity*> quantities;
    for (const Quantity& q : kQuantities)
        if (!q.needsJet || withJet) quantities.push_back(&q);
    struct LevelResult {
        std::string name;
        Stats wall, wallAlone;
        std::vector<Stats> q;
        int completed = 0;
    };
    std::vector<LevelResult> results;
    for (const std::string& level : levels) {
        LevelResult L;
        L.name = level;
        std::vector<double> wall, wallAlone;
        std::vector<std::vector<double>> values(quantities.size());
        for (int k = 0; k < opt.repeats; ++k) {
            const std::string name = fmt::format("{}-r{}", level, k + 1);
            const json& s = summaries[name];
            const json& alone = withJet ? summaries[name + "-alone"] : s;
            if (!summaryCompleted(s) || !summaryCompleted(alone)) continue;
            ++L.completed;
            wall.push_back(jsonBlock(s, "timing").value("wall_s", std::nan("")));
            if (withJet) wallAlone.push_back(jsonBlock(alone, "timing").value("wall_s", std::nan("")));
            for (size_t i = 0; i < quantities.size(); ++i) {
                const Quantity& q = *quantities[i];
                double v = std::nan("");
                if (q.needsJet) {
                    v = decreaseRatePct(jsonBlock(alone, "force").value("cutting_mean_N", std::nan("")),
                                        jsonBlock(s, "force").value("cutting_mean_N", std::nan("")));
                } else {
                    v = summaryValue(s, q);
                }
                if (std::isfinite(v)) values[i].push_back(v);
            }
        }
        L.wall = stats(wall);
        L.wallAlone = stats(wallAlone);
        for (const auto& v : values) L.q.push_back(stats(v));
        results.push_back(std::move(L));
    }

    // 4. converge.csv and converge.json.
    const LevelResult& ref = results.back();
    std::ostringstream csv;
    csv << "level,wall_s";
    for (const Quantity* q : quantities) csv << "," << q->name;
    for (const Quantity* q : quantities) csv << "," << q->name << "_err_rel";
    csv << ",repeats,completed,wall_alone_s,voxel_mm,particle_spacing_mm,speed_up,mass_scaling,coupling_rate,"
           "band_depths";
    for (const Quantity* q : quantities) csv << "," << q->name << "_se";
    for (const Quantity* q : quantities) csv << "," << q->name << "_err_se";
    csv << "\n";
    json levelsJson = json::array();
    for (const LevelResult& L : results) {
        const SceneDesc& scene = levelScene.at(L.name);
        std::vector<double> err, errSe;
        for (size_t i = 0; i < quantities.size(); ++i) {
            const double r = ref.q[i].mean;
            const bool ok = std::isfinite(r) && r != 0.0 && std::isfinite(L.q[i].mean);
            err.push_back(ok ? std::abs(L.q[i].mean - r) / std::abs(r) : std::nan(""));
            errSe.push_back(ok && &L != &ref ? std::hypot(L.q[i].se, ref.q[i].se) / std::abs(r)
                                             : (ok ? ref.q[i].se / std::abs(r) : std::nan("")));
        }
        csv << L.name << "," << num(L.wall.mean);
        for (size_t i = 0; i < quantities.size(); ++i) csv << "," << num(L.q[i].mean);
        for (size_t i = 0; i < quantities.size(); ++i) csv << "," << num(err[i]);
        csv << "," << opt.repeats << "," << L.completed << "," << num(L.wallAlone.mean) << ","
            << num(scene.rock.voxelSize * 1e3) << "," << num(scene.water.particleSpacing * 1e3) << ","
            << num(scene.pick.speedUp) << "," << num(scene.rock.massScaling) << ","
            << num(scene.jet.couplingRate) << "," << num(scene.rock.bandDepths);
        for (size_t i = 0; i < quantities.size(); ++i) csv << "," << num(L.q[i].se);
        for (size_t i = 0; i < quantities.size(); ++i) csv << "," << num(errSe[i]);
        csv << "\n";
        json q = json::object();
        for (size_t i = 0; i < quantities.size(); ++i) {
            json values = json::array();
            for (double v : L.q[i].values) values.push_back(v);
            q[quantities[i]->name] = {{"mean", L.q[i].mean},
                                      {"se", L.q[i].se},
                                      {"err_rel", err[i]},
                                      {"err_se", errSe[i]},
                                      {"values", values}};
        }
        levelsJson.push_back({{"level", L.name},
                              {"completed", L.completed},
                              {"wall_s", L.wall.mean},
                              {"wall_alone_s", L.wallAlone.mean},
                              {"knobs",
                               {{"voxel_mm", scene.rock.voxelSize * 1e3},
                                {"particle_spacing_mm", scene.water.particleSpacing * 1e3},
                                {"speed_up", scene.pick.speedUp},
                                {"mass_scaling", scene.rock.massScaling},
                                {"coupling_rate", scene.jet.couplingRate},
                                {"band_depths", scene.rock.bandDepths}}},
                              {"quantities", q}});
    }
    json depths = json::array();
    for (double d : repeatDepths(levelScene.at(levels.front()).pick.depth, opt.repeats))
        depths.push_back(d * 1e3);
    const json doc = {{"scene", opt.scene.empty() ? "(built-in default)" : opt.scene},
                      {"sets", opt.sets},
                      {"reference", ref.name},
                      {"repeats", opt.repeats},
                      {"repeat_depths_mm", opt.repeats > 1 ? depths : json::array()},
                      {"threads_per_run", threads},
                      {"jobs", opt.jobs},
                      {"levels", levelsJson}};
    try {
        writeTextAtomic(out + "/converge.csv", csv.str());
        writeTextAtomic(out + "/converge.json", doc.dump(2) + "\n");
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    if (reportFailures("converge", failures)) return kNumerical;
    if (!opt.quiet) {
        std::cout << fmt::format("{:<10} {:>8}", "level", "wall_s");
        for (const Quantity* q : quantities)
            std::cout << fmt::format(" {:>22}", std::string(q->name) + " (err)");
        std::cout << "\n";
        for (const LevelResult& L : results) {
            std::cout << fmt::format("{:<10} {:>8.1f}", L.name, L.wall.mean);
            for (size_t i = 0; i < quantities.size(); ++i) {
                const double r = ref.q[i].mean;
                std::cout << fmt::format(" {:>12.4g} ({:>5.1f} %)", L.q[i].mean,
                                         100.0 * std::abs(L.q[i].mean - r) / std::abs(r));
            }
            std::cout << "\n";
        }
        std::cout << "results: " << out << "/converge.csv\n";
    }
    if (opt.plots && !drawPictures("plot_converge.py", {out})) return kIo;
    return kOk;
}

} // namespace jetpick::driver
