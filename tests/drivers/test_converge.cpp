// `jetpick converge`: the ladder's runs, each level's means and errors against the reference
// computed again here from the runs' own summaries, --resume, and bad input.
#include "Converge.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using jetpick::test::readCsv;
using jetpick::test::shell;

namespace {

nlohmann::json summary(const fs::path& run) {
    std::ifstream in(run / "summary.json");
    return nlohmann::json::parse(in);
}

double meanOf(const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return s / double(v.size());
}

} // namespace

TEST_CASE("converge repeats sit 0.5 % apart around the scene's depth", "[converge]") {
    const auto one = jetpick::driver::repeatDepths(10e-3, 1);
    REQUIRE(one.size() == 1);
    CHECK(one[0] == 10e-3);
    const auto five = jetpick::driver::repeatDepths(10e-3, 5);
    REQUIRE(five.size() == 5);
    CHECK(five[0] == Approx(9.9e-3));
    CHECK(five[2] == Approx(10e-3));
    CHECK(five[4] == Approx(10.1e-3));
    const auto two = jetpick::driver::repeatDepths(8e-3, 2);
    CHECK(two[0] == Approx(7.98e-3));
    CHECK(two[1] == Approx(8.02e-3));
}

TEST_CASE("jetpick converge: levels, repeats, pick-alone twins, errors against the finest, --resume",
          "[converge][cli]") {
    const fs::path dir = jetpick::test::tempDir("converge");
    const fs::path out = dir / "out";
    const std::string cmd = std::string(JETPICK_BINARY) +
                            " converge --set pick.travel_mm=5 --set pick.depth_mm=8 " +
                            "--levels coarse,fast --repeats 2 --quiet --out " + out.string();
    REQUIRE(shell(cmd) == 0);
    const auto rows = readCsv(out / "converge.csv");
    REQUIRE(rows.size() == 2);
    CHECK(rows[0].at("level") == "coarse");
    CHECK(rows[1].at("level") == "fast");

    // Every level ran twice at 7.98 and 8.02 mm, at its own preset, with a pick-alone twin.
    std::map<std::string, std::vector<double>> fc, decrease, area, wall;
    for (const std::string level : {"coarse", "fast"})
        for (int k = 1; k <= 2; ++k) {
            const std::string name = level + "-r" + std::to_string(k);
            const auto jet = summary(out / "runs" / name);
            const auto alone = summary(out / "runs" / (name + "-alone"));
            CHECK(jet["fidelity"] == level);
            CHECK(jet["mode"] == "JCP");
            CHECK(alone["mode"] == "none");
            CHECK(jet["depth_mm"].get<double>() == Approx(k == 1 ? 7.98 : 8.02));
            CHECK(alone["depth_mm"].get<double>() == jet["depth_mm"].get<double>());
            const double fj = jet["force"]["cutting_mean_N"], fa = alone["force"]["cutting_mean_N"];
            fc[level].push_back(fj);
            decrease[level].push_back(100.0 * (fa - fj) / fa);
            area[level].push_back(jet["groove"]["area_mm2"]);
            wall[level].push_back(jet["timing"]["wall_s"]);
        }
    // The means and the errors against the last level, from the summaries.
    for (size_t i = 0; i < 2; ++i) {
        const std::string level = rows[i].at("level");
        CHECK(std::stod(rows[i].at("Fc_mean_N")) == Approx(meanOf(fc[level])).epsilon(1e-12));
        CHECK(std::stod(rows[i].at("decrease_rate_pct")) == Approx(meanOf(decrease[level])).epsilon(1e-12));
        CHECK(std::stod(rows[i].at("groove_area_mm2")) == Approx(meanOf(area[level])).epsilon(1e-12));
        CHECK(std::stod(rows[i].at("wall_s")) == Approx(meanOf(wall[level])).epsilon(1e-12));
        CHECK(std::stod(rows[i].at("Fc_mean_N_err_rel")) ==
              Approx(std::abs(meanOf(fc[level]) - meanOf(fc["fast"])) / meanOf(fc["fast"])).epsilon(1e-12));
        const double se = std::abs(fc[level][0] - fc[level][1]) / 2.0; // two samples: |a - b| / 2
        CHECK(std::stod(rows[i].at("Fc_mean_N_se")) == Approx(se).epsilon(1e-9));
    }
    CHECK(std::stod(rows[1].at("Fc_mean_N_err_rel")) == 0.0);
    CHECK(std::stod(rows[0].at("voxel_mm")) == Approx(8.0 / 6.0)); // coarse: d / 6 at the scene's 8 mm
    CHECK(std::stod(rows[1].at("voxel_mm")) == Approx(8.0 / 8.0));
    std::ifstream in(out / "converge.json");
    const auto doc = nlohmann::json::parse(in);
    CHECK(doc["reference"] == "fast");
    CHECK(doc["levels"][0]["quantities"]["Fc_mean_N"]["values"].size() == 2);

    // --resume runs nothing that completed.
    const auto written = fs::last_write_time(out / "runs" / "fast-r2" / "summary.json");
    fs::remove(out / "runs" / "coarse-r1" / "summary.json");
    REQUIRE(shell(cmd + " --resume") == 0);
    CHECK(fs::last_write_time(out / "runs" / "fast-r2" / "summary.json") == written);
    CHECK(fs::exists(out / "runs" / "coarse-r1" / "summary.json"));
    CHECK(readCsv(out / "converge.csv").size() == 2);

    // --resume runs again a run that completed on another scene (as if the scene had changed).
    std::ofstream(out / "runs" / "fast-r2" / "scene.resolved.toml", std::ios::app) << "# changed\n";
    const auto aloneWritten = fs::last_write_time(out / "runs" / "fast-r2-alone" / "summary.json");
    REQUIRE(shell(cmd + " --resume") == 0);
    CHECK(fs::last_write_time(out / "runs" / "fast-r2" / "summary.json") != written);
    CHECK(fs::last_write_time(out / "runs" / "fast-r2-alone" / "summary.json") == aloneWritten);
}

TEST_CASE("jetpick converge: bad input stops with exit code 2 and writes nothing", "[converge][cli]") {
    const fs::path dir = jetpick::test::tempDir("converge_bad");
    const std::string exe = std::string(JETPICK_BINARY) + " converge --out " + (dir / "out").string();
    CHECK(shell(exe + " --levels coarse,sloppy 2> /dev/null") == 2);
    CHECK(shell(exe + " --levels fast 2> /dev/null") == 2);      // nothing to compare with
    CHECK(shell(exe + " --levels fast,fast 2> /dev/null") == 2); // twice the same
    CHECK(shell(exe + " --repeats 0 2> /dev/null") == 2);
    CHECK(shell(exe + " --set rock.voxel_mmm=1 2> " + (dir / "err.txt").string()) == 2);
    std::ifstream err(dir / "err.txt");
    const std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
    CHECK(message.find("rock.voxel_mmm") != std::string::npos);
    CHECK(shell(exe + " --set specimen.test=ucs --set scene.type=specimen 2> /dev/null") == 2);
    std::ofstream(dir / "bad.toml") << "[pick]\ndepth_mm = -1\n";
    CHECK(shell(std::string(JETPICK_BINARY) + " converge " + (dir / "bad.toml").string() + " --out " +
                (dir / "out").string() + " 2> /dev/null") == 2);
    CHECK(!fs::exists(dir / "out"));
}
