#include "pick/PickGeometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace jetpick {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Nearest point of the segment a-b to p (2-D), its squared distance.
double nearestOnSegment(double pt, double pr, double at, double ar, double bt, double br, double& qt,
                        double& qr) {
    const double dt = bt - at, dr = br - ar, len2 = dt * dt + dr * dr;
    double s = len2 > 0 ? ((pt - at) * dt + (pr - ar) * dr) / len2 : 0.0;
    s = std::clamp(s, 0.0, 1.0);
    qt = at + s * dt;
    qr = ar + s * dr;
    return (pt - qt) * (pt - qt) + (pr - qr) * (pr - qr);
}

} // namespace

PickGeometry::PickGeometry(const PickShape& s) : mShape(s) {
    const double R = s.noseRadius, alpha = s.coneHalfAngle * kDeg, beta = s.bodyHalfAngle * kDeg;
    const double rc = 0.5 * s.carbideDiameter, rb = 0.5 * s.bodyDiameter;
    if (!(R >= 0 && alpha > 0 && alpha < M_PI / 2 && beta >= 0 && beta < M_PI / 2 &&
          rc > R * std::cos(alpha) && rb >= rc))
        throw std::invalid_argument(
            "pick: inconsistent shape (need 0 < cone angle < 90, carbide radius above "
            "the nose tangent point, body diameter >= carbide diameter)");
    const double gamma = s.attackAngle * kDeg;
    mAxis = {-std::cos(gamma), 0.0, std::sin(gamma)};
    // Nose-cone tangent point: where the sphere's normal is perpendicular to the cone generator.
    mVertex[0] = {-R * std::sin(alpha), R * std::cos(alpha)};
    mVertex[1] = {mVertex[0].t + (rc - mVertex[0].rho) / std::tan(alpha), rc};
    mVertex[2] = {mVertex[1].t + (beta > 0 ? (rb - rc) / std::tan(beta) : 0.0), rb};
    mVertex[3] = {mVertex[2].t + 2.0 * rb, rb}; // shank: one body diameter long
    mVertex[4] = {mVertex[3].t, 0.0};
}

double PickGeometry::profileRadius(double t) const {
    const double R = mShape.noseRadius;
    if (t < -R || t > mVertex[3].t) return -1.0;
    if (t <= mVertex[0].t) return std::sqrt(std::max(R * R - t * t, 0.0));
    if (t <= mVertex[1].t)
        return mVertex[0].rho +
               (t - mVertex[0].t) * (mVertex[1].rho - mVertex[0].rho) / (mVertex[1].t - mVertex[0].t);
    if (t < mVertex[2].t)
        return mVertex[1].rho +
               (t - mVertex[1].t) * (mVertex[2].rho - mVertex[1].rho) / (mVertex[2].t - mVertex[1].t);
    return mVertex[2].rho;
}

bool PickGeometry::contains(const Vec3& p, const Vec3& tip) const {
    const Vec3 rel = {p[0] - tip[0], p[1] - tip[1], p[2] - tip[2] - mShape.noseRadius};
    const double t = rel[0] * mAxis[0] + rel[1] * mAxis[1] + rel[2] * mAxis[2];
    const double rho2 = rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2] - t * t;
    const double radius = profileRadius(t);
    // The inside test of profileDistance() (a point on the surface may fall either way).
    return radius >= 0.0 && std::sqrt(std::max(rho2, 0.0)) <= radius;
}

double PickGeometry::profileDistance(double t, double rho, double& nt, double& nrho) const {
    const double R = mShape.noseRadius;
    // Inside test: t within the solid's length and rho under the profile radius.
    const double radius = profileRadius(t);
    const bool inside = rho <= radius;

    // Nearest boundary point: the nose arc, then the four segments.
    double best = std::numeric_limits<double>::infinity(), qt = 0, qr = 0, pieceNt = 0, pieceNr = 0;
    {
        const double phi = std::atan2(rho, t), phi0 = std::atan2(mVertex[0].rho, mVertex[0].t);
        if (phi >= phi0) {
            const double r = std::hypot(t, rho);
            const double ct = r > 0 ? t / r : -1.0, cr = r > 0 ? rho / r : 0.0;
            best = (r - R) * (r - R);
            qt = R * ct;
            qr = R * cr;
            pieceNt = ct;
            pieceNr = cr;
        }
    }
    const Vertex* v = mVertex.data();
    for (int k = 0; k < 4; ++k) {
        double st, sr;
        const double d2 = nearestOnSegment(t, rho, v[k].t, v[k].rho, v[k + 1].t, v[k + 1].rho, st, sr);
        if (d2 < best) {
            best = d2;
            qt = st;
            qr = sr;
            const double dt = v[k + 1].t - v[k].t, dr = v[k + 1].rho - v[k].rho, len = std::hypot(dt, dr);
            pieceNt = -dr / len;
            pieceNr = dt / len;
        }
    }
    const double dist = std::sqrt(best);
    if (dist > 1e-12 * (R + mVertex[3].t)) {
        const double s = inside ? -1.0 : 1.0;
        nt = s * (t - qt) / dist;
        nrho = s * (rho - qr) / dist;
    } else {
        nt = pieceNt;
        nrho = pieceNr;
    }
    return inside ? -dist : dist;
}

double PickGeometry::signedDistance(const Vec3& p, const Vec3& tip, Vec3& normal) const {
    const double R = mShape.noseRadius;
    const Vec3 rel = {p[0] - tip[0], p[1] - tip[1], p[2] - tip[2] - R};
    const double t = rel[0] * mAxis[0] + rel[1] * mAxis[1] + rel[2] * mAxis[2];
    Vec3 radial = {rel[0] - t * mAxis[0], rel[1] - t * mAxis[1], rel[2] - t * mAxis[2]};
    const double rho = std::sqrt(radial[0] * radial[0] + radial[1] * radial[1] + radial[2] * radial[2]);
    if (rho > 1e-15) {
        for (double& c : radial) c /= rho;
    } else {
        radial = {mAxis[2], 0.0, -mAxis[0]}; // on the axis: any direction across it
    }
    double nt, nr;
    const double d = profileDistance(t, rho, nt, nr);
    for (int i = 0; i < 3; ++i) normal[i] = nt * mAxis[i] + nr * radial[i];
    return d;
}

void PickGeometry::boxBelow(double zMax, double margin, Vec3& lo, Vec3& hi) const {
    const double R = mShape.noseRadius;
    const Vec3 centre = centreFromTip();
    // Perpendiculars to the axis.
    const Vec3 e1 = {mAxis[2], 0.0, -mAxis[0]}, e2 = {0.0, 1.0, 0.0};
    lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
    hi = {-lo[0], -lo[1], -lo[2]};
    // Sample the surface densely (the solid is convex: its clipped box is that of its clipped
    // surface, to the sampling step).
    const double step = std::max(0.25 * R, 1e-4);
    const int nAngles = 96;
    const double tEnd = mVertex[3].t;
    bool any = false;
    for (double t = -R; t <= tEnd + 0.5 * step; t += step) {
        const double tc = std::min(t, tEnd);
        double nt, nr, radius;
        // Profile radius at tc: walk out from the axis to the surface.
        {
            double lo2 = 0, hi2 = mVertex[2].rho + R;
            for (int it = 0; it < 60; ++it) {
                const double mid = 0.5 * (lo2 + hi2);
                (profileDistance(tc, mid, nt, nr) < 0 ? lo2 : hi2) = mid;
            }
            radius = lo2;
        }
        for (int k = 0; k < nAngles; ++k) {
            const double w = 2.0 * M_PI * k / nAngles, c = std::cos(w), s = std::sin(w);
            Vec3 q;
            for (int i = 0; i < 3; ++i) q[i] = centre[i] + tc * mAxis[i] + radius * (c * e1[i] + s * e2[i]);
            if (q[2] > zMax) continue;
            any = true;
            for (int i = 0; i < 3; ++i) {
                lo[i] = std::min(lo[i], q[i]);
                hi[i] = std::max(hi[i], q[i]);
            }
        }
    }
    if (!any) {
        lo = hi = {0.0, 0.0, 0.0};
    }
    // Sampling error: a chord between samples lies within step and radius * (1 - cos(pi / n)).
    const double slack = margin + step + (mVertex[2].rho + R) * (1.0 - std::cos(M_PI / nAngles));
    for (int i = 0; i < 3; ++i) {
        lo[i] -= slack;
        hi[i] += slack;
    }
    hi[2] = std::min(hi[2], zMax + margin);
}

bool PickGeometry::segmentMayReach(const Vec3& p, const Vec3& u, double sMax, double margin) const {
    // The bounding cone: the carbide cone's line rho = rho0 + (t - t0) tan(alpha) meets the axis at
    // t = -R / sin(alpha) from the nose centre; grown by `margin`, its apex moves back along the axis
    // by margin / sin(alpha) (its generators move out by margin).
    const double alpha = mShape.coneHalfAngle * kDeg, c2 = std::cos(alpha) * std::cos(alpha);
    const double back = (mShape.noseRadius + margin) / std::sin(alpha);
    const Vec3& a = mAxis;
    const Vec3 w = {p[0] + back * a[0], p[1] + back * a[1], p[2] - mShape.noseRadius + back * a[2]};
    auto dot = [](const Vec3& x, const Vec3& y) { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; };
    const double wa = dot(w, a), ua = dot(u, a), ww = dot(w, w), uu = dot(u, u), wu = dot(w, u);
    // Inside the cone's upper nappe at s: axial part >= 0 and axial^2 >= cos^2(alpha) |q|^2 (the
    // boundary points, where the two are equal, count as inside: a root may land either side).
    auto inside = [&](double s) {
        const double ax = wa + s * ua, q2 = ww + s * (2.0 * wu + s * uu);
        return ax >= -1e-12 * std::sqrt(q2) && ax * ax >= c2 * q2 * (1.0 - 1e-9);
    };
    // The line meets the convex nappe in one interval: it overlaps [0, sMax] if an end of the
    // segment is inside, or else both its ends are roots of f(s) = axial^2 - c2 |q|^2 in (0, sMax).
    if (inside(0.0) || inside(sMax)) return true;
    const double A = ua * ua - c2 * uu, B = 2.0 * (wa * ua - c2 * wu), C = wa * wa - c2 * ww;
    auto test = [&](double s) { return s > 0.0 && s < sMax && inside(s); };
    if (std::abs(A) <= 1e-12 * std::max(uu, 1e-300)) return B != 0.0 && test(-C / B);
    const double disc = B * B - 4.0 * A * C;
    if (disc < 0.0) return false;
    const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
    return (q != 0.0 && (test(q / A) || test(C / q))) || (q == 0.0 && test(0.0));
}

double PickGeometry::sweptRear(double zMax, double step, double tolerance) const {
    Vec3 lo, hi;
    boxBelow(zMax, 0.0, lo, hi);
    const Vec3 tip{0.0, 0.0, 0.0};
    const double reach = mVertex[2].rho + 2.0 * mShape.noseRadius; // wider than any section
    // Heights from the top down, so that the top (the surface) is one of them.
    const double top = std::max(hi[2], 0.0);
    const size_t nz = size_t(std::floor((top - lo[2]) / step)) + 1;
    // The half-width swept so far at each height: the sections are symmetric in y and convex, so
    // at one height the swept part is the interval of the widest section ahead.
    std::vector<double> swept(nz, -1.0);
    double rear = 0.0;
    for (double x = hi[0]; x >= lo[0]; x -= step)
        for (size_t k = 0; k < nz; ++k) {
            const double z = top - double(k) * step;
            if (!contains({x, 0.0, z}, tip)) continue;
            double in = 0.0, out = reach;
            for (int it = 0; it < 40; ++it) {
                const double mid = 0.5 * (in + out);
                (contains({x, mid, z}, tip) ? in : out) = mid;
            }
            if (in >= swept[k] - tolerance) rear = std::min(rear, x);
            swept[k] = std::max(swept[k], in);
        }
    return rear;
}

} // namespace jetpick
