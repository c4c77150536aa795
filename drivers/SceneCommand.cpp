// jetpick scene: every key with its default (--print-defaults), a file checked and resolved
// (--check), the jet layouts of a scene as JSON (--layouts).
#include "Commands.h"
#include "SceneFile.h"
#include "convert/FromScene.h"
#include "coupling/JetLayout.h"
#include "pick/PickGeometry.h"

#include <algorithm>
#include <cmath>
#include <iostream>

namespace jetpick::driver {
namespace {

/// The pick's section by the plane y = 0 and its footprint at the rock surface, and the jet of
/// every mode, relative to the tip, in mm.
json layoutsJson(const SceneDesc& scene) {
    const PickGeometry pick(pickShapeFromScene(scene.pick));
    const Vec3 a = pick.axis(), c = pick.centreFromTip();
    const Vec3 b{a[2], 0.0, -a[0]}; // across the axis in the x-z plane
    const auto& v = pick.profile();
    const double R = scene.pick.noseRadius, d = scene.pick.depth;
    // Meridian profile (t, rho) sampled: the nose arc, then the vertices.
    std::vector<std::array<double, 2>> profile;
    for (int k = 0; k <= 20; ++k) {
        const double t = -R + (v[0].t + R) * k / 20.0;
        profile.push_back({t, std::sqrt(std::max(R * R - t * t, 0.0))});
    }
    for (size_t k = 1; k < v.size(); ++k) profile.push_back({v[k].t, v[k].rho});
    json side = json::array();
    for (int sgn : {1, -1}) {
        std::vector<std::array<double, 2>> half;
        for (const auto& q : profile)
            half.push_back({(c[0] + q[0] * a[0] + sgn * q[1] * b[0]) * 1e3,
                            (c[2] + q[0] * a[2] + sgn * q[1] * b[2]) * 1e3});
        if (sgn < 0) std::reverse(half.begin(), half.end());
        for (const auto& p : half) side.push_back({p[0], p[1]});
    }
    // Footprint at z = d: rays from the axis point at that height, bisected on the distance.
    json top = json::array();
    const Vec3 centre{a[0] * (d - R) / a[2], 0.0, d};
    Vec3 n;
    for (int k = 0; k <= 72; ++k) {
        const double phi = 2.0 * M_PI * k / 72.0, ex = std::cos(phi), ey = std::sin(phi);
        double lo = 0.0, hi = 0.2;
        for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            const Vec3 p{centre[0] + mid * ex, mid * ey, d};
            (pick.signedDistance(p, {0, 0, 0}, n) < 0.0 ? lo : hi) = mid;
        }
        top.push_back({(centre[0] + lo * ex) * 1e3, lo * ey * 1e3});
    }
    const auto mm = [](const Vec3& p) { return json::array({p[0] * 1e3, p[1] * 1e3, p[2] * 1e3}); };
    json modes = json::object();
    for (const char* mode : {"JCP", "JFP", "JRP", "JSP"}) {
        SceneDesc s = scene;
        s.jet.mode = mode;
        const JetLayout L = jetLayout(s);
        modes[mode] = {
            {"exit_mm", mm(L.exit)},       {"direction", {L.direction[0], L.direction[1], L.direction[2]}},
            {"aim_mm", mm(L.aim)},         {"reference_mm", mm(L.reference)},
            {"radius_mm", L.radius * 1e3}, {"clearance_mm", L.clearance * 1e3}};
    }
    return {{"depth_mm", d * 1e3},
            {"distance_mm", scene.jet.distance * 1e3},
            {"standoff_mm", scene.jet.standoff * 1e3},
            {"pick", {{"side_xz_mm", side}, {"top_xy_mm", top}}},
            {"modes", modes}};
}

} // namespace

int sceneCommand(const SceneOptions& opt) {
    if (opt.printLayouts) {
        SceneDesc scene;
        if (!opt.checkFile.empty() && !loadScene(opt.checkFile, {}, scene)) return kBadInput;
        std::cout << layoutsJson(scene).dump(1) << "\n";
        return kOk;
    }
    if (!opt.checkFile.empty()) {
        SceneDesc scene;
        if (!loadScene(opt.checkFile, {}, scene)) return kBadInput;
        std::cout << sceneToToml(scene, false);
        return kOk;
    }
    if (opt.printDefaults) {
        std::cout << "# jetpick default scene: every key, its unit, allowed range and meaning.\n"
                     "# Values are in the units named by the key (MPa, mm, deg) or SI otherwise.\n\n"
                  << sceneToToml(SceneDesc{}, true);
        return kOk;
    }
    std::cerr << "jetpick: scene: say --print-defaults or --check FILE\n";
    return kBadInput;
}

} // namespace jetpick::driver
