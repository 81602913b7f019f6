// prism/shading/blend.h -- alpha blending and transparency: the formulas both renderers use.
//
// A fragment's alpha is its material's opacity (OpenGL's GL_DIFFUSE alpha, glTF's
// baseColorFactor[3], MTL `d`), combined with the texture's alpha by the texture environment
// (glTexEnv: MODULATE A = Af At, REPLACE A = At, DECAL A = Af, BLEND and ADD A = Af At). The
// material's AlphaMode (shading/light.h, glTF's alphaMode) says what alpha does:
//
//   Opaque: nothing (glTF: "the alpha value is ignored").
//   Mask:   the alpha test, glAlphaFunc(GL_GEQUAL, cutoff): alpha >= cutoff keeps the fragment,
//           drawn opaque (it writes depth); otherwise it is dropped.
//   Blend:  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) over what is behind,
//             C = alpha Cs + (1 - alpha) Cd,
//           depth tested (GL_LESS) but not written (glDepthMask(GL_FALSE)), after the opaque
//           surfaces, in the order TransparencyMode says. Fog (fog.h) is applied to Cs at the
//           fragment's own depth before it is blended, as OpenGL orders the two.
//
// The colour buffer's alpha stays 1: the image is opaque and the blend applies to RGB (as
// glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE)).
//
// Opacity is not Material::transparency, the ray caster's refraction weight (--bounces): a Blend
// surface is a thin film that lets 1 - alpha of what is behind through unrefracted (the ray
// caster: a transmission ray straight on), and a glass surface bends its refracted ray. A
// material may have both: its local colour (with its reflection and refraction) is then blended
// with alpha.
#pragma once

#include <optional>
#include <string_view>

#include "prism/image/framebuffer.h"
#include "prism/shading/light.h"
#include "prism/shading/texture.h"

namespace prism {

/// How Blend surfaces are ordered (prism render --transparency):
///   Sorted:   after the opaque ones, object by object back to front (the eye-plane depth of the
///             centre of each object's bounding box, farthest first; ties in scene order), each
///             object's triangles in their own order (what this gets wrong: docs/ALGORITHMS.md).
///   Unsorted: after the opaque ones, in scene order (order-dependent, as OpenGL draws them).
///   Oit:      weighted blended order-independent transparency (McGuire and Bavoil 2013,
///             oitWeight): every Blend fragment accumulated with a depth weight, composited once
///             over the opaque image. The result does not depend on the order (up to rounding).
enum class TransparencyMode { Sorted, Unsorted, Oit };

/// "sorted", "unsorted", "oit" (the CLI's and scene files' words).
std::optional<TransparencyMode> transparencyModeFromName(std::string_view name);
const char* transparencyModeName(TransparencyMode mode);
const char* transparencyModeNames();
/// "opaque", "mask", "blend".
std::optional<AlphaMode> alphaModeFromName(std::string_view name);
const char* alphaModeName(AlphaMode mode);
const char* alphaModeNames();

/// The fragment's alpha from the material's opacity and, when textured, the texel's alpha
/// through the texture environment (the A column of texEnvCombine); clamped to [0, 1].
float fragmentAlpha(const Material& material, const Vec4* texel = nullptr, TexEnv env = TexEnv::Modulate);

/// The alpha test of a Mask material: alpha >= alphaCutoff (a NaN alpha fails).
inline bool passesAlphaTest(const Material& m, float alpha) { return alpha >= m.alphaCutoff; }

/// glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) into an 8-bit colour: each channel
/// round(255 (alpha Cs + (1 - alpha) Cd / 255)), Cs and alpha clamped to [0, 1]; the
/// destination's alpha byte is kept.
Rgba8 blendOver(Rgba8 dst, const Vec3& src, float alpha);
/// The same in float (the ray caster's transmission and the tests' references).
Vec3 blendOver(const Vec3& dst, const Vec3& src, float alpha);

/// Weighted blended OIT (McGuire and Bavoil, "Weighted Blended Order-Independent Transparency",
/// JCGT 2(2), 2013), their equation (7): w(z, alpha) = alpha max(1e-2, min(3e3, 10 / (1e-5 +
/// (z / 5)^2 + (z / 200)^6))), z = |z_eye|, the fragment's eye-plane depth.
float oitWeight(float alpha, float eyeDepth);
/// One fragment into a sample's accumulators: accum += (Cs alpha w, alpha w), reveal *= 1 - alpha.
void oitAccumulate(Vec4& accum, float& reveal, const Vec3& color, float alpha, float eyeDepth);
/// The composite over the opaque colour Cd: C = accum.rgb / max(accum.a, 1e-5) (1 - reveal) +
/// Cd reveal (with reveal = 1, nothing accumulated, Cd itself).
Vec3 oitComposite(const Vec3& dst, const Vec4& accum, float reveal);
/// The same on the stored 8-bit colour (rounded as blendOver); alpha byte kept.
Rgba8 oitComposite(Rgba8 dst, const Vec4& accum, float reveal);

}  // namespace prism
