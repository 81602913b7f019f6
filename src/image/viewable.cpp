// Viewable buffers: depth linearised and normalised, distance normalised, heat maps.
#include "prism/image/viewable.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace prism {

namespace {

/// Grey for a normalised value u in [0, 1] (0 nearest): 255 down to 40.
Rgba8 grey(double u) {
    const auto g = std::uint8_t(std::lround(255.0 - 215.0 * std::clamp(u, 0.0, 1.0)));
    return packRgba8(g, g, g);
}

/// Maps each value (bottom row first) with `valid` to grey over [lo, hi], others to black.
template <typename Valid, typename Value>
Image8 stretched(int width, int height, Valid valid, Value value, ViewableRange* range) {
    ViewableRange r;
    r.lo = std::numeric_limits<double>::infinity();
    r.hi = -r.lo;
    const std::size_t n = std::size_t(width) * std::size_t(height);
    for (std::size_t i = 0; i < n; ++i)
        if (valid(i)) {
            const double v = value(i);
            r.lo = std::min(r.lo, v);
            r.hi = std::max(r.hi, v);
            r.any = true;
        }
    if (!r.any) r.lo = r.hi = 0;
    Image8 img{width, height, std::vector<Rgba8>(n, packRgba8(0, 0, 0))};
    const double span = r.hi - r.lo;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (!valid(i)) continue;
            img.pixels[std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)] =
                grey(span > 0 ? (value(i) - r.lo) / span : 0.0);
        }
    if (range) *range = r;
    return img;
}

}  // namespace

double linearDepth(float windowDepth, double near, double far, bool orthographic) {
    const double zw = double(windowDepth);
    if (orthographic) return near + zw * (far - near);
    const double zn = 2.0 * zw - 1.0;
    return 2.0 * far * near / ((far + near) - zn * (far - near));
}

Image8 viewableDepth(const Framebuffer& fb, double near, double far, bool orthographic, ViewableRange* range) {
    return stretched(
        fb.width, fb.height, [&](std::size_t i) { return fb.depth[i] < 1.0f; },
        [&](std::size_t i) { return linearDepth(fb.depth[i], near, far, orthographic); }, range);
}

Image8 viewableDistance(const Framebuffer& fb, ViewableRange* range) {
    return stretched(
        fb.width, fb.height, [&](std::size_t i) { return std::isfinite(fb.distance[i]); },
        [&](std::size_t i) { return double(fb.distance[i]); }, range);
}

Rgba8 heatColor(std::uint32_t count, std::uint32_t max) {
    if (count == 0 || max == 0) return packRgba8(0, 0, 0);
    // The ramp's stops, from count 1 (dark blue) to the largest count (white).
    static constexpr float kStops[6][3] = {{0.05f, 0.05f, 0.45f}, {0.0f, 0.7f, 1.0f}, {0.1f, 0.85f, 0.2f},
                                           {1.0f, 0.9f, 0.0f},    {0.95f, 0.1f, 0.05f}, {1.0f, 1.0f, 1.0f}};
    const float u = max <= 1 ? 1.0f : float(count - 1) / float(max - 1);
    const float f = u * 5.0f;
    const int k = std::min(int(f), 4);
    const float a = f - float(k);
    Vec3 c;
    for (int i = 0; i < 3; ++i) c[i] = kStops[k][i] + (kStops[k + 1][i] - kStops[k][i]) * a;
    return toRgba8(c);
}

Image8 heatMap(const std::vector<std::uint32_t>& counts, int width, int height, ViewableRange* range) {
    std::uint32_t max = 0;
    for (std::uint32_t c : counts) max = std::max(max, c);
    Image8 img{width, height, std::vector<Rgba8>(std::size_t(width) * std::size_t(height))};
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            img.pixels[std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)] =
                heatColor(counts[std::size_t(y) * std::size_t(width) + std::size_t(x)], max);
    if (range) *range = {0.0, double(max), max > 0};
    return img;
}

}  // namespace prism
