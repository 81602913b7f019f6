#include "prism/image/framebuffer.h"

#include <algorithm>
#include <cmath>

#include "util/huge_pages.h"

namespace prism {

namespace {
std::uint8_t quantize(float v) {
    // NaN maps to 0; everything is clamped to [0, 1] first, as fixed-function GL clamps colours.
    const float c = std::clamp(std::isnan(v) ? 0.0f : v, 0.0f, 1.0f);
    return std::uint8_t(std::lround(c * 255.0f));
}
}  // namespace

Rgba8 toRgba8(const Vec3& c, float alpha) {
    return packRgba8(quantize(c.x), quantize(c.y), quantize(c.z), quantize(alpha));
}

Vec3 fromRgba8(Rgba8 c) {
    return {channel(c, 0) / 255.0f, channel(c, 1) / 255.0f, channel(c, 2) / 255.0f};
}

Framebuffer::Framebuffer(int w, int h, Rgba8 clearColor)
    : width(w), height(h) {
    const std::size_t n = std::size_t(w) * std::size_t(h);
    assignAdvised(color, n, clearColor);
    assignAdvised(depth, n, 1.0f);
}

void Framebuffer::reset(int w, int h, Rgba8 clearColor, bool wantDistance, bool wantNormal, bool wantUv,
                        bool wantTriangleId) {
    width = w;
    height = h;
    const std::size_t n = std::size_t(w) * std::size_t(h);
    assignAdvised(color, n, clearColor);
    assignAdvised(depth, n, 1.0f);
    if (wantDistance) enableDistance();
    else distance.clear();
    if (wantNormal) enableNormal();
    else normal.clear();
    if (wantUv) enableUv();
    else uv.clear();
    if (wantTriangleId) enableTriangleId();
    else triangleId.clear();
}

}  // namespace prism
