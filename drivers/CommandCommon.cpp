// What the commands share: the build's record, the scene as a command reads it, the threads.
#include "Commands.h"
#include "Output.h"
#include "SceneFile.h"
#include "jetpick_version.h"

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <fmt/core.h>
#include <iostream>
#include <omp.h>
#include <toml++/toml.h>

namespace jetpick::driver {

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

bool loadScene(const std::string& path, const std::vector<std::string>& overrides, SceneDesc& scene,
               const std::string& fidelity) {
    try {
        const SceneDesc base = path.empty() ? SceneDesc{} : readSceneFile(path);
        try {
            scene = resolveScene(base, overrides, fidelity);
        } catch (const std::invalid_argument& e) { // an unknown preset (a bad override is an InputError)
            std::cerr << "jetpick: --fidelity: " << e.what() << "\n";
            return false;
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

} // namespace jetpick::driver
