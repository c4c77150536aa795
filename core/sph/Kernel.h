#pragma once
// SPH smoothing kernels in three dimensions, support radius 2h.
//
// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 for its use in SPH): W(q) = a (1 - q/2)^4 (2q + 1),
// a = 21 / (16 pi h^3), q = r / h < 2. Cubic spline (Monaghan & Lattanzio 1985): W = s (1 - 3/2 q^2
// + 3/4 q^3) for q < 1, s/4 (2 - q)^3 for 1 <= q < 2, s = 1 / (pi h^3).
//
// The gradient is written as grad_i W_ij = (x_i - x_j) F(r) with F = W'(r) / r, which stays finite
// at r = 0 for both kernels and needs no division by r. F is negative inside the support and zero
// outside. Both functions take the squared distance and work on one pair (`double`) or a group
// (`lanes::VecD`) without branches, so the particle loops can use them in lanes.
//
// Units: h and r in m; W in 1/m^3; F in 1/m^5.

#include "base/Lanes.h"

#include <string>

namespace jetpick::sph {

enum class KernelKind { WendlandC2, CubicSpline };

/// "wendland" or "cubic"; throws std::invalid_argument on anything else.
KernelKind kernelKindFromName(const std::string& name);

struct Kernel {
    KernelKind kind = KernelKind::WendlandC2;
    double h = 0;         ///< smoothing length, m
    double norm = 0;      ///< a (Wendland) or s (cubic), 1/m^3
    double invH2 = 0;     ///< 1/h^2, 1/m^2
    double support2 = 0;  ///< (2h)^2, m^2
    double gradScale = 0; ///< norm / h^2 times -5 (Wendland) or 1 (cubic): F's factor, 1/m^5

    Kernel() = default;
    Kernel(KernelKind k, double smoothingLength);

    double support() const { return 2.0 * h; }

    /// W(r) from r^2.
    template <class T>
    [[gnu::always_inline]] T value(T r2) const {
        return valueAt(T(lanes::vsqrt(r2 * invH2)));
    }

    /// F(r) = W'(r) / r from r^2.
    template <class T>
    [[gnu::always_inline]] T gradientFactor(T r2) const {
        return gradientFactorAt(T(lanes::vsqrt(r2 * invH2)));
    }

    /// W from q = r / h.
    template <class T>
    [[gnu::always_inline]] T valueAt(T q) const {
        return kind == KernelKind::WendlandC2 ? valueAt<KernelKind::WendlandC2>(q)
                                              : valueAt<KernelKind::CubicSpline>(q);
    }
    /// F from q = r / h.
    template <class T>
    [[gnu::always_inline]] T gradientFactorAt(T q) const {
        return kind == KernelKind::WendlandC2 ? gradientFactorAt<KernelKind::WendlandC2>(q)
                                              : gradientFactorAt<KernelKind::CubicSpline>(q);
    }

    /// The same for a kernel kind known at compile time: the shapes below times their scales.
    template <KernelKind K, class T>
    [[gnu::always_inline]] T valueAt(T q) const {
        return norm * valueShapeAt<K>(q);
    }
    template <KernelKind K, class T>
    [[gnu::always_inline]] T gradientFactorAt(T q) const {
        return gradScale * gradientShapeAt<K>(q);
    }
    /// W / norm from q, in the element type of T (float lanes too).
    template <KernelKind K, class T>
    [[gnu::always_inline]] T valueShapeAt(T q) const {
        using S = lanes::ScalarOf<T>;
        if constexpr (K == KernelKind::WendlandC2) {
            const T t = lanes::vmax(T(S(1) - S(0.5) * q), T{});
            const T t2 = t * t;
            return t2 * t2 * (S(2) * q + S(1));
        } else {
            const T inner = T{} + S(1) - S(1.5) * q * q + S(0.75) * q * q * q;
            const T t = lanes::vmax(T(S(2) - q), T{});
            const T outer = S(0.25) * t * t * t;
            return q < S(1) ? inner : outer;
        }
    }
    /// F / gradScale from q, in the element type of T (float lanes too): the shape of the
    /// gradient factor without its scale, which can be outside a float's range for small h.
    template <KernelKind K, class T>
    [[gnu::always_inline]] T gradientShapeAt(T q) const {
        using S = lanes::ScalarOf<T>;
        if constexpr (K == KernelKind::WendlandC2) {
            const T t = lanes::vmax(T(S(1) - S(0.5) * q), T{});
            return t * t * t;
        } else {
            // W'(q)/(h^2 q): inner s(-3 + 9/4 q), outer -3/4 s (2 - q)^2 / q (q >= 1: no division by 0).
            const T t = lanes::vmax(T(S(2) - q), T{});
            const T inner = S(2.25) * q - S(3);
            const T outer = S(-0.75) * t * t / lanes::vmax(q, T(T{} + S(1)));
            return q < S(1) ? inner : outer;
        }
    }
};

} // namespace jetpick::sph
