// prism/explain/pixel.h -- everything that reached one pixel, for `prism explain pixel` and the
// learners' web page: the library computes and formats; the shells print `text` or `json`.
//
// The rasterizer's part comes from the real renderer (RasterDebug::probe: each primitive of the
// pixel's tile is drawn once more into a one-pixel target by the same code), so the fragments,
// their depths, the depth tests and the winner are what the image holds; the algebra around
// them (the vertex chain, the barycentrics, the lighting terms) is recomputed in double, as the
// other `prism explain` topics do. The ray caster's part comes from traceRaycastPixel, the
// code renderRaycast runs for the pixel.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "prism/scene/scene.h"
#include "prism/scene/scene_file.h"

namespace prism {

class ThreadPool;

/// One primitive that reached the pixel (rasterizer), or one object a primary ray was tested
/// against (ray caster), in order.
struct PixelFragment {
    std::string object;           ///< "mesh 0", "sphere 1", "plane 0", "line"
    std::int64_t triangle = -1;   ///< the id --id-out gives it (-2: a line)
    bool passed = false;          ///< some sample passed the depth test (ray caster: the nearest hit)
    std::vector<float> depth;     ///< per covered sample (rasterizer), window depth
    std::vector<float> before;    ///< the depth buffer before it, per covered sample
    std::vector<int> samples;     ///< which samples it covered
    std::array<int, 3> color{};   ///< its shaded 8-bit colour
    double t = 0;                 ///< ray caster: the hit's t (0 if missed)
};

struct PixelExplanation {
    int x = 0, y = 0;             ///< the pixel, row 0 at the top (as in the PNG)
    RendererKind renderer = RendererKind::Raster;
    int samples = 1;
    int explainedSample = 0;      ///< the sample whose depth and id the pixel keeps
    std::vector<PixelFragment> fragments;
    bool hasWinner = false;       ///< false: nothing was drawn (JSON "winner": null)
    std::int64_t winnerTriangle = -1;
    float winnerDepth = 1;        ///< window depth, as --depth-out
    std::array<int, 3> winnerColor{};  ///< the PNG's pixel
    std::string text;             ///< the human-readable explanation (the CLI prints it)
    std::string json;             ///< the same as JSON: {"pixel": [x, y], "fragments": [...], "winner": ...}
};

/// Explains pixel (x, y), row 0 at the top, of `scene` rendered with `settings` by `renderer`.
/// Throws prism::Error for a pixel outside the image (or what rendering throws).
PixelExplanation explainPixel(const Scene& scene, const RenderSettings& settings, RendererKind renderer, int x, int y,
                              ThreadPool& pool);

}  // namespace prism
