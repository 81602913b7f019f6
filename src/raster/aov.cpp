// The normal, uv and triangle id AOVs of the rasterizer: evaluated where a triangle's sample
// passes the depth test (rasterize.cpp calls triangleAov after the depth write), from the same
// perspective-correct barycentrics as the fragment stage.
#include <cmath>
#include <limits>

#include "tile.h"

namespace prism::raster {

AovSample triangleAov(const SetupChunk& chunk, const TriangleSetup& t, const std::int64_t e[3]) {
    const DrawContext& draw = *chunk.draw;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    const float* var = chunk.varyings.data() + t.varyingOffset;
    // Screen-space barycentrics, then the perspective-correct weights l_k / w_k normalized:
    // attribute / w and 1 / w are affine in screen space.
    float q[3];
    for (int k = 0; k < 3; ++k) q[k] = float(e[k]) * t.invArea2 * t.invW[std::size_t(k)];
    const float inv = 1.0f / (q[0] + q[1] + q[2]);
    for (float& qk : q) qk *= inv;
    auto at = [&](int offset, int c) { return q[0] * var[offset + c] + q[1] * var[nv + offset + c] + q[2] * var[2 * nv + offset + c]; };

    AovSample a;
    if (L.normal >= 0) {
        const Vec3 n(at(L.normal, 0), at(L.normal, 1), at(L.normal, 2));
        const float len = length(n);
        a.normal = len > 0.0f ? n / len : Vec3(0, 0, 0);
        if (t.backFacing && draw.twoSidedFor(draw.materialOf(t.triangle))) a.normal = -a.normal;  // lit as the side the viewer sees
    }
    a.uv = L.uv >= 0 ? Vec2(at(L.uv, 0), at(L.uv, 1)) : Framebuffer::kAovNoUv;
    a.id = std::int32_t(draw.idPerTriangle ? draw.idBase + std::int64_t(t.triangle) : draw.idBase);
    return a;
}

AovSample lineAov() {
    AovSample a;
    a.normal = Vec3(0, 0, 0);
    a.uv = Framebuffer::kAovNoUv;
    a.id = Framebuffer::kAovLine;
    return a;
}

}  // namespace prism::raster
