// The linear cut: contact forces, momentum, energy, the moving window.
#include "convert/FromScene.h"
#include "rock/Band.h"
#include "sim/Cut.h"
#include "sim/Specimen.h"
#include "support/TestSupport.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <omp.h>
#include <set>

using namespace jetpick;

namespace {
/// A small, short cut that runs in a few seconds.
SceneDesc smallCut() {
    SceneDesc s;
    s.jet.mode = "none";
    s.pick.depth = 4e-3;
    s.pick.travel = 12e-3;
    s.rock.voxelSize = 1e-3;
    s.pick.speedUp = 300;
    s.pick.windowStep = 0.5;
    return s;
}
} // namespace

TEST_CASE("pick contact: the rock gains the momentum the pick gives it", "[cut][contact]") {
    // A free elastic block (no supports, strengths out of reach) pushed by the pick moving into
    // it: the rock's momentum change equals the impulse of the force on the pick, reversed, to
    // round-off, because the internal forces of every cell sum to zero. The round-off is that of
    // the node sums of the hourglass forces, which are summed in float: a random walk of about
    // eps_float |Q| dt per force term and step, whose spread is tracked below. The penalty on the
    // nodes and on 3 x 3 points of the exposed faces (whose forces the shape functions share out,
    // summing to one), and the constraint on the nodes.
    const int variant = GENERATE(0, 1, 2);
    const int faceRows = variant == 1 ? 3 : 0;
    const bool constraint = variant == 2;
    INFO("points per face edge " << faceRows << ", constraint " << constraint);
    const RockMaterial mat = test::studyRockWith(
        [](RockConstants& c) { c.ucs = 1e12, c.tensileStrength = 1e11, c.fractureEnergy = 1e9; }, 1e-3);
    RockDynamics dyn = test::studyDynamics();
    dyn.voxelSize = 1e-3;
    auto rock = buildRockModel(boxCells({0, -6, -8}, {12, 6, 0}), mat, dyn);
    const PickGeometry geometry(pickShapeFromScene(PickDesc{}));
    const double k = contactStiffness(*rock, 1.0);
    rock->dt *= contactTimeStepFactor(*rock, k);
    PickContact contact(geometry, k, 0.2, faceRows, constraint);
    const Vec3 velocity = {2.0, 0.0, -0.5};
    Vec3 tip = {3e-3, 0.0, -1e-3};
    Vec3 impulse = {0, 0, 0};
    size_t touched = 0;
    double walk = 0; // sum over steps and terms of (Q dt)^2; each Q enters the sums of 8 nodes
    for (int s = 0; s < 600; ++s) {
        if (s % 20 == 0) contact.refresh(*rock, tip, 0.0, 1e-3);
        rock->nodeLoads.clear();
        const Vec3 onPick = contact.apply(*rock, tip, velocity);
        touched = std::max(touched, contact.inContact());
        rockStep(*rock);
        for (const auto& q : rock->hourglass)
            for (size_t e = 0; e < rock->numCells; ++e) walk += 8.0 * std::pow(double(q[e]) * rock->dt, 2);
        for (int i = 0; i < 3; ++i) {
            impulse[i] -= onPick[i] * rock->dt;
            tip[i] += velocity[i] * rock->dt;
        }
    }
    REQUIRE(touched > 3);
    REQUIRE(rock->erodedCells == 0);
    const double nodeShare = rock->cellMass / 8.0;
    Vec3 momentum = {0, 0, 0};
    for (size_t n = 0; n < rock->numNodes; ++n) {
        const double m = rock->nodeCellCount[n] * nodeShare;
        momentum[0] += m * rock->vx[n];
        momentum[1] += m * rock->vy[n];
        momentum[2] += m * rock->vz[n];
    }
    const double scale = std::abs(impulse[0]) + std::abs(impulse[2]);
    REQUIRE(scale > 0);
    const double spread = 0.5 * std::numeric_limits<float>::epsilon() * std::sqrt(walk);
    REQUIRE(10.0 * spread < 1e-7 * scale); // round-off far below what a force that does not cancel gives
    for (int i = 0; i < 3; ++i) CHECK(std::abs(momentum[i] - impulse[i]) < 10.0 * spread);
    // The pick pushed forward and down: the rock moves that way.
    CHECK(impulse[0] > 0);
    CHECK(impulse[2] < 0);
}

TEST_CASE("face contact: the penalty pressure's integral, with no ripple at the cell size",
          "[cut][contact]") {
    // The nose pressed 0.25 mm into a flat rock of 1.25 mm cells: the contact patch is about one
    // cell across. The oracle is the penalty pressure k / h^2 (-phi) over the undeformed surface,
    // integrated on a grid 40 times finer than the cells. On a flat surface the node contact is the
    // product rule with the nodes as points, the faces' q x q points the midpoint rule on squares of
    // h / q: both tend to the oracle, the faces' the faster, and the nodes' answer jumps as the
    // patch slides from node to node.
    const double h = 1.25e-3, depth = 0.25e-3;
    auto rock = test::rockBlock(16, 16, 4, h);
    const PickGeometry geometry(pickShapeFromScene(PickDesc{}));
    const double k = contactStiffness(*rock, 1.0);
    const Vec3 velocity = {0, 0, 0};
    const auto oracle = [&](const Vec3& tip) {
        const double dA = h / 40;
        Vec3 f = {0, 0, 0};
        for (double x = tip[0] - 4 * h; x < tip[0] + 4 * h; x += dA)
            for (double y = tip[1] - 4 * h; y < tip[1] + 4 * h; y += dA) {
                Vec3 n;
                const double phi = geometry.signedDistance({x + dA / 2, y + dA / 2, 0.0}, tip, n);
                if (phi < 0)
                    for (int i = 0; i < 3; ++i) f[i] -= k / (h * h) * -phi * n[i] * dA * dA;
            }
        return f; // on the pick
    };
    const auto ripple = [](const std::vector<double>& f) {
        const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
        double mean = 0;
        for (double v : f) mean += v / double(f.size());
        return (*hi - *lo) / mean;
    };
    std::vector<double> exact;
    std::map<int, std::vector<double>> found; // by points per face edge (0: nodes)
    for (int s = 0; s < 10; ++s) {
        const Vec3 tip = {8 * h + s * h / 10, 8 * h + 0.3 * h, -depth};
        exact.push_back(oracle(tip)[2]);
        for (int q : {0, 1, 2, 3, 6}) {
            PickContact contact(geometry, k, 0.2, q);
            contact.refresh(*rock, tip, 0.0, h);
            rock->nodeLoads.clear();
            const Vec3 onPick = contact.apply(*rock, tip, velocity);
            Vec3 sum = {0, 0, 0};
            std::set<uint32_t> nodes;
            for (const NodeLoad& l : rock->nodeLoads) {
                CHECK(nodes.insert(l.node).second); // one load per node
                for (int i = 0; i < 3; ++i) sum[i] += l.f[i];
            }
            for (int i = 0; i < 3; ++i)
                CHECK(sum[i] == Approx(-onPick[i]).margin(1e-9 * std::abs(onPick[2])));
            found[q].push_back(onPick[2]);
        }
    }
    REQUIRE(ripple(exact) < 1e-3); // the surface is flat: the pressure's integral does not move with x
    const double mean = std::accumulate(exact.begin(), exact.end(), 0.0) / double(exact.size());
    REQUIRE(mean > 0);
    INFO("ripple nodes " << ripple(found[0]) << ", q = 1 " << ripple(found[1]) << ", q = 2 "
                         << ripple(found[2]) << ", q = 3 " << ripple(found[3]) << ", q = 6 "
                         << ripple(found[6]));
    CHECK(ripple(found[0]) > 0.1);                    // nodes: the force jumps by tens of per cent
    CHECK(ripple(found[3]) < 0.1 * ripple(found[0])); // faces: by a few
    CHECK(ripple(found[6]) < 0.5 * ripple(found[3]));
    for (size_t s = 0; s < exact.size(); ++s) CHECK(found[6][s] == Approx(exact[s]).epsilon(0.05));
}

TEST_CASE("the constraint contact puts each node it meets on the pick's surface", "[cut][contact]") {
    // An unstressed block moving up into the nose, the node under it 0.2 % of a cell short of the
    // surface: within the step the motion would carry it about 4 % of a cell into the pick. The
    // penalty acts on where the node is (outside), the constraint on where it would go. The rock's internal
    // forces at the step's start are zero, so the constraint's force is all that changes their motion: after
    // the step they lie on the surface (to second order in the penetration over the nose radius), friction
    // aside (none here). The penalty leaves them inside.
    const double h = 1e-3;
    for (bool constraint : {true, false}) {
        auto rock = test::rockBlock(8, 8, 3, h);
        const PickGeometry geometry(pickShapeFromScene(PickDesc{}));
        const double k = contactStiffness(*rock, 1.0);
        const double v = 0.05 * h / rock->dt;
        for (size_t n = 0; n < rock->numNodes; ++n) rock->vz[n] = v;
        const Vec3 tip = {4.1 * h, 4.05 * h, 0.002 * h}; // the top surface is at z = 0
        PickContact contact(geometry, k, 0.0, 0, constraint);
        contact.refresh(*rock, tip, 0.0, h);
        rock->nodeLoads.clear();
        const Vec3 onPick = contact.apply(*rock, tip, {0, 0, 0});
        CHECK(contact.inContact() == (constraint ? 1u : 0u));
        if (constraint) CHECK(onPick[2] > 0); // the rock pushes the pick up
        rockStep(*rock);
        const uint32_t under = rock->index->nodeIndex({4, 4, 0});
        REQUIRE(under != kNoIndex);
        const Vec3 at = {4 * h + rock->ux[under], 4 * h + rock->uy[under], rock->uz[under]};
        Vec3 normal;
        const double gap = geometry.signedDistance(at, tip, normal);
        INFO("constraint " << constraint << ": the node's distance from the surface " << gap / h << " h");
        if (constraint)
            CHECK(std::abs(gap) < 1e-9 * h);
        else
            CHECK(gap < -0.03 * h);
    }
}

TEST_CASE("the contact adds its loads to those already on the rock's nodes", "[cut][contact]") {
    const RockDesc rd;
    auto rock = buildRockModel(boxCells({0, -6, -8}, {12, 6, 0}), rockMaterialFromScene(rd, 1e-3),
                               rockDynamicsFromScene(rd));
    const PickGeometry geometry(pickShapeFromScene(PickDesc{}));
    PickContact contact(geometry, contactStiffness(*rock, 1.0), 0.2);
    const Vec3 tip = {3e-3, 0.0, -1e-3}, velocity = {2.0, 0.0, 0.0};
    contact.refresh(*rock, tip, 0.0, 1e-3);
    rock->nodeLoads.clear();
    const Vec3 alone = contact.apply(*rock, tip, velocity);
    const std::vector<NodeLoad> loads = rock->nodeLoads;
    REQUIRE(loads.size() > 3);
    // With a load already on a node (the water's, say), the contact's follow it unchanged.
    const NodeLoad earlier{0, {1.0, 2.0, 3.0}};
    rock->nodeLoads = {earlier};
    const Vec3 after = contact.apply(*rock, tip, velocity);
    REQUIRE(rock->nodeLoads.size() == loads.size() + 1);
    const auto same = [](const NodeLoad& a, const NodeLoad& b) {
        return a.node == b.node && a.f[0] == b.f[0] && a.f[1] == b.f[1] && a.f[2] == b.f[2];
    };
    CHECK(same(rock->nodeLoads[0], earlier));
    for (size_t i = 0; i < loads.size(); ++i) CHECK(same(rock->nodeLoads[i + 1], loads[i]));
    CHECK(after == alone);
}

TEST_CASE("the contact penalty is never stiffer than the carbide", "[cut][contact]") {
    RockDesc desc;
    desc.voxelSize = 1e-3;
    auto rock = buildRockModel(boxCells({0, 0, -2}, {2, 2, 0}), rockMaterialFromScene(desc, 1e-3),
                               rockDynamicsFromScene(desc));
    const double m = rock->material.pWaveModulus, h = 1e-3, carbide = 600e9;
    CHECK(contactStiffness(*rock, 1.0, carbide) == Approx(0.1 * m * h).epsilon(1e-12));
    CHECK(contactStiffness(*rock, 100.0, carbide) == Approx(10.0 * m * h).epsilon(1e-12)); // below E h
    CHECK(contactStiffness(*rock, 1e4, carbide) == Approx(carbide * h).epsilon(1e-12));    // capped
    CHECK(contactStiffness(*rock, 1e4) == Approx(1e3 * m * h).epsilon(1e-12));             // no cap given
}

TEST_CASE("a short cut: forces, groove, energy, moving window, threads", "[cut]") {
    const SceneDesc s = smallCut();
    auto run = [&](int threads) {
        const int saved = omp_get_max_threads();
        omp_set_num_threads(threads);
        auto cut = std::make_unique<CutSimulation>(s);
        while (!cut->done()) cut->step();
        omp_set_num_threads(saved);
        return cut;
    };
    auto a = run(2);
    const auto& h = a->history();
    REQUIRE(!h.empty());
    double fc = 0, fn = 0, fs = 0;
    for (const auto& f : h) {
        REQUIRE(std::isfinite(f.fc + f.fn + f.fs));
        fc += f.fc;
        fn += f.fn;
        fs += f.fs;
    }
    CHECK(fc > 0);
    CHECK(fn > 0);
    CHECK(std::abs(fs) < 0.05 * fc); // the cut is symmetric about y = 0
    CHECK(a->windowRebuilds() > 0);
    CHECK(a->largestWindowCells() < bandCells(a->band()).size());
    CHECK(!a->removedCells().empty());
    CHECK(a->pickWork() > 0);
    RockModel& rock = a->rock();
    updateEnergy(rock);
    CHECK(rock.energy.balanceErrorRel() < 0.05);
    // Thread count does not change the result.
    auto b = run(1);
    REQUIRE(b->history().size() == h.size());
    CHECK(b->history().back().fc == h.back().fc);
    CHECK(b->pickWork() == a->pickWork());
}

TEST_CASE("a cut's erosion opening is fixed by the depth, not by the cell", "[cut]") {
    // rock.erosion_crack_strain holds at the reference edge rock.erosion_reference_depths * d; a cell
    // of another edge erodes at the same crack opening (strain times edge), as the crack band keeps
    // G_f. Off (0), and outside a cut, the strain is taken as it is.
    SceneDesc s = smallCut();
    s.pick.travel = 1e-3;
    const double opening = s.rock.erosionCrackStrain * 0.125 * s.pick.depth;
    for (double cellsPerDepth : {4.0, 6.0, 8.0, 10.0}) {
        s.rock.voxelSize = s.pick.depth / cellsPerDepth;
        CutSimulation cut(s);
        const RockMaterial& m = cut.rock().material;
        CHECK(m.erosionCrackStrain * s.rock.voxelSize == Approx(opening).epsilon(1e-12));
        CHECK(erosionCrackThreshold(m) >= m.erosionCrackStrain);
        // A cell at the depth's reference edge takes the strain exactly.
        if (cellsPerDepth == 8.0) CHECK(m.erosionCrackStrain == s.rock.erosionCrackStrain);
    }
    s.rock.erosionReferenceDepths = 0;
    s.rock.voxelSize = s.pick.depth / 4.0;
    CHECK(CutSimulation(s).rock().material.erosionCrackStrain == s.rock.erosionCrackStrain);
    CHECK(rockMaterialFromScene(SceneDesc().rock, 0.5e-3).erosionCrackStrain ==
          SceneDesc().rock.erosionCrackStrain);
}

TEST_CASE("rock.boundary_spring_depths sets the springs' distance, 8 d by default, 0 the band's margin",
          "[cut]") {
    // k = alpha G A / R: the same faces, each spring's stiffness inversely proportional to R.
    SceneDesc s = smallCut();
    s.pick.travel = 1e-3;
    s.rock.bandDepths = 2.0;
    const CutSimulation byDefault(s);
    s.rock.springDepths = 0.0;
    const CutSimulation byMargin(s);
    s.rock.springDepths = 2.0;
    const CutSimulation same(s);
    s.rock.springDepths = 8.0;
    const CutSimulation softer(s);
    const auto& a = byMargin.rock().dashpots;
    REQUIRE(!a.empty());
    REQUIRE(same.rock().dashpots.size() == a.size());
    REQUIRE(softer.rock().dashpots.size() == a.size());
    size_t sprung = 0;
    for (size_t n = 0; n < a.size(); ++n)
        for (int i = 0; i < 3; ++i) {
            CHECK(same.rock().dashpots[n].k[i] == a[n].k[i]);
            CHECK(softer.rock().dashpots[n].k[i] == Approx(0.25 * a[n].k[i]).epsilon(1e-12));
            CHECK(softer.rock().dashpots[n].c[i] == a[n].c[i]); // the dashpots do not change
            CHECK(byDefault.rock().dashpots[n].k[i] == softer.rock().dashpots[n].k[i]);
            sprung += a[n].k[i] > 0 ? 1 : 0;
        }
    CHECK(sprung > 0);
}

TEST_CASE("jet.mode = none builds no water; a jet cut runs with the water's load on the rock", "[cut][jet]") {
    SceneDesc none;
    none.jet.mode = "none";
    none.pick.depth = 4e-3;
    none.pick.travel = 1e-3;
    none.rock.voxelSize = 1e-3;
    CutSimulation dry(none);
    CHECK(dry.jet() == nullptr);
    for (int s = 0; s < 10; ++s) dry.step();
    CHECK(dry.jet() == nullptr);
    for (const ForceSample& f : dry.history()) REQUIRE(f.jetFz == 0.0);

    // A coarse JFP cut: the jet hits the surface ahead of the pick and pushes the rock down.
    SceneDesc wet = none;
    wet.jet.mode = "JFP";
    wet.jet.distance = 2e-3;
    wet.jet.standoff = 2e-3;
    wet.water.particleSpacing = 0.5e-3;
    wet.pick.travel = 2e-3;
    CutSimulation cut(wet);
    REQUIRE(cut.jet() != nullptr);
    while (!cut.done()) cut.step();
    CHECK(cut.jet()->peakParticles() > 0);
    // Every particle made is live or was removed.
    const JetCut& j = *cut.jet();
    CHECK(j.emitted() == j.fluid().particles().size() + j.removed().total());
    // The compression far beyond any impact of the jet: on the Hugoniot, the EOS at that density
    // and the shock's energy gives rho0 Us up with up four times the free jet's speed.
    {
        const sph::WaterEos& eos = j.fluid().params().eos;
        const double up = 4.0 * j.layout().speed, us = eos.shockSpeed(up);
        const double rho = j.compressedDensity(), mu = rho / eos.rho0 - 1.0;
        const double p = eos.rho0 * us * up, energy = p * mu / (2.0 * (1.0 + mu));
        CHECK(eos.pressure(rho, energy) == Approx(p).epsilon(1e-6));
        CHECK(rho > 1.4 * eos.rho0);
        CHECK(rho < 1.45 * eos.rho0); // 40 MPa: far below the Grueneisen form's pole at 2.15 rho0
        CHECK(j.densityMax() > eos.rho0);
        CHECK(j.removed().compressed == 0); // this cut compresses no water that far
    }
    CHECK(j.particlesInPickMax() == 0);
    CHECK(j.particlesInRockMax() == 0);
    CHECK(cut.jet()->wallParticles() > 0);
    // The water's clock: f = 0.1 of the rock's time, ahead of it by less than one water step
    // (the steps here are a few times 1e-8 s; f dt of a rock step is about one of them).
    const double rockTime = cut.rock().time, rate = wet.jet.couplingRate;
    REQUIRE(rate == 0.1);
    CHECK(j.waterTime() >= rate * rockTime * (1.0 - 1e-12));
    CHECK(j.waterTime() - rate * rockTime < 3.0 * j.waterTime() / double(j.waterSteps()));
    double pushed = 0;
    for (const ForceSample& f : cut.history()) pushed = std::min(pushed, f.jetFz);
    CHECK(pushed < -10.0); // the jet's push is of the order of rho A v^2 = 251 N
    CHECK(std::isfinite(cut.rock().energy.balanceErrorRel()));

    // A runaway particle (here made by hand: 1e8 m/s) collapses the water's step; the cut stops
    // with a NumericalError that names the particle, instead of crawling on at 1e-15 s a step.
    {
        CutSimulation runaway(wet);
        const size_t primed = runaway.jet()->fluid().particles().size();
        while (runaway.jet()->fluid().particles().size() < 3 * primed) runaway.step(); // water off the nozzle
        for (double& v : runaway.jet()->fluid().particles().vx) v = 1e8; // the nozzle holds its own
        try {
            for (int s = 0; s < 100; ++s) runaway.step();
            FAIL("expected a NumericalError");
        } catch (const NumericalError& e) {
            CHECK(std::string(e.what()).find("time step collapsed") != std::string::npos);
            CHECK(std::string(e.what()).find("1e+08 m/s") != std::string::npos);
            // and the particle that limits the step, with what surrounds it
            CHECK(std::string(e.what()).find("the most accelerated") != std::string::npos);
            CHECK(std::string(e.what()).find("rock-wall and") != std::string::npos);
        }
    }

    // Water pressed beyond compressedDensity() (here by hand) leaves at the next water step, is
    // counted, and the rest goes on.
    {
        CutSimulation pressed(wet);
        const size_t primed = pressed.jet()->fluid().particles().size();
        while (pressed.jet()->fluid().particles().size() < 3 * primed) pressed.step();
        auto& p = pressed.jet()->fluid().particles();
        const double rho = pressed.jet()->compressedDensity();
        // The three lowest particles, far below the nozzle's buffer (which holds its own at
        // rho0), 5 % over the limit: a pressure of about 2 GPa, a step the water can still take.
        std::vector<size_t> byHeight(p.size());
        for (size_t i = 0; i < p.size(); ++i) byHeight[i] = i;
        std::sort(byHeight.begin(), byHeight.end(), [&](size_t a, size_t b) { return p.z[a] < p.z[b]; });
        for (size_t k = 0; k < 3; ++k) p.rho[byHeight[k]] = 1.05 * rho;
        const JetCut& q = *pressed.jet();
        const size_t steps = q.waterSteps();
        while (q.waterSteps() == steps) pressed.step(); // the next water step
        CHECK(q.removed().compressed == 3);
        CHECK(q.densityMax() > rho);
        CHECK(q.emitted() == q.fluid().particles().size() + q.removed().total());
        for (int s = 0; s < 20; ++s) pressed.step();
        CHECK(q.removed().compressed == 3);
    }

    // JCP: the jet leaves the nose where the pick presses the rock; the two loads share nodes and
    // are merged, one load per node, and the energy account closes.
    SceneDesc centre = wet;
    centre.jet.mode = "JCP";
    CutSimulation jcp(centre);
    while (!jcp.done()) {
        jcp.step();
        std::set<uint32_t> nodes;
        for (const NodeLoad& l : jcp.rock().nodeLoads) REQUIRE(nodes.insert(l.node).second);
    }
    updateEnergy(jcp.rock());
    CHECK(jcp.rock().energy.externalWork > 0.0);
    CHECK(jcp.rock().energy.balanceErrorRel() < 0.05);

    // At f = 1 the water's steps land on every rock step: one clock, to round-off.
    SceneDesc one = centre;
    one.jet.couplingRate = 1.0;
    one.pick.travel = 0.1e-3;
    CutSimulation same(one);
    while (!same.done()) {
        same.step();
        REQUIRE(same.jet()->waterTime() == Approx(same.rock().time).epsilon(1e-12));
    }
    CHECK(same.jet()->waterSteps() > 2 * same.rock().step); // several water steps per rock step
}

TEST_CASE("a jet beside or ahead of the cut lands on rock: the band and window hold its water",
          "[cut][jet]") {
    SceneDesc s;
    s.pick.depth = 4e-3;
    s.pick.travel = 1e-3;
    s.rock.voxelSize = 1e-3;
    s.rock.bandDepths = 2.0; // a margin of 8 mm: the jets below aim past it
    s.water.particleSpacing = 0.5e-3;
    s.jet.standoff = 2e-3;
    for (const std::string mode : {"JSP", "JFP"}) {
        SceneDesc wet = s;
        wet.jet.mode = mode;
        wet.jet.distance = 15e-3;
        const JetLayout layout = jetLayout(wet);
        const double h = wet.rock.voxelSize;
        CutSimulation cut(wet);
        // The band holds the water's region around the aim point beside the cut ...
        const CutBand& b = cut.band();
        CHECK(b.hi.j * h >= layout.aim[1] + kJetRegion - 1e-9);
        CHECK(b.lo.j * h <= -s.rock.bandDepths * s.pick.depth + 1e-9); // the other side keeps its margin
        CHECK(b.lo.j * h >= -s.rock.bandDepths * s.pick.depth - h);
        // ... and the window the region ahead of the tip.
        CHECK(cut.windowAhead() >= layout.aim[0] + kJetRegion - 1e-12);
        while (!cut.done()) cut.step();
        double pushed = 0;
        for (const ForceSample& f : cut.history()) pushed = std::min(pushed, f.jetFz);
        INFO(mode << " at l = 15 mm: the jet's push on the rock " << pushed << " N");
        CHECK(pushed < -10.0);
    }
}
