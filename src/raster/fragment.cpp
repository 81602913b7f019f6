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
#include "prism/raster/pipeline.h"
#include "prism/shading/surface_maps.h"
#include "prism/shading/texenv.h"

namespace prism::raster {

Vec3 shadeFragment(const DrawContext& draw, const Material& material, const Fragment& f, Vec3* shadingNormal) {
    Vec3 lit, emission{0, 0, 0};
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
        lit = blinnPhong(f.position, n, draw.eye, sc, draw.lights, *draw.lightModel);
    } else {
        lit = clamp01(f.color);  // Gouraud: interpolated; flat: the face colour
    }
    // An emissive texture's emission, added after the base texture (the lighting above ran
    // without it: SurfaceColors::of).
    emission = textureEmission(material, draw.textures, at);
    if (material.texture >= 0) {
        // One texture sample per pixel (at the pixel centre, also under multisampling), with the
        // level of detail from the quad derivatives.
        const TextureMap& map = draw.textures[std::size_t(material.texture)];
        const Vec4 texel = sample(map, f.uv, f.duvdx, f.duvdy);
        lit = applyTextureToLitColor(lit, texel, map.env, map.envColor);
    }
    return finishColor(lit, emission);
}

}  // namespace prism::raster
