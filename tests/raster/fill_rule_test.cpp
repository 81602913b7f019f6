// The fill rule: adjacent triangles cover every pixel exactly once, the top-left rule on edges
// through pixel centres, and agreement with the reference rasterizer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

using test::RefTriangle;

/// Coverage counts per pixel of loose screen triangles drawn through the whole pipeline.
std::vector<std::uint32_t> pipelineCoverage(const std::vector<Vec3>& corners, int W, int H, int samples = 1,
                                            int threads = 2) {
    Scene scene;
    scene.camera = test::screenCamera(W, H);
    scene.meshes.push_back(test::instanceOf(test::meshOfTriangles(corners)));
    RenderSettings rs;
    rs.width = W;
    rs.height = H;
    rs.cull = CullMode::None;
    rs.samples = samples;
    ThreadPool pool(threads);
    raster::RasterDebug dbg;
    dbg.countCoverage = true;
    return raster::renderRasterDetailed(scene, rs, pool, dbg).coverage;
}

std::vector<RefTriangle> refTriangles(const std::vector<Vec3>& corners) {
    std::vector<RefTriangle> tris;
    for (std::size_t i = 0; i + 2 < corners.size(); i += 3) tris.push_back({{corners[i], corners[i + 1], corners[i + 2]}});
    return tris;
}

/// A fan of n triangles around (cx, cy) closing on itself, alternately wound.
std::vector<Vec3> fan(float cx, float cy, float r, int n, bool alternate) {
    std::vector<Vec3> c;
    for (int i = 0; i < n; ++i) {
        const double a0 = 2 * kPi * i / n, a1 = 2 * kPi * (i + 1) / n;
        const Vec3 p0{cx, cy, 0};
        const Vec3 p1{cx + r * float(std::cos(a0)), cy + r * float(std::sin(a0)), 0};
        const Vec3 p2{cx + r * float(std::cos(a1)), cy + r * float(std::sin(a1)), 0};
        if (alternate && i % 2) c.insert(c.end(), {p0, p2, p1});
        else c.insert(c.end(), {p0, p1, p2});
    }
    return c;
}

TEST(FillRule, FanCoversEveryPixelOnce) {
    const int W = 160, H = 130;
    // The centre on a pixel centre, spokes of every slope (including exact diagonals and axes).
    for (int n : {4, 8, 13, 64}) {
        const std::vector<Vec3> corners = fan(80.5f, 64.5f, 60.0f, n, n % 2 == 0);
        const auto cov = pipelineCoverage(corners, W, H);
        const auto ref = test::referenceCoverage(refTriangles(corners), W, H);
        int inside = 0;
        for (std::size_t i = 0; i < cov.size(); ++i) {
            ASSERT_LE(cov[i], 1u) << "pixel " << i % W << "," << i / W << " covered twice, fan " << n;
            ASSERT_EQ(int(cov[i]), ref[i]) << "pixel " << i % W << "," << i / W << ", fan " << n;
            inside += int(cov[i]);
        }
        // No holes: every pixel whose centre is well inside the polygon is covered.
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const float dx = x + 0.5f - 80.5f, dy = y + 0.5f - 64.5f;
                if (std::sqrt(dx * dx + dy * dy) < 60.0f * std::cos(float(kPi) / float(n)) - 1.0f) {
                    ASSERT_EQ(cov[std::size_t(y * W + x)], 1u) << "hole at " << x << "," << y << ", fan " << n;
                }
            }
        EXPECT_GT(inside, 1000);
    }
}

TEST(FillRule, GridOfTrianglesCoversEveryPixelOnce) {
    // A jittered grid: shared vertices at random sub-pixel positions, and an exact grid on pixel
    // centres (every edge passes through pixel centres).
    const int W = 200, H = 150;
    for (int jitter : {0, 1}) {
        std::mt19937 rng(42u + unsigned(jitter));
        std::uniform_real_distribution<float> u(-3.0f, 3.0f);
        const int nx = 12, ny = 9;
        std::vector<Vec3> grid;
        for (int j = 0; j <= ny; ++j)
            for (int i = 0; i <= nx; ++i) {
                const bool border = i == 0 || j == 0 || i == nx || j == ny;
                float x = 4.5f + 16.0f * float(i), y = 4.5f + 16.0f * float(j);
                if (jitter && !border) x += u(rng), y += u(rng);
                grid.push_back({x, y, 0});
            }
        std::vector<Vec3> corners;
        auto P = [&](int i, int j) { return grid[std::size_t(j * (nx + 1) + i)]; };
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                // Alternate the diagonal, and the winding, cell by cell.
                if ((i + j) % 2) corners.insert(corners.end(), {P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j), P(i, j + 1), P(i + 1, j + 1)});
                else corners.insert(corners.end(), {P(i, j), P(i + 1, j), P(i, j + 1), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)});
            }
        const auto cov = pipelineCoverage(corners, W, H);
        const auto ref = test::referenceCoverage(refTriangles(corners), W, H);
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = std::size_t(y * W + x);
                ASSERT_EQ(int(cov[i]), ref[i]) << x << "," << y;
                // The grid spans [4.5, 196.5] x [4.5, 148.5]; its left and top borders own their centres.
                const bool in = x + 0.5f >= 4.5f && x + 0.5f < 196.5f && y + 0.5f > 4.5f && y + 0.5f <= 148.5f;
                if (jitter == 0 || (x > 8 && x < 192 && y > 8 && y < 144)) {
                    ASSERT_EQ(cov[i], in ? 1u : 0u) << x << "," << y << " jitter " << jitter;
                }
            }
    }
}

TEST(FillRule, TopLeftRuleOnPixelCentreEdges) {
    // The square [2.5, 6.5]^2 split along its diagonal. Pixel centres on the left edge (x = 2.5)
    // and the top edge (y = 6.5) belong to it; on the right (x = 6.5) and bottom (y = 2.5) edges
    // they do not. So exactly the pixels x in 2..5, y in 3..6 are covered, once each.
    const int W = 10, H = 10;
    const std::vector<Vec3> corners = {{2.5f, 2.5f, 0}, {6.5f, 2.5f, 0}, {6.5f, 6.5f, 0},
                                       {2.5f, 2.5f, 0}, {6.5f, 6.5f, 0}, {2.5f, 6.5f, 0}};
    const auto cov = pipelineCoverage(corners, W, H);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const bool expected = x >= 2 && x <= 5 && y >= 3 && y <= 6;
            EXPECT_EQ(cov[std::size_t(y * W + x)], expected ? 1u : 0u) << x << "," << y;
        }
    // The lower-right triangle alone. Its diagonal passes through pixel centres (3.5, 3.5),
    // (4.5, 4.5), (5.5, 5.5); in counter-clockwise order it runs from (6.5, 6.5) down to
    // (2.5, 2.5), so it is a left edge (inside to its right) and owns those centres.
    const std::vector<Vec3> lower = {{2.5f, 2.5f, 0}, {6.5f, 2.5f, 0}, {6.5f, 6.5f, 0}};
    const auto c1 = pipelineCoverage(lower, W, H);
    EXPECT_EQ(c1[std::size_t(3 * W + 2)], 0u);  // centre (2.5, 3.5) is above the diagonal
    EXPECT_EQ(c1[std::size_t(3 * W + 3)], 1u);  // centre (3.5, 3.5) on the diagonal: owned
    EXPECT_EQ(c1[std::size_t(5 * W + 5)], 1u);
    EXPECT_EQ(c1[std::size_t(2 * W + 4)], 0u);  // bottom edge y = 2.5: not owned
    EXPECT_EQ(c1[std::size_t(4 * W + 6)], 0u);  // right edge x = 6.5: not owned
}

TEST(FillRule, RandomTrianglesMatchReference) {
    // Random triangles of every size and orientation, some crossing the screen border and the
    // tile borders: the tiled rasterizer and the brute-force reference agree on every pixel.
    const int W = 300, H = 200;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> ux(-40.0f, float(W) + 40.0f), uy(-40.0f, float(H) + 40.0f);
    std::uniform_real_distribution<float> small(-6.0f, 6.0f);
    std::vector<Vec3> corners;
    for (int i = 0; i < 400; ++i) {
        const Vec3 a{ux(rng), uy(rng), 0};
        if (i % 2) {
            corners.insert(corners.end(), {a, {ux(rng), uy(rng), 0}, {ux(rng), uy(rng), 0}});
        } else {
            // Small ones, some on the 1/256 grid's exact pixel centres.
            const Vec3 b = a + Vec3(small(rng), small(rng), 0), c = a + Vec3(small(rng), small(rng), 0);
            corners.insert(corners.end(), {a, b, c});
        }
    }
    // On the 1/256 grid, so the camera's float arithmetic cannot move a vertex across a rounding
    // boundary of the snap that the reference computes from the exact value.
    for (Vec3& c : corners) c = {std::round(c.x * 256.0f) / 256.0f, std::round(c.y * 256.0f) / 256.0f, 0};
    const auto cov = pipelineCoverage(corners, W, H);
    const auto ref = test::referenceCoverage(refTriangles(corners), W, H);
    long total = 0;
    for (std::size_t i = 0; i < cov.size(); ++i) {
        ASSERT_EQ(int(cov[i]), ref[i]) << "pixel " << i % W << "," << i / W;
        total += ref[i];
    }
    EXPECT_GT(total, 100000);
}

}  // namespace
}  // namespace prism
