// Tensor-product patches: exact normals, degenerate poles, tessellation, B-spline patches.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/geometry/bspline.h"
#include "prism/geometry/patch.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

BezierPatch gridPatch(const std::function<Vec3d(double, double)>& f, int du = 3, int dv = 3) {
    BezierPatch p;
    p.degreeU = du;
    p.degreeV = dv;
    for (int j = 0; j <= dv; ++j)
        for (int i = 0; i <= du; ++i) p.points.push_back(f(double(i) / du, double(j) / dv));
    return p;
}

BezierPatch randomPatch(std::mt19937& rng) {
    std::uniform_real_distribution<double> d(-0.3, 0.3);
    return gridPatch([&](double a, double b) { return Vec3d(a + d(rng), b + d(rng), d(rng)); });
}

/// The quarter cylinder of radius 1 around +z, u along the arc from +x to +y, v up the axis.
BezierPatch quarterCylinder() {
    const double k = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);  // the usual cubic circle constant
    const Vec3d arc[4] = {{1, 0, 0}, {1, k, 0}, {k, 1, 0}, {0, 1, 0}};
    BezierPatch p;
    for (int j = 0; j <= 3; ++j)
        for (int i = 0; i <= 3; ++i) p.points.push_back(arc[i] + Vec3d(0, 0, 2.0 * j / 3.0));
    return p;
}

/// A dome: row v = 0 collapses to the pole (0, 0, 1), like the teapot lid.
BezierPatch dome() {
    const double k = 4.0 / 3.0 * (std::sqrt(2.0) - 1.0);
    const Vec3d arc[4] = {{1, 0, 0}, {1, k, 0}, {k, 1, 0}, {0, 1, 0}};
    const double radius[4] = {0.0, 0.6, 1.0, 1.0};
    const double height[4] = {1.0, 1.0, 0.6, 0.0};
    BezierPatch p;
    for (int j = 0; j <= 3; ++j)
        for (int i = 0; i <= 3; ++i) p.points.push_back(arc[i] * radius[j] + Vec3d(0, 0, height[j]));
    return p;
}

}  // namespace

TEST(Patch, PlanarPatchHasThePlaneNormal) {
    // z = 0.5 x + 0.2 y, control points unevenly spaced within the plane
    const auto p = gridPatch([](double a, double b) {
        const double x = a * a + 0.1 * b, y = b + 0.2 * a * b;
        return Vec3d(x, y, 0.5 * x + 0.2 * y);
    });
    const Vec3d expected = normalize(Vec3d(-0.5, -0.2, 1.0));
    for (double u : {0.0, 0.3, 0.7, 1.0})
        for (double v : {0.0, 0.5, 1.0}) EXPECT_LT(length(evaluate(p, u, v).normal - expected), 1e-12);
}

TEST(Patch, NormalsAreUnitAndMatchFiniteDifferences) {
    std::mt19937 rng(42);
    for (int trial = 0; trial < 10; ++trial) {
        const auto p = randomPatch(rng);
        for (double u : {0.1, 0.4, 0.9})
            for (double v : {0.2, 0.5, 0.8}) {
                const auto s = evaluate(p, u, v);
                EXPECT_NEAR(length(s.normal), 1.0, 1e-12);
                const double h = 1e-6;
                const Vec3d su = (evaluate(p, u + h, v).position - evaluate(p, u - h, v).position) / (2 * h);
                const Vec3d sv = (evaluate(p, u, v + h).position - evaluate(p, u, v - h).position) / (2 * h);
                EXPECT_LT(length(su - s.du), 1e-7);
                EXPECT_LT(length(sv - s.dv), 1e-7);
                EXPECT_LT(length(normalize(cross(su, sv)) - s.normal), 1e-6);
                const Vec3d suv = (evaluate(p, u + h, v).dv - evaluate(p, u - h, v).dv) / (2 * h);
                EXPECT_LT(length(suv - s.duv), 1e-6);
                const Vec3d suu = (evaluate(p, u + h, v).du - evaluate(p, u - h, v).du) / (2 * h);
                EXPECT_LT(length(suu - s.duu), 1e-6);
            }
    }
}

TEST(Patch, QuarterCylinderHasRadialNormals) {
    const auto p = quarterCylinder();
    for (int a = 0; a <= 10; ++a)
        for (int b = 0; b <= 4; ++b) {
            const auto s = evaluate(p, a / 10.0, b / 4.0);
            const Vec3d radial = normalize(Vec3d(s.position.x, s.position.y, 0.0));
            EXPECT_NEAR(s.normal.z, 0.0, 1e-12);
            EXPECT_GT(dot(s.normal, radial), 1.0 - 1e-6);  // exact for a true cylinder; the cubic arc is close
        }
}

TEST(Patch, DegeneratePoleGetsTheLimitNormal) {
    const auto p = dome();
    for (double u : {0.0, 0.25, 0.5, 1.0}) {
        const auto s = evaluate(p, u, 0.0);
        EXPECT_EQ(length(s.du), 0.0);  // the collapsed row
        EXPECT_TRUE(isFinite(s.normal));
        EXPECT_NEAR(length(s.normal), 1.0, 1e-12);
        // u runs CCW seen from above and v away from the pole: S_u x S_v faces into the dome
        EXPECT_LT(s.normal.z, -1.0 + 1e-9) << "u=" << u;
        EXPECT_GT(evaluate(reversedU(p), u, 0.0).normal.z, 1.0 - 1e-9) << "u=" << u;
        // the limit agrees with normals just inside the patch
        EXPECT_LT(length(evaluate(p, u, 1e-6).normal - s.normal), 1e-4);
    }
    // tessellation: no NaN, the pole slivers dropped
    const Mesh m = tessellate(p, {8, 8});
    EXPECT_EQ(m.triangleCount(), 2u * 64 - 8);
    for (const auto& n : m.normals) {
        EXPECT_TRUE(isFinite(n));
        EXPECT_NEAR(length(n), 1.0f, 1e-5f);
    }
}

TEST(Patch, AFullyCollapsedPatchGivesAFiniteNormal) {
    const auto p = gridPatch([](double, double) { return Vec3d(1, 2, 3); });
    const auto s = evaluate(p, 0.3, 0.3);
    EXPECT_TRUE(isFinite(s.normal));
    EXPECT_NEAR(length(s.normal), 1.0, 1e-12);
}

TEST(Patch, TessellationGridUvsAndWinding) {
    std::mt19937 rng(1);
    const auto p = randomPatch(rng);
    const Mesh m = tessellate(p, {5, 3});
    EXPECT_EQ(m.positions.size(), 6u * 4u);
    EXPECT_EQ(m.triangleCount(), 2u * 15u);
    EXPECT_EQ(m.uvs.front(), Vec2(0, 0));
    EXPECT_EQ(m.uvs.back(), Vec2(1, 1));
    // CCW seen from the normal side: the triangle's geometric normal agrees with its vertex normals
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const auto i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
        const Vec3 g = cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
        EXPECT_GT(dot(g, m.normals[i0] + m.normals[i1] + m.normals[i2]), 0.0f);
    }
    // reversing u flips the normals
    EXPECT_LT(length(evaluate(reversedU(p), 0.3, 0.6).normal + evaluate(p, 0.7, 0.6).normal), 1e-12);
    EXPECT_THROW(tessellate(p, {0, 3}), Error);
    BezierPatch bad = p;
    bad.points.pop_back();
    EXPECT_THROW(evaluate(bad, 0.5, 0.5), Error);
}

TEST(BSplinePatch, ClampedFourByFourIsTheBezierPatch) {
    std::mt19937 rng(2);
    const auto b = randomPatch(rng);
    BSplinePatch s{3, 3, 4, 4, clampedUniformKnots(4, 3), clampedUniformKnots(4, 3), b.points};
    for (double u : {0.0, 0.3, 1.0})
        for (double v : {0.0, 0.6, 1.0}) {
            const auto x = evaluate(s, u, v), y = evaluate(b, u, v);
            EXPECT_LT(length(x.position - y.position), 1e-13);
            EXPECT_LT(length(x.du - y.du), 1e-12);
            EXPECT_LT(length(x.dv - y.dv), 1e-12);
            EXPECT_LT(length(x.duv - y.duv), 1e-11);
            EXPECT_LT(length(x.normal - y.normal), 1e-12);
        }
}

TEST(BSplinePatch, LargerNetTessellatesWithFiniteNormals) {
    BSplinePatch s;
    s.degreeU = 3;
    s.degreeV = 2;
    s.countU = 7;
    s.countV = 5;
    s.knotsU = clampedUniformKnots(7, 3);
    s.knotsV = uniformKnots(5, 2);  // unclamped in v: domain [2, 5]
    for (int j = 0; j < 5; ++j)
        for (int i = 0; i < 7; ++i) s.points.emplace_back(i, j, std::sin(i) * std::cos(j));
    const auto [v0, v1] = s.domainV();
    EXPECT_EQ(v0, 2.0);
    EXPECT_EQ(v1, 5.0);
    const Mesh m = tessellate(s, {12, 9});
    EXPECT_EQ(m.triangleCount(), 2u * 12 * 9);
    for (const auto& n : m.normals) {
        EXPECT_TRUE(isFinite(n));
        EXPECT_NEAR(length(n), 1.0f, 1e-5f);
        EXPECT_GT(n.z, 0.0f);  // a height field over the xy grid, u = x, v = y: normals up
    }
    // normals agree with finite differences
    const double h = 1e-6;
    const auto e = evaluate(s, 0.37, 3.3);
    const Vec3d su = (evaluate(s, 0.37 + h, 3.3).position - evaluate(s, 0.37 - h, 3.3).position) / (2 * h);
    const Vec3d sv = (evaluate(s, 0.37, 3.3 + h).position - evaluate(s, 0.37, 3.3 - h).position) / (2 * h);
    EXPECT_LT(length(normalize(cross(su, sv)) - e.normal), 1e-6);
    s.knotsU.pop_back();
    EXPECT_THROW(tessellate(s), Error);
}

TEST(Patch, SegmentsForToleranceGrowWithZoom) {
    const auto p = quarterCylinder();
    auto proj = [](double zoom) {
        return PixelProjection([zoom](const Vec3d& q) { return Vec2d(100 * zoom * q.x, 100 * zoom * q.y); });
    };
    const auto [a, b] = segmentsForTolerance(p, proj(1.0), 0.5);
    const auto [c, d] = segmentsForTolerance(p, proj(16.0), 0.5);
    EXPECT_GE(a, 2);
    EXPECT_EQ(b, 1);  // seen down the axis, the v direction is flat (rulings project to points)
    EXPECT_EQ(d, 1);
    EXPECT_NEAR(double(c) / a, 4.0, 1.5);  // sqrt(16)
    // the chosen density meets the tolerance along the arc
    const int n = c;
    double worst = 0.0;
    for (int i = 0; i < n; ++i) {
        const Vec3d s0 = evaluate(p, double(i) / n, 0.0).position, s1 = evaluate(p, double(i + 1) / n, 0.0).position;
        const Vec3d mid = evaluate(p, (i + 0.5) / n, 0.0).position;
        worst = std::max(worst, 1600.0 * length((s0 + s1) * 0.5 - mid));
    }
    EXPECT_LE(worst, 0.5);
}
