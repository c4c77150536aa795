// Rock constitutive model: return mapping, apex, tension cutoff, softening law, crack band energy.
#include "rock/Material.h"
#include "support/TestSupport.h"

#include <catch2/catch.hpp>
#include <random>

using namespace jetpick;
using jetpick::test::studyRock;

namespace {

double yieldFunction(const RockMaterial& m, const Sym6& s, double epsP) {
    return m.beta * trace(s) + sqrtJ2(s) - dpKappa(m, epsP, 1.0);
}

Sym6 randomStress(std::mt19937& rng, double scale) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    return {scale * u(rng),       scale * u(rng),       scale * u(rng),
            0.5 * scale * u(rng), 0.5 * scale * u(rng), 0.5 * scale * u(rng)};
}

} // namespace

TEST_CASE("Drucker-Prager constants match docs/theory.md section 2.3", "[material]") {
    const RockMaterial m = studyRock();
    CHECK(m.beta == Approx(0.1815).epsilon(1e-3));
    CHECK(m.kappa0 == Approx(14.84e6).epsilon(1e-3));
    // Uniaxial compression -UCS lies exactly on the initial yield surface.
    const Sym6 ucs{-37.48e6, 0, 0, 0, 0, 0};
    CHECK(std::abs(yieldFunction(m, ucs, 0.0)) < 1e-6 * m.kappa0);
    // Crack band strain of REFERENCE.md table C.
    CHECK(m.crackStrainFull == Approx(0.0267).epsilon(0.01));
    CHECK(studyRock(1e-3).crackStrainFull == Approx(0.0133).epsilon(0.01));
}

TEST_CASE("Drucker-Prager return lands on the yield surface with the non-associated direction",
          "[material]") {
    const RockMaterial m = studyRock();
    std::mt19937 rng(42);
    int returned = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        Sym6 s = randomStress(rng, 60e6);
        // Keep to the cone part: mostly compressive mean stress.
        s.xx -= 40e6;
        s.yy -= 40e6;
        s.zz -= 40e6;
        const Sym6 before = s;
        const double epsBefore = 0.002;
        double epsP = epsBefore;
        if (!returnDruckerPrager(m, 1.0, s, epsP)) {
            CHECK(yieldFunction(m, before, epsBefore) <= 1e-6 * m.kappa0);
            continue;
        }
        ++returned;
        CHECK(std::abs(yieldFunction(m, s, epsP)) < 1e-6 * m.kappa0);
        CHECK(epsP > epsBefore);
        // Flow direction: dI1 / dsqrt(J2) = 9 K betaPsi / G (closed form of the plastic potential).
        const double dI1 = trace(before) - trace(s), dq = sqrtJ2(before) - sqrtJ2(s);
        CHECK(dI1 == Approx(9.0 * m.bulk * m.betaPsi / m.shear * dq).epsilon(1e-6));
        // The deviator keeps its direction.
        const double p0 = trace(before) / 3, p1 = trace(s) / 3;
        const double ratio = (s.xx - p1) / (before.xx - p0);
        CHECK((s.yy - p1) == Approx(ratio * (before.yy - p0)).margin(1e-3));
        CHECK(s.xy == Approx(ratio * before.xy).margin(1e-3));
    }
    CHECK(returned > 500);
}

TEST_CASE("Drucker-Prager apex return for hydrostatic tension", "[material]") {
    const RockMaterial m = studyRock();
    Sym6 s{150e6, 150e6, 150e6, 1e6, 0, 0};
    double epsP = 0;
    REQUIRE(returnDruckerPrager(m, 1.0, s, epsP));
    CHECK(sqrtJ2(s) == Approx(0.0).margin(1e-6));
    CHECK(trace(s) == Approx(dpKappa(m, epsP, 1.0) / m.beta).epsilon(1e-12));
    CHECK(std::abs(yieldFunction(m, s, epsP)) < 1e-6 * m.kappa0);
}

TEST_CASE("von Mises limit (phi = 0) never returns to an apex", "[material]") {
    const RockMaterial m = test::studyRockWith(
        [](RockConstants& c) { c.frictionAngle = 0.0, c.dilationAngle = 0.0, c.residualCohesion = 1.0; },
        0.5e-3);
    Sym6 s{200e6, 200e6, 200e6, 30e6, 0, 0};
    double epsP = 0;
    REQUIRE(returnDruckerPrager(m, 1.0, s, epsP));
    CHECK(sqrtJ2(s) == Approx(m.kappa0).epsilon(1e-9));
    CHECK(trace(s) == Approx(600e6).epsilon(1e-12));
}

TEST_CASE("principalsAtMost agrees with an eigen-decomposition", "[material]") {
    std::mt19937 rng(7);
    int above = 0, below = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Sym6 s = randomStress(rng, 10e6);
        const double t = std::uniform_real_distribution<double>(-10e6, 15e6)(rng);
        Eigen::Vector3d v;
        Eigen::Matrix3d vec;
        principal(s, v, vec);
        if (std::abs(v(2) - t) < 1e-3) continue; // too close to call in floating point
        const bool expect = v(2) <= t;
        CHECK(principalsAtMost(s, t) == expect);
        (expect ? below : above)++;
    }
    CHECK(above > 1000);
    CHECK(below > 1000);
}

TEST_CASE("Rankine cutoff: single plane closed form and multi-plane corner", "[material]") {
    const RockMaterial m = studyRock();
    SECTION("uniaxial trial") {
        Sym6 s{5e6, 0, 0, 0, 0, 0};
        double crack = 0;
        REQUIRE(returnRankine(m, 1.0, s, crack));
        const double h = -m.tensileStrength / m.crackStrainFull;
        const double expected = (5e6 - m.tensileStrength) / (m.pWaveModulus + h);
        CHECK(crack == Approx(expected).epsilon(1e-10));
        CHECK(s.xx == Approx(tensileLimit(m, crack, 1.0)).epsilon(1e-10));
        CHECK(s.yy == Approx(-m.lambda * crack).epsilon(1e-10));
    }
    SECTION("equibiaxial trial returns both planes") {
        Sym6 s{6e6, 6e6, -10e6, 0, 0, 0};
        double crack = 0;
        REQUIRE(returnRankine(m, 1.0, s, crack));
        const double limit = tensileLimit(m, crack, 1.0);
        CHECK(s.xx == Approx(limit).epsilon(1e-9));
        CHECK(s.yy == Approx(limit).epsilon(1e-9));
        CHECK(s.zz < -10e6);
    }
    SECTION("rotated state: the returned principal stress is the limit") {
        Sym6 s{2e6, 1e6, -5e6, 3e6, 0.5e6, -1e6};
        double crack = 0;
        REQUIRE(returnRankine(m, 1.0, s, crack));
        Eigen::Vector3d v;
        Eigen::Matrix3d vec;
        principal(s, v, vec);
        CHECK(v(2) == Approx(tensileLimit(m, crack, 1.0)).epsilon(1e-9));
    }
}

namespace {

/// A stress with the given principal values along a random rotation.
Sym6 rotatedStress(std::mt19937& rng, const Eigen::Vector3d& values) {
    std::normal_distribution<double> g(0.0, 1.0);
    const Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
    const Eigen::Matrix3d r = q.normalized().toRotationMatrix();
    const Eigen::Matrix3d a = r * values.asDiagonal() * r.transpose();
    return {a(0, 0), a(1, 1), a(2, 2), a(0, 1), a(1, 2), a(0, 2)};
}

double stressNorm(const Sym6& s) {
    return std::sqrt(s.xx * s.xx + s.yy * s.yy + s.zz * s.zz +
                     2.0 * (s.xy * s.xy + s.yz * s.yz + s.xz * s.xz));
}

/// Whether Rankine's return of `stress` is the one-plane case: only the largest principal stress
/// is above the tension limit (the closed form of returnRankine).
bool onePlaneCase(const RockMaterial& m, const Sym6& stress, double crack, double strength) {
    double top, mid, low;
    Eigen::Vector3d n;
    return largestPrincipal(stress, top, mid, low, n) && mid <= tensileLimit(m, crack, strength);
}

} // namespace

TEST_CASE("largestPrincipal agrees with an eigen-decomposition, and declines close pairs", "[material]") {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    int solved = 0, declined = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        // Random states, and states whose two largest principals are 10^-k apart.
        Sym6 s = randomStress(rng, 10e6);
        if (trial % 2) {
            const double top = 5e6 * u(rng), gap = 10e6 * std::pow(10.0, -double(trial % 7));
            s = rotatedStress(rng, Eigen::Vector3d(top - 10e6 * (1.0 + u(rng)), top - gap, top));
        }
        Eigen::Vector3d v, dir;
        Eigen::Matrix3d vec;
        principal(s, v, vec);
        double top, mid, low;
        if (!largestPrincipal(s, top, mid, low, dir)) {
            ++declined;
            // Declined only when the two largest are close.
            CHECK(v(2) - v(1) < 2e-3 * stressNorm(s));
            continue;
        }
        ++solved;
        const double scale = stressNorm(s);
        CHECK(std::abs(top - v(2)) < 1e-12 * scale);
        CHECK(std::abs(mid - v(1)) < 1e-12 * scale);
        CHECK(std::abs(low - v(0)) < 1e-12 * scale);
        CHECK(std::abs(std::abs(dir.dot(vec.col(2))) - 1.0) < 1e-10);
    }
    CHECK(solved > 15000);
    CHECK(declined > 500);
}

TEST_CASE("Rankine's one-plane closed form gives the general return's answer", "[material]") {
    const RockMaterial m = studyRock();
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int onePlane = 0, general = 0, returned = 0;
    for (int trial = 0; trial < 40000; ++trial) {
        const double strength = 0.5 + u(rng);
        // Cracks from intact to past full opening, half of them near the full opening's edge.
        const double crack = m.crackStrainFull * (trial % 2 ? 1.2 * u(rng) : 0.9 + 0.2 * u(rng));
        // Stresses of the tension cutoff's scale, one plane or several above it.
        const Sym6 trial0 =
            trial % 3 ? rotatedStress(rng, Eigen::Vector3d(-20e6 * u(rng), 8e6 * u(rng) - 4e6, 10e6 * u(rng)))
                      : randomStress(rng, 8e6);
        Sym6 a = trial0, b = trial0;
        double crackA = crack, crackB = crack;
        const bool ra = returnRankine(m, strength, a, crackA);
        const bool rb = returnRankineGeneral(m, strength, b, crackB);
        REQUIRE(ra == rb);
        if (!ra) continue;
        ++returned;
        (onePlaneCase(m, trial0, crack, strength) ? onePlane : general)++;
        const double scale = stressNorm(trial0);
        CHECK(std::abs(a.xx - b.xx) < 1e-9 * scale);
        CHECK(std::abs(a.yy - b.yy) < 1e-9 * scale);
        CHECK(std::abs(a.zz - b.zz) < 1e-9 * scale);
        CHECK(std::abs(a.xy - b.xy) < 1e-9 * scale);
        CHECK(std::abs(a.yz - b.yz) < 1e-9 * scale);
        CHECK(std::abs(a.xz - b.xz) < 1e-9 * scale);
        CHECK(std::abs(crackA - crackB) < 1e-9 * std::max(crackB - crack, m.crackStrainFull));
    }
    CHECK(returned > 20000);
    CHECK(onePlane > 10000);
    CHECK(general > 2000);
}

TEST_CASE("a Rankine return is final: returning its result again changes nothing", "[material]") {
    // An open crack's limit is 0, where a relative tolerance vanishes: the one-plane return leaves
    // the largest principal stress at 0 to within the stress's round-off, and without the
    // cutoff's absolute slack a fifth of these returned stresses were returned again (a second
    // pass of updateStress for nothing). The general return on Eigen's closed-form axes is
    // accurate to about 1e-8 of the stress, not to the slack: a second return may move it by that.
    const RockMaterial m = studyRock();
    std::mt19937 rng(31);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int onePlane = 0, open = 0, general = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const double strength = 0.5 + u(rng);
        const double crack = m.crackStrainFull * (trial % 2 ? 1.0 + u(rng) : 1.2 * u(rng));
        const Sym6 trial0 =
            trial % 3 ? rotatedStress(rng, Eigen::Vector3d(-60e6 * u(rng), 8e6 * u(rng) - 4e6, 10e6 * u(rng)))
                      : randomStress(rng, 30e6);
        const bool closedForm = onePlaneCase(m, trial0, crack, strength);
        Sym6 s = trial0;
        double c = crack;
        if (!returnRankine(m, strength, s, c)) continue;
        const Sym6 once = s;
        const double cOnce = c;
        if (closedForm) {
            ++onePlane;
            open += cOnce >= m.crackStrainFull;
            CHECK_FALSE(returnRankine(m, strength, s, c));
            CHECK(s.xx == once.xx);
            CHECK(s.xz == once.xz);
            CHECK(c == cOnce);
        } else {
            ++general;
            returnRankine(m, strength, s, c);
            const double scale = stressNorm(trial0);
            CHECK(std::abs(s.xx - once.xx) + std::abs(s.yy - once.yy) + std::abs(s.zz - once.zz) <
                  1e-7 * scale);
            CHECK(std::abs(c - cOnce) < 1e-7 * scale / m.pWaveModulus);
        }
    }
    CHECK(onePlane > 8000);
    CHECK(open > 4000);
    CHECK(general > 4000);
}

TEST_CASE("uniaxial strain softening: peak sigma_t, linear softening, energy G_f / h", "[material]") {
    // Material point driven in uniaxial strain along x. Closed form: elastic to sigma_t, then the
    // stress falls linearly with the crack strain to zero at eps_f; dissipated work per volume is
    // 1/2 sigma_t eps_f = G_f / h.
    for (double h : {0.5e-3, 1.0e-3}) {
        const RockMaterial m = studyRock(h);
        Sym6 s;
        double epsP = 0, crack = 0, peak = 0, work = 0;
        const double de = 2e-6;
        for (int i = 0; i < 40000 && crack < m.crackStrainFull; ++i) {
            const double before = s.xx;
            Sym6 inc{de, 0, 0, 0, 0, 0};
            updateStress(m, 1.0, inc, s, epsP, crack);
            work += 0.5 * (before + s.xx) * de;
            peak = std::max(peak, s.xx);
            if (crack > 0) CHECK(s.xx == Approx(tensileLimit(m, crack, 1.0)).margin(1.0));
        }
        CHECK(peak == Approx(m.tensileStrength).epsilon(1e-3));
        CHECK(crack >= m.crackStrainFull);
        CHECK(epsP == 0.0);
        CHECK(s.xx == Approx(0.0).margin(1.0));
        // The remaining elastic energy is ~0 (stress 0): all work was dissipated.
        CHECK(work == Approx(m.fractureEnergy / h).epsilon(0.01));
    }
}

TEST_CASE("cohesion softens with plastic strain down to the residual", "[material]") {
    const RockMaterial m = studyRock();
    CHECK(dpKappa(m, 0.0, 1.0) == Approx(m.kappa0));
    CHECK(dpKappa(m, 0.5 * m.softeningStrain, 1.0) == Approx(0.5 * (m.kappa0 + m.kappaResidual)));
    CHECK(dpKappa(m, 10 * m.softeningStrain, 1.0) == Approx(m.kappaResidual));
    // Confined compression: repeated strain increments drive epsP through the softening branch and
    // the stress always ends on the current surface.
    Sym6 s{-20e6, -20e6, -20e6, 0, 0, 0};
    double epsP = 0, crack = 0;
    for (int i = 0; i < 400; ++i) {
        Sym6 inc{-1e-4, 0.3e-4, 0.3e-4, 0, 0, 0};
        if (updateStress(m, 1.0, inc, s, epsP, crack) && epsP > 0)
            CHECK(std::abs(yieldFunction(m, s, epsP)) < 1e-6 * m.kappa0);
    }
    CHECK(epsP > m.softeningStrain);
    CHECK(damage(m, epsP, crack) == Approx(1.0 - m.kappaResidual / m.kappa0));
}

TEST_CASE("an open crack loses its cohesion: only friction is left across it", "[material][crack]") {
    const RockMaterial m = studyRock();
    const double ef = m.crackStrainFull, mu = m.crackFriction, c0 = m.crackCohesion0;
    // The plane's cohesion is Mohr-Coulomb's of the UCS: c0 = UCS (1 - sin phi) / (2 cos phi).
    const double phi = 35.0 * M_PI / 180.0;
    CHECK(c0 == Approx(37.48e6 * (1 - std::sin(phi)) / (2 * std::cos(phi))));
    CHECK(mu == Approx(std::tan(phi)));
    // c (1 - (1 - r) D_t) + tan(phi) max(-sigma_n, 0), r = 0 by default, and the share r when set.
    CHECK(crackSlipLimit(m, 1.0, 0.0, 0.5 * ef, 0.0) == Approx(0.5 * c0));
    CHECK(crackSlipLimit(m, 1.0, 0.0, ef, 0.0) == Approx(0.0).margin(1e-9 * c0));
    CHECK(crackSlipLimit(m, 1.0, 0.0, 3.0 * ef, -4e6) == Approx(mu * 4e6));
    CHECK(crackSlipLimit(m, 1.0, 0.0, 3.0 * ef, 4e6) == Approx(0.0).margin(1e-9 * c0));
    CHECK(crackSlipLimit(m, 0.8, 10 * m.softeningStrain, 0.25 * ef, 0.0) ==
          Approx(0.8 * c0 * (m.kappaResidual / m.kappa0) * 0.75));
    const RockMaterial kept = test::studyRockWith([](RockConstants& c) { c.crackedCohesion = 0.1; }, 0.5e-3);
    CHECK(crackSlipLimit(kept, 1.0, 0.0, kept.crackStrainFull, 0.0) == Approx(0.1 * kept.crackCohesion0));

    // A fully open horizontal crack (normal z) under a pressure p and a shear traction tau along x
    // (no principal tension: tau < p): the plane slips until tau = tan(phi) p, its normal traction
    // unchanged; the intact cone would have held it.
    for (const double p : {5e6, 8e6}) {
        const double tau = 0.9 * p;
        Sym6 s{-p, -p, -p, 0, 0, tau}; // xz: the traction on the z plane along x
        double epsP = 0, crack = 2.0 * ef;
        float normal[3] = {0.0f, 0.0f, 1.0f};
        REQUIRE(insideCone(m, 1.0, s, epsP));
        REQUIRE(updateStress(m, 1.0, Sym6{}, s, epsP, crack, normal));
        CHECK(s.xz == Approx(mu * p).margin(1e-6 * c0));
        CHECK(s.zz == Approx(-p));
        CHECK(s.xx == Approx(-p));
        CHECK(s.xy == 0.0);
        CHECK(epsP == Approx((tau - mu * p) / (m.shear * std::sqrt(3.0))));
        CHECK(normal[2] == 1.0f);
    }
    // The same shear across an intact plane (no crack) stays.
    Sym6 s{-5e6, -5e6, -5e6, 0, 0, 4.5e6};
    double epsP = 0, crack = 0;
    float normal[3] = {0.0f, 0.0f, 0.0f};
    CHECK_FALSE(updateStress(m, 1.0, Sym6{}, s, epsP, crack, normal));
    CHECK(s.xz == 4.5e6);
    // A shear on the planes across the crack's (xy: tractions on the x and y planes) does not slip it.
    Sym6 t{-5e6, -5e6, -5e6, 4.5e6, 0, 0};
    crack = 2.0 * ef;
    float up[3] = {0.0f, 0.0f, 1.0f};
    updateStress(m, 1.0, Sym6{}, t, epsP, crack, up);
    CHECK(t.xy == 4.5e6);
}

TEST_CASE("a first crack records its plane: the direction of its opening", "[material][crack]") {
    const RockMaterial m = studyRock();
    // Uniaxial strain along a direction d in the x-y plane: the crack opens normal to d.
    const double a = 0.4;
    const double dx = std::cos(a), dy = std::sin(a);
    Sym6 s;
    double epsP = 0, crack = 0;
    float normal[3] = {0.0f, 0.0f, 0.0f};
    for (int i = 0; i < 2000 && crack == 0.0; ++i) {
        const double e = 2e-6;
        Sym6 inc{e * dx * dx, e * dy * dy, 0, e * dx * dy, 0, 0};
        updateStress(m, 1.0, inc, s, epsP, crack, normal);
    }
    REQUIRE(crack > 0.0);
    CHECK(std::abs(normal[0] * dx + normal[1] * dy) == Approx(1.0).epsilon(1e-5));
    CHECK(normal[2] == Approx(0.0).margin(1e-5));
}
