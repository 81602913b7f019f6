// Curves drawn by the rasterizer: flattened at render time to a pixel tolerance, drawn through
// the line rasterizer (aliased or anti-aliased), with their control polygon and construction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/geometry/teapot.h"
#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "prism/util/error.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

Scene screenScene(int W, int H) {
    Scene s;
    s.camera = test::screenCamera(W, H);  // world (x, y) = window pixels, z = 0 -> depth 0.5
    s.background = {0, 0, 0};
    return s;
}

RenderSettings sized(int W, int H) {
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    return rs;
}

/// The true curve, densely sampled, in window coordinates (= world x, y for screenScene).
std::vector<Vec2d> sampleBezier(const std::vector<Vec3d>& ctrl, int samples = 20000) {
    std::vector<Vec2d> out;
    for (int i = 0; i <= samples; ++i) {
        const Vec3d p = deCasteljau(ctrl, double(i) / samples);
        out.emplace_back(p.x, p.y);
    }
    return out;
}

double distanceToSamples(const std::vector<Vec2d>& pts, double x, double y) {
    double best = 1e30;
    for (const Vec2d& p : pts) best = std::min(best, std::hypot(p.x - x, p.y - y));
    return best;
}

SceneCurve bezier(std::vector<Vec3d> ctrl, Vec3 color, float width, bool aa) {
    SceneCurve c;
    c.kind = SceneCurve::Kind::Bezier;
    c.points = std::move(ctrl);
    c.color = color;
    c.width = width;
    c.antialiased = aa;
    return c;
}

TEST(CurveDraw, PixelsLieOnTheTrueCurveAndEveryColumnIsCovered) {
    const int W = 200, H = 130;  // several tiles
    // x(u) is monotone (the control x's increase), so the curve spans columns 10..190 once.
    const std::vector<Vec3d> ctrl{{10.2, 20.3, 0}, {60, 125, 0}, {140, -30, 0}, {190.7, 80.1, 0}};
    const auto truth = sampleBezier(ctrl);
    ThreadPool pool(2);
    for (float width : {1.0f, 3.0f}) {
        Scene s = screenScene(W, H);
        s.curves.push_back(bezier(ctrl, {1, 1, 0}, width, false));
        const Framebuffer fb = renderRaster(s, sized(W, H), pool);
        std::set<int> columns;
        int drawn = 0;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                if (fb.pixel(x, y) != packRgba8(255, 255, 0)) continue;
                ++drawn;
                columns.insert(x);
                const double d = distanceToSamples(truth, x + 0.5, y + 0.5);
                ASSERT_LE(d, width / 2 + 1.0) << "pixel " << x << "," << y << " width " << width;
            }
        for (int x = 10; x <= 190; ++x) EXPECT_EQ(columns.count(x), 1u) << "gap at column " << x << " width " << width;
        EXPECT_GT(drawn, 180 * int(width));
    }
    // Anti-aliased: every touched pixel is within width/2 + 1 of the curve (the falloff reaches
    // half a pixel further, the polyline is within 0.25 px), and every column has a pixel at
    // least half covered.
    for (float width : {1.0f, 2.5f}) {
        Scene s = screenScene(W, H);
        s.curves.push_back(bezier(ctrl, {1, 1, 1}, width, true));
        const Framebuffer fb = renderRaster(s, sized(W, H), pool);
        std::vector<int> peak(std::size_t(W), 0);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const int v = channel(fb.pixel(x, y), 0);
                if (v == 0) continue;
                peak[std::size_t(x)] = std::max(peak[std::size_t(x)], v);
                ASSERT_LE(distanceToSamples(truth, x + 0.5, y + 0.5), width / 2 + 1.0) << x << "," << y;
            }
        for (int x = 11; x <= 189; ++x) EXPECT_GE(peak[std::size_t(x)], 128) << "column " << x << " width " << width;
    }
}

TEST(CurveDraw, SegmentCountFollowsTheZoom) {
    // The same curve seen through a wider and a 4x narrower orthographic window: flattened at
    // render time to 0.25 px, the zoomed view needs about sqrt(4) = 2 times the segments.
    const int W = 400, H = 400;
    Scene s;
    s.background = {0, 0, 0};
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.near = 1;
    s.camera.far = 10;
    s.curves.push_back(bezier({{-0.9, -0.5, 0}, {-0.4, 1.2, 0}, {0.5, -1.1, 0}, {0.9, 0.6, 0}}, {1, 1, 1}, 1, false));
    ThreadPool pool(2);
    auto segments = [&](float half) {
        s.camera.orthoHalfHeight = half;
        return raster::renderRasterDetailed(s, sized(W, H), pool).stats.linesSetUp;
    };
    const auto wide = segments(4.0f), zoomed = segments(1.0f);
    EXPECT_GE(wide, 8u);
    EXPECT_GT(double(zoomed), 1.5 * double(wide)) << wide << " -> " << zoomed;
    EXPECT_LT(double(zoomed), 3.0 * double(wide)) << wide << " -> " << zoomed;
    // The same view at 4x the resolution is a 4x zoom too.
    s.camera.orthoHalfHeight = 4.0f;
    const auto large = raster::renderRasterDetailed(s, sized(4 * W, 4 * H), pool).stats.linesSetUp;
    EXPECT_GT(double(large), 1.5 * double(wide)) << wide << " -> " << large;

    // Perspective: moving the eye closer has the same effect.
    s.camera.orthoHalfHeight = 0;
    s.camera.fovy = 40;
    s.camera.eye = {0, 0, 12};
    const auto far = raster::renderRasterDetailed(s, sized(W, H), pool).stats.linesSetUp;
    s.camera.eye = {0, 0, 3};
    const auto nearer = raster::renderRasterDetailed(s, sized(W, H), pool).stats.linesSetUp;
    EXPECT_GT(double(nearer), 1.5 * double(far)) << far << " -> " << nearer;
    // Behind the eye: nothing is flattened or set up.
    s.camera.eye = {0, 0, -3};
    s.camera.target = {0, 0, -10};
    EXPECT_EQ(raster::renderRasterDetailed(s, sized(W, H), pool).stats.linesSetUp, 0u);
}

TEST(CurveDraw, AntialiasedHorizontalLineSplitsCoverageBetweenTwoRows) {
    const int W = 64, H = 32;
    ThreadPool pool(1);
    // A one-pixel line at y = 10.25 covers [9.75, 10.75]: 3/4 of row 10 and 1/4 of row 9.
    Scene s = screenScene(W, H);
    Polyline pl;
    pl.points = {{4.0f, 10.25f, 0}, {60.0f, 10.25f, 0}};
    pl.color = {1, 1, 1};
    pl.width = 1;
    pl.antialiased = true;
    s.polylines.push_back(pl);
    Framebuffer fb = renderRaster(s, sized(W, H), pool);
    for (int x = 10; x < 55; ++x) {
        EXPECT_EQ(channel(fb.pixel(x, 10), 0), 191) << x;  // 0.75 * 255
        EXPECT_EQ(channel(fb.pixel(x, 9), 0), 64) << x;    // 0.25 * 255
        EXPECT_EQ(channel(fb.pixel(x, 11), 0), 0) << x;
        EXPECT_EQ(channel(fb.pixel(x, 8), 0), 0) << x;
    }
    // Three pixels wide, [8.75, 11.75]: rows 9 and 10 full, 11 three quarters, 8 one quarter.
    s.polylines[0].width = 3;
    fb = renderRaster(s, sized(W, H), pool);
    const int expected[] = {0, 64, 255, 255, 191, 0};  // rows 7..12
    for (int row = 7; row <= 12; ++row) EXPECT_EQ(channel(fb.pixel(30, row), 0), expected[row - 7]) << row;
    // The profile, directly: the overlap of [-w/2, w/2] with a unit box at distance d.
    EXPECT_FLOAT_EQ(raster::lineCoverage(0.25f, 0.5f), 0.75f);
    EXPECT_FLOAT_EQ(raster::lineCoverage(0.0f, 0.25f), 0.5f);  // thinner than a pixel: its width
    EXPECT_FLOAT_EQ(raster::lineCoverage(2.0f, 1.5f), 0.0f);
}

TEST(CurveDraw, AntialiasedCurveJointsAreNotBlendedTwice) {
    // A B-spline on collinear control points is a straight line flattened to one segment per
    // Bezier piece; with coverage taken as the maximum over the stroke, every pixel of row 10 is
    // alike (a per-segment blend would brighten the joints).
    const int W = 128, H = 24;
    Scene s = screenScene(W, H);
    SceneCurve c = bezier({}, {1, 1, 1}, 1, true);
    c.kind = SceneCurve::Kind::BSpline;
    c.degree = 3;
    for (int i = 0; i < 8; ++i) c.points.push_back({4.0 + 120.0 * i / 7.0, 10.25, 0});
    c.knots = clampedUniformKnots(c.points.size(), 3);
    s.curves.push_back(c);
    // Also a curve of many segments: a gentle arch, checked for uniform peak coverage below.
    s.curves.push_back(bezier({{4, 2, 0}, {40, 7, 0}, {88, 7, 0}, {124, 2, 0}}, {0, 1, 0}, 2, true));
    ThreadPool pool(2);
    const auto r = raster::renderRasterDetailed(s, sized(W, H), pool);
    for (int x = 8; x < 120; ++x) {
        EXPECT_EQ(channel(r.framebuffer.pixel(x, 10), 0), 191) << x;
        EXPECT_EQ(channel(r.framebuffer.pixel(x, 9), 0), 64) << x;
    }
    // The arch: in every column its brightest pixel is (nearly) fully covered, never more than
    // the line's colour, and the column sums stay near the width (2 px) everywhere.
    for (int x = 10; x < 118; ++x) {
        int sum = 0, peak = 0;
        for (int y = 0; y < 9; ++y) {
            const int g = channel(r.framebuffer.pixel(x, y), 1);
            sum += g;
            peak = std::max(peak, g);
        }
        EXPECT_GE(peak, 200) << x;
        EXPECT_NEAR(sum / 255.0, 2.0, 0.25) << x;
    }
    EXPECT_GT(r.stats.linesSetUp, 6u);
}

TEST(CurveDraw, CurvesAreDepthTestedIn3D) {
    const int W = 100, H = 60;
    ThreadPool pool(2);
    for (bool aa : {false, true}) {
        Scene s = screenScene(W, H);
        s.curves.push_back(bezier({{5, 30, 0}, {40, 30, 0}, {60, 30, 0}, {95, 30, 0}}, {1, 0, 0}, 3, aa));
        // A blue square in front (z = 0.5 is nearer the eye at z = 1) over x in [40, 60).
        s.meshes.push_back(test::instanceOf(test::meshOfTriangles(
            {{40, 0, 0.5f}, {60, 0, 0.5f}, {60, 60, 0.5f}, {40, 0, 0.5f}, {60, 60, 0.5f}, {40, 60, 0.5f}})));
        // ... and a green one behind (z = -0.5) over x in [70, 90).
        s.meshes.push_back(test::instanceOf(test::meshOfTriangles(
            {{70, 0, -0.5f}, {90, 0, -0.5f}, {90, 60, -0.5f}, {70, 0, -0.5f}, {90, 60, -0.5f}, {70, 60, -0.5f}})));
        s.lights.clear();
        s.lightModel.ambient = {1, 1, 1};
        s.materials[0].ambient = {0, 0, 1};
        s.materials[0].diffuse = {0, 0, 0};
        const Framebuffer fb = renderRaster(s, sized(W, H), pool);
        EXPECT_EQ(fb.pixel(50, 30), packRgba8(0, 0, 255)) << aa;   // hidden
        EXPECT_EQ(fb.pixel(20, 30), packRgba8(255, 0, 0)) << aa;   // in the open
        EXPECT_EQ(fb.pixel(80, 30), packRgba8(255, 0, 0)) << aa;   // in front of the far square
        EXPECT_NEAR(fb.depth[fb.index(20, 30)], 0.5f, 1e-5f) << aa;
    }
}

TEST(CurveDraw, ControlPolygonAndDeCasteljauConstructionOverlay) {
    const int W = 200, H = 150;
    const std::vector<Vec3d> ctrl{{20.5, 20.5, 0}, {50.5, 130.5, 0}, {150.5, 130.5, 0}, {180.5, 20.5, 0}};
    SceneCurve c = bezier(ctrl, {1, 1, 1}, 2, false);
    c.constructionU = 0.3;
    const Vec3 background(0, 0, 0);
    Scene s = screenScene(W, H);
    s.curves.push_back(c);

    // The strokes: polygon, the curve, the polygon's markers, levels 1 and 2 with markers, C(u).
    const Mat4 vp = s.camera.projection(float(W) / float(H)) * s.camera.view();
    const auto strokes = raster::curveStrokes(c, vp, W, H, background);
    ASSERT_EQ(strokes.size(), 1u + 1u + 1u + 2u * 2u + 1u);
    const auto pyramid = deCasteljauPyramid(ctrl, 0.3);
    EXPECT_EQ(strokes[0].points.size(), 4u);   // the control polygon
    EXPECT_FALSE(strokes[1].style.marker);     // the curve
    EXPECT_TRUE(strokes[1].style.depthWrite);
    EXPECT_GT(strokes[1].points.size(), 10u);
    EXPECT_TRUE(strokes[2].style.marker);      // the control points, over the curve
    EXPECT_EQ(strokes[3].points.size(), 3u);   // level 1
    EXPECT_EQ(strokes[5].points.size(), 2u);   // level 2
    for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(strokes[3].points[i].x, pyramid[1][i].x, 1e-4);
    ASSERT_EQ(strokes.back().points.size(), 1u);  // C(u)
    EXPECT_NEAR(strokes.back().points[0].x, pyramid[3][0].x, 1e-4);
    EXPECT_NEAR(strokes.back().points[0].y, pyramid[3][0].y, 1e-4);
    for (std::size_t k = 0; k < strokes.size(); ++k) {
        if (k != 1) {
            EXPECT_FALSE(strokes[k].style.depthWrite) << k;  // overlays
        }
    }

    ThreadPool pool(2);
    const Framebuffer fb = renderRaster(s, sized(W, H), pool);
    auto at = [&](const Vec3d& p) { return fb.pixel(int(std::floor(p.x)), int(std::floor(p.y))); };
    // C(u) in its colour, on top of the curve.
    EXPECT_EQ(at(pyramid[3][0]), toRgba8(raster::constructionLevelColor(0)));
    // The level-1 points and the middle of the level-1 segments in the level-1 colour.
    for (const Vec3d& p : pyramid[1]) EXPECT_EQ(at(p), toRgba8(raster::constructionLevelColor(1)));
    EXPECT_EQ(at((pyramid[1][0] + pyramid[1][1]) * 0.5), toRgba8(raster::constructionLevelColor(1)));
    // Level 2's points.
    for (const Vec3d& p : pyramid[2]) EXPECT_EQ(at(p), toRgba8(raster::constructionLevelColor(2)));
    // The control points and the middle of the polygon's top edge in the dimmed colour, which
    // is darker than the curve.
    const Rgba8 dim = toRgba8(lerp(Vec3(1, 1, 1), background, 0.45f));
    EXPECT_EQ(at(ctrl[1]), dim);
    EXPECT_EQ(at((ctrl[1] + ctrl[2]) * 0.5), dim);
    EXPECT_LT(channel(dim, 0), 255);
    // The marker is a square: 3 x 3 at least around the first control point.
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) EXPECT_EQ(fb.pixel(20 + dx, 20 + dy), dim) << dx << "," << dy;
    // The curve itself: its midpoint C(1/2) is white.
    EXPECT_EQ(at(deCasteljau(ctrl, 0.5)), packRgba8(255, 255, 255));
}

TEST(CurveDraw, RationalAndBSplineCurvesAndTheirConstructions) {
    const int W = 160, H = 160;
    ThreadPool pool(2);
    // A quarter circle of radius 100 about (20, 20): a rational quadratic with weights 1, cos 45, 1.
    SceneCurve arc;
    arc.kind = SceneCurve::Kind::Rational;
    arc.points = {{120, 20, 0}, {120, 120, 0}, {20, 120, 0}};
    arc.weights = {1, std::sqrt(0.5), 1};
    arc.color = {0, 1, 1};
    arc.constructionU = 0.5;
    Scene s = screenScene(W, H);
    s.curves.push_back(arc);
    Framebuffer fb = renderRaster(s, sized(W, H), pool);
    int onArc = 0;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x)
            if (fb.pixel(x, y) == packRgba8(0, 255, 255)) {
                ++onArc;
                EXPECT_NEAR(std::hypot(x + 0.5 - 20, y + 0.5 - 20), 100.0, 1.0) << x << "," << y;
            }
    EXPECT_GT(onArc, 120);  // about 2 x 100 sin 45 = 141 pixels, less the overlay's
    // C(1/2) of the rational construction lies on the circle, at 45 degrees.
    const double c45 = 20 + 100 * std::sqrt(0.5);
    EXPECT_EQ(fb.pixel(int(c45), int(c45)), toRgba8(raster::constructionLevelColor(0)));

    // A clamped cubic B-spline: its de Boor construction at u has one level per degree.
    SceneCurve b;
    b.kind = SceneCurve::Kind::BSpline;
    b.degree = 3;
    b.points = {{10, 10, 0}, {30, 140, 0}, {80, 20, 0}, {130, 140, 0}, {150, 10, 0}};
    b.knots = {0, 0, 0, 0, 0.5, 1, 1, 1, 1};
    b.constructionU = 0.25;
    const Mat4 vp = s.camera.projection(1.0f) * s.camera.view();
    const auto strokes = raster::curveStrokes(b, vp, W, H, {0, 0, 0});
    ASSERT_EQ(strokes.size(), 3u + 2u * 2u + 1u);
    EXPECT_EQ(strokes[0].points.size(), 5u);  // all control points
    EXPECT_EQ(strokes[3].points.size(), 3u);  // de Boor level 1 in the span
    const BSpline<Vec3d> bs{3, b.knots, b.points};
    const Vec3d p = deBoor(bs, 0.25);
    EXPECT_NEAR(strokes.back().points[0].x, p.x, 1e-4);
    EXPECT_NEAR(strokes.back().points[0].y, p.y, 1e-4);
    // The flattened B-spline starts and ends at the end control points (clamped).
    EXPECT_NEAR(strokes[1].points.front().x, 10, 1e-4);
    EXPECT_NEAR(strokes[1].points.back().x, 150, 1e-4);

    // Bad input throws with the curve library's message.
    b.knots = {0, 0, 0, 0, 0.5, 0.4, 1, 1, 1};
    EXPECT_THROW(raster::curveStrokes(b, vp, W, H, {0, 0, 0}), Error);
    arc.weights = {1, 1};
    EXPECT_THROW(raster::curveStrokes(arc, vp, W, H, {0, 0, 0}), Error);
}

TEST(CurveDraw, SameBytesAtAnyThreadCountAndSampleCount) {
    const int W = 300, H = 200;
    Scene s = screenScene(W, H);
    for (int i = 0; i < 6; ++i) {
        SceneCurve c = bezier({{10.0 + 10 * i, 10, 0}, {100, 190.0 - 20 * i, 0}, {200, 10.0 + 25 * i, 0}, {290, 150, 0}},
                              {1.0f - 0.1f * float(i), 0.5f, 0.2f + 0.1f * float(i)}, 1.0f + float(i % 3), i % 2 == 0);
        if (i == 3) c.constructionU = 0.6;
        s.curves.push_back(c);
    }
    for (int samples : {1, 4}) {
        RenderSettings rs = sized(W, H);
        rs.samples = samples;
        ThreadPool one(1), three(3);
        const Framebuffer a = renderRaster(s, rs, one), b = renderRaster(s, rs, three);
        EXPECT_EQ(a.color, b.color) << samples;
        EXPECT_EQ(a.depth, b.depth) << samples;
    }
}

/// Background components of the depth buffer that do not reach the image border, by size.
std::vector<int> enclosedBackground(const Framebuffer& fb) {
    const int W = fb.width, H = fb.height;
    std::vector<int> label(std::size_t(W) * std::size_t(H), -1);
    std::vector<int> sizes;
    std::vector<bool> touchesBorder;
    for (int y0 = 0; y0 < H; ++y0)
        for (int x0 = 0; x0 < W; ++x0) {
            const std::size_t i0 = fb.index(x0, y0);
            if (fb.depth[i0] < 1.0f || label[i0] >= 0) continue;
            const int id = int(sizes.size());
            sizes.push_back(0);
            touchesBorder.push_back(false);
            std::vector<std::pair<int, int>> stack{{x0, y0}};
            label[i0] = id;
            while (!stack.empty()) {
                const auto [x, y] = stack.back();
                stack.pop_back();
                ++sizes.back();
                if (x == 0 || y == 0 || x == W - 1 || y == H - 1) touchesBorder.back() = true;
                const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
                for (int k = 0; k < 4; ++k) {
                    if (nx[k] < 0 || ny[k] < 0 || nx[k] >= W || ny[k] >= H) continue;
                    const std::size_t j = fb.index(nx[k], ny[k]);
                    if (fb.depth[j] < 1.0f || label[j] >= 0) continue;
                    label[j] = id;
                    stack.emplace_back(nx[k], ny[k]);
                }
            }
        }
    std::vector<int> enclosed;
    for (std::size_t k = 0; k < sizes.size(); ++k)
        if (!touchesBorder[k]) enclosed.push_back(sizes[k]);
    return enclosed;
}

TEST(CurveDraw, TheTeapotRendersWithoutHoles) {
    // Back faces culled: a crack between patches shows the background through the inside, as a
    // small enclosed patch of background. The teapot's real openings are large: the handle's
    // (seen from the side), and from above the gap between the lid and the rim and the spout's
    // mouth. The eye goes round the teapot below the rim, then looks from below and from above.
    const int W = 320, H = 240;
    auto mesh = std::make_shared<Mesh>(teapot(6));
    ThreadPool pool(2);
    struct View { Vec3 eye; int openings; };
    std::vector<View> views;
    for (int k = 0; k < 8; ++k) {
        const float a = float(k) * 0.785398f + 0.2f;
        views.push_back({{9.0f * std::cos(a), 1.0f, 9.0f * std::sin(a)}, 1});
    }
    views.push_back({{-5, -4, 5}, 1});
    views.push_back({{0, -8, 0.01f}, 0});
    views.push_back({{0, 9, 0.01f}, 2});
    for (const View& v : views) {
        Scene s;
        s.background = {0, 0, 0};
        s.camera.eye = v.eye;
        s.camera.target = {0, 1.3f, 0};
        s.camera.fovy = 45;
        s.meshes.push_back(test::instanceOf(mesh));
        const Framebuffer fb = renderRaster(s, sized(W, H), pool);
        int covered = 0;
        for (float d : fb.depth) covered += d < 1.0f;
        EXPECT_GT(covered, W * H / 10) << v.eye.x << "," << v.eye.y << "," << v.eye.z;
        const auto enclosed = enclosedBackground(fb);
        int small = 0;
        for (int size : enclosed) small += size < 40;
        EXPECT_EQ(small, 0) << "cracks seen from " << v.eye.x << "," << v.eye.y << "," << v.eye.z;
        EXPECT_LE(int(enclosed.size()), v.openings) << v.eye.x << "," << v.eye.y << "," << v.eye.z;
    }
    // The detector works: a teapot missing one triangle of its body's front shows a hole.
    {
        auto broken = std::make_shared<Mesh>(*mesh);
        std::size_t worst = 0;
        float best = 1e30f;
        for (std::size_t t = 0; t < broken->triangleCount(); ++t) {
            const Vec3 c = (broken->positions[broken->indices[3 * t]] + broken->positions[broken->indices[3 * t + 1]] +
                            broken->positions[broken->indices[3 * t + 2]]) / 3.0f;
            const float d = length(c - Vec3(0.3f, 1.2f, 2.0f));
            if (d < best) best = d, worst = t;
        }
        broken->indices.erase(broken->indices.begin() + std::ptrdiff_t(3 * worst),
                              broken->indices.begin() + std::ptrdiff_t(3 * worst + 3));
        Scene s;
        s.background = {0, 0, 0};
        s.camera.eye = {0, 1, 9};
        s.camera.target = {0, 1.3f, 0};
        s.meshes.push_back(test::instanceOf(broken));
        EXPECT_EQ(enclosedBackground(renderRaster(s, sized(W, H), pool)).size(), 2u);  // the handle and the hole
    }
    // From above with nothing culled the openings show the inside: no background within.
    Scene s;
    s.background = {0, 0, 0};
    s.camera.eye = {0, 9, 0.01f};
    s.camera.target = {0, 1.3f, 0};
    s.meshes.push_back(test::instanceOf(mesh));
    RenderSettings rs = sized(W, H);
    rs.cull = CullMode::None;
    EXPECT_TRUE(enclosedBackground(renderRaster(s, rs, pool)).empty());
}

}  // namespace
}  // namespace prism
