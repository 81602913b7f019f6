// Pictures of the pipeline: overdraw counts, a wireframe over the shaded image, the clip-space
// picture before and after clipping.
#include "prism/raster/views.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "prism/image/viewable.h"
#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "prism/scene/tessellate.h"

namespace prism {

std::vector<std::uint32_t> overdrawCounts(const Scene& scene, const RenderSettings& settings, ThreadPool& pool) {
    RenderSettings s = settings;
    s.samples = 1;
    s.wantDistance = s.wantNormal = s.wantUv = s.wantTriangleId = false;
    raster::RasterDebug debug;
    debug.countCoverage = true;
    return raster::renderRasterDetailed(scene, s, pool, debug).coverage;
}

Framebuffer renderRasterWireOver(const Scene& scene, const RenderSettings& settings, ThreadPool& pool, const Vec3& color) {
    Framebuffer shaded = renderRaster(scene, settings, pool);
    RenderSettings w = settings;
    w.wireframe = true;
    w.wantTriangleId = true;
    w.wantDistance = w.wantNormal = w.wantUv = false;
    // The triangle edges only: no polylines or curves in the wire pass.
    Scene edges = scene;
    edges.polylines.clear();
    edges.curves.clear();
    const Framebuffer wire = renderRaster(edges, w, pool);
    const Camera& cam = scene.camera;
    const Rgba8 c = toRgba8(color);
    for (std::size_t i = 0; i < shaded.color.size(); ++i) {
        if (wire.triangleId[i] != Framebuffer::kAovLine) continue;
        const double line = linearDepth(wire.depth[i], cam.near, cam.far, cam.orthographic());
        const double surface = shaded.depth[i] < 1.0f ? linearDepth(shaded.depth[i], cam.near, cam.far, cam.orthographic())
                                                      : std::numeric_limits<double>::infinity();
        if (line <= surface * 1.005) shaded.color[i] = c;
    }
    return shaded;
}

namespace {

/// Bresenham into an image in file order (y up in the arguments), clipped to the image.
void plotLine(Image8& img, int x0, int y0, int x1, int y1, Rgba8 c) {
    raster::Bresenham b(x0, y0, x1, y1);
    b.forEach([&](int x, int y) {
        if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
        img.pixels[std::size_t(img.height - 1 - y) * std::size_t(img.width) + std::size_t(x)] = c;
    });
}

}  // namespace

Image8 clipSpacePicture(const Scene& scene, const RenderSettings& settings, bool clipped, int size) {
    size = std::clamp(size, 16, 4096);
    Image8 img{size, size, std::vector<Rgba8>(std::size_t(size) * std::size_t(size), packRgba8(16, 16, 20))};
    const Mat4 vp = scene.camera.projection(float(settings.width) / float(settings.height)) * scene.camera.view();
    // NDC [-2, 2] onto the image; far-out coordinates are clamped before the integer cast.
    auto toPixel = [&](float v) { return int(std::lround(std::clamp((double(v) + 2.0) / 4.0 * size, -1e6, 1e6))); };
    const Rgba8 front = packRgba8(90, 220, 110), back = packRgba8(230, 80, 70), box = packRgba8(255, 255, 255);
    auto edge = [&](const Vec4& a, const Vec4& b, Rgba8 col) {
        if (!(a.w > 0) || !(b.w > 0)) return;
        plotLine(img, toPixel(a.x / a.w), toPixel(a.y / a.w), toPixel(b.x / b.w), toPixel(b.y / b.w), col);
    };
    const std::vector<MeshInstance> analytic = tessellateAnalytic(scene);
    // Back faces first, front faces over them.
    for (const bool frontPass : {false, true})
    for (const auto* list : {&scene.meshes, &analytic})
        for (const MeshInstance& inst : *list) {
            if (!inst.mesh) continue;
            const Mesh& m = *inst.mesh;
            const Mat4 mvp = vp * inst.model;
            for (std::size_t t = 0; t < m.triangleCount(); ++t) {
                raster::ClipTriangle tri;
                for (int k = 0; k < 3; ++k)
                    tri.v[std::size_t(k)].position = mvp * Vec4(m.positions[m.indices[3 * t + std::size_t(k)]], 1.0f);
                const double o = raster::homogeneousOrientation(tri.v[0].position, tri.v[1].position, tri.v[2].position);
                if ((o >= 0) != frontPass) continue;
                const Rgba8 col = frontPass ? front : back;
                if (!clipped) {
                    for (int k = 0; k < 3; ++k) edge(tri.v[std::size_t(k)].position, tri.v[std::size_t((k + 1) % 3)].position, col);
                    continue;
                }
                const unsigned all = raster::kClipNear | raster::kClipFar | raster::kClipLeft | raster::kClipRight |
                                     raster::kClipBottom | raster::kClipTop;
                const raster::ClipPolygon p = raster::clipTriangle(tri, 0, all);
                for (int k = 0; k < p.count; ++k)
                    edge(p.v[std::size_t(k)].position, p.v[std::size_t((k + 1) % p.count)].position, col);
            }
        }
    // The view volume's x, y square, drawn last so it stays visible.
    const int lo = toPixel(-1.0f), hi = toPixel(1.0f);
    plotLine(img, lo, lo, hi, lo, box);
    plotLine(img, hi, lo, hi, hi, box);
    plotLine(img, hi, hi, lo, hi, box);
    plotLine(img, lo, hi, lo, lo, box);
    return img;
}

}  // namespace prism
