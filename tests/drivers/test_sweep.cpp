// Sweep files and `jetpick sweep`: the runs a file means, the baselines, --jobs, --resume, --expand
// through GNU parallel, and bad input.
#include "SceneFile.h"
#include "StudyCommon.h"
#include "SweepFile.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>

using namespace jetpick;
namespace fs = std::filesystem;
using jetpick::test::readCsv;
using jetpick::test::shell;

namespace {

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

/// The built-in default scene with a sweep point's overrides applied, as `--set` applies them.
SceneDesc sceneOf(const SweepPoint& p) {
    SceneDesc scene;
    for (size_t i = 0; i < p.overrides.size(); ++i) applyOverride(scene, p.overrides[i], int(i) + 1);
    return scene;
}

double summaryFc(const fs::path& run) {
    std::ifstream in(run / "summary.json");
    const auto s = nlohmann::json::parse(in);
    return s["force"]["cutting_mean_N"].get<double>();
}

const std::string kTiny = "[set]\n\"pick.travel_mm\" = 5\n\"pick.depth_mm\" = 8\n";

} // namespace

TEST_CASE("the decrease rate: 100 (alone - with) / alone, and none without a pick-alone force", "[sweep]") {
    using jetpick::driver::decreaseRatePct;
    CHECK(decreaseRatePct(400.0, 300.0) == 25.0);
    CHECK(decreaseRatePct(400.0, 500.0) == -25.0); // the jet raised the force
    CHECK(std::isnan(decreaseRatePct(0.0, 300.0)));
    CHECK(std::isnan(decreaseRatePct(std::nan(""), 300.0)));
    CHECK(std::isnan(decreaseRatePct(400.0, std::nan(""))));
}

TEST_CASE("a sweep is the product of its keys, the first varying slowest", "[sweep]") {
    const SweepPlan plan = parseSweepText("[set]\n\"pick.travel_mm\" = 40\n"
                                          "[vary]\n\"jet.mode\" = [\"none\", \"JCP\"]\n"
                                          "\"jet.pressure_MPa\" = { from = 25, to = 60, step = 17.5 }\n",
                                          "s.toml", "");
    REQUIRE(plan.groups.size() == 1);
    REQUIRE(plan.groups[0].size() == 2);
    CHECK(plan.keys == std::vector<std::string>{"jet.mode", "jet.pressure_MPa"});
    CHECK(plan.groups[0][1].values == std::vector<std::string>{"25", "42.5", "60"});
    const auto points = sweepPoints(plan);
    REQUIRE(points.size() == 6);
    CHECK(points[0].overrides ==
          std::vector<std::string>{"pick.travel_mm=40", "jet.mode=none", "jet.pressure_MPa=25"});
    CHECK(points[1].values == std::vector<std::string>{"none", "42.5"});
    CHECK(points[3].values == std::vector<std::string>{"JCP", "25"});
    CHECK(points[5].values == std::vector<std::string>{"JCP", "60"});
    // The overrides are what `--set` takes.
    const SceneDesc s = sceneOf(points[4]);
    CHECK(s.jet.mode == "JCP");
    CHECK(s.jet.pressure == Approx(42.5e6));
    CHECK(s.pick.travel == Approx(40e-3));

    // Groups: the runs of each in turn, the keys a group lacks left blank.
    const SweepPlan groups =
        parseSweepText("[[vary]]\n\"jet.mode\" = [\"JCP\", \"JRP\"]\n"
                       "[[vary]]\n\"jet.mode\" = [\"JSP\"]\n\"jet.distance_mm\" = [2, 5, 10]\n",
                       "g.toml", "");
    CHECK(groups.keys == std::vector<std::string>{"jet.mode", "jet.distance_mm"});
    const auto union_ = sweepPoints(groups);
    REQUIRE(union_.size() == 5);
    CHECK(union_[1].values == std::vector<std::string>{"JRP", ""});
    CHECK(union_[1].overrides == std::vector<std::string>{"jet.mode=JRP"});
    CHECK(union_[4].values == std::vector<std::string>{"JSP", "10"});

    // A list takes entry k of every key.
    const SweepPlan list = parseSweepText("combine = \"list\"\n[vary]\n\"pick.depth_mm\" = [5, 10]\n"
                                          "\"jet.mode\" = [\"JFP\", \"JSP\"]\n",
                                          "l.toml", "");
    const auto pairs = sweepPoints(list);
    REQUIRE(pairs.size() == 2);
    CHECK(pairs[1].values == std::vector<std::string>{"10", "JSP"});
}

TEST_CASE("validation/paper_table2.toml is the study's parameter set", "[sweep]") {
    const SweepPlan plan = readSweepFile(std::string(JETPICK_SOURCE_DIR) + "/validation/paper_table2.toml");
    const auto points = sweepPoints(plan);
    CHECK(points.size() == 2 * 4 * 4 + 2 * 4 * 4 * 4);
    std::map<std::string, int> modes;
    for (const auto& p : points) ++modes[p.values[0]];
    CHECK(modes == std::map<std::string, int>{{"JCP", 16}, {"JRP", 16}, {"JFP", 64}, {"JSP", 64}});
    std::map<double, int> depths; // every cut four depths long, each depth a quarter of the runs
    for (const auto& p : points) {
        const SceneDesc scene = sceneOf(p);
        CHECK(scene.pick.travel == Approx(4.0 * scene.pick.depth));
        ++depths[std::round(scene.pick.depth * 1e3)];
    }
    CHECK(depths == std::map<double, int>{{5, 40}, {10, 40}, {15, 40}, {20, 40}});
}

TEST_CASE("validation/distance_study.toml is the study's distance cases", "[sweep]") {
    const SweepPlan plan = readSweepFile(std::string(JETPICK_SOURCE_DIR) + "/validation/distance_study.toml");
    const auto points = sweepPoints(plan);
    REQUIRE(points.size() == 8);
    CHECK(points[0].values == std::vector<std::string>{"JFP", "2"});
    CHECK(points[7].values == std::vector<std::string>{"JSP", "15"});
    for (const auto& p : points) {
        const SceneDesc scene = sceneOf(p);
        CHECK(scene.jet.pressure == Approx(60e6));
        CHECK(scene.pick.depth == Approx(5e-3));
    }
}

TEST_CASE("repeats: every depth of a group N times, 0.5 % apart, in place", "[sweep]") {
    const std::vector<double> f = repeatFactors(3);
    REQUIRE(f.size() == 3);
    CHECK(f[0] == 0.995);
    CHECK(f[1] == 1.0);
    CHECK(f[2] == 1.005);
    CHECK(repeatFactors(1) == std::vector<double>{1.0});
    const SweepPlan plan = parseSweepText("repeats = 3\n[vary]\n\"jet.mode\" = [\"JCP\", \"JRP\"]\n"
                                          "\"pick.depth_mm\" = [5, 10]\n\"pick.travel_mm\" = [20]\n",
                                          "r.toml", "");
    CHECK(plan.repeats == 3);
    const auto points = sweepPoints(plan);
    REQUIRE(points.size() == 12);
    // The repeats of a point follow each other, the depths in the scene file's nine decimals.
    CHECK(points[0].values == std::vector<std::string>{"JCP", "4.975", "20"});
    CHECK(points[1].values == std::vector<std::string>{"JCP", "5", "20"});
    CHECK(points[2].values == std::vector<std::string>{"JCP", "5.025", "20"});
    CHECK(points[5].values == std::vector<std::string>{"JCP", "10.05", "20"}); // not 10.049999999999999
    CHECK(points[6].values == std::vector<std::string>{"JRP", "4.975", "20"});
}

TEST_CASE("a bad sweep file names the file, the line and the key", "[sweep]") {
    auto fails = [](const std::string& text, int line, const std::string& key) {
        try {
            parseSweepText(text, "bad.toml", "");
        } catch (const InputError& e) {
            CHECK(e.file == "bad.toml");
            CHECK(e.line == line);
            CHECK(e.key == key);
            return;
        }
        FAIL("no error for:\n" << text);
    };
    fails("[vary]\n\"pick.depth_mm\" = [5]\n\"rock.colour\" = [1, 2]\n", 3, "rock.colour");
    fails("repeats = 0\n[vary]\n\"pick.depth_mm\" = [5]\n", 1, "repeats");
    fails("repeats = 2\n[vary]\n\"jet.mode\" = [\"JCP\"]\n", 3, "repeats"); // no depth to repeat
    fails("[vary]\n\"pick.depth_mm\" = [5, -1]\n", 2, "pick.depth_mm");     // out of range
    fails("[vary]\n\"jet.mode\" = [\"JXP\"]\n", 2, "jet.mode");             // not a mode
    fails("[vary]\n\"pick.depth_mm\" = { from = 5, to = 2, step = 1 }\n", 2, "pick.depth_mm");
    fails("[set]\n\"pick.travel_mm\" = \"long\"\n[vary]\n\"jet.mode\" = [\"JCP\"]\n", 2, "pick.travel_mm");
    fails("combine = \"list\"\n[vary]\n\"pick.depth_mm\" = [5, 10]\n\"jet.mode\" = [\"JFP\"]\n", 4,
          "jet.mode");
    fails("repeat = 3\n[vary]\n\"jet.mode\" = [\"JCP\"]\n", 1, "repeat");
    fails("[set]\n\"pick.travel_mm\" = 4\n", 0, "vary");
}

TEST_CASE("jetpick sweep: runs, pick-alone baselines, decrease rates, --resume", "[sweep][cli]") {
    const fs::path dir = jetpick::test::tempDir("run");
    writeFile(dir / "s.toml", kTiny + "[vary]\n\"jet.mode\" = [\"none\", \"JCP\"]\n");
    const std::string sweep = std::string(JETPICK_BINARY) + " sweep " + (dir / "s.toml").string() +
                              " --out " + (dir / "out").string() + " --fidelity fast --quiet";
    REQUIRE(shell(sweep + " --jobs 2") == 0);
    const auto rows = readCsv(dir / "out" / "results.csv");
    REQUIRE(rows.size() == 2); // the sweep's own pick-alone run is the JCP run's baseline
    CHECK(rows[0].at("jet.mode") == "none");
    CHECK(rows[1].at("status") == "completed");
    CHECK(rows[1].at("baseline") == "run-0001");
    CHECK(rows[1].at("fidelity") == "fast");
    const double alone = summaryFc(dir / "out" / "runs" / "run-0001"),
                 jet = summaryFc(dir / "out" / "runs" / "run-0002");
    REQUIRE(alone > 0.0);
    CHECK(std::stod(rows[1].at("decrease_rate_pct")) == Approx(100.0 * (alone - jet) / alone).epsilon(1e-12));
    CHECK(std::stod(rows[1].at("Fc_mean_N")) == Approx(jet).epsilon(1e-12));
    CHECK(!rows[1].at("dominant_freq_per_mm").empty()); // the run's spectrum reaches the table

    // --resume reruns nothing that completed: the summaries stay as they were.
    const auto written = fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json");
    fs::remove(dir / "out" / "runs" / "run-0001" / "summary.json"); // as if it had been stopped
    REQUIRE(shell(sweep + " --resume") == 0);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json") == written);
    CHECK(fs::exists(dir / "out" / "runs" / "run-0001" / "summary.json"));
    CHECK(readCsv(dir / "out" / "results.csv").size() == 2);

    // A completed run whose scene the sweep file has changed since is run again on --resume: here
    // run-0002's jet, JCP then JFP (the pick alone, run-0001, is the same scene and stays).
    writeFile(dir / "s.toml", kTiny + "[vary]\n\"jet.mode\" = [\"none\", \"JFP\"]\n");
    const auto aloneWritten = fs::last_write_time(dir / "out" / "runs" / "run-0001" / "summary.json");
    REQUIRE(shell(sweep + " --resume") == 0);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0001" / "summary.json") == aloneWritten);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json") != written);
    CHECK(readCsv(dir / "out" / "results.csv").at(1).at("mode") == "JFP");

    // Renumbered runs (the list reversed): each completed run moves, with its log, to the name its
    // scene has now, the two swapping names, and nothing runs again.
    const auto jfpWritten = fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json");
    const double aloneFc = summaryFc(dir / "out" / "runs" / "run-0001"),
                 jfpFc = summaryFc(dir / "out" / "runs" / "run-0002");
    writeFile(dir / "out" / "runs" / "run-0002.log", "the JFP run's log\n");
    writeFile(dir / "s.toml", kTiny + "[vary]\n\"jet.mode\" = [\"JFP\", \"none\"]\n");
    REQUIRE(shell(sweep + " --resume") == 0);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0001" / "summary.json") == jfpWritten);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json") == aloneWritten);
    CHECK(summaryFc(dir / "out" / "runs" / "run-0001") == jfpFc);
    CHECK(summaryFc(dir / "out" / "runs" / "run-0002") == aloneFc);
    {
        std::ifstream log(dir / "out" / "runs" / "run-0001.log");
        std::string line;
        std::getline(log, line);
        CHECK(line == "the JFP run's log");
    }
    CHECK(!fs::exists(dir / "out" / "runs" / ".renumbered-0"));
    const auto swapped = readCsv(dir / "out" / "results.csv");
    REQUIRE(swapped.size() == 2);
    CHECK(swapped[0].at("mode") == "JFP");
    CHECK(swapped[0].at("baseline") == "run-0002");
    CHECK(std::stod(swapped[0].at("decrease_rate_pct")) ==
          Approx(100.0 * (aloneFc - jfpFc) / aloneFc).epsilon(1e-12));

    // A move stopped half-way leaves a run staged: the next resume takes it from there.
    fs::create_directories(dir / "out" / "runs" / ".renumbered-0");
    fs::rename(dir / "out" / "runs" / "run-0002", dir / "out" / "runs" / ".renumbered-0" / "1");
    REQUIRE(shell(sweep + " --resume") == 0);
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0002" / "summary.json") == aloneWritten);
    CHECK(!fs::exists(dir / "out" / "runs" / ".renumbered-0"));

    // Jets without a pick-alone run of their scene get one added, shared by equal scenes.
    writeFile(dir / "jets.toml",
              kTiny + "[vary]\n\"jet.mode\" = [\"JCP\", \"JFP\"]\n\"jet.pressure_MPa\" = [25, 40]\n");
    REQUIRE(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "jets.toml").string() + " --out " +
                  (dir / "jets").string() + " --expand > /dev/null") == 0);
    const auto index = readCsv(dir / "jets" / "index.csv");
    REQUIRE(index.size() == 5);
    CHECK(index[4].at("run") == "alone-0001");
    CHECK(index[4].at("kind") == "baseline");
    for (size_t k = 0; k < 4; ++k) CHECK(index[k].at("baseline") == "alone-0001");
    CHECK(!fs::exists(dir / "jets" / "runs" / "run-0001" / "summary.json")); // --expand runs nothing
}

TEST_CASE("a run stopped early leaves no earlier run's summary behind", "[sweep][cli]") {
    const fs::path dir = jetpick::test::tempDir("stopped");
    fs::create_directories(dir / "run");
    writeFile(dir / "run" / "summary.json", "{\"status\": \"completed\"}\n"); // an earlier run's
    // A long cut, killed once it has written its scene: the old summary must be gone by then.
    const std::string run = std::string(JETPICK_BINARY) +
                            " run --fidelity coarse --set pick.travel_mm=200 --out " +
                            (dir / "run").string() + " --quiet --threads 1";
    REQUIRE(shell("( " + run + " > /dev/null 2>&1 & p=$!; for i in $(seq 600); do [ -s " +
                  (dir / "run" / "manifest.json").string() +
                  " ] && break; sleep 0.05; done; kill $p; wait $p; true )") == 0);
    CHECK(fs::exists(dir / "run" / "scene.resolved.toml"));
    CHECK(!fs::exists(dir / "run" / "summary.json"));
}

TEST_CASE("jetpick sweep --expand: GNU parallel runs the command lines, --resume collects", "[sweep][cli]") {
    if (shell("parallel --version > /dev/null 2>&1") != 0)
        FAIL("GNU parallel is missing (tools/setup.sh installs it)");
    const fs::path dir = jetpick::test::tempDir("parallel");
    writeFile(dir / "s.toml", kTiny + "[vary]\n\"jet.pressure_MPa\" = [25, 40]\n"); // JCP by default
    const std::string sweep = std::string(JETPICK_BINARY) + " sweep " + (dir / "s.toml").string() +
                              " --out " + (dir / "out").string() + " --fidelity fast --quiet";
    REQUIRE(shell(sweep + " --expand --jobs 2 > /dev/null") == 0);
    REQUIRE(shell("cd " + (dir / "out").string() + " && parallel --will-cite -j 2 < commands.txt") == 0);
    for (const char* run : {"run-0001", "run-0002", "alone-0001"})
        REQUIRE(fs::exists(dir / "out" / "runs" / run / "summary.json"));
    const auto before = fs::last_write_time(dir / "out" / "runs" / "run-0001" / "summary.json");
    REQUIRE(shell(sweep + " --resume --plots > /dev/null") == 0);
    CHECK(fs::exists(dir / "out" / "decrease_vs_pressure.png")); // two pressures of one mode
    CHECK(fs::exists(dir / "out" / "spectra.png"));
    CHECK(fs::last_write_time(dir / "out" / "runs" / "run-0001" / "summary.json") == before);
    const auto rows = readCsv(dir / "out" / "results.csv");
    REQUIRE(rows.size() == 3);
    for (const auto& r : rows) CHECK(r.at("status") == "completed");
    CHECK(rows[0].at("decrease_rate_pct") != "");
    CHECK(rows[2].at("kind") == "baseline");
}

TEST_CASE("jetpick sweep: bad input stops with exit code 2 and writes nothing", "[sweep][cli]") {
    const fs::path dir = jetpick::test::tempDir("bad");
    writeFile(dir / "bad.toml", "[vary]\n\"pick.depth_mm\" = [5, 200]\n");
    const std::string out = (dir / "out").string();
    CHECK(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "bad.toml").string() + " --out " + out +
                " 2> /dev/null") == 2);
    CHECK(!fs::exists(out));
    writeFile(dir / "good.toml", "[vary]\n\"pick.depth_mm\" = [5]\n");
    CHECK(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "good.toml").string() + " --out " + out +
                " --jobs 0 2> /dev/null") == 2);
    CHECK(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "good.toml").string() + " --out " + out +
                " --fidelity sloppy 2> /dev/null") == 2);
    CHECK(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "missing.toml").string() + " --out " + out +
                " 2> /dev/null") == 2);
    // A bad base scene is named with its own line.
    writeFile(dir / "base.toml", "[pick]\ndepth_mm = -3\n");
    writeFile(dir / "based.toml", "scene = \"base.toml\"\n[vary]\n\"jet.mode\" = [\"JCP\"]\n");
    CHECK(shell(std::string(JETPICK_BINARY) + " sweep " + (dir / "based.toml").string() + " --out " + out +
                " 2> " + (dir / "err.txt").string()) == 2);
    std::ifstream err(dir / "err.txt");
    std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    CHECK(message.find("base.toml:2") != std::string::npos);
    CHECK(!fs::exists(out));
}
