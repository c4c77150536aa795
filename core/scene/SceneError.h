#pragma once
// A scene that cannot run: the scene key at fault (dotted, in file units, e.g. "pick.depth_mm") and
// the reason. Thrown by the modules that check a scene (the cut's extent, the jet's layout, the
// water's equation of state); the scene reader (io/SceneFile.h) adds the file and the line, and the
// driver turns it into exit code 2. what() is "key: reason".

#include <stdexcept>
#include <string>
#include <utility>

namespace jetpick {

class SceneError : public std::invalid_argument {
  public:
    SceneError(std::string k, std::string r)
        : std::invalid_argument(k.empty() ? r : k + ": " + r), key(std::move(k)), reason(std::move(r)) {}
    std::string key;    ///< the scene key at fault, empty when none applies
    std::string reason; ///< the message without the key
};

} // namespace jetpick
