#pragma once
// Lane vectors for the element loops, as GCC/Clang vector extensions: one machine register of
// doubles, eight lanes with AVX-512 and four without (AVX2).
//
// The kernels are templates over a "lane type": `double` (one cell or node) or `VecD` (kWidth
// consecutive ones). The same source then serves the vector body and a scalar path (the index
// table's loose nodes), the remainder of a loop runs as one masked group (storeFirst), and the
// vector code does not depend on the auto-vectoriser. Comparisons give masks (`Mask<T>`), selects
// are `mask ? a : b`, and `&` combines masks, for both lane types.
//
// Why the width follows the register: the cell kernel keeps some twenty lane values live (the
// velocity-gradient and hourglass sums, the stress, the strain increment). Eight doubles on AVX2
// are two registers each, and the kernel spilled most of them to the stack on every group; four
// lanes halve what is live (docs/decisions/column-order-lanes.md).

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>
#if defined(__AVX512F__) || defined(__AVX__)
#include <immintrin.h>
#endif

namespace jetpick::lanes {

#ifdef __AVX512F__
constexpr int kWidth = 8;
#else
constexpr int kWidth = 4;
#endif
typedef double VecD __attribute__((vector_size(kWidth * sizeof(double))));
typedef float VecF __attribute__((vector_size(kWidth * sizeof(float))));
typedef int64_t VecM __attribute__((vector_size(kWidth * sizeof(int64_t))));

/// The mask type of a lane type: what its comparisons give.
template <class T>
struct MaskOfT {
    using type = bool;
};
template <>
struct MaskOfT<VecD> {
    using type = VecM;
};
template <class T>
using MaskOf = typename MaskOfT<T>::type;

/// a and not b, lane-wise.
[[gnu::always_inline]] inline bool andNot(bool a, bool b) {
    return a && !b;
}
[[gnu::always_inline]] inline VecM andNot(VecM a, VecM b) {
    return a & ~b;
}

/// The element type of a lane type (double, float, or a vector of them).
template <class T>
struct ScalarOfT {
    using type = std::decay_t<decltype(std::declval<T>()[0])>;
};
template <>
struct ScalarOfT<double> {
    using type = double;
};
template <>
struct ScalarOfT<float> {
    using type = float;
};
template <class T>
using ScalarOf = typename ScalarOfT<T>::type;

/// The float type that goes with a lane type.
template <class T>
struct FloatOf {
    using type = float;
};
template <>
struct FloatOf<VecD> {
    using type = VecF;
};

#if defined(__AVX2__) && !defined(__AVX512F__)
/// Four 32-bit lanes, all bits set in the first `valid` of them and zero in the others.
[[gnu::always_inline]] inline __m128i firstMask32(int valid) {
    return _mm_cmpgt_epi32(_mm_set1_epi32(valid), _mm_setr_epi32(0, 1, 2, 3));
}
/// The four bytes at p as four 32-bit lanes, in one load (p + 3 must be readable: the lanes past
/// a run read inside the arrays' padding).
[[gnu::always_inline]] inline __m128i bytesAsInt32(const uint8_t* p) {
    int32_t packed;
    std::memcpy(&packed, p, sizeof packed);
    return _mm_cvtepu8_epi32(_mm_cvtsi32_si128(packed));
}
#endif

/// Loads and stores of one lane type at p (unaligned).
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
    if constexpr (sizeof(T) == sizeof(double)) {
        return *p;
    } else {
        T v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
}
template <class T>
[[gnu::always_inline]] inline typename FloatOf<T>::type loadFloat(const float* p) {
    if constexpr (sizeof(T) == sizeof(double)) {
        return *p;
    } else {
        VecF v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
}
[[gnu::always_inline]] inline void store(double* p, double v) {
    *p = v;
}
[[gnu::always_inline]] inline void store(double* p, VecD v) {
    std::memcpy(p, &v, sizeof v);
}
[[gnu::always_inline]] inline void store(float* p, float v) {
    *p = v;
}
[[gnu::always_inline]] inline void store(float* p, VecF v) {
    std::memcpy(p, &v, sizeof v);
}
/// Stores the first `valid` lanes of v (1..kWidth) and leaves the memory of the others alone,
/// which may belong to another thread: the masked remainder of a loop.
[[gnu::always_inline]] inline void storeFirst(double* p, double v, int) {
    *p = v;
}
[[gnu::always_inline]] inline void storeFirst(double* p, VecD v, int valid) {
    if (valid >= kWidth) return store(p, v);
#if defined(__AVX512F__)
    _mm512_mask_storeu_pd(p, __mmask8((1u << valid) - 1u), (__m512d)v);
#elif defined(__AVX2__)
    // AVX's masked store writes nothing in the masked lanes (and cannot fault there); a loop over
    // the lanes spilled the vector and copied it in some twenty instructions.
    static_assert(kWidth == 4, "four doubles in one AVX register");
    const __m256i lane = _mm256_setr_epi64x(0, 1, 2, 3);
    _mm256_maskstore_pd(p, _mm256_cmpgt_epi64(_mm256_set1_epi64x(valid), lane), (__m256d)v);
#else
    for (int l = 0; l < valid; ++l) p[l] = v[l];
#endif
}
[[gnu::always_inline]] inline void storeFirst(float* p, float v, int) {
    *p = v;
}
[[gnu::always_inline]] inline void storeFirst(float* p, VecF v, int valid) {
    if (valid >= kWidth) return store(p, v);
#if defined(__AVX512F__) && defined(__AVX512VL__)
    _mm256_mask_storeu_ps(p, __mmask8((1u << valid) - 1u), (__m256)v);
#elif defined(__AVX2__) && !defined(__AVX512F__)
    _mm_maskstore_ps(p, firstMask32(valid), (__m128)v);
#else
    for (int l = 0; l < valid; ++l) p[l] = v[l];
#endif
}
/// v in the first `valid` lanes, zero in the others.
[[gnu::always_inline]] inline double firstLanes(double v, int) {
    return v;
}
[[gnu::always_inline]] inline VecD firstLanes(VecD v, int valid) {
    if (valid >= kWidth) return v;
    VecD lane; // the lane numbers 0, 1, ..., kWidth - 1
    for (int l = 0; l < kWidth; ++l) lane[l] = l;
    return lane < double(valid) ? v : VecD{};
}

/// Conversions between the float and double lanes.
[[gnu::always_inline]] inline double toDouble(float v) {
    return double(v);
}
[[gnu::always_inline]] inline VecD toDouble(VecF v) {
    // GCC 12 splits __builtin_convertvector from four floats to four doubles into two halves
    // and a shuffle (five instructions, not one); the intrinsic is the one conversion.
#if defined(__AVX512F__)
    return (VecD)_mm512_cvtps_pd((__m256)v);
#elif defined(__AVX__)
    static_assert(kWidth == 4, "four floats to four doubles in one AVX register");
    return (VecD)_mm256_cvtps_pd((__m128)v);
#else
    return __builtin_convertvector(v, VecD);
#endif
}
[[gnu::always_inline]] inline float toFloat(double v) {
    return static_cast<float>(v);
}
[[gnu::always_inline]] inline VecF toFloat(VecD v) {
    return __builtin_convertvector(v, VecF);
}

/// Lane-wise minimum, maximum and square root.
template <class T>
[[gnu::always_inline]] inline T vmin(T a, T b) {
    return a < b ? a : b;
}
template <class T>
[[gnu::always_inline]] inline T vmax(T a, T b) {
    return a > b ? a : b;
}
[[gnu::always_inline]] inline double vsqrt(double x) {
    return std::sqrt(x);
}
[[gnu::always_inline]] inline VecD vsqrt(VecD x) {
    VecD r;
    for (int l = 0; l < kWidth; ++l) r[l] = std::sqrt(x[l]);
    return r;
}

/// 1/sqrt(x) for x > 0. With AVX-512 the hardware estimate (relative error 2^-14) and two Newton
/// steps, which leaves the last bit or two of a double and avoids the divide unit, which otherwise
/// bounds the particle loops. Otherwise a division by the square root: with AVX2 the
/// single-precision estimate and three Newton steps were slower (docs/decisions/column-order-lanes.md).
[[gnu::always_inline]] inline double rsqrt(double x) {
    return 1.0 / std::sqrt(x);
}
[[gnu::always_inline]] inline VecD rsqrt(VecD x) {
#ifdef __AVX512F__
    VecD r = (VecD)_mm512_rsqrt14_pd((__m512d)x);
    r = r * (1.5 - 0.5 * x * r * r);
    return r * (1.5 - 0.5 * x * r * r);
#else
    return 1.0 / vsqrt(x);
#endif
}

/// sqrt(x) for x >= 0, the distance from its square in the particle loops. With AVX-512 x times
/// the reciprocal square root of x + tiny (tiny > 0 keeps x = 0 finite: the result is 0), off the
/// divide unit; otherwise the square root instruction alone, which costs less than the division
/// and the root that rsqrt() takes there.
[[gnu::always_inline]] inline double sqrtOf(double x, double) {
    return std::sqrt(x);
}
[[gnu::always_inline]] inline VecD sqrtOf(VecD x, double tiny) {
#ifdef __AVX512F__
    return x * rsqrt(VecD(x + tiny));
#else
    (void)tiny;
    return vsqrt(x);
#endif
}

/// 1/x for x > 0: with AVX-512 the square of rsqrt(x), otherwise one division.
[[gnu::always_inline]] inline double recip(double x) {
    return 1.0 / x;
}
[[gnu::always_inline]] inline VecD recip(VecD x) {
#ifdef __AVX512F__
    const VecD r = rsqrt(x);
    return r * r;
#else
    return 1.0 / x;
#endif
}

/// Whether any lane of a is below b.
[[gnu::always_inline]] inline bool anyLess(double a, double b) {
    return a < b;
}
[[gnu::always_inline]] inline bool anyLess(VecD a, double b) {
#if defined(__AVX512F__)
    return _mm512_cmp_pd_mask((__m512d)a, _mm512_set1_pd(b), _CMP_LT_OQ) != 0;
#elif defined(__AVX__)
    static_assert(kWidth == 4, "four lanes of doubles in one AVX register");
    return _mm256_movemask_pd(_mm256_cmp_pd((__m256d)a, _mm256_set1_pd(b), _CMP_LT_OQ)) != 0;
#else
    bool any = false;
    for (int l = 0; l < kWidth; ++l) any = any || a[l] < b;
    return any;
#endif
}

/// The lanes of a mask as bits, lane l at bit l.
[[gnu::always_inline]] inline unsigned laneBits(bool m) {
    return m ? 1u : 0u;
}
[[gnu::always_inline]] inline unsigned laneBits(VecM m) {
#if defined(__AVX512F__)
    return _mm512_test_epi64_mask((__m512i)m, (__m512i)m);
#elif defined(__AVX__)
    return unsigned(_mm256_movemask_pd((__m256d)m));
#else
    unsigned bits = 0;
    for (int l = 0; l < kWidth; ++l) bits |= m[l] ? 1u << l : 0u;
    return bits;
#endif
}

/// Sum of the lanes, in lane order.
[[gnu::always_inline]] inline double sum(double v) {
    return v;
}
[[gnu::always_inline]] inline double sum(VecD v) {
    double s = 0;
    for (int l = 0; l < kWidth; ++l) s += v[l];
    return s;
}

} // namespace jetpick::lanes
