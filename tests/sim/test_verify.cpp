// The verification cases, through the library and through `jetpick verify --json`.
#include "sim/Verification.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>

using namespace jetpick;

namespace {
std::string capture(const std::string& cmd) {
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(cmd.c_str(), "r"), pclose);
    char buf[4096];
    while (pipe && fgets(buf, sizeof buf, pipe.get())) out += buf;
    return out;
}
} // namespace

namespace {
void checkCases(const std::vector<std::string>& names) {
    const SceneDesc scene;
    for (const auto& name : names) {
        for (const CheckResult& r : runVerification(name, scene)) {
            INFO(r.name << ": measured " << r.measured << " expected " << r.expected << " +- "
                        << r.tolerance);
            CHECK(r.passed);
        }
    }
}
} // namespace

TEST_CASE("the rock verification cases pass on the study's rock", "[verify]") {
    checkCases({"ucs", "tension", "wave", "patch"});
}

TEST_CASE("the water EOS and water hammer verifications pass", "[verify][sph]") {
    checkCases({"gruneisen", "water-hammer"});
}

TEST_CASE("jetpick verify --stability: the quick subset completes, NaN-free, within the energy balance",
          "[verify][stability][cli]") {
    // The stiff and extreme cases of docs/theory.md §9 report their outcome, energy balance and smallest
    // step.
    const std::string out =
        capture(std::string(JETPICK_BINARY) +
                " verify --stability stability-pick-depth0.5 stability-pick-phi60 --json");
    const auto arr = nlohmann::json::parse(out);
    REQUIRE(arr.size() == 2);
    for (const auto& r : arr) {
        INFO(r.dump());
        CHECK(r["status"] == "completed");
        CHECK(r["passed"] == true);
        CHECK(r["measured"].get<double>() < 0.05); // the energy balance error
        CHECK(r["smallest_dt_s"].get<double>() > 0.0);
    }
    // --stability takes only stiff and extreme cases.
    CHECK(std::system((std::string(JETPICK_BINARY) + " verify --stability patch > /dev/null 2>&1").c_str()) ==
          2 * 256);
    // The full --stability list is every stability-* case.
    size_t listed = 0;
    for (const auto& c : verificationCases()) listed += c.name.rfind("stability-", 0) == 0;
    CHECK(stabilityCases().size() == listed);
    // docs/theory.md §9's nine pick and three jet cases, the coupling-rate case and the speed-up-100 case.
    CHECK(listed == 14);
}

TEST_CASE("every verification case passes, pick-evans and all stability cases included", "[verify][slow]") {
    std::vector<std::string> names;
    for (const auto& c : verificationCases()) names.push_back(c.name);
    checkCases(names);
}

TEST_CASE("an unknown verification case is refused", "[verify]") {
    CHECK_THROWS_AS(runVerification("no-such-case", SceneDesc{}), std::invalid_argument);
}

TEST_CASE("jetpick verify --json prints the promised fields", "[verify][cli]") {
    const std::string out = capture(std::string(JETPICK_BINARY) + " verify patch wave --json");
    const auto arr = nlohmann::json::parse(out);
    REQUIRE(arr.is_array());
    REQUIRE(arr.size() == 4);
    for (const auto& r : arr) {
        for (const char* key : {"name", "measured", "expected", "tolerance", "unit", "passed"})
            CHECK(r.contains(key));
        CHECK(r["passed"] == true);
    }
}
