// The rock's checks: uniaxial compression and tension of a specimen, the P wave, the patch test.
#include "convert/FromScene.h"
#include "rock/RockModel.h"
#include "sim/Specimen.h"
#include "sim/VerificationChecks.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace jetpick::verify {
namespace {

void runToEnd(SpecimenTest& test) {
    while (!test.done()) test.step();
}

} // namespace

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

} // namespace jetpick::verify
