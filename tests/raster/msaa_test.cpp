// Multisampling: fractional coverage on edges, full coverage inside, watertight per sample,
// and the supported sample counts.
#include <gtest/gtest.h>

#include <set>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "prism/util/error.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

Scene whiteTriangle(int W, int H, const std::vector<Vec3>& corners) {
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 1, 1};
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles(corners)));
    return s;
}

TEST(Msaa, EdgePixelsGetFractionalCoverage) {
    const int W = 64, H = 64;
    // A thin-sloped edge: many pixels are partly covered.
    const Scene s = whiteTriangle(W, H, {{3.3f, 4.1f, 0}, {60.7f, 20.2f, 0}, {10.2f, 59.9f, 0}});
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.samples = 4;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, rs, pool);
    std::set<int> levels;
    int partial = 0;
    for (Rgba8 c : fb.color) {
        levels.insert(channel(c, 0));
        if (channel(c, 0) > 0 && channel(c, 0) < 255) ++partial;
        // All four samples of a pixel average to k / 4 of white.
        const int v = channel(c, 0);
        EXPECT_TRUE(v == 0 || v == 64 || v == 128 || v == 191 || v == 255) << v;
    }
    EXPECT_EQ(levels, (std::set<int>{0, 64, 128, 191, 255}));  // rotated grid: 5 levels
    EXPECT_GT(partial, 60);
    EXPECT_EQ(fb.pixel(20, 25), packRgba8(255, 255, 255));  // interior
    EXPECT_EQ(fb.pixel(62, 62), packRgba8(0, 0, 0));        // outside

    // Without multisampling the same edges are hard.
    rs.samples = 1;
    const Framebuffer hard = renderRaster(s, rs, pool);
    for (Rgba8 c : hard.color) EXPECT_TRUE(channel(c, 0) == 0 || channel(c, 0) == 255);
}

TEST(Msaa, GridCoversEverySampleOnce) {
    const int W = 96, H = 80;
    std::vector<Vec3> corners;
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 8; ++i) {
            const Vec3 a{3.3f + 11.1f * i, 2.7f + 12.7f * j, 0}, b = a + Vec3(11.1f, 0, 0), c = a + Vec3(0, 12.7f, 0),
                       d = a + Vec3(11.1f, 12.7f, 0);
            corners.insert(corners.end(), {a, b, d, a, d, c});
        }
    for (int samples : {2, 4, 8}) {
        Scene s = whiteTriangle(W, H, corners);
        RenderSettings rs;
        rs.width = W;
        rs.height = H;
        rs.samples = samples;
        ThreadPool pool(2);
        raster::RasterDebug dbg;
        dbg.countCoverage = true;
        const raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool, dbg);
        ASSERT_EQ(r.coverage.size(), std::size_t(W * H * samples));
        for (int y = 6; y < 72; ++y)
            for (int x = 6; x < 88; ++x)
                for (int k = 0; k < samples; ++k)
                    ASSERT_EQ(r.coverage[std::size_t((y * W + x) * samples + k)], 1u) << x << "," << y << " s" << k;
    }
}

TEST(Msaa, PixelAlignedRectangleIsIdenticalWithAndWithoutMsaa) {
    const int W = 40, H = 40;
    const Scene s = whiteTriangle(W, H, {{5, 5, 0}, {30, 5, 0}, {30, 30, 0}, {5, 5, 0}, {30, 30, 0}, {5, 30, 0}});
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    const Framebuffer one = renderRaster(s, rs, pool);
    rs.samples = 4;
    const Framebuffer four = renderRaster(s, rs, pool);
    EXPECT_EQ(one.color, four.color);
    EXPECT_EQ(one.depth, four.depth);
}

TEST(Msaa, UnsupportedSampleCountsAreErrors) {
    const Scene s = whiteTriangle(8, 8, {{1, 1, 0}, {7, 1, 0}, {1, 7, 0}});
    RenderSettings rs;
    rs.width = 8;
    rs.height = 8;
    ThreadPool pool(1);
    for (int n : {0, 3, 5, 16, -1}) {
        rs.samples = n;
        EXPECT_THROW(renderRaster(s, rs, pool), Error) << n;
    }
    EXPECT_EQ(raster::samplePattern(4).size(), 4u);
    // Rotated grid: four distinct columns and four distinct rows.
    std::set<int> xs, ys;
    for (auto p : raster::samplePattern(4)) xs.insert(p[0]), ys.insert(p[1]);
    EXPECT_EQ(xs.size(), 4u);
    EXPECT_EQ(ys.size(), 4u);
}

}  // namespace
}  // namespace prism

#include "raster/tile.h"

namespace prism {
namespace {

TEST(Quantize, FastPathEqualsToRgba8) {
    // The rasterizer's inline quantizer must give toRgba8's bytes exactly, ties included.
    std::vector<float> values = {0.0f, 1.0f, -1.0f, 2.0f, 0.5f / 255.0f, 1.5f / 255.0f, 127.5f / 255.0f, 0.5f,
                                 std::nextafter(0.5f, 0.0f), std::nanf("")};
    for (int i = 0; i <= 100000; ++i) values.push_back(float(i) / 100000.0f);
    for (int k = 0; k <= 255; ++k) {
        const float mid = (float(k) + 0.5f) / 255.0f;
        values.insert(values.end(), {mid, std::nextafter(mid, 0.0f), std::nextafter(mid, 1.0f)});
    }
    for (float v : values) {
        const Vec3 c{v, 1.0f - v, v * 0.5f};
        ASSERT_EQ(raster::quantizeRgba8(c), toRgba8(c)) << v;
    }
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(Settings, BadImageSizesAreErrors) {
    Scene s;
    ThreadPool pool(1);
    for (auto [w, h] : {std::pair{0, 10}, {10, -3}, {9000, 10}, {10, 8193}}) {
        RenderSettings rs;
        rs.width = w;
        rs.height = h;
        EXPECT_THROW(renderRaster(s, rs, pool), Error) << w << "x" << h;
        Framebuffer fb;
        EXPECT_THROW(raster::renderRasterInto(s, rs, pool, fb), Error) << w << "x" << h;
    }
}

}  // namespace
}  // namespace prism
