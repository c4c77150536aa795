// The kerf scene (the jet alone slotting the rock): what it refuses, and a short kerf on coarse cells.
#include "scene/SceneError.h"
#include "sim/Kerf.h"

#include <catch2/catch.hpp>
#include <climits>
#include <cmath>

using namespace jetpick;

namespace {
/// A kerf at 60 MPa on cells of the jet's radius, eight radii of travel: a few seconds.
SceneDesc coarseKerf() {
    SceneDesc s;
    s.type = "kerf";
    s.jet.mode = "JFP";
    s.jet.pressure = 60e6;
    s.rock.voxelSize = s.jet.radius;
    s.pick.travel = 8.0 * s.jet.radius;
    return s;
}

std::string refusedKey(const SceneDesc& s) {
    try {
        checkKerfScene(s);
    } catch (const SceneError& e) {
        return e.key;
    }
    return "";
}
} // namespace

TEST_CASE(
    "a kerf scene is refused, naming the key, without a jet, too short, or on cells coarser than the jet",
    "[sim][kerf]") {
    CHECK(refusedKey(coarseKerf()).empty());
    SceneDesc s = coarseKerf();
    s.jet.mode = "none";
    CHECK(refusedKey(s) == "jet.mode");
    s = coarseKerf();
    s.pick.travel = 7.0 * s.jet.radius;
    CHECK(refusedKey(s) == "pick.travel_mm");
    s = coarseKerf();
    s.rock.voxelSize = 1.5 * s.jet.radius;
    CHECK(refusedKey(s) == "rock.voxel_mm");
    s = coarseKerf();
    s.water.particleSpacing = 1.2 * s.rock.voxelSize;
    CHECK(refusedKey(s) == "water.particle_spacing_mm");
}

TEST_CASE("the jet alone cuts a kerf under its axis, and none below its threshold", "[sim][kerf]") {
    SceneDesc s = coarseKerf();
    KerfSimulation kerf(s);
    while (!kerf.done()) kerf.step();
    const KerfProfile p = kerf.profile();
    const RockModel& rock = kerf.rock();
    CHECK(rock.erodedByJet > 0);
    REQUIRE(p.maxDepth > 0.0);
    // The deepest column is one of the two beside the axis; the block's sides are untouched.
    const size_t n = p.depth.size();
    size_t deepest = 0;
    for (size_t j = 0; j < n; ++j)
        if (p.depth[j] > p.depth[deepest]) deepest = j;
    CHECK(std::abs(p.y[deepest]) < s.rock.voxelSize);
    CHECK(p.depth.front() == 0.0);
    CHECK(p.depth.back() == 0.0);
    CHECK(p.width > 0.0);
    CHECK(p.width < 2.0 * 5.0 * s.jet.radius);
    // What left is the cells gone plus the depth in the live ones: at least the measured stretch's kerf.
    CHECK(kerf.removedVolume() >= p.area * (p.to - p.from) * 0.999);
    // The depth under the axis was sampled as the jet went, and the pressure on the bottom cell never
    // passed the stagnation pressure.
    REQUIRE(!kerf.history().empty());
    const double stagnation = 0.5 * s.water.density * std::pow(kerf.jet().layout().speed, 2);
    for (const KerfSample& k : kerf.history()) CHECK(k.pressure <= stagnation * (1.0 + 1e-12));

    // The depth under the axis as the jet passed the measured stretch: the mean and spread of the
    // samples there (an oracle over the history).
    const auto axis = kerf.axisDepth(p.from, p.to);
    double sum = 0, sum2 = 0;
    size_t samples = 0;
    for (const KerfSample& k : kerf.history())
        if (k.travel >= p.from && k.travel <= p.to) {
            sum += k.depth;
            sum2 += k.depth * k.depth;
            ++samples;
        }
    REQUIRE(samples > 2);
    CHECK(axis.samples == samples);
    const double count = double(samples);
    CHECK(axis.mean == Approx(sum / count).epsilon(1e-12));
    CHECK(axis.sd ==
          Approx(std::sqrt((sum2 - sum * sum / count) / (count - 1.0))).epsilon(1e-9).margin(1e-15));
    CHECK(axis.mean > 0.0);
    CHECK(kerf.axisDepth(2.0 * p.to, 3.0 * p.to).samples == 0);

    // A threshold above the stagnation pressure: the water erodes nothing by the law.
    SceneDesc high = coarseKerf();
    high.rock.jetThreshold = 1.1 * stagnation;
    KerfSimulation none(high);
    while (!none.done()) none.step();
    CHECK(none.rock().erodedByJet == 0);
}

TEST_CASE("the kerf's block holds the water's region all along the travel, and the rock takes the "
          "water's load filtered as the erosion's pressure",
          "[sim][kerf]") {
    SceneDesc s = coarseKerf();
    KerfSimulation kerf(s);
    const RockModel& rock = kerf.rock();
    const double h = s.rock.voxelSize;
    int lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX}, hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
    for (const Ijk& c : rock.topology.cellIjk) {
        const int v[3] = {c.i, c.j, c.k};
        for (int a = 0; a < 3; ++a) {
            lo[a] = std::min(lo[a], v[a]);
            hi[a] = std::max(hi[a], v[a]);
        }
    }
    // The region moves with the carrier from x = 0 to the travel; the block reaches a cell beyond it.
    const Box region = jetWaterRegion(kerf.jet().layout(), 0.0);
    CHECK(lo[0] * h <= region.lo[0] - h * (1 - 1e-9));
    CHECK((hi[0] + 1) * h >= s.pick.travel + region.hi[0] + h * (1 - 1e-9));
    CHECK(lo[1] * h <= region.lo[1] - h * (1 - 1e-9));
    CHECK((hi[1] + 1) * h >= region.hi[1] + h * (1 - 1e-9));
    CHECK(lo[2] * h <= region.lo[2] - h * (1 - 1e-9));
    CHECK(hi[2] == -1); // the top is the surface, z = 0
    // The load filter is the erosion's pressure filter, or none.
    CHECK(kerf.jet().rockWall().loadFilter() == kerf.jet().erosion().law().filterTime);
    CHECK(kerf.jet().rockWall().loadFilter() > 0.0);
    s.jet.loadFilter = false;
    KerfSimulation unfiltered(s);
    CHECK(unfiltered.jet().rockWall().loadFilter() == 0.0);
}
