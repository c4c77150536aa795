#pragma once
// Plain description of a scene: value structs with in-class defaults, SI units throughout.
//
// The defaults here are the only place a default value lives. The parameter table
// (ParamTable.h) maps each member to its scene key, file unit, range and doc line; the reader,
// `--set`, `jetpick scene --print-defaults` and the docs are all driven from that table.
// Values come from docs/theory.md §1: the reference study's inputs (Liu et al. 2015) and the defaults
// for what the study does not give.

#include <string>

namespace jetpick {

/// Rock: the study's sandstone (Liu et al. 2015, Table 1) plus model choices.
struct RockDesc {
    double density = 2456.0;        ///< kg/m^3
    double youngsModulus = 29.57e9; ///< Pa
    double poissonRatio = 0.26;     ///< -
    double ucs = 37.48e6;           ///< uniaxial compressive strength, Pa
    double tensileStrength = 3.0e6; ///< Pa (UCS/12.5)
    double fractureEnergy = 20.0;   ///< tensile fracture energy G_f, J/m^2
    double frictionAngle = 35.0;    ///< Drucker-Prager friction angle, degrees
    double dilationAngle = 5.0;     ///< plastic potential angle, degrees
    /// Residual cohesion as a fraction of the initial kappa, reached at softeningPlasticStrain.
    double residualCohesion = 0.2;
    double softeningPlasticStrain = 0.01; ///< equivalent plastic strain at residual cohesion, -
    double erosionDamage = 0.99;          ///< erode when tensile damage reaches this, -
    double erosionPlasticStrain = 0.2;    ///< erode when equivalent plastic strain reaches this, -
    /// Share of the Drucker-Prager cohesion a fully open crack keeps (0: only friction is left across
    /// it), -. The cohesion falls with the tensile damage: kappa (1 - (1 - share) D_t).
    double crackedCohesion = 0.0;
    /// A cracked cell erodes only once its crack strain also reaches this (0: at erosionDamage alone), -.
    /// Calibrated on the pick-alone cut with the constraint contact (docs/decisions/contact-penalty.md).
    double erosionCrackStrain = 0.14;
    /// In a cut, the cell edge (in cutting depths) at which erosionCrackStrain holds: a cell of edge h
    /// erodes at the crack opening erosionCrackStrain * erosionReferenceDepths * d, i.e. at the crack
    /// strain scaled by that edge over h (0: the strain as it is, whatever h). 1/8 is `fast`'s cell.
    double erosionReferenceDepths = 0.125;
    /// The jet's surface erosion (coupling/JetErosion.h, docs/theory.md §5.4): an exposed cell under
    /// water at the filtered wall pressure p erodes inward at jetErosionRate (p - jetThreshold) when p
    /// passes jetThreshold, on the physical clock. Chosen, not fitted: docs/decisions/jet-erosion-clock.md.
    double jetThreshold = 10.0e6;   ///< Pa
    double jetErosionRate = 0.8e-9; ///< m/s per Pa (0.8 mm/s per MPa; 0: off)
    /// The time the pores behind an exposed cell take to fill with the water on it, physical s: the
    /// erosion is driven by the wall pressure above the pores' (0: the pores stay dry).
    double jetPoreFill = 0.1;
    /// A cell the jet has eroded into keeps 1 - e / h of its strength factor (off: it keeps its strength
    /// until it goes).
    bool jetWeakening = true;
    double voxelSize = 1.0e-3;          ///< cell edge, m (d / 10 for the default 10 mm cut)
    double hourglassCoefficient = 0.1;  ///< Flanagan-Belytschko stiffness coefficient, -
    double bulkViscosity = 0.06;        ///< linear bulk viscosity coefficient, -
    double massScaling = 1.0;           ///< density multiplier for the dynamics, -
    double timeStepSafety = 0.9;        ///< fraction of the Irons-bound critical step, -
    std::string boundary = "absorbing"; ///< "absorbing" (Lysmer dashpots) or "fixed"
    double blockLength = 0.580;         ///< experimental block, along x, m
    double blockWidth = 0.400;          ///< along y, m
    double blockHeight = 0.200;         ///< along z, m
    /// Half-width and depth of the active band around the cut path, in cutting depths.
    double bandDepths = 3.0;
    /// Distance R of the boundary springs k = alpha G A / R at the band's and the window's faces, in
    /// cutting depths; 0: the band's margin (bandDepths). 8 d stands for the rock beyond a narrow band
    /// (a 2 d band with it is within 5-7 % of a 5 d band at d = 5 and 10 mm, 17 % above it at 20 mm;
    /// docs/decisions/band-springs-8d.md).
    double springDepths = 8.0;
};

/// Pick: rigid cemented-carbide cone (docs/theory.md §1 and §3).
struct PickDesc {
    double density = 14600.0;         ///< kg/m^3
    double youngsModulus = 600.0e9;   ///< Pa
    double poissonRatio = 0.22;       ///< -
    double depth = 10.0e-3;           ///< cutting depth d, m
    double travel = 80.0e-3;          ///< length of the cut, m
    double attackAngle = 45.0;        ///< pick axis to cutting direction, degrees
    double coneHalfAngle = 40.0;      ///< carbide tip half-angle, degrees
    double noseRadius = 1.0e-3;       ///< spherical nose radius, m
    double carbideDiameter = 18.0e-3; ///< m
    double bodyHalfAngle = 25.0;      ///< steel body cone half-angle, degrees
    double bodyDiameter = 40.0e-3;    ///< m
    double friction = 0.2;            ///< pick-rock Coulomb coefficient, -
    double speed = 2.0 / 60.0;        ///< physical cutting speed, m/s (2 m/min)
    double speedUp = 300.0;           ///< simulated speed / physical speed, - (10 m/s)
    double penaltyScale = 1.0;        ///< contact penalty stiffness multiplier, -
    /// "penalty": k (-phi) on each point in the pick; "constraint": the force that puts a node on the
    /// pick's surface at the end of the step (pick/Contact.h).
    std::string contactLaw = "constraint";
    int contactFacePoints = 0; ///< penalty points along each edge of an exposed face (0: the nodes)
    double windowAhead = 3.0;  ///< active window ahead of the nose, in cutting depths
    double windowBehind = 1.5; ///< active window behind the pick's swept rear, in depths
    double windowStep = 1.0;   ///< pick travel between window moves, in cutting depths
};

/// Water and its equation of state (LS-DYNA Grueneisen constants of the study).
struct WaterDesc {
    double density = 1000.0;            ///< rho0, kg/m^3
    double viscosity = 0.001;           ///< dynamic viscosity, Pa s
    std::string eos = "gruneisen";      ///< "gruneisen" or "tait"
    double soundSpeed = 1647.0;         ///< Grueneisen C, m/s
    double s1 = 1.921;                  ///< Grueneisen S1, -
    double s2 = -0.096;                 ///< Grueneisen S2, -
    double s3 = 0.0;                    ///< Grueneisen S3, -
    double gamma0 = 0.35;               ///< Grueneisen gamma0, -
    double a = 0.0;                     ///< Grueneisen volume correction a, -
    double taitExponent = 7.0;          ///< Tait gamma, -
    double cavitationPressure = -0.1e6; ///< pressure floor, Pa
    double particleSpacing = 0.2e-3;    ///< SPH particle spacing dx, m (jet radius / 5)
    double smoothingRatio = 1.2;        ///< SPH smoothing length over spacing h/dx, -
    std::string kernel = "wendland";    ///< "wendland" (C2) or "cubic" (spline)
    double artificialViscosity = 0.05;  ///< Monaghan alpha, -
    double densityDiffusion = 0.1;      ///< delta-SPH coefficient, -
    double cfl = 0.2;                   ///< SPH time step factor, -
    bool wallCulling = true;            ///< only the wall particles near the water take part
};

/// Water jet and its placement (docs/theory.md §1, the table of modes).
struct JetDesc {
    std::string mode = "JCP";           ///< "none", "JCP", "JFP", "JRP", "JSP"
    double pressure = 40.0e6;           ///< pump pressure, Pa
    double distance = 5.0e-3;           ///< jet-to-tip distance l, m
    double standoff = 5.0e-3;           ///< rock surface to nozzle exit along the jet, m
    double radius = 1.0e-3;             ///< m
    double velocityCoefficient = 44.67; ///< v = coeff * sqrt(p / MPa), m/s
    /// Jet axis inclination from the vertical, degrees; negative means "use the mode preset".
    double inclination = -1.0;
    /// Water time per rock time in the coupling (1: one clock; below 1 the water runs slower and
    /// is carried along with the pick, coupling/JetCut.h), -.
    double couplingRate = 0.1;
    /// Water in the cracked cells it wets adds its pressure to their effective stress
    /// (docs/theory.md §2.5, coupling/PorePressure.h); off by default.
    bool porePressure = false;
    /// The water's load on a rock cell is at most the jet's stagnation pressure over its exposed
    /// faces; what the water gives above that is held and delivered later (coupling/RockWall.h).
    bool loadCap = true;
    /// The water's load on a rock cell filtered over the erosion's pressure filter, 4 R / c of the
    /// water's time (coupling/RockWall.h, setLoadFilter()).
    bool loadFilter = true;
    /// Below coupling rate 1, the water carried along with the pick for the rest of each step: "jet"
    /// the free jet only (water moving along the jet's axis at most of its speed, relative to the
    /// pick), "all" every particle (coupling/JetCut.h).
    std::string carry = "jet";
};

/// A laboratory specimen test on the voxel rock (the rock-only scene type).
struct SpecimenDesc {
    std::string test = "compression"; ///< "compression" or "tension"
    double length = 10.0e-3;          ///< along the load axis x, m
    double width = 5.0e-3;            ///< square cross-section edge, m
    double strainRate = 5.0;          ///< nominal axial strain rate, 1/s
    double finalStrain = 3.0e-3;      ///< stop at this nominal axial strain, -
    /// Strength of the cells outside the mid-length layer relative to the material value; the
    /// layer at nominal strength is where a tension crack localises.
    double strongerOutside = 1.02;
};

/// Outputs a run writes besides the always-written summary and manifest.
struct OutputDesc {
    int vtkSnapshots = 5;    ///< number of VTK snapshots over the run (0: none)
    bool vdb = true;         ///< write rock.vdb
    int historyPoints = 400; ///< samples of the load history written to CSV
};

struct SceneDesc {
    std::string type =
        "cut"; ///< "cut" (the pick's linear cut), "kerf" (the jet alone) or "specimen" (a rock test)
    RockDesc rock;
    PickDesc pick;
    WaterDesc water;
    JetDesc jet;
    SpecimenDesc specimen;
    OutputDesc output;
};

} // namespace jetpick
