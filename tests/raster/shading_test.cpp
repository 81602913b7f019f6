// Flat, Gouraud and Phong shading; two-sided lighting; culling modes.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "prism/raster/renderer.h"
#include "prism/shading/illumination.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

/// A large square in the plane z = 0 (normal +Z), seen obliquely, a close point light with a
/// tight highlight: everything Phong must get right per pixel.
Scene litPlane() {
    Scene s;
    s.camera.eye = {0.5f, -3, 2.5f};
    s.camera.target = {0, 0, 0};
    s.camera.up = {0, 0, 1};
    s.camera.fovy = 50;
    s.camera.near = 0.5f;
    s.camera.far = 20;
    Light l;
    l.position = {0.3f, 0.2f, 1.2f, 1};
    l.diffuse = {0.8f, 0.7f, 0.6f};
    l.specular = {1, 1, 1};
    l.linearAttenuation = 0.2f;
    s.lights = {l};
    s.materials[0].diffuse = {0.6f, 0.5f, 0.9f};
    s.materials[0].specular = {0.8f, 0.8f, 0.8f};
    s.materials[0].shininess = 40;
    auto m = test::meshOfTriangles({{-2, -2, 0}, {2, -2, 0}, {2, 2, 0}, {-2, -2, 0}, {2, 2, 0}, {-2, 2, 0}});
    m->normals.assign(6, {0, 0, 1});
    s.meshes.push_back(test::instanceOf(m));
    return s;
}

bool planePointAt(const Scene& s, int W, int H, int x, int y, Vec3d& out) {
    const auto frame = lookAtFrame(Vec3d(s.camera.eye), Vec3d(s.camera.target), Vec3d(s.camera.up));
    const double t = std::tan(radians(double(s.camera.fovy)) / 2), aspect = double(W) / H;
    const double xn = (x + 0.5) / W * 2 - 1, yn = (y + 0.5) / H * 2 - 1;
    const Vec3d dir = frame.u * (xn * t * aspect) + frame.v * (yn * t) - frame.w;
    if (dir.z >= 0) return false;
    out = Vec3d(s.camera.eye) + dir * (-double(s.camera.eye.z) / dir.z);
    return std::fabs(out.x) < 1.98 && std::fabs(out.y) < 1.98;
}

TEST(Shading, PhongEqualsPerPixelBlinnPhongOnAPlane) {
    const int W = 128, H = 96;
    const Scene s = litPlane();
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.shade = ShadeMode::Phong;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, rs, pool);
    int checked = 0, maxDiff = 0;
    std::set<Rgba8> distinct;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            Vec3d p;
            if (!planePointAt(s, W, H, x, y, p)) continue;
            const Vec3 want = blinnPhong(Vec3(p), {0, 0, 1}, s.camera.eye, SurfaceColors::of(s.materials[0]), s.lights,
                                         s.lightModel);
            const Rgba8 w = toRgba8(want), g = fb.pixel(x, y);
            for (int c = 0; c < 3; ++c) maxDiff = std::max(maxDiff, std::abs(int(channel(w, c)) - int(channel(g, c))));
            distinct.insert(g);
            ++checked;
        }
    EXPECT_LE(maxDiff, 1);
    EXPECT_GT(checked, 3000);
    EXPECT_GT(distinct.size(), 100u);  // a real gradient, not a constant
}

TEST(Shading, FlatIsOneEvaluationPerFaceAtTheCentroid) {
    const int W = 128, H = 96;
    Scene s = litPlane();
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.shade = ShadeMode::Flat;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, rs, pool);
    const Mesh& m = *s.meshes[0].mesh;
    std::set<Rgba8> expected;
    for (int t = 0; t < 2; ++t) {
        const Vec3 c = (m.positions[std::size_t(3 * t)] + m.positions[std::size_t(3 * t + 1)] + m.positions[std::size_t(3 * t + 2)]) *
                       (1.0f / 3.0f);
        expected.insert(toRgba8(blinnPhong(c, {0, 0, 1}, s.camera.eye, SurfaceColors::of(s.materials[0]), s.lights, s.lightModel)));
    }
    ASSERT_EQ(expected.size(), 2u);  // the two faces differ
    std::set<Rgba8> got;
    for (Rgba8 c : fb.color)
        if (c != packRgba8(0, 0, 0)) got.insert(c);
    EXPECT_EQ(got, expected);
}

TEST(Shading, GouraudInterpolatesVertexColoursPhongDoesNot) {
    // On a coarse sphere, the highlight falls between vertices: Gouraud smears it, Phong keeps
    // it. The images differ markedly; flat differs from both.
    const int W = 96, H = 96;
    Scene s;
    s.camera.eye = {0, 0, 4};
    s.camera.fovy = 40;
    Light l;
    l.position = {1, 1, 2, 0};
    s.lights = {l};
    s.materials[0].specular = {1, 1, 1};
    s.materials[0].shininess = 60;
    s.meshes.push_back(test::instanceOf(test::uvSphere(8, 12)));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    Framebuffer img[3];
    const ShadeMode modes[3] = {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong};
    for (int i = 0; i < 3; ++i) {
        rs.shade = modes[i];
        img[i] = renderRaster(s, rs, pool);
    }
    auto maxDiff = [&](const Framebuffer& a, const Framebuffer& b) {
        int d = 0;
        for (std::size_t i = 0; i < a.color.size(); ++i)
            for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(channel(a.color[i], c)) - int(channel(b.color[i], c))));
        return d;
    };
    EXPECT_GT(maxDiff(img[1], img[2]), 40);
    EXPECT_GT(maxDiff(img[0], img[1]), 40);
    // Same silhouette in every mode: the same pixels are covered.
    for (std::size_t i = 0; i < img[0].color.size(); ++i) {
        ASSERT_EQ(img[0].depth[i], img[1].depth[i]);
        ASSERT_EQ(img[1].depth[i], img[2].depth[i]);
    }
}

TEST(Shading, GouraudClampsPerVertexBeforeInterpolating) {
    // Vertex colours (as lit) of 2.0 and 0.0 in red: clamped to 1 and 0 first, so the midpoint
    // is 0.5, not 1.
    const int W = 64, H = 8;
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].emission = {0, 0, 0};
    auto m = test::meshOfTriangles({{0, 0, 0}, {64, 0, 0}, {64, 8, 0}, {0, 0, 0}, {64, 8, 0}, {0, 8, 0}});
    m->colors = {{2, 0, 0}, {0, 0, 0}, {0, 0, 0}, {2, 0, 0}, {0, 0, 0}, {2, 0, 0}};
    s.meshes.push_back(test::instanceOf(m));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(1);
    const Framebuffer fb = renderRaster(s, rs, pool);
    EXPECT_NEAR(channel(fb.pixel(31, 4), 0), 0.5 * 255, 3);  // x = 31.5: 1 - 31.5/64 = 0.51
}

TEST(Shading, TwoSidedLightingLightsBackFaces) {
    // A square facing away from the camera (its normal +Z, camera on -Z side), light behind the
    // camera: without two-sided lighting only ambient light reaches it, with it the diffuse too.
    const int W = 32, H = 32;
    Scene s;
    s.camera.eye = {0, 0, -4};
    s.camera.target = {0, 0, 0};
    Light l;
    l.position = {0, 0, -1, 0};
    s.lights = {l};
    auto m = test::meshOfTriangles({{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, -1, 0}, {1, 1, 0}, {-1, 1, 0}});
    m->normals.assign(6, {0, 0, 1});
    s.meshes.push_back(test::instanceOf(m));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.cull = CullMode::None;
    ThreadPool pool(1);
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
        rs.shade = mode;
        s.lightModel.twoSided = false;
        const Rgba8 one = renderRaster(s, rs, pool).pixel(16, 16);
        s.lightModel.twoSided = true;
        const Rgba8 two = renderRaster(s, rs, pool).pixel(16, 16);
        // ka Ia = 0.2 * 0.2 = 0.04 -> 10; plus kd Ld (n.l = 1) = 0.8 -> 214.
        EXPECT_EQ(channel(one, 0), 10) << int(mode);
        EXPECT_EQ(channel(two, 0), 214) << int(mode);
    }
}

TEST(Culling, ModesFollowWindowSpaceWinding) {
    const int W = 32, H = 32;
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 1, 1};
    const std::vector<Vec3> ccw = {{2, 2, 0}, {30, 2, 0}, {16, 30, 0}};
    const std::vector<Vec3> cw = {{2, 2, 0}, {16, 30, 0}, {30, 2, 0}};
    ThreadPool pool(2);
    auto drawn = [&](const std::vector<Vec3>& tri, CullMode mode) {
        Scene sc = s;
        sc.meshes.push_back(test::instanceOf(test::meshOfTriangles(tri)));
        RenderSettings rs;
        rs.width = W;
        rs.height = H;
        rs.cull = mode;
        return renderRaster(sc, rs, pool).pixel(16, 10) == packRgba8(255, 255, 255);
    };
    EXPECT_TRUE(drawn(ccw, CullMode::Back));
    EXPECT_FALSE(drawn(cw, CullMode::Back));
    EXPECT_FALSE(drawn(ccw, CullMode::Front));
    EXPECT_TRUE(drawn(cw, CullMode::Front));
    EXPECT_TRUE(drawn(ccw, CullMode::None));
    EXPECT_TRUE(drawn(cw, CullMode::None));
}

TEST(Culling, ClosedSphereBackCullingDropsAboutHalf) {
    Scene s;
    s.camera.eye = {0, 0, 6};
    s.meshes.push_back(test::instanceOf(test::uvSphere(20, 30)));
    RenderSettings rs;
    rs.width = 64;
    rs.height = 64;
    ThreadPool pool(2);
    const raster::RasterResult back = raster::renderRasterDetailed(s, rs, pool);
    rs.cull = CullMode::None;
    const raster::RasterResult none = raster::renderRasterDetailed(s, rs, pool);
    const double frac = double(back.stats.trianglesCulled) / double(back.stats.trianglesIn);
    // From distance 6 a unit sphere shows a cap of area fraction (1 - 1/6) / 2 = 0.42, so about
    // 58% of the (roughly equal-area) triangles face away.
    EXPECT_GT(frac, 0.5);
    EXPECT_LT(frac, 0.7);
    // Back faces are hidden anyway, except at the silhouette where a back face meets a front
    // face at (nearly) equal depth and rounding may let it win.
    int differ = 0, covered = 0;
    for (std::size_t i = 0; i < back.framebuffer.color.size(); ++i) {
        differ += back.framebuffer.color[i] != none.framebuffer.color[i];
        covered += back.framebuffer.depth[i] < 1.0f;
    }
    EXPECT_LT(differ, covered / 50) << differ << " of " << covered;
    EXPECT_GT(covered, 300);
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(Shading, FaceNormalsOfMirroredInstancesFollowTheNormalMatrix) {
    // A triangle without normals facing +Z, mirrored in x by its model matrix: OpenGL would
    // transform the object-space normal (0, 0, 1) by the normal matrix, giving (0, 0, 1), lit by
    // a light on +Z. (A world-space cross product would point to -Z and leave it dark.)
    Scene s;
    s.camera.eye = {0, 0, 4};
    Light l;
    l.position = {0, 0, 1, 0};
    s.lights = {l};
    MeshInstance inst = test::instanceOf(test::meshOfTriangles({{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}));
    inst.model = scale(Vec3(-1, 1, 1));
    s.meshes.push_back(inst);
    RenderSettings rs;
    rs.width = 32;
    rs.height = 32;
    rs.cull = CullMode::None;  // the mirror turns the winding clockwise
    ThreadPool pool(1);
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
        rs.shade = mode;
        // 0.2 * 0.2 (global ambient) + 0.8 * 1 (diffuse, n.l = 1) = 0.84 -> 214.
        EXPECT_EQ(channel(renderRaster(s, rs, pool).pixel(16, 14), 0), 214) << int(mode);
    }
}

}  // namespace
}  // namespace prism
