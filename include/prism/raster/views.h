// prism/raster/views.h -- pictures of the pipeline's inner workings for learners and the docs
// (`prism render --overdraw-out / --wire-over / --clip-out`, the web page's buffer tabs).
#pragma once

#include <cstdint>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "prism/scene/scene.h"
#include "prism/util/parallel.h"

namespace prism {

/// How many fragments each pixel received: the primitives (triangles and lines) covering its
/// centre, with no depth test (the rasterizer's coverage count, one sample per pixel whatever
/// settings.samples says). width * height counts, bottom row first.
std::vector<std::uint32_t> overdrawCounts(const Scene& scene, const RenderSettings& settings, ThreadPool& pool);

/// The shaded image with the visible triangle edges drawn over it in `color`: a second,
/// wireframe pass (same culling; polylines and curves left out) whose line pixels replace the shaded ones where the line is not
/// behind the shaded surface (linear depth within 0.5 % of it, or in front), so hidden edges stay
/// hidden. Depth and AOVs are the shaded pass's.
Framebuffer renderRasterWireOver(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                                 const Vec3& color = {1.0f, 0.85f, 0.2f});

/// The clip-space picture of the frame: every triangle's edges in NDC x, y (after the divide),
/// in a size x size image spanning [-2, 2] in x and y, with the view volume's square [-1, 1]
/// outlined. clipped = false: the triangles as projected (edges from a vertex behind the eye,
/// w <= 0, are left out: they have no NDC); true: the polygons Sutherland-Hodgman leaves
/// against the exact view volume (raster::clipTriangle), so nothing crosses the square.
/// Front faces green, drawn over back faces red (nothing is culled), file order.
Image8 clipSpacePicture(const Scene& scene, const RenderSettings& settings, bool clipped, int size = 512);

}  // namespace prism
