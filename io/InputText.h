#pragma once
// The text of an input file and its TOML, shared by scene and sweep files (io only). Failures are
// InputErrors naming the file and, for malformed TOML, the line.

#include <string>
#include <toml++/toml.h>

namespace jetpick {

/// The whole file; `what` names it in messages ("scene file", "sweep file").
std::string readInputFile(const std::string& path, const std::string& what);

/// The ASCII check (rejectNonAscii), then the TOML parse.
toml::table parseInputToml(const std::string& text, const std::string& name);

} // namespace jetpick
