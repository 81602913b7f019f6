// prism/image/framebuffer.h -- what a renderer produces: colour, depth and optional AOVs.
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

    Framebuffer() = default;
    Framebuffer(int w, int h, Rgba8 clearColor);
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width) + std::size_t(x); }
    Rgba8 pixel(int x, int y) const { return color[index(x, y)]; }
    void enableDistance() { distance.assign(color.size(), std::numeric_limits<float>::infinity()); }
};

}  // namespace prism
