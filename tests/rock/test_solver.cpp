// The explicit rock solver: thread independence, energy balance, erosion, boundaries, health checks.
#include "rock/Hex.h"
#include "rock/RockModel.h"
#include "sim/Specimen.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <omp.h>
#include <random>

using namespace jetpick;
using jetpick::test::box;
using jetpick::test::studyRock;

namespace {

/// A block driven hard enough that cells go plastic, crack and erode (about 750 of its 5760 cells in
/// 400 steps: the booking of an eroded cell's kinetic energy at its half-step velocity costs about
/// 4e-7 of the work per erosion, so a block that cracks apart whole would test that instead).
std::unique_ptr<RockModel> violentBlock() {
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel(box(20, 18, 16), studyRock(), d);
    std::mt19937 rng(11);
    for (size_t n = 0; n < m->numNodes; ++n) {
        m->vx[n] = (double(rng() % 2001) - 1000.0) * 6e-3;
        m->vy[n] = (double(rng() % 2001) - 1000.0) * 6e-3;
        m->vz[n] = (double(rng() % 2001) - 1000.0) * 6e-3;
    }
    VelocityBoundary punch{"punch", {}, 2, -3.0, 0.0, 0.0};
    for (size_t n = 0; n < m->numNodes; ++n) {
        const Ijk& p = m->topology.nodeIjk[n];
        if (p.k == 16 && p.i > 5 && p.i < 12 && p.j > 5 && p.j < 12) punch.nodes.push_back(uint32_t(n));
    }
    m->velocityBoundaries = {punch};
    return m;
}

template <class T>
bool sameBits(const PaddedArray<T>& a, const PaddedArray<T>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.bytes()) == 0;
}

} // namespace

TEST_CASE("one and two threads give bit-identical states", "[solver][threads]") {
    const int saved = omp_get_max_threads();
    auto run = [](int threads) {
        omp_set_num_threads(threads);
        auto m = violentBlock();
        for (int s = 0; s < 400; ++s) rockStep(*m);
        updateEnergy(*m);
        return m;
    };
    auto a = run(1);
    auto b = run(2);
    omp_set_num_threads(saved);
    REQUIRE(a->erodedCells > 0);         // the run exercised erosion...
    REQUIRE(a->energy.plasticCrack > 0); // ...and the plastic returns
    CHECK(a->erodedCells == b->erodedCells);
    CHECK(sameBits(a->ux, b->ux));
    CHECK(sameBits(a->vz, b->vz));
    CHECK(sameBits(a->sxx, b->sxx));
    CHECK(sameBits(a->sxz, b->sxz));
    CHECK(sameBits(a->crackStrain, b->crackStrain));
    CHECK(sameBits(a->plasticStrain, b->plasticStrain));
    for (int i = 0; i < 12; ++i) CHECK(sameBits(a->hourglass[i], b->hourglass[i]));
    CHECK(a->energy.internal == b->energy.internal);
    CHECK(a->energy.plasticCrack == b->energy.plasticCrack);
    CHECK(a->energy.externalWork == b->energy.externalWork);
}

TEST_CASE("energy balance holds through plasticity, cracking and erosion", "[solver][energy]") {
    auto m = violentBlock();
    updateEnergy(*m);
    const double initialKinetic = m->energy.kinetic;
    for (int s = 0; s < 400; ++s) rockStep(*m);
    updateEnergy(*m);
    REQUIRE(m->erodedCells > 0);
    // The block started with kinetic energy: it enters the balance as work done before t = 0.
    EnergyAccount e = m->energy;
    e.externalWork += initialKinetic;
    CHECK(e.balanceErrorRel() < 1e-3);
    CHECK(e.eroded > 0);
}

TEST_CASE("compression specimen: energy balance and the UCS", "[solver][energy]") {
    SpecimenDesc spec;
    RockDesc rock;
    rock.voxelSize = 1e-3;
    SpecimenTest test(spec, rock);
    while (!test.done()) test.step();
    updateEnergy(test.rock());
    CHECK(test.rock().energy.balanceErrorRel() < 1e-3);
    CHECK(test.peakStress() == Approx(rock.ucs).epsilon(0.03));
}

TEST_CASE("erosion removes the cell and its orphaned nodes", "[solver][erosion]") {
    // A lone cell pulled apart along x erodes once its crack opens; all eight nodes go with it.
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel({{0, 0, 0}}, studyRock(), d);
    VelocityBoundary left{"left", {}, 0, -0.5, 0.0, 0.0}, right{"right", {}, 0, 0.5, 0.0, 0.0};
    for (size_t n = 0; n < m->numNodes; ++n)
        (m->topology.nodeIjk[n].i == 0 ? left : right).nodes.push_back(uint32_t(n));
    m->velocityBoundaries = {left, right};
    for (int s = 0; s < 200000 && m->erodedCells == 0; ++s) rockStep(*m);
    REQUIRE(m->erodedCells == 1);
    CHECK(m->removedNodes == 8);
    for (size_t n = 0; n < m->numNodes; ++n) {
        CHECK(m->nodeCellCount[n] == 0);
        CHECK(m->vx[n] == 0.0);
    }
    CHECK(m->status[0] == uint8_t(CellStatus::Eroded));
    CHECK(m->sxx[0] == 0.0);
    // Stepping on with nothing left is harmless.
    for (int s = 0; s < 10; ++s) rockStep(*m);
    updateEnergy(*m);
    CHECK(m->energy.internal == 0.0);
    CHECK(m->energy.kinetic == 0.0);
}

TEST_CASE("a cracked cell erodes at its crack strain threshold, or at full damage without one",
          "[solver][erosion]") {
    // The lone cell pulled apart at 1 m/s: the elongation at erosion over the cell edge is the
    // crack strain at erosion plus the elastic strain at the tensile strength (sigma_t / E).
    auto strainAtErosion = [](double threshold) {
        RockDynamics d = test::studyDynamics();
        d.voxelSize = 0.5e-3; // the cell edge studyRock()'s crack band is for
        auto m = buildRockModel({{0, 0, 0}}, studyRock(d.voxelSize), d);
        m->material.erosionCrackStrain = threshold;
        VelocityBoundary left{"left", {}, 0, -0.5, 0.0, 0.0}, right{"right", {}, 0, 0.5, 0.0, 0.0};
        for (size_t n = 0; n < m->numNodes; ++n)
            (m->topology.nodeIjk[n].i == 0 ? left : right).nodes.push_back(uint32_t(n));
        m->velocityBoundaries = {left, right};
        double t = 0;
        for (int s = 0; s < 400000 && m->erodedCells == 0; ++s) {
            rockStep(*m);
            t += m->dt;
        }
        REQUIRE(m->erodedCells == 1);
        return std::pair{t * 1.0 / d.voxelSize, m->material.crackStrainFull};
    };
    const RockMaterial mat = studyRock();
    const double elastic = mat.tensileStrength / mat.youngs;
    const auto [atDamage, full] = strainAtErosion(0.0);
    CHECK(atDamage - elastic == Approx(mat.erosionDamage * full).epsilon(0.05));
    const auto [atThreshold, full2] = strainAtErosion(5.0 * full);
    CHECK(atThreshold - elastic == Approx(5.0 * full2).epsilon(0.05));
    // A threshold below full damage changes nothing: the damage criterion comes first.
    const auto [below, full3] = strainAtErosion(0.1 * full);
    CHECK(below == Approx(atDamage).epsilon(1e-9));
}

TEST_CASE("dashpot boundary absorbs a plane P wave", "[solver][boundary]") {
    // A laterally constrained bar, driven for a short pulse at x = 0, with a Lysmer dashpot
    // rho c_p A at the far end: the wave leaves and almost nothing comes back.
    const RockMaterial mat = studyRock();
    RockDynamics d = test::studyDynamics();
    const int nx = 160;
    auto m = buildRockModel(box(nx, 1, 1), mat, d);
    VelocityBoundary drive{"drive", {}, 0, 0.05, 0.0, 0.0}, ry{"ry", {}, 1, 0.0, 0.0, 0.0},
        rz{"rz", {}, 2, 0.0, 0.0, 0.0};
    const double c = std::sqrt(mat.pWaveModulus / mat.density);
    const double area = d.voxelSize * d.voxelSize / 4.0; // each of the 4 end nodes carries a quarter face
    for (size_t n = 0; n < m->numNodes; ++n) {
        const Ijk& p = m->topology.nodeIjk[n];
        ry.nodes.push_back(uint32_t(n));
        rz.nodes.push_back(uint32_t(n));
        if (p.i == 0) drive.nodes.push_back(uint32_t(n));
        if (p.i == nx) m->dashpots.push_back({uint32_t(n), {mat.density * c * area, 0.0, 0.0}});
    }
    m->velocityBoundaries = {drive, ry, rz};
    const double pulse = 20 * d.voxelSize / c;
    while (m->time < pulse) rockStep(*m);
    m->velocityBoundaries[0].velocity = 0.0; // the driven end now holds still
    updateEnergy(*m);
    const double injected = m->energy.externalWork;
    while (m->time < pulse + 1.6 * nx * d.voxelSize / c) rockStep(*m);
    updateEnergy(*m);
    // Energy left in the bar after the wave has reached the far end: the reflection.
    const double left = m->energy.internal + m->energy.kinetic;
    INFO("injected " << injected << " left " << left << " absorbed " << m->energy.boundary << " viscous "
                     << m->energy.viscous);
    CHECK(left < 0.01 * injected);
    // What the bulk viscosity did not take on the way, the dashpot absorbed.
    CHECK(m->energy.boundary + m->energy.viscous > 0.99 * injected);
}

TEST_CASE("non-finite state is reported with step and place", "[solver][health]") {
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel(box(4, 4, 4), studyRock(), d);
    rockStep(*m);
    m->vy[7] = std::nan("");
    try {
        rockStep(*m);
        FAIL("expected a NumericalError");
    } catch (const NumericalError& e) {
        CHECK(e.step == 2); // the second step is the one that met the NaN
        CHECK(std::string(e.what()).find("node") != std::string::npos);
        CHECK(std::string(e.what()).find("voxel") != std::string::npos);
    }
}

TEST_CASE("sparse topology: tables agree with the voxel index", "[solver][topology]") {
    std::vector<Ijk> cells = {{0, 0, 0}, {1, 0, 0}, {5, 5, 5}, {-3, 2, 1}, {1, 0, 0}};
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel(cells, studyRock(), d);
    CHECK(m->numCells == 4); // duplicates merge
    CHECK(m->numNodes == 12 + 8 + 8);
    for (size_t e = 0; e < m->numCells; ++e) {
        CHECK(m->index->cellIndex(m->topology.cellIjk[e]) == e);
        for (int a = 0; a < 8; ++a) {
            const uint32_t n = m->topology.cellNodes[8 * e + a];
            const Ijk& c = m->topology.cellIjk[e];
            const Ijk& p = m->topology.nodeIjk[n];
            CHECK(p.i == c.i + (a & 1));
            CHECK(p.j == c.j + ((a >> 1) & 1));
            CHECK(p.k == c.k + ((a >> 2) & 1));
            CHECK(m->topology.nodeCells[8 * n + (7 - a)] == e);
        }
    }
    CHECK(m->index->cellIndex({9, 9, 9}) == kNoIndex);
    CHECK(m->index->nodeIndex({2, 1, 1}) != kNoIndex);
}

namespace {
/// A block with holes, a step and columns of every length, so that the column runs, node segments
/// and loose nodes of the solver all appear, with runs longer and shorter than a vector of lanes.
std::vector<Ijk> raggedCells() {
    std::mt19937 rng(5);
    std::vector<Ijk> cells;
    for (int i = 0; i < 9; ++i)
        for (int j = 0; j < 7; ++j)
            for (int k = 0; k < 23; ++k) {
                const bool hole = rng() % 9 == 0;
                const bool step = i > 5 && k > 11;
                if (!hole && !step) cells.push_back({i, j, k});
            }
    return cells;
}
} // namespace

TEST_CASE("column runs and node segments cover the topology exactly", "[solver][topology]") {
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel(raggedCells(), studyRock(), d);
    const RockTopology& t = m->topology;
    // Every cell in exactly one run, in order; a run's nodes are the cells' corners.
    size_t next = 0;
    for (const CellRun& run : t.cellRuns) {
        CHECK(run.first == next);
        for (uint32_t r = 0; r < run.length; ++r) {
            const size_t e = run.first + r;
            for (int a = 0; a < 8; ++a)
                CHECK(t.cellNodes[8 * e + a] == run.nodeBase[a & 3] + r + uint32_t(a >> 2));
        }
        next += run.length;
    }
    CHECK(next == m->numCells);
    // Every node once, in a segment or loose; a segment's column bases match the node's cells.
    std::vector<int> seen(m->numNodes, 0);
    size_t padReads = 0, indexed = 0, halfIndexed = 0;
    next = 0;
    for (const NodeSegment& seg : t.nodeSegments) {
        CHECK(seg.first == next);
        next += seg.length;
        if (seg.indexed) {
            CHECK(seg.length == 1);
            ++seen[seg.first];
            ++indexed;
            // The layers it reads hold every cell it has.
            for (int slot = 0; slot < 8; ++slot)
                if (!(seg.layers & (slot < 4 ? 1 : 2)))
                    CHECK(t.nodeCells[8 * seg.first + slot] == m->numCells);
            CHECK(seg.layers != 0);
            if (seg.layers != 3) ++halfIndexed;
            continue;
        }
        for (uint32_t r = 0; r < seg.length; ++r) {
            const size_t n = seg.first + r;
            ++seen[n];
            for (int c = 0; c < 4; ++c) {
                const uint32_t below = t.nodeCells[8 * n + c], above = t.nodeCells[8 * n + c + 4];
                if (below == m->numCells) {
                    CHECK(above == m->numCells);
                    CHECK(seg.cellBase[c] + r + 1 < m->numCells + t.numPadCells);
                    CHECK(seg.cellBase[c] > m->numCells - 1);
                    ++padReads;
                } else {
                    CHECK(below == seg.cellBase[c] + r);
                    CHECK(above == seg.cellBase[c] + r + 1);
                }
            }
        }
    }
    CHECK(next == m->numNodes);
    for (int s : seen) CHECK(s == 1);
    CHECK(indexed > 0);
    CHECK(halfIndexed > 0);
    CHECK(padReads > 0);
}

TEST_CASE("the vectorised node phase gives the index-table forces", "[solver][topology]") {
    RockDynamics d = test::studyDynamics();
    auto m = buildRockModel(raggedCells(), studyRock(), d);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> stress(-5e6, 5e6);
    std::uniform_real_distribution<float> force(-50.0f, 50.0f);
    for (size_t e = 0; e < m->numCells; ++e) {
        m->sxx[e] = stress(rng);
        m->syy[e] = stress(rng);
        m->szz[e] = stress(rng);
        m->sxy[e] = stress(rng);
        m->syz[e] = stress(rng);
        m->sxz[e] = stress(rng);
        m->bulkStress[e] = static_cast<float>(stress(rng) * 0.01);
        for (auto& q : m->hourglass) q[e] = force(rng);
    }
    std::vector<double> expected(3 * m->numNodes);
    for (size_t n = 0; n < m->numNodes; ++n) nodeInternalForce(*m, n, &expected[3 * n]);
    // The node masses the node phase used: the cell phase may erode a cell these stresses crack
    // through, after the velocities were set.
    std::vector<int> cellsAtNode(m->numNodes);
    for (size_t n = 0; n < m->numNodes; ++n) cellsAtNode[n] = m->nodeCellCount[n];
    rockStep(*m); // from rest: v = dt f / m
    const double nodeShare = m->cellMass / 8.0;
    double worst = 0;
    for (size_t n = 0; n < m->numNodes; ++n) {
        if (m->nodeCellCount[n] == 0) continue; // removed with an eroded cell (its velocity zeroed)
        const double mass = cellsAtNode[n] * nodeShare;
        const double v[3] = {m->vx[n], m->vy[n], m->vz[n]};
        for (int i = 0; i < 3; ++i) {
            const double f = v[i] * mass / m->dt;
            worst = std::max(worst, std::abs(f - expected[3 * n + i]) / (5e6 * 0.25e-6 + 200.0));
        }
    }
    CHECK(worst < 1e-12);
}

TEST_CASE("the vectorised cell phase gives each cell its elastic stress increment", "[solver][topology]") {
    // From zero stress and random small node velocities (no force, so the node phase keeps them):
    // every cell's stress after one step is lambda tr(de) I + 2 G de, with de = sym(grad v) dt from
    // its eight nodes at the centre, dN_a/dx = (xi_a, eta_a, zeta_a) / (4 h). The ragged block has
    // runs of every length, so the lanes' masked remainders are covered.
    RockDynamics d = test::studyDynamics();
    d.bulkViscosity = 0.0;
    const RockMaterial mat = studyRock();
    auto m = buildRockModel(raggedCells(), mat, d);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> speed(-1e-3, 1e-3);
    for (size_t n = 0; n < m->numNodes; ++n) {
        m->vx[n] = speed(rng);
        m->vy[n] = speed(rng);
        m->vz[n] = speed(rng);
    }
    const std::vector<double> vx(m->vx.data(), m->vx.data() + m->numNodes),
        vy(m->vy.data(), m->vy.data() + m->numNodes), vz(m->vz.data(), m->vz.data() + m->numNodes);
    rockStep(*m);
    const double h = d.voxelSize, dt = m->dt;
    double worst = 0, scale = 0;
    for (size_t e = 0; e < m->numCells; ++e) {
        double L[3][3] = {};
        for (int a = 0; a < 8; ++a) {
            const size_t n = m->topology.cellNodes[8 * e + size_t(a)];
            const double v[3] = {vx[n], vy[n], vz[n]}, g[3] = {hex::xi(a), hex::eta(a), hex::zeta(a)};
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) L[i][j] += v[i] * g[j] / (4.0 * h);
        }
        double de[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j) de[i][j] = 0.5 * (L[i][j] + L[j][i]) * dt;
        const double tr = de[0][0] + de[1][1] + de[2][2];
        const double expect[6] = {mat.lambda * tr + 2 * mat.shear * de[0][0],
                                  mat.lambda * tr + 2 * mat.shear * de[1][1],
                                  mat.lambda * tr + 2 * mat.shear * de[2][2],
                                  2 * mat.shear * de[0][1],
                                  2 * mat.shear * de[1][2],
                                  2 * mat.shear * de[0][2]};
        const double got[6] = {m->sxx[e], m->syy[e], m->szz[e], m->sxy[e], m->syz[e], m->sxz[e]};
        for (int c = 0; c < 6; ++c) {
            worst = std::max(worst, std::abs(got[c] - expect[c]));
            scale = std::max(scale, std::abs(expect[c]));
        }
    }
    REQUIRE(scale > 0);
    CHECK(worst < 1e-9 * scale);
    CHECK(m->plasticReturns == 0); // the velocities are small: every cell stays elastic
}

TEST_CASE("rebuilding the rock carries its state and closes the energy balance", "[solver][energy][window]") {
    auto stepped = [] {
        auto m = violentBlock();
        updateEnergy(*m);
        return m;
    };
    auto a = stepped();
    const double initialKinetic = a->energy.kinetic;
    for (int s = 0; s < 150; ++s) rockStep(*a);
    // Identity: same cells, the next steps are the same.
    std::vector<Ijk> live;
    for (size_t e = 0; e < a->numCells; ++e)
        if (a->status[e] == uint8_t(CellStatus::Active)) live.push_back(a->topology.cellIjk[e]);
    auto b = rebuildRockModel(*a, live);
    b->velocityBoundaries = a->velocityBoundaries;
    for (auto& vb : b->velocityBoundaries)
        for (auto& n : vb.nodes) n = b->index->nodeIndex(a->topology.nodeIjk[n]);
    b->dt = a->dt;
    // Drop the cells with i < 4: their energy is frozen, the balance still closes.
    std::vector<Ijk> fewer;
    for (const Ijk& c : live)
        if (c.i >= 4) fewer.push_back(c);
    auto c = rebuildRockModel(*b, fewer);
    c->dt = b->dt;
    for (int s = 0; s < 150; ++s) {
        rockStep(*c);
    }
    updateEnergy(*c);
    EnergyAccount e = c->energy;
    e.externalWork += initialKinetic;
    CHECK(c->energy.frozen > 0);
    CHECK(e.balanceErrorRel() < 2e-3);
    updateEnergy(*b);
    EnergyAccount eb = b->energy;
    eb.externalWork += initialKinetic;
    CHECK(eb.balanceErrorRel() < 2e-3);
}

TEST_CASE("cells a rebuild adds beside a twisted face start without hourglass forces",
          "[solver][window][energy]") {
    // An elastic block twisted by its initial velocities, v_x ~ (y - yc)(z - zc): each cell's
    // share of the field is linear plus an hourglass mode, so the block's face at i = 4 ends up
    // with a displacement twisted across it. The window then grows two cells ahead of that face;
    // their new nodes take the face's displacements (constant along x), which hold the same
    // twist. Hourglass forces from total displacements would start the new cells with the energy
    // of that twist, and the account would gain it from nothing; in rate form they start at zero,
    // and the balance closes to the time integration's error.
    RockDynamics d = test::studyDynamics();
    RockMaterial mat = studyRock();
    mat.kappa0 = mat.kappaResidual = 1e30; // elastic: all energy stays stored or kinetic
    mat.tensileStrength = 1e30;
    mat.crackStrainFull = 1e30;
    mat.invCrackStrainFull = 1e-30;
    const int nx = 4, ny = 6, nz = 6;
    auto a = buildRockModel(box(nx, ny, nz), mat, d);
    for (size_t n = 0; n < a->numNodes; ++n) {
        const Ijk& p = a->topology.nodeIjk[n];
        a->vx[n] = 2.0 * (p.j - 0.5 * ny) * (p.k - 0.5 * nz) / (0.25 * ny * nz);
    }
    updateEnergy(*a);
    const double initialKinetic = a->energy.kinetic;
    for (int s = 0; s < 200; ++s) rockStep(*a);
    std::vector<Ijk> cells = box(nx + 2, ny, nz);
    auto b = rebuildRockModel(*a, cells);
    b->dt = a->dt;
    // The new cells' nodes hold a twist: sum_a Gamma(a) u_a is not zero in them.
    double twist = 0;
    for (size_t e = 0; e < b->numCells; ++e) {
        if (b->topology.cellIjk[e].i < nx) continue;
        double H = 0;
        for (int q = 0; q < 8; ++q) H += hex::gamma(0, q) * b->ux[b->topology.cellNodes[8 * e + size_t(q)]];
        twist = std::max(twist, std::abs(H));
    }
    REQUIRE(twist > 1e-6 * d.voxelSize); // far above round-off
    for (int s = 0; s < 200; ++s) rockStep(*b);
    updateEnergy(*b);
    EnergyAccount e = b->energy;
    e.externalWork += initialKinetic;
    REQUIRE(b->plasticReturns == 0);
    CHECK(e.balanceErrorRel() < 1e-3);
}

TEST_CASE("a rebuilt rock's new cells start unstrained, also beside an eroded gap", "[solver][window]") {
    // Two rows of cells along x (j = 0, 1), one cell high. In row j = 0 the cells i = 0..2 have
    // eroded, and i = 3..5 beyond them are a fragment moved by half a cell; row j = 1 is intact and
    // at rest. New cells at i = -2, -1 in both rows: a row of new nodes whose first old node is a
    // removed one starts at rest. Reaching across the gap to the fragment would give the new cells
    // of row j = 0 a strain of order one against those of row j = 1.
    RockDynamics d = test::studyDynamics();
    d.voxelSize = 0.5e-3;
    const double h = d.voxelSize;
    auto a = buildRockModel(box(6, 2, 1), studyRock(h), d);
    for (size_t e = 0; e < a->numCells; ++e) {
        const Ijk& c = a->topology.cellIjk[e];
        if (c.j != 0 || c.i > 2) continue;
        a->status[e] = uint8_t(CellStatus::Eroded);
        for (int k = 0; k < 8; ++k) --a->nodeCellCount[a->topology.cellNodes[8 * e + size_t(k)]];
    }
    // The fragment's nodes that row j = 1 does not share (the plane j = 0).
    for (size_t n = 0; n < a->numNodes; ++n) {
        const Ijk& p = a->topology.nodeIjk[n];
        if (p.j == 0 && p.i >= 3) a->ux[n] = 0.5 * h;
    }
    std::vector<Ijk> cells;
    for (size_t e = 0; e < a->numCells; ++e)
        if (a->status[e] == uint8_t(CellStatus::Active)) cells.push_back(a->topology.cellIjk[e]);
    for (int j = 0; j < 2; ++j)
        for (int i = -2; i < 0; ++i) cells.push_back({i, j, 0});
    auto b = rebuildRockModel(*a, cells);
    double worst = 0;
    for (size_t e = 0; e < b->numCells; ++e) {
        if (b->topology.cellIjk[e].i >= 0) continue;
        double lo = 1e300, hi = -1e300;
        for (int k = 0; k < 8; ++k) {
            const uint32_t n = b->topology.cellNodes[8 * e + size_t(k)];
            lo = std::min(lo, b->ux[n]);
            hi = std::max(hi, b->ux[n]);
        }
        worst = std::max(worst, (hi - lo) / h);
    }
    CHECK(worst == 0.0);
}
