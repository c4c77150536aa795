#pragma once
// The 8-node hexahedral cell on a uniform cubic grid, one-point integration with
// Flanagan-Belytschko hourglass control (Flanagan & Belytschko 1981, IJNME 17).
//
// Local node a = ix + 2 iy + 4 iz (ix, iy, iz in {0, 1}) sits at the cell corner
// (i + ix, j + iy, k + iz). Its natural coordinates are xi_a = 2 ix - 1, eta_a = 2 iy - 1,
// zeta_a = 2 iz - 1. For a cube of edge h the shape-function gradient at the centre is
//   dN_a/dx = xi_a / (4 h),  dN_a/dy = eta_a / (4 h),  dN_a/dz = zeta_a / (4 h),
// the same for every cell. The hourglass base vectors are
//   Gamma_1 = eta zeta, Gamma_2 = xi zeta, Gamma_3 = xi eta, Gamma_4 = xi eta zeta,
// which for a cube are orthogonal to every linear field, so a uniform strain field produces no
// hourglass force (the patch test). Hourglass forces
//   f_ia = -k sum_k Gamma_k(a) q_ik,  k = c_hg (lambda + 2 mu) h / 8,
// with q_ik = sum_b Gamma_k(b) u_ib for a cell live since u = 0, kept in rate form
// (q += dt sum_b Gamma_k(b) v_ib), so that a cell the moving window adds starts at q = 0 whatever
// displacements its nodes inherit; for c_hg ~ 0.1 the stiffness is near the fully integrated
// cube's in the shear hourglass modes.

namespace jetpick::hex {

constexpr int kNodes = 8;
constexpr int kModes = 4;

constexpr double xi(int a) {
    return (a & 1) ? 1.0 : -1.0;
}
constexpr double eta(int a) {
    return (a & 2) ? 1.0 : -1.0;
}
constexpr double zeta(int a) {
    return (a & 4) ? 1.0 : -1.0;
}

/// Hourglass base vector k (0..3) at local node a.
constexpr double gamma(int k, int a) {
    return k == 0   ? eta(a) * zeta(a)
           : k == 1 ? xi(a) * zeta(a)
           : k == 2 ? xi(a) * eta(a)
                    : xi(a) * eta(a) * zeta(a);
}

/// Offset of local node a from the cell's lowest corner.
constexpr int offX(int a) {
    return a & 1;
}
constexpr int offY(int a) {
    return (a >> 1) & 1;
}
constexpr int offZ(int a) {
    return (a >> 2) & 1;
}

} // namespace jetpick::hex
