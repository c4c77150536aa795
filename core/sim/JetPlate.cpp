#include "sim/JetPlate.h"

#include "convert/FromScene.h"
#include "coupling/RockWall.h"
#include "sph/Fluid.h"
#include "sph/Nozzle.h"

#include <algorithm>
#include <cmath>

namespace jetpick {

namespace {

/// A rigid plate under z = 0: three layers of wall particles on the particle lattice over the disc
/// of radius r, owner 0, and the disc under z = 0 as the solid behind them.
void addPlate(sph::WcsphFluid& fluid, double r, double dx) {
    fluid.setSolid([r2 = r * r](double x, double y, double z) { return z < 0.0 && x * x + y * y < r2; });
    const int m = int(std::ceil(r / dx));
    for (int i = -m; i < m; ++i)
        for (int j = -m; j < m; ++j) {
            const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
            if (x * x + y * y > r * r) continue;
            for (int l = 0; l < 3; ++l) fluid.wall().append(x, y, -(l + 0.5) * dx, 0);
        }
}

} // namespace

JetPlateResult runJetPlate(const SceneDesc& scene, double pressure, double plateRadius) {
    const sph::FluidParams fp = fluidParamsFromScene(scene.water);
    sph::WcsphFluid fluid(fp);
    const double dx = fp.spacing, radius = scene.jet.radius;
    JetPlateResult r;
    r.speed = scene.jet.velocityCoefficient * std::sqrt(pressure * 1e-6);

    addPlate(fluid, plateRadius, dx);

    sph::NozzleDesc nd;
    nd.exit = {0.0, 0.0, scene.jet.standoff};
    nd.axis = {0.0, 0.0, -1.0};
    nd.radius = radius;
    nd.speed = r.speed;
    sph::Nozzle nozzle(nd, dx);
    nozzle.prime(fluid);

    // Impact at standoff / v; the film settles within some tens of R / v.
    const double impact = scene.jet.standoff / r.speed, unit = radius / r.speed;
    r.averageFrom = impact + 15.0 * unit;
    r.averageTo = impact + 25.0 * unit;
    const double keep = plateRadius - 2.0 * fp.smoothingRatio * dx;
    double t = 0, forceSum = 0, pressureSum = 0, weight = 0;
    while (t < r.averageTo) {
        fluid.computeRates();
        nozzle.constrain(fluid);
        const double dt = fluid.stableTimeStep();
        // Axis pressure of this step.
        double axisP = 0;
        size_t axisCount = 0;
        // The stagnation point: the water within R/4 of the axis and one spacing of the plate.
        const auto& p = fluid.particles();
        for (size_t k = 0; k < p.size(); ++k)
            if (p.z[k] < dx && p.x[k] * p.x[k] + p.y[k] * p.y[k] < 0.0625 * radius * radius) {
                axisP += fluid.pressure()[k];
                ++axisCount;
            }
        if (axisCount) axisP /= double(axisCount);
        // The water pushes the plate down: report the magnitude.
        if (t >= impact && t < impact + unit) r.hammerPressure = std::max(r.hammerPressure, axisP);
        r.particleSteps += double(fluid.particles().size());
        r.particlesMax = std::max(r.particlesMax, fluid.particles().size());
        fluid.advance(dt);
        // The force of the step, the stops at the plate included.
        double fz = 0;
        for (const double f : fluid.wallForceZ()) fz += f;
        if (t >= r.averageFrom) {
            forceSum += -fz * dt;
            pressureSum += axisP * dt;
            weight += dt;
        }
        nozzle.emit(fluid, dt, {0.0, 0.0, 0.0});
        fluid.removeOutside({-keep, -keep, -2.0 * dx},
                            {keep, keep, scene.jet.standoff + (nd.bufferLayers + 2) * dx});
        t += dt;
        ++r.steps;
    }
    r.force = weight > 0 ? forceSum / weight : 0.0;
    r.stagnationPressure = weight > 0 ? pressureSum / weight : 0.0;
    return r;
}

WaterHammerResult runWaterHammer(const SceneDesc& scene, double pressure, double slabRadius, double length) {
    WaterHammerResult r;
    const sph::FluidParams fp = fluidParamsFromScene(scene.water);
    sph::WcsphFluid fluid(fp);
    const double dx = fp.spacing;
    r.speed = scene.jet.velocityCoefficient * std::sqrt(pressure * 1e-6);
    r.expectedShockSpeed = fp.eos.shockSpeed(r.speed);
    r.expectedPressure = fp.eos.rho0 * r.expectedShockSpeed * r.speed;

    addPlate(fluid, slabRadius + 3 * dx, dx);
    const int m = int(std::ceil(slabRadius / dx));
    for (int i = -m; i < m; ++i)
        for (int j = -m; j < m; ++j) {
            const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
            if (x * x + y * y > slabRadius * slabRadius) continue;
            for (int k = 0; (k + 0.5) * dx < length; ++k)
                fluid.particles().append(x, y, (k + 0.5) * dx, 0.0, 0.0, -r.speed, fp.eos.rho0, 0.0);
        }
    r.particles = fluid.particles().size();

    // The shock has formed after a few spacings of travel; the release from the edge reaches the
    // probe (r < slabRadius / 5) after (0.8 slabRadius) / c.
    r.windowFrom = 4.0 * dx / (r.expectedShockSpeed - r.speed);
    r.windowTo = std::min(0.8 * slabRadius / fp.eos.c, 0.8 * length / (r.expectedShockSpeed - r.speed));
    const double probe2 = 0.04 * slabRadius * slabRadius;
    double t = 0, pSum = 0, weight = 0;
    std::vector<double> times, fronts;
    while (t < r.windowTo) {
        fluid.computeRates();
        const double dt = fluid.stableTimeStep();
        if (t >= r.windowFrom) {
            // The front: the highest probe particle at more than half the expected pressure; the
            // plateau: the mean pressure of the probe particles between 2 dx above the plate and
            // 2 dx below the front.
            const auto& p = fluid.particles();
            double front = 0;
            for (size_t i = 0; i < p.size(); ++i)
                if (p.x[i] * p.x[i] + p.y[i] * p.y[i] < probe2 &&
                    fluid.pressure()[i] > 0.5 * r.expectedPressure)
                    front = std::max(front, p.z[i]);
            double sum = 0;
            size_t count = 0;
            for (size_t i = 0; i < p.size(); ++i)
                if (p.x[i] * p.x[i] + p.y[i] * p.y[i] < probe2 && p.z[i] > 2 * dx &&
                    p.z[i] < front - 2 * dx) {
                    sum += fluid.pressure()[i];
                    ++count;
                }
            if (count) {
                pSum += sum / double(count) * dt;
                weight += dt;
            }
            times.push_back(t);
            fronts.push_back(front);
        }
        fluid.advance(dt);
        t += dt;
        ++r.steps;
    }
    r.plateauPressure = weight > 0 ? pSum / weight : 0.0;
    // Least-squares slope of the front against time: the shock's speed up the (downward moving)
    // water column in the plate's frame is Us - v.
    if (times.size() > 2) {
        double st = 0, sz = 0, stt = 0, stz = 0;
        const double n = double(times.size());
        for (size_t k = 0; k < times.size(); ++k) {
            st += times[k];
            sz += fronts[k];
            stt += times[k] * times[k];
            stz += times[k] * fronts[k];
        }
        const double slope = (n * stz - st * sz) / (n * stt - st * st);
        r.shockSpeed = slope + r.speed;
    }
    return r;
}

namespace {

std::array<double, 3> rockMomentum(const RockModel& rock) {
    std::array<double, 3> p{0, 0, 0};
    for (size_t n = 0; n < rock.numNodes; ++n) {
        if (rock.nodeCellCount[n] == 0) continue;
        const double m = 1.0 / rock.invMassByCount[rock.nodeCellCount[n]];
        p[0] += m * rock.vx[n];
        p[1] += m * rock.vy[n];
        p[2] += m * rock.vz[n];
    }
    return p;
}

} // namespace

JetBlockResult runJetOnBlock(const SceneDesc& scene, double pressure, double length, double settle) {
    JetBlockResult r;
    const sph::FluidParams fp = fluidParamsFromScene(scene.water);
    sph::WcsphFluid fluid(fp);
    const double dx = fp.spacing, radius = scene.jet.radius;
    const double speed = scene.jet.velocityCoefficient * std::sqrt(pressure * 1e-6);

    // A free block 16 x 16 x 6 cells, its top face at z = 0.
    const double h = scene.rock.voxelSize;
    RockDynamics dyn = rockDynamicsFromScene(scene.rock);
    dyn.voxelSize = h;
    auto rock = buildRockModel(boxCells({-8, -8, -6}, {8, 8, 0}), rockMaterialFromScene(scene.rock, h), dyn);

    // The column on a square lattice, half a spacing above the top.
    const int m = int(std::ceil(radius / dx));
    for (int i = -m; i <= m; ++i)
        for (int j = -m; j <= m; ++j) {
            const double x = (i + 0.5) * dx, y = (j + 0.5) * dx;
            if (x * x + y * y > radius * radius) continue;
            for (int k = 0; (k + 0.5) * dx < length; ++k)
                fluid.particles().append(x, y, (k + 1.0) * dx, 0.0, 0.0, -speed, fp.eos.rho0, 0.0);
        }

    RockWall wall(dx, fluid.kernel().support());
    wall.trackPressure(scene.jet.porePressure);
    PorePressure pore;
    std::vector<WetCell> wet;
    const Box region{{-8 * h, -8 * h, -6 * h}, {8 * h, 8 * h, h}};
    fluid.setSolid([&rock](double x, double y, double z) { return inIntactRock(*rock, x, y, z); });
    wall.rebuild(*rock, region, fluid.wall());
    r.wallParticles = fluid.wall().size();

    const sph::FluidTotals w0 = fluid.totals();
    const std::array<double, 3> p0 = rockMomentum(*rock);
    const double end = length / speed + settle * radius / speed;
    size_t eroded = rock->erodedCells;
    std::vector<NodeLoad> loads;
    while (rock->time < end) {
        // Water substeps over one rock step; the last one lands on the step's end.
        double remaining = rock->dt, duration = 0;
        while (remaining > 0.0) {
            fluid.computeRates();
            const double dt = std::min(fluid.stableTimeStep(), remaining);
            fluid.advance(dt);
            wall.accumulate(fluid, dt);
            remaining -= dt;
            duration += dt;
            ++r.waterSteps;
        }
        const std::array<double, 3> f =
            wall.loads(*rock, duration, loads, scene.jet.porePressure ? &wet : nullptr);
        if (scene.jet.porePressure) {
            pore.loads(*rock, wet, loads);
            r.poreCellsMax = std::max(r.poreCellsMax, pore.cells());
        }
        r.impulseScale += (std::abs(f[0]) + std::abs(f[1]) + std::abs(f[2])) * rock->dt;
        for (size_t a = 0; a < 3; ++a) r.impulseToRock[a] += f[a] * rock->dt;
        rock->nodeLoads.clear();
        addNodeLoads(*rock, loads); // one entry per node (the pore loads share the wall's nodes)
        rockStep(*rock);
        ++r.rockSteps;
        if (rock->erodedCells != eroded) {
            eroded = rock->erodedCells;
            wall.rebuild(*rock, region, fluid.wall());
        } else {
            wall.follow(*rock, fluid.wall());
        }
    }
    const sph::FluidTotals w1 = fluid.totals();
    const std::array<double, 3> p1 = rockMomentum(*rock);
    for (size_t a = 0; a < 3; ++a) {
        r.waterChange[a] = w1.momentum[a] - w0.momentum[a];
        r.rockChange[a] = p1[a] - p0[a];
    }
    r.erodedCells = rock->erodedCells;
    return r;
}

} // namespace jetpick
