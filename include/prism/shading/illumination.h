// prism/shading/illumination.h -- THE illumination function, shared by the rasterizer
// (per vertex for Gouraud, per fragment for Phong, per face for flat) and the ray caster (per
// hit), so both renderers give the same colour for the same surface point.
#pragma once

#include <span>

#include "prism/shading/light.h"

namespace prism {

/// The material's coefficients at one surface point, after textures are applied (a texture in
/// GL_MODULATE mode multiplies ambient and diffuse before this function runs).
struct SurfaceColors {
    Vec3 ambient, diffuse, specular, emission;
    float shininess = 0;
    static SurfaceColors of(const Material& m) { return {m.ambient, m.diffuse, m.specular, m.emission, m.shininess}; }
};

/// OpenGL 1.x fixed-function lighting with a local viewer:
///   c = ke + ka Ia + sum_i att_i spot_i (ka La_i + kd Ld_i max(n.l, 0) + ks Ls_i max(n.h, 0)^s)
/// with the specular term zero where n.l <= 0, att = 1 / (kc + kl d + kq d^2) for positional
/// lights (1 for directional), h = normalize(l + v), v from the point to the eye. Per RGB channel,
/// clamped to [0, 1]. `n` must be unit length and face the side being lit (two-sided lighting
/// flips it before the call). `shadowed[i]`, when given, zeroes light i's diffuse and specular
/// (the ray caster's shadow rays); the ambient term stays, as an occluded GL light's would.
Vec3 blinnPhong(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                std::span<const Light> lights, const LightModel& model,
                std::span<const bool> shadowed = {});

/// The unit direction from p towards light `light` and its distance (infinity if directional).
Vec3 directionToLight(const Light& light, const Vec3& p, float* distanceOut = nullptr);

}  // namespace prism
