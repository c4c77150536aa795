#include "sim/Verification.h"

#include "convert/FromScene.h"
#include "rock/RockModel.h"
#include "scene/Fidelity.h"
#include "scene/SceneError.h"
#include "sim/Cut.h"
#include "sim/CutReport.h"
#include "sim/JetPlate.h"
#include "sim/Specimen.h"
#include "sph/Eos.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace jetpick {
namespace {

using Clock = std::chrono::steady_clock;

CheckResult check(const std::string& name, double measured, double expected, double tolerance,
                  const std::string& unit, const std::string& detail) {
    CheckResult r;
    r.name = name;
    r.measured = measured;
    r.expected = expected;
    r.tolerance = tolerance;
    r.unit = unit;
    r.passed = std::isfinite(measured) && std::abs(measured - expected) <= tolerance;
    r.detail = detail;
    return r;
}

void runToEnd(SpecimenTest& test) {
    while (!test.done()) test.step();
}

std::vector<CheckResult> verifyUcs(const SceneDesc& scene) {
    SpecimenDesc spec = scene.specimen;
    spec.test = "compression";
    SpecimenTest test(spec, scene.rock);
    runToEnd(test);
    const double ucs = scene.rock.ucs / 1e6;
    return {check("ucs", test.peakStress() / 1e6, ucs, 0.03 * ucs, "MPa",
                  "peak platen stress of a " + std::to_string(test.rock().numCells) +
                      "-cell prism in displacement-controlled uniaxial compression")};
}

std::vector<CheckResult> verifyTension(const SceneDesc& scene) {
    std::vector<CheckResult> out;
    const double gf = scene.rock.fractureEnergy;
    double perArea[2] = {0, 0};
    const double voxels[2] = {0.5e-3, 1.0e-3};
    for (int v = 0; v < 2; ++v) {
        SpecimenDesc spec = scene.specimen;
        spec.test = "tension";
        spec.finalStrain = 0.02;
        // Tension is loaded slower than compression: the peak strain is 12 times smaller, and at
        // 5 /s the platen stress runs 2 % ahead of the crack layer's (a P-wave transit adds
        // E eps_rate L / c = 0.4 MPa). At 0.5 /s the dynamic overshoot is 0.6 %.
        spec.strainRate = std::min(spec.strainRate, 0.5);
        RockDesc rock = scene.rock;
        rock.voxelSize = voxels[v];
        SpecimenTest test(spec, rock);
        runToEnd(test);
        const std::string tag = v == 0 ? "0.5mm" : "1mm";
        if (v == 0) {
            const double st = scene.rock.tensileStrength / 1e6;
            out.push_back(check("tension.peak", test.peakStress() / 1e6, st, 0.03 * st, "MPa",
                                "peak platen stress in uniaxial tension, voxel 0.5 mm"));
        }
        perArea[v] = test.dissipatedPerArea();
        out.push_back(check("tension.energy_" + tag, perArea[v], gf, 0.10 * gf, "J/m^2",
                            "dissipated energy over the crack area until separation, voxel " + tag));
    }
    out.push_back(check("tension.energy_ratio", perArea[1] / perArea[0], 1.0, 0.10, "-",
                        "crack energy at voxel 1 mm over that at 0.5 mm (crack band regularisation)"));
    return out;
}

std::vector<CheckResult> verifyWave(const SceneDesc& scene) {
    const RockDesc& r = scene.rock;
    const double h = r.voxelSize;
    const int nx = 240, nw = 2;
    auto m = buildRockModel(boxCells({0, 0, 0}, {nx, nw, nw}), rockMaterialFromScene(r, h),
                            rockDynamicsFromScene(r));

    // One-dimensional strain: lateral rollers everywhere, a velocity step at x = 0.
    const double v0 = 0.05; // m/s: about 0.5 MPa, far inside the elastic range
    VelocityBoundary drive{"drive", {}, 0, v0, 0.0, 0.0};
    VelocityBoundary rollY{"rollers_y", {}, 1, 0.0, 0.0, 0.0};
    VelocityBoundary rollZ{"rollers_z", {}, 2, 0.0, 0.0, 0.0};
    const int station[2] = {nx / 4, 3 * nx / 4};
    std::vector<uint32_t> probe[2];
    for (size_t n = 0; n < m->numNodes; ++n) {
        const Ijk& p = m->topology.nodeIjk[n];
        if (p.i == 0) drive.nodes.push_back(uint32_t(n));
        rollY.nodes.push_back(uint32_t(n));
        rollZ.nodes.push_back(uint32_t(n));
        for (int s = 0; s < 2; ++s)
            if (p.i == station[s]) probe[s].push_back(uint32_t(n));
    }
    m->velocityBoundaries = {drive, rollY, rollZ};

    // Arrival = time the station's mean velocity first reaches v0 / 2 (linear interpolation
    // between half steps); the speed comes from the two stations, so the start-up cancels.
    double arrival[2] = {-1, -1}, previous[2] = {0, 0};
    const double tEnd = 1.5 * station[1] * h / std::sqrt(r.youngsModulus / r.density);
    while (m->time < tEnd && arrival[1] < 0) {
        rockStep(*m);
        const double tHalf = m->time - 0.5 * m->dt;
        for (int s = 0; s < 2; ++s) {
            double mean = 0;
            for (uint32_t n : probe[s]) mean += m->vx[n];
            mean /= double(probe[s].size());
            if (arrival[s] < 0 && mean >= 0.5 * v0) {
                const double frac = (0.5 * v0 - previous[s]) / (mean - previous[s]);
                arrival[s] = tHalf - m->dt + frac * m->dt;
            }
            previous[s] = mean;
        }
    }
    const double nu = r.poissonRatio, E = r.youngsModulus, rho = r.density * r.massScaling;
    const double expected = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);
    const double measured = arrival[1] > 0 ? (station[1] - station[0]) * h / (arrival[1] - arrival[0]) : 0.0;
    return {check("wave", measured, expected, 0.02 * expected, "m/s",
                  "P-wave: half-amplitude arrival of a velocity step at two stations of a laterally "
                  "constrained bar, " +
                      std::to_string((station[1] - station[0])) + " cells apart")};
}

std::vector<CheckResult> verifyPatch(const SceneDesc& scene) {
    const RockDesc& r = scene.rock;
    const double h = r.voxelSize;
    // An irregular active set: a 12^3 box with 30 % of its cells missing at random (fixed seed).
    std::mt19937 rng(20261212u);
    std::vector<Ijk> cells;
    for (int i = 0; i < 12; ++i)
        for (int j = 0; j < 12; ++j)
            for (int k = 0; k < 12; ++k)
                if (rng() % 10 >= 3) cells.push_back({i - 5, j + 3, k - 7});
    auto m = buildRockModel(cells, rockMaterialFromScene(r, h), rockDynamicsFromScene(r));

    // A general linear displacement field u = A x + b (small enough to stay elastic).
    const double A[3][3] = {{2.0e-6, -1.5e-6, 0.7e-6}, {0.4e-6, -3.0e-6, 1.1e-6}, {-0.9e-6, 0.6e-6, 1.2e-6}};
    const double b[3] = {1e-6, -2e-6, 0.5e-6};
    for (size_t n = 0; n < m->numNodes; ++n) {
        double x[3];
        nodePosition(*m, n, x);
        double u[3];
        for (int i = 0; i < 3; ++i) u[i] = b[i] + A[i][0] * x[0] + A[i][1] * x[1] + A[i][2] * x[2];
        // The step integrates u += dt v from u = 0: start from the velocity that lands on the field.
        m->vx[n] = u[0] / m->dt;
        m->vy[n] = u[1] / m->dt;
        m->vz[n] = u[2] / m->dt;
    }
    rockStep(*m);

    const RockMaterial& mat = m->material;
    double eps[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) eps[i][j] = 0.5 * (A[i][j] + A[j][i]);
    const double tr = eps[0][0] + eps[1][1] + eps[2][2];
    double sig[3][3];
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) sig[i][j] = 2 * mat.shear * eps[i][j] + (i == j ? mat.lambda * tr : 0.0);
    double sigNorm = 0;
    for (auto& row : sig)
        for (double v : row) sigNorm = std::max(sigNorm, std::abs(v));

    double stressErr = 0;
    for (size_t e = 0; e < m->numCells; ++e) {
        // The bulk viscous stress of the (one-step) strain rate is part of the force, not of the state.
        const double got[6] = {m->sxx[e], m->syy[e], m->szz[e], m->sxy[e], m->syz[e], m->sxz[e]};
        const double want[6] = {sig[0][0], sig[1][1], sig[2][2], sig[0][1], sig[1][2], sig[0][2]};
        for (int c = 0; c < 6; ++c) stressErr = std::max(stressErr, std::abs(got[c] - want[c]) / sigNorm);
    }
    // Interior nodes (all eight cells present) carry no force; the boundary forces satisfy the
    // virial identity sum_n x_n (x) f_n = -sigma V.
    const double forceScale = sigNorm * h * h;
    double interiorErr = 0, virial[3][3] = {}, total[3] = {};
    size_t interior = 0;
    // Remove the bulk viscous part so the forces are those of the elastic stress alone.
    for (size_t e = 0; e < m->numCells; ++e) m->bulkStress[e] = 0.0f;
    for (size_t n = 0; n < m->numNodes; ++n) {
        double f[3];
        nodeInternalForce(*m, n, f);
        double x[3];
        nodePosition(*m, n, x);
        for (int i = 0; i < 3; ++i) {
            total[i] += f[i];
            for (int j = 0; j < 3; ++j) virial[i][j] += x[i] * f[j];
        }
        if (m->nodeCellCount[n] == 8) {
            ++interior;
            for (double fi : f) interiorErr = std::max(interiorErr, std::abs(fi) / forceScale);
        }
    }
    const double volume = double(m->numCells) * h * h * h;
    double virialErr = 0;
    for (int i = 0; i < 3; ++i) {
        virialErr = std::max(virialErr, std::abs(total[i]) / forceScale);
        for (int j = 0; j < 3; ++j)
            virialErr = std::max(virialErr, std::abs(virial[i][j] + sig[i][j] * volume) / (sigNorm * volume));
    }
    const std::string where =
        std::to_string(m->numCells) + " cells, " + std::to_string(interior) + " interior nodes";
    return {check("patch.stress", stressErr, 0.0, 1e-9, "-", "max relative stress error, " + where),
            check("patch.interior_force", interiorErr, 0.0, 1e-9, "-",
                  "max interior nodal force over sigma h^2, " + where),
            check("patch.virial", virialErr, 0.0, 1e-9, "-",
                  "boundary forces: sum f = 0 and sum x f = -sigma V")};
}

/// What a cut run gives the checks.
struct CutOutcome {
    bool completed = false;
    std::string refused; ///< the reason, when the scene was refused
    double peak = 0, mean = 0, specificEnergy = 0, balance = 0, smallestDt = 0;
};

CutOutcome runCutCase(const SceneDesc& scene) {
    CutOutcome o;
    try {
        checkCutScene(scene);
    } catch (const SceneError& e) {
        o.refused = e.what();
        return o;
    }
    CutSimulation cut(scene);
    while (!cut.done()) cut.step();
    RockModel& rock = cut.rock();
    updateEnergy(rock);
    const CutReport report = analyseCut(cut, scene.pick.depth, scene.rock.voxelSize);
    o.completed = true;
    o.peak = report.force.cuttingPeak;
    o.mean = report.force.cuttingMean;
    o.specificEnergy = report.specificEnergy;
    o.balance = rock.energy.balanceErrorRel();
    o.smallestDt = cut.smallestTimeStep();
    return o;
}

/// Tip angle, rake angle: the pick of the scene.
void pickAngles(const PickDesc& p, double& tipAngle, double& rake) {
    tipAngle = 2.0 * p.coneHalfAngle * M_PI / 180.0;
    rake = (90.0 - p.attackAngle - p.coneHalfAngle) * M_PI / 180.0;
}

/// Evans (1984) and Goktan & Gunes (2005) peak cutting forces, N (REFERENCE.md B).
double evansForce(const SceneDesc& s, double d) {
    double theta, rake;
    pickAngles(s.pick, theta, rake);
    const double st = s.rock.tensileStrength, sc = s.rock.ucs, c = std::cos(0.5 * theta);
    return 16.0 * M_PI * st * st * d * d / (sc * c * c);
}
double goktanGunesForce(const SceneDesc& s, double d) {
    double theta, rake;
    pickAngles(s.pick, theta, rake);
    const double a = 0.5 * theta + rake, sn = std::sin(a);
    return 12.0 * M_PI * s.rock.tensileStrength * d * d * sn * sn / std::cos(a);
}

/// pick-evans: the pick alone at d = 5, 10, 15, 20 mm, voxel min(d / 10, 1 mm), travel 4 d. The
/// force converges slowly with the voxel, in absolute terms more than relative to d (see
/// docs/decisions/pick-evans-cells.md), so the voxel stops at 1 mm for the deeper cuts.
std::vector<CheckResult> verifyPickEvans(const SceneDesc& base) {
    std::vector<CheckResult> out;
    const double depths[4] = {5e-3, 10e-3, 15e-3, 20e-3};
    double logD[4], logF[4];
    std::vector<CheckResult> energies;
    for (int i = 0; i < 4; ++i) {
        SceneDesc s = base;
        s.type = "cut";
        s.jet.mode = "none";
        s.pick.depth = depths[i];
        s.pick.travel = 4.0 * depths[i];
        s.rock.voxelSize = std::min(depths[i] / 10.0, 1e-3);
        const CutOutcome o = runCutCase(s);
        const double lo = 0.5 * evansForce(s, depths[i]), hi = goktanGunesForce(s, depths[i]);
        const std::string tag = std::to_string(int(std::lround(depths[i] * 1e3))) + "mm";
        out.push_back(check("pick-evans.peak_" + tag, o.peak * 1e-3, 0.5 * (lo + hi) * 1e-3,
                            0.5 * (hi - lo) * 1e-3, "kN",
                            "mean peak cutting force between half Evans and Goktan & Gunes (voxel min(d/10, "
                            "1 mm), travel 4d" +
                                (o.completed ? ")" : ", " + o.refused + ")")));
        energies.push_back(check("pick-evans.specific_energy_" + tag, o.specificEnergy * 1e-6, 14.0, 11.0,
                                 "MJ/m^3",
                                 "mean cutting force over the mean groove cross-section, 3..25 MJ/m^3"));
        if (o.specificEnergy >= base.rock.ucs) energies.back().passed = false;
        logD[i] = std::log(depths[i]);
        logF[i] = std::log(std::max(o.peak, 1e-9));
    }
    // Least-squares slope of log F against log d.
    double md = 0, mf = 0;
    for (int i = 0; i < 4; ++i) {
        md += logD[i] / 4;
        mf += logF[i] / 4;
    }
    double num = 0, den = 0;
    for (int i = 0; i < 4; ++i) {
        num += (logD[i] - md) * (logF[i] - mf);
        den += (logD[i] - md) * (logD[i] - md);
    }
    out.push_back(check("pick-evans.depth_exponent", num / den, 1.6, 0.6, "-",
                        "slope of log(mean peak force) against log(depth), 1..2.2"));
    out.insert(out.end(), energies.begin(), energies.end());
    return out;
}

/// The stiff and extreme cases of docs/theory.md §9: a short cut (two depths long) at d = 4 mm, or at the
/// case's own depth, on the `fast` preset for that depth, then changed one way each. Each must
/// complete without NaN (a NaN stops the run with a NumericalError) with the energy balance within
/// 5 %, or be refused up front with a reason.
struct StabilityCase {
    const char* name;
    const char* what;
    double depth; ///< cutting depth, m
    void (*apply)(SceneDesc&);
};
constexpr double kStabilityDepth = 4e-3;
const StabilityCase kPickStability[] = {
    {"stability-pick-modulus", "contact as stiff as the carbide (pick modulus at face value, E h)",
     kStabilityDepth, [](SceneDesc& s) { s.pick.penaltyScale = 1e4; }},
    {"stability-pick-penalty100", "contact penalty stiffness x 100", kStabilityDepth,
     [](SceneDesc& s) { s.pick.penaltyScale *= 100; }},
    {"stability-pick-stiff-rock", "rock Young's modulus x 10", kStabilityDepth,
     [](SceneDesc& s) { s.rock.youngsModulus *= 10; }},
    {"stability-pick-soft-rock", "rock Young's modulus / 10", kStabilityDepth,
     [](SceneDesc& s) { s.rock.youngsModulus /= 10; }},
    {"stability-pick-depth0.5", "cutting depth 0.5 mm", 0.5e-3, [](SceneDesc&) {}},
    {"stability-pick-depth40", "cutting depth 40 mm", 40e-3, [](SceneDesc&) {}},
    {"stability-pick-phi0", "friction angle 0 deg", kStabilityDepth,
     [](SceneDesc& s) { s.rock.frictionAngle = 0; }},
    {"stability-pick-phi60", "friction angle 60 deg", kStabilityDepth,
     [](SceneDesc& s) { s.rock.frictionAngle = 60; }},
    {"stability-pick-voxel-half", "voxel size halved (d / 16)", kStabilityDepth,
     [](SceneDesc& s) { s.rock.voxelSize /= 2; }},
};

/// On the jet base case: JCP at 40 MPa on the pick cases' cut.
const StabilityCase kJetStability[] = {
    {"stability-jet-300MPa", "jet pressure 300 MPa (v = 774 m/s)", kStabilityDepth,
     [](SceneDesc& s) { s.jet.pressure = 300e6; }},
    {"stability-jet-distance0", "JFP at distance 0 (the jet grazing the rake face)", kStabilityDepth,
     [](SceneDesc& s) {
         s.jet.mode = "JFP";
         s.jet.distance = 0.0;
     }},
    {"stability-jet-voxel-half", "voxel size halved (d / 16, the water at half a cell)", kStabilityDepth,
     [](SceneDesc& s) {
         s.rock.voxelSize /= 2;
         s.water.particleSpacing = std::min(s.water.particleSpacing, s.rock.voxelSize / 2.0);
     }},
    // The case that once ran water trapped under the pick into the Grueneisen pole (JetCut.h,
    // WaterRemovals::compressed).
    {"stability-jet-coupling1",
     "the water on the rock's whole time (coupling rate 1), JFP at l = 5 mm, 60 MPa", kStabilityDepth,
     [](SceneDesc& s) {
         s.jet.couplingRate = 1.0;
         s.jet.mode = "JFP";
         s.jet.distance = 5e-3;
         s.jet.pressure = 60e6;
     }},
    // The case whose stops once heated the water into a runaway at 17.6 mm of travel (the step
    // collapsed to 3e-11 s; docs/decisions/stops-heat.md): the validation's deepest cut
    // at its strongest jet, at a third of the presets' speed-up (three times the jet's dwell).
    {"stability-jet-speedup100", "JCP at 60 MPa, d = 20 mm, pick speed-up 100, over 20 mm", 20e-3,
     [](SceneDesc& s) {
         s.jet.pressure = 60e6;
         s.pick.speedUp = 100.0;
         s.pick.travel = 20e-3;
     }},
};

const StabilityCase* findStability(const std::string& name) {
    for (const auto& c : kPickStability)
        if (name == c.name) return &c;
    for (const auto& c : kJetStability)
        if (name == c.name) return &c;
    return nullptr;
}

bool isJetCase(const StabilityCase& c) {
    for (const auto& j : kJetStability)
        if (&j == &c) return true;
    return false;
}

std::vector<CheckResult> verifyStability(const SceneDesc& base, const StabilityCase& c) {
    SceneDesc s = base;
    s.type = "cut";
    s.jet.mode = "none";
    if (isJetCase(c)) {
        s.jet.mode = "JCP";
        s.jet.pressure = 40e6;
    }
    s.pick.depth = c.depth;
    s.pick.travel = 2.0 * c.depth;
    applyFidelity(s, "fast");
    c.apply(s);
    CheckResult r;
    CutOutcome o;
    try {
        o = runCutCase(s);
    } catch (const NumericalError& e) {
        r = check(c.name, 1.0, 0.0, 0.05, "-",
                  std::string(c.what) + ": numerical failure at step " + std::to_string(e.step) + ": " +
                      e.what());
        r.status = "failed";
        return {r};
    }
    if (!o.completed) {
        r = check(c.name, 0.0, 0.0, 0.05, "-", std::string(c.what) + ": refused up front: " + o.refused);
        r.status = "refused";
        return {r};
    }
    char water[64] = "";
    if (s.jet.mode != "none")
        std::snprintf(water, sizeof water, ", water %.3g mm", s.water.particleSpacing * 1e3);
    char detail[320];
    std::snprintf(
        detail, sizeof detail,
        "%s: completed, no NaN, energy balance error (measured); smallest dt %.3g s, Fc mean %.0f N "
        "(voxel %.3g mm%s)",
        c.what, o.smallestDt, o.mean, s.rock.voxelSize * 1e3, water);
    r = check(c.name, o.balance, 0.0, 0.05, "-", detail);
    r.status = "completed";
    r.smallestDt = o.smallestDt;
    return {r};
}

/// The water's Grueneisen EOS: (1) the implementation against the LS-DYNA formula written out
/// directly in long double, over both branches; (2) the compressed branch on its own Hugoniot,
/// where it must give p = rho0 Us up; (3) the water hammer pressure of REFERENCE.md at 60 MPa.
std::vector<CheckResult> verifyGruneisen(const SceneDesc& scene) {
    const sph::WaterEos eos = waterEosFromScene([&] {
        WaterDesc w = scene.water;
        w.eos = "gruneisen";
        return w;
    }());
    // (1) The formula as docs/theory.md §4 prints it.
    const auto formula = [&](long double mu, long double e) {
        const long double r0 = eos.rho0, c = eos.c, g = eos.gamma0, a = eos.a;
        if (mu <= 0) return r0 * c * c * mu + (g + a * mu) * e;
        const long double d = 1 - (eos.s1 - 1) * mu - eos.s2 * mu * mu / (mu + 1) -
                              eos.s3 * mu * mu * mu / ((mu + 1) * (mu + 1));
        return r0 * c * c * mu * (1 + (1 - g / 2) * mu - a / 2 * mu * mu) / (d * d) + (g + a * mu) * e;
    };
    std::mt19937 rng(1u);
    std::uniform_real_distribution<double> muDist(-0.05, 0.3), eDist(0.0, 1e8);
    double worstFormula = 0;
    for (int n = 0; n < 2000; ++n) {
        const double mu = muDist(rng), e = eDist(rng);
        const long double ref = formula(mu, e);
        const double p = eos.pressureUnclamped(eos.rho0 * (1.0 + mu), e);
        worstFormula = std::max(worstFormula, double(std::abs((p - ref) / ref)));
    }
    // (2) The Hugoniot: rho/rho0 = Us/(Us - up), E = p mu / (2 (1 + mu)).
    double worstHugoniot = 0;
    for (int n = 1; n <= 60; ++n) {
        const double up = 10.0 * n, us = eos.shockSpeed(up);
        const double mu = up / (us - up), pH = eos.rho0 * us * up;
        const double p = eos.pressureUnclamped(eos.rho0 * (1.0 + mu), 0.5 * pH * mu / (1.0 + mu));
        worstHugoniot = std::max(worstHugoniot, std::abs(p - pH) / pH);
    }
    const double v60 = scene.jet.velocityCoefficient * std::sqrt(60.0);
    const double hammer = eos.rho0 * eos.shockSpeed(v60) * v60 * 1e-6;
    char d1[160], d2[160], d3[160];
    std::snprintf(d1, sizeof d1,
                  "largest relative difference from the formula over 2000 states, mu in [-0.05, 0.3]");
    std::snprintf(d2, sizeof d2,
                  "largest relative error of p(mu_H, E_H) against rho0 Us up, up = 10..600 m/s");
    std::snprintf(d3, sizeof d3, "rho0 Us v at v = %.1f m/s (60 MPa), Us = %.1f m/s", v60,
                  eos.shockSpeed(v60));
    return {check("gruneisen.formula", worstFormula, 0.0, 1e-12, "-", d1),
            check("gruneisen.hugoniot", worstHugoniot, 0.0, 1e-12, "-", d2),
            check("gruneisen.water_hammer_60MPa", hammer, 798.0, 8.0, "MPa", d3),
            check("gruneisen.sound_speed", eos.soundSpeed(eos.rho0, 0.0), eos.c, 1e-9 * eos.c, "m/s",
                  "sound speed at rest equals C")};
}

/// A steady jet on a rigid plate at 25, 40 and 60 MPa: the force is rho0 A v^2 +- 5 % and the
/// pressure on the axis 1/2 rho0 v^2 +- 10 % (REFERENCE.md).
std::vector<CheckResult> verifyJetPlate(const SceneDesc& scene) {
    std::vector<CheckResult> out;
    // Ten particles across the jet's radius: at five (the default 0.2 mm) the axis pressure is 12 %
    // low and the check could not tell a model error from resolution (docs/decisions/pick-evans-cells.md).
    SceneDesc fine = scene;
    fine.water.particleSpacing = std::min(scene.water.particleSpacing, 0.1 * scene.jet.radius);
    for (double mpa : {25.0, 40.0, 60.0}) {
        const JetPlateResult r = runJetPlate(fine, mpa * 1e6, 5.0 * scene.jet.radius);
        const double rho0 = scene.water.density, area = M_PI * scene.jet.radius * scene.jet.radius;
        const double force = rho0 * area * r.speed * r.speed, stagnation = 0.5 * rho0 * r.speed * r.speed;
        char d1[200], d2[200];
        std::snprintf(d1, sizeof d1,
                      "v = %.1f m/s, dx = %.2f mm, mean over %.0f..%.0f us; %zu steps, up to %zu particles",
                      r.speed, fine.water.particleSpacing * 1e3, r.averageFrom * 1e6, r.averageTo * 1e6,
                      r.steps, r.particlesMax);
        std::snprintf(d2, sizeof d2,
                      "water pressure within R/4 of the axis and dx of the plate; water hammer peak %.0f MPa",
                      r.hammerPressure * 1e-6);
        const std::string name = "jet-plate." + std::to_string(int(mpa)) + "MPa";
        out.push_back(check(name + ".force", r.force, force, 0.05 * force, "N", d1));
        out.push_back(check(name + ".stagnation", r.stagnationPressure * 1e-6, stagnation * 1e-6,
                            0.1 * stagnation * 1e-6, "MPa", d2));
    }
    return out;
}

/// A water column onto a free rock block: the momentum the water loses is what the rock gains.
std::vector<CheckResult> verifyMomentum(const SceneDesc& scene) {
    const JetBlockResult r = runJetOnBlock(scene, 40e6, 3e-3);
    // (1) The coupling: what the water lost is the impulse handed to the rock (round-off).
    // (2) The rock: its momentum change is that impulse, to the rock solver's own conservation,
    //     which the float storage of the hourglass forces limits to about 1e-9 of the impulse.
    double coupling = 0, rock = 0;
    for (size_t a = 0; a < 3; ++a) {
        coupling = std::max(coupling, std::abs(r.waterChange[a] + r.impulseToRock[a]));
        rock = std::max(rock, std::abs(r.rockChange[a] - r.impulseToRock[a]));
    }
    char d1[240], d2[160];
    std::snprintf(
        d1, sizeof d1,
        "|water momentum change + impulse to the rock| over the impulse; water dz %.6g kg m/s; %zu rock "
        "steps, %zu water steps, %zu wall particles, %zu cells eroded",
        r.waterChange[2], r.rockSteps, r.waterSteps, r.wallParticles, r.erodedCells);
    std::snprintf(d2, sizeof d2, "|rock momentum change - impulse| over the impulse; rock dz %.6g kg m/s",
                  r.rockChange[2]);
    return {check("momentum.coupling", coupling / r.impulseScale, 0.0, 1e-12, "-", d1),
            check("momentum.rock", rock / r.impulseScale, 0.0, 1e-8, "-", d2)};
}

/// Water hammer: a wide slab at the jet's speed on a rigid plate; behind the shock p = rho0 Us v
/// with Us from the EOS (REFERENCE.md: 618 MPa at 40 MPa, 798 MPa at 60 MPa).
std::vector<CheckResult> verifyWaterHammer(const SceneDesc& scene) {
    std::vector<CheckResult> out;
    for (double mpa : {40.0, 60.0}) {
        const WaterHammerResult r = runWaterHammer(scene, mpa * 1e6, 4e-3, 3e-3);
        char d1[200], d2[160];
        std::snprintf(
            d1, sizeof d1,
            "mean pressure behind the shock within 0.8 mm of the axis, %.2f..%.2f us after impact; v = "
            "%.1f m/s, dx = %.2f mm, %zu particles",
            r.windowFrom * 1e6, r.windowTo * 1e6, r.speed, scene.water.particleSpacing * 1e3, r.particles);
        std::snprintf(d2, sizeof d2, "shock front speed up the column plus v, least squares over the window");
        const std::string name = "water-hammer." + std::to_string(int(mpa)) + "MPa";
        out.push_back(check(name + ".pressure", r.plateauPressure * 1e-6, r.expectedPressure * 1e-6,
                            0.05 * r.expectedPressure * 1e-6, "MPa", d1));
        out.push_back(check(name + ".shock_speed", r.shockSpeed, r.expectedShockSpeed,
                            0.02 * r.expectedShockSpeed, "m/s", d2));
    }
    return out;
}

} // namespace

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
        {"pick-evans", "pick alone at d = 5..20 mm: mean peak force in the Evans / Goktan & Gunes band, "
                       "depth exponent 1..2.2, specific energy 3..25 MJ/m^3 (about half an hour)"}};
    for (const auto& c : kPickStability)
        cases.push_back({c.name, std::string(c.what) + ": completes or is refused"});
    for (const auto& c : kJetStability)
        cases.push_back({c.name, std::string(c.what) + ": completes or is refused"});
    return cases;
}

std::vector<std::string> stabilityCases() {
    std::vector<std::string> names;
    for (const auto& c : kPickStability) names.push_back(c.name);
    for (const auto& c : kJetStability) names.push_back(c.name);
    return names;
}

std::vector<CheckResult> runVerification(const std::string& name, const SceneDesc& scene) {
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
    else if (name == "pick-evans")
        out = verifyPickEvans(scene);
    else if (const StabilityCase* c = findStability(name))
        out = verifyStability(scene, *c);
    else
        throw std::invalid_argument("unknown verification case '" + name + "'");
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    for (auto& r : out) r.wallSeconds = wall / double(out.size());
    return out;
}

} // namespace jetpick
