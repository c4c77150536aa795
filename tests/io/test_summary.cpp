// The run record (sim/RunSummary.h) and its one writer (io/SummaryFile.h): the keys the interface
// contract names, in their order, each value converted once from SI to the unit its key names.
#include "SummaryFile.h"

#include <catch2/catch.hpp>
#include <string>
#include <vector>

using namespace jetpick;

namespace {

const json kVersion = {{"git", "abc"}, {"dirty", false}, {"build_type", "Release"}};

std::vector<std::string> keys(const json& j) {
    std::vector<std::string> k;
    for (auto it = j.begin(); it != j.end(); ++it) k.push_back(it.key());
    return k;
}

RunSummary completed(const std::string& type) {
    RunSummary s;
    s.sceneType = type;
    s.mode = type == "cut" ? "JCP" : "none";
    s.stress = {-80e6, 3e6};
    s.energy.externalWork = 10.0;
    s.energy.internal = 4.0;
    s.energy.kinetic = 1.0;
    s.energy.plasticCrack = 5.0;
    s.timing.wall = 12.5;
    s.timing.steps = 1000;
    s.timing.threads = 2;
    s.timing.rockElementStepsPerS = 1e7;
    s.timing.rock = 8.0;
    s.timing.output = 0.5;
    return s;
}

} // namespace

TEST_CASE("a failed run's summary holds its failure and nothing else", "[io][summary]") {
    const json j = summaryJson(failedRun("rock: non-finite stress in cell 7", 42, 1.5e-5), kVersion);
    CHECK(keys(j) == std::vector<std::string>{"status", "error", "failed_step", "failed_time_s", "version"});
    CHECK(j["status"] == "failed");
    CHECK(j["error"] == "rock: non-finite stress in cell 7");
    CHECK(j["failed_step"] == 42);
    CHECK(j["failed_time_s"] == 1.5e-5);
    CHECK(j["version"] == kVersion);
}

TEST_CASE("a specimen's summary: its record in the file's units, no pick and no water", "[io][summary]") {
    RunSummary s = completed("specimen");
    SpecimenRecord r;
    r.test = "tension";
    r.peakStress = 3.017e6;
    r.expectedPeak = 3.0e6;
    r.length = 10e-3;
    r.crossSection = 25e-6;
    r.cells = 250;
    r.voxelSize = 1e-3;
    s.specimen = r;
    const json j = summaryJson(s, kVersion);
    CHECK(keys(j) == std::vector<std::string>{"status", "scene_type", "mode", "specimen", "stress", "energy",
                                              "rock", "timing", "modules", "version"});
    CHECK(j["specimen"]["peak_stress_MPa"].get<double>() == Approx(3.017));
    CHECK(j["specimen"]["expected_peak_MPa"].get<double>() == Approx(3.0));
    CHECK(j["specimen"]["length_mm"].get<double>() == Approx(10.0));
    CHECK(j["specimen"]["cross_section_mm2"].get<double>() == Approx(25.0));
    CHECK(j["rock"]["cells"] == 250);
    CHECK(j["rock"]["voxel_mm"].get<double>() == Approx(1.0));
    CHECK(j["stress"]["max_compressive_MPa"].get<double>() == Approx(-80.0));
    CHECK(j["stress"]["max_tensile_MPa"].get<double>() == Approx(3.0));
    CHECK(j["modules"] == json({{"rock", true}, {"pick", false}, {"jet", false}}));
    CHECK(j["timing"]["sph_particle_steps_per_s"].is_null());
    CHECK(j["timing"]["per_module_s"] == json({{"rock", 8.0}, {"pick", 0.0}, {"jet", 0.0}, {"output", 0.5}}));
    // The energy books with their balance: 10 in, 4 + 1 + 5 accounted.
    CHECK(j["energy"]["dissipated_J"] == 5.0);
    CHECK(j["energy"]["balance_error_rel"] == 0.0);
}

TEST_CASE("a cut's summary: the contract's keys, the units, the spectrum's note, the jet's block",
          "[io][summary]") {
    RunSummary s = completed("cut");
    CutRecord c;
    c.pressure = 40e6;
    c.depth = 10e-3;
    c.distance = 5e-3;
    c.fidelity = "fast";
    c.force.cuttingMean = 1500.0;
    c.force.loadDrops = 7;
    c.force.loadDropSpacing = 4e-3;
    c.force.steadyFrom = 12e-3;
    c.force.steadyTo = 80e-3;
    c.groove.area = 200e-6;
    c.groove.volume = 1.2e-5;
    c.specificEnergy = 7.5e6;
    c.chips.count = 5;
    c.chips.events = 4;
    c.chips.fragments = 9;
    c.chips.meanSpacing = 15e-3;
    c.chips.meanVolume = 20e-9;
    c.chips.largestVolume = 40e-9;
    c.chips.removedShare = 0.25;
    c.chipSieve = 2.5e-3;
    c.spectrumNote = "spectrum: 3 samples in the range, at least 16 needed";
    c.voxelSize = 1.25e-3;
    c.erosionCrackStrain = 0.07;
    c.speedUp = 300.0;
    s.cut = c;
    json j = summaryJson(s, kVersion);
    CHECK(keys(j) == std::vector<std::string>{"status", "scene_type", "mode", "pressure_MPa", "depth_mm",
                                              "distance_mm", "fidelity", "force", "groove", "chips",
                                              "specific_energy_MJ_per_m3", "stress", "spectrum", "pick",
                                              "energy", "rock", "timing", "modules", "version"});
    CHECK(j["pressure_MPa"].get<double>() == Approx(40.0));
    CHECK(j["depth_mm"].get<double>() == Approx(10.0));
    CHECK(j["distance_mm"].get<double>() == Approx(5.0));
    CHECK(j["fidelity"] == "fast");
    // The force's chips are the released ones (the chips' block), its load drops the force's own.
    CHECK(j["force"]["chips"] == 5);
    CHECK(j["force"]["chip_spacing_mm"].get<double>() == Approx(15.0));
    CHECK(j["force"]["load_drops"] == 7);
    CHECK(j["force"]["load_drop_spacing_mm"].get<double>() == Approx(4.0));
    CHECK(j["chips"]["count"] == 5);
    CHECK(j["chips"]["events"] == 4);
    CHECK(j["chips"]["fragments"] == 9);
    CHECK(j["chips"]["mean_spacing_mm"].get<double>() == Approx(15.0));
    CHECK(j["chips"]["mean_volume_mm3"].get<double>() == Approx(20.0));
    CHECK(j["chips"]["largest_volume_mm3"].get<double>() == Approx(40.0));
    CHECK(j["chips"]["removed_share"].get<double>() == Approx(0.25));
    CHECK(j["chips"]["sieve_mm"].get<double>() == Approx(2.5));
    CHECK(j["force"]["steady_from_mm"].get<double>() == Approx(12.0));
    CHECK(j["groove"]["area_mm2"].get<double>() == Approx(200.0));
    CHECK(j["groove"]["volume_mm3"].get<double>() == Approx(1.2e4));
    CHECK(j["specific_energy_MJ_per_m3"].get<double>() == Approx(7.5));
    CHECK(j["spectrum"]["dominant_freq_per_mm"].is_null());
    CHECK(j["spectrum"]["note"] == c.spectrumNote);
    CHECK(j["pick"]["speed_up"].get<double>() == 300.0);
    // The erosion opening: the strain times the cell, in mm.
    CHECK(j["rock"]["erosion_opening_mm"].get<double>() == Approx(0.07 * 1.25));
    CHECK(j["modules"]["jet"] == false);
    CHECK(!j.contains("jet"));

    JetRecord jet;
    jet.forceOnRockAlongJet = 251.0;
    jet.particlesMax = 850;
    jet.removed.overpacked = 12;
    jet.exitFromTip = {1e-3, 0.0, 2e-3};
    jet.particleSpacing = 0.33e-3;
    jet.poreEffectiveMax = 2e6;
    s.cut->jet = jet;
    s.timing.sphParticleStepsPerS = 2.5e6;
    j = summaryJson(s, kVersion);
    CHECK(keys(j).back() == "jet");
    CHECK(j["modules"]["jet"] == true);
    CHECK(j["timing"]["sph_particle_steps_per_s"] == 2.5e6);
    CHECK(j["jet"]["force_on_rock_mean_N"] == 251.0);
    CHECK(j["jet"]["particles_max"] == 850);
    CHECK(j["jet"]["particles_removed_overpacked"] == 12);
    CHECK(j["jet"]["exit_from_tip_mm"][0].get<double>() == Approx(1.0));
    CHECK(j["jet"]["exit_from_tip_mm"][2].get<double>() == Approx(2.0));
    CHECK(j["jet"]["particle_spacing_mm"].get<double>() == Approx(0.33));
    CHECK(j["jet"]["pore_effective_max_MPa"].get<double>() == Approx(2.0));
}

TEST_CASE("a completed run without a record of its scene type is refused", "[io][summary]") {
    CHECK_THROWS_AS(summaryJson(completed("cut"), kVersion), std::logic_error);
}
