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
#include "prism/shading/blend.h"
#include "prism/shading/texenv.h"

namespace prism::raster {

namespace {
Vec3 fragmentLitColor(const DrawContext& draw, const Material& material, const Fragment& f) {
    Vec3 lit;
    if (draw.shade == ShadeMode::Phong) {
        const SurfaceColors sc = surfaceColors(material, draw.hasColors ? &f.color : nullptr);
        // Two-sided lighting lights back faces with the flipped normal.
        const Vec3 n = (f.backFacing && draw.twoSidedFor(material)) ? -f.normal : f.normal;
        lit = blinnPhong(f.position, n, draw.eye, sc, draw.lights, *draw.lightModel);
    } else {
        lit = clamp01(f.color);  // Gouraud: interpolated; flat: the face colour
    }
    return lit;
}
}  // namespace

Vec3 shadeFragment(const DrawContext& draw, const Material& material, const Fragment& f) {
    const Vec3 lit = fragmentLitColor(draw, material, f);
    if (material.texture < 0) return lit;
    // One texture sample per pixel (at the pixel centre, also under multisampling), with the
    // level of detail from the quad derivatives.
    const TextureMap& map = draw.textures[std::size_t(material.texture)];
    const Vec4 texel = sample(map, f.uv, f.duvdx, f.duvdy);
    return applyTextureToLitColor(lit, texel, map.env, map.envColor);
}

Vec4 shadeFragmentRgba(const DrawContext& draw, const Material& material, const Fragment& f) {
    const Vec3 lit = fragmentLitColor(draw, material, f);
    if (material.texture < 0) return {lit, fragmentAlpha(material)};
    const TextureMap& map = draw.textures[std::size_t(material.texture)];
    const Vec4 texel = sample(map, f.uv, f.duvdx, f.duvdy);
    return {applyTextureToLitColor(lit, texel, map.env, map.envColor), fragmentAlpha(material, &texel, map.env)};
}

}  // namespace prism::raster
