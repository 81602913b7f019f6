// prism/explain/shadow.h -- the rasterizer's shadow-map test at one pixel, for
// `prism explain shadow`: the library computes and formats; the shells print `text` or `json`.
//
// The visible point is the one the rasterizer shades at the pixel: the winning fragment of the
// real renderer's probe (RasterDebug::probe), its world position interpolated with the
// renderer's own operations. The maps are built by buildShadowMaps with the render's settings
// and read by lookupShadow, the code the fragment stage runs (raster/shadow_map.h): for each
// light, the map and face, the point's light-space depth d, its map coordinates, and per filter
// tap the texel, the stored depth z, its slope m, the bias and the verdict d > z + bias.
#pragma once

#include <string>
#include <vector>

#include "prism/raster/shadow_map.h"
#include "prism/scene/scene.h"

namespace prism {

class ThreadPool;

struct ShadowExplanation {
    int x = 0, y = 0;             ///< the pixel, row 0 at the top (as in the PNG)
    bool hasPoint = false;        ///< false: nothing was drawn there (JSON "point": null)
    Vec3 point;                   ///< the visible point (world space), as the fragment stage has it
    std::string object;           ///< "mesh 0", "sphere 1", "plane 0"
    std::vector<int> lights;      ///< the lights explained (Scene::lights indices)
    std::vector<raster::ShadowLookup> lookups;  ///< one per explained light
    std::string text;             ///< the human-readable explanation (the CLI prints it)
    std::string json;             ///< the same as JSON
};

/// Explains the shadow test at pixel (x, y), row 0 at the top, of `scene` rasterized with
/// `settings` (shadows on, whatever settings.shadows says), for light `light` or every light
/// (-1). Throws prism::Error for a pixel outside the image, a light index out of range or a
/// scene without lights.
ShadowExplanation explainShadow(const Scene& scene, const RenderSettings& settings, int x, int y, int light,
                                ThreadPool& pool);

}  // namespace prism
