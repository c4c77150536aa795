#pragma once
// Helpers shared by the test files.

#include "rock/Material.h"
#include "rock/VoxelIndex.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace jetpick::test {

/// The study's sandstone with the DESIGN defaults (phi 35, psi 5, sigma_t 3 MPa, G_f 20 J/m^2).
inline RockMaterial studyRock(double voxel = 0.5e-3) {
    return makeRockMaterial(2456, 29.57e9, 0.26, 37.48e6, 3.0e6, 20.0, 35.0, 5.0, 0.2, 0.01, 0.99, 0.2,
                            voxel);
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

} // namespace jetpick::test
