// prism/shading/surface_maps.h -- the maps of a material beyond its base texture: normal maps
// and bump maps (the shading normal), occlusion (the ambient coefficient) and emissive textures
// (the emission). Shared by both renderers, which call them at the point they shade and then
// light with blinnPhong, so the two give the same colour for the same surface point:
//   the rasterizer in its fragment stage (Phong; src/raster/fragment.cpp), the ray caster at
//   each hit (src/raycast/raycaster.cpp). The normal AOV of both holds the perturbed normal, the
//   normal the point is lit with (as a renderer's G-buffer holds it).
#pragma once

#include <span>

#include "prism/shading/illumination.h"
#include "prism/shading/texture.h"

namespace prism {

/// Where and how finely a point samples its textures: (s, t) and its derivatives per pixel step
/// (zero derivatives: the finest level).
struct MapLookup {
    Vec2 uv;
    Vec2 duvdx{0, 0}, duvdy{0, 0};
};

/// The geometry at a point that a normal or bump map perturbs (world space).
struct SurfaceFrame {
    Vec3 normal;                 ///< the unit interpolated normal of the front side
    Vec4 tangent{0, 0, 0, 0};    ///< xyz along +s, w = +1 or -1 the handedness (tangents.h)
    Vec3 dpds{0, 0, 0}, dpdt{0, 0, 0};  ///< the surface's dP/ds and dP/dt (bump maps)
};

/// The texture map `index` names, or null for -1 or an index outside `textures`.
inline const TextureMap* mapAt(std::span<const TextureMap> textures, int index) {
    return index >= 0 && std::size_t(index) < textures.size() ? &textures[std::size_t(index)] : nullptr;
}

/// The shading normal of the front side at the point: with a normal map, MikkTSpace's per-pixel
/// frame T = normalize(t - n (n . t)), B = w cross(n, T) and n' = normalize(x T + y B + z n) for
/// the texel (x, y, z) = (2 rgb - 1) * (normalScale, normalScale, 1) normalized; with a bump map
/// (and no normal map), the normal of the surface displaced by bumpScale * h along n, from
/// central differences of h one texel apart at level 0 (bilinear, the map's wrap modes):
///   P_s = dP/ds - n (n . dP/ds),  P_t likewise,  n' ~ +-(P_s x P_t + k h_t P_s x n + k h_s n x P_t)
/// (exact for a plane: the normal of the height field k h over it), the sign making n' face n.
/// Otherwise, or where the frame is degenerate, frame.normal. Two-sided lighting flips the
/// result for a back face, as it flips an unperturbed normal.
Vec3 perturbedNormal(const Material& m, std::span<const TextureMap> textures, const SurfaceFrame& frame,
                     const MapLookup& at);

/// Applies the occlusion map to `colors`: ambient *= 1 + strength (r - 1), r its red channel.
void applyOcclusion(const Material& m, std::span<const TextureMap> textures, const MapLookup& at,
                    SurfaceColors& colors);

/// With an emissive texture, the emission times its texel (SurfaceColors::of leaves such a
/// material's emission out of the lighting; finishColor adds this after the base texture); zero
/// otherwise.
Vec3 textureEmission(const Material& m, std::span<const TextureMap> textures, const MapLookup& at);

/// The lit and textured colour plus textureEmission's, clamped to [0, 1].
inline Vec3 finishColor(const Vec3& textured, const Vec3& emission) {
    return emission == Vec3(0, 0, 0) ? textured : clamp01(textured + emission);
}

/// Throws prism::Error when one of m's maps names a texture outside a scene of `count` textures.
void checkMaterialMaps(const Material& m, std::size_t count);

}  // namespace prism
