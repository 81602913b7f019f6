// Stage 4, the perspective divide and the viewport transform: clip -> NDC -> window.
#include <algorithm>

#include "prism/raster/pipeline.h"

namespace prism::raster {

WindowVertex toWindow(const ClipVertex& c, const Mat4& viewportMatrix, int varyingCount) {
    // NDC = clip.xyz / clip.w; window = viewport * (NDC, 1) (x, y in pixels, z in [0, 1]).
    const float invW = 1.0f / c.position.w;
    const Vec3 ndc = c.position.xyz() * invW;
    const Vec3 win = transformPoint(viewportMatrix, ndc);
    WindowVertex w;
    w.x = win.x;
    w.y = win.y;
    w.z = std::clamp(win.z, 0.0f, 1.0f);  // glDepthRange clamps; clipping leaves only rounding
    w.invW = invW;
    for (int k = 0; k < varyingCount; ++k) w.v[std::size_t(k)] = c.v[std::size_t(k)];
    return w;
}

}  // namespace prism::raster
