// jetpick run for a "cut" scene: the pick's linear cut through the voxel rock.
#include "GrooveMesh.h"
#include "Output.h"
#include "Progress.h"
#include "RunCommon.h"
#include "Snapshots.h"
#include "SummaryFile.h"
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

std::string chipsCsv(const std::vector<ChipRecord>& chips) {
    std::string s = "travel_mm,volume_mm3,length_mm,width_mm,thickness_mm,mass_g,cells,intact,x_mm,y_mm,z_mm,"
                    "energy_J\n";
    for (const ChipRecord& c : chips)
        s += fmt::format("{:.4f},{:.6g},{:.4f},{:.4f},{:.4f},{:.6g},{},{},{:.4f},{:.4f},{:.4f},{:.6g}\n",
                         c.travel * 1e3, c.volume * 1e9, c.length * 1e3, c.width * 1e3, c.thickness * 1e3,
                         c.mass * 1e3, c.cells, c.intact ? 1 : 0, c.centre[0] * 1e3, c.centre[1] * 1e3,
                         c.centre[2] * 1e3, c.energy);
    return s;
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
                     "(docs/decisions/pore-pressure.md)\n";

    SnapshotSeries snapshots(out, scene.output.vtkSnapshots);
    double outputSeconds = 0;
    Progress progress("cut", ctx.quiet);
    try {
        while (!cut.done()) {
            snapshots.maybe(cut.progress(), cut.rock(), cut.jet());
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
        writeSummary(out + "/summary.json", failedRun(e.what(), e.step, e.time), ctx.version);
        return kNumerical;
    }
    RockModel& rock = cut.rock();
    updateEnergy(rock);
    snapshots.write(rock, cut.jet());
    progress.finish(fmt::format("done, {} steps", rock.step));

    // The record: the steady part, its forces, the groove, the specific energy, the spectrum.
    const CutReport report = analyseCut(cut, scene.pick.depth, scene.rock.voxelSize);
    RunSummary summary = summarizeCut(scene, cut, report);
    CutRecord& record = *summary.cut;
    record.fidelity = ctx.fidelity;

    const auto t0 = std::chrono::steady_clock::now();
    writeTextAtomic(out + "/force.csv", forceCsv(cut.history(), cut.jet() != nullptr));
    writeTextAtomic(out + "/chips.csv", chipsCsv(cut.chips()));
    {
        const GrooveProfile& groove = record.groove;
        std::ostringstream os;
        os << "y_mm,z_mm\n";
        for (size_t i = 0; i < groove.y.size(); ++i)
            os << fmt::format("{:.4f},{:.4f}\n", groove.y[i] * 1e3, groove.z[i] * 1e3);
        writeTextAtomic(out + "/groove_profile.csv", os.str());
    }
    if (record.spectrum)
        writeTextAtomic(out + "/spectrum.csv", spectrumCsv(*record.spectrum, scene.pick.speed));
    const TriangleMesh mesh = grooveMesh(report.removed, scene.rock.voxelSize);
    writePly(out + "/groove.ply", mesh);
    writeStl(out + "/groove.stl", mesh);
    if (scene.output.vdb) writeRockVdb(out + "/rock.vdb", rock);
    outputSeconds += seconds(t0);

    summary.timing.wall = seconds(ctx.wallStart);
    summary.timing.threads = ctx.threads;
    summary.timing.output = outputSeconds + snapshots.seconds();
    writeFinalManifest(ctx);
    writeSummary(out + "/summary.json", summary, ctx.version); // last: marks the run complete
    if (!ctx.quiet) {
        const ForceStatistics& fs = record.force;
        std::cout << fmt::format("cut d = {} mm: Fc mean {:.0f} N, mean peak {:.0f} N, {} chips {:.1f} mm "
                                 "apart, Fn mean {:.0f} N; "
                                 "groove {:.1f} mm2, specific energy {:.1f} MJ/m3; energy balance {:.1e}; "
                                 "wall {:.1f} s\n",
                                 scene.pick.depth * 1e3, fs.cuttingMean, fs.cuttingPeak, record.chips.count,
                                 record.chips.meanSpacing * 1e3, fs.normalMean, record.groove.area * 1e6,
                                 record.specificEnergy * 1e-6, rock.energy.balanceErrorRel(),
                                 summary.timing.wall);
    }
    return kOk;
}

} // namespace jetpick::driver
