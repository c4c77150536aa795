// jetpick run for a "cut" scene: the pick's linear cut through the voxel rock.
#include "GrooveMesh.h"
#include "Output.h"
#include "Progress.h"
#include "RunCommon.h"
#include "SpectrumOut.h"
#include "sim/Cut.h"
#include "sim/CutReport.h"

#include <fmt/core.h>
#include <iostream>
#include <sstream>

namespace jetpick::driver {

void writeFinalManifest(RunContext& ctx) {
    ctx.manifest["end_time"] = isoTime(std::chrono::system_clock::now());
    writeTextAtomic(ctx.out + "/manifest.json", ctx.manifest.dump(2) + "\n");
}

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string forceCsv(const std::vector<ForceSample>& history, bool jet) {
    std::string s = jet ? "travel_mm,time_s,Fc_N,Fn_N,Fs_N,jet_Fz_N,jet_Fx_N,Fc_water_N\n"
                        : "travel_mm,time_s,Fc_N,Fn_N,Fs_N\n";
    s.reserve(history.size() * (jet ? 96 : 68));
    for (const ForceSample& f : history) {
        s += fmt::format("{:.6f},{:.9g},{:.6g},{:.6g},{:.6g}", f.travel * 1e3, f.time, f.fc, f.fn, f.fs);
        s += jet ? fmt::format(",{:.6g},{:.6g},{:.6g}\n", f.jetFz, f.jetFx, f.fcWater) : std::string("\n");
    }
    return s;
}

/// Mean of one member of the samples over [from, to] of travel.
double meanOver(const std::vector<ForceSample>& history, double ForceSample::*member, double from,
                double to) {
    double sum = 0;
    size_t n = 0;
    for (const ForceSample& f : history)
        if (f.travel >= from && f.travel <= to) {
            sum += f.*member;
            ++n;
        }
    return n ? sum / double(n) : 0.0;
}

} // namespace

int runCut(const SceneDesc& scene, RunContext& ctx) {
    const std::string& out = ctx.out;
    CutSimulation cut(scene);
    if (!ctx.quiet)
        std::cerr << fmt::format("jetpick: cut at d = {} mm over {} mm, voxel {} mm, pick speed {:.3g} m/s "
                                 "(speed-up {}), mass scaling {}, {} cells in the window, dt {:.3g} s, "
                                 "{} threads -> {}\n",
                                 scene.pick.depth * 1e3, scene.pick.travel * 1e3, scene.rock.voxelSize * 1e3,
                                 cut.speed(), scene.pick.speedUp, scene.rock.massScaling, cut.rock().numCells,
                                 cut.rock().dt, ctx.threads, out);

    // Said even with --quiet: a result with it on is not one to take for the rock's.
    if (scene.jet.porePressure && scene.jet.mode != "none")
        std::cerr << "jetpick: jet.pore_pressure is experimental: in a cut it fractures the whole band "
                     "(docs/decisions.md, \"Pore pressure\")\n";

    const int snapshots = scene.output.vtkSnapshots;
    std::vector<std::pair<double, std::string>> pvd;
    double outputSeconds = 0;
    int nextSnapshot = 0;
    Progress progress("cut", ctx.quiet);
    if (snapshots > 0) makeDirectory(out + "/vtk");
    std::vector<int> pvdParts;
    auto snapshot = [&] {
        const auto t0 = std::chrono::steady_clock::now();
        const std::string name = fmt::format("vtk/rock_{:06d}.vtu", cut.rock().step);
        writeRockVtu(out + "/" + name, cut.rock());
        pvd.emplace_back(cut.rock().time, name);
        pvdParts.push_back(0);
        if (const JetCut* jet = cut.jet()) {
            // The water of the same time, as part 1 of the series.
            const sph::WcsphFluid& f = jet->fluid();
            const sph::ParticleSet& p = f.particles();
            std::vector<double> pressure(p.size());
            for (size_t i = 0; i < p.size(); ++i)
                pressure[i] = f.params().eos.pressure(p.rho[i], f.params().eos.rho0 * p.energy[i]);
            const std::string water = fmt::format("vtk/water_{:06d}.vtp", cut.rock().step);
            writeParticlesVtp(out + "/" + water, {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &pressure, &p.rho});
            pvd.emplace_back(cut.rock().time, water);
            pvdParts.push_back(1);
        }
        writePvd(out + "/rock.pvd", pvd, pvdParts);
        outputSeconds += seconds(t0);
    };
    try {
        while (!cut.done()) {
            if (snapshots > 0 && cut.progress() * snapshots >= nextSnapshot) {
                snapshot();
                ++nextSnapshot;
            }
            cut.step();
            const ForceSample& f = cut.history().back();
            progress.update(cut.progress(),
                            fmt::format("travel {:.1f} mm  Fc {:.0f} N", f.travel * 1e3, f.fc));
        }
    } catch (const NumericalError& e) {
        progress.finish("failed");
        std::cerr << fmt::format(
            "jetpick: numerical failure at step {}, time {:.6g} s, pick travel {:.3f} mm: {}\n", e.step,
            e.time, cut.history().empty() ? 0.0 : cut.history().back().travel * 1e3, e.what());
        writeRockVtu(out + "/last_state.vtu", cut.rock());
        writeTextAtomic(out + "/force.csv", forceCsv(cut.history(), cut.jet() != nullptr));
        json summary = {{"status", "failed"},
                        {"error", e.what()},
                        {"failed_step", e.step},
                        {"failed_time_s", e.time},
                        {"version", ctx.version}};
        writeTextAtomic(out + "/summary.json", summary.dump(2) + "\n");
        return kNumerical;
    }
    RockModel& rock = cut.rock();
    updateEnergy(rock);
    if (snapshots > 0) snapshot();
    progress.finish(fmt::format("done, {} steps", rock.step));

    // Analysis: the steady part, its forces, the groove and the specific energy.
    const double d = scene.pick.depth, h = scene.rock.voxelSize;
    const auto& history = cut.history();
    const CutReport report = analyseCut(cut, d, h);
    const ForceStatistics& fs = report.force;
    const GrooveProfile& groove = report.groove;
    const std::vector<Ijk>& removed = report.removed;
    const double specificEnergy = report.specificEnergy; // J/m^3

    const auto t0 = std::chrono::steady_clock::now();
    writeTextAtomic(out + "/force.csv", forceCsv(history, cut.jet() != nullptr));
    {
        std::ostringstream os;
        os << "y_mm,z_mm\n";
        for (size_t i = 0; i < groove.y.size(); ++i)
            os << fmt::format("{:.4f},{:.4f}\n", groove.y[i] * 1e3, groove.z[i] * 1e3);
        writeTextAtomic(out + "/groove_profile.csv", os.str());
    }
    // The spectrum of the steady part (a cut too short for one has none).
    json spectrum = {{"dominant_freq_per_mm", nullptr}, {"dominant_freq_Hz", nullptr}};
    {
        std::vector<double> travel, fc, fn, fsl;
        for (const ForceSample& f : history) {
            if (!travel.empty() && f.travel <= travel.back()) continue;
            travel.push_back(f.travel);
            fc.push_back(f.fc);
            fn.push_back(f.fn);
            fsl.push_back(f.fs);
        }
        try {
            const ForceSpectrum sp = welchSpectrum(travel, {&fc, &fn, &fsl}, fs.steadyFrom, fs.steadyTo);
            writeTextAtomic(out + "/spectrum.csv", spectrumCsv(sp, scene.pick.speed));
            spectrum = spectrumJson(sp, scene.pick.speed, d, fs.steadyFrom, fs.steadyTo);
        } catch (const std::invalid_argument& e) {
            spectrum["note"] = e.what();
        }
    }
    const TriangleMesh mesh = grooveMesh(removed, h);
    writePly(out + "/groove.ply", mesh);
    writeStl(out + "/groove.stl", mesh);
    if (scene.output.vdb) writeRockVdb(out + "/rock.vdb", rock);
    outputSeconds += seconds(t0);

    double maxTensile = cut.maxTensile(), maxCompressive = cut.maxCompressive();
    {
        double hi, lo;
        principalStressRange(rock, hi, lo);
        maxTensile = std::max(maxTensile, hi);
        maxCompressive = std::min(maxCompressive, lo);
    }
    const double wall = seconds(ctx.wallStart);
    const CutSimulation::ModuleSeconds& modules = cut.moduleSeconds();
    json summary = {
        {"status", "completed"},
        {"scene_type", scene.type},
        {"mode", scene.jet.mode},
        {"pressure_MPa", scene.jet.mode == "none" ? 0.0 : scene.jet.pressure * 1e-6},
        {"depth_mm", d * 1e3},
        {"distance_mm", scene.jet.distance * 1e3},
        {"fidelity", ctx.fidelity},
        {"force",
         {{"cutting_mean_N", fs.cuttingMean},
          {"cutting_std_N", fs.cuttingStd},
          {"cutting_peak_N", fs.cuttingPeak},
          {"cutting_max_N", fs.cuttingMax},
          {"normal_mean_N", fs.normalMean},
          {"lateral_mean_N", fs.lateralMean},
          {"chips", fs.chips},
          {"chip_spacing_mm", fs.chipSpacing * 1e3},
          {"steady_from_mm", fs.steadyFrom * 1e3},
          {"steady_to_mm", fs.steadyTo * 1e3}}},
        {"groove",
         {{"area_mm2", groove.area * 1e6},
          {"width_mm", groove.width * 1e3},
          {"depth_mm", groove.depth * 1e3},
          {"volume_mm3", groove.volume * 1e9},
          {"slices", groove.slices}}},
        {"specific_energy_MJ_per_m3", specificEnergy * 1e-6},
        {"stress", {{"max_compressive_MPa", maxCompressive * 1e-6}, {"max_tensile_MPa", maxTensile * 1e-6}}},
        {"spectrum", spectrum},
        {"pick",
         {{"speed_m_per_s", cut.speed()},
          {"speed_up", scene.pick.speedUp},
          {"mass_scaling", scene.rock.massScaling},
          {"kinetic_to_internal", cut.kineticToInternal()},
          {"work_J", cut.pickWork()},
          {"penalty_stiffness_N_per_m", cut.penaltyStiffness()}}},
        {"energy", energyJson(rock.energy)},
        {"rock",
         {{"window_cells_max", cut.largestWindowCells()},
          {"window_moves", cut.windowRebuilds()},
          {"eroded_cells", removed.size()},
          {"eroded_by_tension", rock.erodedByCrack},
          {"voxel_mm", h * 1e3},
          {"erosion_crack_strain", rock.material.erosionCrackStrain},
          {"erosion_opening_mm", rock.material.erosionCrackStrain * h * 1e3},
          {"time_step_s", rock.dt},
          {"critical_time_step_s", rock.criticalDt},
          {"bytes_per_cell", double(rockMemoryBytes(rock)) / double(std::max<size_t>(rock.numCells, 1))}}},
        {"timing",
         {{"wall_s", wall},
          {"steps", rock.step},
          {"threads", ctx.threads},
          // Each kernel's throughput over its own module's time (the water's includes its walls
          // and loads), as jetpick bench reports it for its fixed blocks.
          {"rock_element_steps_per_s", modules.rock > 0 ? cut.elementSteps() / modules.rock : 0.0},
          {"sph_particle_steps_per_s",
           cut.jet() && modules.jet > 0 ? json(cut.jet()->particleSteps() / modules.jet) : json(nullptr)},
          {"per_module_s",
           {{"rock", modules.rock},
            {"pick", modules.pick},
            {"jet", modules.jet},
            {"output", outputSeconds}}}}},
        {"modules", {{"rock", true}, {"pick", true}, {"jet", cut.jet() != nullptr}}},
        {"version", ctx.version}};
    if (const JetCut* jet = cut.jet()) {
        const JetLayout& L = jet->layout();
        const double jx = meanOver(history, &ForceSample::jetFx, fs.steadyFrom, fs.steadyTo),
                     jy = meanOver(history, &ForceSample::jetFy, fs.steadyFrom, fs.steadyTo),
                     jz = meanOver(history, &ForceSample::jetFz, fs.steadyFrom, fs.steadyTo);
        const Vec3& e = L.direction;
        // The mean of a vector of the samples over the steady part.
        const auto steadyMean = [&](std::array<double, 3> ForceSample::*field) {
            std::array<double, 3> m{0, 0, 0};
            size_t k = 0;
            for (const ForceSample& f : history)
                if (f.travel >= fs.steadyFrom && f.travel <= fs.steadyTo) {
                    for (size_t a = 0; a < 3; ++a) m[a] += (f.*field)[a];
                    ++k;
                }
            for (auto& x : m) x /= double(std::max<size_t>(k, 1));
            return std::vector<double>{m[0], m[1], m[2]};
        };
        summary["jet"] = {
            // The push along the jet's axis, and the mean force's components.
            {"force_on_rock_mean_N", jx * e[0] + jy * e[1] + jz * e[2]},
            {"force_on_rock_x_mean_N", jx},
            {"force_on_rock_z_mean_N", jz},
            {"water_on_pick_Fc_mean_N", meanOver(history, &ForceSample::fcWater, fs.steadyFrom, fs.steadyTo)},
            {"water_on_pick_mean_N", steadyMean(&ForceSample::waterOnPick)},
            {"water_on_nozzle_mean_N", steadyMean(&ForceSample::nozzle)},
            {"pick_wall_particles", jet->pickWallParticles()},
            {"particles_in_pick_max", jet->particlesInPickMax()},
            {"particles_in_rock_max", jet->particlesInRockMax()},
            {"particles_stopped_at_wall", jet->stoppedAtWall()},
            {"stop_heat_J", jet->fluid().stopHeat()},
            {"particles_pushed_by_pick", jet->pushedByPick()},
            {"particles_max", jet->peakParticles()},
            {"particles_final", jet->fluid().particles().size()},
            {"particles_removed_outside", jet->removed().outside},
            {"particles_removed_settled", jet->removed().settled},
            {"particles_removed_squeezed", jet->removed().squeezed},
            {"particles_removed_compressed", jet->removed().compressed},
            {"particles_removed_overpacked", jet->removed().overpacked},
            {"particles_removed_escaped", jet->removed().escaped},
            {"compressed_density_kg_per_m3", jet->compressedDensity()},
            {"density_max_kg_per_m3", jet->densityMax()},
            {"wall_particles_final", jet->wallParticles()},
            {"water_steps", jet->waterSteps()},
            {"water_time_s", jet->waterTime()},
            {"coupling_rate", scene.jet.couplingRate},
            {"pore_pressure", scene.jet.porePressure},
            {"pore_cells_max", jet->poreCellsMax()},
            {"pore_cells_mean", jet->poreCellsMean()},
            {"pore_effective_max_MPa", jet->poreEffectiveMax() * 1e-6},
            {"speed_m_per_s", L.speed},
            {"exit_speed_mean_m_per_s", jet->meanExitSpeed()},
            {"exit_from_tip_mm", {L.exit[0] * 1e3, L.exit[1] * 1e3, L.exit[2] * 1e3}},
            {"aim_from_tip_mm", {L.aim[0] * 1e3, L.aim[1] * 1e3, L.aim[2] * 1e3}},
            {"particle_spacing_mm", scene.water.particleSpacing * 1e3}};
    }
    writeFinalManifest(ctx);
    writeTextAtomic(out + "/summary.json", summary.dump(2) + "\n"); // last: marks the run complete
    if (!ctx.quiet)
        std::cout << fmt::format(
            "cut d = {} mm: Fc mean {:.0f} N, mean peak {:.0f} N ({} chips), Fn mean {:.0f} N; "
            "groove {:.1f} mm2, specific energy {:.1f} MJ/m3; energy balance {:.1e}; "
            "wall {:.1f} s\n",
            d * 1e3, fs.cuttingMean, fs.cuttingPeak, fs.chips, fs.normalMean, groove.area * 1e6,
            specificEnergy * 1e-6, rock.energy.balanceErrorRel(), wall);
    return kOk;
}

} // namespace jetpick::driver
