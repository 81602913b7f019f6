// prism/image/framebuffer.h -- what a renderer produces: colour, depth and optional AOVs.
//
// The AOVs (arbitrary output values) are extra planes of the visible surface, each empty unless
// RenderSettings asks for it (wantDistance, wantNormal, wantUv, wantTriangleId). They describe
// the surface whose depth is in `depth`: with multisampling, the nearest sample's (as depth).
//
// Rows are stored bottom to top, as OpenGL's window coordinates (row y = window y), so pixel
// (x, y) covers [x, x+1) x [y, y+1) and its centre is (x + 0.5, y + 0.5). The image writers
// flip to the top-to-bottom order of PNG/PPM files; PFM is bottom to top by definition.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "prism/math/vec.h"

namespace prism {

/// An 8-bit RGBA colour packed as R | G << 8 | B << 16 | A << 24.
using Rgba8 = std::uint32_t;

constexpr Rgba8 packRgba8(std::uint8_t r, std::uint8_t g, std::uint8_t b, std::uint8_t a = 255) {
    return Rgba8(r) | (Rgba8(g) << 8) | (Rgba8(b) << 16) | (Rgba8(a) << 24);
}
/// Quantizes a colour in [0, 1] to 8 bits per channel by rounding, as OpenGL converts a
/// fixed-point colour to an unsigned normalized framebuffer value.
Rgba8 toRgba8(const Vec3& c, float alpha = 1.0f);
Vec3 fromRgba8(Rgba8 c);
inline std::uint8_t channel(Rgba8 c, int i) { return std::uint8_t((c >> (8 * i)) & 0xffu); }

struct Framebuffer {
    int width = 0, height = 0;
    std::vector<Rgba8> color;  ///< width * height, bottom row first
    std::vector<float> depth;  ///< window depth in [0, 1]; 1 where nothing was drawn
    /// Eye-to-point distance (orthographic: from the pixel's point on the eye plane); +inf where
    /// nothing was drawn. Empty unless the renderer was asked for it.
    std::vector<float> distance;
    /// The shading normal of the visible point: world space, unit length, the normal Phong
    /// shading lights the pixel with (interpolated vertex normals renormalized, or the face normal
    /// of a mesh without normals; exact for analytic spheres and planes in the ray caster), in
    /// every shading mode; with a normal or bump map, the perturbed normal the point is lit with,
    /// as a renderer's G-buffer holds it). With two-sided lighting a back face's normal is flipped towards the
    /// viewer, as it is lit; one-sided, it is the front normal as it is. (0, 0, 0) where nothing
    /// was drawn and on lines. Empty unless asked for.
    std::vector<Vec3> normal;
    /// The texture coordinates of the visible point, interpolated perspective-correctly (the
    /// mesh's own; spheres and planes: their built-in mapping). NaN where nothing was drawn, on
    /// lines and on meshes without texture coordinates. Empty unless asked for.
    std::vector<Vec2> uv;
    /// Which primitive is visible: see kAovNoPrimitive, kAovLine and primitiveIds()
    /// (prism/scene/primitive_ids.h) for the numbering. Empty unless asked for.
    std::vector<std::int32_t> triangleId;

    Framebuffer() = default;
    Framebuffer(int w, int h, Rgba8 clearColor);
    /// Resizes to w x h, every pixel the clear colour at depth 1, the distance plane (+inf) and
    /// the other AOV planes present as asked and the rest emptied: the storage is reused, so a
    /// framebuffer rendered into again at the same size allocates nothing.
    void reset(int w, int h, Rgba8 clearColor, bool distance, bool normal, bool uv, bool triangleId);
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width) + std::size_t(x); }
    Rgba8 pixel(int x, int y) const { return color[index(x, y)]; }
    void enableDistance() { distance.assign(color.size(), std::numeric_limits<float>::infinity()); }
    void enableNormal() { normal.assign(color.size(), Vec3(0, 0, 0)); }
    void enableUv() { uv.assign(color.size(), kAovNoUv); }
    void enableTriangleId() { triangleId.assign(color.size(), kAovNoPrimitive); }

    /// The uv AOV's value where there are no texture coordinates.
    static inline const Vec2 kAovNoUv{std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::quiet_NaN()};
    /// The id AOV's value where nothing was drawn.
    static constexpr std::int32_t kAovNoPrimitive = -1;
    /// The id AOV's value where a line (polyline, curve, wireframe edge) wrote depth.
    static constexpr std::int32_t kAovLine = -2;
    /// Ids below 2^24 are exact as floats (a PFM file's values); writeTriangleIdAov refuses a
    /// PFM holding a larger one.
    static constexpr std::int32_t kAovMaxExactId = 1 << 24;
};

}  // namespace prism
