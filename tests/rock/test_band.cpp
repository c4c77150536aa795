// The active band of a cut and its boundary.
#include "convert/FromScene.h"
#include "rock/Band.h"
#include "sim/Specimen.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace jetpick;

namespace {
BandSpec smallCut() {
    const RockDesc block; // the experimental block
    BandSpec s;
    s.blockLength = block.blockLength;
    s.blockWidth = block.blockWidth;
    s.blockHeight = block.blockHeight;
    s.voxelSize = 1e-3;
    s.depth = 5e-3;
    s.travel = 20e-3;
    s.bandDepths = 2.0;
    return s;
}
} // namespace

TEST_CASE("the band covers the cut and its margin, clipped to the block", "[band]") {
    const CutBand b = cutBand(smallCut());
    CHECK(b.lo.i == 0);
    CHECK(b.hi.i == 30); // travel 20 mm + margin 10 mm
    CHECK(b.lo.j == -10);
    CHECK(b.hi.j == 10);
    CHECK(b.lo.k == -15); // depth 5 mm + margin 10 mm
    CHECK(b.hi.k == 0);
    CHECK(b.blockFace[0]);
    CHECK_FALSE(b.blockFace[1]);
    CHECK_FALSE(b.blockFace[4]);
    CHECK(bandCells(b).size() == size_t(30 * 20 * 15));
    // A block smaller than the band clips it, and its faces become real block faces.
    BandSpec s = smallCut();
    s.blockLength = 25e-3;
    s.blockWidth = 12e-3;
    s.blockHeight = 8e-3;
    const CutBand c = cutBand(s);
    CHECK(c.hi.i == 25);
    CHECK(c.hi.j == 6);
    CHECK(c.lo.k == -8);
    CHECK(c.blockFace[1]);
    CHECK(c.blockFace[2]);
    CHECK(c.blockFace[4]);
}

TEST_CASE("the band grows to hold a cover box, on its own side, clipped to the block", "[band]") {
    BandSpec s = smallCut();
    s.coverLo = {-3e-3, 4e-3, -13e-3}; // beside the cut on +y, deeper than the margin
    s.coverHi = {34.5e-3, 23e-3, 0.0}; // and past the end of the band
    CutBand b = cutBand(s);
    CHECK(b.lo.i == 0);
    CHECK(b.hi.i == 35);
    CHECK(b.lo.j == -10); // -y keeps the margin
    CHECK(b.hi.j == 23);
    CHECK(b.lo.k == -15); // the margin is deeper than the cover
    CHECK_FALSE(b.blockFace[2]);
    CHECK_FALSE(b.blockFace[3]);
    // A cover beyond the block's side is clipped to it, and that side becomes a block face.
    s.blockWidth = 40e-3;
    b = cutBand(s);
    CHECK(b.hi.j == 20);
    CHECK(b.blockFace[3]);
    CHECK_FALSE(b.blockFace[2]);
    // An empty cover changes nothing.
    s = smallCut();
    s.coverLo = {0.0, 0.0, 0.0};
    s.coverHi = {50e-3, 0.0, 0.0};
    b = cutBand(s);
    CHECK(b.hi.i == 30);
    CHECK(b.hi.j == 10);
}

TEST_CASE("absorbing band: dashpots sum to the Lysmer impedance of each truncation face", "[band]") {
    const CutBand b = cutBand(smallCut());
    RockDesc rockDesc;
    rockDesc.voxelSize = 1e-3;
    auto rock =
        buildRockModel(bandCells(b), rockMaterialFromScene(rockDesc, 1e-3), rockDynamicsFromScene(rockDesc));
    applyBandBoundary(*rock, b, "absorbing");
    CHECK(rock->velocityBoundaries.empty()); // no real block face but the free ones
    const double h = 1e-3, rho = rockDesc.density, cp = rock->pWaveSpeed;
    // Truncation faces: +x (20 x 15 cells), -y and +y (30 x 15), bottom (30 x 20). The normal
    // coefficients along x sum to rho c_p times the +x face area, and so on.
    double sum[3] = {0, 0, 0};
    for (const Dashpot& d : rock->dashpots)
        for (int i = 0; i < 3; ++i) sum[i] += d.c[i];
    const double nu = rockDesc.poissonRatio;
    const double cs = cp * std::sqrt((1 - 2 * nu) / (2 * (1 - nu)));
    const double ax = 20 * 15 * h * h, ay = 2 * 30 * 15 * h * h, az = 30 * 20 * h * h;
    CHECK(sum[0] == Approx(rho * (cp * ax + cs * (ay + az))).epsilon(1e-12));
    CHECK(sum[1] == Approx(rho * (cp * ay + cs * (ax + az))).epsilon(1e-12));
    CHECK(sum[2] == Approx(rho * (cp * az + cs * (ax + ay))).epsilon(1e-12));
    // Nodes on the free top and on the entry face carry no dashpot unless they also sit on a
    // truncation face.
    for (const Dashpot& d : rock->dashpots) {
        const Ijk& p = rock->topology.nodeIjk[d.node];
        const bool onTruncation = p.i == b.hi.i || p.j == b.lo.j || p.j == b.hi.j || p.k == b.lo.k;
        CHECK(onTruncation);
    }
}

TEST_CASE("fixed band: truncation faces and the rig floor are fixed", "[band]") {
    BandSpec s = smallCut();
    s.blockHeight = 8e-3; // the band reaches the block's bottom
    const CutBand b = cutBand(s);
    RockDesc rockDesc;
    rockDesc.voxelSize = 1e-3;
    auto rock =
        buildRockModel(bandCells(b), rockMaterialFromScene(rockDesc, 1e-3), rockDynamicsFromScene(rockDesc));
    applyBandBoundary(*rock, b, "fixed");
    CHECK(rock->dashpots.empty());
    REQUIRE(rock->velocityBoundaries.size() == 3);
    size_t expected = 0;
    for (size_t n = 0; n < rock->numNodes; ++n) {
        const Ijk& p = rock->topology.nodeIjk[n];
        expected += (p.i == b.hi.i || p.j == b.lo.j || p.j == b.hi.j || p.k == b.lo.k) ? 1 : 0;
    }
    CHECK(rock->velocityBoundaries[0].nodes.size() == expected);
    // A fixed band at rest stays at rest.
    for (int i = 0; i < 20; ++i) rockStep(*rock);
    updateEnergy(*rock);
    CHECK(rock->energy.kinetic == 0.0);
    CHECK_THROWS(applyBandBoundary(*rock, b, "sticky"));
}

TEST_CASE("viscous-spring band: springs hold a steady load without drift", "[band]") {
    const CutBand b = cutBand(smallCut());
    RockDesc rockDesc;
    rockDesc.voxelSize = 1e-3;
    auto rock =
        buildRockModel(bandCells(b), rockMaterialFromScene(rockDesc, 1e-3), rockDynamicsFromScene(rockDesc));
    const double R = 10e-3, G = rock->material.shear, h = 1e-3;
    applyBandBoundary(*rock, b, "absorbing", R);
    // Spring sums: alpha G A / R per face, alpha 4/3 normal and 2/3 tangential.
    double k[3] = {0, 0, 0};
    for (const Dashpot& d : rock->dashpots)
        for (int i = 0; i < 3; ++i) k[i] += d.k[i];
    const double ax = 20 * 15 * h * h, ay = 2 * 30 * 15 * h * h, az = 30 * 20 * h * h;
    CHECK(k[2] == Approx(G / R * (4.0 / 3.0 * az + 2.0 / 3.0 * (ax + ay))).epsilon(1e-12));
    // A steady downward load on the top: the rock settles where the springs carry it.
    double load = 0;
    for (size_t n = 0; n < rock->numNodes; ++n) {
        const Ijk& p = rock->topology.nodeIjk[n];
        if (p.k == 0 && p.i > 10 && p.i < 20 && std::abs(p.j) < 5) {
            rock->nodeLoads.push_back({uint32_t(n), {0.0, 0.0, -20.0}});
            load += 20.0;
        }
    }
    for (int s = 0; s < 4000; ++s) rockStep(*rock);
    double springForce = 0; // upwards: -k u summed
    for (const Dashpot& d : rock->dashpots) springForce -= d.k[2] * rock->uz[d.node];
    CHECK(springForce == Approx(load).epsilon(0.02));
    updateEnergy(*rock);
    CHECK(rock->energy.springs > 0);
    CHECK(rock->energy.balanceErrorRel() < 1e-3);
}
