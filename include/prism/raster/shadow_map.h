// prism/raster/shadow_map.h -- the rasterizer's shadow maps (Williams 1978): before the frame,
// the scene's triangles are drawn from each light into a depth map; a fragment is then lit by a
// light when its own depth from the light is not beyond the map's depth there (plus the bias).
//
//   directional light: one orthographic map along the light's direction, fitted to the part of
//                      the scene inside the camera's view volume (the scene's finite bounds
//                      clipped to the view frustum's box);
//   spot light (cutoff <= 60 degrees): one perspective map along the spot direction whose field
//                      of view holds the cone;
//   point light (and wider spots): a cube map, six 90-degree perspective maps along +-x, +-y, +-z.
//
// A map texel stores the depth of the nearest surface at its centre (depth = distance along the
// map's axis from the light, world units; perspective depths are interpolated as 1 / depth,
// which is affine in the map) and that surface's depth slope m, its depth change per texel (the
// larger of the two map directions), then widened to the largest slope of its 3 x 3 texel
// neighbourhood and capped at 8 texel widths (a surface at 83 degrees to the light; an edge-on
// triangle's slope is unbounded). The widening covers a receiver on the next facet of a curved
// tessellated surface, whose depth the texel's own facet does not predict. Every triangle casts,
// whatever its facing. Tessellated
// spheres and planes cast as the rasterizer draws them. The maps are built in parallel row
// bands; each texel keeps the minimum depth (ties: the smaller slope), which does not depend on
// the order in which triangles reach it, so the maps are the same at any thread count.
//
// The test at a world point p for light i (shadow.h): the face whose view holds p, p's map
// coordinates (u, v) in texels and depth d; each tap k of the filter (1 without, N x N with PCF,
// at offsets (ox, oy) = (i - (N-1)/2, j - (N-1)/2) texels) compares d with the stored depth z_k
// of the texel under (u + ox, v + oy): the tap is shadowed iff
//   d > z_k + bias + slopeBias * m_k * (1 + |ox| + |oy|)
// and the light's visibility is the fraction of taps that are not. A tap outside a spot or
// directional map, or on an empty texel, is lit; a cube face's taps are clamped to the face.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "prism/math/vec.h"
#include "prism/scene/scene.h"
#include "prism/shading/shadow.h"
#include "prism/util/parallel.h"

namespace prism::raster {

/// One depth map: a view from the light and its texels.
struct ShadowFace {
    /// The light-space frame: x = (p - origin) . axisX, y = (p - origin) . axisY, depth
    /// d = (p - origin) . forward.
    Vec3d origin, axisX, axisY, forward;
    bool perspective = true;
    /// Map coordinates: perspective s = x / (d tanHalf) (scaleX = scaleY = 1 / tanHalf),
    /// orthographic s = x / halfWidth (scaleX = 1 / halfWidth); u = (s + 1) / 2 * resolution,
    /// the same for y, v. Texel (i, j) covers u in [i, i + 1), v in [j, j + 1).
    double scaleX = 1, scaleY = 1;
    double near = 0;  ///< perspective: geometry nearer than this to the light is clipped away
    int resolution = 0;
    std::vector<float> depth;  ///< resolution^2, row j at j * resolution; +inf where nothing was drawn
    std::vector<float> slope;  ///< the stored surface's depth change per texel

    /// The map coordinates and depth of a world point; false when it is not in front of a
    /// perspective face (d <= near).
    bool project(const Vec3d& p, double& u, double& v, double& d) const;
    /// The world width of one texel at depth d (the wider of the two directions).
    double texelWidth(double d) const;
};

/// The maps of one light.
struct LightShadowMap {
    enum class Kind : std::uint8_t { Directional, Spot, Cube };
    Kind kind = Kind::Directional;
    std::vector<ShadowFace> faces;  ///< 1, or 6 for a cube: +x, -x, +y, -y, +z, -z
    Vec3d lightPosition;            ///< positional lights
    /// The face a world point is looked up in (0 unless a cube: the major axis of p - light,
    /// x before y before z on ties).
    int faceOf(const Vec3d& p) const;
};

/// The maps of every light of a scene, in Scene::lights order, and how to read them.
struct ShadowMaps {
    ShadowMapSettings settings;
    std::vector<LightShadowMap> lights;
};

/// What the caster pass drew (for --stats-like reports and tests).
struct ShadowBuildStats {
    std::uint64_t triangles = 0;   ///< triangles drawn into some face (after near clipping)
    std::uint64_t texelsWritten = 0;
};

/// Builds the maps of every light of `scene` from the triangles of `meshes` and `analytic` (the
/// scene's tessellated spheres and planes, as the rasterizer draws them). `aspect`: the image's
/// width / height (the camera's view volume, for fitting directional maps). Throws prism::Error
/// for bad settings (checkShadowMapSettings).
ShadowMaps buildShadowMaps(const Scene& scene, std::span<const MeshInstance> meshes,
                           std::span<const MeshInstance> analytic, const ShadowMapSettings& settings, float aspect,
                           ThreadPool& pool, ShadowBuildStats* stats = nullptr);

/// One comparison of the filter (see the header comment).
struct ShadowTap {
    double ox = 0, oy = 0;   ///< offset from (u, v), texels
    int tx = 0, ty = 0;      ///< the texel read
    bool inMap = false;      ///< the texel is inside the map (otherwise the tap is lit)
    float stored = 0;        ///< z: its depth (+inf: nothing drawn there)
    float slope = 0;         ///< m: its depth slope per texel
    double bias = 0;         ///< bias + slopeBias * m * (1 + |ox| + |oy|)
    bool shadowed = false;   ///< d > z + bias
};

/// The whole test at one point for one light, for prism explain shadow.
struct ShadowLookup {
    int face = 0;
    bool inFront = false;    ///< the point projects into the face (d > near); otherwise lit
    double u = 0, v = 0;     ///< map coordinates, texels
    double depth = 0;        ///< d: the point's light-space depth
    std::vector<ShadowTap> taps;
    float visibility = 1;    ///< the fraction of taps that are lit
};

/// The light's visibility at world point p in [0, 1] (1: lit, 0: in shadow), as the fragment
/// stage reads it.
float shadowVisibility(const ShadowMaps& maps, std::size_t light, const Vec3& p);
/// The same with every number of the test (the same code computes both).
ShadowLookup lookupShadow(const ShadowMaps& maps, std::size_t light, const Vec3& p);

/// The colour of a Gouraud or flat fragment under shadows: `lit` is its interpolated (or face)
/// colour with every light unshadowed; `unlit` the colour with every light's diffuse and
/// specular removed (blinnPhong with every light shadowed) at the fragment's own point.
/// Each light's visibility v_i gives the mean v; the result is unlit + (lit - unlit) v, exactly
/// `lit` where every light sees the point and `unlit` where none does. (With one light this is
/// the per-vertex direct term scaled per fragment; with several it shares the shadow evenly
/// between the lights: docs/ALGORITHMS.md, "Shadow maps".)
Vec3 shadowedVertexColor(const Vec3& lit, const Vec3& unlit, std::span<const float> visibility);

}  // namespace prism::raster
