// The frame drawn in batches of chunks (RasterDebug::batchPrimitives): any budget gives the same
// bytes and statistics as one batch, and the set-up storage held at once stays bounded; the
// vertex stage per group of chunks (vertex windows) gives the bytes of whole vertex buffers.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <numeric>
#include <random>
#include <vector>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "support/same_bytes.h"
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
                test::expectSameFramebuffer(split.framebuffer, whole.framebuffer);
                expectSameStats(split.stats, whole.stats);
                // The renderer's own budget (several batches in wireframe: three lines a triangle).
                const raster::RasterResult own = raster::renderRasterDetailed(s, rs, pool);
                if (wire) {
                    EXPECT_GT(own.batches, 1);
                }
                test::expectSameFramebuffer(own.framebuffer, whole.framebuffer);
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
    test::expectSameFramebuffer(split.framebuffer, whole.framebuffer);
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
    test::expectSameFramebuffer(fresh.framebuffer, whole.framebuffer);

    Framebuffer reused(W, H, packRgba8(200, 10, 10));
    reused.enableDistance();
    for (float& d : reused.depth) d = 0.0f;  // would hide everything if it were not cleared
    const raster::RasterStats stats = raster::renderRasterInto(s, rs, pool, reused);
    test::expectSameFramebuffer(reused, whole.framebuffer);
    expectSameStats(stats, whole.stats);
}

/// Draws of every kind the vertex windows handle: mesh normals and uvs, vertex colours, no
/// normals (Gouraud per corner), two materials in one mesh (per corner with normals), one
/// through the near plane. Each 40 x 60 sphere is three chunks.
Scene windowScene() {
    Scene s = batchScene();
    s.polylines.clear();
    auto coloured = std::make_shared<Mesh>(*test::uvSphere(40, 60));
    for (std::size_t i = 0; i < coloured->positions.size(); ++i)
        coloured->colors.push_back({float(i % 7) / 6.0f, float(i % 5) / 4.0f, float(i % 3) / 2.0f});
    auto faceted = std::make_shared<Mesh>(*test::uvSphere(40, 60));
    faceted->normals.clear();
    auto twoMaterials = std::make_shared<Mesh>(*test::uvSphere(40, 60));
    twoMaterials->materialIds.assign(twoMaterials->triangleCount(), 0);
    for (std::size_t t = 0; t < twoMaterials->triangleCount(); t += 3) twoMaterials->materialIds[t] = 1;
    Material green;
    green.diffuse = {0.1f, 0.8f, 0.2f};
    twoMaterials->materials = {s.materials[0], green};
    const std::shared_ptr<Mesh> meshes[] = {coloured, faceted, twoMaterials};
    for (int i = 0; i < 3; ++i) {
        MeshInstance inst = test::instanceOf(meshes[i]);
        inst.model = translate(Vec3(float(i) - 1.0f, -0.9f, 0.5f)) * scale(Vec3(0.6f));
        s.meshes.push_back(inst);
    }
    return s;
}

std::size_t vertexCount(const Scene& s) {
    std::size_t n = 0;
    for (const MeshInstance& m : s.meshes) n += m.mesh->positions.size();
    return n;
}

TEST(VertexWindows, GiveTheBytesAndStatsOfWholeBuffers) {
    Scene s = windowScene();
    s.lightModel.twoSided = true;  // litBack windowed too
    for (int samples : {1, 4})
        for (ShadeMode shade : {ShadeMode::Gouraud, ShadeMode::Phong, ShadeMode::Flat}) {
            RenderSettings rs;
            rs.width = 161;
            rs.height = 117;
            rs.samples = samples;
            rs.shade = shade;
            rs.cull = CullMode::None;
            rs.wireframe = samples == 4 && shade == ShadeMode::Gouraud;
            rs.wantDistance = rs.wantNormal = rs.wantUv = rs.wantTriangleId = true;
            ThreadPool pool(2);
            raster::RasterDebug debug;
            debug.batchPrimitives = 1;  // a group per chunk
            debug.vertexWindowChunks = 1;  // a window per chunk
            raster::RasterDebug whole = debug;
            whole.wholeVertexBuffers = true;
            const raster::RasterResult a = raster::renderRasterDetailed(s, rs, pool, debug);
            const raster::RasterResult b = raster::renderRasterDetailed(s, rs, pool, whole);
            SCOPED_TRACE(testing::Message() << samples << " samples, shade " << int(shade));
            ASSERT_GT(b.stats.trianglesClipped + b.stats.linesSetUp, 0u);
            test::expectSameFramebuffer(a.framebuffer, b.framebuffer);
            expectSameStats(a.stats, b.stats);
            // Whole: every vertex once, the largest mesh held at most (one draw at a time here).
            EXPECT_EQ(b.verticesShaded, vertexCount(s));
            EXPECT_EQ(b.peakVertices, s.meshes[0].mesh->positions.size());
            // Windows: a third of a mesh or so at once, vertices on window edges twice.
            EXPECT_LT(a.peakVertices, b.peakVertices / 2);
            EXPECT_GT(a.verticesShaded, b.verticesShaded);
            EXPECT_LE(a.verticesShaded, b.verticesShaded * 5 / 4);
        }
}

TEST(VertexWindows, MeshWithoutIndexLocalityIsShadedWhole) {
    // The sphere's vertices shuffled (its triangles unchanged): every chunk's triangles span the
    // whole vertex range, so the draw falls back to one whole buffer.
    const auto sphere = test::uvSphere(60, 100);
    auto shuffled = std::make_shared<Mesh>(*sphere);
    std::vector<std::uint32_t> to(sphere->positions.size());
    std::iota(to.begin(), to.end(), 0u);
    std::shuffle(to.begin(), to.end(), std::mt19937(7));
    for (std::size_t i = 0; i < to.size(); ++i) {
        shuffled->positions[to[i]] = sphere->positions[i];
        shuffled->normals[to[i]] = sphere->normals[i];
        shuffled->uvs[to[i]] = sphere->uvs[i];
    }
    for (std::uint32_t& v : shuffled->indices) v = to[v];
    Scene s;
    s.camera.eye = {0.3f, 0.5f, 3};
    s.meshes.push_back(test::instanceOf(shuffled));
    RenderSettings rs;
    rs.width = 120;
    rs.height = 90;
    rs.wantUv = true;
    ThreadPool pool(2);
    raster::RasterDebug debug;
    debug.batchPrimitives = 1;
    debug.vertexWindowChunks = 1;
    const raster::RasterResult a = raster::renderRasterDetailed(s, rs, pool, debug);
    EXPECT_EQ(a.verticesShaded, shuffled->positions.size());
    EXPECT_EQ(a.peakVertices, shuffled->positions.size());
    // The same bytes as the unshuffled sphere, which is windowed.
    Scene ordered = s;
    ordered.meshes[0] = test::instanceOf(sphere);
    const raster::RasterResult b = raster::renderRasterDetailed(ordered, rs, pool, debug);
    EXPECT_LT(b.peakVertices, sphere->positions.size() / 2);
    test::expectSameFramebuffer(a.framebuffer, b.framebuffer);
    expectSameStats(a.stats, b.stats);
}

TEST(VertexWindows, VertexStorageStaysBoundedAtAnyThreadCount) {
    // 40000 triangles: at the renderer's own budget (groups of 8 chunks), windows of one group,
    // three of up to 16384 triangles.
    Scene s;
    s.camera.eye = {0, 0.4f, 3};
    s.meshes.push_back(test::instanceOf(test::uvSphere(100, 200)));
    const std::size_t nv = s.meshes[0].mesh->positions.size();
    RenderSettings rs;
    rs.width = 160;
    rs.height = 120;
    raster::RasterDebug whole;
    whole.wholeVertexBuffers = true;
    ThreadPool one(1), three(3);
    const raster::RasterResult w = raster::renderRasterDetailed(s, rs, one, whole);
    EXPECT_EQ(w.peakVertices, nv);
    raster::RasterDebug debug;
    debug.vertexWindowChunks = 8;
    const raster::RasterResult a = raster::renderRasterDetailed(s, rs, one, debug);
    const raster::RasterResult b = raster::renderRasterDetailed(s, rs, three, debug);
    EXPECT_LT(a.peakVertices, nv / 2);
    EXPECT_GE(a.verticesShaded, nv);
    EXPECT_LE(a.verticesShaded, nv * 21 / 20);  // two window edges of one row each
    EXPECT_EQ(b.peakVertices, a.peakVertices);
    EXPECT_EQ(b.verticesShaded, a.verticesShaded);
    test::expectSameFramebuffer(a.framebuffer, w.framebuffer);
    test::expectSameFramebuffer(b.framebuffer, w.framebuffer);
    expectSameStats(a.stats, w.stats);
}

}  // namespace
}  // namespace prism
