#include "sim/Bench.h"

#include "convert/FromScene.h"
#include "rock/RockModel.h"
#include "scene/SceneDesc.h"
#include "sph/Fluid.h"

#include <algorithm>
#include <chrono>
#include <omp.h>
#include <random>

namespace jetpick {

std::vector<BenchFigure> benchRock(const BenchOptions& opt) {
    const RockDesc rock; // the study's rock
    const int n = opt.cellsPerEdge;
    auto m = buildRockModel(boxCells({0, 0, -n}, {n, n, 0}), rockMaterialFromScene(rock, rock.voxelSize),
                            rockDynamicsFromScene(rock));

    // A platen indents the top at 1 m/s and the block starts with random velocities of up to
    // 0.1 m/s: the platen crushes and cracks the cells under it while the rest of the block
    // carries elastic waves, as in a cut.
    std::mt19937 rng(7u);
    for (size_t i = 0; i < m->numNodes; ++i) {
        m->vx[i] = (double(rng() % 2001) - 1000.0) * 1e-4;
        m->vy[i] = (double(rng() % 2001) - 1000.0) * 1e-4;
        m->vz[i] = (double(rng() % 2001) - 1000.0) * 1e-4;
    }
    VelocityBoundary platen{"platen", {}, 2, -1.0, 0.0, 0.0};
    VelocityBoundary base{"base", {}, 2, 0.0, 0.0, 0.0};
    for (size_t i = 0; i < m->numNodes; ++i) {
        const Ijk& p = m->topology.nodeIjk[i];
        const bool centre = std::abs(p.i - n / 2) < n / 6 && std::abs(p.j - n / 2) < n / 6;
        if (p.k == 0 && centre) platen.nodes.push_back(uint32_t(i));
        if (p.k == -n) base.nodes.push_back(uint32_t(i));
    }
    m->velocityBoundaries = {platen, base};

    for (int s = 0; s < 10; ++s) rockStep(*m); // warm caches and page in
    const size_t returnsBefore = m->plasticReturns, stepsBefore = m->step;
    std::vector<double> rates;
    for (int r = 0; r < opt.repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int s = 0; s < opt.steps; ++s) rockStep(*m);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(double(m->numCells) * opt.steps / wall);
    }
    std::sort(rates.begin(), rates.end());
    const double median = rates[rates.size() / 2];
    return {
        {"rock_element_steps_per_s", median, "1/s"},
        {"rock_element_steps_per_s_min", rates.front(), "1/s"},
        {"rock_element_steps_per_s_max", rates.back(), "1/s"},
        {"rock_bytes_per_element", double(rockMemoryBytes(*m)) / double(m->numCells), "B"},
        {"rock_cells", double(m->numCells), "-"},
        {"rock_eroded_cells", double(m->erodedCells), "-"},
        {"rock_return_fraction",
         double(m->plasticReturns - returnsBefore) / (double(m->numCells) * double(m->step - stepsBefore)),
         "-"},
        {"threads", double(omp_get_max_threads()), "-"}};
}

std::vector<BenchFigure> benchSph(const BenchOptions& opt) {
    const sph::FluidParams fp = fluidParamsFromScene(WaterDesc{}); // the scene's water
    sph::WcsphFluid fluid(fp);
    const int n = opt.particlesPerEdge;
    const double dx = fp.spacing;
    std::mt19937 rng(3u);
    const auto u = [&] { return (double(rng() % 2001) - 1000.0) * 1e-3; };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k)
                fluid.particles().append((i + 0.1 * u()) * dx, (j + 0.1 * u()) * dx, (k + 0.1 * u()) * dx,
                                         u(), u(), u(), fp.eos.rho0 * (1.0 + 1e-3 * u()), 0.0);
    const size_t count = fluid.particles().size();

    // Neighbours within the support, counted once through the cell list.
    fluid.computeRates();
    size_t neighbours = 0;
    {
        const sph::ParticleSet& p = fluid.particles();
        sph::CellList cells;
        cells.build(p.x.data(), p.y.data(), p.z.data(), count, fluid.kernel().support());
        std::vector<size_t> cellOf(count);
        for (size_t c = 0; c < cells.cells(); ++c)
            for (uint32_t i = cells.cellStart(c); i < cells.cellStart(c + 1); ++i)
                cellOf[cells.order()[i]] = c;
        const double s2 = fluid.kernel().support2;
        for (size_t i = 0; i < count; ++i)
            for (const auto& r : cells.neighbourRanges(cellOf[i]))
                for (uint32_t m = r[0]; m < r[1]; ++m) {
                    const size_t j = cells.order()[m];
                    const double ddx = p.x[i] - p.x[j], ddy = p.y[i] - p.y[j], ddz = p.z[i] - p.z[j];
                    neighbours += (j != i && ddx * ddx + ddy * ddy + ddz * ddz < s2);
                }
    }
    const size_t candidates = fluid.pairsEvaluated();

    std::vector<double> rates;
    for (int r = 0; r < opt.repeats; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int s = 0; s < opt.sphSteps; ++s) {
            fluid.computeRates();
            fluid.advance(fluid.stableTimeStep());
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        rates.push_back(double(count) * opt.sphSteps / wall);
    }
    std::sort(rates.begin(), rates.end());
    return {{"sph_particle_steps_per_s", rates[rates.size() / 2], "1/s"},
            {"sph_particle_steps_per_s_min", rates.front(), "1/s"},
            {"sph_particle_steps_per_s_max", rates.back(), "1/s"},
            {"sph_particles", double(count), "-"},
            {"sph_neighbours_mean", double(neighbours) / double(count), "-"},
            {"sph_candidates_mean", double(candidates) / double(count), "-"}};
}

} // namespace jetpick
