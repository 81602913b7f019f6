// Stage 8, the fragment stage: the colour of one pixel of a triangle.
//
// Flat shading never gets here (its one colour per face is computed in assembly.cpp). Gouraud
// returns the interpolated vertex colour; Phong evaluates prism::blinnPhong with the
// interpolated, renormalized normal at the interpolated world position.
#include "prism/raster/pipeline.h"

namespace prism::raster {

Vec3 shadeFragment(const DrawContext& draw, const Material& material, const Fragment& f) {
    // Texture sampling goes here: a texture in GL_MODULATE mode multiplies the material's
    // ambient and diffuse (Phong) or the lit colour (Gouraud) by texel(f.uv, f.duvdx, f.duvdy).
    if (draw.shade == ShadeMode::Gouraud) return clamp01(f.color);
    const SurfaceColors sc = surfaceColors(material, draw.hasColors ? &f.color : nullptr);
    // Two-sided lighting lights back faces with the flipped normal.
    const Vec3 n = (f.backFacing && draw.twoSided) ? -f.normal : f.normal;
    return blinnPhong(f.position, n, draw.eye, sc, draw.lights, *draw.lightModel);
}

}  // namespace prism::raster
