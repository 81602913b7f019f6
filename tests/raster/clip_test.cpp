// Clipping in homogeneous clip space: the stage alone, and whole renders of triangles that cross
// the near plane or pass through the camera.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

using namespace raster;

ClipTriangle tri(Vec4 a, Vec4 b, Vec4 c) {
    ClipTriangle t;
    t.v[0].position = a;
    t.v[1].position = b;
    t.v[2].position = c;
    // One varying: the vertex index; one more: a linear function of clip coordinates.
    for (int k = 0; k < 3; ++k) {
        t.v[std::size_t(k)].v[0] = float(k);
        const Vec4& p = t.v[std::size_t(k)].position;
        t.v[std::size_t(k)].v[1] = 2 * p.x - 3 * p.y + p.z + 0.5f * p.w;
    }
    return t;
}

TEST(Clip, InsideTriangleIsUnchanged) {
    const ClipTriangle t = tri({0, 0, 0, 1}, {0.5f, 0, 0, 1}, {0, 0.5f, 0, 1});
    const ClipPolygon p = clipTriangle(t, 2, kClipNear | kClipFar | kClipLeft | kClipRight | kClipBottom | kClipTop);
    ASSERT_EQ(p.count, 3);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p.v[std::size_t(k)].position, t.v[std::size_t(k)].position);
}

TEST(Clip, FullyOutsideGivesNothing) {
    // Behind the near plane (z < -w) entirely.
    const ClipTriangle t = tri({0, 0, -3, 1}, {1, 0, -2, 1}, {0, 1, -4, 1});
    EXPECT_EQ(outcode(t.v[0].position) & outcode(t.v[1].position) & outcode(t.v[2].position), unsigned(kClipNear));
    EXPECT_EQ(clipTriangle(t, 2, kClipNear).count, 0);
}

TEST(Clip, OneVertexBehindNearGivesQuadWithInterpolatedAttributes) {
    // Vertex 0 behind the near plane: the result is a quadrilateral, its two new vertices on
    // z = -w, and every attribute linear in clip space at the new points.
    const ClipTriangle t = tri({0, 0, -2, 1}, {0.5f, 0, 0.5f, 1}, {0, 0.5f, 0.5f, 1});
    const ClipPolygon p = clipTriangle(t, 2, kClipNear);
    ASSERT_EQ(p.count, 4);
    int onPlane = 0;
    for (int k = 0; k < p.count; ++k) {
        const ClipVertex& v = p.v[std::size_t(k)];
        EXPECT_GE(v.position.z + v.position.w, -1e-6f);
        if (std::fabs(v.position.z + v.position.w) < 1e-6f) {
            ++onPlane;
            // The linear attribute equals the same linear function of the new position.
            const Vec4& q = v.position;
            EXPECT_NEAR(v.v[1], 2 * q.x - 3 * q.y + q.z + 0.5f * q.w, 1e-5f);
        }
    }
    EXPECT_EQ(onPlane, 2);
    // Edge 0 -> 1 crosses at t = (z0 + w0) / ((z0 + w0) - (z1 + w1)) = -1 / (-1 - 1.5) = 0.4.
    bool found = false;
    for (int k = 0; k < p.count; ++k) {
        const ClipVertex& v = p.v[std::size_t(k)];
        if (std::fabs(v.position.x - 0.2f) < 1e-6f && std::fabs(v.position.y) < 1e-6f) {
            found = true;
            EXPECT_NEAR(v.v[0], 0.4f, 1e-6f);  // vertex-index attribute: 0 + 0.4 (1 - 0)
        }
    }
    EXPECT_TRUE(found);
}

TEST(Clip, TwoVerticesBehindNearGivesTriangle) {
    const ClipTriangle t = tri({0, 0, -2, 1}, {0.5f, 0, -3, 1}, {0, 0.5f, 0.5f, 1});
    const ClipPolygon p = clipTriangle(t, 2, kClipNear);
    EXPECT_EQ(p.count, 3);
}

TEST(Clip, SharedEdgeGivesIdenticalVertices) {
    // Two triangles sharing an edge that crosses the plane, wound in opposite directions along
    // it: the crossing point is bit-identical (no crack).
    const Vec4 a{0.3f, 0.1f, -1.7f, 1}, b{-0.2f, 0.4f, 0.9f, 1};
    const ClipPolygon p = clipTriangle(tri(a, b, {0.5f, 0.5f, 0.5f, 1}), 2, kClipNear);
    const ClipPolygon q = clipTriangle(tri(b, a, {-0.5f, -0.5f, 0.5f, 1}), 2, kClipNear);
    int shared = 0;
    for (int i = 0; i < p.count; ++i)
        for (int j = 0; j < q.count; ++j)
            if (p.v[std::size_t(i)].position == q.v[std::size_t(j)].position) ++shared;
    EXPECT_EQ(shared, 2);  // b and the crossing point
}

TEST(Clip, LineLiangBarsky) {
    float t0, t1;
    ASSERT_TRUE(clipLine({-2, 0, 0, 1}, {2, 0, 0, 1}, t0, t1));
    EXPECT_NEAR(t0, 0.25f, 1e-6f);
    EXPECT_NEAR(t1, 0.75f, 1e-6f);
    EXPECT_FALSE(clipLine({2, 0, 0, 1}, {3, 0, 0, 1}, t0, t1));
}

TEST(Clip, HomogeneousOrientationMatchesWindowWinding) {
    // All w > 0: same sign as the NDC area.
    EXPECT_GT(homogeneousOrientation({0, 0, 0, 1}, {1, 0, 0, 2}, {0, 1, 0, 3}), 0.0);
    EXPECT_LT(homogeneousOrientation({0, 0, 0, 1}, {0, 1, 0, 3}, {1, 0, 0, 2}), 0.0);
}

/// A perspective scene looking down -Z with a huge floor quad y = -1 that extends behind the
/// camera (it crosses the near plane and passes under the eye).
Scene floorScene(float behind) {
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.fovy = 90;
    s.camera.near = 0.1f;
    s.camera.far = 1000;
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 1, 1};
    s.materials[0].diffuse = {0, 0, 0};
    const float F = 500;
    // Counter-clockwise seen from above (+Y).
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles(
        {{-F, -1, behind}, {F, -1, behind}, {F, -1, -F}, {-F, -1, behind}, {F, -1, -F}, {-F, -1, -F}})));
    return s;
}

TEST(ClipRender, FloorCrossingNearPlaneAndCameraIsDrawnBelowHorizonOnly) {
    const int W = 64, H = 64;
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    for (float behind : {50.0f, 0.05f}) {  // far behind the camera; just behind the near plane
        const Scene s = floorScene(behind);
        raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
        EXPECT_GE(r.stats.trianglesClipped, 1u);
        const Framebuffer& fb = r.framebuffer;
        // The horizon is the middle row (y = 32); the floor's far edge at -500 is just below it.
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const bool white = fb.pixel(x, y) == packRgba8(255, 255, 255);
                if (y < 31) {
                    ASSERT_TRUE(white) << "hole at " << x << "," << y << " behind " << behind;
                } else if (y >= 32) {
                    ASSERT_FALSE(white) << "wrapped at " << x << "," << y << " behind " << behind;
                }
            }
        // Window depth at the bottom-row centre pixel: the floor point seen there, at
        // z_eye = -1 / tan(angle below the axis), ndc = (f + n)/(f - n) + 2 f n / ((f - n) z_eye).
        const float yNdc = (0.5f - 32.0f) / 32.0f;  // pixel row 0's centre
        const float zEye = -1.0f / -yNdc;          // y_eye = -1 on the floor, y_ndc = y_eye / -z_eye
        const float n = 0.1f, f = 1000;
        const float zNdc = (f + n) / (f - n) + 2 * f * n / ((f - n) * zEye);
        EXPECT_NEAR(fb.depth[fb.index(32, 0)], (zNdc + 1) / 2, 2e-6f);
    }
}

TEST(ClipRender, CameraInTrianglePlaneDrawsNothing) {
    // A triangle whose plane contains the eye is seen edge-on: no pixels, no NaN, no crash.
    Scene s = floorScene(1);
    s.meshes[0].mesh = test::meshOfTriangles({{-1, 0, -5}, {1, 0, -5}, {0, 0, 5}});
    RenderSettings rs;
    rs.width = 32;
    rs.height = 32;
    rs.cull = CullMode::None;
    ThreadPool pool(1);
    raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.stats.samplesPassed, 0u);
    EXPECT_EQ(r.stats.trianglesCulled, 1u);  // zero window-space area
}

TEST(ClipRender, GuardBandTriangleMuchLargerThanScreen) {
    // A triangle reaching far outside the guard band on every side covers the whole screen.
    Scene s;
    s.camera = test::screenCamera(100, 80);
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 0, 0};
    s.materials[0].diffuse = {0, 0, 0};
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles({{-1e6f, -1e6f, 0}, {1e6f, -1e6f, 0}, {0, 1e6f, 0}})));
    RenderSettings rs;
    rs.width = 100;
    rs.height = 80;
    ThreadPool pool(2);
    raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.stats.trianglesClipped, 1u);
    for (Rgba8 c : r.framebuffer.color) ASSERT_EQ(c, packRgba8(255, 0, 0));
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(ClipRender, NonFiniteVerticesDropOnlyTheirTriangle) {
    Scene s;
    s.camera = test::screenCamera(32, 32);
    const float nan = std::nanf("");
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles(
        {{1, 1, 0}, {30, 1, 0}, {nan, 30, 0}, {1, 1, 0}, {30, 1, 0}, {16, 30, 0}})));
    RenderSettings rs;
    rs.width = 32;
    rs.height = 32;
    ThreadPool pool(1);
    const raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.stats.trianglesOutside, 1u);
    EXPECT_EQ(r.stats.trianglesSetUp, 1u);
    EXPECT_LT(r.framebuffer.depth[r.framebuffer.index(16, 10)], 1.0f);
}

}  // namespace
}  // namespace prism
