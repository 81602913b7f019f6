// src/raster/lanes8.h -- private to the rasterizer: an 8-lane float for blinnPhongOf
// (prism/shading/illumination.h), so the row kernel lights 8 pixels with the same code as the
// scalar blinnPhong. Built on GCC vector extensions, not intrinsics: the operators are plain
// inline functions that compile to AVX instructions once inlined into the AVX2 row kernel
// (target("avx2")), and to nothing anywhere else (nothing outside that kernel calls them).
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
    Float8(float s) : v{s, s, s, s, s, s, s, s} {}  // NOLINT: broadcast, as float converts to F in the template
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
#undef PRISM_LANE_INLINE

}  // namespace prism::raster
