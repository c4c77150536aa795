#pragma once
// Built-in verification cases (docs/theory.md §8): each runs a small model and compares one measured
// number with its analytic or literature target. Physics only; the driver prints.

#include "scene/SceneDesc.h"

#include <string>
#include <vector>

namespace jetpick {

struct CheckResult {
    std::string name; ///< "case" or "case.quantity"
    double measured = 0;
    double expected = 0;
    double tolerance = 0; ///< absolute, in `unit`
    std::string unit;
    bool passed = false;
    std::string detail; ///< what was measured and how, one line
    double wallSeconds = 0;
    /// The stiff and extreme cases (`stability-*`): "completed", "refused" (with the reason in
    /// `detail`) or "failed" (a numerical failure); empty for the other checks.
    std::string status;
    double smallestDt = 0; ///< smallest rock time step of a completed stability case, s
};

struct VerificationCase {
    std::string name;
    std::string description;
};

/// The cases `jetpick verify` knows, in the order they run.
std::vector<VerificationCase> verificationCases();

/// The stiff and extreme cases of docs/theory.md §9 (`jetpick verify --stability`), in the order they run.
std::vector<std::string> stabilityCases();

/// Runs one case on the rock of `scene` (the study's defaults unless overridden). Throws
/// std::invalid_argument for an unknown name.
std::vector<CheckResult> runVerification(const std::string& name, const SceneDesc& scene);

} // namespace jetpick
