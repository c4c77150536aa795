#include "Groove.h"

#include "Output.h"
#include "Plots.h"
#include "RunCommon.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/core.h>
#include <fstream>
#include <iostream>
#include <sstream>

namespace jetpick::driver {
namespace {

namespace fs = std::filesystem;

struct RunGroove {
    std::string name;
    json summary;
    std::vector<double> y, z; // mm
};

/// A run's summary and groove_profile.csv; false with a message when either is missing or bad.
bool readRun(const std::string& dir, RunGroove& r) {
    r.name = fs::path(dir).filename().string();
    if (r.name.empty()) r.name = fs::path(dir).parent_path().filename().string();
    std::ifstream s(dir + "/summary.json");
    if (!s) {
        std::cerr << "jetpick: " << dir
                  << ": no summary.json (not a run folder, or the run did not finish)\n";
        return false;
    }
    try {
        r.summary = json::parse(s);
    } catch (const json::exception& e) {
        std::cerr << "jetpick: " << dir << "/summary.json: " << e.what() << "\n";
        return false;
    }
    if (!r.summary.contains("groove")) {
        std::cerr << "jetpick: " << dir << ": the run is not a cut (no groove in summary.json)\n";
        return false;
    }
    std::ifstream p(dir + "/groove_profile.csv");
    std::string line;
    if (!p || !std::getline(p, line) || line != "y_mm,z_mm") {
        std::cerr << "jetpick: " << dir << "/groove_profile.csv: missing, or not y_mm,z_mm\n";
        return false;
    }
    for (int n = 2; std::getline(p, line); ++n) {
        double y = 0, z = 0;
        char comma = 0;
        std::istringstream ls(line);
        if (!(ls >> y >> comma >> z) || comma != ',') {
            std::cerr << "jetpick: " << dir << "/groove_profile.csv:" << n << ": not two numbers\n";
            return false;
        }
        r.y.push_back(y);
        r.z.push_back(z);
    }
    return true;
}

} // namespace

int countGrooves(const std::vector<double>& z, double h) {
    int grooves = 0;
    bool inside = false;
    for (double v : z) {
        const bool cut = -v >= 0.5 * h;
        if (cut && !inside) ++grooves;
        inside = cut;
    }
    return grooves;
}

int grooveCommand(const std::vector<std::string>& dirs, const std::string& outDir) {
    std::vector<RunGroove> runs(dirs.size());
    for (size_t k = 0; k < dirs.size(); ++k)
        if (!readRun(dirs[k], runs[k])) return kBadInput;
    const std::string out = outDir.empty() ? "." : outDir;
    std::ostringstream table, profiles;
    table << "run,mode,distance_mm,depth_cut_mm,width_mm,depth_mm,area_mm2,volume_mm3,grooves\n";
    profiles << "run,y_mm,z_mm\n";
    for (const RunGroove& r : runs) {
        const json& g = r.summary["groove"];
        const double h = r.summary.contains("rock") ? r.summary["rock"].value("voxel_mm", 0.0) : 0.0;
        const double spacing = r.y.size() > 1 ? r.y[1] - r.y[0] : h;
        const int grooves = countGrooves(r.z, h > 0 ? h : spacing);
        table << fmt::format("{},{},{},{},{},{},{},{},{}\n", r.name, r.summary.value("mode", ""),
                             r.summary.value("distance_mm", 0.0), r.summary.value("depth_mm", 0.0),
                             g.value("width_mm", 0.0), g.value("depth_mm", 0.0), g.value("area_mm2", 0.0),
                             g.value("volume_mm3", 0.0), grooves);
        for (size_t i = 0; i < r.y.size(); ++i) profiles << fmt::format("{},{},{}\n", r.name, r.y[i], r.z[i]);
    }
    try {
        makeDirectory(out);
        writeTextAtomic(out + "/grooves.csv", table.str());
        writeTextAtomic(out + "/groove_profiles.csv", profiles.str());
    } catch (const std::exception& e) {
        std::cerr << "jetpick: " << e.what() << "\n";
        return kIo;
    }
    std::cout << table.str();
    if (!drawPictures("plot_grooves.py",
                      {out + "/groove_profiles.csv", out + "/grooves.csv", out + "/grooves.png"}))
        return kIo;
    if (fs::exists(out + "/grooves.png")) std::cout << "picture: " << out << "/grooves.png\n";
    return kOk;
}

} // namespace jetpick::driver
