#pragma once
// The record of a run: what summary.json says, as typed values in SI units. The simulation fills it
// (summarizeCut(), summarizeSpecimen(), summarizeKerf()); the driver adds the run's wall time, its threads
// and the output's seconds; io/SummaryFile.h writes it, in the file's units, for every scene type. One owner:
// a new figure of a run is a member here and a line of the writer.

#include "analysis/Chips.h"
#include "analysis/CutAnalysis.h"
#include "analysis/Spectrum.h"
#include "coupling/JetCut.h"
#include "rock/RockModel.h"
#include "scene/SceneDesc.h"

#include <array>
#include <optional>
#include <string>

namespace jetpick {

class CutSimulation;
class SpecimenTest;
class KerfSimulation;
struct CutReport;

/// Where the run's wall time went (the summary's `timing`).
struct RunTiming {
    double wall = 0;  ///< s, from the scene's check to the summary
    size_t steps = 0; ///< rock steps
    int threads = 1;
    double rockElementStepsPerS = 0;                ///< over the rock module's own time
    std::optional<double> sphParticleStepsPerS;     ///< over the water module's own time; none without a jet
    double rock = 0, pick = 0, jet = 0, output = 0; ///< each module's seconds
};

/// The largest principal stresses seen, Pa.
struct StressRange {
    double maxCompressive = 0, maxTensile = 0;
};

/// The cap on the water's load on a rock cell (coupling/RockWall.h; the summary's `jet.load_cap`).
struct LoadCapRecord {
    double cap = 0;       ///< Pa (0: off)
    double filter = 0;    ///< the load filter's time, s of the water's clock (0: off)
    double delivered = 0; ///< the impulse the rock was given, N s
    double lost = 0;      ///< held by the cap and never given (its cell left, or the run ended), N s
    size_t cellLoads = 0, capped = 0; ///< a cell's loads, and those at the cap
};

/// The water of a cut (the summary's `jet`).
struct JetRecord {
    double forceOnRockAlongJet = 0;                       ///< mean push along the jet's axis, N
    double forceOnRockX = 0, forceOnRockZ = 0;            ///< mean components, N
    double waterOnPickFc = 0;                             ///< the water's mean part of Fc, N
    std::array<double, 3> waterOnPick{}, waterOnNozzle{}; ///< mean forces, N
    size_t pickWallParticles = 0, particlesInPickMax = 0, particlesInRockMax = 0, stoppedAtWall = 0;
    double stopHeat = 0; ///< J
    size_t pushedByPick = 0, particlesMax = 0, particlesFinal = 0;
    WaterRemovals removed;                        ///< particles removed, by rule
    double compressedDensity = 0, densityMax = 0; ///< kg/m^3
    size_t wallParticlesFinal = 0, waterSteps = 0;
    double waterTime = 0; ///< s
    double couplingRate = 0;
    bool porePressure = false;
    size_t poreCellsMax = 0;
    double poreCellsMean = 0, poreEffectiveMax = 0; ///< -, Pa
    /// The jet's surface erosion (coupling/JetErosion.h): its law, the largest filtered pressure and
    /// the volume eroded in cells not yet gone.
    JetErosionLaw erosionLaw;
    double erosionPressureMax = 0, erosionPartialVolume = 0; ///< Pa, m^3
    double erosionBedSpeed = 0;                              ///< bedSpeedOnWaterClock(), m/s
    LoadCapRecord loadCap;
    double speed = 0, exitSpeedMean = 0;               ///< m/s
    std::array<double, 3> exitFromTip{}, aimFromTip{}; ///< m
    double particleSpacing = 0;                        ///< m
};

/// A finished cut.
struct CutRecord {
    double pressure = 0, depth = 0, distance = 0; ///< the jet's pressure (0 without one), Pa; m; m
    std::string fidelity = "custom";
    ForceStatistics force;
    GrooveProfile groove;      ///< its y and z are written to groove_profile.csv, not to the summary
    double specificEnergy = 0; ///< J/m^3
    ChipStatistics chips;      ///< over the steady part (sim/CutReport.h)
    double chipSieve = 0;      ///< m
    /// The Welch spectrum of the steady part, or none with the reason (a cut too short for one).
    std::optional<ForceSpectrum> spectrum;
    std::string spectrumNote;
    double physicalSpeed = 0; ///< m/s, for the spectrum's Hz
    // The pick.
    double pickSpeed = 0, speedUp = 0, massScaling = 0, kineticToInternal = 0, pickWork = 0,
           penaltyStiffness = 0; ///< m/s, -, -, -, J, N/m
    /// The pick's work split: friction in the contact, the penalty's store now, what the rock's
    /// nodes received and the rest (lost in the contact), J.
    double contactFrictionWork = 0, contactPenaltyEnergy = 0, contactToRock = 0, contactLost = 0;
    // The rock's window.
    size_t windowCellsMax = 0, windowMoves = 0, erodedCells = 0, erodedByTension = 0, erodedByJet = 0;
    double voxelSize = 0, erosionCrackStrain = 0, timeStep = 0, criticalTimeStep = 0, bytesPerCell = 0;
    std::optional<JetRecord> jet;
};

/// A finished kerf (the jet alone, sim/Kerf.h).
struct KerfRecord {
    double pressure = 0;                     ///< Pa
    double depth = 0, width = 0, area = 0;   ///< the profile's: m, m, m^2
    double measuredFrom = 0, measuredTo = 0; ///< the measured stretch along x, m
    double axisDepth = 0, axisDepthSd = 0;   ///< under the jet's axis as it passed the stretch, m
    double removedVolume = 0;                ///< m^3
    size_t erodedCells = 0, erodedByJet = 0, erodedByTension = 0;
    double jetRadius = 0, jetSpeed = 0, standoff = 0, couplingRate = 0; ///< m, m/s, m, -
    double meanPush = 0;                                                ///< N
    size_t waterSteps = 0;
    JetErosionLaw law;
    double pressureMax = 0;   ///< the largest filtered pressure, Pa
    double partialVolume = 0; ///< eroded in cells not yet gone, m^3
    double bedSpeed = 0;      ///< bedSpeedOnWaterClock(), m/s
    LoadCapRecord loadCap;
    double physicalSpeed = 0, speedUp = 0, travel = 0, physicalTime = 0; ///< m/s, -, m, s
    double voxelSize = 0, timeStep = 0;                                  ///< m, s
    size_t cells = 0;
};

/// A finished specimen test.
struct SpecimenRecord {
    std::string test;
    double peakStress = 0, expectedPeak = 0; ///< Pa
    double strainAtPeak = 0, finalStrain = 0;
    double dissipatedPerArea = 0;        ///< J/m^2
    double length = 0, crossSection = 0; ///< m, m^2
    size_t cells = 0, nodes = 0, erodedCells = 0, removedNodes = 0;
    double voxelSize = 0, timeStep = 0, criticalTimeStep = 0, massScaling = 0, bytesPerCell = 0;
};

struct RunSummary {
    std::string status = "completed"; ///< "completed" or "failed"
    // A failed run: the numerical failure and where.
    std::string error;
    size_t failedStep = 0;
    double failedTime = 0; ///< s
    // A completed run.
    std::string sceneType, mode;
    StressRange stress;
    EnergyAccount energy;
    RunTiming timing;
    std::optional<CutRecord> cut;
    std::optional<SpecimenRecord> specimen;
    std::optional<KerfRecord> kerf;
};

/// A run that stopped on a numerical failure at `step`, time `time`.
RunSummary failedRun(const std::string& error, size_t step, double time);

/// A finished cut: its report (sim/CutReport.h), the spectrum of its steady part, its rock, pick and
/// water. The caller sets timing.wall, timing.threads, timing.output and cut->fidelity.
RunSummary summarizeCut(const SceneDesc& scene, const CutSimulation& cut, const CutReport& report);

/// A finished specimen test, with the largest principal stresses seen and the rock module's seconds.
/// The caller sets timing.wall, timing.threads and timing.output.
RunSummary summarizeSpecimen(const SceneDesc& scene, const SpecimenTest& test, const StressRange& stress,
                             double rockSeconds);

/// A finished kerf (the energy books brought up to date first, updateEnergy()), with the seconds of its
/// steps. The caller sets timing.wall and timing.threads.
RunSummary summarizeKerf(const SceneDesc& scene, const KerfSimulation& kerf, double runSeconds);

} // namespace jetpick
