#include "sim/Verification.h"

#include "sim/VerificationChecks.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

// The registry of the verification cases: their names, their order, and the one entry point.

namespace jetpick {

std::vector<VerificationCase> verificationCases() {
    std::vector<VerificationCase> cases = {
        {"ucs", "uniaxial compression of a voxel prism: peak = UCS +- 3 %"},
        {"tension", "uniaxial tension: peak = sigma_t +- 3 %, crack energy = G_f +- 10 % at 0.5 and 1 mm"},
        {"wave", "P-wave arrival along a laterally constrained bar: 3838 m/s +- 2 %"},
        {"patch", "uniform strain on an irregular active set is reproduced to round-off"},
        {"gruneisen",
         "water EOS against the LS-DYNA formula and its own Hugoniot (round-off), water hammer at 60 MPa"},
        {"jet-plate", "steady jet on a rigid plate at 25, 40, 60 MPa, dx = R/10: force rho0 A v^2 +- 5 %, "
                      "stagnation pressure 1/2 rho0 v^2 +- 10 % (about 7 minutes)"},
        {"water-hammer",
         "a water slab at 40 and 60 MPa jet speed on a rigid plate: p = rho0 Us v +- 5 %, Us +- 2 %"},
        {"momentum",
         "a 40 MPa water column on a free rock block: momentum lost by the water = gained by the rock"},
        {"jet-kerf",
         "the jet alone slotting the rock at 60 MPa (cells R/2, 10 R of travel): kerf depth and width at "
         "speed-ups 30, 100, 300 and coupling rates 0.05, 0.1, 0.2 within +-10 % of their mean; depth "
         "linear in the pressure above the threshold (10..60 MPa), its intercept within 10 MPa of "
         "rock.jet_threshold_MPa; d ln h / d ln v at 8..16 m/min within -1 +- 0.25 and flatter by 0.1..1 at "
         "1..2 m/min, at 300 units of physical time per unit of water time; width 1.5..3 jet diameters, at "
         "1 m/min at most 1.25 times that at 16 (about twenty minutes)"},
        {"pick-evans", "pick alone at d = 5..20 mm: mean peak force in the Evans / Goktan & Gunes band, "
                       "depth exponent 1..2.2, specific energy 3..25 MJ/m^3 (about half an hour)"},
        {"chips", "pick alone at d = 5, 10, 20 mm (fast, 8 d of travel): chip spacing from the releases "
                  "0.5..3 d and growing 2.5x from 5 to 20 mm; at 10 mm under 25 % of Fc's power below two "
                  "cells, over 50 % beyond d/2, mean/peak 0.3..0.55 (about three minutes)"}};
    for (const auto& c : verify::stabilityCaseList())
        cases.push_back({c.name, c.description + ": completes or is refused"});
    return cases;
}

std::vector<std::string> stabilityCases() {
    std::vector<std::string> names;
    for (const auto& c : verify::stabilityCaseList()) names.push_back(c.name);
    return names;
}

std::vector<CheckResult> runVerification(const std::string& name, const SceneDesc& scene) {
    using namespace verify;
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    std::vector<CheckResult> out;
    if (name == "ucs")
        out = verifyUcs(scene);
    else if (name == "tension")
        out = verifyTension(scene);
    else if (name == "wave")
        out = verifyWave(scene);
    else if (name == "patch")
        out = verifyPatch(scene);
    else if (name == "gruneisen")
        out = verifyGruneisen(scene);
    else if (name == "jet-plate")
        out = verifyJetPlate(scene);
    else if (name == "momentum")
        out = verifyMomentum(scene);
    else if (name == "water-hammer")
        out = verifyWaterHammer(scene);
    else if (name == "jet-kerf")
        out = verifyJetKerf(scene);
    else if (name == "pick-evans")
        out = verifyPickEvans(scene);
    else if (name == "chips")
        out = verifyChips(scene);
    else if (!verifyStability(scene, name, out))
        throw std::invalid_argument("unknown verification case '" + name + "'");
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    for (auto& r : out) r.wallSeconds = wall / double(out.size());
    return out;
}

} // namespace jetpick