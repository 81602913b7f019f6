// Rasterization inside one tile (after binning): hierarchical 8x8 block trivial reject and
// accept, incremental fixed-point edge stepping, per-sample coverage and early depth test
// (GL_LESS, window depth linear in screen space), perspective-correct attribute interpolation,
// then the fragment stage for pixels that survive.
#include <algorithm>
#include <bit>
#include <optional>

#include "prism/geometry/tangents.h"
#include "prism/raster/pipeline.h"
#include "prism/shading/blend.h"
#include "prism/shading/fog.h"
#include "prism/shading/texture.h"
#include "prism/util/simd.h"
#include "tile.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(PRISM_NO_SIMD)
#define PRISM_RASTER_AVX2 1
#include <immintrin.h>

#include "lanes8.h"
#endif

namespace prism::raster {

namespace {

#ifdef PRISM_RASTER_AVX2
/// What the 8-lane Phong rows need beyond RowConstants: the varyings of the three vertices and
/// the untextured material, as shadePixel and shadeFragment read them.
struct PhongConstants {
    const float* var[3];          ///< each vertex's varyings (layout of the draw)
    int position, normal, color;  ///< their offsets; color -1 without vertex colours
    bool flipNormal;              ///< a back face under two-sided lighting
    const DrawContext* draw;
    SurfaceColors material;
};

/// What the textured 8-lane rows need: the uv (and, without Phong, colour) varyings, the edge
/// steps for the quad derivatives, the texture's lane sampler and environment (shadeFragment).
struct TexConstants {
    const float* var[3];  ///< each vertex's varyings
    int uv, color;        ///< offsets; color: the Gouraud or flat colour (not read under Phong)
    std::int64_t stepY[3];
    const LaneSampler* sampler;
    TexEnv env;
    float envColor[3];
};

/// The per-triangle constants of the 8-pixel row kernel (one sample per pixel, at its centre).
struct RowConstants {
    std::int64_t stepX[3];  ///< edge steps for one pixel to the right
    float invArea2, invW[3];
    float xRef, dzdx;
    const float* color[3];  ///< the colour varyings of the three vertices (Gouraud)
    Rgba8 flatColor;
    const PhongConstants* phong;  ///< RowShade::Phong and TexPhong only
    const TexConstants* tex;      ///< RowShade::TexGouraud and TexPhong only
    /// The distance AOV (rowAvx2's `distance` set): the position varying of the three vertices
    /// and the draw, whose eyeDistance the lanes compute.
    const float* posVar[3];
    int position;
    const DrawContext* draw;
};

/// Whether this CPU runs the AVX2 kernels (checked once per frame, cheap).
bool cpuHasAvx2() { return simdPathAvailable(SimdPath::Avx2); }

/// int64 -> double, exact for |v| < 2^51 (edge values are below 2^47, limits.h): the integer is
/// added to the mantissa of 1.5 * 2^52 and the bias subtracted, the classic SSE/AVX2 idiom.
__attribute__((target("avx2"))) inline __m256d exactToDouble(__m256i v) {
    const __m256d bias = _mm256_set1_pd(6755399441055744.0);  // 1.5 * 2^52
    return _mm256_sub_pd(_mm256_castsi256_pd(_mm256_add_epi64(v, _mm256_castpd_si256(bias))), bias);
}

/// float(e) for 8 int64 edge values (exact to double, then one rounding to float: float(int64)).
__attribute__((target("avx2"))) inline __m256 edgeToFloat(__m256i lo, __m256i hi) {
    return _mm256_set_m128(_mm256_cvtpd_ps(exactToDouble(hi)), _mm256_cvtpd_ps(exactToDouble(lo)));
}

/// quantizeRgba8's per-channel rule on 8 lanes: clamp (NaN -> 0), * 255, + 0.5 in double, truncate.
__attribute__((target("avx2"))) inline __m256i quantize8(__m256 v) {
    const __m256 one = _mm256_set1_ps(1.0f), zero = _mm256_setzero_ps();
    __m256 r = _mm256_blendv_ps(one, v, _mm256_cmp_ps(v, one, _CMP_LT_OQ));  // v < 1 ? v : 1
    r = _mm256_blendv_ps(zero, r, _mm256_cmp_ps(v, zero, _CMP_GT_OQ));       // v > 0 ? r : 0
    r = _mm256_mul_ps(r, _mm256_set1_ps(255.0f));
    const __m256d half = _mm256_set1_pd(0.5);
    const __m128i lo = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_cvtps_pd(_mm256_castps256_ps128(r)), half));
    const __m128i hi = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_cvtps_pd(_mm256_extractf128_ps(r, 1)), half));
    return _mm256_set_m128i(hi, lo);
}

/// perspectiveWeights of 8 pixels from their edge values (barycentrics, / w, normalized).
__attribute__((target("avx2"))) inline void weightsLanes(const RowConstants& k, const __m256i lo[3], const __m256i hi[3],
                                                         __m256 q[3]) {
    for (int j = 0; j < 3; ++j)
        q[j] = _mm256_mul_ps(_mm256_mul_ps(edgeToFloat(lo[j], hi[j]), _mm256_set1_ps(k.invArea2)), _mm256_set1_ps(k.invW[j]));
    const __m256 inv = _mm256_div_ps(_mm256_set1_ps(1.0f), _mm256_add_ps(_mm256_add_ps(q[0], q[1]), q[2]));
    for (int j = 0; j < 3; ++j) q[j] = _mm256_mul_ps(q[j], inv);
}

/// The 8 lanes of interp3: q0 a + q1 b + q2 c for component `offset` of the three vertices.
__attribute__((target("avx2"))) inline Float8 interpLanes(const __m256 q[3], const float* const var[3], int offset) {
    return Float8(_mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(q[0], _mm256_set1_ps(var[0][offset])),
                                              _mm256_mul_ps(q[1], _mm256_set1_ps(var[1][offset]))),
                                _mm256_mul_ps(q[2], _mm256_set1_ps(var[2][offset]))));
}

/// eyeDistance of the 8 lanes' interpolated positions (shadePixel's interp3, then eyeDistance:
/// the same operations in the same order), stored where `store` is set.
__attribute__((target("avx2"))) inline void distanceLanes(const RowConstants& k, const __m256 q[3], __m256i store,
                                                          float* distance) {
    using V3 = TVec3<Float8>;
    const V3 p{interpLanes(q, k.posVar, k.position), interpLanes(q, k.posVar, k.position + 1),
               interpLanes(q, k.posVar, k.position + 2)};
    const DrawContext& d = *k.draw;
    const Float8 r = d.orthographic ? dot(V3(d.eye) - p, V3(d.viewAxis)) : laneSqrt(dot(p - V3(d.eye), p - V3(d.eye)));
    _mm256_maskstore_ps(distance, store, r.v);
}

/// std::clamp(v, 0, 1) per lane (NaN stays NaN, as clamp01).
__attribute__((target("avx2"))) inline __m256 clamp01Lanes(__m256 v) {
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    const __m256 r = _mm256_blendv_ps(v, one, _mm256_cmp_ps(one, v, _CMP_LT_OQ));
    return _mm256_blendv_ps(r, zero, _mm256_cmp_ps(v, zero, _CMP_LT_OQ));
}

/// texEnvCombine on (lit, 1), as applyTextureToLitColor, with the texels the lane sampler gave.
__attribute__((target("avx2"))) inline void texEnvLanes(const TexConstants& tc, const float texel[4][8], __m256 lit[3]) {
    const __m256 one = _mm256_set1_ps(1.0f);
    for (int c = 0; c < 3; ++c) {
        const __m256 cf = lit[c], ct = _mm256_load_ps(texel[c]);
        switch (tc.env) {
            case TexEnv::Modulate: lit[c] = _mm256_mul_ps(cf, ct); break;
            case TexEnv::Replace: lit[c] = ct; break;
            case TexEnv::Decal: {
                const __m256 at = _mm256_load_ps(texel[3]);
                lit[c] = _mm256_add_ps(_mm256_mul_ps(cf, _mm256_sub_ps(one, at)), _mm256_mul_ps(ct, at));
                break;
            }
            case TexEnv::Blend:
                lit[c] = _mm256_add_ps(_mm256_mul_ps(cf, _mm256_sub_ps(one, ct)), _mm256_mul_ps(_mm256_set1_ps(tc.envColor[c]), ct));
                break;
            case TexEnv::Add: {
                const __m256 sum = _mm256_add_ps(cf, ct);
                lit[c] = _mm256_blendv_ps(sum, one, _mm256_cmp_ps(one, sum, _CMP_LT_OQ));  // std::min(sum, 1)
                break;
            }
        }
    }
}

/// shadeFragment's texturing of 8 lit pixels of row py from px0 (edge values lo/hi, weights q):
/// uv and its quad derivatives as shadePixel and quadUvDerivatives compute them, the lane
/// sampler's texels, then applyTextureToLitColor's environment on `lit`.
__attribute__((target("avx2"))) inline void textureLanes(const RowConstants& k, const __m256i elo[3], const __m256i ehi[3],
                                                         const __m256 q[3], int px0, int py, __m256 lit[3]) {
    const TexConstants& tc = *k.tex;
    alignas(32) float su[8], sv[8], dsdx[8], dtdx[8], dsdy[8], dtdy[8], texel[4][8];
    const __m256 uvOwn[2] = {interpLanes(q, tc.var, tc.uv).v, interpLanes(q, tc.var, tc.uv + 1).v};
    _mm256_store_ps(su, uvOwn[0]);
    _mm256_store_ps(sv, uvOwn[1]);
    if ((px0 & 1) == 0) {
        // The row starts at a quad's left column: lanes 2i and 2i + 1 are quad i's pixels of
        // this row, so its other row (8 lanes: one weight evaluation) gives the rest. Each quad's
        // difference is computed once (the scalar code's operands: the same edge values, the
        // same operations) and broadcast to both of its lanes.
        const int ownRow = py - quadOriginY(py);  // 0 or 1
        __m256i olo[3], ohi[3];
        for (int j = 0; j < 3; ++j) {
            const __m256i d = _mm256_set1_epi64x(ownRow ? -tc.stepY[j] : tc.stepY[j]);
            olo[j] = _mm256_add_epi64(elo[j], d);
            ohi[j] = _mm256_add_epi64(ehi[j], d);
        }
        __m256 qo[3];
        weightsLanes(k, olo, ohi, qo);
        for (int c = 0; c < 2; ++c) {
            const __m256 other = interpLanes(qo, tc.var, tc.uv + c).v;
            const __m256 row0 = ownRow ? other : uvOwn[c], row1 = ownRow ? uvOwn[c] : other;
            const __m256 xrow = kQuadRowY ? row1 : row0;
            // d/dx: pixel (1, kQuadRowY) - (0, kQuadRowY); d/dy: (0, 1) - (0, 0).
            _mm256_store_ps(c ? dtdx : dsdx, _mm256_sub_ps(_mm256_movehdup_ps(xrow), _mm256_moveldup_ps(xrow)));
            _mm256_store_ps(c ? dtdy : dsdy, _mm256_sub_ps(_mm256_moveldup_ps(row1), _mm256_moveldup_ps(row0)));
        }
        tc.sampler->sample8(su, sv, dsdx, dtdx, dsdy, dtdy, texel, tc.env == TexEnv::Decal);
        texEnvLanes(tc, texel, lit);
        return;
    }
    // Quad pixels (0, 0), (0, 1), (1, kQuadRowY) of each lane's quad: lanes at odd x step one
    // pixel left, and odd rows one up, to the quad's origin (all exact integers).
    const std::int64_t dy = quadOriginY(py) - py;
    const __m256i oddLo = (px0 & 1) ? _mm256_setr_epi64x(-1, 0, -1, 0) : _mm256_setr_epi64x(0, -1, 0, -1);
    __m256i e00lo[3], e00hi[3], e01lo[3], e01hi[3], e10lo[3], e10hi[3];
    for (int j = 0; j < 3; ++j) {
        const __m256i sx = _mm256_set1_epi64x(k.stepX[j]), sy = _mm256_set1_epi64x(tc.stepY[j]);
        const __m256i back = _mm256_set1_epi64x(dy * tc.stepY[j]);
        e00lo[j] = _mm256_add_epi64(_mm256_sub_epi64(elo[j], _mm256_and_si256(oddLo, sx)), back);
        e00hi[j] = _mm256_add_epi64(_mm256_sub_epi64(ehi[j], _mm256_and_si256(oddLo, sx)), back);
        e01lo[j] = _mm256_add_epi64(e00lo[j], sy);
        e01hi[j] = _mm256_add_epi64(e00hi[j], sy);
        e10lo[j] = _mm256_add_epi64(kQuadRowY ? e01lo[j] : e00lo[j], sx);
        e10hi[j] = _mm256_add_epi64(kQuadRowY ? e01hi[j] : e00hi[j], sx);
    }
    __m256 q00[3], q01[3], q10[3];
    weightsLanes(k, e00lo, e00hi, q00);
    weightsLanes(k, e01lo, e01hi, q01);
    weightsLanes(k, e10lo, e10hi, q10);
    for (int c = 0; c < 2; ++c) {
        const __m256 uv00 = interpLanes(q00, tc.var, tc.uv + c).v, uv01 = interpLanes(q01, tc.var, tc.uv + c).v;
        const __m256 uv10 = interpLanes(q10, tc.var, tc.uv + c).v;
        _mm256_store_ps(c ? dtdx : dsdx, _mm256_sub_ps(uv10, kQuadRowY ? uv01 : uv00));
        _mm256_store_ps(c ? dtdy : dsdy, _mm256_sub_ps(uv01, uv00));
    }
    tc.sampler->sample8(su, sv, dsdx, dtdx, dsdy, dtdy, texel, tc.env == TexEnv::Decal);
    texEnvLanes(tc, texel, lit);
}

/// Up to 8 pixels of one block row, one sample each at the pixel centre: coverage from the int64
/// edge functions, the early depth test, and (Shade = Gouraud, flat, Phong, TexGouraud or
/// TexPhong) the colour, stored for passing pixels. Phong interpolates position, normal
/// (renormalized) and vertex colour as shadePixel does and lights the 8 pixels with
/// blinnPhongOf<Float8>, the template of blinnPhong. TexGouraud (textured Gouraud and flat: the
/// clamped interpolated colour) and TexPhong then texture the lit colour as shadeFragment does
/// (textureLanes: uv, quad derivatives, LaneSampler, texture environment).
/// `ec` holds the edge values at the centre of pixel (px0, py), zRow the depth
/// row term of drawTriangle1; n <= 8 pixels. Returns the mask of pixels that passed; with
/// Shade = Other the caller shades and stores them (zs receives the depths). Every lane computes
/// what drawTriangle1's scalar loop and shadePixel compute, operation for operation, so the bytes
/// are the same.
enum class RowShade { Gouraud, Flat, Phong, TexGouraud, TexPhong, Other };
template <RowShade Shade>
__attribute__((target("avx2,popcnt"))) unsigned rowAvx2(const RowConstants& k, const std::int64_t ec[3], int px0, int py,
                                                        float zRow, int n, bool full, Rgba8* color, float* depth,
                                                        float* distance, float* zs, std::uint64_t& passed) {
    const __m256i iota = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(n), iota);
    unsigned covered = unsigned(_mm256_movemask_ps(_mm256_castsi256_ps(valid)));
    __m256i elo[3], ehi[3];
    for (int j = 0; j < 3; ++j) {
        const std::int64_t e0 = ec[j], s = k.stepX[j];
        elo[j] = _mm256_setr_epi64x(e0, e0 + s, e0 + 2 * s, e0 + 3 * s);
        ehi[j] = _mm256_add_epi64(elo[j], _mm256_set1_epi64x(4 * s));
    }
    if (!full) {
        const __m256i olo = _mm256_or_si256(_mm256_or_si256(elo[0], elo[1]), elo[2]);
        const __m256i ohi = _mm256_or_si256(_mm256_or_si256(ehi[0], ehi[1]), ehi[2]);
        const unsigned outside = unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(olo))) |
                                 (unsigned(_mm256_movemask_pd(_mm256_castsi256_pd(ohi))) << 4);
        covered &= ~outside;
        if (!covered) return 0;
    }
    // Depth, as drawTriangle1: clamp(zRow + dzdx * ((float(px) + 0.5f) - xRef), 0, 1), std::clamp's way.
    const __m256 px = _mm256_cvtepi32_ps(_mm256_add_epi32(_mm256_set1_epi32(px0), iota));
    const __m256 dx = _mm256_sub_ps(_mm256_add_ps(px, _mm256_set1_ps(0.5f)), _mm256_set1_ps(k.xRef));
    __m256 z = _mm256_add_ps(_mm256_set1_ps(zRow), _mm256_mul_ps(_mm256_set1_ps(k.dzdx), dx));
    const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1.0f);
    z = _mm256_blendv_ps(z, zero, _mm256_cmp_ps(z, zero, _CMP_LT_OQ));
    z = _mm256_blendv_ps(z, one, _mm256_cmp_ps(one, z, _CMP_LT_OQ));
    const __m256 old = _mm256_maskload_ps(depth, valid);
    const unsigned pass = covered & unsigned(_mm256_movemask_ps(_mm256_cmp_ps(z, old, _CMP_LT_OQ)));
    if (!pass) return 0;
    passed += unsigned(_mm_popcnt_u32(pass));
    const __m256i bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    const __m256i store = _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(int(pass)), bits), bits);
    if constexpr (Shade == RowShade::Other) {
        _mm256_storeu_ps(zs, z);
        return pass;
    }
    __m256i rgba;
    if constexpr (Shade == RowShade::Flat) {
        rgba = _mm256_set1_epi32(int(k.flatColor));
        if (distance) {
            __m256 q[3];
            weightsLanes(k, elo, ehi, q);
            distanceLanes(k, q, store, distance);
        }
    } else {
        // Barycentrics, perspective weights: barycentrics + perspectiveWeights.
        __m256 q[3];
        weightsLanes(k, elo, ehi, q);
        if (distance) distanceLanes(k, q, store, distance);
        __m256i packed = _mm256_set1_epi32(int(255u << 24));
        constexpr bool textured = Shade == RowShade::TexGouraud || Shade == RowShade::TexPhong;
        [[maybe_unused]] __m256 lit[3];
        if constexpr (Shade == RowShade::TexGouraud) {
            // shadeFragment's Gouraud and flat: the interpolated colour, clamped.
            for (int c = 0; c < 3; ++c) lit[c] = clamp01Lanes(interpLanes(q, k.tex->var, k.tex->color + c).v);
        }
        if constexpr (Shade == RowShade::Phong || Shade == RowShade::TexPhong) {
            // shadePixel's varyings, then shadeFragment's Phong branch, 8 lanes at once.
            const PhongConstants& pc = *k.phong;
            using V3 = TVec3<Float8>;
            const V3 position{interpLanes(q, pc.var, pc.position), interpLanes(q, pc.var, pc.position + 1),
                              interpLanes(q, pc.var, pc.position + 2)};
            V3 n{interpLanes(q, pc.var, pc.normal), interpLanes(q, pc.var, pc.normal + 1),
                 interpLanes(q, pc.var, pc.normal + 2)};
            const Float8 len = laneSqrt(dot(n, n));
            n = detail::select3(len > Float8(0.0f), n / len, V3(Float8(0.0f)));
            if (pc.flipNormal) n = -n;
            BasicSurfaceColors<Float8> sc{V3(pc.material.ambient), V3(pc.material.diffuse), V3(pc.material.specular),
                                          V3(pc.material.emission), pc.material.shininess};
            if (pc.color >= 0)
                sc.ambient = sc.diffuse = V3{interpLanes(q, pc.var, pc.color), interpLanes(q, pc.var, pc.color + 1),
                                             interpLanes(q, pc.var, pc.color + 2)};
            const V3 lp = blinnPhongOf<Float8>(position, n, pc.draw->eye, sc, pc.draw->lights, *pc.draw->lightModel);
            lit[0] = lp.x.v;
            lit[1] = lp.y.v;
            lit[2] = lp.z.v;
        }
        if constexpr (textured) textureLanes(k, elo, ehi, q, px0, py, lit);
        if constexpr (textured || Shade == RowShade::Phong) {
            for (int c = 0; c < 3; ++c) packed = _mm256_or_si256(packed, _mm256_slli_epi32(quantize8(lit[c]), 8 * c));
            rgba = packed;
            _mm256_maskstore_ps(depth, store, z);
            _mm256_maskstore_epi32(reinterpret_cast<int*>(color), store, rgba);
            return pass;
        }
        for (int c = 0; c < 3; ++c) {
            const __m256 v = _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(q[0], _mm256_set1_ps(k.color[0][c])),
                                                         _mm256_mul_ps(q[1], _mm256_set1_ps(k.color[1][c]))),
                                           _mm256_mul_ps(q[2], _mm256_set1_ps(k.color[2][c])));
            packed = _mm256_or_si256(packed, _mm256_slli_epi32(quantize8(v), 8 * c));
        }
        rgba = packed;
    }
    _mm256_maskstore_ps(depth, store, z);
    _mm256_maskstore_epi32(reinterpret_cast<int*>(color), store, rgba);
    return pass;
}
#endif

/// Perspective-correct weights from screen-space barycentrics: attribute/w and 1/w are linear in
/// screen space, so  a = sum(l_k a_k / w_k) / sum(l_k / w_k).
inline void perspectiveWeights(const TriangleSetup& t, const float l[3], float q[3]) {
    q[0] = l[0] * t.invW[0];
    q[1] = l[1] * t.invW[1];
    q[2] = l[2] * t.invW[2];
    const float inv = 1.0f / (q[0] + q[1] + q[2]);
    q[0] *= inv;
    q[1] *= inv;
    q[2] *= inv;
}

inline Vec3 interp3(const float* var, int nv, int offset, const float q[3]) {
    const float* a = var + offset;
    const float* b = var + nv + offset;
    const float* c = var + 2 * nv + offset;
    return {q[0] * a[0] + q[1] * b[0] + q[2] * c[0], q[0] * a[1] + q[1] * b[1] + q[2] * c[1],
            q[0] * a[2] + q[1] * b[2] + q[2] * c[2]};
}

inline Vec2 interp2(const float* var, int nv, int offset, const float q[3]) {
    const float* a = var + offset;
    const float* b = var + nv + offset;
    const float* c = var + 2 * nv + offset;
    return {q[0] * a[0] + q[1] * b[0] + q[2] * c[0], q[0] * a[1] + q[1] * b[1] + q[2] * c[1]};
}

/// Barycentrics of the sample whose edge values are e.
inline void barycentrics(const TriangleSetup& t, const std::int64_t e[3], float l[3]) {
    l[0] = float(e[0]) * t.invArea2;
    l[1] = float(e[1]) * t.invArea2;
    l[2] = float(e[2]) * t.invArea2;
}

/// The perspective-correct uv at the pixel centre whose edge values are e.
inline Vec2 uvAt(const TriangleSetup& t, const float* var, int nv, int uvOffset, const std::int64_t e[3]) {
    float l[3], q[3];
    barycentrics(t, e, l);
    perspectiveWeights(t, l, q);
    return interp2(var, nv, uvOffset, q);
}

/// The uv derivatives of pixel (px, py), whose centre has edge values ec, over its 2x2 quad, as
/// GL's implicit derivatives: one value for the whole quad (d/dx across the quad's row
/// kQuadRowY, d/dy down its left column), with uv extrapolated at quad pixels the triangle does
/// not cover (GL's helper pixels).
inline void quadUvDerivatives(const TriangleSetup& t, const float* var, int nv, int uvOffset, const std::int64_t ec[3],
                              int px, int py, const std::int64_t stepX[3], const std::int64_t stepY[3], Vec2& ddx,
                              Vec2& ddy) {
    const std::int64_t dx = quadOriginX(px) - px, dy = quadOriginY(py) - py;
    std::int64_t e00[3], e10[3], e01[3];  // quad pixels (0, 0), (1, 0), (0, 1) relative to its origin
    for (int k = 0; k < 3; ++k) {
        e00[k] = ec[k] + dx * stepX[k] + dy * stepY[k];
        e01[k] = e00[k] + stepY[k];
        e10[k] = (kQuadRowY ? e01[k] : e00[k]) + stepX[k];
    }
    const Vec2 uv00 = uvAt(t, var, nv, uvOffset, e00), uv01 = uvAt(t, var, nv, uvOffset, e01);
    ddx = uvAt(t, var, nv, uvOffset, e10) - (kQuadRowY ? uv01 : uv00);
    ddy = uv01 - uv00;
}


/// What the shading of one triangle's pixels needs, gathered once per triangle.
struct ShadeContext {
    const DrawContext* draw;
    const Material* material;
    const float* var;            ///< the triangle's varyings: 3 x layout.count
    std::int64_t stepX[3], stepY[3];
    bool flat, gouraudOnly, wantUvDerivatives, wantDistance;
    /// The material has a normal or bump map: the AOV's normal is the one shadePixel lit with.
    bool perturbs;
};

/// The interpolated 4-component varying at `offset`.
inline Vec4 interp4(const float* var, int nv, int offset, const float q[3]) {
    const float* a = var + offset;
    const float* b = var + nv + offset;
    const float* c = var + 2 * nv + offset;
    return {q[0] * a[0] + q[1] * b[0] + q[2] * c[0], q[0] * a[1] + q[1] * b[1] + q[2] * c[1],
            q[0] * a[2] + q[1] * b[2] + q[2] * c[2], q[0] * a[3] + q[1] * b[3] + q[2] * c[3]};
}

/// A normal- or bump-mapped fragment's frame: its interpolated tangent and, for a bump map, the
/// triangle's dP/ds and dP/dt from its three vertices (possibly clipped: the same plane and the
/// same affine uv map).
inline void surfaceFrameOf(const ShadeContext& c, const float q[3], Fragment& f) {
    const VaryingLayout& L = c.draw->layout;
    const int nv = L.count;
    const float* var = c.var;
    if (L.tangent >= 0) f.tangent = interp4(var, nv, L.tangent, q);
    if (c.material->bumpTexture >= 0 && L.uv >= 0 && L.position >= 0) {
        auto p = [&](int k) { return Vec3(var[k * nv + L.position], var[k * nv + L.position + 1], var[k * nv + L.position + 2]); };
        auto uv = [&](int k) { return Vec2(var[k * nv + L.uv], var[k * nv + L.uv + 1]); };
        const TriangleTangent tt = triangleTangent(p(0), p(1), p(2), uv(0), uv(1), uv(2));
        f.dpds = tt.dpds;
        f.dpdt = tt.dpdt;
    }
}

/// The colour (and eye distance) of the pixel whose centre has edge values ec: perspective-
/// correct varyings, then the fragment stage.
inline void shadePixel(const ShadeContext& c, const TriangleSetup& t, const std::int64_t ec[3], int px, int py,
                       Rgba8& rgba, float& dist, Vec3* shadingNormal = nullptr) {
    rgba = t.flatColor;
    dist = 0;
    if (c.flat && !c.wantDistance) return;
    const DrawContext& draw = *c.draw;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    const float* var = c.var;
    float l[3], q[3];
    barycentrics(t, ec, l);
    perspectiveWeights(t, l, q);
    if (c.gouraudOnly) {
        // Gouraud without a texture needs no fragment stage: the colour is the interpolated
        // (already clamped) vertex colour.
        rgba = quantizeRgba8(interp3(var, nv, L.color, q));
        if (c.wantDistance) dist = eyeDistance(draw, interp3(var, nv, L.position, q));
        return;
    }
    Fragment f;
    f.x = px;
    f.y = py;
    f.backFacing = t.backFacing;
    if (L.position >= 0) f.position = interp3(var, nv, L.position, q);
    if (c.wantDistance) dist = eyeDistance(draw, f.position);
    if (c.flat) return;
    if (L.color >= 0) f.color = interp3(var, nv, L.color, q);
    if (L.normal >= 0) {
        const Vec3 n = interp3(var, nv, L.normal, q);
        const float len = length(n);
        f.normal = len > 0.0f ? n / len : Vec3(0, 0, 0);
    }
    if (L.uv >= 0) {
        f.uv = interp2(var, nv, L.uv, q);
        if (c.wantUvDerivatives)
            quadUvDerivatives(t, var, nv, L.uv, ec, px, py, c.stepX, c.stepY, f.duvdx, f.duvdy);
    }
    surfaceFrameOf(c, q, f);
    rgba = quantizeRgba8(shadeFragment(draw, *c.material, f, shadingNormal));
}

/// shadePixel's colour in float with the fragment's alpha (shadeFragmentRgba), for Mask and
/// Blend materials. Untextured flat faces keep their one stored face colour.
inline Vec4 shadePixelRgba(const ShadeContext& c, const TriangleSetup& t, const std::int64_t ec[3], int px, int py,
                           float& dist, Vec3* shadingNormal = nullptr) {
    const Material& m = *c.material;
    dist = 0;
    const DrawContext& draw = *c.draw;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    float l[3], q[3];
    barycentrics(t, ec, l);
    perspectiveWeights(t, l, q);
    if (c.wantDistance && L.position >= 0) dist = eyeDistance(draw, interp3(c.var, nv, L.position, q));
    if (c.flat) {
        const Rgba8 f = t.flatColor;
        return {float(channel(f, 0)) / 255.0f, float(channel(f, 1)) / 255.0f, float(channel(f, 2)) / 255.0f,
                fragmentAlpha(m)};
    }
    if (c.gouraudOnly) return {interp3(c.var, nv, L.color, q), fragmentAlpha(m)};
    Fragment f;
    f.x = px;
    f.y = py;
    f.backFacing = t.backFacing;
    if (L.position >= 0) f.position = interp3(c.var, nv, L.position, q);
    if (L.color >= 0) f.color = interp3(c.var, nv, L.color, q);
    if (L.normal >= 0) {
        const Vec3 n = interp3(c.var, nv, L.normal, q);
        const float len = length(n);
        f.normal = len > 0.0f ? n / len : Vec3(0, 0, 0);
    }
    if (L.uv >= 0) {
        f.uv = interp2(c.var, nv, L.uv, q);
        if (c.wantUvDerivatives) quadUvDerivatives(t, c.var, nv, L.uv, ec, px, py, c.stepX, c.stepY, f.duvdx, f.duvdy);
    }
    surfaceFrameOf(c, q, f);
    return shadeFragmentRgba(draw, m, f, shadingNormal);
}

/// The opaque stores of one shaded pixel into its samples `pass` (at `base`, depths zs): depth,
/// colour, distance and the AOVs (the normal the pixel was lit with where a map perturbs it).
inline void storePassingSamples(const SetupChunk& chunk, const TriangleSetup& t, const ShadeContext& ctx,
                                TileTarget& tile, const std::int64_t ec[3], unsigned pass, int S, const float* zs,
                                std::size_t base, Rgba8 rgba, float dist, const Vec3& litNormal) {
    AovSample aov = tile.aov.any() ? triangleAov(chunk, t, ec) : AovSample{};
    if (ctx.perturbs) aov.normal = litNormal;
    for (int s = 0; s < S; ++s) {
        if (!(pass & (1u << s))) continue;
        const std::size_t k = base + std::size_t(s);
        tile.depth[k] = zs[s];
        tile.color[k] = rgba;
        if (tile.distance) tile.distance[k] = dist;
        if (tile.aov.any()) storeAov(tile, k, aov);
        ++tile.samplesPassed;
    }
}

/// A Mask or Blend fragment at pixel (px, py), centre edge values ec, whose samples `pass`
/// (at `base`, depths zs) passed the depth test (shading/blend.h). Mask: the alpha test, then
/// the opaque stores. Blend: fogged at the pixel centre's depth `zCentre`, then blended into
/// each passing sample (or, under OIT, accumulated), no depth or AOV written.
void translucentPixel(const SetupChunk& chunk, const TriangleSetup& t, const ShadeContext& ctx, TileTarget& tile,
                      const std::int64_t ec[3], int px, int py, unsigned pass, const float* zs, std::size_t base,
                      float zCentre) {
    const Material& m = *ctx.material;
    float dist;
    Vec3 litNormal;
    Vec4 c = shadePixelRgba(ctx, t, ec, px, py, dist, ctx.perturbs ? &litNormal : nullptr);
    const int S = tile.samples;
    if (m.alphaMode == AlphaMode::Mask) {
        if (!passesAlphaTest(m, c.w)) return;
        storePassingSamples(chunk, t, ctx, tile, ec, pass, S, zs, base, quantizeRgba8(c.xyz()), dist, litNormal);
        return;
    }
    Vec3 color = c.xyz();
    if (tile.fog) color = applyFog(*tile.fog, clamp01(color), (*tile.eyeDepth)(zCentre));
    if (tile.oitAccum) {
        const float z = (*tile.eyeDepth)(zCentre);
        const std::size_t o = tile.oitIndex(px, py);
        for (int s = 0; s < S; ++s)
            if (pass & (1u << s)) {
                oitAccumulate(tile.oitAccum[o + std::size_t(s)], tile.oitReveal[o + std::size_t(s)], color, c.w, z);
                ++tile.samplesPassed;
            }
        return;
    }
    for (int s = 0; s < S; ++s)
        if (pass & (1u << s)) {
            tile.color[base + std::size_t(s)] = blendOver(tile.color[base + std::size_t(s)], color, c.w);
            ++tile.samplesPassed;
        }
}

ShadeContext shadeContextOf(const SetupChunk& chunk, const TriangleSetup& t, const TileTarget& tile) {
    ShadeContext c;
    c.draw = chunk.draw;
    c.material = &chunk.draw->materialOf(t.triangle);
    c.var = chunk.varyings.data() + t.varyingOffset;
    for (int k = 0; k < 3; ++k) {
        c.stepX[k] = std::int64_t(t.a[std::size_t(k)]) << kSubpixelBits;
        c.stepY[k] = std::int64_t(t.b[std::size_t(k)]) << kSubpixelBits;
    }
    const VaryingLayout& L = chunk.draw->layout;
    // Textured flat faces go through the fragment stage (which textures the face colour).
    // With shadow maps every fragment goes through the fragment stage (shadeFragment).
    const bool shadowed = chunk.draw->shadowMaps != nullptr;
    const bool untextured = c.material->texture < 0 && !c.material->hasExtraMaps();
    c.flat = chunk.draw->shade == ShadeMode::Flat && untextured && !shadowed;
    c.gouraudOnly = chunk.draw->shade == ShadeMode::Gouraud && untextured && !shadowed;
    c.wantUvDerivatives = L.uv >= 0 && !untextured;
    c.perturbs = c.material->perturbsNormal();
    c.wantDistance = tile.distance != nullptr;
    return c;
}

/// drawTriangle1's scalar per-pixel loop over the pixels [rx0, rx1) x [ry0, ry1): coverage at
/// the pixel centre (skipped when `full`: the triangle covers them all), the early depth test,
/// shadePixel, then the stores (colour, depth, distance, AOVs) or the coverage hook.
inline void scalarPixels(const SetupChunk& chunk, const TriangleSetup& t, const ShadeContext& ctx, TileTarget& tile,
                         int rx0, int rx1, int ry0, int ry1, bool full) {
    const std::int64_t a0 = t.a[0], a1 = t.a[1], a2 = t.a[2], b0 = t.b[0], b1 = t.b[1], b2 = t.b[2];
    const std::int64_t sx0 = a0 << kSubpixelBits, sx1 = a1 << kSubpixelBits, sx2 = a2 << kSubpixelBits;
    const std::int64_t X = (std::int64_t(rx0) << kSubpixelBits) + kSubpixelHalf;
    for (int py = ry0; py < ry1; ++py) {
        // Edge values at the centre of pixel (rx0, py).
        const std::int64_t Y = (std::int64_t(py) << kSubpixelBits) + kSubpixelHalf;
        std::int64_t e0 = a0 * X + b0 * Y + t.c[0], e1 = a1 * X + b1 * Y + t.c[1], e2 = a2 * X + b2 * Y + t.c[2];
        const float zRow = t.zRef + t.dzdy * (float(py) + 0.5f - t.yRef);
        const std::size_t row = tile.index(0, py);  // + px (index is affine in x)
        for (int px = rx0; px < rx1; ++px, e0 += sx0, e1 += sx1, e2 += sx2) {
            if (!full && (e0 | e1 | e2) < 0) continue;
            const std::size_t k = row + std::size_t(px);
            if (tile.coverage) {
                ++tile.coverage[k];
                continue;
            }
            // Early depth test (GL_LESS), before shading.
            const float z = std::clamp(zRow + t.dzdx * (float(px) + 0.5f - t.xRef), 0.0f, 1.0f);
            if (!(z < tile.depth[k])) continue;
            const std::int64_t ec[3] = {e0, e1, e2};
            Rgba8 rgba;
            float dist;
            Vec3 litNormal;
            shadePixel(ctx, t, ec, px, py, rgba, dist, ctx.perturbs ? &litNormal : nullptr);
            tile.depth[k] = z;
            tile.color[k] = rgba;
            if (tile.distance) tile.distance[k] = dist;
            if (tile.aov.any()) {
                AovSample aov = triangleAov(chunk, t, ec);
                if (ctx.perturbs) aov.normal = litNormal;
                storeAov(tile, k, aov);
            }
            ++tile.samplesPassed;
        }
    }
}

/// One sample per pixel, at its centre: the common case, kept lean. Edge values are stepped
/// incrementally along a block row; depth is evaluated directly from the plane.
void drawTriangle1(const SetupChunk& chunk, const TriangleSetup& t, TileTarget& tile) {
    const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
    const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
    if (x0 >= x1 || y0 >= y1) return;
    const ShadeContext ctx = shadeContextOf(chunk, t, tile);
    // A tiny triangle (at most tile.tinyPixels pixels of bounds in the tile, most triangles of
    // a fine mesh): the scalar loop over its bounds, without the row kernel's per-triangle
    // constants or the block tests. Each pixel's bytes depend only on its own position and the
    // scalar loop gives the row kernel's bytes, so the image is the same.
    if ((x1 - x0) * (y1 - y0) <= tile.tinyPixels) {
        scalarPixels(chunk, t, ctx, tile, x0, x1, y0, y1, false);
        return;
    }
    const int bx0 = tile.x0 + ((x0 - tile.x0) & ~(kBlockSize - 1));
    const int by0 = tile.y0 + ((y0 - tile.y0) & ~(kBlockSize - 1));
#ifdef PRISM_RASTER_AVX2
    const std::int64_t a0 = t.a[0], a1 = t.a[1], a2 = t.a[2], b0 = t.b[0], b1 = t.b[1], b2 = t.b[2];
    const std::int64_t sx0 = a0 << kSubpixelBits, sx1 = a1 << kSubpixelBits, sx2 = a2 << kSubpixelBits;
    // No AOV but the distance, no coverage hook: 8 pixels of a block row at a time (the same bytes).
    const VaryingLayout& L = chunk.draw->layout;
    // (With shadow maps the row kernel only tests depth: shadePixel shades, pixel by pixel.)
    const bool shadowed = chunk.draw->shadowMaps != nullptr;
    if (tile.simd && !tile.coverage && !tile.aov.any() && (!ctx.gouraudOnly || L.color >= 0)) {
        RowConstants kc;
        for (int k = 0; k < 3; ++k) {
            kc.stepX[k] = ctx.stepX[k];
            kc.invW[k] = t.invW[std::size_t(k)];
            kc.color[k] = ctx.gouraudOnly ? ctx.var + k * L.count + L.color : nullptr;
        }
        kc.invArea2 = t.invArea2;
        kc.xRef = t.xRef;
        kc.dzdx = t.dzdx;
        kc.flatColor = t.flatColor;
        kc.phong = nullptr;
        kc.tex = nullptr;
        for (int k = 0; k < 3; ++k) kc.posVar[k] = ctx.var + k * L.count;
        kc.position = L.position;
        kc.draw = chunk.draw;
        RowShade mode = ctx.flat ? RowShade::Flat : ctx.gouraudOnly ? RowShade::Gouraud : RowShade::Other;
        // Untextured Phong: lit 8 pixels at a time.
        PhongConstants pc;
        const DrawContext& draw = *chunk.draw;
        const bool phongInputs = L.position >= 0 && L.normal >= 0 && (!draw.hasColors || L.color >= 0);
        auto usePhong = [&] {
            for (int k = 0; k < 3; ++k) pc.var[k] = ctx.var + k * L.count;
            pc.position = L.position;
            pc.normal = L.normal;
            pc.color = draw.hasColors ? L.color : -1;
            pc.flipNormal = t.backFacing && draw.twoSidedFor(*ctx.material);
            pc.draw = &draw;
            pc.material = SurfaceColors::of(*ctx.material);
            kc.phong = &pc;
        };
        // A material with maps beyond its base texture is shaded pixel by pixel (shadePixel).
        const bool plain = !ctx.material->hasExtraMaps();
        if (mode == RowShade::Other && !shadowed && plain && draw.shade == ShadeMode::Phong && ctx.material->texture < 0 &&
            phongInputs) {
            usePhong();
            mode = RowShade::Phong;
        }
        // Textured pixels: 8 at a time when the lane sampler covers the texture and sampler
        // (otherwise shadePixel below, pixel by pixel).
        TexConstants tc;
        std::optional<LaneSampler> sampler;  // built only for a textured triangle (768 bytes of tables)
        if (mode == RowShade::Other && !shadowed && plain && ctx.material->texture >= 0 && L.uv >= 0 &&
            (draw.shade == ShadeMode::Phong ? phongInputs : L.color >= 0)) {
            const TextureMap& map = draw.textures[std::size_t(ctx.material->texture)];
            if (map.texture) sampler.emplace(*map.texture, map.sampler);
            if (sampler && sampler->supported()) {
                for (int k = 0; k < 3; ++k) {
                    tc.var[k] = ctx.var + k * L.count;
                    tc.stepY[k] = ctx.stepY[k];
                }
                tc.uv = L.uv;
                tc.color = L.color;
                tc.sampler = &*sampler;
                tc.env = map.env;
                tc.envColor[0] = map.envColor.x;
                tc.envColor[1] = map.envColor.y;
                tc.envColor[2] = map.envColor.z;
                kc.tex = &tc;
                mode = RowShade::TexGouraud;
                if (draw.shade == ShadeMode::Phong) {
                    usePhong();
                    mode = RowShade::TexPhong;
                }
            }
        }
        // One row of up to 8 pixels [rx0, rx1) at py; `full`: the triangle covers all of them.
        auto row = [&](int rx0, int rx1, int py, bool full) {
            const std::int64_t X = (std::int64_t(rx0) << kSubpixelBits) + kSubpixelHalf;
            const std::int64_t Y = (std::int64_t(py) << kSubpixelBits) + kSubpixelHalf;
            const std::int64_t ec[3] = {a0 * X + b0 * Y + t.c[0], a1 * X + b1 * Y + t.c[1], a2 * X + b2 * Y + t.c[2]};
            const float zRow = t.zRef + t.dzdy * (float(py) + 0.5f - t.yRef);
            const std::size_t base = tile.index(rx0, py);
            Rgba8* color = tile.color + base;
            float* depth = tile.depth + base;
            float* distance = tile.distance ? tile.distance + base : nullptr;
            float zs[8];
            const int n = rx1 - rx0;
            switch (mode) {
                case RowShade::Gouraud:
                    rowAvx2<RowShade::Gouraud>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    break;
                case RowShade::Flat:
                    rowAvx2<RowShade::Flat>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    break;
                case RowShade::Phong:
                    rowAvx2<RowShade::Phong>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    break;
                case RowShade::TexGouraud:
                    rowAvx2<RowShade::TexGouraud>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    break;
                case RowShade::TexPhong:
                    rowAvx2<RowShade::TexPhong>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    break;
                default: {
                    const unsigned pass =
                        rowAvx2<RowShade::Other>(kc, ec, rx0, py, zRow, n, full, color, depth, distance, zs, tile.samplesPassed);
                    // Per-pixel shading (Phong, textures) for the pixels that passed.
                    for (unsigned m = pass; m; m &= m - 1) {
                        const int i = std::countr_zero(m);
                        const std::int64_t ei[3] = {ec[0] + std::int64_t(i) * sx0, ec[1] + std::int64_t(i) * sx1,
                                                    ec[2] + std::int64_t(i) * sx2};
                        float dist;
                        shadePixel(ctx, t, ei, rx0 + i, py, color[i], dist);
                        depth[i] = zs[i];
                        if (distance) distance[i] = dist;
                    }
                    break;
                }
            }
        };
        // A small triangle (bounds at most 8 pixels wide and tall, most of a fine mesh): one row
        // call per pixel row of its bounds, no block tests. Every pixel's values depend only on
        // its own position, so the bytes are those of the block walk below.
        if (x1 - x0 <= kBlockSize && y1 - y0 <= kBlockSize) {
            for (int py = y0; py < y1; ++py) row(x0, x1, py, false);
            return;
        }
        for (int by = by0; by < y1; by += kBlockSize) {
            const int ry0 = std::max(by, y0), ry1 = std::min(by + kBlockSize, y1);
            for (int bx = bx0; bx < x1; bx += kBlockSize) {
                const int rx0 = std::max(bx, x0), rx1 = std::min(bx + kBlockSize, x1);
                if (!rectMayOverlap(t, rx0, ry0, rx1, ry1)) continue;
                const bool full = rectFullyInside(t, rx0, ry0, rx1, ry1);
                for (int py = ry0; py < ry1; ++py) row(rx0, rx1, py, full);
            }
        }
        return;
    }
#endif
    for (int by = by0; by < y1; by += kBlockSize) {
        const int ry0 = std::max(by, y0), ry1 = std::min(by + kBlockSize, y1);
        for (int bx = bx0; bx < x1; bx += kBlockSize) {
            const int rx0 = std::max(bx, x0), rx1 = std::min(bx + kBlockSize, x1);
            // Trivial reject / accept of the block.
            if (!rectMayOverlap(t, rx0, ry0, rx1, ry1)) continue;
            scalarPixels(chunk, t, ctx, tile, rx0, rx1, ry0, ry1, rectFullyInside(t, rx0, ry0, rx1, ry1));
        }
    }
}

/// Several samples per pixel: coverage and depth per sample, shading once per pixel at its
/// centre. Single = true is the same algorithm with one centre sample (drawTriangle1 is used).
template <bool Single>
void drawTriangle(const SetupChunk& chunk, const TriangleSetup& t, TileTarget& tile) {
    const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
    const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
    if (x0 >= x1 || y0 >= y1) return;
    const ShadeContext ctx = shadeContextOf(chunk, t, tile);
    const int S = Single ? 1 : tile.samples;

    // Edge offsets from a pixel's corner to each sample and to the centre.
    std::int64_t sampleOff[kMaxSamples][3];
    for (int s = 0; s < S; ++s)
        for (int k = 0; k < 3; ++k)
            sampleOff[s][k] = std::int64_t(t.a[std::size_t(k)]) * tile.pattern[std::size_t(s)][0] +
                              std::int64_t(t.b[std::size_t(k)]) * tile.pattern[std::size_t(s)][1];
    // Window depth is affine in screen space: z = zRef + dzdx (x - xRef) + dzdy (y - yRef),
    // evaluated directly per sample (no accumulation, so no drift across a big triangle).
    float sampleDz[kMaxSamples];
    for (int s = 0; s < S; ++s)
        sampleDz[s] = t.dzdx * (float(tile.pattern[std::size_t(s)][0]) / float(kSubpixelOne)) +
                      t.dzdy * (float(tile.pattern[std::size_t(s)][1]) / float(kSubpixelOne));
    // Mask and Blend materials (translucentPixel); the pixel centre's depth offset for their fog.
    const bool translucent = ctx.material->alphaMode != AlphaMode::Opaque;
    const float centreDz = t.dzdx * 0.5f + t.dzdy * 0.5f;
    std::int64_t centreOff[3], stepX[3], stepY[3];
    for (int k = 0; k < 3; ++k) {
        centreOff[k] = (std::int64_t(t.a[std::size_t(k)]) + t.b[std::size_t(k)]) * kSubpixelHalf;
        stepX[k] = std::int64_t(t.a[std::size_t(k)]) << kSubpixelBits;
        stepY[k] = std::int64_t(t.b[std::size_t(k)]) << kSubpixelBits;
    }

    // Walk the 8x8 blocks of the tile that the triangle's bounds touch.
    const int bx0 = tile.x0 + ((x0 - tile.x0) & ~(kBlockSize - 1));
    const int by0 = tile.y0 + ((y0 - tile.y0) & ~(kBlockSize - 1));
    for (int by = by0; by < y1; by += kBlockSize) {
        const int ry0 = std::max(by, y0), ry1 = std::min(by + kBlockSize, y1);
        for (int bx = bx0; bx < x1; bx += kBlockSize) {
            const int rx0 = std::max(bx, x0), rx1 = std::min(bx + kBlockSize, x1);
            // Trivial reject: some edge is negative over the whole block.
            if (!rectMayOverlap(t, rx0, ry0, rx1, ry1)) continue;
            // Trivial accept: every sample of the block is inside; skip the coverage tests.
            const bool full = rectFullyInside(t, rx0, ry0, rx1, ry1);
            // Edge values at the corner of pixel (rx0, ry0), then stepped incrementally.
            std::int64_t row[3];
            for (int k = 0; k < 3; ++k)
                row[k] = std::int64_t(t.a[std::size_t(k)]) * (std::int64_t(rx0) << kSubpixelBits) +
                         std::int64_t(t.b[std::size_t(k)]) * (std::int64_t(ry0) << kSubpixelBits) +
                         t.c[std::size_t(k)];
            for (int py = ry0; py < ry1; ++py, row[0] += stepY[0], row[1] += stepY[1], row[2] += stepY[2]) {
                std::int64_t e[3] = {row[0], row[1], row[2]};
                for (int px = rx0; px < rx1; ++px, e[0] += stepX[0], e[1] += stepX[1], e[2] += stepX[2]) {
                    // Coverage: a bit per sample inside all three edges.
                    unsigned mask = 0;
                    std::int64_t es[kMaxSamples][3];
                    for (int s = 0; s < S; ++s) {
                        es[s][0] = e[0] + sampleOff[s][0];
                        es[s][1] = e[1] + sampleOff[s][1];
                        es[s][2] = e[2] + sampleOff[s][2];
                        if (full || (es[s][0] | es[s][1] | es[s][2]) >= 0) mask |= 1u << s;
                    }
                    if (!mask) continue;
                    const std::size_t base = tile.index(px, py);
                    if (tile.coverage) {
                        for (int s = 0; s < S; ++s)
                            if (mask & (1u << s)) ++tile.coverage[base + std::size_t(s)];
                        continue;
                    }
                    // Early depth test, per sample, before any shading.
                    float zs[kMaxSamples];
                    unsigned pass = 0;
                    const float zCorner = t.zRef + t.dzdx * (float(px) - t.xRef) + t.dzdy * (float(py) - t.yRef);
                    for (int s = 0; s < S; ++s) {
                        if (!(mask & (1u << s))) continue;
                        zs[s] = std::clamp(zCorner + sampleDz[s], 0.0f, 1.0f);
                        if (zs[s] < tile.depth[base + std::size_t(s)]) pass |= 1u << s;
                    }
                    if (!pass) continue;

                    // Shade once per pixel, at the pixel centre.
                    Rgba8 rgba;
                    float dist;
                    std::int64_t ec[3];
                    for (int k = 0; k < 3; ++k) ec[k] = Single ? es[0][k] : e[k] + centreOff[k];
                    if (translucent) {
                        const float zCentre = std::clamp(zCorner + centreDz, 0.0f, 1.0f);
                        translucentPixel(chunk, t, ctx, tile, ec, px, py, pass, zs, base, zCentre);
                        continue;
                    }
                    Vec3 litNormal;
                    shadePixel(ctx, t, ec, px, py, rgba, dist, ctx.perturbs ? &litNormal : nullptr);
                    storePassingSamples(chunk, t, ctx, tile, ec, pass, S, zs, base, rgba, dist, litNormal);
                }
            }
        }
    }
}

}  // namespace

bool simdKernelsAvailable() {
#ifdef PRISM_RASTER_AVX2
    return cpuHasAvx2();
#else
    return false;
#endif
}

void drawTriangleInTile(const SetupChunk& chunk, const TriangleSetup& tri, TileTarget& tile) {
    // Mask and Blend materials take the general loop (any sample count, scalar on every SIMD
    // path, so the bytes do not depend on it); opaque ones the one-sample kernels.
    if (tile.samples == 1 && chunk.draw->materialOf(tri.triangle).alphaMode == AlphaMode::Opaque)
        drawTriangle1(chunk, tri, tile);
    else
        drawTriangle<false>(chunk, tri, tile);
}

}  // namespace prism::raster
