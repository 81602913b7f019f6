// Perspective-correct interpolation: colours and world positions (through the distance AOV) on a
// tilted quad against their analytic values.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

/// The floor y = -1 seen from the origin looking down -Z at 45 degrees: strongly tilted.
Scene tiltedFloor(bool withColors) {
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, -1, -1};
    s.camera.fovy = 60;
    s.camera.near = 0.1f;
    s.camera.far = 100;
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 1, 1};
    s.materials[0].diffuse = {0, 0, 0};
    auto m = test::meshOfTriangles({{-4, -1, -1}, {4, -1, -1}, {4, -1, -12}, {-4, -1, -1}, {4, -1, -12}, {-4, -1, -12}});
    if (withColors) {
        // Colours affine in world position: r = (x + 4) / 8, g = (-z - 1) / 11, b = 0.25.
        for (const Vec3& p : m->positions) m->colors.push_back({(p.x + 4) / 8, (-p.z - 1) / 11, 0.25f});
    }
    s.meshes.push_back(test::instanceOf(m));
    return s;
}

/// The floor point seen through the centre of pixel (x, y), or nothing.
bool floorPointAt(const Scene& s, int W, int H, int x, int y, Vec3d& out) {
    const auto frame = lookAtFrame(Vec3d(s.camera.eye), Vec3d(s.camera.target), Vec3d(s.camera.up));
    const double t = std::tan(radians(double(s.camera.fovy)) / 2), aspect = double(W) / H;
    const double xn = (x + 0.5) / W * 2 - 1, yn = (y + 0.5) / H * 2 - 1;
    const Vec3d dir = frame.u * (xn * t * aspect) + frame.v * (yn * t) - frame.w;
    if (dir.y >= 0) return false;
    const double k = (-1.0 - s.camera.eye.y) / dir.y;
    out = Vec3d(s.camera.eye) + dir * k;
    return out.x > -4 && out.x < 4 && out.z < -1 && out.z > -12;
}

TEST(Interpolation, ColorsArePerspectiveCorrect) {
    const int W = 120, H = 90;
    const Scene s = tiltedFloor(true);
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, rs, pool);
    int checked = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            Vec3d p;
            if (!floorPointAt(s, W, H, x, y, p)) continue;
            // Stay one pixel away from the quad's borders.
            if (p.x < -3.8 || p.x > 3.8 || p.z > -1.2 || p.z < -11.5) continue;
            const double r = (p.x + 4) / 8, g = (-p.z - 1) / 11;
            const Rgba8 c = fb.pixel(x, y);
            ASSERT_NEAR(channel(c, 0), r * 255, 1.0) << x << "," << y;
            ASSERT_NEAR(channel(c, 1), g * 255, 1.0) << x << "," << y;
            ASSERT_EQ(channel(c, 2), 64);
            ++checked;
        }
    EXPECT_GT(checked, 2000);
}

TEST(Interpolation, ScreenLinearWouldBeWrongHere) {
    // The check above can fail: along the quad's depth, the green channel's screen-linear
    // interpolation differs from the correct value by many levels at mid-screen.
    const int W = 120, H = 90;
    const Scene s = tiltedFloor(true);
    Vec3d pNear, pFar;
    // Column 60; rows where the floor is visible near the bottom and near its far edge.
    int yNear = -1, yFar = -1;
    for (int y = 0; y < H; ++y) {
        Vec3d p;
        if (floorPointAt(s, W, H, 60, y, p)) {
            if (yNear < 0) yNear = y, pNear = p;
            yFar = y, pFar = p;
        }
    }
    ASSERT_GT(yFar - yNear, 20);
    const double gNear = (-pNear.z - 1) / 11, gFar = (-pFar.z - 1) / 11;
    double worst = 0;
    for (int y = yNear; y <= yFar; ++y) {
        Vec3d p;
        ASSERT_TRUE(floorPointAt(s, W, H, 60, y, p));
        const double linear = gNear + (gFar - gNear) * double(y - yNear) / double(yFar - yNear);
        worst = std::max(worst, std::fabs(linear - (-p.z - 1) / 11) * 255);
    }
    EXPECT_GT(worst, 10.0);
}

TEST(Interpolation, DistanceAovIsPerspectiveCorrect) {
    const int W = 120, H = 90;
    const Scene s = tiltedFloor(false);
    for (ShadeMode mode : {ShadeMode::Gouraud, ShadeMode::Flat, ShadeMode::Phong}) {
        RenderSettings rs;
        rs.width = W;
        rs.height = H;
        rs.wantDistance = true;
        rs.shade = mode;
        ThreadPool pool(2);
        const Framebuffer fb = renderRaster(s, rs, pool);
        ASSERT_EQ(fb.distance.size(), fb.color.size());
        int checked = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                Vec3d p;
                const float d = fb.distance[fb.index(x, y)];
                if (!floorPointAt(s, W, H, x, y, p)) continue;
                if (p.x < -3.9 || p.x > 3.9 || p.z > -1.1 || p.z < -11.8) continue;
                // Barycentrics come from the snapped (1/256 px) vertices: relative error ~1e-5.
                ASSERT_NEAR(d, length(p - Vec3d(s.camera.eye)), 1e-4 * d) << x << "," << y;
                ++checked;
            }
        EXPECT_GT(checked, 2000);
        // Where nothing is drawn (the background colour) the distance is +inf, and only there.
        int empty = 0;
        for (std::size_t i = 0; i < fb.color.size(); ++i) {
            const bool bg = fb.color[i] == packRgba8(0, 0, 0);
            ASSERT_EQ(bg, std::isinf(fb.distance[i]));
            empty += bg;
        }
        EXPECT_GT(empty, 100);
    }
}

TEST(Interpolation, OrthographicDistanceIsEyePlaneDistance) {
    const int W = 64, H = 64;
    Scene s;
    s.camera.eye = {0, 0, 10};
    s.camera.target = {0, 0, 0};
    s.camera.orthoHalfHeight = 2;
    s.camera.near = 1;
    s.camera.far = 30;
    // A tilted plane z = 0.5 x.
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles({{-3, -3, -1.5f}, {3, -3, 1.5f}, {3, 3, 1.5f}})));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.wantDistance = true;
    ThreadPool pool(1);
    const Framebuffer fb = renderRaster(s, rs, pool);
    int checked = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float d = fb.distance[fb.index(x, y)];
            if (std::isinf(d)) continue;
            const double wx = ((x + 0.5) / W * 2 - 1) * 2;  // world x of the pixel centre
            EXPECT_NEAR(d, 10 - 0.5 * wx, 1e-5) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(Interpolation, AttributesStayCorrectAcrossTheNearPlaneClip) {
    // The floor now starts behind the camera (z = +2): it is clipped at the near plane, and the
    // colours at the new vertices must be the clip-space interpolation of the originals, so the
    // image still shows the exact affine colour of each visible floor point. Phong mode with
    // vertex colours and only ambient light: the pixel colour is the interpolated vertex colour.
    const int W = 120, H = 90;
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, -1, -1};
    s.camera.fovy = 60;
    s.camera.near = 0.1f;
    s.camera.far = 100;
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    auto m = test::meshOfTriangles({{-4, -1, 2}, {4, -1, 2}, {4, -1, -12}, {-4, -1, 2}, {4, -1, -12}, {-4, -1, -12}});
    for (const Vec3& p : m->positions) m->colors.push_back({(p.x + 4) / 8, (2 - p.z) / 14, 0.25f});
    s.meshes.push_back(test::instanceOf(m));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.shade = ShadeMode::Phong;
    ThreadPool pool(2);
    const raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.stats.trianglesClipped, 2u);
    const auto frame = lookAtFrame(Vec3d(s.camera.eye), Vec3d(s.camera.target), Vec3d(s.camera.up));
    const double t = std::tan(radians(double(s.camera.fovy)) / 2), aspect = double(W) / H;
    int checked = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double xn = (x + 0.5) / W * 2 - 1, yn = (y + 0.5) / H * 2 - 1;
            const Vec3d dir = frame.u * (xn * t * aspect) + frame.v * (yn * t) - frame.w;
            const Vec3d p = dir * (-1.0 / dir.y);
            if (std::fabs(p.x) > 3.9 || p.z < -11.8) continue;
            const Rgba8 c = r.framebuffer.pixel(x, y);
            ASSERT_NEAR(channel(c, 0), (p.x + 4) / 8 * 255, 1.0) << x << "," << y;
            ASSERT_NEAR(channel(c, 1), (2 - p.z) / 14 * 255, 1.0) << x << "," << y;
            ++checked;
        }
    EXPECT_GT(checked, 3000);
}

}  // namespace
}  // namespace prism
