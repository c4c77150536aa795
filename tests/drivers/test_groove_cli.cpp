// `jetpick groove`: the overlay table of several runs' grooves, and how many grooves a profile has.
#include "Groove.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

namespace fs = std::filesystem;
using jetpick::test::shell;

namespace {

/// A run folder as a cut leaves it, as far as `jetpick groove` reads it: a groove of depth(y).
template <class Depth>
void fakeRun(const fs::path& dir, const std::string& mode, double distance, Depth depth) {
    fs::create_directories(dir);
    std::ofstream p(dir / "groove_profile.csv");
    p << "y_mm,z_mm\n";
    double area = 0;
    for (int j = -20; j < 20; ++j) {
        const double y = (j + 0.5) * 1.0, z = -depth(y);
        p << y << "," << z << "\n";
        area += -z;
    }
    std::ofstream(dir / "summary.json")
        << "{\"status\": \"completed\", \"mode\": \"" << mode << "\", \"distance_mm\": " << distance
        << ", \"depth_mm\": 10, \"rock\": {\"voxel_mm\": 1.0}, \"groove\": "
           "{\"width_mm\": 20, \"depth_mm\": 10, \"area_mm2\": "
        << area << ", \"volume_mm3\": 1000}}";
}

} // namespace

TEST_CASE("a mean profile's separate grooves: runs of columns cut at least half a cell deep", "[groove]") {
    using jetpick::driver::countGrooves;
    CHECK(countGrooves({0, -0.2, -3, -5, -3, -0.1, 0}, 1.0) == 1);
    CHECK(countGrooves({0, -4, -6, -0.3, -0.2, -2, -1, 0}, 1.0) == 2); // a kerf beside the groove
    CHECK(countGrooves({0, -4, -6, -0.6, -2, -1, 0}, 1.0) == 1);       // merged: half a cell between
    CHECK(countGrooves({0, -0.4, 0}, 1.0) == 0);
}

TEST_CASE("jetpick groove: one table and one picture for several runs", "[groove][cli]") {
    const fs::path dir = jetpick::test::tempDir("groove");
    // JSP at l = 2 mm: the kerf merges with the groove; at l = 15 mm it stands apart.
    fakeRun(dir / "jsp2", "JSP", 2, [](double y) { return std::abs(y) < 8 ? 10 - std::abs(y) : 0.0; });
    fakeRun(dir / "jsp15", "JSP", 15,
            [](double y) { return std::abs(y) < 8 ? 10 - std::abs(y) : (std::abs(y - 15) < 2 ? 3.0 : 0.0); });
    REQUIRE(shell(std::string(JETPICK_BINARY) + " groove " + (dir / "jsp2").string() + " " +
                  (dir / "jsp15").string() + " --out " + (dir / "out").string() + " > /dev/null") == 0);
    std::ifstream in(dir / "out" / "grooves.csv");
    std::string header, a, b;
    std::getline(in, header);
    std::getline(in, a);
    std::getline(in, b);
    CHECK(header == "run,mode,distance_mm,depth_cut_mm,width_mm,depth_mm,area_mm2,volume_mm3,grooves");
    CHECK(a.rfind("jsp2,JSP,2,", 0) == 0);
    CHECK(a.substr(a.rfind(',') + 1) == "1");
    CHECK(b.substr(b.rfind(',') + 1) == "2");
    CHECK(fs::exists(dir / "out" / "groove_profiles.csv"));
    CHECK(fs::file_size(dir / "out" / "grooves.png") > 10000);
    // Not a run folder: exit code 2.
    fs::create_directories(dir / "empty");
    CHECK(shell(std::string(JETPICK_BINARY) + " groove " + (dir / "empty").string() + " 2> /dev/null") == 2);
    fs::remove_all(dir);
}
