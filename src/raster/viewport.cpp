// Stage 4, the perspective divide and the viewport transform: clip -> NDC -> window.
#include <algorithm>

#include "prism/raster/pipeline.h"

namespace prism::raster {

WindowVertex toWindow(const ClipVertex& c, const Mat4& viewportMatrix, int varyingCount) {
    WindowVertex w = toWindowPosition(c.position, viewportMatrix);
    for (int k = 0; k < varyingCount; ++k) w.v[std::size_t(k)] = c.v[std::size_t(k)];
    return w;
}

}  // namespace prism::raster
