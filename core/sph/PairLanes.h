#pragma once
// Single-precision lanes for the water's pair loops (Fluid.cpp): twice as many lanes as the
// double lanes of lanes::VecD in one register, eight with AVX2 and sixteen with AVX-512.
//
// Why single precision there: with AVX2 a register holds four doubles, and the pair loop's square
// root and division took the divide unit for most of a group's time
// (docs/decisions/water-single-precision.md). The water's pair terms carry the relative error of a float
// (6e-8), far below the method's own; what must stay exact is the momentum: a pair's force term is computed
// from the same float inputs by the same operations on both sides, so it is exactly antisymmetric, and the
// terms are summed in double (addWidened), so the water's momentum changes by round-off of double sums only,
// as before.
//
// The kernels write their constants in the lane type's element type (lanes::ScalarOf), so the same
// source serves double, VecD and VecP.

#include "base/Lanes.h"

#include <cstring>

namespace jetpick::sph::pairlanes {

constexpr int kWidth = 2 * lanes::kWidth;
typedef float VecP __attribute__((vector_size(kWidth * sizeof(float))));
typedef int32_t VecPM __attribute__((vector_size(kWidth * sizeof(int32_t))));

[[gnu::always_inline]] inline VecP load(const float* p) {
    VecP v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

/// Whether any lane of a is below b.
[[gnu::always_inline]] inline bool anyLess(VecP a, float b) {
#if defined(__AVX512F__)
    return _mm512_cmp_ps_mask((__m512)a, _mm512_set1_ps(b), _CMP_LT_OQ) != 0;
#elif defined(__AVX__)
    static_assert(kWidth == 8, "eight lanes of floats in one AVX register");
    return _mm256_movemask_ps(_mm256_cmp_ps((__m256)a, _mm256_set1_ps(b), _CMP_LT_OQ)) != 0;
#else
    bool any = false;
    for (int l = 0; l < kWidth; ++l) any = any || a[l] < b;
    return any;
#endif
}

/// v in its first `valid` lanes (1..kWidth), zero in the others.
[[gnu::always_inline]] inline VecP firstLanes(VecP v, int valid) {
    if (valid >= kWidth) return v;
    VecPM lane; // the lane numbers 0, 1, ..., kWidth - 1
    for (int l = 0; l < kWidth; ++l) lane[l] = l;
    return lane < valid ? v : VecP{};
}

[[gnu::always_inline]] inline VecP vsqrt(VecP x) {
#if defined(__AVX512F__)
    return (VecP)_mm512_sqrt_ps((__m512)x);
#elif defined(__AVX__)
    return (VecP)_mm256_sqrt_ps((__m256)x);
#else
    VecP r;
    for (int l = 0; l < kWidth; ++l) r[l] = std::sqrt(x[l]);
    return r;
#endif
}

/// The first and the second half of v's lanes as doubles, exactly.
[[gnu::always_inline]] inline lanes::VecD lowHalf(VecP v) {
#if defined(__AVX512F__)
    return (lanes::VecD)_mm512_cvtps_pd(_mm512_castps512_ps256((__m512)v));
#elif defined(__AVX__)
    return (lanes::VecD)_mm256_cvtps_pd(_mm256_castps256_ps128((__m256)v));
#else
    lanes::VecD r;
    for (int l = 0; l < lanes::kWidth; ++l) r[l] = double(v[l]);
    return r;
#endif
}
[[gnu::always_inline]] inline lanes::VecD highHalf(VecP v) {
#if defined(__AVX512F__)
    return (lanes::VecD)_mm512_cvtps_pd(
        _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd((__m512)v), 1)));
#elif defined(__AVX__)
    return (lanes::VecD)_mm256_cvtps_pd(_mm256_extractf128_ps((__m256)v, 1));
#else
    lanes::VecD r;
    for (int l = 0; l < lanes::kWidth; ++l) r[l] = double(v[l + lanes::kWidth]);
    return r;
#endif
}

/// sum += the lanes of v, in double: the float terms enter exactly, and the sum rounds as a double
/// sum does.
[[gnu::always_inline]] inline void addWidened(lanes::VecD& sum, VecP v) {
    sum += lowHalf(v);
    sum += highHalf(v);
}

/// Sum of the lanes in double, in lane order.
[[gnu::always_inline]] inline double sum(VecP v) {
    double s = 0;
    for (int l = 0; l < kWidth; ++l) s += double(v[l]);
    return s;
}

} // namespace jetpick::sph::pairlanes
