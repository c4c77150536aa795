#pragma once
// What the study drivers (sweep, converge) share: `jetpick run` child processes, a fixed number at
// a time, and reading back the summaries they leave.

#include "RunCommon.h"
#include "scene/SceneDesc.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace jetpick::driver {

/// One child process: its argument vector (argv[0] a path) and the file its output goes to.
struct ChildRun {
    std::string name;              ///< for progress lines and failures
    std::vector<std::string> args; ///< argv, argv[0] the executable's path
    std::string log;               ///< stdout and stderr go here
    std::string logShown;          ///< how a failure message names the log
};

/// One run of a study (a sweep or a converge ladder).
struct StudyRun {
    std::string name;              ///< its folder under runs/ and its scene under scenes/
    std::string fidelity;          ///< the preset on its command line ("" for none)
    std::vector<std::string> sets; ///< the overrides, in order
    std::string sceneText;    ///< scenes/NAME.toml: base scene and overrides, resolved, without the preset
    std::string resolvedText; ///< the scene.resolved.toml it ends with: the scene with the preset
};

/// The `jetpick run` argument vector of a study run, as a user would type it: its scene file, the
/// preset, the overrides again (so that an explicit resolution knob wins over the preset), its folder
/// and the threads. Paths under `root` ("": relative to the study's folder).
std::vector<std::string> studyRunArguments(const std::string& exe, const StudyRun& run,
                                           const std::string& root, int threads);

/// The child processes of the runs still to run in the study folder `root` (absolute): with
/// `resume`, a run that completed on the scene it would run now is skipped, and one that completed
/// on another scene runs again (said unless `quiet`).
std::vector<ChildRun> pendingRuns(const std::vector<const StudyRun*>& runs, const std::string& exe,
                                  const std::string& root, int threads, bool resume, bool quiet);

/// Runs `children`, `jobs` at a time, and waits for all of them; prints one line per finished
/// child unless `quiet`. Returns the failures: name -> "failed (exit N, see LOG)".
std::map<std::string, std::string> runChildren(const std::vector<ChildRun>& children, int jobs, bool quiet);

/// How a study's runs are started: this program's path, and the threads of each of `jobs` runs at
/// once out of `threads` in all (0: every core), at least 1.
struct StudyProcesses {
    std::string exe;
    int threads = 1;
};
StudyProcesses studyProcesses(int threads, int jobs);

/// The decrease rate of the pick force, 100 (Fc alone - Fc) / Fc alone, %: NaN unless both means are
/// finite and the pick alone's is not zero. The one place it is computed (sweep, converge).
double decreaseRatePct(double aloneMean, double withJetMean);

/// Says each failed run (`command`: "sweep", "converge") on stderr; true when there was one.
bool reportFailures(const std::string& command, const std::map<std::string, std::string>& failures);

/// This program's own path, for running it again as a child.
std::string selfExecutable();

/// A run's summary.json, or null when it is missing or unreadable.
json readSummary(const std::string& path);

/// True when a summary says completed.
bool summaryCompleted(const json& summary);

/// True when DIR/summary.json says completed.
bool runCompleted(const std::string& dir);

/// The text of DIR/scene.resolved.toml (the scene a run in DIR ran on); none when it cannot be read.
std::optional<std::string> resolvedSceneIn(const std::string& dir);

/// True when the run in DIR completed on the scene it would run now: its scene.resolved.toml is
/// `resolvedText` (what --resume keeps; a run whose scene has changed since runs again).
bool completedOnScene(const std::string& dir, const std::string& resolvedText);

/// Checks --jobs (1..256) and --threads (0..1024, 0 = all); prints the message, prefixed by
/// `command`, and returns false when one is out of range.
bool checkProcessCounts(const std::string& command, int jobs, int threads);

/// `j[key]` as shortest round-trip text, or "" when it is not a number.
std::string jsonNumber(const json& j, const char* key);

/// `j[key]` when it is an object, or an empty object.
const json& jsonBlock(const json& j, const char* key);

/// A word for a POSIX shell: unchanged when safe, single-quoted otherwise.
std::string shellQuote(const std::string& s);

/// A CSV field: unchanged, or double-quoted when it holds a comma, quote or newline.
std::string csvField(const std::string& s);

} // namespace jetpick::driver
