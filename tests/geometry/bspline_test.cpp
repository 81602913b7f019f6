// B-splines: basis properties, de Boor vs the basis, knot insertion, Bezier extraction, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

std::vector<Vec3d> randomPoints(std::mt19937& rng, std::size_t count) {
    std::uniform_real_distribution<double> d(-1.0, 1.0);
    std::vector<Vec3d> p(count);
    for (auto& q : p) q = {d(rng), d(rng), d(rng)};
    return p;
}

/// A few knot vectors of every kind for nCtrl points of degree p.
std::vector<std::vector<double>> knotVariety(std::size_t nCtrl, int p) {
    std::vector<std::vector<double>> out = {clampedUniformKnots(nCtrl, p), uniformKnots(nCtrl, p)};
    // clamped non-uniform, with a repeated interior knot when there is room
    std::vector<double> k = clampedUniformKnots(nCtrl, p);
    for (std::size_t i = std::size_t(p) + 1; i + std::size_t(p) + 1 < k.size(); ++i) k[i] = k[i] * k[i];
    if (k.size() > 2 * std::size_t(p) + 3) k[std::size_t(p) + 2] = k[std::size_t(p) + 1];
    out.push_back(k);
    // unclamped non-uniform
    std::vector<double> g(nCtrl + std::size_t(p) + 1);
    double acc = 0.0;
    for (std::size_t i = 0; i < g.size(); ++i) g[i] = acc += 0.5 + double(i % 3);
    out.push_back(g);
    return out;
}

}  // namespace

TEST(BSplineBasis, PartitionOfUnityNonNegativityLocalSupport) {
    for (int p = 0; p <= 5; ++p)
        for (std::size_t n : {std::size_t(p) + 1, std::size_t(p) + 3, std::size_t(p) + 7})
            for (const auto& knots : knotVariety(n, p)) {
                const double lo = knots[std::size_t(p)], hi = knots[n];
                for (int s = 0; s <= 100; ++s) {
                    const double u = lo + (hi - lo) * s / 100.0;
                    const auto b = basisFunctions(knots, p, n, u);
                    const int span = findSpan(knots, p, n, u);
                    double sum = 0.0;
                    for (std::size_t i = 0; i < n; ++i) {
                        EXPECT_GE(b[i], -1e-15);
                        sum += b[i];
                        // local support: N_{i,p} vanishes outside [t_i, t_{i+p+1}), so only
                        // N_{span-p} .. N_{span} can be non-zero
                        if (int(i) < span - p || int(i) > span) {
                            EXPECT_EQ(b[i], 0.0);
                        }
                        // the recursive Cox-de Boor agrees with the bottom-up table
                        EXPECT_NEAR(coxDeBoor(knots, p, n, int(i), u), b[i], 1e-14);
                    }
                    EXPECT_NEAR(sum, 1.0, 1e-13) << "p=" << p << " n=" << n << " u=" << u;
                }
            }
}

TEST(BSpline, DeBoorAgreesWithTheBasis) {
    std::mt19937 rng(5);
    for (int p = 0; p <= 5; ++p)
        for (std::size_t n : {std::size_t(p) + 1, std::size_t(p) + 4, std::size_t(p) + 9})
            for (const auto& knots : knotVariety(n, p)) {
                BSpline<Vec3d> c{p, knots, randomPoints(rng, n)};
                const auto [lo, hi] = c.domain();
                for (int s = 0; s <= 50; ++s) {
                    const double u = lo + (hi - lo) * s / 50.0;
                    EXPECT_LT(length(deBoor(c, u) - bsplineByBasis(c, u)), 1e-12);
                    const auto steps = deBoorSteps(c, u);
                    EXPECT_LT(length(steps.point - deBoor(c, u)), 1e-14);
                    EXPECT_EQ(steps.levels.size(), std::size_t(p) + 1);
                }
            }
}

TEST(BSpline, ClampedInterpolatesTheEnds) {
    std::mt19937 rng(8);
    for (int p = 1; p <= 4; ++p) {
        BSpline<Vec3d> c{p, clampedUniformKnots(7, p), randomPoints(rng, 7)};
        EXPECT_LT(length(deBoor(c, 0.0) - c.points.front()), 1e-14);
        EXPECT_LT(length(deBoor(c, 1.0) - c.points.back()), 1e-14);
        EXPECT_LT(length(bsplineByBasis(c, 1.0) - c.points.back()), 1e-14);
    }
}

TEST(BSpline, ClampedWithDegreePlusOnePointsIsTheBezierCurve) {
    std::mt19937 rng(11);
    for (int p = 1; p <= 8; ++p) {
        const auto pts = randomPoints(rng, std::size_t(p) + 1);
        BSpline<Vec3d> c{p, clampedUniformKnots(pts.size(), p), pts};
        for (int s = 0; s <= 20; ++s)
            EXPECT_LT(length(deBoor(c, s / 20.0) - deCasteljau(pts, s / 20.0)), 1e-13);
    }
}

TEST(BSpline, KnotInsertionKeepsTheCurve) {
    std::mt19937 rng(13);
    for (int p = 1; p <= 4; ++p)
        for (const auto& knots : knotVariety(p + 5, p)) {
            BSpline<Vec3d> c{p, knots, randomPoints(rng, std::size_t(p) + 5)};
            const auto [lo, hi] = c.domain();
            BSpline<Vec3d> d = c;
            for (double f : {0.3, 0.3, 0.61, 0.0, 0.95}) d = insertKnot(d, lo + f * (hi - lo));
            EXPECT_EQ(d.points.size(), c.points.size() + 5);
            EXPECT_EQ(d.domain(), c.domain());
            for (int s = 0; s <= 40; ++s) {
                const double u = lo + (hi - lo) * s / 40.0;
                EXPECT_LT(length(deBoor(d, u) - deBoor(c, u)), 1e-12);
            }
        }
}

TEST(BSpline, ToBezierSegments) {
    std::mt19937 rng(17);
    for (int p = 1; p <= 4; ++p) {
        BSpline<Vec3d> c{p, knotVariety(p + 6, p)[2], randomPoints(rng, std::size_t(p) + 6)};
        const auto segs = toBezierSegments(c);
        // one segment per non-empty span, each reproducing its part of the curve
        std::vector<double> breaks;
        for (std::size_t i = std::size_t(p); i < c.points.size(); ++i)
            if (c.knots[i] < c.knots[i + 1]) breaks.push_back(c.knots[i]);
        breaks.push_back(c.knots[c.points.size()]);
        ASSERT_EQ(segs.size() + 1, breaks.size());
        for (std::size_t s = 0; s < segs.size(); ++s) {
            ASSERT_EQ(segs[s].size(), std::size_t(p) + 1);
            for (int j = 0; j < 10; ++j) {  // v < 1: at a knot of multiplicity p + 1 the curve jumps
                const double v = j / 10.0;
                const double u = breaks[s] + v * (breaks[s + 1] - breaks[s]);
                EXPECT_LT(length(deCasteljau(segs[s], v) - deBoor(c, u)), 1e-12);
            }
        }
    }
    BSpline<Vec3d> open{3, uniformKnots(6, 3), randomPoints(rng, 6)};
    EXPECT_THROW(toBezierSegments(open), Error);
}

TEST(BSpline, DerivativeMatchesFiniteDifferences) {
    std::mt19937 rng(19);
    for (int p = 1; p <= 4; ++p)
        for (const auto& knots : knotVariety(p + 5, p)) {
            BSpline<Vec3d> c{p, knots, randomPoints(rng, std::size_t(p) + 5)};
            const auto [lo, hi] = c.domain();
            for (double f : {0.13, 0.5, 0.77}) {
                const double u = lo + f * (hi - lo), h = 1e-6 * (hi - lo);
                if (std::abs(u - knots[std::size_t(findSpan(knots, p, c.points.size(), u))]) < 4 * h) continue;
                const Vec3d fd = (deBoor(c, u + h) - deBoor(c, u - h)) / (2 * h);
                EXPECT_LT(length(bsplineDerivative(c, u) - fd), 1e-5 * (1 + length(fd)));
            }
        }
}

TEST(BSpline, PeriodicIsClosedAndSmooth) {
    const std::vector<Vec2d> square = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}, {0.5, -0.5}};
    for (int p = 1; p <= 3; ++p) {
        const auto c = periodicBSpline(square, p);
        const auto [lo, hi] = c.domain();
        EXPECT_EQ(lo, 0.0);
        EXPECT_EQ(hi, 1.0);
        EXPECT_LT(length(deBoor(c, 0.0) - deBoor(c, 1.0)), 1e-14);
        if (p >= 2) {
            EXPECT_LT(length(bsplineDerivative(c, 0.0) - bsplineDerivative(c, 1.0)), 1e-12);
        }
    }
}

TEST(BSpline, InvalidKnotsThrowWithAClearMessage) {
    const std::vector<Vec2d> pts = {{0, 0}, {1, 1}, {2, 0}, {3, 1}};
    BSpline<Vec2d> wrongCount{3, {0, 0, 0, 0, 1, 1, 1}, pts};
    try {
        deBoor(wrongCount, 0.5);
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("need 8 knots"), std::string::npos) << e.what();
    }
    BSpline<Vec2d> decreasing{3, {0, 0, 0, 0, 1, 0.5, 1, 1}, pts};
    try {
        bsplineByBasis(decreasing, 0.5);
        FAIL() << "no throw";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("non-decreasing"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("knot 5"), std::string::npos) << e.what();
    }
    BSpline<Vec2d> empty{3, {0, 0, 0, 0, 0, 0, 0, 0}, pts};
    EXPECT_THROW(deBoor(empty, 0.0), Error);
    BSpline<Vec2d> tooFew{4, {0, 0, 0, 0, 0, 1, 1, 1, 1}, pts};
    EXPECT_THROW(deBoor(tooFew, 0.0), Error);
    BSpline<Vec2d> ok{3, clampedUniformKnots(4, 3), pts};
    EXPECT_THROW(insertKnot(ok, 2.0), Error);
}

TEST(BSpline, ClampedKeepsTheCurveOfUnclampedAndPeriodicOnes) {
    std::mt19937 rng(23);
    for (int p = 1; p <= 4; ++p)
        for (const auto& knots : knotVariety(p + 5, p)) {
            BSpline<Vec3d> c{p, knots, randomPoints(rng, std::size_t(p) + 5)};
            const auto d = clamped(c);
            EXPECT_TRUE(isClamped(d.knots, p));
            EXPECT_EQ(d.domain(), c.domain());
            const auto [lo, hi] = c.domain();
            for (int s = 0; s <= 30; ++s) {
                const double u = lo + (hi - lo) * s / 30.0;
                EXPECT_LT(length(deBoor(d, u) - deBoor(c, u)), 1e-12);
            }
            const auto r = reversed(c);
            EXPECT_LT(length(deBoor(r, -lo - 0.3 * (hi - lo)) - deBoor(c, lo + 0.3 * (hi - lo))), 1e-12);
            EXPECT_FALSE(toBezierSegments(d).empty());
        }
}
