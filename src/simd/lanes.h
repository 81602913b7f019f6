// Lane types: N floats, N 32-bit ints and N-lane masks (N = 1, 4, 8, 16), the one vocabulary
// every kernel with SIMD paths is written in. A kernel is a template over the lane count, in a
// header; each path's translation unit (compiled with its own -m flags, see CMakeLists.txt)
// includes it and instantiates it. The lane types live in an inline namespace named after the
// instruction set the unit is compiled for (scalar, avx2, avx512), so the same template compiled
// three ways gives three sets of symbols and never one definition for another (ODR).
//
//   scalar  every width an array of N values, operated on one lane at a time (no intrinsics
//           header: this is what a PRISM_SIMD=OFF build, or any non-x86 target, compiles;
//           PRISM_LANES_FORCE_SCALAR picks it whatever the unit's flags).
//   avx2    widths 4 and 8 as GCC/Clang vector types (SSE/AVX registers), broadcast, min/max,
//           movemask, sqrt, gather and fused multiply-add from <immintrin.h>; 16 lanes as an
//           array, as on the scalar path (a 64-byte vector type needs AVX-512's ABI).
//   avx512  the same with AVX-512 F/BW/DQ/VL, and 16 lanes in one ZMM register.
//
// Byte identity across paths: every operation is the same IEEE single-precision operation on
// each lane on every path. Multiply-add is never contracted (the path units are compiled with
// -ffp-contract=off); a fused one is asked for by name (fma), and it is fused on every path
// (fmaf in the scalar one). min/max are x86's: min(a, b) = a < b ? a : b, so a NaN in a gives
// b on every path. Division and sqrt are IEEE's (correctly rounded): no reciprocal estimates.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#if !defined(PRISM_NO_SIMD) && !defined(PRISM_LANES_FORCE_SCALAR) && defined(__AVX512F__) && defined(__AVX512BW__) && defined(__AVX512DQ__) && \
    defined(__AVX512VL__) && defined(__FMA__)
#define PRISM_LANES_AVX512 1
#define PRISM_LANES_NS avx512
#elif !defined(PRISM_NO_SIMD) && !defined(PRISM_LANES_FORCE_SCALAR) && defined(__AVX2__) && defined(__FMA__)
#define PRISM_LANES_AVX2 1
#define PRISM_LANES_NS avx2
#else
#define PRISM_LANES_SCALAR 1
#define PRISM_LANES_NS scalar
#endif

#if !defined(PRISM_LANES_SCALAR)
#include <immintrin.h>
#endif

namespace prism::simd {
inline namespace PRISM_LANES_NS {

/// The name of the path this unit is compiled for.
constexpr const char* kPathName =
#if defined(PRISM_LANES_AVX512)
    "avx512";
#elif defined(PRISM_LANES_AVX2)
    "avx2";
#else
    "scalar";
#endif

/// N values operated on lane by lane: the scalar path's storage (and width 1 everywhere).
template <typename T, int N> struct Array {
    T v[N];
    T& operator[](int i) { return v[i]; }
    const T& operator[](int i) const { return v[i]; }
};

#define PRISM_ARRAY_BINARY(op)                                                         \
    template <typename T, int N> inline Array<T, N> operator op(Array<T, N> a, Array<T, N> b) { \
        for (int i = 0; i < N; ++i) a.v[i] = a.v[i] op b.v[i];                        \
        return a;                                                                      \
    }
PRISM_ARRAY_BINARY(+)
PRISM_ARRAY_BINARY(-)
PRISM_ARRAY_BINARY(*)
PRISM_ARRAY_BINARY(/)
PRISM_ARRAY_BINARY(&)
PRISM_ARRAY_BINARY(|)
PRISM_ARRAY_BINARY(^)
#undef PRISM_ARRAY_BINARY
#define PRISM_ARRAY_COMPARE(op)                                                                 \
    template <typename T, int N> inline Array<std::int32_t, N> operator op(Array<T, N> a, Array<T, N> b) { \
        Array<std::int32_t, N> m;                                                               \
        for (int i = 0; i < N; ++i) m.v[i] = a.v[i] op b.v[i] ? -1 : 0;                        \
        return m;                                                                               \
    }
PRISM_ARRAY_COMPARE(<)
PRISM_ARRAY_COMPARE(<=)
PRISM_ARRAY_COMPARE(>)
PRISM_ARRAY_COMPARE(>=)
PRISM_ARRAY_COMPARE(==)
PRISM_ARRAY_COMPARE(!=)
#undef PRISM_ARRAY_COMPARE
template <int N> inline Array<std::int32_t, N> operator~(Array<std::int32_t, N> a) {
    for (int i = 0; i < N; ++i) a.v[i] = ~a.v[i];
    return a;
}

/// The storage of N lanes of T on this path.
template <typename T, int N> struct Storage {
    using type = Array<T, N>;
};
#if defined(PRISM_LANES_AVX512)
typedef float VF16 __attribute__((vector_size(64)));
typedef std::int32_t VI16 __attribute__((vector_size(64)));
#endif
#if !defined(PRISM_LANES_SCALAR)
typedef float VF4 __attribute__((vector_size(16)));
typedef float VF8 __attribute__((vector_size(32)));
typedef std::int32_t VI4 __attribute__((vector_size(16)));
typedef std::int32_t VI8 __attribute__((vector_size(32)));
template <> struct Storage<float, 4> { using type = VF4; };
template <> struct Storage<float, 8> { using type = VF8; };
#if defined(PRISM_LANES_AVX512)
template <> struct Storage<float, 16> { using type = VF16; };
#endif
template <> struct Storage<std::int32_t, 4> { using type = VI4; };
template <> struct Storage<std::int32_t, 8> { using type = VI8; };
#if defined(PRISM_LANES_AVX512)
template <> struct Storage<std::int32_t, 16> { using type = VI16; };
#endif
#endif
template <typename T, int N> using Raw = typename Storage<T, N>::type;

/// Lane i of m ? a : b (m's lanes all ones or all zeros).
template <typename T, int N> inline Raw<T, N> blend(Raw<std::int32_t, N> m, Raw<T, N> a, Raw<T, N> b) {
    if constexpr (std::is_same_v<Raw<T, N>, Array<T, N>>) {
        for (int i = 0; i < N; ++i) a.v[i] = m.v[i] ? a.v[i] : b.v[i];
        return a;
    } else {
        return m ? a : b;
    }
}
template <typename T, int N> inline Raw<T, N> splat(T x) {
#if !defined(PRISM_LANES_SCALAR)
    // One broadcast instruction (a loop of lane stores becomes a chain of inserts).
    if constexpr (std::is_same_v<T, float> && N == 4) return reinterpret_cast<VF4>(_mm_set1_ps(x));
    if constexpr (std::is_same_v<T, float> && N == 8) return reinterpret_cast<VF8>(_mm256_set1_ps(x));
    if constexpr (std::is_same_v<T, std::int32_t> && N == 4) return reinterpret_cast<VI4>(_mm_set1_epi32(x));
    if constexpr (std::is_same_v<T, std::int32_t> && N == 8) return reinterpret_cast<VI8>(_mm256_set1_epi32(x));
#if defined(PRISM_LANES_AVX512)
    if constexpr (std::is_same_v<T, float> && N == 16) return reinterpret_cast<VF16>(_mm512_set1_ps(x));
    if constexpr (std::is_same_v<T, std::int32_t> && N == 16) return reinterpret_cast<VI16>(_mm512_set1_epi32(x));
#endif
#endif
    Raw<T, N> r;
    for (int i = 0; i < N; ++i) r[i] = x;
    return r;
}

template <int N> struct Mask;
template <int N> struct Int;

/// N floats.
template <int N> struct Float {
    static constexpr int kLanes = N;
    Raw<float, N> r;
    Float() = default;  // uninitialised, as a float (a traversal stack of them is not zeroed)
    Float(float x) : r(splat<float, N>(x)) {}  // NOLINT: a broadcast, as in scalar code
    explicit Float(Raw<float, N> raw) : r(raw) {}
    static Float load(const float* p) {
        Float f;
        std::memcpy(&f.r, p, sizeof f.r);
        return f;
    }
    void store(float* p) const { std::memcpy(p, &r, sizeof r); }
    float operator[](int i) const { return r[i]; }
    void set(int i, float x) { r[i] = x; }
    friend Float operator+(Float a, Float b) { return Float(a.r + b.r); }
    friend Float operator-(Float a, Float b) { return Float(a.r - b.r); }
    friend Float operator*(Float a, Float b) { return Float(a.r * b.r); }
    friend Float operator/(Float a, Float b) { return Float(a.r / b.r); }
    friend Mask<N> operator<(Float a, Float b) { return Mask<N>(a.r < b.r); }
    friend Mask<N> operator<=(Float a, Float b) { return Mask<N>(a.r <= b.r); }
    friend Mask<N> operator>(Float a, Float b) { return Mask<N>(a.r > b.r); }
    friend Mask<N> operator>=(Float a, Float b) { return Mask<N>(a.r >= b.r); }
    friend Mask<N> operator==(Float a, Float b) { return Mask<N>(a.r == b.r); }
    friend Mask<N> operator!=(Float a, Float b) { return Mask<N>(a.r != b.r); }
};

/// N 32-bit ints.
template <int N> struct Int {
    static constexpr int kLanes = N;
    Raw<std::int32_t, N> r;
    Int() = default;
    Int(std::int32_t x) : r(splat<std::int32_t, N>(x)) {}  // NOLINT: a broadcast
    explicit Int(Raw<std::int32_t, N> raw) : r(raw) {}
    static Int load(const std::int32_t* p) {
        Int v;
        std::memcpy(&v.r, p, sizeof v.r);
        return v;
    }
    void store(std::int32_t* p) const { std::memcpy(p, &r, sizeof r); }
    std::int32_t operator[](int i) const { return r[i]; }
    void set(int i, std::int32_t x) { r[i] = x; }
    friend Int operator+(Int a, Int b) { return Int(a.r + b.r); }
    friend Int operator-(Int a, Int b) { return Int(a.r - b.r); }
    friend Int operator&(Int a, Int b) { return Int(a.r & b.r); }
    friend Int operator|(Int a, Int b) { return Int(a.r | b.r); }
    friend Int operator^(Int a, Int b) { return Int(a.r ^ b.r); }
    friend Mask<N> operator<(Int a, Int b) { return Mask<N>(a.r < b.r); }
    friend Mask<N> operator>(Int a, Int b) { return Mask<N>(a.r > b.r); }
    friend Mask<N> operator==(Int a, Int b) { return Mask<N>(a.r == b.r); }
};

/// N lanes of true or false (all bits of a 32-bit lane set, or none).
template <int N> struct Mask {
    static constexpr int kLanes = N;
    Raw<std::int32_t, N> r;
    Mask() = default;
    explicit Mask(Raw<std::int32_t, N> raw) : r(raw) {}
    friend Mask operator&(Mask a, Mask b) { return Mask(a.r & b.r); }
    friend Mask operator|(Mask a, Mask b) { return Mask(a.r | b.r); }
    friend Mask operator~(Mask a) { return Mask(~a.r); }
    bool operator[](int i) const { return r[i] != 0; }
};

// ---- operations ------------------------------------------------------------------------------

template <int N> inline Float<N> select(Mask<N> m, Float<N> a, Float<N> b) { return Float<N>(blend<float, N>(m.r, a.r, b.r)); }
template <int N> inline Int<N> select(Mask<N> m, Int<N> a, Int<N> b) { return Int<N>(blend<std::int32_t, N>(m.r, a.r, b.r)); }
/// x86's minps/maxps: a < b ? a : b (b when either is NaN), the same on every path.
template <int N> inline Float<N> min(Float<N> a, Float<N> b) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4) return Float<N>(reinterpret_cast<VF4>(_mm_min_ps(reinterpret_cast<__m128>(a.r), reinterpret_cast<__m128>(b.r))));
    if constexpr (N == 8) return Float<N>(reinterpret_cast<VF8>(_mm256_min_ps(reinterpret_cast<__m256>(a.r), reinterpret_cast<__m256>(b.r))));
#endif
    return select(a < b, a, b);
}
template <int N> inline Float<N> max(Float<N> a, Float<N> b) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4) return Float<N>(reinterpret_cast<VF4>(_mm_max_ps(reinterpret_cast<__m128>(a.r), reinterpret_cast<__m128>(b.r))));
    if constexpr (N == 8) return Float<N>(reinterpret_cast<VF8>(_mm256_max_ps(reinterpret_cast<__m256>(a.r), reinterpret_cast<__m256>(b.r))));
#endif
    return select(a > b, a, b);
}

template <int N> inline Int<N> asInt(Float<N> f) {
    Int<N> i;
    std::memcpy(&i.r, &f.r, sizeof f.r);
    return i;
}
template <int N> inline Float<N> asFloat(Int<N> i) {
    Float<N> f;
    std::memcpy(&f.r, &i.r, sizeof i.r);
    return f;
}
template <int N> inline Float<N> abs(Float<N> a) { return asFloat(asInt(a) & Int<N>(0x7fffffff)); }
/// The sign of s on the magnitude of m.
template <int N> inline Float<N> copysign(Float<N> m, Float<N> s) {
    return asFloat((asInt(m) & Int<N>(0x7fffffff)) | (asInt(s) & Int<N>(std::int32_t(0x80000000u))));
}

/// Bit i set for each true lane i.
template <int N> inline unsigned bits(Mask<N> m) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4) return unsigned(_mm_movemask_ps(reinterpret_cast<__m128>(m.r)));
    if constexpr (N == 8) return unsigned(_mm256_movemask_ps(reinterpret_cast<__m256>(m.r)));
#if defined(PRISM_LANES_AVX512)
    if constexpr (N == 16) return unsigned(_mm512_movepi32_mask(reinterpret_cast<__m512i>(m.r)));
#endif
#endif
    unsigned b = 0;
    for (int i = 0; i < N; ++i) b |= unsigned(m.r[i] != 0) << i;
    return b;
}
template <int N> inline bool any(Mask<N> m) { return bits(m) != 0; }

/// Correctly rounded square root per lane.
template <int N> inline Float<N> sqrt(Float<N> a) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4) return Float<N>(reinterpret_cast<VF4>(_mm_sqrt_ps(reinterpret_cast<__m128>(a.r))));
    if constexpr (N == 8) return Float<N>(reinterpret_cast<VF8>(_mm256_sqrt_ps(reinterpret_cast<__m256>(a.r))));
#if defined(PRISM_LANES_AVX512)
    // (The masked forms with every lane on: GCC 12 takes the unmasked ones' undefined
    // pass-through for an uninitialised read.)
    if constexpr (N == 16) {
        const __m512 v = reinterpret_cast<__m512>(a.r);
        return Float<N>(reinterpret_cast<VF16>(_mm512_mask_sqrt_ps(v, __mmask16(0xffff), v)));
    }
#endif
#endif
    for (int i = 0; i < N; ++i) a.r[i] = __builtin_sqrtf(a.r[i]);
    return a;
}

/// a * b + c rounded once (fused), on every path. Kernels that must match plain a * b + c use
/// the two operations instead; nothing is contracted behind their back.
template <int N> inline Float<N> fma(Float<N> a, Float<N> b, Float<N> c) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4)
        return Float<N>(reinterpret_cast<VF4>(_mm_fmadd_ps(reinterpret_cast<__m128>(a.r), reinterpret_cast<__m128>(b.r),
                                                           reinterpret_cast<__m128>(c.r))));
    if constexpr (N == 8)
        return Float<N>(reinterpret_cast<VF8>(_mm256_fmadd_ps(reinterpret_cast<__m256>(a.r), reinterpret_cast<__m256>(b.r),
                                                              reinterpret_cast<__m256>(c.r))));
#if defined(PRISM_LANES_AVX512)
    if constexpr (N == 16)
        return Float<N>(reinterpret_cast<VF16>(_mm512_fmadd_ps(reinterpret_cast<__m512>(a.r), reinterpret_cast<__m512>(b.r),
                                                               reinterpret_cast<__m512>(c.r))));
#endif
#endif
    for (int i = 0; i < N; ++i) a.r[i] = __builtin_fmaf(a.r[i], b.r[i], c.r[i]);
    return a;
}

/// base[index[i]] per lane.
template <int N> inline Float<N> gather(const float* base, Int<N> index) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4)
        return Float<N>(reinterpret_cast<VF4>(_mm_i32gather_ps(base, reinterpret_cast<__m128i>(index.r), 4)));
    if constexpr (N == 8)
        return Float<N>(reinterpret_cast<VF8>(_mm256_i32gather_ps(base, reinterpret_cast<__m256i>(index.r), 4)));
#if defined(PRISM_LANES_AVX512)
    if constexpr (N == 16)
        return Float<N>(reinterpret_cast<VF16>(
            _mm512_mask_i32gather_ps(_mm512_setzero_ps(), __mmask16(0xffff), reinterpret_cast<__m512i>(index.r), base, 4)));
#endif
#endif
    Float<N> f;
    for (int i = 0; i < N; ++i) f.r[i] = base[index.r[i]];
    return f;
}

/// The smallest lane (the lanes compared in a fixed tree: the same value on every path, for
/// any input without NaN).
template <int N> inline float hmin(Float<N> a) {
#if !defined(PRISM_LANES_SCALAR)
    if constexpr (N == 4 || N == 8) {
        __m128 v;
        if constexpr (N == 8) {
            const __m256 w = reinterpret_cast<__m256>(a.r);
            v = _mm_min_ps(_mm256_castps256_ps128(w), _mm256_extractf128_ps(w, 1));
        } else {
            v = reinterpret_cast<__m128>(a.r);
        }
        v = _mm_min_ps(v, _mm_movehl_ps(v, v));
        v = _mm_min_ss(v, _mm_shuffle_ps(v, v, 1));
        return _mm_cvtss_f32(v);
    }
#endif
    float m = a[0];
    for (int i = 1; i < N; ++i) m = a[i] < m ? a[i] : m;
    return m;
}

/// int -> float (exact below 2^24) and float -> int (toward zero) per lane.
template <int N> inline Float<N> toFloat(Int<N> i) {
    Float<N> f;
    for (int k = 0; k < N; ++k) f.r[k] = float(i.r[k]);
    return f;
}

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::simd
