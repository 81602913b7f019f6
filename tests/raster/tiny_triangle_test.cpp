// The tiny-triangle path of the one-sample rasterizer (drawTriangle1: bounds in the tile of at
// most RasterDebug::tinyTrianglePixels pixels take the scalar per-pixel loop, without the row
// kernel's per-triangle constants or the block tests) gives the bytes of the general path:
// colour, depth and every AOV, for sub-pixel, 1-, 2- and 4-pixel triangles on pixel centres and
// pixel edges (the fill rule), flat, Gouraud and Phong, depth ties, SIMD on and off.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "prism/raster/renderer.h"
#include "support/same_bytes.h"
#include "support/raster_reference.h"

namespace prism {
namespace {


/// Loose screen-space triangles (screenCamera: x, y in pixels) of the sizes a fine mesh makes:
/// sub-pixel, 1, 2 and 4 pixels across, with corners on pixel centres, on pixel edges or
/// jittered, each with its own vertex colours and normals; every tenth is drawn twice at the
/// same depth in another colour (a depth tie: GL_LESS keeps the first).
std::shared_ptr<Mesh> tinyTriangles(int W, int H) {
    auto m = std::make_shared<Mesh>();
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    const float sizes[] = {0.4f, 1.0f, 2.0f, 4.0f};
    auto vertex = [&](Vec3 p, Vec3 n, Vec3 c) {
        m->indices.push_back(std::uint32_t(m->positions.size()));
        m->positions.push_back(p);
        m->normals.push_back(normalize(n));
        m->colors.push_back(c);
        m->uvs.push_back({p.x / float(W), p.y / float(H)});
    };
    for (int i = 0; i < 3000; ++i) {
        const float s = sizes[i % 4];
        // Anchor on a pixel centre, a pixel corner, or anywhere (the tile seams at 64 included).
        float x = float(int(u(rng) * float(W - 6)) + 1), y = float(int(u(rng) * float(H - 6)) + 1);
        if (i % 3 == 0) x += 0.5f, y += 0.5f;
        if (i % 3 == 2) x += u(rng), y += u(rng);
        const float z = u(rng) - 0.5f, dz = 0.1f * (u(rng) - 0.5f);
        // Right triangles with axis-aligned edges through centres and corners, and slanted ones.
        const bool slanted = i % 2;
        const Vec3 p0{x, y, z}, p1{x + s, slanted ? y + 0.5f * s : y, z + dz}, p2{slanted ? x + 0.3f * s : x, y + s, z - dz};
        const bool ccw = i % 5 != 0;  // some back faces
        const int copies = i % 10 == 0 ? 2 : 1;
        for (int c = 0; c < copies; ++c) {
            const Vec3 col{u(rng), u(rng), u(rng)};
            const Vec3 n0{u(rng) - 0.5f, u(rng) - 0.5f, 1}, n1{u(rng) - 0.5f, 0.2f, 1}, n2{0.3f, u(rng) - 0.5f, 1};
            vertex(p0, n0, col);
            vertex(ccw ? p1 : p2, n1, Vec3(1, 1, 1) - col);
            vertex(ccw ? p2 : p1, n2, col * 0.5f);
        }
    }
    return m;
}

Scene tinyScene(int W, int H) {
    Scene s;
    s.camera = test::screenCamera(W, H);
    Light a, b;
    a.position = {0.3f, 0.5f, 1, 0};
    b.position = {float(W) / 3, float(H) / 2, 3, 1};
    b.diffuse = {0.3f, 0.6f, 1};
    b.specular = {0.8f, 0.8f, 0.8f};
    s.lights = {a, b};
    s.materials[0].specular = {0.7f, 0.7f, 0.7f};
    s.materials[0].shininess = 20;
    s.meshes.push_back(test::instanceOf(tinyTriangles(W, H)));
    // A fine sphere in perspective: tiny triangles with perspective-correct weights.
    MeshInstance inst = test::instanceOf(test::uvSphere(60, 90, 20.0f));
    inst.model = translate(Vec3(float(W) * 0.7f, float(H) * 0.5f, -0.8f));
    s.meshes.push_back(inst);
    return s;
}

struct Variant {
    ShadeMode shade;
    bool simd, aovs, twoSided;
    int samples;
};

TEST(TinyTriangles, TinyPathGivesTheGeneralPathsBytes) {
    const int W = 150, H = 90;  // three tiles across, two down: triangles on the tile seams
    const Scene scene = tinyScene(W, H);
    ThreadPool pool(1);
    std::vector<Variant> variants;
    for (ShadeMode shade : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong})
        for (bool simd : {true, false})
            for (bool aovs : {false, true}) variants.push_back({shade, simd, aovs, shade == ShadeMode::Phong, 1});
    variants.push_back({ShadeMode::Gouraud, true, true, false, 4});  // MSAA: the tiny path does not apply
    for (const Variant& v : variants) {
        RenderSettings rs;
        rs.width = W;
        rs.height = H;
        rs.cull = CullMode::None;
        rs.shade = v.shade;
        rs.simd = v.simd;
        rs.samples = v.samples;
        rs.wantDistance = rs.wantNormal = rs.wantUv = rs.wantTriangleId = v.aovs;
        raster::RasterDebug general;
        general.tinyTrianglePixels = 0;
        Scene sc = scene;
        sc.lightModel.twoSided = v.twoSided;  // back faces lit with the flipped normal (Phong lanes' flipNormal)
        const raster::RasterResult ref = raster::renderRasterDetailed(sc, rs, pool, general);
        const Framebuffer& a = ref.framebuffer;
        int drawn = 0;
        for (float d : a.depth) drawn += d < 1.0f;
        ASSERT_GT(drawn, W * H / 3);
        // 1: sub-pixel and one-pixel bounds only; the default threshold; every triangle.
        for (int tiny : {1, -1, 1 << 20}) {
            raster::RasterDebug debug;
            debug.tinyTrianglePixels = tiny;
            const raster::RasterResult r = raster::renderRasterDetailed(sc, rs, pool, debug);
            const Framebuffer& b = r.framebuffer;
            SCOPED_TRACE(::testing::Message() << "shade " << int(v.shade) << " simd " << v.simd << " aovs " << v.aovs
                                              << " samples " << v.samples << " tiny " << tiny);
            EXPECT_EQ(r.stats.samplesPassed, ref.stats.samplesPassed);
            test::expectSameFramebuffer(a, b);
        }
    }
}

TEST(TinyTriangles, TinyPathKeepsTheFillRule) {
    // A grid of 1-, 2- and 4-pixel squares (two triangles each) with corners on pixel corners
    // and on pixel centres: with the tiny path every pixel is covered exactly as without it.
    for (float cell : {1.0f, 2.0f, 4.0f})
        for (float offset : {0.0f, 0.5f}) {
            std::vector<Vec3> c;
            for (float y = 2 + offset; y + cell < 60; y += cell)
                for (float x = 2 + offset; x + cell < 90; x += cell) {
                    const Vec3 p00{x, y, 0}, p10{x + cell, y, 0}, p01{x, y + cell, 0}, p11{x + cell, y + cell, 0};
                    c.insert(c.end(), {p00, p10, p11, p00, p11, p01});
                }
            Scene scene;
            scene.camera = test::screenCamera(96, 64);
            scene.meshes.push_back(test::instanceOf(test::meshOfTriangles(c)));
            RenderSettings rs;
            rs.width = 96;
            rs.height = 64;
            rs.cull = CullMode::None;
            ThreadPool pool(1);
            raster::RasterDebug general, tiny;
            general.countCoverage = tiny.countCoverage = true;
            general.tinyTrianglePixels = 0;
            tiny.tinyTrianglePixels = 1 << 20;
            const auto a = raster::renderRasterDetailed(scene, rs, pool, general).coverage;
            const auto b = raster::renderRasterDetailed(scene, rs, pool, tiny).coverage;
            ASSERT_EQ(a.size(), b.size());
            int once = 0;
            for (std::size_t i = 0; i < a.size(); ++i) {
                ASSERT_EQ(a[i], b[i]) << "pixel " << i % 96 << "," << i / 96 << " cell " << cell << " offset " << offset;
                ASSERT_LE(b[i], 1u);
                once += int(b[i]);
            }
            EXPECT_GT(once, 80 * 50);
        }
}

}  // namespace
}  // namespace prism
