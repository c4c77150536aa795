#pragma once
// The table of scene parameters: each parameter declared once, with its key, file unit, conversion
// to SI, allowed range and a one-line doc. The default is the in-class default of SceneDesc.
//
// The TOML reader, `--set` overrides, `jetpick scene --print-defaults` and the resolved scene file
// are all driven from this table, so a key cannot be readable but undocumented, or documented but
// unreadable.

#include "scene/SceneDesc.h"

#include <string>
#include <vector>

namespace jetpick {

enum class ParamKind { Real, Integer, Boolean, Choice };

struct ParamSpec {
    const char* key;  ///< full dotted key, e.g. "rock.ucs_MPa"
    const char* unit; ///< unit of the value in the file, "-" when dimensionless
    const char* doc;  ///< one line
    ParamKind kind;
    double toSI = 1.0; ///< SI value = file value * toSI (Real only)
    double min = 0.0;  ///< allowed range in file units (Real and Integer)
    double max = 0.0;
    bool minExclusive = false;
    std::vector<std::string> choices = {}; ///< allowed values (Choice only)

    double* (*real)(SceneDesc&) = nullptr;
    int* (*integer)(SceneDesc&) = nullptr;
    bool* (*boolean)(SceneDesc&) = nullptr;
    std::string* (*choice)(SceneDesc&) = nullptr;

    /// The value in file units, as TOML text ("37.48", "\"JCP\"", "true").
    std::string valueText(const SceneDesc& scene) const;
    /// The allowed range or choices, for messages and docs.
    std::string rangeText() const;
    /// Empty when `fileValue` (file units) is allowed, otherwise the reason.
    std::string checkReal(double fileValue) const;
    std::string checkChoice(const std::string& value) const;
};

/// Every scene parameter, in the order they are documented and written.
const std::vector<ParamSpec>& paramTable();

/// The row for `key`, or nullptr.
const ParamSpec* findParam(const std::string& key);

} // namespace jetpick
