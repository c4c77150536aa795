// jetpick run for a "specimen" scene: a laboratory test of the rock alone.
#include "Output.h"
#include "Progress.h"
#include "RunCommon.h"
#include "SummaryFile.h"
#include "sim/RunSummary.h"
#include "sim/Specimen.h"

#include <algorithm>
#include <chrono>
#include <fmt/core.h>
#include <iostream>
#include <sstream>

namespace jetpick::driver {

int runSpecimen(const SceneDesc& scene, RunContext& ctx) {
    const std::string& out = ctx.out;
    const int threads = ctx.threads;
    SpecimenTest test(scene.specimen, scene.rock);
    RockModel& rock = test.rock();
    if (!ctx.quiet)
        std::cerr << fmt::format("jetpick: specimen {} test, {} cells, {} nodes, voxel {} mm, dt {:.3g} s, "
                                 "{} threads -> {}\n",
                                 scene.specimen.test, rock.numCells, rock.numNodes,
                                 scene.rock.voxelSize * 1e3, rock.dt, threads, out);

    // The loop: step, record the history, write snapshots.
    const size_t planned = std::max<size_t>(test.plannedSteps(), 1);
    const size_t historyEvery = std::max<size_t>(1, planned / size_t(scene.output.historyPoints));
    const int snapshots = scene.output.vtkSnapshots;
    const size_t snapshotEvery = snapshots > 0 ? std::max<size_t>(1, planned / size_t(snapshots)) : 0;
    std::vector<std::pair<double, std::string>> pvd;
    std::ostringstream history;
    history << "step,time_s,strain,stress_MPa,external_work_J,kinetic_J,dissipated_J,eroded_cells\n";
    double maxTensile = 0, maxCompressive = 0;
    double rockSeconds = 0, outputSeconds = 0;
    Progress progress("run", ctx.quiet);
    if (snapshots > 0) makeDirectory(out + "/vtk");

    auto snapshot = [&](const std::string& name) {
        const auto t0 = std::chrono::steady_clock::now();
        writeRockVtu(out + "/vtk/" + name, rock);
        pvd.emplace_back(rock.time, "vtk/" + name);
        writePvd(out + "/rock.pvd", pvd);
        outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    auto record = [&] {
        double hi, lo;
        principalStressRange(rock, hi, lo);
        maxTensile = std::max(maxTensile, hi);
        maxCompressive = std::min(maxCompressive, lo);
        history << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", rock.step, rock.time,
                               test.strain(), test.stress() * 1e-6, rock.energy.externalWork,
                               rock.energy.kinetic, rock.energy.dissipated(), rock.erodedCells);
    };

    if (snapshots > 0) snapshot("rock_000000.vtu");
    try {
        while (!test.done()) {
            const auto t0 = std::chrono::steady_clock::now();
            test.step();
            rockSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (rock.step % historyEvery == 0) {
                updateEnergy(rock);
                record();
            }
            if (snapshotEvery && rock.step % snapshotEvery == 0)
                snapshot(fmt::format("rock_{:06d}.vtu", rock.step));
            progress.update(test.progress(), fmt::format("strain {:.2e} stress {:.2f} MPa", test.strain(),
                                                         test.stress() * 1e-6));
        }
    } catch (const NumericalError& e) {
        progress.finish("failed");
        std::cerr << fmt::format("jetpick: numerical failure at step {}, time {:.6g} s: {}\n", e.step, e.time,
                                 e.what());
        // The last state, for a look at what went wrong.
        writeRockVtu(out + "/last_state.vtu", rock);
        writeSummary(out + "/summary.json", failedRun(e.what(), e.step, e.time), ctx.version);
        return kNumerical;
    }
    updateEnergy(rock);
    record();
    if (snapshots > 0 && (pvd.empty() || pvd.back().first != rock.time))
        snapshot(fmt::format("rock_{:06d}.vtu", rock.step));
    progress.finish(fmt::format("done, {} steps, peak {:.3f} MPa", rock.step, test.peakStress() * 1e-6));

    // The outputs; the summary last.
    const auto t0 = std::chrono::steady_clock::now();
    writeTextAtomic(out + "/specimen.csv", history.str());
    if (scene.output.vdb) writeRockVdb(out + "/rock.vdb", rock);
    outputSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.wallStart).count();
    RunSummary summary = summarizeSpecimen(scene, test, {maxCompressive, maxTensile}, rockSeconds);
    summary.timing.wall = wall;
    summary.timing.threads = threads;
    summary.timing.output = outputSeconds;
    writeFinalManifest(ctx);
    writeSummary(out + "/summary.json", summary, ctx.version); // last: marks the run complete
    if (!ctx.quiet)
        std::cout << fmt::format("{} test: peak {:.3f} MPa (expected {:.3f}), energy balance error {:.2e}, "
                                 "wall {:.1f} s\n",
                                 scene.specimen.test, test.peakStress() * 1e-6,
                                 summary.specimen->expectedPeak * 1e-6, rock.energy.balanceErrorRel(), wall);
    return kOk;
}

} // namespace jetpick::driver
