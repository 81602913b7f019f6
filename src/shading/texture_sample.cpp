// Texture sampling as the OpenGL specification defines it (4.x section 8.14 "Texture
// Minification" / 8.15 "Texture Magnification"; the same rules as 2.1's 3.8.8-3.8.9):
// wrap -> texel selection -> nearest or bilinear within a level -> mip level selection from the
// level of detail -> (optionally) anisotropic probes. This is a hot path: no allocation, no
// virtual calls, one switch per axis.
#include <algorithm>
#include <cmath>
#include <limits>

#include "prism/shading/texture.h"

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
