// prism/image/viewable.h -- the renderer's buffers as pictures a person can read: the depth
// buffer linearised and stretched over the visible range, the eye distance likewise, fragment
// counts as a heat map, a wireframe laid over a shaded image. The PFM writers keep the raw
// values; these are for looking (--depth-out depth.png, --overdraw-out, --wire-over).
#pragma once

#include <cstdint>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"

namespace prism {

/// The range a viewable image was stretched over (for captions and the CLI's message).
struct ViewableRange {
    double lo = 0, hi = 0;  ///< the nearest and farthest visible value (0, 0 when nothing is visible)
    bool any = false;
};

/// The eye-space depth (distance along the view axis, > 0) of window depth zw for a camera
/// with these near and far planes: perspective z_e = 2 f n / ((f + n) - z_ndc (f - n)) with
/// z_ndc = 2 zw - 1; orthographic z_e = n + zw (f - n).
double linearDepth(float windowDepth, double near, double far, bool orthographic);

/// The depth buffer as a grey image in file order: each drawn pixel's linear depth
/// (linearDepth) normalised to the nearest and farthest drawn pixel, nearest white (255) to
/// farthest dark grey (40); black where nothing was drawn (depth 1). `range` gets the range.
Image8 viewableDepth(const Framebuffer& fb, double near, double far, bool orthographic, ViewableRange* range = nullptr);

/// The distance AOV likewise: normalised to the nearest and farthest finite distance, nearest
/// white, farthest dark grey, black where nothing was drawn (+inf). fb must carry it.
Image8 viewableDistance(const Framebuffer& fb, ViewableRange* range = nullptr);

/// Counts per pixel (bottom row first, a Framebuffer's order) as a heat map in file order:
/// 0 black, then from dark blue (1) through cyan, green, yellow and red to white (the largest
/// count), in proportion to count / max. `range` gets 0 and the largest count.
Image8 heatMap(const std::vector<std::uint32_t>& counts, int width, int height, ViewableRange* range = nullptr);

/// The colour of `count` on heatMap's ramp when `max` is the largest count.
Rgba8 heatColor(std::uint32_t count, std::uint32_t max);

}  // namespace prism
