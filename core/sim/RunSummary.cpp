#include "sim/RunSummary.h"

#include "sim/CutReport.h"
#include "sim/Kerf.h"
#include "sim/Specimen.h"

#include <algorithm>
#include <stdexcept>

namespace jetpick {
namespace {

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

/// Mean of a vector member of the samples over [from, to] of travel.
std::array<double, 3> meanOver(const std::vector<ForceSample>& history,
                               std::array<double, 3> ForceSample::*field, double from, double to) {
    std::array<double, 3> m{0, 0, 0};
    size_t k = 0;
    for (const ForceSample& f : history)
        if (f.travel >= from && f.travel <= to) {
            for (size_t a = 0; a < 3; ++a) m[a] += (f.*field)[a];
            ++k;
        }
    for (auto& x : m) x /= double(std::max<size_t>(k, 1));
    return m;
}

LoadCapRecord loadCapRecord(const RockWall& wall) {
    LoadCapRecord r;
    r.cap = wall.loadCap();
    r.filter = wall.loadFilter();
    r.delivered = wall.delivered();
    r.lost = wall.withheld() + wall.held();
    r.cellLoads = wall.cellLoads();
    r.capped = wall.cappedLoads();
    return r;
}

JetRecord jetRecord(const SceneDesc& scene, const JetCut& jet, const std::vector<ForceSample>& history,
                    double from, double to) {
    const JetLayout& L = jet.layout();
    JetRecord r;
    const double jx = meanOver(history, &ForceSample::jetFx, from, to),
                 jy = meanOver(history, &ForceSample::jetFy, from, to),
                 jz = meanOver(history, &ForceSample::jetFz, from, to);
    const Vec3& e = L.direction;
    r.forceOnRockAlongJet = jx * e[0] + jy * e[1] + jz * e[2];
    r.forceOnRockX = jx;
    r.forceOnRockZ = jz;
    r.waterOnPickFc = meanOver(history, &ForceSample::fcWater, from, to);
    r.waterOnPick = meanOver(history, &ForceSample::waterOnPick, from, to);
    r.waterOnNozzle = meanOver(history, &ForceSample::nozzle, from, to);
    r.pickWallParticles = jet.pickWallParticles();
    r.particlesInPickMax = jet.particlesInPickMax();
    r.particlesInRockMax = jet.particlesInRockMax();
    r.stoppedAtWall = jet.stoppedAtWall();
    r.stopHeat = jet.fluid().stopHeat();
    r.pushedByPick = jet.pushedByPick();
    r.particlesMax = jet.peakParticles();
    r.particlesFinal = jet.fluid().particles().size();
    r.removed = jet.removed();
    r.compressedDensity = jet.compressedDensity();
    r.densityMax = jet.densityMax();
    r.wallParticlesFinal = jet.wallParticles();
    r.waterSteps = jet.waterSteps();
    r.waterTime = jet.waterTime();
    r.couplingRate = scene.jet.couplingRate;
    r.porePressure = scene.jet.porePressure;
    r.poreCellsMax = jet.poreCellsMax();
    r.poreCellsMean = jet.poreCellsMean();
    r.poreEffectiveMax = jet.poreEffectiveMax();
    r.erosionLaw = jet.erosion().law();
    r.erosionBedSpeed = bedSpeedOnWaterClock(r.erosionLaw, scene.pick.speedUp, scene.jet.couplingRate);
    r.erosionPressureMax = jet.erosion().pressureMax();
    r.erosionPartialVolume = jet.erosion().partialVolume(scene.rock.voxelSize);
    r.loadCap = loadCapRecord(jet.rockWall());
    r.speed = L.speed;
    r.exitSpeedMean = jet.meanExitSpeed();
    r.exitFromTip = L.exit;
    r.aimFromTip = L.aim;
    r.particleSpacing = scene.water.particleSpacing;
    return r;
}

} // namespace

RunSummary failedRun(const std::string& error, size_t step, double time) {
    RunSummary s;
    s.status = "failed";
    s.error = error;
    s.failedStep = step;
    s.failedTime = time;
    return s;
}

RunSummary summarizeCut(const SceneDesc& scene, const CutSimulation& cut, const CutReport& report) {
    RunSummary s;
    s.sceneType = scene.type;
    s.mode = scene.jet.mode;
    const RockModel& rock = cut.rock();
    CutRecord c;
    c.pressure = scene.jet.mode == "none" ? 0.0 : scene.jet.pressure;
    c.depth = scene.pick.depth;
    c.distance = scene.jet.distance;
    c.force = report.force;
    c.groove = report.groove;
    c.specificEnergy = report.specificEnergy;
    c.chips = report.chips;
    c.chipSieve = kChipSieveDepths * c.depth;
    c.physicalSpeed = scene.pick.speed;
    // The spectrum of the steady part (a cut too short for one has none).
    {
        std::vector<double> travel, fc, fn, fsl;
        for (const ForceSample& f : cut.history()) {
            if (!travel.empty() && f.travel <= travel.back()) continue;
            travel.push_back(f.travel);
            fc.push_back(f.fc);
            fn.push_back(f.fn);
            fsl.push_back(f.fs);
        }
        try {
            c.spectrum = welchSpectrum(travel, {&fc, &fn, &fsl}, c.force.steadyFrom, c.force.steadyTo);
        } catch (const std::invalid_argument& e) {
            c.spectrumNote = e.what();
        }
    }
    c.pickSpeed = cut.speed();
    c.speedUp = scene.pick.speedUp;
    c.massScaling = scene.rock.massScaling;
    c.kineticToInternal = cut.kineticToInternal();
    c.pickWork = cut.pickWork();
    c.contactFrictionWork = cut.contactFrictionWork();
    c.contactPenaltyEnergy = cut.contactPenaltyEnergy();
    c.contactToRock = cut.contactWorkOnRock();
    c.contactLost = c.pickWork - c.contactFrictionWork - c.contactPenaltyEnergy - c.contactToRock;
    c.penaltyStiffness = cut.penaltyStiffness();
    c.windowCellsMax = cut.largestWindowCells();
    c.windowMoves = cut.windowRebuilds();
    c.erodedCells = report.removed.size();
    c.erodedByTension = rock.erodedByCrack;
    c.erodedByJet = rock.erodedByJet;
    c.voxelSize = scene.rock.voxelSize;
    c.erosionCrackStrain = rock.material.erosionCrackStrain;
    c.timeStep = rock.dt;
    c.criticalTimeStep = rock.criticalDt;
    c.bytesPerCell = double(rockMemoryBytes(rock)) / double(std::max<size_t>(rock.numCells, 1));
    if (const JetCut* jet = cut.jet())
        c.jet = jetRecord(scene, *jet, cut.history(), c.force.steadyFrom, c.force.steadyTo);

    // The largest principal stresses: those sampled through the run and the final state's.
    double hi, lo;
    principalStressRange(rock, hi, lo);
    s.stress.maxTensile = std::max(cut.maxTensile(), hi);
    s.stress.maxCompressive = std::min(cut.maxCompressive(), lo);
    s.energy = rock.energy;
    const CutSimulation::ModuleSeconds& modules = cut.moduleSeconds();
    s.timing.steps = rock.step;
    // Each kernel's throughput over its own module's time (the water's includes its walls and
    // loads), as jetpick bench reports it for its fixed blocks.
    s.timing.rockElementStepsPerS = modules.rock > 0 ? cut.elementSteps() / modules.rock : 0.0;
    if (cut.jet() && modules.jet > 0)
        s.timing.sphParticleStepsPerS = cut.jet()->particleSteps() / modules.jet;
    s.timing.rock = modules.rock;
    s.timing.pick = modules.pick;
    s.timing.jet = modules.jet;
    s.cut = std::move(c);
    return s;
}

RunSummary summarizeSpecimen(const SceneDesc& scene, const SpecimenTest& test, const StressRange& stress,
                             double rockSeconds) {
    RunSummary s;
    s.sceneType = scene.type;
    s.mode = scene.jet.mode;
    const RockModel& rock = test.rock();
    SpecimenRecord r;
    r.test = scene.specimen.test;
    r.peakStress = test.peakStress();
    r.expectedPeak = test.tension() ? scene.rock.tensileStrength : scene.rock.ucs;
    r.strainAtPeak = test.strainAtPeak();
    r.finalStrain = test.strain();
    r.dissipatedPerArea = test.dissipatedPerArea();
    r.length = test.length();
    r.crossSection = test.crossSection();
    r.cells = rock.numCells;
    r.nodes = rock.numNodes;
    r.erodedCells = rock.erodedCells;
    r.removedNodes = rock.removedNodes;
    r.voxelSize = scene.rock.voxelSize;
    r.timeStep = rock.dt;
    r.criticalTimeStep = rock.criticalDt;
    r.massScaling = scene.rock.massScaling;
    r.bytesPerCell = double(rockMemoryBytes(rock)) / double(rock.numCells);
    s.specimen = std::move(r);
    s.stress = stress;
    s.energy = rock.energy;
    s.timing.steps = rock.step;
    s.timing.rockElementStepsPerS =
        rockSeconds > 0 ? double(rock.numCells) * double(rock.step) / rockSeconds : 0.0;
    s.timing.rock = rockSeconds;
    return s;
}

RunSummary summarizeKerf(const SceneDesc& scene, const KerfSimulation& kerf, double runSeconds) {
    const RockModel& rock = kerf.rock();
    const KerfProfile p = kerf.profile();
    RunSummary s;
    s.sceneType = scene.type;
    s.mode = "kerf";
    s.energy = rock.energy;
    s.timing.steps = rock.step;
    s.timing.rock = runSeconds;
    KerfRecord k;
    k.pressure = scene.jet.pressure;
    k.depth = p.maxDepth;
    k.width = p.width;
    k.area = p.area;
    k.measuredFrom = p.from;
    k.measuredTo = p.to;
    const KerfSimulation::AxisDepth axis = kerf.axisDepth(p.from, p.to);
    k.axisDepth = axis.mean;
    k.axisDepthSd = axis.sd;
    k.removedVolume = kerf.removedVolume();
    k.erodedCells = rock.erodedCells;
    k.erodedByJet = rock.erodedByJet;
    k.erodedByTension = rock.erodedByCrack;
    k.jetRadius = scene.jet.radius;
    k.jetSpeed = kerf.jet().layout().speed;
    k.standoff = scene.jet.standoff;
    k.couplingRate = scene.jet.couplingRate;
    k.meanPush = kerf.meanPush();
    k.waterSteps = kerf.waterSteps();
    k.law = kerf.jet().erosion().law();
    k.pressureMax = kerf.jet().erosion().pressureMax();
    k.partialVolume = kerf.jet().erosion().partialVolume(scene.rock.voxelSize);
    k.bedSpeed = bedSpeedOnWaterClock(k.law, scene.pick.speedUp, scene.jet.couplingRate);
    k.loadCap = loadCapRecord(kerf.jet().rockWall());
    k.physicalSpeed = scene.pick.speed;
    k.speedUp = scene.pick.speedUp;
    k.travel = kerf.travel();
    k.physicalTime = rock.time * scene.pick.speedUp;
    k.voxelSize = scene.rock.voxelSize;
    k.timeStep = rock.dt;
    k.cells = rock.numCells;
    s.kerf = k;
    return s;
}

} // namespace jetpick
