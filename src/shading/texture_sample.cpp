// Texture sampling as the OpenGL specification defines it (4.x section 8.14 "Texture
// Minification" / 8.15 "Texture Magnification"; the same rules as 2.1's 3.8.8-3.8.9):
// wrap -> texel selection -> nearest or bilinear within a level -> mip level selection from the
// level of detail -> (optionally) anisotropic probes. This is a hot path: no allocation, no
// virtual calls, one switch per axis.
#include <algorithm>
#include <cmath>
#include <limits>

#include "prism/shading/texture.h"
#include "prism/util/simd.h"

#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
#include <emmintrin.h>
#endif

namespace prism {

namespace {

/// A texel-space coordinate kept inside int range (NaN becomes the lower bound), so a wild
/// texture coordinate selects some texel rather than overflowing.
inline float tame(float u) {
    constexpr float kLimit = 1.0e9f;
    if (!(u >= -kLimit)) u = -kLimit;
    if (u > kLimit) u = kLimit;
    return u;
}
/// floor() of a tamed coordinate as an int, without the libm call (truncate, then step down
/// for negative non-integers).
inline int ifloor(float u) {
    const int i = int(u);
    return float(i) > u ? i - 1 : i;
}

/// wrap() of one integer texel coordinate (see wrapIndex in texture.h). Power-of-two sizes
/// take a mask instead of the (slow) integer division.
inline int wrapAxis(Wrap mode, int i, int size) {
    switch (mode) {
        case Wrap::Repeat: {
            if ((size & (size - 1)) == 0) return i & (size - 1);
            const int r = i % size;
            return r < 0 ? r + size : r;
        }
        case Wrap::ClampToEdge: return std::clamp(i, 0, size - 1);
        case Wrap::ClampToBorder: return (i >= 0 && i < size) ? i : -1;
        case Wrap::MirroredRepeat: {
            const int period = 2 * size;
            int m = (period & (period - 1)) == 0 ? (i & (period - 1)) : i % period;
            if (m < 0) m += period;
            const int a = m - size;
            const int mirrored = a >= 0 ? a : -(1 + a);
            return (size - 1) - mirrored;
        }
    }
    return 0;
}

/// The two texels of a linear filter along one axis: i0 = wrap(i), i1 = wrap(i + 1), with the
/// second derived from the first where the mode allows (one division at most).
inline void wrapPair(Wrap mode, int i, int size, int& i0, int& i1) {
    if (mode == Wrap::Repeat) {
        i0 = wrapAxis(mode, i, size);
        i1 = i0 + 1 == size ? 0 : i0 + 1;
    } else {
        i0 = wrapAxis(mode, i, size);
        i1 = wrapAxis(mode, i + 1, size);
    }
}

inline bool isBorder(int i) { return i < 0; }

/// Texel (i, j) decoded, or the border colour. Linear textures convert all four channels at
/// once where SSE2 exists (the same value / 255 as Texture::decode's table, bit for bit).
inline Vec4 fetch(const Texture& tex, const TextureLevel& level, const Sampler& s, int i, int j) {
    if (isBorder(i) || isBorder(j)) return s.borderColor;
    const Rgba8 c = level.at(i, j);
#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
    if (tex.colorSpace() == ColorSpace::Linear) {
        const __m128i zero = _mm_setzero_si128();
        const __m128i wide = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(int(c)), zero), zero);
        float f[4];
        _mm_storeu_ps(f, _mm_div_ps(_mm_cvtepi32_ps(wide), _mm_set1_ps(255.0f)));
        return {f[0], f[1], f[2], f[3]};
    }
#endif
    return tex.decode(c);
}

inline Vec4 mix(const Vec4& a, const Vec4& b, float t) { return a + (b - a) * t; }

/// Whether the magnification filter is linear (a mipmap value counts by its within-level part).
inline bool isLinearWithin(Filter f) {
    return f == Filter::Linear || f == Filter::LinearMipmapNearest || f == Filter::LinearMipmapLinear;
}

inline float applyBiasAndClamp(const Sampler& s, float lambdaBase) {
    float lambda = lambdaBase + s.lodBias;
    if (std::isnan(lambda)) lambda = 0.0f;
    return std::clamp(lambda, s.minLod, s.maxLod);
}

/// One isotropic filtered sample at a final lambda (bias and clamp applied).
Vec4 sampleAtLod(const Texture& tex, const Sampler& s, Vec2 uv, float lambda) {
    if (lambda <= 0.0f) return sampleLevel(tex, s, uv, 0, isLinearWithin(s.magFilter));
    const int q = std::max(0, std::min(tex.levelCount() - 1, s.maxLevel));  // the last level used
    switch (s.minFilter) {
        case Filter::Nearest: return sampleLevel(tex, s, uv, 0, false);
        case Filter::Linear: return sampleLevel(tex, s, uv, 0, true);
        case Filter::NearestMipmapNearest:
        case Filter::LinearMipmapNearest: {
            // d = 0 for lambda <= 1/2, else ceil(lambda + 1/2) - 1 (round half down), up to q.
            const int d = lambda <= 0.5f ? 0 : std::min(q, int(std::ceil(lambda + 0.5f)) - 1);
            return sampleLevel(tex, s, uv, d, s.minFilter == Filter::LinearMipmapNearest);
        }
        case Filter::NearestMipmapLinear:
        case Filter::LinearMipmapLinear: {
            // d1 = floor(lambda), d2 = d1 + 1, blended by frac(lambda); level q alone past it.
            const bool linear = s.minFilter == Filter::LinearMipmapLinear;
            if (lambda >= float(q)) return sampleLevel(tex, s, uv, q, linear);
            const int d1 = int(std::floor(lambda));
            const float f = lambda - float(d1);
            const Vec4 t1 = sampleLevel(tex, s, uv, d1, linear);
            if (f == 0.0f) return t1;
            return mix(t1, sampleLevel(tex, s, uv, d1 + 1, linear), f);
        }
    }
    return {1, 1, 1, 1};
}

}  // namespace

int wrapIndex(Wrap mode, int i, int size) { return wrapAxis(mode, i, size); }

Vec4 sampleLevel(const Texture& tex, const Sampler& s, Vec2 uv, int k, bool linear) {
    if (tex.empty()) return {1, 1, 1, 1};
    const TextureLevel& level = tex.level(k);
    const int w = level.width, h = level.height;
    // Texel space: u = s * width, v = t * height.
    const float u = tame(uv.x * float(w)), v = tame(uv.y * float(h));
    if (!linear) {
        // GL_NEAREST: the texel containing (u, v): i = wrap(floor(u)), j = wrap(floor(v)).
        return fetch(tex, level, s, wrapAxis(s.wrapS, ifloor(u), w), wrapAxis(s.wrapT, ifloor(v), h));
    }
    // GL_LINEAR: i0 = wrap(floor(u - 1/2)), i1 = wrap(floor(u - 1/2) + 1), alpha = frac(u - 1/2).
    const float uc = u - 0.5f, vc = v - 0.5f;
    const int iu = ifloor(uc), iv = ifloor(vc);
    const float alpha = uc - float(iu), beta = vc - float(iv);
    int i0, i1, j0, j1;
    wrapPair(s.wrapS, iu, w, i0, i1);
    wrapPair(s.wrapT, iv, h, j0, j1);
    const Vec4 bottom = mix(fetch(tex, level, s, i0, j0), fetch(tex, level, s, i1, j0), alpha);
    const Vec4 top = mix(fetch(tex, level, s, i0, j1), fetch(tex, level, s, i1, j1), alpha);
    return mix(bottom, top, beta);
}

float fastLog2(float x) {
    if (!(x > 0.0f)) return x == 0.0f ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
    int e = 0;
    const float f = std::frexp(x, &e);  // x = f 2^e, f in [1/2, 1)
    return float(e - 1) + (2.0f * f - 1.0f);
}

float lodFromDerivatives(const Texture& tex, Vec2 dx, Vec2 dy, LodMode mode) {
    const float w = float(tex.width()), h = float(tex.height());
    if (mode == LodMode::Exact) {
        // rho = max(sqrt((du/dx)^2 + (dv/dx)^2), sqrt((du/dy)^2 + (dv/dy)^2)); log2 of rho^2,
        // halved, saves the square roots.
        const float ux = dx.x * w, vx = dx.y * h, uy = dy.x * w, vy = dy.y * h;
        float rho2 = std::max(ux * ux + vx * vx, uy * uy + vy * vy);
        if (!std::isfinite(rho2)) rho2 = 0.0f;  // as llvmpipe: a broken derivative magnifies
        return 0.5f * std::log2(rho2);          // log2(0) = -inf: magnification
    }
    // llvmpipe: the same squared lengths, through the piecewise-linear log2 (measured against
    // OSMesa on perspective views, where the derivative vectors are not axis-aligned:
    // tests/reference/texture_differential_test.cpp).
    const float ux = dx.x * w, vx = dx.y * h, uy = dy.x * w, vy = dy.y * h;
    float rho2 = std::max(ux * ux + vx * vx, uy * uy + vy * vy);
    if (!std::isfinite(rho2)) rho2 = 0.0f;
    return 0.5f * fastLog2(rho2);
}

Vec4 sampleLod(const Texture& tex, const Sampler& s, Vec2 uv, float lambdaBase) {
    if (tex.empty()) return {1, 1, 1, 1};
    return sampleAtLod(tex, s, uv, applyBiasAndClamp(s, lambdaBase));
}

Vec4 sample(const Texture& tex, const Sampler& s, Vec2 uv, Vec2 dx, Vec2 dy) {
    if (tex.empty()) return {1, 1, 1, 1};
    if (s.maxAnisotropy > 1.0f) {
        // EXT_texture_filter_anisotropic: Px, Py the footprint's axes in texels; N probes along
        // the longer one, each filtered at the level of Pmax / N. The probe count is limited so
        // that probes are at least one texel apart (N <= Pmax / max(Pmin, 1)).
        const float w = float(tex.width()), h = float(tex.height());
        const float px = std::sqrt(dx.x * dx.x * w * w + dx.y * dx.y * h * h);
        const float py = std::sqrt(dy.x * dy.x * w * w + dy.y * dy.y * h * h);
        const float pmax = std::max(px, py), pmin = std::min(px, py);
        if (std::isfinite(pmax) && pmax > 1.0f) {
            const float ratio = pmax / std::max(pmin, 1.0f);
            const int n = int(std::min(std::ceil(ratio), std::floor(s.maxAnisotropy)));
            if (n > 1) {
                const Vec2 major = px >= py ? dx : dy;
                const float lambda = applyBiasAndClamp(s, std::log2(pmax / float(n)));
                Vec4 sum{0, 0, 0, 0};
                for (int k = 0; k < n; ++k) {
                    const float offset = (float(k) + 0.5f) / float(n) - 0.5f;  // in (-1/2, 1/2)
                    sum += sampleAtLod(tex, s, uv + major * offset, lambda);
                }
                return sum * (1.0f / float(n));
            }
        }
    }
    return sampleAtLod(tex, s, uv, applyBiasAndClamp(s, lodFromDerivatives(tex, dx, dy, s.lodMode)));
}

}  // namespace prism

// ---- 8 lanes at a time (LaneSampler) -------------------------------------------------------------
//
// Every lane does what sample() -> sampleAtLod() -> sampleLevel() does for its point, operation
// for operation (IEEE float operations per lane, no FMA: the target does not enable it), so the
// bits are the same. Integer steps (floor, wrap, texel index) are exact, so their vector form
// only has to give the same integers.

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(PRISM_NO_SIMD)
#define PRISM_TEXTURE_AVX2 1
#include <immintrin.h>
#endif

namespace prism {

LaneSampler::LaneSampler(const Texture& tex, const Sampler& s) : tex_(&tex), sampler_(&s) {
#ifdef PRISM_TEXTURE_AVX2
    const int n = tex.levelCount();
    supported_ = simdPathAvailable(SimdPath::Avx2) && !tex.empty() && n <= kMaxLevels &&
                 tex.colorSpace() == ColorSpace::Linear && !(s.maxAnisotropy > 1.0f) &&
                 std::fabs(s.minLod) <= 1.0e6f && std::fabs(s.maxLod) <= 1.0e6f && std::isfinite(s.lodBias);
    if (!supported_) return;
    lastLevel_ = std::max(0, std::min(n - 1, s.maxLevel));
    base_ = tex.level(0).texels.data();
    trilinearPow2_ = s.magFilter == Filter::Linear && s.minFilter == Filter::LinearMipmapLinear &&
                     s.wrapS == Wrap::Repeat && s.wrapT == Wrap::Repeat;
    for (int k = 0; k < n; ++k) {
        const TextureLevel& l = tex.level(k);
        offset_[k] = std::int64_t(reinterpret_cast<std::uintptr_t>(l.texels.data()) -
                                  reinterpret_cast<std::uintptr_t>(base_));
        width_[k] = l.width;
        height_[k] = l.height;
        fwidth_[k] = float(l.width);
        fheight_[k] = float(l.height);
        if ((l.width & (l.width - 1)) != 0 || (l.height & (l.height - 1)) != 0) trilinearPow2_ = false;
    }
#else
    (void)tex;
    (void)s;
#endif
}

#ifdef PRISM_TEXTURE_AVX2
namespace {

#define PRISM_AVX2 __attribute__((target("avx2"), always_inline)) inline

/// The 4 channels of 8 texels, as floats.
struct Texels8 {
    __m256 c[4];
};

/// tame() per lane: NaN and below -1e9 -> -1e9, above 1e9 -> 1e9.
PRISM_AVX2 __m256 tame8(__m256 u) {
    const __m256 lo = _mm256_set1_ps(-1.0e9f), hi = _mm256_set1_ps(1.0e9f);
    u = _mm256_blendv_ps(lo, u, _mm256_cmp_ps(u, lo, _CMP_GE_OQ));  // !(u >= lo) -> lo
    return _mm256_blendv_ps(u, hi, _mm256_cmp_ps(u, hi, _CMP_GT_OQ));
}

/// ifloor() per lane: truncate, then one down where that rounded up.
PRISM_AVX2 __m256i ifloor8(__m256 u) {
    const __m256i i = _mm256_cvttps_epi32(u);
    const __m256i up = _mm256_castps_si256(_mm256_cmp_ps(_mm256_cvtepi32_ps(i), u, _CMP_GT_OQ));
    return _mm256_add_epi32(i, up);  // up is -1 where float(i) > u
}

/// The non-negative i mod size, lane by lane (integer division has no vector form).
PRISM_AVX2 __m256i modLanes(__m256i i, __m256i size) {
    alignas(32) std::int32_t a[8], b[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(a), i);
    _mm256_store_si256(reinterpret_cast<__m256i*>(b), size);
    for (int k = 0; k < 8; ++k) {
        const int r = a[k] % b[k];
        a[k] = r < 0 ? r + b[k] : r;
    }
    return _mm256_load_si256(reinterpret_cast<const __m256i*>(a));
}

/// Whether every lane's size is a power of two.
PRISM_AVX2 bool allPow2(__m256i size) {
    const __m256i z = _mm256_and_si256(size, _mm256_sub_epi32(size, _mm256_set1_epi32(1)));
    return _mm256_testz_si256(z, z);
}

/// wrapAxis() per lane.
PRISM_AVX2 __m256i wrap8(Wrap mode, __m256i i, __m256i size) {
    const __m256i one = _mm256_set1_epi32(1);
    switch (mode) {
        case Wrap::Repeat:
            if (allPow2(size)) return _mm256_and_si256(i, _mm256_sub_epi32(size, one));
            return modLanes(i, size);
        case Wrap::ClampToEdge:
            return _mm256_min_epi32(_mm256_max_epi32(i, _mm256_setzero_si256()), _mm256_sub_epi32(size, one));
        case Wrap::ClampToBorder: {
            const __m256i in = _mm256_andnot_si256(_mm256_cmpgt_epi32(_mm256_setzero_si256(), i), _mm256_cmpgt_epi32(size, i));
            return _mm256_or_si256(_mm256_and_si256(in, i), _mm256_andnot_si256(in, _mm256_set1_epi32(-1)));
        }
        case Wrap::MirroredRepeat: {
            const __m256i period = _mm256_add_epi32(size, size);
            __m256i m = allPow2(period) ? _mm256_and_si256(i, _mm256_sub_epi32(period, one)) : modLanes(i, period);
            const __m256i a = _mm256_sub_epi32(m, size);
            const __m256i neg = _mm256_cmpgt_epi32(_mm256_setzero_si256(), a);
            const __m256i mirrored = _mm256_blendv_epi8(a, _mm256_sub_epi32(_mm256_setzero_si256(), _mm256_add_epi32(one, a)), neg);
            return _mm256_sub_epi32(_mm256_sub_epi32(size, one), mirrored);
        }
    }
    return _mm256_setzero_si256();
}

/// wrapPair() per lane: i0 = wrap(i), i1 = wrap(i + 1) (Repeat: i0 + 1, or 0 at the end).
PRISM_AVX2 void wrapPair8(Wrap mode, __m256i i, __m256i size, __m256i& i0, __m256i& i1) {
    i0 = wrap8(mode, i, size);
    if (mode == Wrap::Repeat) {
        const __m256i next = _mm256_add_epi32(i0, _mm256_set1_epi32(1));
        i1 = _mm256_andnot_si256(_mm256_cmpeq_epi32(next, size), next);
    } else {
        i1 = wrap8(mode, _mm256_add_epi32(i, _mm256_set1_epi32(1)), size);
    }
}

/// a + (b - a) * t per channel (mix()).
template <int channels>
PRISM_AVX2 Texels8 mix8(const Texels8& a, const Texels8& b, __m256 t) {
    Texels8 r;
    for (int c = 0; c < channels; ++c) r.c[c] = _mm256_add_ps(a.c[c], _mm256_mul_ps(_mm256_sub_ps(b.c[c], a.c[c]), t));
    return r;
}

/// What one mip level of each lane needs: its texel rows (level offsets in bytes from level 0,
/// as int64 for the two 4-lane gathers) and its size.
struct Level8 {
    __m256i offLo, offHi;  ///< byte offsets of the lanes' levels (lanes 0-3, 4-7)
    __m256i w, h;
    __m256 fw, fh;
    bool uniform;         ///< every lane at the same level, whose byte offset is `offset`
    std::int64_t offset;
};

PRISM_AVX2 Level8 level8(const std::int64_t* offset, const std::int32_t* width, const std::int32_t* height,
                         const float* fwidth, const float* fheight, __m256i level) {
    Level8 l;
    const int k = _mm256_cvtsi256_si32(level);
    l.uniform = _mm256_movemask_epi8(_mm256_cmpeq_epi32(level, _mm256_set1_epi32(k))) == -1;
    if (l.uniform) {
        // All lanes at one level (the common case): its constants, and 32-bit texel indices.
        l.offLo = l.offHi = _mm256_set1_epi64x(offset[k]);
        l.w = _mm256_set1_epi32(width[k]);
        l.h = _mm256_set1_epi32(height[k]);
        l.fw = _mm256_set1_ps(fwidth[k]);
        l.fh = _mm256_set1_ps(fheight[k]);
        l.offset = offset[k];
        return l;
    }
    l.offLo = _mm256_i32gather_epi64(reinterpret_cast<const long long*>(offset), _mm256_castsi256_si128(level), 8);
    l.offHi = _mm256_i32gather_epi64(reinterpret_cast<const long long*>(offset), _mm256_extracti128_si256(level, 1), 8);
    l.w = _mm256_i32gather_epi32(width, level, 4);
    l.h = _mm256_i32gather_epi32(height, level, 4);
    l.fw = _mm256_i32gather_ps(fwidth, level, 4);
    l.fh = _mm256_i32gather_ps(fheight, level, 4);
    return l;
}

/// The packed texels (i, j) of the lanes' levels, with the lanes where i or j is -1 (a border
/// texel: border = true, the sampler may produce it; texel 0 is read there instead).
struct Packed8 {
    __m256i texel, outside;
};

PRISM_AVX2 Packed8 gather8(const Rgba8* base, const Level8& l, __m256i i, __m256i j, bool border) {
    Packed8 p;
    p.outside = _mm256_setzero_si256();
    if (border) {
        p.outside = _mm256_or_si256(_mm256_cmpgt_epi32(_mm256_setzero_si256(), i), _mm256_cmpgt_epi32(_mm256_setzero_si256(), j));
        i = _mm256_andnot_si256(p.outside, i);
        j = _mm256_andnot_si256(p.outside, j);
    }
    const __m256i index = _mm256_add_epi32(_mm256_mullo_epi32(j, l.w), i);
    if (l.uniform) {
        const int* texels = reinterpret_cast<const int*>(reinterpret_cast<const char*>(base) + l.offset);
        p.texel = _mm256_i32gather_epi32(texels, index, 4);
        return p;
    }
    const __m256i lo = _mm256_add_epi64(l.offLo, _mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm256_castsi256_si128(index)), 2));
    const __m256i hi = _mm256_add_epi64(l.offHi, _mm256_slli_epi64(_mm256_cvtepi32_epi64(_mm256_extracti128_si256(index, 1)), 2));
    const int* b = reinterpret_cast<const int*>(base);
    p.texel = _mm256_set_m128i(_mm256_i64gather_epi32(b, hi, 1), _mm256_i64gather_epi32(b, lo, 1));
    return p;
}

/// fetch()'s channel c of gathered texels: value / 255, or the border colour's.
PRISM_AVX2 __m256 channel8(const Packed8& p, int c, const Sampler& s, bool border) {
    const __m256 v = _mm256_div_ps(_mm256_cvtepi32_ps(_mm256_and_si256(_mm256_srli_epi32(p.texel, 8 * c), _mm256_set1_epi32(0xff))),
                                   _mm256_set1_ps(255.0f));
    if (!border) return v;
    const float bc[4] = {s.borderColor.x, s.borderColor.y, s.borderColor.z, s.borderColor.w};
    return _mm256_blendv_ps(v, _mm256_set1_ps(bc[c]), _mm256_castsi256_ps(p.outside));
}

/// sampleLevel() per lane at the lanes' levels; `linear` selects bilinear per lane. The
/// bilinear blend goes channel by channel (each channel's operations are those of mix() on
/// Vec4, in its order), so only the four packed texels stay live.
template <int channels>
PRISM_AVX2 Texels8 sampleLevel8(const Rgba8* base, const Level8& l, __m256 s, __m256 t, __m256 linear,
                                const Sampler& sm) {
    const __m256 u = tame8(_mm256_mul_ps(s, l.fw)), v = tame8(_mm256_mul_ps(t, l.fh));
    const bool border = sm.wrapS == Wrap::ClampToBorder || sm.wrapT == Wrap::ClampToBorder;
    const int lin = _mm256_movemask_ps(linear);
    Texels8 nearest{}, bilinear{};
    if (lin != 0xff) {
        const Packed8 p = gather8(base, l, wrap8(sm.wrapS, ifloor8(u), l.w), wrap8(sm.wrapT, ifloor8(v), l.h), border);
        for (int c = 0; c < channels; ++c) nearest.c[c] = channel8(p, c, sm, border);
    }
    if (lin == 0) return nearest;
    const __m256 half = _mm256_set1_ps(0.5f);
    const __m256 uc = _mm256_sub_ps(u, half), vc = _mm256_sub_ps(v, half);
    const __m256i iu = ifloor8(uc), iv = ifloor8(vc);
    const __m256 alpha = _mm256_sub_ps(uc, _mm256_cvtepi32_ps(iu)), beta = _mm256_sub_ps(vc, _mm256_cvtepi32_ps(iv));
    __m256i i0, i1, j0, j1;
    wrapPair8(sm.wrapS, iu, l.w, i0, i1);
    wrapPair8(sm.wrapT, iv, l.h, j0, j1);
    const Packed8 p00 = gather8(base, l, i0, j0, border), p10 = gather8(base, l, i1, j0, border);
    const Packed8 p01 = gather8(base, l, i0, j1, border), p11 = gather8(base, l, i1, j1, border);
    for (int c = 0; c < channels; ++c) {
        // bottom = mix(t00, t10, alpha), top = mix(t01, t11, alpha), mix(bottom, top, beta).
        const __m256 a = channel8(p00, c, sm, border), b = channel8(p10, c, sm, border);
        const __m256 bottom = _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), alpha));
        const __m256 a1 = channel8(p01, c, sm, border), b1 = channel8(p11, c, sm, border);
        const __m256 top = _mm256_add_ps(a1, _mm256_mul_ps(_mm256_sub_ps(b1, a1), alpha));
        bilinear.c[c] = _mm256_add_ps(bottom, _mm256_mul_ps(_mm256_sub_ps(top, bottom), beta));
    }
    if (lin == 0xff) return bilinear;
    for (int c = 0; c < channels; ++c) bilinear.c[c] = _mm256_blendv_ps(nearest.c[c], bilinear.c[c], linear);
    return bilinear;
}

/// Channel c of packed texels / 255 (fetch()'s value); the byte taken out with one operation
/// (a mask, a byte shuffle, a shift).
PRISM_AVX2 __m256 byteChannel(__m256i p, int c, __m256i byte, __m256 k255) {
    __m256i v;
    if (c == 0) {
        v = _mm256_and_si256(p, byte);
    } else if (c == 3) {
        v = _mm256_srli_epi32(p, 24);
    } else {
        const char z = char(0x80), b = char(c);  // byte c of each 32-bit texel, zeros above it
        v = _mm256_shuffle_epi8(p, _mm256_setr_epi8(b, z, z, z, char(b + 4), z, z, z, char(b + 8), z, z, z, char(b + 12), z,
                                                    z, z, b, z, z, z, char(b + 4), z, z, z, char(b + 8), z, z, z,
                                                    char(b + 12), z, z, z));
    }
    return _mm256_div_ps(_mm256_cvtepi32_ps(v), k255);
}

/// sampleLevel8 for bilinear lanes all at one level of power-of-two size under GL_REPEAT on both
/// axes (sampleLevel's operations; the wrap is a mask, wrapPair's i1 = i0 + 1 or 0 the masked
/// i0 + 1): few live registers, no nearest or border lanes.
template <int channels>
PRISM_AVX2 Texels8 bilinearPow2(const Rgba8* base, std::int64_t offset, int w, int h, float fw, float fh, __m256 s,
                                __m256 t) {
    const __m256 half = _mm256_set1_ps(0.5f);
    const __m256 uc = _mm256_sub_ps(tame8(_mm256_mul_ps(s, _mm256_set1_ps(fw))), half);
    const __m256 vc = _mm256_sub_ps(tame8(_mm256_mul_ps(t, _mm256_set1_ps(fh))), half);
    const __m256i iu = ifloor8(uc), iv = ifloor8(vc);
    const __m256 alpha = _mm256_sub_ps(uc, _mm256_cvtepi32_ps(iu)), beta = _mm256_sub_ps(vc, _mm256_cvtepi32_ps(iv));
    const __m256i one = _mm256_set1_epi32(1), mw = _mm256_set1_epi32(w - 1), mh = _mm256_set1_epi32(h - 1);
    const __m256i i0 = _mm256_and_si256(iu, mw), i1 = _mm256_and_si256(_mm256_add_epi32(i0, one), mw);
    const __m256i j0 = _mm256_and_si256(iv, mh), j1 = _mm256_and_si256(_mm256_add_epi32(j0, one), mh);
    const __m256i r0 = _mm256_mullo_epi32(j0, _mm256_set1_epi32(w)), r1 = _mm256_mullo_epi32(j1, _mm256_set1_epi32(w));
    const int* texels = reinterpret_cast<const int*>(reinterpret_cast<const char*>(base) + offset);
    const __m256i p00 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(r0, i0), 4);
    const __m256i p10 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(r0, i1), 4);
    const __m256i p01 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(r1, i0), 4);
    const __m256i p11 = _mm256_i32gather_epi32(texels, _mm256_add_epi32(r1, i1), 4);
    const __m256i byte = _mm256_set1_epi32(0xff);
    const __m256 k255 = _mm256_set1_ps(255.0f);
    Texels8 r;
    for (int c = 0; c < channels; ++c) {
        const __m256 a = byteChannel(p00, c, byte, k255), b = byteChannel(p10, c, byte, k255);
        const __m256 bottom = _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), alpha));
        const __m256 a1 = byteChannel(p01, c, byte, k255), b1 = byteChannel(p11, c, byte, k255);
        const __m256 top = _mm256_add_ps(a1, _mm256_mul_ps(_mm256_sub_ps(b1, a1), alpha));
        r.c[c] = _mm256_add_ps(bottom, _mm256_mul_ps(_mm256_sub_ps(top, bottom), beta));
    }
    return r;
}

/// sampleLevels8 on trilinearPow2 lanes all at level k first: level k, blended with level k + 1
/// by frac in the lanes of `two`.
template <int channels>
PRISM_AVX2 void trilinearPow2Levels(const Rgba8* base, const std::int64_t* offset, const std::int32_t* width,
                                    const std::int32_t* height, const float* fwidth, const float* fheight, int k,
                                    __m256 s, __m256 t, __m256 two, __m256 frac, float rgba[4][8]) {
    Texels8 r = bilinearPow2<channels>(base, offset[k], width[k], height[k], fwidth[k], fheight[k], s, t);
    if (_mm256_movemask_ps(two) != 0) {
        const Texels8 b = bilinearPow2<channels>(base, offset[k + 1], width[k + 1], height[k + 1], fwidth[k + 1],
                                                 fheight[k + 1], s, t);
        for (int c = 0; c < channels; ++c)
            r.c[c] = _mm256_blendv_ps(r.c[c], _mm256_add_ps(r.c[c], _mm256_mul_ps(_mm256_sub_ps(b.c[c], r.c[c]), frac)), two);
    }
    for (int c = 0; c < channels; ++c) _mm256_storeu_ps(rgba[c], r.c[c]);
}

/// The lanes' level (and, where `two` and lb, the next level, blended by frac: sampleAtLod's
/// last step), stored to rgba.
template <int channels>
__attribute__((target("avx2"))) void sampleLevels8(const Rgba8* base, const Level8& la, const Level8* lb, __m256 s,
                                                   __m256 t, __m256 linear, __m256 two, __m256 frac, const Sampler& sm,
                                                   float rgba[4][8]) {
    Texels8 r = sampleLevel8<channels>(base, la, s, t, linear, sm);
    if (lb) {
        const Texels8 m = mix8<channels>(r, sampleLevel8<channels>(base, *lb, s, t, linear, sm), frac);
        for (int c = 0; c < channels; ++c) r.c[c] = _mm256_blendv_ps(r.c[c], m.c[c], two);
    }
    for (int c = 0; c < channels; ++c) _mm256_storeu_ps(rgba[c], r.c[c]);
}

#undef PRISM_AVX2

}  // namespace

__attribute__((target("avx2"))) void LaneSampler::sample8(const float* s8, const float* t8, const float* dsdx,
                                                          const float* dtdx, const float* dsdy, const float* dtdy,
                                                          float rgba[4][8], bool wantAlpha) const {
    const Sampler& sm = *sampler_;
    // lodFromDerivatives: rho^2 on level 0, then log2 as the LodMode says, halved.
    const __m256 w0 = _mm256_set1_ps(float(tex_->width())), h0 = _mm256_set1_ps(float(tex_->height()));
    const __m256 ux = _mm256_mul_ps(_mm256_loadu_ps(dsdx), w0), vx = _mm256_mul_ps(_mm256_loadu_ps(dtdx), h0);
    const __m256 uy = _mm256_mul_ps(_mm256_loadu_ps(dsdy), w0), vy = _mm256_mul_ps(_mm256_loadu_ps(dtdy), h0);
    const __m256 a = _mm256_add_ps(_mm256_mul_ps(ux, ux), _mm256_mul_ps(vx, vx));
    const __m256 b = _mm256_add_ps(_mm256_mul_ps(uy, uy), _mm256_mul_ps(vy, vy));
    __m256 rho2 = _mm256_blendv_ps(a, b, _mm256_cmp_ps(a, b, _CMP_LT_OQ));  // std::max(a, b)
    const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
    const __m256 finite = _mm256_cmp_ps(_mm256_and_ps(rho2, absMask), _mm256_set1_ps(std::numeric_limits<float>::max()), _CMP_LE_OQ);
    rho2 = _mm256_and_ps(rho2, finite);  // not finite -> 0
    __m256 lambda;
    if (sm.lodMode == LodMode::Exact) {
        alignas(32) float r[8];
        _mm256_store_ps(r, rho2);
        for (float& x : r) x = 0.5f * std::log2(x);
        lambda = _mm256_load_ps(r);
    } else {
        // fastLog2 of a normal x = m 2^E: float(E) + (2 f - 1) with f = m / 2 (frexp's fraction).
        // 0 gives -infinity; a denormal goes through the scalar function.
        const __m256i bits = _mm256_castps_si256(rho2);
        const __m256i e = _mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127));
        const __m256 f = _mm256_castsi256_ps(_mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f000000)));
        __m256 l2 = _mm256_add_ps(_mm256_cvtepi32_ps(e), _mm256_sub_ps(_mm256_mul_ps(_mm256_set1_ps(2.0f), f), _mm256_set1_ps(1.0f)));
        const __m256 zero = _mm256_setzero_ps();
        l2 = _mm256_blendv_ps(l2, _mm256_set1_ps(-std::numeric_limits<float>::infinity()), _mm256_cmp_ps(rho2, zero, _CMP_EQ_OQ));
        const __m256 tiny = _mm256_and_ps(_mm256_cmp_ps(rho2, zero, _CMP_GT_OQ),
                                          _mm256_cmp_ps(rho2, _mm256_set1_ps(std::numeric_limits<float>::min()), _CMP_LT_OQ));
        if (_mm256_movemask_ps(tiny)) {
            alignas(32) float r[8], x[8];
            _mm256_store_ps(r, l2);
            _mm256_store_ps(x, rho2);
            const int m = _mm256_movemask_ps(tiny);
            for (int k = 0; k < 8; ++k)
                if (m & (1 << k)) r[k] = fastLog2(x[k]);
            l2 = _mm256_load_ps(r);
        }
        lambda = _mm256_mul_ps(_mm256_set1_ps(0.5f), l2);
    }
    // applyBiasAndClamp: + bias, NaN -> 0, std::clamp(lambda, minLod, maxLod).
    lambda = _mm256_add_ps(lambda, _mm256_set1_ps(sm.lodBias));
    lambda = _mm256_and_ps(lambda, _mm256_cmp_ps(lambda, lambda, _CMP_ORD_Q));
    const __m256 minLod = _mm256_set1_ps(sm.minLod), maxLod = _mm256_set1_ps(sm.maxLod);
    lambda = _mm256_blendv_ps(_mm256_blendv_ps(lambda, maxLod, _mm256_cmp_ps(maxLod, lambda, _CMP_LT_OQ)), minLod,
                              _mm256_cmp_ps(lambda, minLod, _CMP_LT_OQ));

    // sampleAtLod: the level(s) of each lane, nearest or bilinear within them.
    const __m256 mag = _mm256_cmp_ps(lambda, _mm256_setzero_ps(), _CMP_LE_OQ);
    const __m256 allTrue = _mm256_castsi256_ps(_mm256_set1_epi32(-1)), allFalse = _mm256_setzero_ps();
    const __m256 magLinear = isLinearWithin(sm.magFilter) ? allTrue : allFalse;
    __m256i levelA = _mm256_setzero_si256(), levelB = _mm256_setzero_si256();
    __m256 frac = _mm256_setzero_ps(), two = allFalse, minLinear = allFalse;
    const int q = lastLevel_;
    switch (sm.minFilter) {
        case Filter::Nearest: break;
        case Filter::Linear: minLinear = allTrue; break;
        case Filter::NearestMipmapNearest:
        case Filter::LinearMipmapNearest: {
            // d = 0 for lambda <= 1/2, else min(q, int(ceil(lambda + 1/2)) - 1).
            const __m256i d = _mm256_min_epi32(
                _mm256_set1_epi32(q),
                _mm256_sub_epi32(_mm256_cvttps_epi32(_mm256_ceil_ps(_mm256_add_ps(lambda, _mm256_set1_ps(0.5f)))), _mm256_set1_epi32(1)));
            const __m256 low = _mm256_cmp_ps(lambda, _mm256_set1_ps(0.5f), _CMP_LE_OQ);
            levelA = _mm256_andnot_si256(_mm256_castps_si256(low), d);
            if (sm.minFilter == Filter::LinearMipmapNearest) minLinear = allTrue;
            break;
        }
        case Filter::NearestMipmapLinear:
        case Filter::LinearMipmapLinear: {
            // lambda >= q: level q alone; else d1 = floor(lambda), blended with d1 + 1 by the
            // fraction unless it is 0.
            const __m256 past = _mm256_cmp_ps(lambda, _mm256_set1_ps(float(q)), _CMP_GE_OQ);
            const __m256i d1 = _mm256_cvttps_epi32(_mm256_floor_ps(lambda));
            const __m256 f = _mm256_sub_ps(lambda, _mm256_cvtepi32_ps(d1));
            levelA = _mm256_blendv_epi8(d1, _mm256_set1_epi32(q), _mm256_castps_si256(past));
            two = _mm256_andnot_ps(past, _mm256_cmp_ps(f, _mm256_setzero_ps(), _CMP_NEQ_UQ));
            frac = f;
            if (sm.minFilter == Filter::LinearMipmapLinear) minLinear = allTrue;
            break;
        }
    }
    const __m256i magI = _mm256_castps_si256(mag);
    levelA = _mm256_andnot_si256(magI, levelA);
    two = _mm256_andnot_ps(mag, two);
    levelB = _mm256_blendv_epi8(levelA, _mm256_add_epi32(levelA, _mm256_set1_epi32(1)), _mm256_castps_si256(two));
    const __m256 linear = _mm256_blendv_ps(minLinear, magLinear, mag);

    const __m256 s = _mm256_loadu_ps(s8), t = _mm256_loadu_ps(t8);
    if (trilinearPow2_) {
        // Every lane bilinear; where all lanes start at one level k (the usual case), the lanes
        // that blend all take level k + 1 (it exists: their lambda is below q). The other lanes
        // sample it too, and keep their first value.
        const int k = _mm256_cvtsi256_si32(levelA);
        if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(levelA, _mm256_set1_epi32(k))) == -1) {
            if (wantAlpha)
                trilinearPow2Levels<4>(base_, offset_, width_, height_, fwidth_, fheight_, k, s, t, two, frac, rgba);
            else
                trilinearPow2Levels<3>(base_, offset_, width_, height_, fwidth_, fheight_, k, s, t, two, frac, rgba);
            return;
        }
    }
    const Level8 la = level8(offset_, width_, height_, fwidth_, fheight_, levelA);
    Level8 lb{};
    const bool second = _mm256_movemask_ps(two) != 0;
    if (second) lb = level8(offset_, width_, height_, fwidth_, fheight_, levelB);
    if (wantAlpha)
        sampleLevels8<4>(base_, la, second ? &lb : nullptr, s, t, linear, two, frac, sm, rgba);
    else
        sampleLevels8<3>(base_, la, second ? &lb : nullptr, s, t, linear, two, frac, sm, rgba);
}
#else
void LaneSampler::sample8(const float*, const float*, const float*, const float*, const float*, const float*,
                          float[4][8], bool) const {}
#endif

}  // namespace prism
