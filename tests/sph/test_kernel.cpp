// The SPH kernels: normalisation, support, the gradient of their value, lattice sums.
#include "sph/CellList.h"
#include "sph/Eos.h"
#include "sph/Fluid.h"
#include "sph/Kernel.h"
#include "sph/Nozzle.h"
#include "support/WaterSupport.h"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <omp.h>
#include <random>
#include <set>
#include <vector>

using namespace jetpick;
using namespace jetpick::sph;
using namespace jetpick::sph::oracle;

TEST_CASE("kernels integrate to one, have compact support and the gradient of their value", "[sph][kernel]") {
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        const double h = 0.12e-3;
        const Kernel w(kind, h);
        // Radial integral 4 pi int W r^2 dr by Simpson's rule over [0, 2h] in 2000 intervals; the
        // cubic spline's kink at q = 1 falls on a node.
        const int m = 2000;
        double integral = 0;
        for (int s = 0; s <= m; ++s) {
            const double r = 2.0 * h * s / m, weight = (s == 0 || s == m) ? 1.0 : (s % 2 ? 4.0 : 2.0);
            integral += weight * w.value(r * r) * r * r;
        }
        integral *= 4.0 * M_PI * (2.0 * h / m) / 3.0;
        CHECK(integral == Approx(1.0).epsilon(1e-9));
        // Compact support and sign.
        CHECK(w.value(4.0 * h * h) == Approx(0.0).margin(1e-12 * w.value(0.0)));
        CHECK(w.value(4.5 * h * h) == 0.0);
        CHECK(w.gradientFactor(4.5 * h * h) == 0.0);
        CHECK(w.value(3.9 * h * h) > 0.0);
        CHECK(w.gradientFactor(3.9 * h * h) < 0.0);
        // F r = dW/dr, by central differences at points on both sides of the cubic's kink.
        for (double q : {0.1, 0.5, 0.9, 1.1, 1.5, 1.9}) {
            const double r = q * h, e = 1e-6 * h;
            const double dwdr = (w.value((r + e) * (r + e)) - w.value((r - e) * (r - e))) / (2.0 * e);
            CHECK(w.gradientFactor(r * r) * r == Approx(dwdr).epsilon(1e-6));
        }
        // The lanes give the scalar values, at points from 0 to past the support (2.1 h).
        lanes::VecD r2;
        for (int l = 0; l < lanes::kWidth; ++l) {
            const double r = 2.1 * h * l / (lanes::kWidth - 1);
            r2[l] = r * r;
        }
        const lanes::VecD wv = w.value(r2), fv = w.gradientFactor(r2);
        for (int l = 0; l < lanes::kWidth; ++l) {
            CHECK(wv[l] == w.value(r2[l]));
            CHECK(fv[l] == w.gradientFactor(r2[l]));
        }
    }
}

TEST_CASE("kernel sums on a lattice: the value sums to one and the gradient to zero", "[sph][kernel]") {
    const double dx = 0.1e-3;
    for (KernelKind kind : {KernelKind::WendlandC2, KernelKind::CubicSpline}) {
        const Kernel w(kind, 1.2 * dx);
        double sum = 0, gx = 0, gy = 0, gz = 0, scale = 0;
        const double c[3] = {0.3 * dx, -0.2 * dx, 0.1 * dx}; // an off-lattice point
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j)
                for (int k = -4; k <= 4; ++k) {
                    const double x = i * dx - c[0], y = j * dx - c[1], z = k * dx - c[2],
                                 r2 = x * x + y * y + z * z;
                    sum += w.value(r2) * dx * dx * dx;
                    const double f = w.gradientFactor(r2);
                    gx += x * f;
                    gy += y * f;
                    gz += z * f;
                    scale += std::abs(x * f);
                }
        CHECK(sum == Approx(1.0).epsilon(1e-2));
        // At a lattice site the gradient sums cancel pairwise; off the lattice they are small.
        double sx = 0, sAbs = 0;
        for (int i = -4; i <= 4; ++i)
            for (int j = -4; j <= 4; ++j)
                for (int k = -4; k <= 4; ++k) {
                    const double x = i * dx, y = j * dx, z = k * dx,
                                 f = w.gradientFactor(x * x + y * y + z * z);
                    sx += x * f;
                    sAbs += std::abs(x * f);
                }
        CHECK(std::abs(sx) < 1e-14 * sAbs);
        CHECK(std::abs(gx) < 0.05 * scale);
        CHECK(std::abs(gy) < 0.05 * scale);
        CHECK(std::abs(gz) < 0.05 * scale);
    }
}
