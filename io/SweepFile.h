#pragma once
// Sweep files (TOML): a parameter study as lists or ranges of scene keys (docs/interface.md, `jetpick
// sweep`).
//
//   scene = "base.toml"        # optional base scene, relative to the sweep file
//   combine = "product"        # every combination (default), or "list": run k takes entry k of each
//   [set]                      # optional: keys every run sets
//   "pick.travel_mm" = 40
//   [vary]                     # the swept keys, in file units; the first varies slowest
//   "jet.mode" = ["none", "JCP"]
//   "jet.pressure_MPa" = [25, 40, 50, 60]
//   "pick.depth_mm" = { from = 5, to = 20, step = 5 }
//
// Several `[[vary]]` tables instead of one `[vary]` are groups: the sweep is the runs of each
// group in turn (a union of products, e.g. the distance only for the modes that use it).
//
// `repeats = N` (1 to 9) runs every point N times at depths 0.5 % apart around its own
// (repeatFactors()): every group's `pick.depth_mm` values become N each, in place, so one cut's
// chips are not taken for the answer. Each group must then sweep `pick.depth_mm`.
//
// Each key and value is checked against the scene's parameter table as it is read, so a bad entry
// is an InputError naming the sweep file, the line and the key, before any run starts.

#include <string>
#include <vector>

namespace jetpick {

/// One swept key and its values, as `--set` value text in the key's file unit.
struct SweepAxis {
    std::string key;
    std::vector<std::string> values;
    int line = 0; ///< in the sweep file
};

/// The factors of N repeats of a depth: 1 + 0.005 (k - (N - 1) / 2), k = 0 .. N - 1, so the repeats
/// sit 0.5 % apart around the depth. The one place the rule lives (the sweep's `repeats`,
/// `jetpick converge --repeats`).
std::vector<double> repeatFactors(int repeats);

struct SweepPlan {
    std::string path;                           ///< the sweep file
    int repeats = 1;                            ///< runs per point, at depths 0.5 % apart
    std::string baseScene;                      ///< path of the base scene (resolved against the file), or ""
    bool product = true;                        ///< false: "list"
    std::vector<std::string> fixed;             ///< key=value overrides every run takes first
    std::vector<std::vector<SweepAxis>> groups; ///< each group's axes, in file order
    std::vector<std::string> keys;              ///< every swept key, in order of first appearance
};

/// One run of a sweep: its overrides (the fixed ones, then its swept values) and the swept values.
struct SweepPoint {
    std::vector<std::string> overrides;
    std::vector<std::string> values; ///< one per entry of SweepPlan::keys, "" where its group has none
};

/// Reads a sweep file. Throws InputError.
SweepPlan readSweepFile(const std::string& path);
/// Parses a sweep from text; `name` is used in messages and `dir` resolves the base scene's path.
SweepPlan parseSweepText(const std::string& text, const std::string& name, const std::string& dir);

/// The runs of a plan, group by group; in a group the first axis varies slowest (product), or the
/// axes go entry by entry (list).
std::vector<SweepPoint> sweepPoints(const SweepPlan& plan);

} // namespace jetpick
