// Stage 8, the fragment stage: the colour of one pixel of a triangle.
//
// Untextured flat shading never gets here (its one colour per face is computed in
// assembly.cpp), nor does untextured Gouraud (rasterize.cpp stores the interpolated colour).
// With the AVX2 row kernel (one sample per pixel, no AOV) untextured Phong and the textures
// LaneSampler covers are shaded 8 pixels at a time in rasterize.cpp, with this function's
// operations in its order (the same bytes); everything else comes here pixel by pixel.
// The lit colour is Gouraud's interpolated vertex colour, flat's face colour, or Phong's
// prism::blinnPhong with the interpolated, renormalized normal at the interpolated world
// position. A texture is then applied to that lit colour, as fixed-function OpenGL does
// (lighting first, texturing after; GL_SINGLE_COLOR, so the highlight is textured too).
// With shadow maps (draw.shadowMaps) each light's visibility at the fragment's world position
// (shadow_map.h) scales that light's diffuse and specular in blinnPhong under Phong; Gouraud and
// flat, lit per vertex or face, blend per fragment between their lit colour and the colour with
// no direct light at all (shadowedVertexColor).
#include <algorithm>
#include <array>
#include <memory>
#include <vector>

#include "prism/raster/pipeline.h"
#include "prism/raster/shadow_map.h"
#include "prism/shading/blend.h"
#include "prism/shading/surface_maps.h"
#include "prism/shading/texenv.h"

namespace prism::raster {

namespace {

/// Each light's visibility at p, in `small` for up to 16 lights (else in `large`).
std::span<const float> visibilities(const DrawContext& draw, const Vec3& p, std::array<float, 16>& small,
                                    std::vector<float>& large) {
    const std::size_t n = draw.lights.size();
    float* out = small.data();
    if (n > small.size()) {
        large.resize(n);
        out = large.data();
    }
    for (std::size_t i = 0; i < n; ++i) out[i] = shadowVisibility(*draw.shadowMaps, i, p);
    return {out, n};
}

/// The lit colour of a fragment, before texturing (shadeFragment's first part); under Phong
/// with the material's normal, bump and occlusion maps applied, the normal lit with in
/// `shadingNormal` when given.
Vec3 fragmentLitColor(const DrawContext& draw, const Material& material, const Fragment& f, Vec3* shadingNormal) {
    std::array<float, 16> small;
    std::vector<float> large;
    const std::span<const float> vis =
        draw.shadowMaps ? visibilities(draw, f.position, small, large) : std::span<const float>();
    Vec3 lit;
    const MapLookup at{f.uv, f.duvdx, f.duvdy};
    if (draw.shade == ShadeMode::Phong) {
        SurfaceColors sc = surfaceColors(material, draw.hasColors ? &f.color : nullptr);
        Vec3 n = f.normal;
        if (material.hasExtraMaps()) {
            applyOcclusion(material, draw.textures, at, sc);
            // The normal or bump map perturbs the front side's normal (shading/surface_maps.h).
            if (material.perturbsNormal())
                n = perturbedNormal(material, draw.textures, {f.normal, f.tangent, f.dpds, f.dpdt}, at);
        }
        // Two-sided lighting lights back faces with the flipped normal.
        if (f.backFacing && draw.twoSidedFor(material)) n = -n;
        if (shadingNormal) *shadingNormal = n;
        lit = blinnPhong(f.position, n, draw.eye, sc, draw.lights, *draw.lightModel, {}, vis);
    } else {
        lit = clamp01(f.color);  // Gouraud: interpolated; flat: the face colour
        if (std::any_of(vis.begin(), vis.end(), [](float v) { return v < 1.0f; })) {
            // The colour without direct light: emission and the ambient terms (which need no
            // normal), at the fragment's point, with every light shadowed.
            std::array<bool, 16> allSmall;
            allSmall.fill(true);
            std::unique_ptr<bool[]> allLarge;
            const bool* allFlags = allSmall.data();
            if (vis.size() > allSmall.size()) {
                allLarge = std::make_unique<bool[]>(vis.size());
                std::fill(allLarge.get(), allLarge.get() + vis.size(), true);
                allFlags = allLarge.get();
            }
            const std::span<const bool> all(allFlags, vis.size());
            const Vec3 unlit = blinnPhong(f.position, Vec3(0, 0, 1), draw.eye, surfaceColors(material, nullptr),
                                          draw.lights, *draw.lightModel, all);
            lit = shadowedVertexColor(lit, unlit, vis);
        }
    }
    return lit;
}

}  // namespace

Vec3 shadeFragment(const DrawContext& draw, const Material& material, const Fragment& f, Vec3* shadingNormal) {
    Vec3 lit = fragmentLitColor(draw, material, f, shadingNormal);
    if (material.texture >= 0) {
        // One texture sample per pixel (at the pixel centre, also under multisampling), with the
        // level of detail from the quad derivatives.
        const TextureMap& map = draw.textures[std::size_t(material.texture)];
        const Vec4 texel = sample(map, f.uv, f.duvdx, f.duvdy);
        lit = applyTextureToLitColor(lit, texel, map.env, map.envColor);
    }
    // An emissive texture's emission, added after the base texture (the lighting above ran
    // without it: SurfaceColors::of).
    return finishColor(lit, textureEmission(material, draw.textures, {f.uv, f.duvdx, f.duvdy}));
}

Vec4 shadeFragmentRgba(const DrawContext& draw, const Material& material, const Fragment& f, Vec3* shadingNormal) {
    const Vec3 lit = fragmentLitColor(draw, material, f, shadingNormal);
    const Vec3 emission = textureEmission(material, draw.textures, {f.uv, f.duvdx, f.duvdy});
    if (material.texture < 0) return {finishColor(lit, emission), fragmentAlpha(material)};
    const TextureMap& map = draw.textures[std::size_t(material.texture)];
    const Vec4 texel = sample(map, f.uv, f.duvdx, f.duvdy);
    return {finishColor(applyTextureToLitColor(lit, texel, map.env, map.envColor), emission),
            fragmentAlpha(material, &texel, map.env)};
}

}  // namespace prism::raster
