#pragma once
// The commands of the jetpick program, one file each; main.cpp parses the command line and calls
// one of them. What they share: the build's record, the scene as a command reads it, the threads.
//
// Exit codes: 0 success, 1 failed verification, 2 bad input, 3 numerical failure, 4 I/O error
// (RunCommon.h, Exit).

#include "RunCommon.h"

#include <array>
#include <string>
#include <vector>

namespace jetpick::driver {

/// The build: git hash, dirty flag, build type (summary.json's and manifest.json's `version`).
json versionJson();
/// The compiler's and the libraries' versions (manifest.json's `libraries`).
json libraryVersions();

/// Reads the scene (the built-in default when `path` is empty) and resolves it with the overrides
/// and the preset (resolveScene(), io/SceneFile.h), then checks it; prints the message and returns
/// false on bad input.
bool loadScene(const std::string& path, const std::vector<std::string>& overrides, SceneDesc& scene,
               const std::string& fidelity = "");

/// Sets the OpenMP threads (0: all); prints the message and returns false for a bad count.
bool setThreads(int threads);

// jetpick run (RunCommand.cpp; the scene types in RunCut.cpp and RunSpecimen.cpp)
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
int runCommand(const RunOptions& opt);

// jetpick verify (VerifyCommand.cpp)
int verifyCommand(const std::vector<std::string>& names, bool list, bool asJson, bool stability,
                  const std::vector<std::string>& overrides, int threads);

// jetpick bench (BenchCommand.cpp)
int benchCommand(bool asJson, int threads, int size, int steps);

// jetpick spectrum (SpectrumCommand.cpp)
struct SpectrumOptions {
    std::string file, out;
    double from = NAN, to = NAN, segment = 0, overlap = 0.5, speed = 2.0, depth = 0;
};
int spectrumCommand(const SpectrumOptions& opt);

/// The travel and the three forces of a force.csv (or any CSV with travel_mm, Fc_N, Fn_N, Fs_N).
/// Throws InputError naming the file, the line and the column.
void readForceCsv(const std::string& path, std::vector<double>& travel,
                  std::array<std::vector<double>, 3>& force);

// jetpick scene (SceneCommand.cpp)
struct SceneOptions {
    bool printDefaults = false, printLayouts = false;
    std::string checkFile;
};
int sceneCommand(const SceneOptions& opt);

} // namespace jetpick::driver
