#pragma once
// Helpers shared by the test files.

#include "convert/FromScene.h"
#include "rock/Material.h"
#include "rock/VoxelIndex.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace jetpick::test {

/// The study's sandstone with the defaults of docs/theory.md §1 (phi 35, psi 5, sigma_t 3 MPa, G_f 20 J/m^2).
inline RockMaterial studyRock(double voxel = 0.5e-3) {
    return makeRockMaterial(rockConstantsFromScene(RockDesc{}), voxel);
}

/// The study's sandstone with some of its constants changed by `change(RockConstants&)`.
template <class Change>
RockMaterial studyRockWith(Change change, double voxel) {
    RockConstants c = rockConstantsFromScene(RockDesc{});
    change(c);
    return makeRockMaterial(c, voxel);
}

/// The dynamics of the scene's rock (rockDynamicsFromScene(RockDesc{})) on cells of edge `voxel`.
inline RockDynamics studyDynamics(double voxel = 0.5e-3) {
    RockDynamics d = rockDynamicsFromScene(RockDesc{});
    d.voxelSize = voxel;
    return d;
}

/// An nx x ny x nz block of the scene's rock on cells of edge h, its top at z = 0.
inline std::unique_ptr<RockModel> rockBlock(int nx, int ny, int nz, double h) {
    return buildRockModel(boxCells({0, 0, -nz}, {nx, ny, 0}), rockMaterialFromScene(RockDesc{}, h),
                          studyDynamics(h));
}

/// Cells of the box [0, nx) x [0, ny) x [0, nz).
inline std::vector<Ijk> box(int nx, int ny, int nz) {
    return boxCells({0, 0, 0}, {nx, ny, nz});
}

/// A fresh, empty directory under the system temp directory, unique to this process.
inline std::filesystem::path tempDir(const std::string& name) {
    namespace fs = std::filesystem;
    fs::path p = fs::temp_directory_path() / ("jetpick_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
}

/// Exit status of a shell command (-1 when it did not exit normally).
inline int shell(const std::string& cmd) {
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A CSV file with a header line (results.csv, index.csv, converge.csv) as rows of column name ->
/// value. Plain fields only: no quoted commas.
inline std::vector<std::map<std::string, std::string>> readCsv(const std::filesystem::path& p) {
    std::ifstream in(p);
    std::string line;
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::string>> rows;
    auto split = [](const std::string& s) {
        std::vector<std::string> f;
        std::stringstream ss(s);
        std::string x;
        while (std::getline(ss, x, ',')) f.push_back(x);
        if (!s.empty() && s.back() == ',') f.emplace_back();
        return f;
    };
    if (std::getline(in, line)) header = split(line);
    while (std::getline(in, line)) {
        const auto f = split(line);
        std::map<std::string, std::string> row;
        for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < f.size() ? f[i] : "";
        rows.push_back(row);
    }
    return rows;
}

} // namespace jetpick::test
