// The data behind `prism explain curve`.
#include <gtest/gtest.h>

#include "prism/geometry/bezier.h"
#include "prism/geometry/curve_explain.h"
#include "prism/util/error.h"

using namespace prism;

TEST(ExplainCurve, BezierPyramidAndWeights) {
    const std::vector<Vec3d> p = {{0, 0, 0}, {1, 2, 0}, {3, 3, 0}, {4, 0, 0}};
    const auto e = explainBezier(p, 0.3);
    EXPECT_EQ(e.degree, 3);
    ASSERT_EQ(e.bernstein.size(), 4u);
    EXPECT_NEAR(e.bernstein[0], 0.343, 1e-15);
    EXPECT_NEAR(e.bernstein[1], 0.441, 1e-15);
    ASSERT_EQ(e.pyramid.size(), 4u);
    EXPECT_NEAR(e.point.x, 1.116, 1e-14);
    EXPECT_NEAR(e.point.y, 1.449, 1e-14);
    EXPECT_LT(length(e.point - e.bernsteinPoint), 1e-14);
    EXPECT_LT(length(e.derivative - (e.pyramid[2][1] - e.pyramid[2][0]) * 3.0), 1e-14);
    EXPECT_EQ(e.left.back(), e.point);
    EXPECT_EQ(e.right.front(), e.point);
}

TEST(ExplainCurve, RationalPyramidIsDividedByW) {
    const std::vector<Vec3d> p = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto e = explainBezier(p, 0.5, {1.0, std::sqrt(0.5), 1.0});
    EXPECT_NEAR(length(e.point), 1.0, 1e-14);
    EXPECT_NEAR(e.pyramid[1][0].y, std::sqrt(2.0) - 1.0, 1e-14);
}

TEST(ExplainCurve, DeBoorSteps) {
    BSpline<Vec3d> c{3, {0, 0, 0, 0, 1, 2, 2, 2, 2}, {{0, 0, 0}, {1, 2, 0}, {3, 3, 0}, {4, 0, 0}, {5, 2, 0}}};
    const auto e = explainBSpline(c, 0.5);
    EXPECT_EQ(e.steps.span, 3);
    ASSERT_EQ(e.steps.levels.size(), 4u);
    EXPECT_EQ(e.steps.alphas[1], (std::vector<double>{0.5, 0.25, 0.25}));
    EXPECT_EQ(e.steps.alphas[3], (std::vector<double>{0.5}));
    EXPECT_NEAR(e.steps.point.x, 1.46875, 1e-15);
    EXPECT_NEAR(e.basis[1], 0.59375, 1e-15);
    EXPECT_LT(length(e.basisPoint - e.steps.point), 1e-14);
    EXPECT_THROW(explainBSpline(c, 2.5), Error);
}
