// jetpick run for a "kerf" scene: the jet alone slotting the rock (sim/Kerf.h).
#include "Output.h"
#include "Progress.h"
#include "RunCommon.h"
#include "Snapshots.h"
#include "SummaryFile.h"
#include "sim/Kerf.h"
#include "sim/RunSummary.h"

#include <chrono>
#include <fmt/core.h>
#include <iostream>
#include <sstream>

namespace jetpick::driver {

int runKerf(const SceneDesc& scene, RunContext& ctx) {
    const std::string& out = ctx.out;
    KerfSimulation kerf(scene);
    const RockModel& rock = kerf.rock();
    if (!ctx.quiet)
        std::cerr << fmt::format("jetpick: kerf, jet {} MPa, {} cells of {} mm, traverse {} m/min x {}, "
                                 "{} threads -> {}\n",
                                 scene.jet.pressure * 1e-6, rock.numCells, scene.rock.voxelSize * 1e3,
                                 scene.pick.speed * 60.0, scene.pick.speedUp, ctx.threads, out);
    Progress progress("run", ctx.quiet);
    SnapshotSeries snapshots(out, scene.output.vtkSnapshots);
    double runSeconds = 0;
    try {
        while (!kerf.done()) {
            snapshots.maybe(kerf.progress(), rock, &kerf.jet());
            const auto t0 = std::chrono::steady_clock::now();
            kerf.step();
            runSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            // The last sample of the kerf under the axis (sim/Kerf.h takes one every few steps).
            if (kerf.history().empty()) continue;
            const KerfSample& s = kerf.history().back();
            progress.update(kerf.progress(), fmt::format("depth {:.2f} mm, bottom {:.1f} MPa", s.depth * 1e3,
                                                         s.pressure * 1e-6));
        }
    } catch (const NumericalError& e) {
        progress.finish("failed");
        std::cerr << fmt::format("jetpick: numerical failure at step {}, time {:.6g} s: {}\n", e.step, e.time,
                                 e.what());
        writeSummary(out + "/summary.json", failedRun(e.what(), e.step, e.time), ctx.version);
        return kNumerical;
    }
    updateEnergy(kerf.rock());
    snapshots.write(rock, &kerf.jet());
    const KerfProfile p = kerf.profile();
    progress.finish(fmt::format("done, {} steps, kerf {:.2f} mm deep, {:.2f} mm wide", rock.step,
                                p.maxDepth * 1e3, p.width * 1e3));

    std::ostringstream profile, history;
    profile << "y_mm,depth_mm\n";
    for (size_t j = 0; j < p.y.size(); ++j)
        profile << fmt::format("{:.4f},{:.5f}\n", p.y[j] * 1e3, p.depth[j] * 1e3);
    history << "travel_mm,axis_depth_mm,bottom_pressure_MPa\n";
    for (const KerfSample& s : kerf.history())
        history << fmt::format("{:.5f},{:.5f},{:.4f}\n", s.travel * 1e3, s.depth * 1e3, s.pressure * 1e-6);
    writeTextAtomic(out + "/kerf_profile.csv", profile.str());
    writeTextAtomic(out + "/kerf_history.csv", history.str());
    // The cells the water reached or has eroded into, at the end: where the water's pressure stands.
    std::ostringstream cells;
    cells << "x_mm,y_mm,z_mm,eroded_depth_mm,pressure_MPa,pore_MPa\n";
    const double h = scene.rock.voxelSize;
    for (const JetErosion::Tracked& c : kerf.jet().erosion().trackedCells())
        cells << fmt::format("{:.4f},{:.4f},{:.4f},{:.5f},{:.4f},{:.4f}\n", (c.ijk.i + 0.5) * h * 1e3,
                             (c.ijk.j + 0.5) * h * 1e3, (c.ijk.k + 0.5) * h * 1e3, c.depth * 1e3,
                             c.pressure * 1e-6, c.pore * 1e-6);
    writeTextAtomic(out + "/kerf_cells.csv", cells.str());

    RunSummary summary = summarizeKerf(scene, kerf, runSeconds);
    summary.timing.wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.wallStart).count();
    summary.timing.threads = ctx.threads;
    summary.timing.output = snapshots.seconds();
    writeFinalManifest(ctx);
    writeSummary(out + "/summary.json", summary, ctx.version); // last: marks the run complete
    if (!ctx.quiet)
        std::cout << fmt::format("kerf: {:.2f} mm deep, {:.2f} mm wide ({:.2f} jet diameters), {:.2f} mm^2; "
                                 "wall {:.1f} s\n",
                                 p.maxDepth * 1e3, p.width * 1e3, p.width / (2.0 * scene.jet.radius),
                                 p.area * 1e6, summary.timing.wall);
    return kOk;
}

} // namespace jetpick::driver
