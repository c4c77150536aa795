// Jet placements from the pick's geometry: aim points, clearances, refusals.
#include "convert/FromScene.h"
#include "coupling/JetLayout.h"
#include "sim/Cut.h"

#include <catch2/catch.hpp>
#include <cmath>

using namespace jetpick;

namespace {
SceneDesc sceneFor(const std::string& mode, double l) {
    SceneDesc s;
    s.jet.mode = mode;
    s.jet.distance = l;
    return s;
}
Vec3 add(const Vec3& a, const Vec3& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
double dot(const Vec3& a, const Vec3& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
} // namespace

TEST_CASE("P0 clears the pick's front face by the jet radius and the clearance", "[jet][layout]") {
    // At 5 and 10 mm the surface cuts the carbide cone's rake face; at 20 mm it cuts the steel body
    // cone, which leans back further (P0 then lies behind the tip).
    {
        SceneDesc s = sceneFor("JFP", 0.0);
        s.pick.depth = 20e-3;
        const JetLayout L = jetLayout(s);
        const PickGeometry pick(pickShapeFromScene(s.pick));
        Vec3 n;
        CHECK(L.reference[0] < 0.0);
        CHECK(pick.signedDistance(L.reference, {0, 0, 0}, n) > L.radius);
        CHECK(pick.signedDistance(add(L.reference, {-2.0 * kJetClearance, 0, 0}), {0, 0, 0}, n) < L.radius);
    }
    for (double d : {5e-3, 10e-3}) {
        SceneDesc s = sceneFor("JFP", 0.0);
        s.pick.depth = d;
        const JetLayout L = jetLayout(s);
        const PickGeometry pick(pickShapeFromScene(s.pick));
        Vec3 n;
        // P0 lies on the surface, ahead of the tip, at r + clearance from the pick.
        CHECK(L.reference[2] == Approx(d));
        // The rake face leans back by 5 deg: the horizontal gap r + clearance is a normal distance
        // of (r + clearance) cos 5 deg.
        const double rake = 5.0 * M_PI / 180.0;
        CHECK(pick.signedDistance(L.reference, {0, 0, 0}, n) ==
              Approx((L.radius + kJetClearance) * std::cos(rake)).epsilon(1e-6));
        CHECK(L.reference[0] > 0.0);
        // Hand estimate: the rake face is tangent to the nose one R ahead of the centre, then leans
        // back by the rake angle (5 deg) up to the surface.
        const double R = 1e-3;
        const double faceX = R * std::cos(rake) - (d - R - R * std::sin(rake)) * std::tan(rake);
        CHECK(L.reference[0] == Approx(faceX + L.radius + kJetClearance).margin(1e-6));
    }
}

TEST_CASE("JFP and JSP aim l from P0 with the standoff along the jet; JSP at l = 0 is JFP at 0",
          "[jet][layout]") {
    const JetLayout f0 = jetLayout(sceneFor("JFP", 0.0)), s0 = jetLayout(sceneFor("JSP", 0.0));
    for (int a = 0; a < 3; ++a) {
        CHECK(f0.aim[size_t(a)] == Approx(s0.aim[size_t(a)]).margin(1e-12));
        CHECK(f0.exit[size_t(a)] == Approx(s0.exit[size_t(a)]).margin(1e-12));
    }
    for (double l : {2e-3, 5e-3, 10e-3, 15e-3}) {
        const JetLayout f = jetLayout(sceneFor("JFP", l)), s = jetLayout(sceneFor("JSP", l));
        CHECK(f.aim[0] - f.reference[0] == Approx(l));
        CHECK(s.aim[1] - s.reference[1] == Approx(l));
        CHECK(f.clearance >= 0.0);
        CHECK(s.clearance >= 0.0);
        const Vec3 back{f.aim[0] - f.exit[0], f.aim[1] - f.exit[1], f.aim[2] - f.exit[2]};
        CHECK(std::sqrt(dot(back, back)) == Approx(5e-3)); // the standoff
        CHECK(f.direction[2] == Approx(-1.0));             // vertical by default
        // v = 44.67 sqrt(40)
        CHECK(f.speed == Approx(44.67 * std::sqrt(40.0)));
    }
}

TEST_CASE("JCP leaves the nose along the axis; JRP leaves the clearance face aimed at the tip",
          "[jet][layout]") {
    const JetLayout c = jetLayout(sceneFor("JCP", 0.0));
    const PickGeometry pick(pickShapeFromScene(SceneDesc{}.pick));
    Vec3 n;
    CHECK(std::abs(pick.signedDistance(c.exit, {0, 0, 0}, n)) < 1e-9);
    CHECK(dot(c.direction, pick.axis()) == Approx(-1.0));
    CHECK(c.direction[0] > 0.0); // forward and down at the attack angle
    CHECK(c.direction[2] == Approx(-std::sin(45.0 * M_PI / 180.0)));

    const JetLayout r = jetLayout(sceneFor("JRP", 0.0));
    CHECK(std::abs(pick.signedDistance(r.exit, {0, 0, 0}, n)) < 1e-9);
    CHECK(r.exit[0] == Approx(-5e-3)); // the standoff behind the tip
    CHECK(r.exit[2] > 0.0);            // on the clearance face, above the tip's level
    CHECK(r.exit[2] < 5e-3 * std::tan(6.0 * M_PI / 180.0) + 1e-3);
    CHECK(r.direction[0] > 0.99); // from behind, towards the tip
}

TEST_CASE("every layout of the study clears the pick", "[jet][layout]") {
    for (const char* mode : {"JFP", "JSP"})
        for (double d : {5e-3, 10e-3, 15e-3, 20e-3})
            for (double l : {0.0, 2e-3, 5e-3, 10e-3, 15e-3})
                for (double tilt : {-1.0, 30.0, 60.0}) {
                    SceneDesc s = sceneFor(mode, l);
                    s.pick.depth = d;
                    s.jet.inclination = tilt;
                    CHECK(jetLayout(s).clearance > 0.0);
                }
    // The clearance measure itself: a cylinder through the nose is deep inside, one far ahead is
    // its distance minus its radius away.
    const PickGeometry pick(pickShapeFromScene(SceneDesc{}.pick));
    CHECK(jetClearance(pick, {0, 0, 5e-3}, {0, 0, -1}, 5e-3, 1e-3) < -0.5e-3);
    Vec3 n;
    const double far = pick.signedDistance({21e-3, 0, 0}, {0, 0, 0}, n);
    CHECK(jetClearance(pick, {21e-3, 0, 5e-3}, {0, 0, -1}, 5e-3, 1e-3) == Approx(far - 1e-3).epsilon(0.02));
}
