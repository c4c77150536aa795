#include "rock/RockModel.h"

#include "rock/Hex.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace jetpick {
namespace {

constexpr size_t kBlock = 512; // cells or nodes per reduction block (and per OpenMP work item)
constexpr size_t kCellSums =
    6; // per block: dissipation, viscous work, erosions, hourglass, ahead work, returns

size_t numBlocks(size_t n) {
    return (n + kBlock - 1) / kBlock;
}

/// Read-only view of what the node gather needs.
struct GatherView {
    const uint32_t* nodeCells;
    const double *sxx, *syy, *szz, *sxy, *syz, *sxz;
    const float* bulk;
    const float* hg;
    double area; // h^2 / 4
};

GatherView gatherView(const RockModel& m) {
    return {m.topology.nodeCells.data(),
            m.sxx.data(),
            m.syy.data(),
            m.szz.data(),
            m.sxy.data(),
            m.syz.data(),
            m.sxz.data(),
            m.bulkStress.data(),
            m.hourglass.data(),
            0.25 * m.dynamics.voxel * m.dynamics.voxel};
}

/// Internal force on node n from its (up to) eight cells. Missing cells point at the zero dummy
/// cell, so the loop has no branch.
inline void gatherNode(const GatherView& g, size_t n, double& fx, double& fy, double& fz) {
    const uint32_t* cells = g.nodeCells + hex::kNodes * n;
    double tx = 0, ty = 0, tz = 0; // stress part, before the area factor
    // The hourglass part is summed in float, the precision the generalised forces are stored in.
    float hx = 0, hy = 0, hz = 0;
#pragma GCC unroll 8
    for (int s = 0; s < hex::kNodes; ++s) {
        const size_t e = cells[s];
        const int a = 7 - s; // this node's local index in cell e
        const double X = hex::xi(a), Y = hex::eta(a), Z = hex::zeta(a);
        const double q = g.bulk[e];
        const double sxy = g.sxy[e], syz = g.syz[e], sxz = g.sxz[e];
        tx += (g.sxx[e] + q) * X + sxy * Y + sxz * Z;
        ty += sxy * X + (g.syy[e] + q) * Y + syz * Z;
        tz += sxz * X + syz * Y + (g.szz[e] + q) * Z;
        const float* Q = g.hg + 12 * e;
        const float G0 = float(hex::gamma(0, a)), G1 = float(hex::gamma(1, a)), G2 = float(hex::gamma(2, a)),
                    G3 = float(hex::gamma(3, a));
        hx += G0 * Q[0] + G1 * Q[1] + G2 * Q[2] + G3 * Q[3];
        hy += G0 * Q[4] + G1 * Q[5] + G2 * Q[6] + G3 * Q[7];
        hz += G0 * Q[8] + G1 * Q[9] + G2 * Q[10] + G3 * Q[11];
    }
    fx = -g.area * tx - double(hx);
    fy = -g.area * ty - double(hy);
    fz = -g.area * tz - double(hz);
}

/// Elastic stiffness and viscous damping of one cell, probed from the same formulas as the
/// kernels: column j is minus the nodal force for a unit value of dof j.
void probeCell(const RockMaterial& mat, const RockDynamics& dyn, double hgStiffness, double viscousCoeff,
               Eigen::MatrixXd& K, Eigen::MatrixXd& C) {
    const double h = dyn.voxel;
    K.setZero(24, 24);
    C.setZero(24, 24);
    for (int j = 0; j < 24; ++j) {
        double u[8][3] = {};
        u[j / 3][j % 3] = 1.0;
        double L[3][3] = {}, H[3][4] = {};
        for (int a = 0; a < 8; ++a)
            for (int i = 0; i < 3; ++i) {
                L[i][0] += u[a][i] * hex::xi(a) / (4 * h);
                L[i][1] += u[a][i] * hex::eta(a) / (4 * h);
                L[i][2] += u[a][i] * hex::zeta(a) / (4 * h);
                for (int k = 0; k < 4; ++k) H[i][k] += u[a][i] * hex::gamma(k, a);
            }
        const double tr = L[0][0] + L[1][1] + L[2][2];
        double sig[3][3], visc[3][3];
        for (int i = 0; i < 3; ++i)
            for (int l = 0; l < 3; ++l) {
                const double eps = 0.5 * (L[i][l] + L[l][i]);
                sig[i][l] = 2 * mat.shear * eps + (i == l ? mat.lambda * tr : 0.0);
                visc[i][l] = i == l ? viscousCoeff * tr : 0.0;
            }
        for (int a = 0; a < 8; ++a) {
            const double s[3] = {hex::xi(a), hex::eta(a), hex::zeta(a)};
            for (int i = 0; i < 3; ++i) {
                double f = 0, fv = 0;
                for (int l = 0; l < 3; ++l) {
                    f -= 0.25 * h * h * sig[i][l] * s[l];
                    fv -= 0.25 * h * h * visc[i][l] * s[l];
                }
                for (int k = 0; k < 4; ++k) f -= hex::gamma(k, a) * hgStiffness * H[i][k];
                K(3 * a + i, j) = -f;
                C(3 * a + i, j) = -fv;
            }
        }
    }
}

double hourglassStiffness(const RockMaterial& mat, const RockDynamics& dyn) {
    return dyn.hourglassCoefficient * mat.pWaveModulus * dyn.voxel / 8.0;
}

double scaledDensity(const RockMaterial& mat, const RockDynamics& dyn) {
    return mat.density * dyn.massScaling;
}

[[noreturn]] void reportNonFinite(const RockModel& m) {
    std::ostringstream os;
    for (size_t n = 0; n < m.numNodes; ++n)
        if (!std::isfinite(m.vx[n] + m.vy[n] + m.vz[n] + m.ux[n] + m.uy[n] + m.uz[n])) {
            const Ijk& p = m.topology.nodeIjk[n];
            os << "rock: non-finite velocity or displacement at node " << n << " (voxel " << p.i << "," << p.j
               << "," << p.k << ")";
            throw NumericalError(os.str(), m.step, m.time);
        }
    for (size_t e = 0; e < m.numCells; ++e)
        if (!std::isfinite(m.sxx[e] + m.syy[e] + m.szz[e] + m.sxy[e] + m.syz[e] + m.sxz[e] +
                           m.plasticStrain[e] + m.crackStrain[e])) {
            const Ijk& p = m.topology.nodeIjk[m.topology.cellNodes[8 * e]];
            os << "rock: non-finite stress in cell " << e << " (voxel " << p.i << "," << p.j << "," << p.k
               << ")";
            throw NumericalError(os.str(), m.step, m.time);
        }
    os << "rock: non-finite energy sum";
    throw NumericalError(os.str(), m.step, m.time);
}

} // namespace

double EnergyAccount::balanceErrorRel() const {
    const double right = internal + kinetic + dissipated() + eroded;
    const double scale = std::max({std::abs(externalWork), std::abs(right), 1e-300});
    return std::abs(externalWork - right) / scale;
}

std::vector<double> cellStiffnessMatrix(const RockMaterial& material, const RockDynamics& dynamics) {
    Eigen::MatrixXd K, C;
    probeCell(material, dynamics, hourglassStiffness(material, dynamics), 0.0, K, C);
    return std::vector<double>(K.data(), K.data() + K.size());
}

namespace {
void timeStepBounds(const RockMaterial& mat, const RockDynamics& dyn, double& critical,
                    double& withViscosity) {
    const double rho = scaledDensity(mat, dyn);
    const double c = std::sqrt(mat.pWaveModulus / rho);
    const double viscous = dyn.bulkViscosity * rho * c * dyn.voxel;
    Eigen::MatrixXd K, C;
    probeCell(mat, dyn, hourglassStiffness(mat, dyn), viscous, K, C);
    const double me = rho * std::pow(dyn.voxel, 3) / 8.0;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigK(K, Eigen::EigenvaluesOnly);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigC(C, Eigen::EigenvaluesOnly);
    const double omega = std::sqrt(eigK.eigenvalues().maxCoeff() / me);
    critical = 2.0 / omega;
    // Largest damping ratio any mode can have relative to omega_max; central difference with
    // damping is stable for dt <= 2/omega (sqrt(1 + xi^2) - xi).
    const double xi = eigC.eigenvalues().maxCoeff() / (2.0 * me * omega);
    withViscosity = critical * (std::sqrt(1.0 + xi * xi) - xi);
}
} // namespace

double criticalTimeStep(const RockMaterial& material, const RockDynamics& dynamics) {
    double critical, viscous;
    timeStepBounds(material, dynamics, critical, viscous);
    return critical;
}

std::unique_ptr<RockModel> buildRockModel(const std::vector<Ijk>& cells, const RockMaterial& material,
                                          const RockDynamics& dynamics) {
    auto m = std::make_unique<RockModel>();
    m->material = material;
    m->dynamics = dynamics;
    m->index = std::make_unique<VoxelIndex>(cells, m->topology);
    m->numCells = m->topology.cellIjk.size();
    m->numNodes = m->topology.nodeIjk.size();

    const double rho = scaledDensity(material, dynamics);
    m->pWaveSpeed = std::sqrt(material.pWaveModulus / rho);
    m->cellMass = rho * std::pow(dynamics.voxel, 3);
    m->hourglassStiffness = hourglassStiffness(material, dynamics);
    double viscous;
    timeStepBounds(material, dynamics, m->criticalDt, viscous);
    m->dt = dynamics.timeStepSafety * viscous;

    const size_t nn = m->numNodes, nc = m->numCells + 1; // + the zero dummy cell
    int slot = 0;
    m->ux.assign(nn, slot++);
    m->uy.assign(nn, slot++);
    m->uz.assign(nn, slot++);
    m->vx.assign(nn, slot++);
    m->vy.assign(nn, slot++);
    m->vz.assign(nn, slot++);
    m->nodeCellCount.assign(nn, slot++);
    m->sxx.assign(nc, slot++);
    m->syy.assign(nc, slot++);
    m->szz.assign(nc, slot++);
    m->sxy.assign(nc, slot++);
    m->syz.assign(nc, slot++);
    m->sxz.assign(nc, slot++);
    m->plasticStrain.assign(nc, slot++);
    m->crackStrain.assign(nc, slot++);
    m->hourglass.assign(12 * nc, slot++);
    m->bulkStress.assign(nc, slot++);
    m->strength.assign(nc, slot++, 1.0f);
    m->status.assign(nc, slot++, static_cast<uint8_t>(CellStatus::Active));
    m->status[m->numCells] = static_cast<uint8_t>(CellStatus::Eroded);

    for (size_t n = 0; n < nn; ++n) {
        int count = 0;
        for (int s = 0; s < hex::kNodes; ++s) count += m->topology.nodeCells[8 * n + s] < m->numCells ? 1 : 0;
        m->nodeCellCount[n] = static_cast<uint8_t>(count);
    }
    const double nodeShare = m->cellMass / 8.0;
    m->invMassByCount[0] = 0.0;
    for (int c = 1; c <= 8; ++c) m->invMassByCount[c] = 1.0 / (c * nodeShare);

    m->cellBlockSums.assign(kCellSums * numBlocks(m->numCells), 0.0);
    m->nodeBlockSums.assign(numBlocks(m->numNodes), 0.0);
    return m;
}

void nodeInternalForce(const RockModel& m, size_t n, double f[3]) {
    gatherNode(gatherView(m), n, f[0], f[1], f[2]);
}

namespace {

void nodePhase(RockModel& m) {
    const GatherView g = gatherView(m);
    double *ux = m.ux.data(), *uy = m.uy.data(), *uz = m.uz.data();
    double *vx = m.vx.data(), *vy = m.vy.data(), *vz = m.vz.data();
    const uint8_t* count = m.nodeCellCount.data();
    const double* invMass = m.invMassByCount;
    const double dt = m.dt, nodeShare = m.cellMass / 8.0;
    const size_t nn = m.numNodes, nb = numBlocks(nn);
    double* blockSum = m.nodeBlockSums.data();

#pragma omp parallel for schedule(static)
    for (size_t b = 0; b < nb; ++b) {
        const size_t end = std::min(nn, (b + 1) * kBlock);
        // 2 x kinetic energy at the whole step, m v(n - 1/2) . v(n + 1/2): with the stored energy
        // at step n it is the energy leapfrog conserves exactly for a linear system. Also the
        // finiteness probe.
        double kinetic2 = 0;
        for (size_t n = b * kBlock; n < end; ++n) {
            double fx, fy, fz;
            gatherNode(g, n, fx, fy, fz);
            const double w = dt * invMass[count[n]];
            const double ox = vx[n], oy = vy[n], oz = vz[n];
            vx[n] = ox + w * fx;
            vy[n] = oy + w * fy;
            vz[n] = oz + w * fz;
            ux[n] += dt * vx[n];
            uy[n] += dt * vy[n];
            uz[n] += dt * vz[n];
            kinetic2 += count[n] * (ox * vx[n] + oy * vy[n] + oz * vz[n]);
        }
        blockSum[b] = 0.5 * nodeShare * kinetic2;
    }
}

/// Returns the change of the whole-step kinetic energy caused by the boundary conditions.
double boundaryPhase(RockModel& m) {
    const GatherView g = gatherView(m);
    double kineticFix = 0.0;
    const double dt = m.dt, nodeShare = m.cellMass / 8.0;
    double* u[3] = {m.ux.data(), m.uy.data(), m.uz.data()};
    double* v[3] = {m.vx.data(), m.vy.data(), m.vz.data()};
    for (VelocityBoundary& b : m.velocityBoundaries) {
        const double ramp = b.rampTime > 0 ? std::min((m.time + dt) / b.rampTime, 1.0) : 1.0;
        const double vNew = b.velocity * ramp;
        double reaction = 0.0, work = 0.0;
        for (uint32_t n : b.nodes) {
            const int c = m.nodeCellCount[n];
            if (c == 0) continue;
            double f[3];
            gatherNode(g, n, f[0], f[1], f[2]);
            const double mass = c * nodeShare;
            const double fi = f[b.component];
            double& vi = v[b.component][n];
            const double vOld = vi - dt * fi / mass;
            const double r = mass * (vNew - vOld) / dt - fi;
            u[b.component][n] += dt * (vNew - vi);
            kineticFix += c * nodeShare * 0.5 * vOld * (vNew - vi);
            vi = vNew;
            reaction += r;
            work += r * 0.5 * (vNew + vOld) * dt;
        }
        b.reaction = reaction;
        m.energy.externalWork += work;
    }
    double absorbed = 0.0;
    for (const Dashpot& d : m.dashpots) {
        const int c = m.nodeCellCount[d.node];
        if (c == 0) continue;
        double f[3];
        gatherNode(g, d.node, f[0], f[1], f[2]);
        const double mass = c * nodeShare;
        for (int i = 0; i < 3; ++i) {
            double& vi = v[i][d.node];
            const double vOld = vi - dt * f[i] / mass;
            const double a = 0.5 * d.c[i] * dt / mass;
            const double vNew = (vOld * (1.0 - a) + dt * f[i] / mass) / (1.0 + a);
            u[i][d.node] += dt * (vNew - vi);
            kineticFix += c * nodeShare * 0.5 * vOld * (vNew - vi);
            vi = vNew;
            const double vMid = 0.5 * (vOld + vNew);
            absorbed += d.c[i] * vMid * vMid * dt;
        }
    }
    m.energy.boundary += absorbed;
    return kineticFix;
}

void cellPhase(RockModel& m) {
    const double h = m.dynamics.voxel, dt = m.dt;
    const double gradScale = dt / (4.0 * h); // velocity sums -> strain increment
    const double volume = h * h * h;
    const double hgK = m.hourglassStiffness;
    const double viscous =
        m.dynamics.bulkViscosity * scaledDensity(m.material, m.dynamics) * m.pWaveSpeed * h;
    const double dtOverViscous = viscous > 0 ? dt / viscous : 0.0; // qOld is 0 when viscous is
    const RockMaterial& mat = m.material;
    const uint32_t* cellNodes = m.topology.cellNodes.data();
    const double *ux = m.ux.data(), *uy = m.uy.data(), *uz = m.uz.data();
    const double *vx = m.vx.data(), *vy = m.vy.data(), *vz = m.vz.data();
    double *sxx = m.sxx.data(), *syy = m.syy.data(), *szz = m.szz.data();
    double *sxy = m.sxy.data(), *syz = m.syz.data(), *sxz = m.sxz.data();
    double *epsP = m.plasticStrain.data(), *crack = m.crackStrain.data();
    float* hg = m.hourglass.data();
    float* bulk = m.bulkStress.data();
    const float* strength = m.strength.data();
    uint8_t* status = m.status.data();
    const size_t nc = m.numCells, nb = numBlocks(nc);
    double* blockSum = m.cellBlockSums.data();
    const double erodeCrack = mat.erosionDamage * mat.crackStrainFull;
    const double erodePlastic = mat.erosionPlasticStrain;

#pragma omp parallel for schedule(static)
    for (size_t b = 0; b < nb; ++b) {
        const size_t end = std::min(nc, (b + 1) * kBlock);
        double dissipated = 0, viscousWork = 0, erosions = 0, hgEnergy = 0, aheadWork = 0, returns = 0;
        for (size_t e = b * kBlock; e < end; ++e) {
            if (status[e] != static_cast<uint8_t>(CellStatus::Active)) continue;
            const uint32_t* nd = cellNodes + hex::kNodes * e;
            double L[3][3] = {}, H[3][4] = {};
#pragma GCC unroll 8
            for (int a = 0; a < hex::kNodes; ++a) {
                const size_t n = nd[a];
                const double X = hex::xi(a), Y = hex::eta(a), Z = hex::zeta(a);
                const double v[3] = {vx[n], vy[n], vz[n]};
                const double u[3] = {ux[n], uy[n], uz[n]};
                for (int i = 0; i < 3; ++i) {
                    L[i][0] += v[i] * X;
                    L[i][1] += v[i] * Y;
                    L[i][2] += v[i] * Z;
                    H[i][0] += u[i] * hex::gamma(0, a);
                    H[i][1] += u[i] * hex::gamma(1, a);
                    H[i][2] += u[i] * hex::gamma(2, a);
                    H[i][3] += u[i] * hex::gamma(3, a);
                }
            }
            float* Q = hg + 12 * e;
            // Hourglass energy 1/2 k H(n+1)^2, reported one step later as that of step n: with the
            // whole-step kinetic energy of the node phase it is what leapfrog conserves.
            for (int i = 0; i < 3; ++i)
                for (int k = 0; k < 4; ++k) {
                    hgEnergy += H[i][k] * H[i][k];
                    Q[4 * i + k] = static_cast<float>(hgK * H[i][k]);
                }

            Sym6 de;
            de.xx = gradScale * L[0][0];
            de.yy = gradScale * L[1][1];
            de.zz = gradScale * L[2][2];
            de.xy = 0.5 * gradScale * (L[0][1] + L[1][0]);
            de.yz = 0.5 * gradScale * (L[1][2] + L[2][1]);
            de.xz = 0.5 * gradScale * (L[0][2] + L[2][0]);
            const double trDe = de.xx + de.yy + de.zz;
            const double q = viscous * trDe / dt;
            // Work of the bulk viscous stress that acted in this step's node phase (set from the
            // previous rate) over the mean of the previous and the current rates: the same
            // quantity the node forces put into the kinetic energy.
            const double qOld = bulk[e];
            viscousWork += 0.5 * qOld * (qOld * dtOverViscous + trDe);
            bulk[e] = static_cast<float>(q);

            Sym6 s{sxx[e], syy[e], szz[e], sxy[e], syz[e], sxz[e]};
            const Sym6 old = s;
            const bool plastic = updateStress(mat, strength[e], de, s, epsP[e], crack[e]);
            sxx[e] = s.xx;
            syy[e] = s.yy;
            szz[e] = s.zz;
            sxy[e] = s.xy;
            syz[e] = s.yz;
            sxz[e] = s.xz;
            // This step's stress work, not yet seen by the node forces: elastic energy plus
            // dissipation at step n are those after this update minus this work.
            const double work =
                0.5 * ((old.xx + s.xx) * de.xx + (old.yy + s.yy) * de.yy + (old.zz + s.zz) * de.zz +
                       2.0 * ((old.xy + s.xy) * de.xy + (old.yz + s.yz) * de.yz + (old.xz + s.xz) * de.xz));
            aheadWork += work;
            if (plastic) {
                returns += 1;
                // Dissipation = stress work - change of stored elastic energy (exact for the
                // elastic part, so only computed when a return happened).
                dissipated += work - (elasticEnergyDensity(mat, s) - elasticEnergyDensity(mat, old));
                if (crack[e] >= erodeCrack || epsP[e] >= erodePlastic) {
                    status[e] = 2; // erosion pending, handled in erosionPhase
                    erosions += 1;
                }
            }
        }
        double* sums = blockSum + kCellSums * b;
        sums[0] = dissipated * volume;
        sums[1] = viscousWork * volume;
        sums[2] = erosions;
        sums[3] = 0.5 * hgK * hgEnergy;
        sums[4] = aheadWork * volume;
        sums[5] = returns;
    }
}

/// Returns the hourglass energy that left with the eroded cells.
double erosionPhase(RockModel& m) {
    double removedHourglass = 0.0;
    const size_t nb = numBlocks(m.numCells);
    const double nodeShare = m.cellMass / 8.0;
    const double volume = std::pow(m.dynamics.voxel, 3);
    for (size_t b = 0; b < nb; ++b) {
        if (m.cellBlockSums[kCellSums * b + 2] == 0.0) continue;
        const size_t end = std::min(m.numCells, (b + 1) * kBlock);
        for (size_t e = b * kBlock; e < end; ++e) {
            if (m.status[e] != 2) continue;
            const Sym6 s{m.sxx[e], m.syy[e], m.szz[e], m.sxy[e], m.syz[e], m.sxz[e]};
            double hgEnergy = 0.0;
            for (int i = 0; i < 12; ++i)
                hgEnergy += 0.5 * double(m.hourglass[12 * e + i]) * m.hourglass[12 * e + i];
            const double cellHourglass = m.hourglassStiffness > 0 ? hgEnergy / m.hourglassStiffness : 0.0;
            m.energy.eroded += elasticEnergyDensity(m.material, s) * volume + cellHourglass;
            removedHourglass += cellHourglass; // it left with the cell
            m.sxx[e] = m.syy[e] = m.szz[e] = m.sxy[e] = m.syz[e] = m.sxz[e] = 0.0;
            for (int i = 0; i < 12; ++i) m.hourglass[12 * e + i] = 0.0f;
            m.bulkStress[e] = 0.0f;
            m.status[e] = static_cast<uint8_t>(CellStatus::Eroded);
            ++m.erodedCells;
            for (int a = 0; a < hex::kNodes; ++a) {
                const size_t n = m.topology.cellNodes[8 * e + a];
                const double v2 = m.vx[n] * m.vx[n] + m.vy[n] * m.vy[n] + m.vz[n] * m.vz[n];
                m.energy.eroded += 0.5 * nodeShare * v2; // momentum leaves with the mass
                if (--m.nodeCellCount[n] == 0) {
                    m.vx[n] = m.vy[n] = m.vz[n] = 0.0;
                    ++m.removedNodes;
                }
            }
        }
    }
    return removedHourglass;
}

} // namespace

void rockStep(RockModel& m) {
    nodePhase(m);
    const double kineticFix = boundaryPhase(m);
    cellPhase(m);
    const double removedHourglass = erosionPhase(m);
    m.time += m.dt;
    ++m.step;

    double kinetic = 0, dissipated = 0, viscous = 0, hourglass = 0, ahead = 0;
    for (double s : m.nodeBlockSums) kinetic += s;
    const size_t nb = numBlocks(m.numCells);
    for (size_t b = 0; b < nb; ++b) {
        const double* sums = m.cellBlockSums.data() + kCellSums * b;
        dissipated += sums[0];
        viscous += sums[1];
        hourglass += sums[3];
        ahead += sums[4];
        m.plasticReturns += static_cast<size_t>(sums[5]);
    }
    m.hourglassEnergy = m.hourglassEnergyAhead;
    m.hourglassEnergyAhead = hourglass - removedHourglass;
    m.aheadWork = ahead;
    if (!std::isfinite(kinetic + dissipated + viscous + hourglass + ahead + m.energy.externalWork))
        reportNonFinite(m);
    m.energy.plasticCrack += dissipated;
    m.energy.viscous += viscous;
    m.energy.kinetic = kinetic + kineticFix;
}

void updateEnergy(RockModel& m) {
    const double volume = std::pow(m.dynamics.voxel, 3), nodeShare = m.cellMass / 8.0;
    const size_t nc = m.numCells, nn = m.numNodes;
    std::vector<double> cellSum(numBlocks(nc), 0.0);
#pragma omp parallel for schedule(static)
    for (size_t b = 0; b < cellSum.size(); ++b) {
        double sum = 0;
        for (size_t e = b * kBlock; e < std::min(nc, (b + 1) * kBlock); ++e) {
            if (m.status[e] != static_cast<uint8_t>(CellStatus::Active)) continue;
            const Sym6 s{m.sxx[e], m.syy[e], m.szz[e], m.sxy[e], m.syz[e], m.sxz[e]};
            sum += elasticEnergyDensity(m.material, s) * volume;
        }
        cellSum[b] = sum;
    }
    // Stored energy at the whole step of the kinetic energy: elastic energy of the newest stresses
    // less the half step of work the node forces have not yet done, plus the hourglass energy.
    m.energy.internal = m.hourglassEnergy - m.aheadWork;
    for (double s : cellSum) m.energy.internal += s;
    // After a step the kinetic energy is the whole-step value rockStep() left; before the first
    // step there is only the initial half-step velocity.
    if (m.step == 0) {
        double kinetic2 = 0;
        for (size_t n = 0; n < nn; ++n)
            kinetic2 += m.nodeCellCount[n] * (m.vx[n] * m.vx[n] + m.vy[n] * m.vy[n] + m.vz[n] * m.vz[n]);
        m.energy.kinetic = 0.5 * nodeShare * kinetic2;
    }
}

CellFields cellFields(const RockModel& m) {
    CellFields f;
    const size_t nc = m.numCells;
    f.damage.resize(nc);
    f.vonMises.resize(nc);
    f.pressure.resize(nc);
    f.plasticStrain.resize(nc);
    f.eroded.resize(nc);
    for (size_t e = 0; e < nc; ++e) {
        const Sym6 s{m.sxx[e], m.syy[e], m.szz[e], m.sxy[e], m.syz[e], m.sxz[e]};
        const bool eroded = m.status[e] != static_cast<uint8_t>(CellStatus::Active);
        f.eroded[e] = eroded ? 1 : 0;
        f.damage[e] =
            eroded ? 1.0f : static_cast<float>(damage(m.material, m.plasticStrain[e], m.crackStrain[e]));
        f.vonMises[e] = static_cast<float>(std::sqrt(3.0) * sqrtJ2(s));
        f.pressure[e] = static_cast<float>(-trace(s) / 3.0);
        f.plasticStrain[e] = static_cast<float>(m.plasticStrain[e]);
    }
    return f;
}

void principalStressRange(const RockModel& m, double& maxTensile, double& maxCompressive) {
    const size_t nc = m.numCells, nb = numBlocks(nc);
    std::vector<double> hi(nb, 0.0), lo(nb, 0.0);
#pragma omp parallel for schedule(static)
    for (size_t b = 0; b < nb; ++b) {
        double bh = 0, bl = 0;
        for (size_t e = b * kBlock; e < std::min(nc, (b + 1) * kBlock); ++e) {
            if (m.status[e] != static_cast<uint8_t>(CellStatus::Active)) continue;
            const Sym6 s{m.sxx[e], m.syy[e], m.szz[e], m.sxy[e], m.syz[e], m.sxz[e]};
            Eigen::Vector3d val;
            Eigen::Matrix3d vec;
            principal(s, val, vec);
            bh = std::max(bh, val(2));
            bl = std::min(bl, val(0));
        }
        hi[b] = bh;
        lo[b] = bl;
    }
    maxTensile = 0;
    maxCompressive = 0;
    for (size_t b = 0; b < nb; ++b) {
        maxTensile = std::max(maxTensile, hi[b]);
        maxCompressive = std::min(maxCompressive, lo[b]);
    }
}

size_t rockMemoryBytes(const RockModel& m) {
    size_t bytes = m.ux.bytes() + m.uy.bytes() + m.uz.bytes() + m.vx.bytes() + m.vy.bytes() + m.vz.bytes() +
                   m.nodeCellCount.bytes();
    bytes += m.sxx.bytes() + m.syy.bytes() + m.szz.bytes() + m.sxy.bytes() + m.syz.bytes() + m.sxz.bytes();
    bytes += m.plasticStrain.bytes() + m.crackStrain.bytes() + m.hourglass.bytes() + m.bulkStress.bytes() +
             m.strength.bytes() + m.status.bytes();
    bytes += m.topology.cellIjk.capacity() * sizeof(Ijk) + m.topology.nodeIjk.capacity() * sizeof(Ijk);
    bytes += (m.topology.cellNodes.capacity() + m.topology.nodeCells.capacity()) * sizeof(uint32_t);
    bytes += (m.cellBlockSums.capacity() + m.nodeBlockSums.capacity()) * sizeof(double);
    bytes += m.index->memoryBytes();
    return bytes;
}

} // namespace jetpick
