// Bezier curves: the two evaluations agree, the pyramid, derivatives, subdivision, elevation,
// rational arcs.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/geometry/bezier.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

std::vector<Vec3d> randomPoints3(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    std::vector<Vec3d> p(static_cast<std::size_t>(count));
    for (auto& q : p) q = {d(rng), d(rng), d(rng)};
    return p;
}
std::vector<Vec2d> randomPoints2(std::mt19937& rng, int count) {
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    std::vector<Vec2d> p(static_cast<std::size_t>(count));
    for (auto& q : p) q = {d(rng), d(rng)};
    return p;
}

const std::vector<Vec2d> kCubic = {{0, 0}, {1, 2}, {3, 3}, {4, 0}};

}  // namespace

TEST(Bernstein, BinomialAndPartitionOfUnity) {
    EXPECT_EQ(binomial(5, 2), 10.0);
    EXPECT_EQ(binomial(20, 10), 184756.0);
    EXPECT_EQ(binomial(3, 4), 0.0);
    for (int n = 0; n <= 20; ++n)
        for (double u : {0.0, 0.1, 0.37, 0.5, 0.99, 1.0}) {
            const auto b = bernsteinBasis(n, u);
            double sum = 0.0;
            for (double x : b) {
                EXPECT_GE(x, 0.0);
                sum += x;
            }
            EXPECT_NEAR(sum, 1.0, 1e-13) << "n=" << n << " u=" << u;
        }
    EXPECT_DOUBLE_EQ(bernstein(3, 1, 0.3), 3 * 0.7 * 0.7 * 0.3);
}

TEST(Bezier, BernsteinAndDeCasteljauAgreeUpToDegree20) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> ud(0.0, 1.0);
    for (int n = 0; n <= 20; ++n) {
        const auto p3 = randomPoints3(rng, n + 1);
        const auto p2 = randomPoints2(rng, n + 1);
        for (int s = 0; s < 50; ++s) {
            const double u = s == 0 ? 0.0 : (s == 1 ? 1.0 : ud(rng));
            EXPECT_LT(length(bezierBernstein(p3, u) - deCasteljau(p3, u)), 1e-12) << "n=" << n << " u=" << u;
            EXPECT_LT(length(bezierBernstein(p2, u) - deCasteljau(p2, u)), 1e-12) << "n=" << n << " u=" << u;
        }
    }
}

TEST(Bezier, EndpointsInterpolated) {
    EXPECT_EQ(deCasteljau(kCubic, 0.0), kCubic.front());
    EXPECT_EQ(deCasteljau(kCubic, 1.0), kCubic.back());
}

TEST(Bezier, PyramidLevels) {
    const auto levels = deCasteljauPyramid(kCubic, 0.3);
    ASSERT_EQ(levels.size(), 4u);
    for (std::size_t r = 0; r < levels.size(); ++r) EXPECT_EQ(levels[r].size(), 4 - r);
    // P_0^1 = 0.7 P_0 + 0.3 P_1
    EXPECT_NEAR(levels[1][0].x, 0.3, 1e-15);
    EXPECT_NEAR(levels[1][0].y, 0.6, 1e-15);
    EXPECT_LT(length(levels[3][0] - bezierBernstein(kCubic, 0.3)), 1e-14);
    const auto lines = deCasteljauConstruction(kCubic, 0.3);
    ASSERT_EQ(lines.size(), 4u);
    EXPECT_EQ(lines[3].size(), 1u);
    EXPECT_EQ(lines[0][1].z, 0.0f);
}

TEST(Bezier, DerivativeMatchesFiniteDifferences) {
    std::mt19937 rng(7);
    for (int n = 1; n <= 8; ++n) {
        const auto p = randomPoints3(rng, n + 1);
        for (double u : {0.1, 0.5, 0.8}) {
            const double h = 1e-6;
            const Vec3d fd = (deCasteljau(p, u + h) - deCasteljau(p, u - h)) / (2 * h);
            EXPECT_LT(length(bezierDerivative(p, u) - fd), 1e-7);
            const Vec3d fd2 = (bezierDerivative(p, u + h) - bezierDerivative(p, u - h)) / (2 * h);
            EXPECT_LT(length(bezierDerivative(p, u, 2) - fd2), 1e-6);
        }
    }
    // C'(0) = n (P_1 - P_0)
    const Vec2d d0 = bezierDerivative(kCubic, 0.0);
    EXPECT_NEAR(d0.x, 3.0, 1e-14);
    EXPECT_NEAR(d0.y, 6.0, 1e-14);
    EXPECT_EQ(bezierDerivative(kCubic, 0.5, 4), Vec2d(0, 0));  // degree 3: the 4th derivative is 0
}

TEST(Bezier, TangentAtDegenerateEnds) {
    // P_0 = P_1: C'(0) = 0; the tangent comes from C''(0), towards P_2.
    const std::vector<Vec2d> p = {{0, 0}, {0, 0}, {1, 0}, {1, 1}};
    const Vec2d t0 = bezierTangent(p, 0.0);
    EXPECT_NEAR(t0.x, 1.0, 1e-12);
    EXPECT_NEAR(t0.y, 0.0, 1e-12);
    // P_2 = P_3: at u = 1 the curve arrives from the direction of P_1 -> P_3.
    const std::vector<Vec2d> q = {{0, 0}, {1, 0}, {2, 0}, {2, 0}};
    const Vec2d t1 = bezierTangent(q, 1.0);
    EXPECT_NEAR(t1.x, 1.0, 1e-12);
    EXPECT_NEAR(t1.y, 0.0, 1e-12);
    // A single point has no tangent: zero, not NaN.
    const std::vector<Vec2d> pt = {{1, 1}, {1, 1}, {1, 1}};
    EXPECT_EQ(bezierTangent(pt, 0.5), Vec2d(0, 0));
}

TEST(Bezier, SubdivisionReproducesTheCurve) {
    std::mt19937 rng(99);
    for (int n = 1; n <= 10; ++n) {
        const auto p = randomPoints3(rng, n + 1);
        for (double split : {0.2, 0.5, 0.73}) {
            const auto [left, right] = subdivide(p, split);
            ASSERT_EQ(left.size(), p.size());
            ASSERT_EQ(right.size(), p.size());
            for (int s = 0; s <= 20; ++s) {
                const double v = s / 20.0;
                EXPECT_LT(length(deCasteljau(left, v) - deCasteljau(p, v * split)), 1e-13);
                EXPECT_LT(length(deCasteljau(right, v) - deCasteljau(p, split + v * (1 - split))), 1e-13);
            }
        }
    }
}

TEST(Bezier, DegreeElevationKeepsTheCurve) {
    std::mt19937 rng(3);
    for (int n = 0; n <= 10; ++n) {
        const auto p = randomPoints2(rng, n + 1);
        auto q = elevateDegree(p);
        ASSERT_EQ(q.size(), p.size() + 1);
        q = elevateDegree(q);
        for (int s = 0; s <= 20; ++s)
            EXPECT_LT(length(deCasteljau(q, s / 20.0) - deCasteljau(p, s / 20.0)), 1e-13);
    }
}

TEST(RationalBezier, QuarterCircleHasRadiusOne) {
    const std::vector<Vec2d> p = {{1, 0}, {1, 1}, {0, 1}};
    const std::vector<double> w = {1.0, std::sqrt(2.0) / 2.0, 1.0};
    EXPECT_NEAR(circularArcWeights(kPi / 2)[1], w[1], 1e-15);
    for (int s = 0; s <= 1000; ++s) {
        const double u = s / 1000.0;
        const Vec2d c = rationalBezier(p, w, u);
        EXPECT_NEAR(length(c), 1.0, 1e-12) << "u=" << u;
        // the tangent is perpendicular to the radius
        const Vec2d d = rationalBezierDerivative(p, w, u);
        EXPECT_NEAR(dot(c, d), 0.0, 1e-12);
    }
    const Vec2d mid = rationalBezier(p, w, 0.5);
    EXPECT_NEAR(mid.x, std::sqrt(0.5), 1e-12);
}

TEST(RationalBezier, DerivativeMatchesFiniteDifferences) {
    const std::vector<Vec3d> p = {{0, 0, 0}, {1, 2, 0}, {2, -1, 1}, {3, 0, 0}};
    const std::vector<double> w = {1.0, 3.0, 0.5, 2.0};
    for (double u : {0.1, 0.5, 0.9}) {
        const double h = 1e-6;
        const Vec3d fd = (rationalBezier(p, w, u + h) - rationalBezier(p, w, u - h)) / (2 * h);
        EXPECT_LT(length(rationalBezierDerivative(p, w, u) - fd), 1e-6);
    }
}

TEST(RationalBezier, HomogeneousSubdivisionSplitsTheCurve) {
    const std::vector<Vec3d> p = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto h = homogeneous(p, {1.0, std::sqrt(0.5), 1.0});
    const auto [left, right] = subdivide(h, 0.5);
    for (const auto& half : {left, right})
        for (int s = 0; s <= 10; ++s) {
            const Vec4d q = deCasteljau(half, s / 10.0);
            EXPECT_NEAR(length(q.xyz() / q.w), 1.0, 1e-12);
        }
}

TEST(RationalBezier, BadWeightsThrow) {
    const std::vector<Vec2d> p = {{1, 0}, {1, 1}, {0, 1}};
    EXPECT_THROW(rationalBezier(p, {1.0, 1.0}, 0.5), Error);
    EXPECT_THROW(rationalBezier(p, {1.0, -1.0, 1.0}, 0.5), Error);
    EXPECT_THROW(circularArcWeights(4.0), Error);
}
