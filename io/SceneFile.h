#pragma once
// Scene files (TOML) and `--set` overrides, read into a SceneDesc through the parameter table.
//
// Every failure is an InputError naming the file (or the `--set` argument), the line and the key;
// the driver turns it into exit code 2. Nothing here writes files.

#include "scene/SceneDesc.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace jetpick {

class InputError : public std::runtime_error {
  public:
    InputError(std::string file, int line, std::string key, const std::string& message);
    std::string file;   ///< path, or "--set" for an override
    int line;           ///< 1-based; 0 when unknown
    std::string key;    ///< full dotted key, empty when none applies
    std::string reason; ///< the message without the place
};

/// Throws InputError unless `text` is printable ASCII (toml++ 3.3 can crash on malformed UTF-8, and
/// scene and sweep files need nothing else); `name` is used in the message.
void rejectNonAscii(const std::string& text, const std::string& name);

/// Reads a scene file over the defaults. Throws InputError.
SceneDesc readSceneFile(const std::string& path);

/// Parses a scene from text (for tests and the built-in default); `name` is used in messages.
SceneDesc parseSceneText(const std::string& text, const std::string& name);

/// Applies one `key=value` override (value in the key's file unit). `index` is the 1-based position
/// of the override on the command line, for messages. Throws InputError.
void applyOverride(SceneDesc& scene, const std::string& assignment, int index);

/// The scene a run resolves: `base` with the overrides, the preset from the resulting depth ("" for
/// none; scene/Fidelity.h), then the overrides again, so that an explicit resolution knob wins.
/// Throws InputError for a bad override and std::invalid_argument for an unknown preset.
SceneDesc resolveScene(const SceneDesc& base, const std::vector<std::string>& sets,
                       const std::string& fidelity);

/// Checks relations between keys that the per-key ranges cannot (e.g. the specimen holds at least
/// one cell). `origin` names the source in messages. Throws InputError.
void validateScene(const SceneDesc& scene, const std::string& origin);

/// The scene as TOML in file units, one section per group; with `documented`, each key carries its
/// unit, range and doc line as a comment (what `jetpick scene --print-defaults` prints).
std::string sceneToToml(const SceneDesc& scene, bool documented);

} // namespace jetpick
