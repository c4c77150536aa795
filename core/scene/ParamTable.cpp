#include "scene/ParamTable.h"

#include <cmath>
#include <limits>
#include <sstream>

namespace jetpick {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double MPa = 1.0e6;
constexpr double GPa = 1.0e9;
constexpr double mm = 1.0e-3;

ParamSpec real(const char* key, const char* unit, double toSI, double lo, double hi, bool loExclusive,
               double* (*acc)(SceneDesc&), const char* doc) {
    ParamSpec p{key, unit, doc, ParamKind::Real};
    p.toSI = toSI;
    p.min = lo;
    p.max = hi;
    p.minExclusive = loExclusive;
    p.real = acc;
    return p;
}

ParamSpec integer(const char* key, int lo, int hi, int* (*acc)(SceneDesc&), const char* doc) {
    ParamSpec p{key, "-", doc, ParamKind::Integer};
    p.min = lo;
    p.max = hi;
    p.integer = acc;
    return p;
}

ParamSpec boolean(const char* key, bool* (*acc)(SceneDesc&), const char* doc) {
    ParamSpec p{key, "-", doc, ParamKind::Boolean};
    p.boolean = acc;
    return p;
}

ParamSpec choice(const char* key, std::vector<std::string> choices, std::string* (*acc)(SceneDesc&),
                 const char* doc) {
    ParamSpec p{key, "-", doc, ParamKind::Choice};
    p.choices = std::move(choices);
    p.choice = acc;
    return p;
}

#define M(member) [](SceneDesc& s) { return &s.member; }

std::vector<ParamSpec> buildTable() {
    const bool excl = true, incl = false;
    return {
        choice(
            "scene.type", {"cut", "kerf", "specimen"}, M(type),
            "what the scene simulates: the pick's linear cut, the jet alone slotting the rock (a kerf), or "
            "a laboratory specimen test of the rock"),

        real("rock.density", "kg/m^3", 1.0, 100.0, 20000.0, incl, M(rock.density), "rock density"),
        real("rock.youngs_modulus_GPa", "GPa", GPa, 0.1, 1000.0, incl, M(rock.youngsModulus),
             "rock Young's modulus"),
        real("rock.poisson_ratio", "-", 1.0, 0.0, 0.45, incl, M(rock.poissonRatio), "rock Poisson ratio"),
        real("rock.ucs_MPa", "MPa", MPa, 0.0, 1000.0, excl, M(rock.ucs),
             "uniaxial compressive strength; Drucker-Prager kappa = UCS (1/sqrt(3) - beta)"),
        real("rock.tensile_strength_MPa", "MPa", MPa, 0.0, 200.0, excl, M(rock.tensileStrength),
             "tension cutoff on the maximum principal stress"),
        real("rock.fracture_energy", "J/m^2", 1.0, 0.0, 10000.0, excl, M(rock.fractureEnergy),
             "tensile fracture energy G_f, spread over one cell (crack band)"),
        real("rock.friction_angle_deg", "deg", 1.0, 0.0, 70.0, incl, M(rock.frictionAngle),
             "Drucker-Prager friction angle (plane-strain match)"),
        real("rock.dilation_angle_deg", "deg", 1.0, 0.0, 70.0, incl, M(rock.dilationAngle),
             "angle of the plastic potential (non-associated flow)"),
        real("rock.residual_cohesion", "-", 1.0, 0.0, 1.0, incl, M(rock.residualCohesion),
             "cohesion left after softening, as a fraction of the initial kappa"),
        real("rock.softening_plastic_strain", "-", 1.0, 0.0, 10.0, excl, M(rock.softeningPlasticStrain),
             "equivalent plastic strain at which the cohesion reaches its residual"),
        real("rock.cracked_cohesion", "-", 1.0, 0.0, 1.0, incl, M(rock.crackedCohesion),
             "share of the cohesion a fully open crack keeps; the cohesion falls with the tensile damage "
             "as kappa (1 - (1 - share) D_t), so across an open crack only friction is left at 0"),
        real("rock.erosion_damage", "-", 1.0, 0.0, 1.0, excl, M(rock.erosionDamage),
             "a cell whose tensile damage reaches this is eroded"),
        real("rock.erosion_plastic_strain", "-", 1.0, 0.0, 100.0, excl, M(rock.erosionPlasticStrain),
             "a cell whose equivalent plastic strain reaches this is eroded"),
        real("rock.erosion_crack_strain", "-", 1.0, 0.0, 10.0, incl, M(rock.erosionCrackStrain),
             "a cracked cell is eroded only once its crack strain (opening / cell edge) also reaches this; "
             "0: at rock.erosion_damage alone"),
        real("rock.erosion_reference_depths", "-", 1.0, 0.0, 10.0, incl, M(rock.erosionReferenceDepths),
             "in a cut, the cell edge (in cutting depths) at which rock.erosion_crack_strain holds: a cell "
             "of edge h erodes at the crack opening strain x this x depth, whatever h; 0: the strain as it "
             "is"),
        real(
            "rock.jet_threshold_MPa", "MPa", MPa, 0.0, 1000.0, incl, M(rock.jetThreshold),
            "the water pressure below which the jet does not erode the rock's surface (Rehbinder's threshold "
            "pressure)"),
        real("rock.jet_erosion_rate", "mm/s/MPa", mm / MPa, 0.0, 1.0e4, incl, M(rock.jetErosionRate),
             "how fast the jet's water erodes an exposed cell per MPa of wall pressure above "
             "rock.jet_threshold_MPa, on the physical clock; 0: no surface erosion"),
        real("rock.jet_pore_fill_ms", "ms", 1e-3, 0.0, 1.0e6, incl, M(rock.jetPoreFill),
             "the physical time the pores behind a wetted cell take to fill (the jet erodes by the wall "
             "pressure above the pores', so water that stands on a cell stops eroding it); 0: they stay dry"),
        boolean("rock.jet_weakening", M(rock.jetWeakening),
                "a cell the jet has eroded into keeps 1 - depth / cell edge of its strength factor (off: it "
                "keeps its strength until it goes)"),
        real("rock.voxel_mm", "mm", mm, 0.01, 20.0, incl, M(rock.voxelSize), "edge of a rock cell"),
        real("rock.hourglass_coefficient", "-", 1.0, 0.0, 1.0, incl, M(rock.hourglassCoefficient),
             "Flanagan-Belytschko hourglass stiffness, times (lambda + 2 mu) voxel / 8"),
        real("rock.bulk_viscosity", "-", 1.0, 0.0, 1.0, incl, M(rock.bulkViscosity),
             "linear bulk viscosity coefficient (LS-DYNA Q2 style)"),
        real("rock.mass_scaling", "-", 1.0, 1.0, 1.0e6, incl, M(rock.massScaling),
             "rock density multiplier for the dynamics (reported; 1 = physical)"),
        real("rock.time_step_safety", "-", 1.0, 0.0, 1.0, excl, M(rock.timeStepSafety),
             "time step as a fraction of the critical step of the cell"),
        choice("rock.boundary", {"absorbing", "fixed"}, M(rock.boundary),
               "outer faces of the active band: viscous dashpots or fixed nodes"),
        real("rock.block_length_mm", "mm", mm, 1.0, 1.0e4, incl, M(rock.blockLength),
             "rock block along the cut (x)"),
        real("rock.block_width_mm", "mm", mm, 1.0, 1.0e4, incl, M(rock.blockWidth), "rock block across (y)"),
        real("rock.block_height_mm", "mm", mm, 1.0, 1.0e4, incl, M(rock.blockHeight),
             "rock block height (z)"),
        real("rock.band_depths", "-", 1.0, 1.0, 20.0, incl, M(rock.bandDepths),
             "half-width and depth of the active band around the cut, in cutting depths"),
        real("rock.boundary_spring_depths", "-", 1.0, 0.0, 100.0, incl, M(rock.springDepths),
             "distance R of the boundary springs (k = alpha G A / R) at the band's faces, in cutting depths "
             "(the rock beyond the band); 0: the band's margin, rock.band_depths"),

        real("pick.density", "kg/m^3", 1.0, 100.0, 30000.0, incl, M(pick.density),
             "cemented carbide density"),
        real("pick.youngs_modulus_GPa", "GPa", GPa, 1.0, 2000.0, incl, M(pick.youngsModulus),
             "carbide Young's modulus (the pick is rigid; the contact penalty is never stiffer than this "
             "times the cell size)"),
        real("pick.poisson_ratio", "-", 1.0, 0.0, 0.45, incl, M(pick.poissonRatio), "carbide Poisson ratio"),
        real("pick.depth_mm", "mm", mm, 0.0, 100.0, excl, M(pick.depth), "cutting depth d"),
        real("pick.travel_mm", "mm", mm, 0.0, 2000.0, excl, M(pick.travel), "length of the cut"),
        real("pick.attack_angle_deg", "deg", 1.0, 10.0, 90.0, incl, M(pick.attackAngle),
             "angle between the pick axis and the cutting direction"),
        real("pick.cone_half_angle_deg", "deg", 1.0, 5.0, 85.0, incl, M(pick.coneHalfAngle),
             "carbide cone half-angle (tip angle / 2)"),
        real("pick.nose_radius_mm", "mm", mm, 0.0, 20.0, incl, M(pick.noseRadius), "spherical nose radius"),
        real("pick.carbide_diameter_mm", "mm", mm, 1.0, 100.0, incl, M(pick.carbideDiameter),
             "diameter where the carbide cone meets the steel body"),
        real("pick.body_half_angle_deg", "deg", 1.0, 0.0, 85.0, incl, M(pick.bodyHalfAngle),
             "steel body cone half-angle"),
        real("pick.body_diameter_mm", "mm", mm, 1.0, 200.0, incl, M(pick.bodyDiameter),
             "largest diameter of the steel body"),
        real("pick.friction", "-", 1.0, 0.0, 2.0, incl, M(pick.friction), "pick-rock Coulomb friction"),
        real("pick.speed_m_per_min", "m/min", 1.0 / 60.0, 0.0, 1000.0, excl, M(pick.speed),
             "physical cutting (traverse) speed"),
        real("pick.speed_up", "-", 1.0, 1.0, 1.0e5, incl, M(pick.speedUp),
             "simulated pick speed over the physical speed (reported)"),
        real("pick.penalty_scale", "-", 1.0, 1.0e-3, 1.0e4, incl, M(pick.penaltyScale),
             "contact penalty stiffness multiplier"),
        choice("pick.contact_law", {"penalty", "constraint"}, M(pick.contactLaw),
               "penalty: a spring of pick.penalty_scale on each node (or face point) in the pick; "
               "constraint: on each node the force that puts it on the pick's surface at the step's end"),
        integer("pick.contact_face_points", 0, 8, M(pick.contactFacePoints),
                "contact points along each edge of the rock's exposed faces (q: q x q per face, their "
                "forces spread to the face's nodes by its shape functions); 0: contact on the nodes"),
        real("pick.window_ahead_depths", "-", 1.0, 0.5, 50.0, incl, M(pick.windowAhead),
             "active rock window ahead of the pick nose, in cutting depths"),
        real("pick.window_behind_depths", "-", 1.0, 0.0, 50.0, incl, M(pick.windowBehind),
             "active rock window behind the rearmost point where the pick can touch the rock, in cutting "
             "depths"),
        real("pick.window_step_depths", "-", 1.0, 0.05, 50.0, incl, M(pick.windowStep),
             "pick travel between moves of the window, in cutting depths"),

        real("water.density", "kg/m^3", 1.0, 100.0, 5000.0, incl, M(water.density), "rest density rho0"),
        real("water.viscosity", "Pa s", 1.0, 0.0, 10.0, incl, M(water.viscosity), "dynamic viscosity"),
        choice("water.eos", {"gruneisen", "tait"}, M(water.eos), "equation of state"),
        real("water.gruneisen_C", "m/s", 1.0, 100.0, 1.0e4, incl, M(water.soundSpeed),
             "Grueneisen C (bulk sound speed)"),
        real("water.gruneisen_S1", "-", 1.0, 0.0, 10.0, incl, M(water.s1), "Grueneisen S1"),
        real("water.gruneisen_S2", "-", 1.0, -10.0, 10.0, incl, M(water.s2), "Grueneisen S2"),
        real("water.gruneisen_S3", "-", 1.0, -10.0, 10.0, incl, M(water.s3), "Grueneisen S3"),
        real("water.gruneisen_gamma0", "-", 1.0, 0.0, 5.0, incl, M(water.gamma0), "Grueneisen gamma0"),
        real("water.gruneisen_a", "-", 1.0, -5.0, 5.0, incl, M(water.a), "Grueneisen volume correction a"),
        real("water.tait_exponent", "-", 1.0, 1.0, 15.0, incl, M(water.taitExponent), "Tait exponent gamma"),
        real("water.cavitation_MPa", "MPa", MPa, -100.0, 0.0, incl, M(water.cavitationPressure),
             "pressure floor (water holds little tension)"),
        real("water.particle_spacing_mm", "mm", mm, 0.0, 5.0, excl, M(water.particleSpacing),
             "SPH particle spacing dx"),
        real("water.smoothing_ratio", "-", 1.0, 0.8, 3.0, incl, M(water.smoothingRatio),
             "SPH smoothing length over particle spacing (support 2h)"),
        choice("water.kernel", {"wendland", "cubic"}, M(water.kernel),
               "SPH kernel: Wendland C2 or cubic spline"),
        real("water.artificial_viscosity", "-", 1.0, 0.0, 2.0, incl, M(water.artificialViscosity),
             "Monaghan artificial viscosity alpha"),
        real("water.density_diffusion", "-", 1.0, 0.0, 1.0, incl, M(water.densityDiffusion),
             "delta-SPH density diffusion coefficient"),
        real("water.cfl", "-", 1.0, 0.01, 1.0, incl, M(water.cfl), "SPH time step factor"),
        boolean("water.wall_culling", M(water.wallCulling),
                "only wall particles near the water take part (same result to round-off, faster)"),

        choice("jet.mode", {"none", "JCP", "JFP", "JRP", "JSP"}, M(jet.mode),
               "jet placement: none, through the pick centre, front, rear, side"),
        real("jet.pressure_MPa", "MPa", MPa, 0.0, 1000.0, incl, M(jet.pressure), "pump pressure p"),
        real("jet.distance_mm", "mm", mm, 0.0, 100.0, incl, M(jet.distance),
             "jet-to-tip distance l (JFP: ahead, JSP: beside)"),
        real("jet.standoff_mm", "mm", mm, 0.0, 200.0, incl, M(jet.standoff),
             "rock surface to nozzle exit, along the jet"),
        real("jet.radius_mm", "mm", mm, 0.0, 20.0, excl, M(jet.radius), "radius of the jet at the nozzle"),
        real("jet.velocity_coefficient", "m/s", 1.0, 0.0, 100.0, excl, M(jet.velocityCoefficient),
             "jet speed v = coefficient * sqrt(p / 1 MPa) (Bernoulli, discharge 0.999)"),
        real("jet.coupling_rate", "-", 1.0, 0.0, 1.0, excl, M(jet.couplingRate),
             "water time per rock time: 1 runs both on one clock, less runs the water slower"),
        boolean("jet.pore_pressure", M(jet.porePressure),
                "water in the cracked cells it wets pushes them apart (Biot, damage as coefficient)"),
        boolean("jet.load_cap", M(jet.loadCap),
                "the water loads a rock cell with at most the jet's stagnation pressure; the impulse above "
                "it is delivered later (coupling/RockWall.h)"),
        boolean("jet.load_filter", M(jet.loadFilter),
                "the water's load on a rock cell filtered over the time sound takes to cross the jet twice, "
                "as the erosion's pressure; the impulse is delivered later (coupling/RockWall.h)"),
        choice("jet.carry", {"jet", "all"}, M(jet.carry),
               "below coupling rate 1, the water carried with the pick for the rest of each step: the free "
               "jet only, or all of it"),
        real("jet.inclination_deg", "deg", 1.0, -1.0, 90.0, incl, M(jet.inclination),
             "jet axis angle from the vertical; -1 takes the mode preset"),

        choice("specimen.test", {"compression", "tension"}, M(specimen.test),
               "uniaxial test, displacement-controlled along x, frictionless platens"),
        real("specimen.length_mm", "mm", mm, 0.0, 1000.0, excl, M(specimen.length),
             "specimen length along x"),
        real("specimen.width_mm", "mm", mm, 0.0, 1000.0, excl, M(specimen.width),
             "edge of the square cross-section"),
        real("specimen.strain_rate_per_s", "1/s", 1.0, 0.0, 1.0e4, excl, M(specimen.strainRate),
             "nominal axial strain rate of the platens"),
        real("specimen.final_strain", "-", 1.0, 0.0, 0.5, excl, M(specimen.finalStrain),
             "the test stops at this nominal axial strain"),
        real("specimen.stronger_outside", "-", 1.0, 1.0, 2.0, incl, M(specimen.strongerOutside),
             "strength of cells outside the mid-length layer, relative (localises the crack)"),

        integer("output.vtk_snapshots", 0, 100000, M(output.vtkSnapshots),
                "VTK snapshots of the rock over the run (0: none)"),
        boolean("output.vdb", M(output.vdb), "write rock.vdb with damage and erosion grids"),
        integer("output.history_points", 2, 1000000, M(output.historyPoints), "rows of the load history CSV"),
    };
}

#undef M

std::string formatReal(double v) {
    std::ostringstream os;
    os.precision(10);
    os << v;
    std::string s = os.str();
    // TOML needs a decimal point or exponent to read the value back as a float.
    if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
    return s;
}

} // namespace

const std::vector<ParamSpec>& paramTable() {
    static const std::vector<ParamSpec> table = buildTable();
    return table;
}

const ParamSpec* findParam(const std::string& key) {
    for (const ParamSpec& p : paramTable())
        if (key == p.key) return &p;
    return nullptr;
}

std::string ParamSpec::valueText(const SceneDesc& scene) const {
    SceneDesc& s = const_cast<SceneDesc&>(scene); // accessors are shared by read and write paths
    switch (kind) {
    case ParamKind::Real:
        return formatReal(*real(s) / toSI);
    case ParamKind::Integer:
        return std::to_string(*integer(s));
    case ParamKind::Boolean:
        return *boolean(s) ? "true" : "false";
    case ParamKind::Choice:
        return "\"" + *choice(s) + "\"";
    }
    return {};
}

std::string ParamSpec::rangeText() const {
    switch (kind) {
    case ParamKind::Real:
    case ParamKind::Integer: {
        std::ostringstream os;
        os << (minExclusive ? "(" : "[") << min << ", " << max << "]";
        return os.str();
    }
    case ParamKind::Boolean:
        return "true or false";
    case ParamKind::Choice: {
        std::string s;
        for (const auto& c : choices) s += (s.empty() ? "" : ", ") + ("\"" + c + "\"");
        return "one of " + s;
    }
    }
    return {};
}

std::string ParamSpec::checkReal(double v) const {
    if (!std::isfinite(v)) return "must be a finite number";
    const bool below = minExclusive ? v <= min : v < min;
    if (below || v > max) {
        std::ostringstream os;
        os << "value " << v << " is outside the allowed range " << rangeText();
        if (std::string(unit) != "-") os << " " << unit;
        return os.str();
    }
    if (kind == ParamKind::Integer && v != std::floor(v)) return "must be a whole number";
    return {};
}

std::string ParamSpec::checkChoice(const std::string& value) const {
    for (const auto& c : choices)
        if (value == c) return {};
    return "\"" + value + "\" is not " + rangeText();
}

} // namespace jetpick
