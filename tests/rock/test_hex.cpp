// The hexahedral cell: stiffness against closed forms, zero-energy modes, time step bound.
#include "rock/Hex.h"
#include "rock/RockModel.h"
#include "support/TestSupport.h"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <random>

using namespace jetpick;
using jetpick::test::box;
using jetpick::test::studyRock;

namespace {

Eigen::MatrixXd stiffness(const RockMaterial& m, const RockDynamics& d) {
    const auto k = cellStiffnessMatrix(m, d);
    return Eigen::Map<const Eigen::MatrixXd>(k.data(), 24, 24);
}
} // namespace

TEST_CASE("cell stiffness: symmetric, six rigid modes, hourglass eigenvalues in closed form", "[hex]") {
    const RockMaterial m = studyRock();
    RockDynamics d = test::studyDynamics();
    d.voxelSize = 0.5e-3;
    d.hourglassCoefficient = 0.1;
    const Eigen::MatrixXd K = stiffness(m, d);
    CHECK((K - K.transpose()).norm() < 1e-9 * K.norm());

    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(K);
    const Eigen::VectorXd ev = eig.eigenvalues();
    const double scale = ev.maxCoeff();
    int zero = 0;
    for (int i = 0; i < 24; ++i) zero += std::abs(ev(i)) < 1e-10 * scale ? 1 : 0;
    CHECK(zero == 6);

    // Each of the 12 hourglass modes (Gamma_k in each direction) is orthogonal to the constant
    // gradient, so its eigenvalue is k |Gamma|^2 = 8 k = c_hg (lambda + 2 mu) h.
    const double khg = d.hourglassCoefficient * m.pWaveModulus * d.voxelSize / 8.0;
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < 3; ++i) {
            Eigen::VectorXd u = Eigen::VectorXd::Zero(24);
            for (int a = 0; a < 8; ++a) u(3 * a + i) = hex::gamma(k, a);
            const Eigen::VectorXd f = K * u;
            CHECK((f - 8.0 * khg * u).norm() < 1e-9 * f.norm());
        }

    // Without hourglass control those 12 modes have zero energy: 18 zero eigenvalues.
    d.hourglassCoefficient = 0.0;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig0(stiffness(m, d));
    int zero0 = 0;
    for (int i = 0; i < 24; ++i) zero0 += std::abs(eig0.eigenvalues()(i)) < 1e-10 * scale ? 1 : 0;
    CHECK(zero0 == 18);
}

TEST_CASE("cell stiffness: uniaxial strain gives face forces sigma h^2 / 4", "[hex]") {
    const RockMaterial m = studyRock();
    RockDynamics d = test::studyDynamics();
    d.voxelSize = 0.5e-3;
    const Eigen::MatrixXd K = stiffness(m, d);
    // u_x = eps x on the cube [0, h]^3: nodes at x = h move by eps h.
    const double eps = 1e-4, h = d.voxelSize;
    Eigen::VectorXd u = Eigen::VectorXd::Zero(24);
    for (int a = 0; a < 8; ++a) u(3 * a) = eps * h * hex::offX(a);
    const Eigen::VectorXd f = K * u; // external force needed = -internal force
    const double sxx = m.pWaveModulus * eps, syy = m.lambda * eps;
    for (int a = 0; a < 8; ++a) {
        const double sign = hex::offX(a) ? 1.0 : -1.0;
        CHECK(f(3 * a) == Approx(sign * sxx * h * h / 4).epsilon(1e-12));
        // Lateral faces: the lateral stress lambda eps pulls on the y and z faces.
        const double sy = hex::offY(a) ? 1.0 : -1.0, sz = hex::offZ(a) ? 1.0 : -1.0;
        CHECK(f(3 * a + 1) == Approx(sy * syy * h * h / 4).epsilon(1e-12));
        CHECK(f(3 * a + 2) == Approx(sz * syy * h * h / 4).epsilon(1e-12));
    }
}

TEST_CASE("Irons time step bounds the assembled mesh's highest frequency", "[hex]") {
    // Power iteration on M^-1 K of a free 5x4x3 block, through the solver's own force gather.
    const RockMaterial m = studyRock();
    RockDynamics d = test::studyDynamics();
    d.voxelSize = 0.5e-3;
    d.bulkViscosity = 0.0;
    auto rock = buildRockModel(box(5, 4, 3), m, d);
    const size_t nn = rock->numNodes;
    std::mt19937 rng(3);
    Eigen::VectorXd x(3 * nn);
    for (Eigen::Index i = 0; i < x.size(); ++i) x(i) = double(rng() % 1000) / 1000.0 - 0.5;
    const double nodeShare = rock->cellMass / 8.0;
    double lambda = 0;
    for (int it = 0; it < 3000; ++it) {
        x.normalize();
        for (size_t n = 0; n < nn; ++n) {
            rock->ux[n] = x(3 * n);
            rock->uy[n] = x(3 * n + 1);
            rock->uz[n] = x(3 * n + 2);
        }
        // Stresses and hourglass forces of the displacement field, then the nodal forces.
        for (size_t n = 0; n < nn; ++n) {
            rock->vx[n] = rock->ux[n] / rock->dt;
            rock->vy[n] = rock->uy[n] / rock->dt;
            rock->vz[n] = rock->uz[n] / rock->dt;
            rock->ux[n] = rock->uy[n] = rock->uz[n] = 0;
        }
        for (size_t e = 0; e < rock->numCells; ++e) {
            rock->sxx[e] = rock->syy[e] = rock->szz[e] = rock->sxy[e] = rock->syz[e] = rock->sxz[e] = 0;
            rock->bulkStress[e] = 0;
            for (auto& q : rock->hourglass) q[e] = 0;
        }
        // One elastic step from zero stress: large material strengths keep it elastic.
        rock->material.kappa0 = rock->material.kappaResidual = 1e30;
        rock->material.tensileStrength = 1e30;
        rock->material.crackStrainFull = 1e30;
        rock->material.invCrackStrainFull = 1e-30;
        rockStep(*rock);
        Eigen::VectorXd y(3 * nn);
        for (size_t n = 0; n < nn; ++n) {
            double f[3];
            nodeInternalForce(*rock, n, f);
            const double mass = rock->nodeCellCount[n] * nodeShare;
            for (int i = 0; i < 3; ++i) y(3 * n + i) = -f[i] / mass;
        }
        // x was the displacement: y = M^-1 K x.
        Eigen::VectorXd xs(3 * nn);
        for (size_t n = 0; n < nn; ++n) {
            xs(3 * n) = rock->ux[n];
            xs(3 * n + 1) = rock->uy[n];
            xs(3 * n + 2) = rock->uz[n];
        }
        lambda = xs.dot(y) / xs.squaredNorm();
        x = y;
    }
    const double omegaMesh = std::sqrt(lambda);
    const double dtIrons = criticalTimeStep(m, d);
    CHECK(omegaMesh * dtIrons <= 2.0 * (1 + 1e-9));
    // and the bound is not wastefully loose
    CHECK(omegaMesh * dtIrons > 1.0);
}

TEST_CASE("explicit run at the chosen step stays bounded", "[hex]") {
    const RockMaterial m = studyRock();
    RockDynamics d = test::studyDynamics();
    d.voxelSize = 0.5e-3;
    d.timeStepSafety = 0.99;
    auto rock = buildRockModel(box(6, 6, 6), m, d);
    std::mt19937 rng(5);
    for (size_t n = 0; n < rock->numNodes; ++n) rock->vx[n] = 1e-3 * (double(rng() % 1000) / 1000.0 - 0.5);
    updateEnergy(*rock);
    const double e0 = rock->energy.kinetic;
    for (int s = 0; s < 5000; ++s) rockStep(*rock);
    updateEnergy(*rock);
    // A free elastic block with (dissipative) bulk viscosity: energy can only go down.
    CHECK(rock->energy.kinetic + rock->energy.internal <= e0 * (1 + 1e-6));
}
