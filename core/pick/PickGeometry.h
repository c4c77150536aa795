#pragma once
// The pick as an analytic solid of revolution (docs/theory.md §3): spherical nose, carbide cone, steel
// body cone, shank. Signed distance and outward normal in closed form.
//
// Profile (meridian half-plane): t along the pick axis from the nose-sphere centre C towards the
// shank, rho the distance from the axis. The boundary runs
//   nose arc (radius R about C, from the tip t = -R to its tangent point with the cone),
//   carbide cone (half-angle alpha) out to the carbide radius,
//   body cone (half-angle beta) out to the body radius (a flat shoulder when beta = 0),
//   shank cylinder of length = body diameter, flat back face.
// The radius is a non-decreasing concave function of t, so the solid is convex and its distance
// from a point is the 2-D distance in the meridian plane to that boundary.
//
// World placement: x cutting direction, z up. The axis unit vector a points from the tip to the
// shank, up and back: a = (-cos gamma, 0, sin gamma) for the attack angle gamma. The pick is placed
// by its tip: the lowest point of the nose, C - R z.
//
// Units: SI. Thread safety: const methods only; safe to share.

#include <array>

namespace jetpick {

using Vec3 = std::array<double, 3>;

/// No defaults: the scene's are the only ones (pickShapeFromScene(), convert/FromScene.h).
struct PickShape {
    double noseRadius = 0;      ///< R, m
    double coneHalfAngle = 0;   ///< alpha, degrees
    double carbideDiameter = 0; ///< m
    double bodyHalfAngle = 0;   ///< beta, degrees
    double bodyDiameter = 0;    ///< m
    double attackAngle = 0;     ///< gamma, degrees
};

class PickGeometry {
  public:
    explicit PickGeometry(const PickShape& shape);

    /// Signed distance of the world point p from the pick surface (negative inside) for the pick
    /// whose tip (lowest nose point) is at `tip`; `normal` gets the outward unit normal of the
    /// nearest surface point (the gradient of the distance).
    double signedDistance(const Vec3& p, const Vec3& tip, Vec3& normal) const;

    /// Whether the world point p is inside the pick whose tip is at `tip` (signedDistance() < 0,
    /// without the nearest-point search).
    bool contains(const Vec3& p, const Vec3& tip) const;

    /// Signed distance in the meridian plane (t, rho >= 0), and the outward normal (nt, nrho).
    double profileDistance(double t, double rho, double& nt, double& nrho) const;

    /// Axis unit vector (tip to shank) and the nose-sphere centre relative to the tip.
    const Vec3& axis() const { return mAxis; }
    Vec3 centreFromTip() const { return {0.0, 0.0, mShape.noseRadius}; }

    /// Whether the segment p + u s, 0 <= s <= sMax (p relative to the tip, m; u in m per unit of s)
    /// comes within `margin` (m) of the pick. Conservative: it tests the pick's bounding cone, the
    /// carbide cone continued to its apex (the profile is concave, so the whole solid lies inside
    /// it), grown by `margin`. A false answer is exact: the segment stays farther than `margin`.
    bool segmentMayReach(const Vec3& p, const Vec3& u, double sMax, double margin) const;

    /// Axis-aligned box, relative to the tip, of the part of the pick below height `zMax` over
    /// the tip (the part that can meet the rock), grown by `margin`.
    void boxBelow(double zMax, double margin, Vec3& lo, Vec3& hi) const;

    /// The rearmost point (x relative to the tip, m, at most 0) at which the pick, moving along +x,
    /// can still touch rock below the height `zMax` over the tip: behind it the pick's section at
    /// every height is no wider than what its part ahead has swept clear already (within
    /// `tolerance`, m), so it moves through its own groove. Sampled every `step` (m) along x and z,
    /// the widths found by bisection. For a pick whose clearance face rises behind the tip this
    /// is where its flanks stop widening the groove, well ahead of its rear at the surface.
    double sweptRear(double zMax, double step, double tolerance) const;

    /// Profile vertices: tangent point nose/cone, cone/body seam, body/shank seam, end of shank.
    struct Vertex {
        double t, rho;
    };
    const std::array<Vertex, 5>& profile() const { return mVertex; }

  private:
    /// The profile's radius at axial position t, or -1 beyond the solid's length.
    double profileRadius(double t) const;

    PickShape mShape;
    Vec3 mAxis{};
    /// mVertex[0] tangent point of nose and cone, [1] end of the carbide cone, [2] end of the
    /// body cone, [3] end of the shank, [4] centre of the back face (rho = 0).
    std::array<Vertex, 5> mVertex{};
};

} // namespace jetpick
