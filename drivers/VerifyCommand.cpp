// jetpick verify: the analytic checks and the stiff and extreme cases (sim/Verification.h).
#include "Commands.h"
#include "sim/Verification.h"

#include <algorithm>
#include <fmt/core.h>
#include <iostream>

namespace jetpick::driver {
namespace {

/// One line of `jetpick verify`'s table: measured against expected, or for a stiff or extreme case
/// its outcome, energy balance and smallest step.
std::string checkLine(const CheckResult& c) {
    const char* verdict = c.passed ? "PASS" : "FAIL";
    if (c.status.empty())
        return fmt::format("{:<22} {:>13.6g} {:<6} expected {:>11.6g} +- {:<9.3g} {}  ({:.1f} s) {}\n",
                           c.name, c.measured, c.unit, c.expected, c.tolerance, verdict, c.wallSeconds,
                           c.detail);
    const std::string dt = c.status == "completed" ? fmt::format("{:.3g} s", c.smallestDt) : std::string("-");
    return fmt::format("{:<26} {:<9} balance {:>9.3g} (<= {:g})  smallest dt {:<10} {}  ({:.1f} s) {}\n",
                       c.name, c.status, c.measured, c.tolerance, dt, verdict, c.wallSeconds, c.detail);
}

} // namespace

int verifyCommand(const std::vector<std::string>& names, bool list, bool asJson, bool stability,
                  const std::vector<std::string>& overrides, int threads) {
    const auto cases = verificationCases();
    if (list) {
        for (const auto& c : cases) std::cout << fmt::format("{:<10} {}\n", c.name, c.description);
        return kOk;
    }
    SceneDesc scene;
    if (!loadScene("", overrides, scene)) return kBadInput;
    if (!setThreads(threads)) return kBadInput;
    std::vector<std::string> todo = names;
    const std::vector<std::string> stable = stabilityCases();
    if (todo.empty() && stability) todo = stable;
    if (todo.empty())
        for (const auto& c : cases) todo.push_back(c.name);
    for (const auto& n : todo) {
        bool known = false;
        for (const auto& c : cases) known = known || c.name == n;
        if (!known) {
            std::cerr << "jetpick: verify: unknown case '" << n << "'; 'jetpick verify --list' lists them\n";
            return kBadInput;
        }
        if (stability && std::find(stable.begin(), stable.end(), n) == stable.end()) {
            std::cerr
                << "jetpick: verify: --stability: '" << n
                << "' is not a stiff or extreme case (stability-*); 'jetpick verify --list' lists them\n";
            return kBadInput;
        }
    }
    std::vector<CheckResult> results;
    try {
        for (const auto& n : todo) {
            auto r = runVerification(n, scene);
            results.insert(results.end(), r.begin(), r.end());
            if (!asJson)
                for (const auto& c : r) std::cout << checkLine(c) << std::flush;
        }
    } catch (const NumericalError& e) {
        std::cerr << fmt::format("jetpick: verify: numerical failure at step {}, time {:.6g} s: {}\n", e.step,
                                 e.time, e.what());
        return kNumerical;
    }
    bool allPassed = true;
    json arr = json::array();
    for (const auto& c : results) {
        allPassed = allPassed && c.passed;
        arr.push_back({{"name", c.name},
                       {"measured", c.measured},
                       {"expected", c.expected},
                       {"tolerance", c.tolerance},
                       {"unit", c.unit},
                       {"passed", c.passed},
                       {"detail", c.detail},
                       {"wall_s", c.wallSeconds}});
        if (!c.status.empty()) {
            arr.back()["status"] = c.status;
            arr.back()["smallest_dt_s"] = c.smallestDt;
        }
    }
    if (asJson)
        std::cout << arr.dump(2) << "\n";
    else {
        size_t passed = 0;
        for (const auto& c : results) passed += c.passed ? 1 : 0;
        std::cout << fmt::format("{} passed, {} failed\n", passed, results.size() - passed);
    }
    return allPassed ? kOk : kVerifyFailed;
}

} // namespace jetpick::driver
