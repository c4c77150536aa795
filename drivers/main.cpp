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

#include "Converge.h"
#include "Groove.h"
#include "Output.h"
#include "Plots.h"
#include "Progress.h"
#include "RunCommon.h"
#include "SceneFile.h"
#include "SpectrumOut.h"
#include "Sweep.h"
#include "convert/FromScene.h"
#include "coupling/JetLayout.h"
#include "jetpick_version.h"
#include "pick/PickGeometry.h"
#include "rock/RockModel.h"
#include "scene/Fidelity.h"
#include "sim/Bench.h"
#include "sim/Cut.h"
#include "sim/Specimen.h"
#include "sim/Verification.h"

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <omp.h>
#include <sstream>
#include <toml++/toml.h>

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using namespace jetpick;
using namespace jetpick::driver;

namespace {

std::string defaultRunDir() {
    const std::time_t tt = std::time(nullptr);
    std::tm tm{};
    localtime_r(&tt, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y%m%d-%H%M%S", &tm);
    std::string dir = std::string("runs/") + buf;
    for (int i = 2; fs::exists(dir); ++i) dir = std::string("runs/") + buf + "-" + std::to_string(i);
    return dir;
}

json versionJson() {
    return {{"git", JETPICK_GIT_HASH}, {"dirty", JETPICK_GIT_DIRTY}, {"build_type", JETPICK_BUILD_TYPE}};
}

json libraryVersions() {
    return {{"compiler", JETPICK_COMPILER},
            {"openvdb", vdbLibraryVersion()},
            {"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
            {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
            {"cli11", CLI11_VERSION},
            {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR,
                                          NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
            {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
            {"openmp", _OPENMP}};
}

/// Reads the scene and applies the overrides; prints the message and returns false on bad input.
/// A fidelity preset goes over the file and under the overrides: the overrides are applied, the
/// preset set from the resulting depth, and the overrides applied again, so an explicit `--set`
/// of a resolution knob wins.
bool loadScene(const std::string& path, const std::vector<std::string>& overrides, SceneDesc& scene,
               const std::string& fidelity = "") {
    try {
        scene = path.empty() ? SceneDesc{} : readSceneFile(path);
        for (size_t i = 0; i < overrides.size(); ++i) applyOverride(scene, overrides[i], int(i) + 1);
        if (!fidelity.empty()) {
            try {
                applyFidelity(scene, fidelity);
            } catch (const std::invalid_argument& e) {
                std::cerr << "jetpick: --fidelity: " << e.what() << "\n";
                return false;
            }
            for (size_t i = 0; i < overrides.size(); ++i) applyOverride(scene, overrides[i], int(i) + 1);
        }
        validateScene(scene, path.empty() ? "--set" : path);
        return true;
    } catch (const InputError& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return false;
    }
}

bool setThreads(int threads) {
    if (threads < 0 || threads > 1024) {
        std::cerr << "jetpick: --threads: " << threads << " is not a thread count (1..1024, 0 = all)\n";
        return false;
    }
    if (threads > 0) omp_set_num_threads(threads);
    return true;
}

// ---------------------------------------------------------------------------------------------
// jetpick run

struct RunOptions {
    std::string scene;
    std::vector<std::string> overrides;
    std::string out;
    int threads = 0;
    bool quiet = false;
    std::string fidelity;
    std::string commandLine;
    bool plots = false;
};

int runCommand(const RunOptions& opt) {
    // 1. Scene: parse and check everything before anything is written.
    SceneDesc scene;
    if (!loadScene(opt.scene, opt.overrides, scene, opt.fidelity)) return kBadInput;
    if (!setThreads(opt.threads)) return kBadInput;
    const int threads = omp_get_max_threads();
    const std::string out = opt.out.empty() ? defaultRunDir() : opt.out;
    const auto startTime = std::chrono::system_clock::now();
    const auto wallStart = std::chrono::steady_clock::now();

    try {
        // 2. Run folder: the resolved scene and the manifest of how the run was made.
        makeDirectory(out);
        // An earlier run's summary goes first: a folder whose run is stopped before its own summary
        // must not read as completed on this scene (sweep --resume keeps such folders).
        fs::remove(out + "/summary.json");
        writeTextAtomic(out + "/scene.resolved.toml", resolvedSceneText(scene));
        json manifest = {{"program", "jetpick"},
                         {"command_line", opt.commandLine},
                         {"scene_file", opt.scene.empty() ? "(built-in default)" : opt.scene},
                         {"overrides", opt.overrides},
                         {"fidelity", opt.fidelity.empty() ? "custom" : opt.fidelity},
                         {"version", versionJson()},
                         {"threads", threads},
                         {"libraries", libraryVersions()},
                         {"start_time", isoTime(startTime)}};
        writeTextAtomic(out + "/manifest.json", manifest.dump(2) + "\n");

        // 3. Build the modules the scene names.
        if (scene.type == "cut") {
            RunContext ctx{out,
                           opt.quiet,
                           threads,
                           manifest,
                           versionJson(),
                           wallStart,
                           opt.fidelity.empty() ? "custom" : opt.fidelity};
            const int rc = runCut(scene, ctx);
            if (rc == kOk && opt.plots && !drawPictures("plot_run.py", {out})) return kIo;
            if (rc == kOk && opt.plots && fs::exists(out + "/force.png"))
                std::cout << "pictures: " << out << "/force.png, " << out << "/spectrum.png\n";
            return rc;
        }
        // A specimen: the rock only.
        SpecimenTest test(scene.specimen, scene.rock);
        RockModel& rock = test.rock();
        if (!opt.quiet)
            std::cerr << fmt::format(
                "jetpick: specimen {} test, {} cells, {} nodes, voxel {} mm, dt {:.3g} s, "
                "{} threads -> {}\n",
                scene.specimen.test, rock.numCells, rock.numNodes, scene.rock.voxelSize * 1e3, rock.dt,
                threads, out);

        // 4. The loop: step, record the history, write snapshots.
        const size_t planned = std::max<size_t>(test.plannedSteps(), 1);
        const size_t historyEvery = std::max<size_t>(1, planned / size_t(scene.output.historyPoints));
        const int snapshots = scene.output.vtkSnapshots;
        const size_t snapshotEvery = snapshots > 0 ? std::max<size_t>(1, planned / size_t(snapshots)) : 0;
        std::vector<std::pair<double, std::string>> pvd;
        std::ostringstream history;
        history << "step,time_s,strain,stress_MPa,external_work_J,kinetic_J,dissipated_J,eroded_cells\n";
        double maxTensile = 0, maxCompressive = 0;
        double rockSeconds = 0, outputSeconds = 0;
        Progress progress("run", opt.quiet);
        if (snapshots > 0) makeDirectory(out + "/vtk");

        auto snapshot = [&](const std::string& name) {
            const auto t0 = std::chrono::steady_clock::now();
            writeRockVtu(out + "/vtk/" + name, rock);
            pvd.emplace_back(rock.time, "vtk/" + name);
            writePvd(out + "/rock.pvd", pvd);
            outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        };
        auto record = [&] {
            double hi, lo;
            principalStressRange(rock, hi, lo);
            maxTensile = std::max(maxTensile, hi);
            maxCompressive = std::min(maxCompressive, lo);
            history << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", rock.step, rock.time,
                                   test.strain(), test.stress() * 1e-6, rock.energy.externalWork,
                                   rock.energy.kinetic, rock.energy.dissipated(), rock.erodedCells);
        };

        if (snapshots > 0) snapshot("rock_000000.vtu");
        try {
            while (!test.done()) {
                const auto t0 = std::chrono::steady_clock::now();
                test.step();
                rockSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                if (rock.step % historyEvery == 0) {
                    updateEnergy(rock);
                    record();
                }
                if (snapshotEvery && rock.step % snapshotEvery == 0)
                    snapshot(fmt::format("rock_{:06d}.vtu", rock.step));
                progress.update(test.progress(), fmt::format("strain {:.2e} stress {:.2f} MPa", test.strain(),
                                                             test.stress() * 1e-6));
            }
        } catch (const NumericalError& e) {
            progress.finish("failed");
            std::cerr << fmt::format("jetpick: numerical failure at step {}, time {:.6g} s: {}\n", e.step,
                                     e.time, e.what());
            // The last state, for a look at what went wrong.
            writeRockVtu(out + "/last_state.vtu", rock);
            json summary = {{"status", "failed"},
                            {"error", e.what()},
                            {"failed_step", e.step},
                            {"failed_time_s", e.time},
                            {"version", versionJson()}};
            writeTextAtomic(out + "/summary.json", summary.dump(2) + "\n");
            return kNumerical;
        }
        updateEnergy(rock);
        record();
        if (snapshots > 0 && (pvd.empty() || pvd.back().first != rock.time))
            snapshot(fmt::format("rock_{:06d}.vtu", rock.step));
        progress.finish(fmt::format("done, {} steps, peak {:.3f} MPa", rock.step, test.peakStress() * 1e-6));

        // 5. Outputs.
        const auto t0 = std::chrono::steady_clock::now();
        writeTextAtomic(out + "/specimen.csv", history.str());
        if (scene.output.vdb) writeRockVdb(out + "/rock.vdb", rock);
        outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
        const double expectedPeak = test.tension() ? scene.rock.tensileStrength : scene.rock.ucs;
        json summary = {
            {"status", "completed"},
            {"scene_type", scene.type},
            {"mode", scene.jet.mode},
            {"specimen",
             {{"test", scene.specimen.test},
              {"peak_stress_MPa", test.peakStress() * 1e-6},
              {"expected_peak_MPa", expectedPeak * 1e-6},
              {"strain_at_peak", test.strainAtPeak()},
              {"final_strain", test.strain()},
              {"dissipated_per_area_J_m2", test.dissipatedPerArea()},
              {"length_mm", test.length() * 1e3},
              {"cross_section_mm2", test.crossSection() * 1e6}}},
            {"stress",
             {{"max_compressive_MPa", maxCompressive * 1e-6}, {"max_tensile_MPa", maxTensile * 1e-6}}},
            {"energy", energyJson(rock.energy)},
            {"rock",
             {{"cells", rock.numCells},
              {"nodes", rock.numNodes},
              {"eroded_cells", rock.erodedCells},
              {"removed_nodes", rock.removedNodes},
              {"voxel_mm", scene.rock.voxelSize * 1e3},
              {"time_step_s", rock.dt},
              {"critical_time_step_s", rock.criticalDt},
              {"mass_scaling", scene.rock.massScaling},
              {"bytes_per_cell", double(rockMemoryBytes(rock)) / double(rock.numCells)}}},
            {"timing",
             {{"wall_s", wall},
              {"steps", rock.step},
              {"threads", threads},
              {"rock_element_steps_per_s",
               rockSeconds > 0 ? double(rock.numCells) * double(rock.step) / rockSeconds : 0.0},
              {"sph_particle_steps_per_s", nullptr},
              {"per_module_s",
               {{"rock", rockSeconds}, {"pick", 0.0}, {"jet", 0.0}, {"output", outputSeconds}}}}},
            {"modules", {{"rock", true}, {"pick", false}, {"jet", false}}},
            {"version", versionJson()}};
        manifest["end_time"] = isoTime(std::chrono::system_clock::now());
        writeTextAtomic(out + "/manifest.json", manifest.dump(2) + "\n");
        writeTextAtomic(out + "/summary.json", summary.dump(2) + "\n"); // last: marks the run complete
        if (!opt.quiet)
            std::cout << fmt::format(
                "{} test: peak {:.3f} MPa (expected {:.3f}), energy balance error {:.2e}, "
                "wall {:.1f} s\n",
                scene.specimen.test, test.peakStress() * 1e-6, expectedPeak * 1e-6,
                rock.energy.balanceErrorRel(), wall);
        return kOk;
    } catch (const IoError& e) {
        std::cerr << "jetpick: I/O error: " << e.what() << "\n";
        return kIo;
    } catch (const NumericalError& e) {
        std::cerr << fmt::format("jetpick: numerical failure at step {}, time {:.6g} s: {}\n", e.step, e.time,
                                 e.what());
        return kNumerical;
    }
}

// ---------------------------------------------------------------------------------------------
// jetpick verify

/// One line of `jetpick verify`'s table: measured against expected, or for a stiff or extreme case
/// its outcome, energy balance and smallest step.
std::string checkLine(const CheckResult& c) {
    const char* verdict = c.passed ? "PASS" : "FAIL";
    if (c.status.empty())
        return fmt::format("{:<22} {:>13.6g} {:<6} expected {:>11.6g} +- {:<9.3g} {}  ({:.1f} s) {}\n",
                           c.name, c.measured, c.unit, c.expected, c.tolerance, verdict, c.wallSeconds,
                           c.detail);
    const std::string dt = c.status == "completed" ? fmt::format("{:.3g} s", c.smallestDt) : std::string("-");
    return fmt::format("{:<26} {:<9} balance {:>9.3g} (<= {:g})  smallest dt {:<10} {}  ({:.1f} s) {}\n",
                       c.name, c.status, c.measured, c.tolerance, dt, verdict, c.wallSeconds, c.detail);
}

int verifyCommand(const std::vector<std::string>& names, bool list, bool asJson, bool stability,
                  const std::vector<std::string>& overrides, int threads) {
    const auto cases = verificationCases();
    if (list) {
        for (const auto& c : cases) std::cout << fmt::format("{:<10} {}\n", c.name, c.description);
        return kOk;
    }
    SceneDesc scene;
    if (!loadScene("", overrides, scene)) return kBadInput;
    if (!setThreads(threads)) return kBadInput;
    std::vector<std::string> todo = names;
    const std::vector<std::string> stable = stabilityCases();
    if (todo.empty() && stability) todo = stable;
    if (todo.empty())
        for (const auto& c : cases) todo.push_back(c.name);
    for (const auto& n : todo) {
        bool known = false;
        for (const auto& c : cases) known = known || c.name == n;
        if (!known) {
            std::cerr << "jetpick: verify: unknown case '" << n << "'; 'jetpick verify --list' lists them\n";
            return kBadInput;
        }
        if (stability && std::find(stable.begin(), stable.end(), n) == stable.end()) {
            std::cerr
                << "jetpick: verify: --stability: '" << n
                << "' is not a stiff or extreme case (stability-*); 'jetpick verify --list' lists them\n";
            return kBadInput;
        }
    }
    std::vector<CheckResult> results;
    try {
        for (const auto& n : todo) {
            auto r = runVerification(n, scene);
            results.insert(results.end(), r.begin(), r.end());
            if (!asJson)
                for (const auto& c : r) std::cout << checkLine(c) << std::flush;
        }
    } catch (const NumericalError& e) {
        std::cerr << fmt::format("jetpick: verify: numerical failure at step {}, time {:.6g} s: {}\n", e.step,
                                 e.time, e.what());
        return kNumerical;
    }
    bool allPassed = true;
    json arr = json::array();
    for (const auto& c : results) {
        allPassed = allPassed && c.passed;
        arr.push_back({{"name", c.name},
                       {"measured", c.measured},
                       {"expected", c.expected},
                       {"tolerance", c.tolerance},
                       {"unit", c.unit},
                       {"passed", c.passed},
                       {"detail", c.detail},
                       {"wall_s", c.wallSeconds}});
        if (!c.status.empty()) {
            arr.back()["status"] = c.status;
            arr.back()["smallest_dt_s"] = c.smallestDt;
        }
    }
    if (asJson)
        std::cout << arr.dump(2) << "\n";
    else {
        size_t passed = 0;
        for (const auto& c : results) passed += c.passed ? 1 : 0;
        std::cout << fmt::format("{} passed, {} failed\n", passed, results.size() - passed);
    }
    return allPassed ? kOk : kVerifyFailed;
}

// ---------------------------------------------------------------------------------------------
// jetpick scene --layouts

/// The pick's section by the plane y = 0 and its footprint at the rock surface, and the jet of
/// every mode, relative to the tip, in mm.
json layoutsJson(const SceneDesc& scene) {
    const PickGeometry pick(pickShapeFromScene(scene.pick));
    const Vec3 a = pick.axis(), c = pick.centreFromTip();
    const Vec3 b{a[2], 0.0, -a[0]}; // across the axis in the x-z plane
    const auto& v = pick.profile();
    const double R = scene.pick.noseRadius, d = scene.pick.depth;
    // Meridian profile (t, rho) sampled: the nose arc, then the vertices.
    std::vector<std::array<double, 2>> profile;
    for (int k = 0; k <= 20; ++k) {
        const double t = -R + (v[0].t + R) * k / 20.0;
        profile.push_back({t, std::sqrt(std::max(R * R - t * t, 0.0))});
    }
    for (size_t k = 1; k < v.size(); ++k) profile.push_back({v[k].t, v[k].rho});
    json side = json::array();
    for (int sgn : {1, -1}) {
        std::vector<std::array<double, 2>> half;
        for (const auto& q : profile)
            half.push_back({(c[0] + q[0] * a[0] + sgn * q[1] * b[0]) * 1e3,
                            (c[2] + q[0] * a[2] + sgn * q[1] * b[2]) * 1e3});
        if (sgn < 0) std::reverse(half.begin(), half.end());
        for (const auto& p : half) side.push_back({p[0], p[1]});
    }
    // Footprint at z = d: rays from the axis point at that height, bisected on the distance.
    json top = json::array();
    const Vec3 centre{a[0] * (d - R) / a[2], 0.0, d};
    Vec3 n;
    for (int k = 0; k <= 72; ++k) {
        const double phi = 2.0 * M_PI * k / 72.0, ex = std::cos(phi), ey = std::sin(phi);
        double lo = 0.0, hi = 0.2;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            const Vec3 p{centre[0] + mid * ex, mid * ey, d};
            (pick.signedDistance(p, {0, 0, 0}, n) < 0.0 ? lo : hi) = mid;
        }
        top.push_back({(centre[0] + lo * ex) * 1e3, lo * ey * 1e3});
    }
    const auto mm = [](const Vec3& p) { return json::array({p[0] * 1e3, p[1] * 1e3, p[2] * 1e3}); };
    json modes = json::object();
    for (const char* mode : {"JCP", "JFP", "JRP", "JSP"}) {
        SceneDesc s = scene;
        s.jet.mode = mode;
        const JetLayout L = jetLayout(s);
        modes[mode] = {
            {"exit_mm", mm(L.exit)},       {"direction", {L.direction[0], L.direction[1], L.direction[2]}},
            {"aim_mm", mm(L.aim)},         {"reference_mm", mm(L.reference)},
            {"radius_mm", L.radius * 1e3}, {"clearance_mm", L.clearance * 1e3}};
    }
    return {{"depth_mm", d * 1e3},
            {"distance_mm", scene.jet.distance * 1e3},
            {"standoff_mm", scene.jet.standoff * 1e3},
            {"pick", {{"side_xz_mm", side}, {"top_xy_mm", top}}},
            {"modes", modes}};
}

// ---------------------------------------------------------------------------------------------
// jetpick bench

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

// ---------------------------------------------------------------------------------------------
// jetpick spectrum

struct SpectrumOptions {
    std::string file, out;
    double from = NAN, to = NAN, segment = 0, overlap = 0.5, speed = 2.0, depth = 0;
};

/// The travel and the three forces of a force.csv (or any CSV with travel_mm, Fc_N, Fn_N, Fs_N).
/// Throws InputError naming the file, the line and the column.
void readForceCsv(const std::string& path, std::vector<double>& travel,
                  std::array<std::vector<double>, 3>& force) {
    std::ifstream in(path);
    if (!in) throw InputError(path, 0, "", "cannot open the force history");
    std::string line;
    if (!std::getline(in, line)) throw InputError(path, 1, "", "empty file");
    rejectNonAscii(line, path);
    std::vector<std::string> header;
    {
        std::stringstream ss(line);
        std::string name;
        while (std::getline(ss, name, ',')) header.push_back(name);
    }
    const char* wanted[4] = {"travel_mm", "Fc_N", "Fn_N", "Fs_N"};
    size_t column[4];
    for (int c = 0; c < 4; ++c) {
        const auto it = std::find(header.begin(), header.end(), wanted[c]);
        if (it == header.end()) throw InputError(path, 1, wanted[c], "missing column");
        column[c] = size_t(it - header.begin());
    }
    int lineNo = 1;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty()) continue;
        rejectNonAscii(line, path);
        std::vector<std::string> fields;
        std::stringstream ss(line);
        std::string f;
        while (std::getline(ss, f, ',')) fields.push_back(f);
        double v[4];
        for (int c = 0; c < 4; ++c) {
            if (column[c] >= fields.size()) throw InputError(path, lineNo, wanted[c], "missing value");
            char* end = nullptr;
            v[c] = std::strtod(fields[column[c]].c_str(), &end);
            if (end == fields[column[c]].c_str() || *end != '\0' || !std::isfinite(v[c]))
                throw InputError(path, lineNo, wanted[c], "'" + fields[column[c]] + "' is not a number");
        }
        if (!travel.empty() && v[0] * 1e-3 <= travel.back())
            throw InputError(path, lineNo, "travel_mm", "travel must increase from row to row");
        travel.push_back(v[0] * 1e-3);
        for (int c = 0; c < 3; ++c) force[size_t(c)].push_back(v[c + 1]);
    }
}

int spectrumCommand(const SpectrumOptions& opt) {
    std::vector<double> travel;
    std::array<std::vector<double>, 3> force;
    try {
        readForceCsv(opt.file, travel, force);
    } catch (const InputError& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kBadInput;
    }
    if (travel.size() < 16) {
        std::cerr << "jetpick: " << opt.file << ": " << travel.size() << " samples, at least 16 needed\n";
        return kBadInput;
    }
    const double from = std::isnan(opt.from) ? travel.front() : opt.from * 1e-3;
    const double to = std::isnan(opt.to) ? travel.back() : opt.to * 1e-3;
    if (!(opt.overlap >= 0 && opt.overlap < 1) || !(opt.speed > 0) || opt.segment < 0 || opt.depth < 0) {
        std::cerr << "jetpick: spectrum: need 0 <= --overlap < 1, --speed-m-per-min > 0, --segment-mm and "
                     "--depth-mm >= 0\n";
        return kBadInput;
    }
    const double speed = opt.speed / 60.0; // m/s
    ForceSpectrum sp;
    try {
        WelchSettings ws;
        ws.overlap = opt.overlap;
        if (opt.segment > 0) {
            // The uniform spacing the samples get, then the segment in samples.
            const auto n = size_t(
                std::count_if(travel.begin(), travel.end(), [&](double x) { return x >= from && x <= to; }));
            ws.samples = std::min<size_t>(n, size_t(1) << 15);
            const double spacing = (to - from) / double(std::max<size_t>(ws.samples, 2) - 1);
            ws.segment = size_t(std::lround(opt.segment * 1e-3 / spacing));
        }
        sp = welchSpectrum(travel, {&force[0], &force[1], &force[2]}, from, to, ws);
    } catch (const std::invalid_argument& e) {
        std::cerr << "jetpick: " << opt.file << ": " << e.what() << "\n";
        return kBadInput;
    }
    const std::string out = opt.out.empty() ? fs::path(opt.file).parent_path().string() : opt.out;
    try {
        if (!out.empty()) makeDirectory(out);
        const std::string dir = out.empty() ? "" : out + "/";
        writeTextAtomic(dir + "spectrum.csv", spectrumCsv(sp, speed));
        writeTextAtomic(dir + "spectrum.json",
                        spectrumJson(sp, speed, opt.depth * 1e-3, from, to).dump(2) + "\n");
        std::cout << fmt::format(
            "{}: dominant {:.4g} per mm ({:.3g} Hz at {} m/min), {} segments of {:.4g} mm -> "
            "{}spectrum.csv\n",
            opt.file, sp.dominant[0] * 1e-3, sp.dominant[0] * speed, opt.speed, sp.segments,
            double(sp.segment) * sp.spacing * 1e3, dir);
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    return kOk;
}

} // namespace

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
    runCmd->add_flag("--plots", run.plots, "draw force.png and spectrum.png of a cut (needs matplotlib)");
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

    bool printDefaults = false;
    std::string checkFile;
    auto* sceneCmd = app.add_subcommand("scene", "scene keys and checks");
    sceneCmd->add_flag("--print-defaults", printDefaults,
                       "print every key with its default, unit, range and doc");
    sceneCmd->add_option("--check", checkFile, "check a scene file and print it resolved");
    bool printLayouts = false;
    sceneCmd->add_flag("--layouts", printLayouts,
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
        if (sceneCmd->parsed()) {
            if (printLayouts) {
                SceneDesc scene;
                if (!checkFile.empty() && !loadScene(checkFile, {}, scene)) return kBadInput;
                std::cout << layoutsJson(scene).dump(1) << "\n";
                return kOk;
            }
            if (!checkFile.empty()) {
                SceneDesc scene;
                if (!loadScene(checkFile, {}, scene)) return kBadInput;
                std::cout << sceneToToml(scene, false);
                return kOk;
            }
            if (printDefaults) {
                std::cout << "# jetpick default scene: every key, its unit, allowed range and meaning.\n"
                             "# Values are in the units named by the key (MPa, mm, deg) or SI otherwise.\n\n"
                          << sceneToToml(SceneDesc{}, true);
                return kOk;
            }
            std::cerr << "jetpick: scene: say --print-defaults or --check FILE\n";
            return kBadInput;
        }
    } catch (const std::exception& e) {
        std::cerr << "jetpick: internal error: " << e.what() << "\n";
        return kNumerical;
    }
    return kOk;
}
