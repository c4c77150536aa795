#include "SummaryFile.h"

#include "Output.h"

#include <fmt/core.h>

namespace jetpick {
namespace {

json mm3(const std::array<double, 3>& v) {
    return {v[0] * 1e3, v[1] * 1e3, v[2] * 1e3};
}

/// The jet's surface erosion (coupling/JetErosion.h): its law, the largest filtered pressure, the
/// volume eroded in cells not yet gone, and how fast the kerf's bottom may recede on the water's clock
/// against the jet's speed (m/s).
json erosionJson(const JetErosionLaw& law, double pressureMax, double partialVolume, double bedSpeed,
                 double jetSpeed) {
    return {{"threshold_MPa", law.threshold * 1e-6},
            {"rate_mm_per_s_per_MPa", law.rate * 1e9},
            {"weakening", law.weakening},
            {"filter_time_us", law.filterTime * 1e6},
            {"pressure_cap_MPa", law.cap * 1e-6},
            {"pressure_max_MPa", pressureMax * 1e-6},
            {"partial_volume_mm3", partialVolume * 1e9},
            {"bed_speed_on_water_clock_m_per_s", bedSpeed},
            {"bed_over_jet_speed", jetSpeed > 0 ? bedSpeed / jetSpeed : 0.0}};
}

/// The cap on the water's load on a rock cell (coupling/RockWall.h).
json loadCapJson(const LoadCapRecord& c) {
    return {
        {"cap_MPa", c.cap * 1e-6},    {"filter_us", c.filter * 1e6}, {"impulse_delivered_N_s", c.delivered},
        {"impulse_lost_N_s", c.lost}, {"cell_loads", c.cellLoads},   {"cell_loads_at_cap", c.capped}};
}

json timingJson(const RunTiming& t) {
    return {
        {"wall_s", t.wall},
        {"steps", t.steps},
        {"threads", t.threads},
        {"rock_element_steps_per_s", t.rockElementStepsPerS},
        {"sph_particle_steps_per_s", t.sphParticleStepsPerS ? json(*t.sphParticleStepsPerS) : json(nullptr)},
        {"per_module_s", {{"rock", t.rock}, {"pick", t.pick}, {"jet", t.jet}, {"output", t.output}}}};
}

json stressJson(const StressRange& s) {
    return {{"max_compressive_MPa", s.maxCompressive * 1e-6}, {"max_tensile_MPa", s.maxTensile * 1e-6}};
}

json jetJson(const JetRecord& j) {
    return {// The push along the jet's axis, and the mean force's components.
            {"force_on_rock_mean_N", j.forceOnRockAlongJet},
            {"force_on_rock_x_mean_N", j.forceOnRockX},
            {"force_on_rock_z_mean_N", j.forceOnRockZ},
            {"water_on_pick_Fc_mean_N", j.waterOnPickFc},
            {"water_on_pick_mean_N", {j.waterOnPick[0], j.waterOnPick[1], j.waterOnPick[2]}},
            {"water_on_nozzle_mean_N", {j.waterOnNozzle[0], j.waterOnNozzle[1], j.waterOnNozzle[2]}},
            {"pick_wall_particles", j.pickWallParticles},
            {"particles_in_pick_max", j.particlesInPickMax},
            {"particles_in_rock_max", j.particlesInRockMax},
            {"particles_stopped_at_wall", j.stoppedAtWall},
            {"stop_heat_J", j.stopHeat},
            {"particles_pushed_by_pick", j.pushedByPick},
            {"particles_max", j.particlesMax},
            {"particles_final", j.particlesFinal},
            {"particles_removed_outside", j.removed.outside},
            {"particles_removed_settled", j.removed.settled},
            {"particles_removed_squeezed", j.removed.squeezed},
            {"particles_removed_compressed", j.removed.compressed},
            {"particles_removed_overpacked", j.removed.overpacked},
            {"particles_removed_escaped", j.removed.escaped},
            {"compressed_density_kg_per_m3", j.compressedDensity},
            {"density_max_kg_per_m3", j.densityMax},
            {"wall_particles_final", j.wallParticlesFinal},
            {"water_steps", j.waterSteps},
            {"water_time_s", j.waterTime},
            {"coupling_rate", j.couplingRate},
            {"pore_pressure", j.porePressure},
            {"pore_cells_max", j.poreCellsMax},
            {"pore_cells_mean", j.poreCellsMean},
            {"pore_effective_max_MPa", j.poreEffectiveMax * 1e-6},
            {"erosion", erosionJson(j.erosionLaw, j.erosionPressureMax, j.erosionPartialVolume,
                                    j.erosionBedSpeed, j.speed)},
            {"load_cap", loadCapJson(j.loadCap)},
            {"speed_m_per_s", j.speed},
            {"exit_speed_mean_m_per_s", j.exitSpeedMean},
            {"exit_from_tip_mm", mm3(j.exitFromTip)},
            {"aim_from_tip_mm", mm3(j.aimFromTip)},
            {"particle_spacing_mm", j.particleSpacing * 1e3}};
}

json cutJson(const RunSummary& s, const CutRecord& c, const json& version) {
    const ForceStatistics& fs = c.force;
    const GrooveProfile& groove = c.groove;
    json spectrum = {{"dominant_freq_per_mm", nullptr}, {"dominant_freq_Hz", nullptr}};
    if (c.spectrum)
        spectrum =
            spectrumJson(*c.spectrum, c.physicalSpeed, c.depth, fs.steadyFrom, fs.steadyTo, c.voxelSize);
    else
        spectrum["note"] = c.spectrumNote;
    json j = {{"status", s.status},
              {"scene_type", s.sceneType},
              {"mode", s.mode},
              {"pressure_MPa", c.pressure * 1e-6},
              {"depth_mm", c.depth * 1e3},
              {"distance_mm", c.distance * 1e3},
              {"fidelity", c.fidelity},
              {"force",
               {{"cutting_mean_N", fs.cuttingMean},
                {"cutting_std_N", fs.cuttingStd},
                {"cutting_peak_N", fs.cuttingPeak},
                {"cutting_max_N", fs.cuttingMax},
                {"normal_mean_N", fs.normalMean},
                {"lateral_mean_N", fs.lateralMean},
                {"chips", c.chips.count},
                {"chip_spacing_mm", c.chips.meanSpacing * 1e3},
                {"load_drops", fs.loadDrops},
                {"load_drop_spacing_mm", fs.loadDropSpacing * 1e3},
                {"steady_from_mm", fs.steadyFrom * 1e3},
                {"steady_to_mm", fs.steadyTo * 1e3}}},
              {"groove",
               {{"area_mm2", groove.area * 1e6},
                {"width_mm", groove.width * 1e3},
                {"depth_mm", groove.depth * 1e3},
                {"volume_mm3", groove.volume * 1e9},
                {"slices", groove.slices}}},
              {"chips",
               {{"count", c.chips.count},
                {"events", c.chips.events},
                {"fragments", c.chips.fragments},
                {"mean_spacing_mm", c.chips.meanSpacing * 1e3},
                {"mean_volume_mm3", c.chips.meanVolume * 1e9},
                {"largest_volume_mm3", c.chips.largestVolume * 1e9},
                {"volume_mm3", c.chips.volume * 1e9},
                {"removed_share", c.chips.removedShare},
                {"sieve_mm", c.chipSieve * 1e3}}},
              {"specific_energy_MJ_per_m3", c.specificEnergy * 1e-6},
              {"stress", stressJson(s.stress)},
              {"spectrum", spectrum},
              {"pick",
               {{"speed_m_per_s", c.pickSpeed},
                {"speed_up", c.speedUp},
                {"mass_scaling", c.massScaling},
                {"kinetic_to_internal", c.kineticToInternal},
                {"work_J", c.pickWork},
                {"contact_friction_J", c.contactFrictionWork},
                {"contact_penalty_J", c.contactPenaltyEnergy},
                {"contact_to_rock_J", c.contactToRock},
                {"contact_lost_J", c.contactLost},
                {"penalty_stiffness_N_per_m", c.penaltyStiffness}}},
              {"energy", energyJson(s.energy)},
              {"rock",
               {{"window_cells_max", c.windowCellsMax},
                {"window_moves", c.windowMoves},
                {"eroded_cells", c.erodedCells},
                {"eroded_by_tension", c.erodedByTension},
                {"eroded_by_jet", c.erodedByJet},
                {"voxel_mm", c.voxelSize * 1e3},
                {"erosion_crack_strain", c.erosionCrackStrain},
                {"erosion_opening_mm", c.erosionCrackStrain * c.voxelSize * 1e3},
                {"time_step_s", c.timeStep},
                {"critical_time_step_s", c.criticalTimeStep},
                {"bytes_per_cell", c.bytesPerCell}}},
              {"timing", timingJson(s.timing)},
              {"modules", {{"rock", true}, {"pick", true}, {"jet", c.jet.has_value()}}},
              {"version", version}};
    if (c.jet) j["jet"] = jetJson(*c.jet);
    return j;
}

json specimenJson(const RunSummary& s, const SpecimenRecord& r, const json& version) {
    return {{"status", s.status},
            {"scene_type", s.sceneType},
            {"mode", s.mode},
            {"specimen",
             {{"test", r.test},
              {"peak_stress_MPa", r.peakStress * 1e-6},
              {"expected_peak_MPa", r.expectedPeak * 1e-6},
              {"strain_at_peak", r.strainAtPeak},
              {"final_strain", r.finalStrain},
              {"dissipated_per_area_J_m2", r.dissipatedPerArea},
              {"length_mm", r.length * 1e3},
              {"cross_section_mm2", r.crossSection * 1e6}}},
            {"stress", stressJson(s.stress)},
            {"energy", energyJson(s.energy)},
            {"rock",
             {{"cells", r.cells},
              {"nodes", r.nodes},
              {"eroded_cells", r.erodedCells},
              {"removed_nodes", r.removedNodes},
              {"voxel_mm", r.voxelSize * 1e3},
              {"time_step_s", r.timeStep},
              {"critical_time_step_s", r.criticalTimeStep},
              {"mass_scaling", r.massScaling},
              {"bytes_per_cell", r.bytesPerCell}}},
            {"timing", timingJson(s.timing)},
            {"modules", {{"rock", true}, {"pick", false}, {"jet", false}}},
            {"version", version}};
}

json kerfJson(const RunSummary& s, const KerfRecord& k, const json& version) {
    return {{"status", s.status},
            {"scene_type", s.sceneType},
            {"mode", s.mode},
            {"pressure_MPa", k.pressure * 1e-6},
            {"kerf",
             {{"depth_mm", k.depth * 1e3},
              {"width_mm", k.width * 1e3},
              {"jet_diameters_wide", k.jetRadius > 0 ? k.width / (2.0 * k.jetRadius) : 0.0},
              {"area_mm2", k.area * 1e6},
              {"measured_from_mm", k.measuredFrom * 1e3},
              {"measured_to_mm", k.measuredTo * 1e3},
              {"axis_depth_mm", k.axisDepth * 1e3},
              {"axis_depth_sd_mm", k.axisDepthSd * 1e3},
              {"removed_volume_mm3", k.removedVolume * 1e9},
              {"eroded_cells", k.erodedCells},
              {"eroded_by_jet", k.erodedByJet},
              {"eroded_by_tension", k.erodedByTension}}},
            {"jet",
             {{"radius_mm", k.jetRadius * 1e3},
              {"speed_m_per_s", k.jetSpeed},
              {"standoff_mm", k.standoff * 1e3},
              {"coupling_rate", k.couplingRate},
              {"force_on_rock_mean_N", k.meanPush},
              {"water_steps", k.waterSteps},
              {"erosion", erosionJson(k.law, k.pressureMax, k.partialVolume, k.bedSpeed, k.jetSpeed)},
              {"load_cap", loadCapJson(k.loadCap)}}},
            {"traverse",
             {{"physical_m_per_min", k.physicalSpeed * 60.0},
              {"speed_up", k.speedUp},
              {"travel_mm", k.travel * 1e3},
              {"physical_time_s", k.physicalTime}}},
            {"energy", energyJson(s.energy)},
            {"rock", {{"cells", k.cells}, {"voxel_mm", k.voxelSize * 1e3}, {"time_step_s", k.timeStep}}},
            {"timing", timingJson(s.timing)},
            {"modules", {{"rock", true}, {"pick", false}, {"jet", true}}},
            {"version", version}};
}

} // namespace

json energyJson(const EnergyAccount& e) {
    return {{"external_work_J", e.externalWork},
            {"internal_J", e.internal},
            {"kinetic_J", e.kinetic},
            {"dissipated_J", e.dissipated()},
            {"eroded_J", e.eroded},
            {"frozen_J", e.frozen},
            {"chips_J", e.chips},
            {"boundary_springs_J", e.springs},
            {"balance_error_rel", e.balanceErrorRel()},
            {"plastic_and_crack_J", e.plasticCrack},
            {"bulk_viscosity_J", e.viscous},
            {"boundary_absorbed_J", e.boundary}};
}

json summaryJson(const RunSummary& s, const json& version) {
    if (s.status != "completed")
        return {{"status", s.status},
                {"error", s.error},
                {"failed_step", s.failedStep},
                {"failed_time_s", s.failedTime},
                {"version", version}};
    if (s.cut) return cutJson(s, *s.cut, version);
    if (s.specimen) return specimenJson(s, *s.specimen, version);
    if (s.kerf) return kerfJson(s, *s.kerf, version);
    throw std::logic_error("summary: a completed run of scene type '" + s.sceneType + "' holds no record");
}

void writeSummary(const std::string& path, const RunSummary& summary, const json& version) {
    writeTextAtomic(path, summaryJson(summary, version).dump(2) + "\n");
}

std::string spectrumCsv(const ForceSpectrum& s, double speed) {
    std::string out = "freq_per_mm,freq_Hz,psd_Fc_N2mm,psd_Fn_N2mm,psd_Fs_N2mm\n";
    for (size_t k = 0; k < s.frequency.size(); ++k)
        out += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", s.frequency[k] * 1e-3,
                           s.frequency[k] * speed, s.psd[k][0] * 1e3, s.psd[k][1] * 1e3, s.psd[k][2] * 1e3);
    return out;
}

json spectrumJson(const ForceSpectrum& s, double speed, double depth, double from, double to, double voxel) {
    json j = {{"dominant_freq_per_mm", s.dominant[0] * 1e-3},
              {"dominant_freq_Hz", s.dominant[0] * speed},
              {"dominant_freq_per_mm_Fn", s.dominant[1] * 1e-3},
              {"dominant_freq_per_mm_Fs", s.dominant[2] * 1e-3},
              {"variance_Fc_N2", s.variance[0]},
              {"integral_Fc_N2", s.bandPower(0, 0.0, s.frequency.back())}};
    if (depth > 0) {
        const double band = s.bandPower(0, 1.0 / (3.0 * depth), 1.0 / depth);
        j["chip_band_per_mm"] = {1e-3 / (3.0 * depth), 1e-3 / depth};
        j["chip_band_power_N2"] = band;
        j["chip_band_power_fraction"] = s.variance[0] > 0 ? band / s.variance[0] : 0.0;
    }
    if (depth > 0 && voxel > 0) {
        const PowerShares shares = powerShares(s, 0, voxel, depth);
        j["dominant_wavelength_mm"] = s.dominant[0] > 0 ? 1e3 / s.dominant[0] : 0.0;
        j["cell_scale_power_fraction"] = shares.cellScale;
        j["long_wave_power_fraction"] = shares.longWave;
    }
    j["settings"] = {{"from_mm", from * 1e3},
                     {"to_mm", to * 1e3},
                     {"samples", s.samples},
                     {"sample_mm", s.spacing * 1e3},
                     {"segment", s.segment},
                     {"segment_mm", double(s.segment) * s.spacing * 1e3},
                     {"overlap", s.segment > 0 ? double(s.segment - s.step) / double(s.segment) : 0.0},
                     {"noverlap", s.segment - s.step},
                     {"segments", s.segments},
                     {"window", "hann"},
                     {"detrend", "segment mean"},
                     {"speed_m_per_s", speed}};
    return j;
}

} // namespace jetpick
