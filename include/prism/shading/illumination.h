// prism/shading/illumination.h -- THE illumination function, shared by the rasterizer
// (per vertex for Gouraud, per fragment for Phong, per face for flat) and the ray caster (per
// hit), so both renderers give the same colour for the same surface point.
//
// The model is written once, as a template over the scalar type (blinnPhongOf<F>): F = float is
// prism::blinnPhong; the rasterizer's 8-pixel row kernel instantiates it with an 8-lane float
// (src/raster/lanes8.h). Every lane runs the same IEEE operations in the same order as the float
// instantiation (add, multiply, divide, sqrt are exactly rounded in both; powf is called per
// lane), so both give the same bits; where the float code branches, the lanes select.
#pragma once

#include <cmath>
#include <limits>
#include <span>

#include "prism/shading/light.h"

namespace prism {

/// The material's coefficients at one surface point, after textures are applied (a texture in
/// GL_MODULATE mode multiplies ambient and diffuse before this function runs). F: the scalar
/// type of blinnPhongOf (float, or a SIMD lane type).
template <typename F>
struct BasicSurfaceColors {
    TVec3<F> ambient, diffuse, specular, emission;
    float shininess = 0;
    static BasicSurfaceColors of(const Material& m) {
        return {TVec3<F>(m.ambient), TVec3<F>(m.diffuse), TVec3<F>(m.specular), TVec3<F>(m.emission), m.shininess};
    }
};
using SurfaceColors = BasicSurfaceColors<float>;

/// OpenGL 1.x fixed-function lighting with a local viewer:
///   c = ke + ka Ia + sum_i att_i spot_i (ka La_i + kd Ld_i max(n.l, 0) + ks Ls_i max(n.h, 0)^s)
/// with the specular term zero where n.l <= 0, att = 1 / (kc + kl d + kq d^2) for positional
/// lights (1 for directional), h = normalize(l + v), v from the point to the eye. Per RGB channel,
/// clamped to [0, 1]. `n` must be unit length and face the side being lit (two-sided lighting
/// flips it before the call). `shadowed[i]`, when given, zeroes light i's diffuse and specular
/// (the ray caster's shadow rays); the ambient term stays, as an occluded GL light's would.
/// `visibility[i]`, when given, scales light i's diffuse and specular by a fraction in [0, 1]
/// (the rasterizer's shadow maps, filtered: raster/shadow_map.h); 1 leaves the bits unchanged.
Vec3 blinnPhong(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                std::span<const Light> lights, const LightModel& model,
                std::span<const bool> shadowed = {}, std::span<const float> visibility = {});

/// The unit direction from p towards light `light` and its distance (infinity if directional).
Vec3 directionToLight(const Light& light, const Vec3& p, float* distanceOut = nullptr);

// ---- the single source of both: the model over a scalar type F ------------------------------
//
// F needs + - * / with F, construction from float, comparisons giving a mask type M, and these
// free functions (found by argument-dependent lookup for lane types): laneSqrt(F),
// lanePow(F x, float y, M active) (std::pow on the active lanes), laneSelect(M, F, F),
// laneAnd(M, M), anyLane(M), and !M. The float versions follow.

inline float laneSqrt(float x) { return std::sqrt(x); }
inline float lanePow(float x, float y, bool) { return std::pow(x, y); }
inline float laneSelect(bool m, float a, float b) { return m ? a : b; }
inline bool laneAnd(bool a, bool b) { return a && b; }
inline bool anyLane(bool m) { return m; }

namespace detail {
template <typename F, typename M>
inline TVec3<F> select3(const M& m, const TVec3<F>& a, const TVec3<F>& b) {
    return {laneSelect(m, a.x, b.x), laneSelect(m, a.y, b.y), laneSelect(m, a.z, b.z)};
}
/// std::max(x, 0.0f): (x < 0) ? 0 : x (NaN stays NaN).
template <typename F>
inline F max0(const F& x) { return laneSelect(x < F(0.0f), F(0.0f), x); }
/// std::clamp(x, 0.0f, 1.0f): x < 0 ? 0 : (1 < x ? 1 : x).
template <typename F>
inline F clampUnit(const F& x) { return laneSelect(x < F(0.0f), F(0.0f), laneSelect(F(1.0f) < x, F(1.0f), x)); }
template <typename F>
inline F length3(const TVec3<F>& v) { return laneSqrt(dot(v, v)); }
}  // namespace detail

/// directionToLight over F (see there).
template <typename F>
[[gnu::always_inline]] inline TVec3<F> directionToLightOf(const Light& light, const TVec3<F>& p, F& distance) {
    if (!light.positional()) {
        distance = F(std::numeric_limits<float>::infinity());
        return TVec3<F>(normalize(light.position.xyz()));
    }
    const TVec3<F> toLight = TVec3<F>(light.position.xyz() / light.position.w) - p;
    distance = detail::length3(toLight);
    return detail::select3(distance > F(0.0f), toLight / distance, TVec3<F>(F(0.0f)));
}

/// blinnPhong over F (see there): one light loop; lanes whose condition fails keep the value the
/// float code keeps by not executing the branch.
template <typename F>
[[gnu::always_inline]] inline TVec3<F> blinnPhongOf(const TVec3<F>& p, const TVec3<F>& n, const Vec3& eye,
                                                    const BasicSurfaceColors<F>& m, std::span<const Light> lights,
                                                    const LightModel& model, std::span<const bool> shadowed = {},
                                                    std::span<const float> visibility = {}) {
    using detail::select3;
    // Emission plus the material's ambient reflection of the global ambient light.
    TVec3<F> c = m.emission + m.ambient * TVec3<F>(model.ambient);
    const TVec3<F> toEye = TVec3<F>(eye) - p;
    const F eyeDist = detail::length3(toEye);
    const TVec3<F> v = select3(eyeDist > F(0.0f), toEye / eyeDist, TVec3<F>(F(0.0f), F(0.0f), F(1.0f)));
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& L = lights[i];
        F d;
        const TVec3<F> l = directionToLightOf(L, p, d);
        // Distance attenuation, positional lights only.
        F att = F(1.0f);
        if (L.positional())
            att = F(1.0f) / (F(L.constantAttenuation) + F(L.linearAttenuation) * d + F(L.quadraticAttenuation) * d * d);
        // Spot light: zero outside the cone, (cos angle)^exponent inside.
        if (L.spotCutoff != 180.0f) {
            const F cosAngle = dot(-l, TVec3<F>(normalize(L.spotDirection)));
            const F cosCutoff = F(std::cos(radians(L.spotCutoff)));
            const auto outside = cosAngle < cosCutoff;
            att = att * laneSelect(outside, F(0.0f), lanePow(detail::max0(cosAngle), L.spotExponent, !outside));
        }
        const auto contributes = att != F(0.0f);
        if (!anyLane(contributes)) continue;
        TVec3<F> term = m.ambient * TVec3<F>(L.ambient);
        const F nl = dot(n, l);
        const auto lit = nl > F(0.0f);
        // The fraction of the light that reaches the point (shadow maps); 1 changes nothing.
        const float vis = i < visibility.size() ? visibility[i] : 1.0f;
        auto visible = [vis](const TVec3<F>& x) { return vis == 1.0f ? x : x * F(vis); };
        if (!(i < shadowed.size() && shadowed[i]) && vis > 0.0f && anyLane(lit)) {
            term = select3(lit, term + visible(m.diffuse * TVec3<F>(L.diffuse) * nl), term);
            // The half vector between the light and the viewer.
            const TVec3<F> hsum = l + v;
            const F hlen = detail::length3(hsum);
            const auto specular = laneAnd(lit, hlen > F(0.0f));
            if (anyLane(specular)) {
                const F nh = detail::max0(dot(n, hsum / hlen));
                // 0^0 = 1 in OpenGL: shininess 0 gives the full specular colour.
                const F spec = m.shininess == 0.0f ? F(1.0f) : lanePow(nh, m.shininess, specular);
                term = select3(specular, term + visible(m.specular * TVec3<F>(L.specular) * spec), term);
            }
        }
        c = select3(contributes, c + term * att, c);
    }
    return {detail::clampUnit(c.x), detail::clampUnit(c.y), detail::clampUnit(c.z)};
}

}  // namespace prism
