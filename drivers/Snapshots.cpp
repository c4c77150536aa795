#include "Snapshots.h"

#include "Output.h"

#include <chrono>
#include <fmt/core.h>

namespace jetpick::driver {

SnapshotSeries::SnapshotSeries(std::string out, int count) : mOut(std::move(out)), mCount(count) {
    if (mCount > 0) makeDirectory(mOut + "/vtk");
}

void SnapshotSeries::maybe(double progress, const RockModel& rock, const JetCut* jet) {
    if (mCount > 0 && progress * mCount >= mNext) {
        write(rock, jet);
        ++mNext;
    }
}

void SnapshotSeries::write(const RockModel& rock, const JetCut* jet) {
    if (mCount <= 0) return;
    const auto t0 = std::chrono::steady_clock::now();
    const std::string name = fmt::format("vtk/rock_{:06d}.vtu", rock.step);
    writeRockVtu(mOut + "/" + name, rock);
    mPvd.emplace_back(rock.time, name);
    mParts.push_back(0);
    if (jet) {
        // The water of the same time, as part 1 of the series.
        const sph::WcsphFluid& f = jet->fluid();
        const sph::ParticleSet& p = f.particles();
        std::vector<double> pressure(p.size());
        for (size_t i = 0; i < p.size(); ++i)
            pressure[i] = f.params().eos.pressure(p.rho[i], f.params().eos.rho0 * p.energy[i]);
        const std::string water = fmt::format("vtk/water_{:06d}.vtp", rock.step);
        writeParticlesVtp(mOut + "/" + water, {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &pressure, &p.rho});
        mPvd.emplace_back(rock.time, water);
        mParts.push_back(1);
    }
    writePvd(mOut + "/rock.pvd", mPvd, mParts);
    mSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace jetpick::driver
