// Bresenham's algorithm against a brute-force reference, and depth-tested 3D lines.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <utility>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

using Pixels = std::vector<std::pair<int, int>>;

/// Brute force: for every coordinate along the major axis, the pixel whose minor coordinate is
/// nearest to the exact line, ties to the smaller coordinate. Exact rational arithmetic.
Pixels bruteForce(int x0, int y0, int x1, int y1) {
    Pixels out;
    const long dx = x1 - x0, dy = y1 - y0;
    const bool xMajor = std::labs(dx) >= std::labs(dy);
    const long n = xMajor ? std::labs(dx) : std::labs(dy);
    const int step = (xMajor ? dx : dy) >= 0 ? 1 : -1;
    for (long i = 0; i <= n; ++i) {
        const long major = (xMajor ? x0 : y0) + step * i;
        // Exact minor coordinate: m0 + i * dMinor / n  ->  compare |2 (c n - num)| over candidates.
        const long m0 = xMajor ? y0 : x0, dMinor = xMajor ? dy : dx;
        const long num = m0 * (n ? n : 1) + i * dMinor;  // minor * n
        const long den = n ? n : 1;
        long best = 0, bestErr = -1;
        for (long c = m0 - std::labs(dMinor) - 1; c <= m0 + std::labs(dMinor) + 1; ++c) {
            const long err = std::labs(c * den - num);
            if (bestErr < 0 || err < bestErr) best = c, bestErr = err;  // ties keep the smaller c
        }
        out.emplace_back(xMajor ? int(major) : int(best), xMajor ? int(best) : int(major));
    }
    return out;
}

Pixels walk(int x0, int y0, int x1, int y1) {
    Pixels out;
    raster::Bresenham(x0, y0, x1, y1).forEach([&](int x, int y) { out.emplace_back(x, y); });
    return out;
}

TEST(Bresenham, MatchesBruteForceInAllOctantsBothDirections) {
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> u(-60, 60);
    int octantCount[8] = {};
    for (int k = 0; k < 5000; ++k) {
        int x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
        if (k % 7 == 0) y1 = y0 + (x1 - x0);  // exact diagonals
        if (k % 11 == 0) x1 = x0 + 2 * (y1 - y0);  // exact half slopes: ties at every other step
        const Pixels forward = walk(x0, y0, x1, y1);
        ASSERT_EQ(forward, bruteForce(x0, y0, x1, y1)) << x0 << "," << y0 << " -> " << x1 << "," << y1;
        // The reverse segment visits the same pixels, in reverse order.
        Pixels backward = walk(x1, y1, x0, y0);
        std::reverse(backward.begin(), backward.end());
        ASSERT_EQ(forward, backward) << x0 << "," << y0 << " <-> " << x1 << "," << y1;
        // Consecutive pixels are 8-connected, one step along the major axis.
        for (std::size_t i = 1; i < forward.size(); ++i) {
            ASSERT_LE(std::abs(forward[i].first - forward[i - 1].first), 1);
            ASSERT_LE(std::abs(forward[i].second - forward[i - 1].second), 1);
        }
        const int dx = x1 - x0, dy = y1 - y0;
        const int octant = (dx < 0 ? 4 : 0) + (dy < 0 ? 2 : 0) + (std::abs(dy) > std::abs(dx) ? 1 : 0);
        ++octantCount[octant];
    }
    for (int o = 0; o < 8; ++o) EXPECT_GT(octantCount[o], 300) << "octant " << o;
}

TEST(Bresenham, SeekEqualsWalking) {
    std::mt19937 rng(5);
    std::uniform_int_distribution<int> u(-300, 300);
    for (int k = 0; k < 500; ++k) {
        const int x0 = u(rng), y0 = u(rng), x1 = u(rng), y1 = u(rng);
        const Pixels all = walk(x0, y0, x1, y1);
        raster::Bresenham b(x0, y0, x1, y1);
        for (int i = 0; i <= b.steps(); i += 1 + k % 13) {
            b.seek(i);
            ASSERT_EQ(std::make_pair(b.x(), b.y()), all[std::size_t(i)]);
            if (i < b.steps()) {
                b.next();
                ASSERT_EQ(std::make_pair(b.x(), b.y()), all[std::size_t(i) + 1]);
            }
        }
    }
}

TEST(Bresenham, SinglePixelAndAxisAligned) {
    EXPECT_EQ(walk(3, 4, 3, 4), (Pixels{{3, 4}}));
    EXPECT_EQ(walk(0, 0, 3, 0), (Pixels{{0, 0}, {1, 0}, {2, 0}, {3, 0}}));
    EXPECT_EQ(walk(0, 0, 0, -2), (Pixels{{0, 0}, {0, -1}, {0, -2}}));
    // Slope 1/2: the ideal line is halfway at x = 1 and x = 3; ties go to the smaller y.
    EXPECT_EQ(walk(0, 0, 4, 2), (Pixels{{0, 0}, {1, 0}, {2, 1}, {3, 1}, {4, 2}}));
}

Scene lineScene(int W, int H) {
    Scene s;
    s.camera = test::screenCamera(W, H);
    s.background = {0, 0, 0};
    return s;
}

TEST(Lines, PolylinePixelsAreBresenhamAndDepthTested) {
    const int W = 150, H = 100;  // spans several tiles
    Scene s = lineScene(W, H);
    // A polyline from pixel (5, 7) to (140, 90): world = window coordinates, centres at +0.5.
    s.polylines.push_back({{{5.5f, 7.5f, 0.0f}, {140.5f, 90.5f, 0.0f}}, {1, 0, 0}, 1});
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(2);
    Framebuffer fb = renderRaster(s, rs, pool);
    std::set<std::pair<int, int>> expected;
    for (auto p : walk(5, 7, 140, 90)) expected.insert(p);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool red = fb.pixel(x, y) == packRgba8(255, 0, 0);
            ASSERT_EQ(red, expected.count({x, y}) == 1) << x << "," << y;
            if (red) {
                EXPECT_NEAR(fb.depth[fb.index(x, y)], 0.5f, 1e-6f);
            }
        }

    // A square in front (world z = 0.5, nearer) hides the middle of the line.
    auto quad = test::meshOfTriangles({{40, 0, 0.5f}, {100, 0, 0.5f}, {100, 100, 0.5f},
                                       {40, 0, 0.5f}, {100, 100, 0.5f}, {40, 100, 0.5f}});
    s.meshes.push_back(test::instanceOf(quad));
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {0, 0, 1};
    s.materials[0].diffuse = {0, 0, 0};
    Framebuffer fb2 = renderRaster(s, rs, pool);
    int hidden = 0;
    for (auto p : expected) {
        const bool behind = p.first >= 40 && p.first < 100;
        if (behind) {
            EXPECT_EQ(fb2.pixel(p.first, p.second), packRgba8(0, 0, 255));
            ++hidden;
        } else {
            EXPECT_EQ(fb2.pixel(p.first, p.second), packRgba8(255, 0, 0));
        }
    }
    EXPECT_GT(hidden, 50);
}

TEST(Lines, WideLinesReplicateAlongMinorAxis) {
    const int W = 64, H = 64;
    Scene s = lineScene(W, H);
    s.polylines.push_back({{{10.5f, 20.5f, 0}, {50.5f, 30.5f, 0}}, {0, 1, 0}, 3});
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    ThreadPool pool(1);
    Framebuffer fb = renderRaster(s, rs, pool);
    int count = 0;
    for (Rgba8 c : fb.color) count += c == packRgba8(0, 255, 0);
    EXPECT_EQ(count, 3 * 41);  // x-major: 41 columns of 3 pixels
    EXPECT_EQ(fb.pixel(10, 19), packRgba8(0, 255, 0));
    EXPECT_EQ(fb.pixel(10, 21), packRgba8(0, 255, 0));
    EXPECT_NE(fb.pixel(10, 22), packRgba8(0, 255, 0));
}

TEST(Lines, WireframeDrawsEdgesOnly) {
    const int W = 64, H = 64;
    Scene s = lineScene(W, H);
    s.meshes.push_back(test::instanceOf(test::meshOfTriangles({{8.5f, 8.5f, 0}, {56.5f, 8.5f, 0}, {8.5f, 56.5f, 0}})));
    s.lights.clear();
    s.lightModel.ambient = {1, 1, 1};
    s.materials[0].ambient = {1, 1, 1};
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.wireframe = true;
    ThreadPool pool(2);
    Framebuffer fb = renderRaster(s, rs, pool);
    EXPECT_EQ(fb.pixel(8, 30), packRgba8(255, 255, 255));   // left edge
    EXPECT_EQ(fb.pixel(30, 8), packRgba8(255, 255, 255));   // bottom edge
    EXPECT_EQ(fb.pixel(32, 32), packRgba8(255, 255, 255));  // hypotenuse through (32.5, 32.5)
    EXPECT_EQ(fb.pixel(20, 20), packRgba8(0, 0, 0));        // interior stays empty
}

}  // namespace
}  // namespace prism

namespace prism {
namespace {

TEST(Lines, LineCrossingTheNearPlaneIsClippedNotWrapped) {
    // A segment along the floor from behind the camera to far ahead: only the part in front is
    // drawn, in the lower half of the picture, straight up the middle column.
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.fovy = 90;
    s.camera.near = 0.1f;
    s.camera.far = 100;
    s.polylines.push_back({{{0.01f, -1, 5}, {0.01f, -1, -50}}, {1, 1, 1}, 1});
    RenderSettings rs;
    rs.width = 64;
    rs.height = 64;
    ThreadPool pool(2);
    const raster::RasterResult r = raster::renderRasterDetailed(s, rs, pool);
    EXPECT_EQ(r.stats.linesSetUp, 1u);
    int lit = 0;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x)
            if (r.framebuffer.pixel(x, y) == packRgba8(255, 255, 255)) {
                ++lit;
                EXPECT_EQ(x, 32) << y;
                EXPECT_LT(y, 32);
            }
    EXPECT_GE(lit, 30);  // from the bottom row nearly up to the horizon
}

}  // namespace
}  // namespace prism
