// src/raster/lanes8.h -- private to the rasterizer: an 8-lane float for blinnPhongOf
// (prism/shading/illumination.h), so the row kernel lights 8 pixels and the vertex stage 8
// vertices with the same code as the scalar blinnPhong. Built on GCC vector extensions, not
// intrinsics: the operators are plain inline functions that compile to AVX instructions once
// inlined into an AVX2 kernel (target("avx2"): the row kernel, the vertex stage's 8-lane loop),
// and to nothing anywhere else (nothing outside those kernels calls them).
// Every operation is one IEEE operation per lane, as the float code does it; pow goes lane by
// lane through the same std::pow as the float code.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include <xmmintrin.h>

#include "prism/shading/illumination.h"

// Passing 32-byte vectors by value outside AVX functions changes the ABI; these functions are
// only ever inlined into AVX2 code, so the warning does not apply.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace prism::raster {

using V8f = float __attribute__((vector_size(32)));
using V8i = std::int32_t __attribute__((vector_size(32)));
using V4f = float __attribute__((vector_size(16)));

/// A lane mask: all bits set (true) or clear, per lane.
struct Mask8 {
    V8i m;
};

struct Float8 {
    V8f v;
    Float8() : v{0, 0, 0, 0, 0, 0, 0, 0} {}
    // Broadcast, as float converts to F in the template. (A shuffle of lane 0, which GCC emits as
    // one vbroadcastss in AVX2 code; the 8-element initialiser became 4 vinsertps + vperm2f128.)
    [[gnu::always_inline]] Float8(float s)  // NOLINT: implicit, as float -> F
        : v(__builtin_shufflevector(V4f{s, 0, 0, 0}, V4f{s, 0, 0, 0}, 0, 0, 0, 0, 0, 0, 0, 0)) {}
    [[gnu::always_inline]] explicit Float8(const V8f& x) : v(x) {}
};

#define PRISM_LANE_INLINE [[gnu::always_inline]] inline
PRISM_LANE_INLINE Float8 operator+(Float8 a, Float8 b) { return Float8(a.v + b.v); }
PRISM_LANE_INLINE Float8 operator-(Float8 a, Float8 b) { return Float8(a.v - b.v); }
PRISM_LANE_INLINE Float8 operator*(Float8 a, Float8 b) { return Float8(a.v * b.v); }
PRISM_LANE_INLINE Float8 operator/(Float8 a, Float8 b) { return Float8(a.v / b.v); }
PRISM_LANE_INLINE Float8 operator-(Float8 a) { return Float8(-a.v); }
PRISM_LANE_INLINE Mask8 operator<(Float8 a, Float8 b) { return {a.v < b.v}; }
PRISM_LANE_INLINE Mask8 operator>(Float8 a, Float8 b) { return {a.v > b.v}; }
PRISM_LANE_INLINE Mask8 operator==(Float8 a, Float8 b) { return {a.v == b.v}; }
PRISM_LANE_INLINE Mask8 operator!=(Float8 a, Float8 b) { return {a.v != b.v}; }
PRISM_LANE_INLINE Mask8 operator!(Mask8 a) { return {~a.m}; }
PRISM_LANE_INLINE Mask8 laneAnd(Mask8 a, Mask8 b) { return {a.m & b.m}; }
PRISM_LANE_INLINE bool anyLane(Mask8 a) {
    std::uint64_t w[4];
    std::memcpy(w, &a.m, sizeof w);
    return (w[0] | w[1] | w[2] | w[3]) != 0;
}
PRISM_LANE_INLINE Float8 laneSelect(Mask8 m, Float8 a, Float8 b) {
    V8i ai, bi;
    std::memcpy(&ai, &a.v, sizeof ai);
    std::memcpy(&bi, &b.v, sizeof bi);
    const V8i r = (ai & m.m) | (bi & ~m.m);
    Float8 out;
    std::memcpy(&out.v, &r, sizeof r);
    return out;
}
/// sqrt per lane, as two SSE sqrtps (baseline x86-64, so callable from this default-target
/// code; VEX-encoded once inlined into AVX2 code): IEEE sqrt, the bits of the float code's sqrtss.
PRISM_LANE_INLINE Float8 laneSqrt(Float8 a) {
    const V4f lo = __builtin_shufflevector(a.v, a.v, 0, 1, 2, 3), hi = __builtin_shufflevector(a.v, a.v, 4, 5, 6, 7);
    const V4f rl = _mm_sqrt_ps(lo), rh = _mm_sqrt_ps(hi);
    return Float8(__builtin_shufflevector(rl, rh, 0, 1, 2, 3, 4, 5, 6, 7));
}
/// std::pow(x, y) on the active lanes (0 elsewhere): the float code's powf, lane by lane.
PRISM_LANE_INLINE Float8 lanePow(Float8 x, float y, Mask8 active) {
    Float8 r;
    for (int i = 0; i < 8; ++i)
        if (active.m[i]) r.v[i] = std::pow(x.v[i], y);
    return r;
}
/// 8 consecutive floats into lanes 0..7, and back.
PRISM_LANE_INLINE Float8 loadLanes(const float* p) {
    Float8 r;
    std::memcpy(&r.v, p, sizeof r.v);
    return r;
}
PRISM_LANE_INLINE void storeLanes(float* p, Float8 a) { std::memcpy(p, &a.v, sizeof a.v); }
/// 8 consecutive xyz triples (structure of arrays to arrays of structures and back): p[k] goes to
/// lane k of x, y, z. Pure data movement (shuffles), no arithmetic.
PRISM_LANE_INLINE TVec3<Float8> loadXyz8(const float* p) {
    V8f a, b, c;  // a = x0 y0 z0 x1 y1 z1 x2 y2, b = z2 x3 y3 z3 x4 y4 z4 x5, c = y5 z5 x6 y6 z6 x7 y7 z7
    std::memcpy(&a, p, sizeof a);
    std::memcpy(&b, p + 8, sizeof b);
    std::memcpy(&c, p + 16, sizeof c);
    const V8f x = __builtin_shufflevector(a, b, 0, 3, 6, 9, 12, 15, 0, 0);
    const V8f y = __builtin_shufflevector(a, b, 1, 4, 7, 10, 13, 0, 0, 0);
    const V8f z = __builtin_shufflevector(a, b, 2, 5, 8, 11, 14, 0, 0, 0);
    return {Float8(__builtin_shufflevector(x, c, 0, 1, 2, 3, 4, 5, 10, 13)),
            Float8(__builtin_shufflevector(y, c, 0, 1, 2, 3, 4, 8, 11, 14)),
            Float8(__builtin_shufflevector(z, c, 0, 1, 2, 3, 4, 9, 12, 15))};
}
PRISM_LANE_INLINE void storeXyz8(float* p, const TVec3<Float8>& v) {
    const V8f x = v.x.v, y = v.y.v, z = v.z.v;
    const V8f a = __builtin_shufflevector(__builtin_shufflevector(x, y, 0, 8, 0, 1, 9, 0, 2, 10), z,
                                          0, 1, 8, 3, 4, 9, 6, 7);
    const V8f b = __builtin_shufflevector(__builtin_shufflevector(x, y, 0, 3, 11, 0, 4, 12, 0, 5), z,
                                          10, 1, 2, 11, 4, 5, 12, 7);
    const V8f c = __builtin_shufflevector(__builtin_shufflevector(x, y, 13, 0, 6, 14, 0, 7, 15, 0), z,
                                          0, 13, 2, 3, 14, 5, 6, 15);
    std::memcpy(p, &a, sizeof a);
    std::memcpy(p + 8, &b, sizeof b);
    std::memcpy(p + 16, &c, sizeof c);
}
/// Per lane: `bit` where the mask is set, 0 elsewhere (building bit sets such as clip codes).
// (target avx2: clang refuses a raw 256-bit vector returned by a function compiled without AVX,
// even an always-inline one; the callers are AVX2 kernels.)
[[gnu::always_inline]] __attribute__((target("avx2"))) inline V8i laneBit(Mask8 m, std::int32_t bit) {
    return m.m & bit;
}
#undef PRISM_LANE_INLINE

}  // namespace prism::raster
