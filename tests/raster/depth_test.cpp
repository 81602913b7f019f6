// Depth: the z-buffer (GL_LESS) removes hidden surfaces whatever the draw order, and window depth
// equals the hand-computed value of OpenGL's depth transform.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

/// An unlit scene in which each triangle shows its own material's ambient colour exactly.
Scene unlitScene(int W, int H) {
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    return s;
}

std::shared_ptr<Mesh> coloredTriangles(const std::vector<Vec3>& corners, const std::vector<Vec3>& colors) {
    auto m = test::meshOfTriangles(corners);
    for (std::size_t t = 0; t < colors.size(); ++t) {
        Material mat;
        mat.ambient = colors[t];
        mat.diffuse = {0, 0, 0};
        m->materials.push_back(mat);
        m->materialIds.push_back(std::int32_t(t));
    }
    return m;
}

TEST(Depth, NearerTriangleWinsRegardlessOfOrder) {
    const int W = 80, H = 60;
    // Red at world z = 0.5 (nearer: window depth 0.25), blue at z = -0.5 (depth 0.75).
    const std::vector<Vec3> red = {{5, 5, 0.5f}, {60, 5, 0.5f}, {30, 55, 0.5f}};
    const std::vector<Vec3> blue = {{20, 2, -0.5f}, {75, 10, -0.5f}, {50, 58, -0.5f}};
    for (int order = 0; order < 2; ++order) {
        std::vector<Vec3> corners = order ? red : blue;
        const std::vector<Vec3>& second = order ? blue : red;
        corners.insert(corners.end(), second.begin(), second.end());
        const std::vector<Vec3> colors = order ? std::vector<Vec3>{{1, 0, 0}, {0, 0, 1}} : std::vector<Vec3>{{0, 0, 1}, {1, 0, 0}};
        Scene s = unlitScene(W, H);
        s.meshes.push_back(test::instanceOf(coloredTriangles(corners, colors)));
        RenderSettings rs;
        rs.width = W;
        rs.height = H;
        ThreadPool pool(2);
        const Framebuffer fb = renderRaster(s, rs, pool);
        // The reference takes window depth: (1 - z_world) / 2 for the screen camera.
        auto win = [](Vec3 p) { return Vec3{p.x, p.y, (1 - p.z) / 2}; };
        const test::RefImage ref = test::referenceRender(
            {{{win(red[0]), win(red[1]), win(red[2])}, packRgba8(255, 0, 0)},
             {{win(blue[0]), win(blue[1]), win(blue[2])}, packRgba8(0, 0, 255)}},
            W, H, packRgba8(0, 0, 0));
        int redWins = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                ASSERT_EQ(fb.pixel(x, y), ref.color[fb.index(x, y)]) << x << "," << y << " order " << order;
                if (fb.pixel(x, y) == packRgba8(255, 0, 0)) {
                    ++redWins;
                    EXPECT_NEAR(fb.depth[fb.index(x, y)], 0.25f, 1e-6f);
                }
            }
        EXPECT_GT(redWins, 1000);
    }
}

TEST(Depth, RandomLayersMatchReferenceZBuffer) {
    const int W = 190, H = 130;
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> ux(-20, float(W) + 20), uy(-20, float(H) + 20);
    std::vector<Vec3> corners, colors;
    std::vector<test::RefTriangle> ref;
    for (int t = 0; t < 150; ++t) {
        // Distinct constant depths, so there are no ties.
        const float z = -0.9f + 1.8f * float(t * 37 % 150) / 150.0f;
        Vec3 p[3];
        for (Vec3& q : p) q = {std::round(ux(rng) * 256) / 256, std::round(uy(rng) * 256) / 256, z};
        corners.insert(corners.end(), {p[0], p[1], p[2]});
        const Vec3 c{float(t % 5 * 60) / 255.0f, float(t % 7 * 40) / 255.0f, float(t % 3 * 120) / 255.0f};
        colors.push_back(c);
        ref.push_back({{p[0], p[1], p[2]}, toRgba8(c)});
        ref.back().p[0].z = ref.back().p[1].z = ref.back().p[2].z = (1 - z) / 2;  // window depth
    }
    Scene s = unlitScene(W, H);
    s.meshes.push_back(test::instanceOf(coloredTriangles(corners, colors)));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.cull = CullMode::None;
    ThreadPool pool(3);
    const Framebuffer fb = renderRaster(s, rs, pool);
    const test::RefImage img = test::referenceRender(ref, W, H, packRgba8(0, 0, 0));
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        ASSERT_EQ(fb.color[i], img.color[i]) << "pixel " << i % W << "," << i / W;
        ASSERT_NEAR(fb.depth[i], img.depth[i], 1e-6f) << "pixel " << i % W << "," << i / W;
    }
}

TEST(Depth, WindowDepthMatchesHandComputedPerspectiveDepth) {
    // A plane tilted about the x axis, seen through gluPerspective(60, 1, 1, 20): at every covered
    // pixel the depth buffer holds (z_ndc + 1) / 2 of the visible point, with
    // z_ndc = (f + n) / (f - n) + 2 f n / ((f - n) z_eye).
    const int W = 96, H = 96;
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.fovy = 60;
    s.camera.near = 1;
    s.camera.far = 20;
    // The plane through (0, 0, -6) with normal (0, sin a, cos a): z = -6 - tan(a) y.
    const float a = 0.6f, tanA = std::tan(a);
    auto P = [&](float x, float y) { return Vec3{x, y, -6 - tanA * y}; };
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles({P(-3, -3), P(3, -3), P(3, 3), P(-3, -3), P(3, 3), P(-3, 3)})));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, rs, pool);
    const double n = 1, f = 20, t = std::tan(kPi / 6);  // tan(fovy / 2)
    int covered = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float d = fb.depth[fb.index(x, y)];
            if (d == 1.0f) continue;
            ++covered;
            // The eye ray through the pixel centre: (xn t, yn t, -1) scaled to meet the plane.
            const double yn = (y + 0.5) / H * 2 - 1;  // depth does not depend on x here
            const double dy = yn * t;
            const double s0 = -6.0 / (-1.0 + tanA * dy);  // -s = -6 - tanA * s * dy
            const double zEye = -s0;
            const double zNdc = (f + n) / (f - n) + 2 * f * n / ((f - n) * zEye);
            ASSERT_NEAR(d, (zNdc + 1) / 2, 2e-6) << x << "," << y;
        }
    EXPECT_GT(covered, W * H / 4);
}

}  // namespace
}  // namespace prism
