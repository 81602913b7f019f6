// prism/shading/texenv.h -- the texture environment: how a texel combines with a surface's
// colour (glTexEnv GL_TEXTURE_ENV_MODE), in two places:
//
//  * applyTextureToLitColor: OpenGL's way and the one both renderers use by default. Fixed-
//    function GL lights first (per vertex or per fragment) and applies the texture AFTER lighting,
//    to the fragment's primary colour; with GL_SEPARATE_SPECULAR_COLOR the specular (secondary)
//    colour is added after texturing, otherwise it is part of the primary colour and is textured
//    too. This is what matches OSMesa.
//  * applyTexture: the texel edits the material BEFORE lighting (MODULATE scales ambient and
//    diffuse; specular and emission untouched). Not what GL does; offered for the "texture is
//    the diffuse albedo" look (white highlights on a dark texture), used only when asked for.
#pragma once

#include <span>

#include "prism/shading/illumination.h"
#include "prism/shading/texture.h"

namespace prism {

/// The GL texture function (OpenGL 2.1 table 3.22, RGBA texture; an RGB image is RGBA with
/// At = 1). Cf/Af: the incoming fragment colour, Ct/At: the texel, Cc: GL_TEXTURE_ENV_COLOR.
///   Modulate: C = Cf Ct,                  A = Af At
///   Replace:  C = Ct,                     A = At
///   Decal:    C = Cf (1 - At) + Ct At,    A = Af
///   Blend:    C = Cf (1 - Ct) + Cc Ct,    A = Af At
///   Add:      C = min(1, Cf + Ct),        A = Af At
Vec4 texEnvCombine(const Vec4& fragment, const Vec4& texel, TexEnv mode, const Vec4& envColor = {0, 0, 0, 0});

/// The GL-exact path: the textured colour of a lit fragment (opaque). `litPrimary` is the
/// clamped lighting result: blinnPhong(...) as is with GL's default GL_SINGLE_COLOR, or the
/// primary part from litSeparateSpecular() with GL_SEPARATE_SPECULAR_COLOR (then add its
/// secondary part to the result and clamp).
Vec3 applyTextureToLitColor(const Vec3& litPrimary, const Vec4& texel, TexEnv mode,
                            const Vec3& envColor = {0, 0, 0});

/// The pre-lighting path (see above): Modulate: ka *= Ct, kd *= Ct; Replace: ka = kd = Ct;
/// Decal: ka, kd = mix(k, Ct, At); Blend: k = k (1 - Ct) + Cc Ct; Add: k = min(1, k + Ct), all on
/// ambient and diffuse only. Specular, emission and shininess are never touched.
SurfaceColors applyTexture(SurfaceColors colors, const Vec4& texel, TexEnv mode, const Vec3& envColor = {0, 0, 0});

/// The lit colour split as GL_SEPARATE_SPECULAR_COLOR splits it: primary = clamp(emission +
/// ambient + diffuse terms), secondary = clamp(specular terms), each computed by blinnPhong (so
/// the lighting rules are the shared ones). The final GL colour is
/// clamp(applyTextureToLitColor(primary, ...) + secondary).
struct LitColors {
    Vec3 primary, secondary;
};
LitColors litSeparateSpecular(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                              std::span<const Light> lights, const LightModel& model,
                              std::span<const bool> shadowed = {});

}  // namespace prism
