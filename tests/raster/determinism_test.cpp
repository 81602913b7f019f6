// The image is the same, byte for byte, at any thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

Scene busyScene() {
    Scene s;
    s.camera.eye = {0.4f, 0.9f, 3.2f};
    s.camera.near = 0.5f;  // clips the nearest sphere
    Light a, b;
    a.position = {1, 2, 3, 0};
    b.position = {-2, 1, 1, 1};
    b.diffuse = {0.3f, 0.6f, 1};
    b.quadraticAttenuation = 0.1f;
    s.lights = {a, b};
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
    s.polylines.push_back({{{-2, -1, 0}, {2, 1, -1}, {0, 2, -2}}, {1, 1, 0}, 2});
    return s;
}

TEST(Determinism, SameBytesAtAnyThreadCount) {
    const Scene s = busyScene();
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong})
        for (int samples : {1, 4})
            for (bool wire : {false, true}) {
                RenderSettings rs;
                rs.width = 203;  // not a multiple of the tile size
                rs.height = 157;
                rs.shade = mode;
                rs.samples = samples;
                rs.wireframe = wire;
                rs.wantDistance = true;
                Framebuffer first;
                for (int threads : {1, 2, 3, 8}) {
                    ThreadPool pool(threads);
                    const Framebuffer fb = renderRaster(s, rs, pool);
                    if (threads == 1) {
                        first = fb;
                        int drawn = 0;
                        for (float d : fb.depth) drawn += d < 1.0f;
                        ASSERT_GT(drawn, 2000);
                        continue;
                    }
                    ASSERT_EQ(fb.color, first.color) << threads << " threads, mode " << int(mode);
                    ASSERT_EQ(fb.depth, first.depth) << threads << " threads";
                    ASSERT_EQ(fb.distance, first.distance) << threads << " threads";
                }
            }
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(Determinism, RenderIntoReusedFramebufferGivesTheSameBytes) {
    const Scene s = busyScene();
    Scene other = busyScene();
    other.background = {0.2f, 0.3f, 0.4f};
    other.meshes.pop_back();
    ThreadPool pool(2);
    Framebuffer reused;
    for (int round = 0; round < 2; ++round)
        for (const Scene* sc : std::initializer_list<const Scene*>{&s, &other})
            for (int samples : {1, 4}) {
                RenderSettings rs;
                rs.width = round ? 120 : 203;
                rs.height = round ? 90 : 157;
                rs.samples = samples;
                rs.wantDistance = round == 0;
                const Framebuffer fresh = renderRaster(*sc, rs, pool);
                raster::renderRasterInto(*sc, rs, pool, reused);
                ASSERT_EQ(reused.width, fresh.width);
                ASSERT_EQ(reused.height, fresh.height);
                ASSERT_EQ(reused.color, fresh.color);
                ASSERT_EQ(reused.depth, fresh.depth);
                ASSERT_EQ(reused.distance, fresh.distance);
            }
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

// The SIMD row kernel (RenderSettings::simd, one sample, no distance AOV) gives the same bytes as
// the scalar loop, for every shading mode, culling mode and thread count; a big screen-filling
// triangle and a fine mesh exercise the full-block and partial-block paths.
TEST(Determinism, SimdAndScalarKernelsGiveTheSameBytes) {
    Scene s = busyScene();
    s.polylines.clear();
    auto quad = std::make_shared<Mesh>();
    quad->positions = {{-3, -3, -1}, {3, -3, -1.5f}, {3, 3, -2}, {-3, 3, -1}};
    quad->normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    quad->indices = {0, 1, 2, 0, 2, 3};
    s.meshes.push_back(test::instanceOf(quad));
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong})
        for (CullMode cull : {CullMode::Back, CullMode::None})
            for (int threads : {1, 2}) {
                RenderSettings rs;
                rs.width = 203;
                rs.height = 157;
                rs.shade = mode;
                rs.cull = cull;
                ThreadPool pool(threads);
                rs.simd = false;
                const Framebuffer scalar = renderRaster(s, rs, pool);
                rs.simd = true;
                const Framebuffer simd = renderRaster(s, rs, pool);
                ASSERT_EQ(simd.color, scalar.color) << "mode " << int(mode) << " cull " << int(cull);
                ASSERT_EQ(simd.depth, scalar.depth) << "mode " << int(mode) << " cull " << int(cull);
            }
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

// Per-pixel Phong runs 8 pixels at a time through blinnPhongOf<Float8> in the SIMD kernel: the
// same bytes as the scalar loop with vertex colours (ambient and diffuse per pixel), two-sided
// lighting (back faces lit with the flipped normal), a spot light, a light close to the surface
// and shininess 0, at 1 and 2 threads.
TEST(Determinism, SimdAndScalarPhongGiveTheSameBytes) {
    Scene s = busyScene();
    s.polylines.clear();
    Light spot;
    spot.position = {0.2f, 0.5f, 2.5f, 1};
    spot.spotDirection = {-0.1f, -0.2f, -1};
    spot.spotCutoff = 25;
    spot.spotExponent = 4;
    spot.specular = {0.4f, 0.9f, 0.4f};
    Light close;
    close.position = {0.9f, 0.1f, 1.9f, 1};
    close.linearAttenuation = 0.5f;
    s.lights.push_back(spot);
    s.lights.push_back(close);
    s.lightModel.twoSided = true;
    s.materials[1].shininess = 0;
    s.materials[1].specular = {0.2f, 0.2f, 0.2f};
    // An open, vertex-coloured sheet seen from both sides, crossing the spheres.
    auto sheet = std::make_shared<Mesh>();
    const int n = 24;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
            const float x = -1.5f + 3.0f * float(i) / n, y = -1.2f + 2.4f * float(j) / n;
            sheet->positions.push_back({x, y, 0.6f * std::sin(2.0f * x) * std::cos(1.5f * y)});
            sheet->normals.push_back(normalize(Vec3(-1.2f * std::cos(2.0f * x) * std::cos(1.5f * y),
                                                    0.9f * std::sin(2.0f * x) * std::sin(1.5f * y), 1.0f)));
            sheet->colors.push_back({float(i) / n, float(j) / n, 0.5f});
        }
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = std::uint32_t(j * (n + 1) + i), b = a + 1, c = a + std::uint32_t(n) + 1, d = c + 1;
            sheet->indices.insert(sheet->indices.end(), {a, b, d, a, d, c});
        }
    MeshInstance inst = test::instanceOf(sheet);
    inst.model = rotate(50.0f, Vec3(1, 0.3f, 0)) * translate(Vec3(0, 0, 0.8f));
    s.meshes.push_back(inst);
    for (int threads : {1, 2}) {
        RenderSettings rs;
        rs.width = 211;
        rs.height = 149;
        rs.shade = ShadeMode::Phong;
        rs.cull = CullMode::None;
        ThreadPool pool(threads);
        rs.simd = false;
        const Framebuffer scalar = renderRaster(s, rs, pool);
        rs.simd = true;
        const Framebuffer simd = renderRaster(s, rs, pool);
        ASSERT_EQ(simd.color, scalar.color) << threads << " threads";
        ASSERT_EQ(simd.depth, scalar.depth) << threads << " threads";
        // The sheet's back is visible and lit: some pixel differs from the background.
        int lit = 0;
        for (std::size_t i = 0; i < simd.color.size(); ++i) lit += simd.depth[i] < 1.0f;
        ASSERT_GT(lit, 5000);
    }
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

// Assembly's vector pre-pass (RenderSettings::simd) rejects triangles 4 at a time with the scalar
// path's own tests: the same bytes and the same counts as the scalar path, on fine meshes whose
// triangles are mostly tiny (no pixel centre, or a zero snapped area), culled, outside the view
// or crossing the near plane, with every cull mode and 1 and 4 samples.
TEST(Determinism, SimdAndScalarAssemblyGiveTheSameBytesAndCounts) {
    Scene s = busyScene();
    s.polylines.clear();
    s.camera.near = 1.2f;  // clips the nearest spheres
    auto fine = test::uvSphere(160, 240);
    for (int i = 0; i < 4; ++i) {
        MeshInstance inst = test::instanceOf(fine);
        // One sphere far away (sub-pixel triangles), one partly outside the view, one behind
        // the camera, one through the near plane.
        const Vec3 at[4] = {{0.3f, 0.2f, -30.0f}, {2.6f, 0.5f, 0.0f}, {0.4f, 0.9f, 6.0f}, {0.4f, 0.7f, 2.4f}};
        inst.model = translate(at[i]) * scale(Vec3(0.9f));
        inst.material = i % 2;
        s.meshes.push_back(inst);
    }
    for (int samples : {1, 4})
        for (CullMode cull : {CullMode::Back, CullMode::Front, CullMode::None})
            for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud}) {
                RenderSettings rs;
                rs.width = 173;
                rs.height = 131;
                rs.samples = samples;
                rs.cull = cull;
                rs.shade = mode;
                ThreadPool pool(2);
                rs.simd = false;
                const raster::RasterResult scalar = raster::renderRasterDetailed(s, rs, pool);
                rs.simd = true;
                const raster::RasterResult simd = raster::renderRasterDetailed(s, rs, pool);
                const std::string where =
                    "samples " + std::to_string(samples) + " cull " + std::to_string(int(cull));
                ASSERT_EQ(simd.framebuffer.color, scalar.framebuffer.color) << where;
                ASSERT_EQ(simd.framebuffer.depth, scalar.framebuffer.depth) << where;
                const raster::RasterStats &a = simd.stats, &b = scalar.stats;
                EXPECT_EQ(a.trianglesIn, b.trianglesIn) << where;
                EXPECT_EQ(a.trianglesCulled, b.trianglesCulled) << where;
                EXPECT_EQ(a.trianglesOutside, b.trianglesOutside) << where;
                EXPECT_EQ(a.trianglesClipped, b.trianglesClipped) << where;
                EXPECT_EQ(a.trianglesSetUp, b.trianglesSetUp) << where;
                EXPECT_EQ(a.samplesPassed, b.samplesPassed) << where;
                // The scene reaches every reject: outside, culled, clipped, and far fewer
                // triangles set up than submitted.
                EXPECT_GT(b.trianglesOutside, 10000u) << where;
                if (cull != CullMode::Back) {
                    EXPECT_GT(b.trianglesClipped, 50u) << where;  // the near plane cuts back faces
                }
                if (cull != CullMode::None) {
                    EXPECT_GT(b.trianglesCulled, 30000u) << where;
                }
                EXPECT_LT(b.trianglesSetUp * 2, b.trianglesIn) << where;
            }
}

}  // namespace
}  // namespace prism
