// The frame drawn in batches of chunks (RasterDebug::batchPrimitives): any budget gives the same
// bytes and statistics as one batch, and the set-up storage held at once stays bounded.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

/// Several draws of several chunks each (a 40 x 60 sphere is 4800 triangles), overlapping, one
/// one crossing the near plane, a second material, and polylines (one anti-aliased) drawn last.
Scene batchScene() {
    Scene s;
    s.camera.eye = {0.4f, 0.9f, 3.2f};
    s.camera.near = 1.2f;
    Light a;
    a.position = {1, 2, 3, 0};
    s.lights = {a};
    s.materials[0].specular = {0.7f, 0.7f, 0.7f};
    s.materials[0].shininess = 30;
    Material red;
    red.diffuse = {0.9f, 0.2f, 0.1f};
    s.materials.push_back(red);
    auto sphere = test::uvSphere(40, 60);
    for (int i = 0; i < 3; ++i) {
        MeshInstance inst = test::instanceOf(sphere);
        inst.model = translate(Vec3(float(i) - 1.0f, 0.0f, -float(i) * 0.7f + 1.6f)) * scale(Vec3(0.8f));
        inst.material = i % 2;
        s.meshes.push_back(inst);
    }
    MeshInstance cut = test::instanceOf(sphere);  // through the near plane
    cut.model = translate(Vec3(0.4f, 0.7f, 2.4f)) * scale(Vec3(0.9f));
    s.meshes.push_back(cut);
    s.polylines.push_back({{{-2, -1, 0}, {2, 1, -1}, {0, 2, -2}}, {1, 1, 0}, 2});
    Polyline smooth{{{-1.5f, 1, 0.5f}, {1.5f, -0.5f, -0.5f}}, {0, 1, 1}, 3};
    smooth.antialiased = true;
    s.polylines.push_back(smooth);
    return s;
}

void expectSameStats(const raster::RasterStats& a, const raster::RasterStats& b) {
    EXPECT_EQ(a.trianglesIn, b.trianglesIn);
    EXPECT_EQ(a.trianglesCulled, b.trianglesCulled);
    EXPECT_EQ(a.trianglesOutside, b.trianglesOutside);
    EXPECT_EQ(a.trianglesClipped, b.trianglesClipped);
    EXPECT_EQ(a.trianglesSetUp, b.trianglesSetUp);
    EXPECT_EQ(a.linesSetUp, b.linesSetUp);
    EXPECT_EQ(a.samplesPassed, b.samplesPassed);
}

template <typename T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameImage(const Framebuffer& a, const Framebuffer& b) {
    EXPECT_TRUE(sameBytes(a.color, b.color));
    EXPECT_TRUE(sameBytes(a.depth, b.depth));
    EXPECT_TRUE(sameBytes(a.distance, b.distance));
    EXPECT_TRUE(sameBytes(a.normal, b.normal));
    EXPECT_TRUE(sameBytes(a.uv, b.uv));
    EXPECT_TRUE(sameBytes(a.triangleId, b.triangleId));
}

TEST(Batching, ManyBatchesGiveTheBytesAndStatsOfOne) {
    const Scene s = batchScene();
    for (int samples : {1, 4})
        for (bool wire : {false, true}) {
            RenderSettings rs;
            rs.width = 203;  // not a multiple of the tile size
            rs.height = 157;
            rs.samples = samples;
            rs.wireframe = wire;
            rs.shade = wire ? ShadeMode::Gouraud : ShadeMode::Phong;
            rs.cull = CullMode::None;  // the near plane cuts faces of both sides
            rs.wantDistance = rs.wantNormal = rs.wantUv = rs.wantTriangleId = true;
            ThreadPool one(1);
            raster::RasterDebug oneBatch;
            oneBatch.batchPrimitives = std::size_t(1) << 30;
            const raster::RasterResult whole = raster::renderRasterDetailed(s, rs, one, oneBatch);
            ASSERT_EQ(whole.batches, 1);
            if (!wire) {
                ASSERT_GT(whole.stats.trianglesClipped, 0u);
            }
            ASSERT_GT(whole.stats.linesSetUp, 0u);
            for (int threads : {1, 3}) {
                ThreadPool pool(threads);
                raster::RasterDebug debug;
                debug.batchPrimitives = 1;  // a batch per non-empty chunk
                const raster::RasterResult split = raster::renderRasterDetailed(s, rs, pool, debug);
                SCOPED_TRACE(testing::Message() << samples << " samples, wireframe " << wire << ", " << threads
                                                << " threads");
                EXPECT_GE(split.batches, 6);
                EXPECT_LT(split.peakBatchPrimitives, whole.peakBatchPrimitives);
                expectSameImage(split.framebuffer, whole.framebuffer);
                expectSameStats(split.stats, whole.stats);
                // The renderer's own budget (several batches in wireframe: three lines a triangle).
                const raster::RasterResult own = raster::renderRasterDetailed(s, rs, pool);
                if (wire) {
                    EXPECT_GT(own.batches, 1);
                }
                expectSameImage(own.framebuffer, whole.framebuffer);
                expectSameStats(own.stats, whole.stats);
            }
        }
}

TEST(Batching, SmallScenesAreOneBatch) {
    Scene s = batchScene();
    RenderSettings rs;
    rs.width = 320;
    rs.height = 240;
    ThreadPool pool(2);
    const raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.batches, 1);
    EXPECT_GT(r.stats.trianglesSetUp, 2000u);
    // All of them held at once (setup also counts the triangles it drops for covering no pixel
    // centre).
    EXPECT_GT(r.peakBatchPrimitives, 2000u);
    EXPECT_LE(r.peakBatchPrimitives, r.stats.trianglesSetUp + r.stats.linesSetUp);
}

TEST(Batching, CoverageCountsAreTheSameInBatches) {
    const Scene s = batchScene();
    RenderSettings rs;
    rs.width = 150;
    rs.height = 100;
    rs.samples = 4;
    ThreadPool pool(2);
    raster::RasterDebug debug;
    debug.countCoverage = true;
    const raster::RasterResult whole = raster::renderRasterDetailed(s, rs, pool, debug);
    debug.batchPrimitives = 1000;
    const raster::RasterResult split = raster::renderRasterDetailed(s, rs, pool, debug);
    EXPECT_GT(split.batches, 2);
    ASSERT_EQ(split.coverage.size(), whole.coverage.size());
    EXPECT_TRUE(split.coverage == whole.coverage);
    std::uint64_t covered = 0;
    for (std::uint32_t c : whole.coverage) covered += c;
    EXPECT_GT(covered, 10000u);
}

TEST(Batching, SetUpStorageStaysWithinTheBudget) {
    // 4 samples (no pixel-centre rejection) and no clipping: each chunk keeps at most one set-up
    // triangle per input triangle, so a batch holds less than the budget plus one chunk.
    Scene s;
    s.camera.eye = {0, 0, 3};
    s.meshes.push_back(test::instanceOf(test::uvSphere(100, 200)));
    RenderSettings rs;
    rs.width = 160;
    rs.height = 120;
    rs.samples = 4;
    ThreadPool pool(2);
    const raster::RasterResult whole = raster::renderRasterDetailed(s, rs, pool);
    ASSERT_EQ(whole.stats.trianglesClipped, 0u);
    ASSERT_GT(whole.stats.trianglesSetUp, 8000u);
    EXPECT_EQ(whole.peakBatchPrimitives, whole.stats.trianglesSetUp);
    raster::RasterDebug debug;
    debug.batchPrimitives = 3000;
    const raster::RasterResult split = raster::renderRasterDetailed(s, rs, pool, debug);
    EXPECT_LT(split.peakBatchPrimitives, debug.batchPrimitives + std::size_t(raster::kChunkTriangles));
    EXPECT_GE(split.peakBatchPrimitives, debug.batchPrimitives);
    EXPECT_GE(std::uint64_t(split.batches) * (debug.batchPrimitives + raster::kChunkTriangles), whole.stats.trianglesSetUp);
    expectSameImage(split.framebuffer, whole.framebuffer);
    expectSameStats(split.stats, whole.stats);
}

TEST(Batching, ReusedFramebufferIsClearedByTheFirstBatchOnly) {
    // More set-up lines than the default budget (a wireframe grid of 2 x 120 x 80 triangles, ten chunks),
    // drawn into a framebuffer holding another image: the first batch clears each tile, later
    // ones draw on top.
    std::vector<Vec3> corners;
    const int nx = 120, ny = 80;
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const float x0 = 2.0f + float(i), y0 = 2.0f + float(j), x1 = x0 + 1.0f, y1 = y0 + 1.0f;
            for (const Vec3& p : {Vec3(x0, y0, 0), Vec3(x1, y0, 0), Vec3(x1, y1, 0), Vec3(x0, y0, 0), Vec3(x1, y1, 0),
                                  Vec3(x0, y1, 0)})
                corners.push_back(p);
        }
    const int W = 130, H = 90;
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles(corners)));
    s.background = {0.1f, 0.2f, 0.3f};
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.wireframe = true;
    rs.wantDistance = true;
    ThreadPool pool(2);
    const raster::RasterResult fresh = raster::renderRasterDetailed(s, rs, pool);
    ASSERT_GT(fresh.batches, 1);
    raster::RasterDebug oneBatch;
    oneBatch.batchPrimitives = std::size_t(1) << 30;
    const raster::RasterResult whole = raster::renderRasterDetailed(s, rs, pool, oneBatch);
    ASSERT_EQ(whole.batches, 1);
    expectSameImage(fresh.framebuffer, whole.framebuffer);

    Framebuffer reused(W, H, packRgba8(200, 10, 10));
    reused.enableDistance();
    for (float& d : reused.depth) d = 0.0f;  // would hide everything if it were not cleared
    const raster::RasterStats stats = raster::renderRasterInto(s, rs, pool, reused);
    expectSameImage(reused, whole.framebuffer);
    expectSameStats(stats, whole.stats);
}

}  // namespace
}  // namespace prism
