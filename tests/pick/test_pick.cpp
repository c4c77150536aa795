// The pick's analytic surface: hand-computed points, seams, the axis, and a brute-force oracle.
#include "convert/FromScene.h"
#include "pick/PickGeometry.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

using namespace jetpick;

namespace {
constexpr double mm = 1e-3;
const double kAlpha = 40.0 * M_PI / 180.0, kBeta = 25.0 * M_PI / 180.0;

PickGeometry defaultPick() {
    return PickGeometry(
        pickShapeFromScene(PickDesc{})); // R 1 mm, 40 deg, carbide 18 mm, body 25 deg / 40 mm, attack 45 deg
}

double profile(const PickGeometry& g, double t, double rho) {
    double nt, nr;
    return g.profileDistance(t, rho, nt, nr);
}
} // namespace

TEST_CASE("pick profile vertices follow from the shape", "[pick]") {
    const PickGeometry g = defaultPick();
    const auto& v = g.profile();
    CHECK(v[0].t == Approx(-1 * mm * std::sin(kAlpha)));
    CHECK(v[0].rho == Approx(1 * mm * std::cos(kAlpha)));
    CHECK(v[1].rho == Approx(9 * mm));
    CHECK(v[1].t == Approx(v[0].t + (9 * mm - v[0].rho) / std::tan(kAlpha)));
    CHECK(v[2].rho == Approx(20 * mm));
    CHECK(v[2].t == Approx(v[1].t + 11 * mm / std::tan(kBeta)));
}

TEST_CASE("pick signed distance at hand-computed points", "[pick]") {
    const PickGeometry g = defaultPick();
    const auto& v = g.profile();
    const double R = 1 * mm;
    double nt, nr;
    SECTION("on the axis") {
        // In front of the tip.
        CHECK(g.profileDistance(-R - 0.5 * mm, 0, nt, nr) == Approx(0.5 * mm));
        CHECK(nt == Approx(-1.0));
        CHECK(nr == Approx(0.0).margin(1e-12));
        // The nose centre: the sphere and the tangent cone are both R away.
        CHECK(profile(g, 0, 0) == Approx(-R));
        // Deep inside: the distance to the cone generator, 5 sin(alpha) + R for t = 5 mm.
        CHECK(profile(g, 5 * mm, 0) == Approx(-(5 * mm * std::sin(kAlpha) + R)));
        // Behind the back face.
        CHECK(profile(g, v[3].t + 2 * mm, 0) == Approx(2 * mm));
    }
    SECTION("nose-cone seam (tangent: smooth)") {
        const double n0t = -std::sin(kAlpha), n0r = std::cos(kAlpha);
        CHECK(g.profileDistance(v[0].t + 0.3 * mm * n0t, v[0].rho + 0.3 * mm * n0r, nt, nr) ==
              Approx(0.3 * mm));
        CHECK(nt == Approx(n0t));
        CHECK(nr == Approx(n0r));
        CHECK(profile(g, v[0].t - 0.2 * mm * n0t, v[0].rho - 0.2 * mm * n0r) == Approx(-0.2 * mm));
    }
    SECTION("cone-body seam (a convex corner of 15 degrees)") {
        const double n1t = -std::sin(kAlpha), n1r = std::cos(kAlpha);
        const double n2t = -std::sin(kBeta), n2r = std::cos(kBeta);
        const double bt = n1t + n2t, br = n1r + n2r, bl = std::hypot(bt, br);
        // Outside along the bisector: the corner itself is nearest.
        CHECK(g.profileDistance(v[1].t + 0.5 * mm * bt / bl, v[1].rho + 0.5 * mm * br / bl, nt, nr) ==
              Approx(0.5 * mm));
        CHECK(nt == Approx(bt / bl));
        // Inside along the bisector: both faces at 0.3 cos(7.5 deg).
        CHECK(profile(g, v[1].t - 0.3 * mm * bt / bl, v[1].rho - 0.3 * mm * br / bl) ==
              Approx(-0.3 * mm * std::cos(7.5 * M_PI / 180.0)));
        // Outside the carbide face just before the seam.
        CHECK(profile(g, v[1].t - 1 * mm * std::cos(kAlpha) + 0.2 * mm * n1t,
                      v[1].rho - 1 * mm * std::sin(kAlpha) + 0.2 * mm * n1r) == Approx(0.2 * mm));
    }
    SECTION("world frame: the tip is the lowest point, the nose leads") {
        const Vec3 tip = {0.01, -0.002, -0.01};
        Vec3 n;
        CHECK(g.signedDistance({tip[0], tip[1], tip[2] - 0.5 * mm}, tip, n) == Approx(0.5 * mm));
        CHECK(n[2] == Approx(-1.0));
        CHECK(g.signedDistance({tip[0] + R + 0.4 * mm, tip[1], tip[2] + R}, tip, n) == Approx(0.4 * mm));
        CHECK(n[0] == Approx(1.0));
        CHECK(g.signedDistance({tip[0], tip[1], tip[2] + R}, tip, n) == Approx(-R));
        // The axis points up and back at the attack angle.
        CHECK(g.axis()[0] == Approx(-std::cos(M_PI / 4)));
        CHECK(g.axis()[2] == Approx(std::sin(M_PI / 4)));
    }
}

TEST_CASE("pick signed distance against a brute-force sampled boundary", "[pick]") {
    const PickGeometry g = defaultPick();
    const auto& v = g.profile();
    const double R = 1 * mm;
    // The boundary sampled every 2 micrometres.
    std::vector<std::pair<double, double>> pts;
    const double phi0 = std::atan2(v[0].rho, v[0].t);
    for (double phi = phi0; phi <= M_PI; phi += 2e-3) pts.emplace_back(R * std::cos(phi), R * std::sin(phi));
    for (int k = 0; k < 4; ++k) {
        const double len = std::hypot(v[k + 1].t - v[k].t, v[k + 1].rho - v[k].rho);
        const int n = std::max(1, int(len / 2e-6));
        for (int s = 0; s <= n; ++s)
            pts.emplace_back(v[k].t + (v[k + 1].t - v[k].t) * s / n,
                             v[k].rho + (v[k + 1].rho - v[k].rho) * s / n);
    }
    std::mt19937 rng(2);
    std::uniform_real_distribution<double> ut(-5 * mm, v[3].t + 5 * mm), ur(0.0, 25 * mm);
    for (int i = 0; i < 300; ++i) {
        const double t = ut(rng), rho = ur(rng);
        double best = 1e9;
        for (const auto& [qt, qr] : pts) best = std::min(best, std::hypot(t - qt, rho - qr));
        double nt, nr;
        const double d = g.profileDistance(t, rho, nt, nr);
        CHECK(std::abs(d) == Approx(best).margin(2e-6));
        // The normal is the distance gradient: stepping along it changes the distance by the step.
        const double eps = 1e-7;
        if (std::abs(d) > 1e-5)
            CHECK(profile(g, t + eps * nt, rho + eps * nr) - d == Approx(eps).epsilon(1e-3));
    }
}

TEST_CASE("the pick's inside test agrees with the sign of its distance", "[pick]") {
    const PickGeometry g = defaultPick();
    const Vec3 tip{1 * mm, -2 * mm, 3 * mm};
    std::mt19937 rng(7);
    // Points around the nose and the cone, where the water meets the pick, and far up the body.
    std::uniform_real_distribution<double> near(-4 * mm, 4 * mm), far(-30 * mm, 30 * mm);
    size_t inside = 0, checked = 0;
    for (int i = 0; i < 20000; ++i) {
        const bool close = i % 2 == 0;
        const Vec3 p{tip[0] + (close ? near(rng) : far(rng)), tip[1] + (close ? near(rng) : far(rng)),
                     tip[2] + (close ? near(rng) + 3 * mm : far(rng) + 30 * mm)};
        Vec3 n;
        const double d = g.signedDistance(p, tip, n);
        if (std::abs(d) < 1e-12) continue; // on the surface either answer is right
        CHECK(g.contains(p, tip) == (d < 0.0));
        inside += d < 0.0;
        ++checked;
    }
    CHECK(inside > checked / 10);
    CHECK(inside < checked - checked / 10);
}

TEST_CASE("pick box below a height contains the clipped surface", "[pick]") {
    const PickGeometry g = defaultPick();
    Vec3 lo, hi;
    const double zMax = 10 * mm;
    g.boxBelow(zMax, 0.0, lo, hi);
    // The nose and the clearance side are inside; the box does not reach far above zMax.
    CHECK(lo[2] <= 0.0);
    CHECK(hi[2] <= zMax + 1e-12);
    CHECK(lo[0] <= -1e-3);
    CHECK(hi[0] >= 1 * mm);
    // Every surface point below zMax lies in the box (random points projected onto the surface).
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u(-0.04, 0.04);
    const Vec3 tip = {0, 0, 0};
    for (int i = 0; i < 2000; ++i) {
        Vec3 p = {u(rng), u(rng), u(rng)}, n;
        const double d = g.signedDistance(p, tip, n);
        for (int k = 0; k < 3; ++k) p[k] -= d * n[k];
        if (p[2] > zMax) continue;
        for (int k = 0; k < 3; ++k) {
            CHECK(p[k] >= lo[k] - 1e-9);
            CHECK(p[k] <= hi[k] + 1e-9);
        }
    }
}

namespace {
/// Oracle for the grown bounding cone: the largest of (q . a) - |q| cos(alpha) along the segment, q
/// from the grown cone's apex (positive inside, negative outside); the function is concave along
/// a line (linear minus a norm), so a golden-section search finds its maximum.
double coneDepthMax(const PickGeometry& g, const Vec3& p, const Vec3& u, double sMax, double margin) {
    const auto& v = g.profile();
    // The carbide cone's line through the nose-cone tangent point meets the axis at its apex; growing
    // the cone by `margin` moves the apex back by margin / sin(alpha).
    const double tApex = v[0].t - v[0].rho / std::tan(kAlpha) - margin / std::sin(kAlpha);
    const Vec3 a = g.axis(), c = g.centreFromTip();
    const Vec3 apex = {c[0] + tApex * a[0], c[1] + tApex * a[1], c[2] + tApex * a[2]};
    auto depth = [&](double s) {
        const Vec3 q = {p[0] + u[0] * s - apex[0], p[1] + u[1] * s - apex[1], p[2] + u[2] * s - apex[2]};
        return q[0] * a[0] + q[1] * a[1] + q[2] * a[2] -
               std::cos(kAlpha) * std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    };
    double lo = 0, hi = sMax;
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    for (int it = 0; it < 200; ++it) {
        const double m1 = hi - r * (hi - lo), m2 = lo + r * (hi - lo);
        (depth(m1) < depth(m2) ? lo : hi) = depth(m1) < depth(m2) ? m1 : m2;
    }
    return std::max({depth(0.0), depth(sMax), depth(0.5 * (lo + hi))});
}
} // namespace

TEST_CASE("a segment's reach of the pick: exact for the bounding cone, never missing the pick", "[pick]") {
    const PickGeometry g = defaultPick();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> pos(-20 * mm, 20 * mm), dir(-1.0, 1.0), len(0.0, 30 * mm);
    size_t reach = 0, miss = 0, hitsPick = 0;
    for (int n = 0; n < 3000; ++n) {
        const double margin = n % 2 ? 0.5 * mm : 0.0;
        const Vec3 p = {pos(rng), pos(rng), pos(rng)};
        Vec3 u = {dir(rng), dir(rng), dir(rng)};
        const double s = len(rng);
        const bool got = g.segmentMayReach(p, u, s, margin);
        (got ? reach : miss)++;
        const double depth = coneDepthMax(g, p, u, s, margin);
        INFO("segment " << n << " from (" << p[0] / mm << ", " << p[1] / mm << ", " << p[2] / mm
                        << ") mm, margin " << margin / mm << " mm: deepest in the grown cone " << depth / mm
                        << " mm");
        if (depth > 1e-9) CHECK(got);
        if (depth < -1e-9) CHECK_FALSE(got);
        // The pick itself, sampled every 0.05 mm along the segment: a point within the margin of
        // its surface means the segment reaches it.
        bool near = false;
        Vec3 normal;
        for (double t = 0.0; t <= s && !near; t += 0.05 * mm)
            near = g.signedDistance({p[0] + u[0] * t, p[1] + u[1] * t, p[2] + u[2] * t}, {0, 0, 0}, normal) <=
                   margin;
        hitsPick += near;
        if (near) CHECK(got);
    }
    // Both answers occur, and the pick is hit often enough for its check to mean something.
    CHECK(reach > 300);
    CHECK(miss > 300);
    CHECK(hitsPick > 300);
    // By hand: rising straight up 5 mm ahead of the tip stays ahead of the rake face (5 degrees
    // from the vertical, leaning back); running back at the tip's height meets the nose.
    CHECK_FALSE(g.segmentMayReach({5 * mm, 0, 1 * mm}, {0, 0, 1}, 20 * mm, 0.5 * mm));
    CHECK(g.segmentMayReach({5 * mm, 0, 1 * mm}, {-1, 0, 0}, 20 * mm, 0.5 * mm));
    // From 1.5 mm ahead at 0.5 mm up (0.58 mm from the nose), rising: clear of the cone (its apex
    // 1.1 mm ahead of the tip, 0.1 mm under it) with no margin, inside it with a margin of 1 mm.
    CHECK_FALSE(g.segmentMayReach({1.5 * mm, 0, 0.5 * mm}, {0, 0, 1}, 20 * mm, 0.0));
    CHECK(g.segmentMayReach({1.5 * mm, 0, 0.5 * mm}, {0, 0, 1}, 20 * mm, 1 * mm));
}

namespace {
/// Half-width of the pick's section at (x, z) (relative to the tip), or -1 outside it.
double sectionWidth(const PickGeometry& g, double x, double z) {
    if (!g.contains({x, 0.0, z}, {0, 0, 0})) return -1.0;
    double in = 0.0, out = 0.1;
    for (int it = 0; it < 50; ++it)
        (g.contains({x, 0.5 * (in + out), z}, {0, 0, 0}) ? in : out) = 0.5 * (in + out);
    return in;
}
} // namespace

TEST_CASE("the pick's swept rear: where its sections stop widening the groove", "[pick]") {
    SECTION("a single cone: the centre of its section at the top height") {
        // No nose, one 40 degree cone long enough: a horizontal plane cuts it in an ellipse whose
        // ends lie on the generators at gamma + alpha and gamma - alpha; it is widest at its
        // centre, half-way between them, and the centre moves back with the height.
        PickShape s = pickShapeFromScene(PickDesc{});
        s.noseRadius = 0.0;
        s.carbideDiameter = 0.4;
        s.bodyDiameter = 0.4;
        s.bodyHalfAngle = 40.0;
        const PickGeometry g(s);
        const double zMax = 12.5 * mm, step = 0.05 * mm;
        const double g1 = (45.0 + 40.0) * M_PI / 180.0, g2 = (45.0 - 40.0) * M_PI / 180.0;
        const double centre = -0.5 * zMax * (1.0 / std::tan(g1) + 1.0 / std::tan(g2));
        CHECK(g.sweptRear(zMax, step, 0.0) == Approx(centre).margin(2.0 * step));
    }
    SECTION("the default pick against a search of each height's widest section") {
        // The sections of a convex solid at one height have a width that is concave in x: the
        // rearmost point that still widens the groove at that height is the rearmost one within
        // the tolerance of the widest, found by golden section and bisection; the pick's swept
        // rear is the rearmost over the heights.
        const PickGeometry g = defaultPick();
        for (const double d : {5 * mm, 10 * mm, 20 * mm}) {
            const double h = d / 8, zMax = d + 2 * h, step = h / 8, tol = 0.01 * h;
            Vec3 lo, hi;
            g.boxBelow(zMax, 0.0, lo, hi);
            double oracle = 0.0;
            for (double z = std::max(hi[2], 0.0); z >= lo[2]; z -= step) {
                double a = lo[0], b = hi[0];
                const double r = 0.5 * (std::sqrt(5.0) - 1.0);
                for (int it = 0; it < 80; ++it) {
                    const double m1 = b - r * (b - a), m2 = a + r * (b - a);
                    if (sectionWidth(g, m1, z) < sectionWidth(g, m2, z))
                        a = m1;
                    else
                        b = m2;
                }
                const double widest = sectionWidth(g, 0.5 * (a + b), z);
                if (widest < 0) continue;
                double ahead = 0.5 * (a + b), behind = lo[0] - step;
                for (int it = 0; it < 60; ++it) {
                    const double m = 0.5 * (ahead + behind);
                    (sectionWidth(g, m, z) >= widest - tol ? ahead : behind) = m;
                }
                oracle = std::min(oracle, ahead);
            }
            const double got = g.sweptRear(zMax, step, tol);
            INFO("d = " << d / mm << " mm: swept rear " << got / mm << " mm, oracle " << oracle / mm
                        << " mm, the pick's rear at the surface " << lo[0] / mm << " mm");
            CHECK(got == Approx(oracle).margin(2.0 * step));
            // Well ahead of the pick's rear at the surface: its body runs in its own groove there.
            CHECK(got > lo[0] + 10 * mm);
        }
    }
}
