// Adaptive flattening: the polyline stays within the pixel tolerance, and the segment count
// grows like the square root of the zoom, not wildly.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/geometry/bezier.h"
#include "prism/geometry/flatten.h"
#include "prism/math/transform.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

double distanceToSegment(const Vec2d& q, const Vec2d& a, const Vec2d& b) {
    const Vec2d ab = b - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    return length(q - (a + ab * t));
}

/// The largest pixel distance from densely sampled projected curve points to the projected polyline.
template <typename Eval>
double maxDeviationPx(Eval curve, const std::vector<Vec3d>& poly, const PixelProjection& proj, int samples = 4000) {
    std::vector<Vec2d> q;
    for (const auto& p : poly) q.push_back(proj(p));
    double worst = 0.0;
    for (int s = 0; s <= samples; ++s) {
        const Vec2d c = proj(curve(s / double(samples)));
        double best = 1e300;
        for (std::size_t i = 0; i + 1 < q.size(); ++i) best = std::min(best, distanceToSegment(c, q[i], q[i + 1]));
        worst = std::max(worst, best);
    }
    return worst;
}

const std::vector<Vec3d> kS = {{-1, -1, 0}, {-0.5, 2, 0.5}, {0.5, -2, -0.5}, {1, 1, 0}};

PixelProjection orthoZoom(double zoom) {
    // [-1, 1]^2 fills a 512 x 512 window at zoom 1
    return [zoom](const Vec3d& p) { return Vec2d(256.0 + 256.0 * zoom * p.x, 256.0 + 256.0 * zoom * p.y); };
}

}  // namespace

TEST(Flatten, WithinToleranceOrthographic) {
    for (double tol : {0.1, 0.25, 1.0, 4.0})
        for (double zoom : {0.5, 1.0, 8.0}) {
            const auto proj = orthoZoom(zoom);
            const auto poly = flattenBezier(kS, proj, {tol, 20});
            EXPECT_EQ(poly.front(), kS.front());
            EXPECT_EQ(poly.back(), kS.back());
            EXPECT_LE(maxDeviationPx([](double u) { return deCasteljau(kS, u); }, poly, proj), tol)
                << "tol=" << tol << " zoom=" << zoom << " segments=" << poly.size() - 1;
        }
}

TEST(Flatten, WithinToleranceUnderPerspective) {
    const Mat4d mvp = perspective(60.0, 4.0 / 3.0, 0.1, 100.0) *
                      lookAt(Vec3d(0.5, 1.0, 3.0), Vec3d(0, 0, 0), Vec3d(0, 1, 0));
    const auto proj = projectionFromMatrix(mvp, 800.0, 600.0);
    const auto poly = flattenBezier(kS, proj, {0.25, 20});
    EXPECT_LE(maxDeviationPx([](double u) { return deCasteljau(kS, u); }, poly, proj), 0.25);
    // the float version for the raster pipeline: same vertices
    const auto f = flatten(kS, proj, {0.25, 20});
    ASSERT_EQ(f.size(), poly.size());
    EXPECT_EQ(f[3], Vec3(poly[3]));
}

TEST(Flatten, SegmentCountGrowsLikeTheSquareRootOfZoom) {
    std::vector<double> counts;
    for (double zoom : {1.0, 4.0, 16.0, 64.0}) counts.push_back(double(flattenBezier(kS, orthoZoom(zoom)).size() - 1));
    for (std::size_t i = 1; i < counts.size(); ++i) {
        const double growth = counts[i] / counts[i - 1];  // ideal: sqrt(4) = 2
        EXPECT_GE(growth, 1.3) << counts[i - 1] << " -> " << counts[i];
        EXPECT_LE(growth, 3.5) << counts[i - 1] << " -> " << counts[i];
    }
    // Not wildly more than needed: compare with the fewest uniform-in-u segments that meet the
    // tolerance (the control-polygon test is conservative and splits by halves, so allow 3x).
    const auto proj = orthoZoom(16.0);
    int uniform = 1;
    for (;; ++uniform) {
        std::vector<Vec3d> poly;
        for (int i = 0; i <= uniform; ++i) poly.push_back(deCasteljau(kS, i / double(uniform)));
        if (maxDeviationPx([](double u) { return deCasteljau(kS, u); }, poly, proj, 1000) <= 0.25) break;
    }
    EXPECT_LE(counts[2], 3.0 * uniform) << "adaptive " << counts[2] << " vs uniform " << uniform;
}

TEST(Flatten, StraightLineIsOneSegment) {
    const std::vector<Vec3d> line = {{0, 0, 0}, {1, 1, 0}, {2, 2, 0}, {3, 3, 0}};
    EXPECT_EQ(flattenBezier(line, orthoZoom(100.0)).size(), 2u);
}

TEST(Flatten, RationalCircleAndBSpline) {
    const std::vector<Vec3d> arc = {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<double> w = {1.0, std::sqrt(0.5), 1.0};
    const auto proj = orthoZoom(100.0);  // radius 25600 px
    const auto poly = flattenRationalBezier(arc, w, proj, {0.5, 20});
    EXPECT_LE(maxDeviationPx([&](double u) { return rationalBezier(arc, w, u); }, poly, proj), 0.5);
    for (const auto& p : poly) EXPECT_NEAR(length(p), 1.0, 1e-12);  // the vertices are on the circle

    // a periodic B-spline (unclamped knots) flattens to a closed polyline
    const std::vector<Vec3d> cyc = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
    const auto c = periodicBSpline(cyc, 3);
    const auto pl = flattenBSpline(c, orthoZoom(1.0));
    EXPECT_LT(length(pl.front() - pl.back()), 1e-12);
    EXPECT_LE(maxDeviationPx([&](double u) { return deBoor(c, u); }, pl, orthoZoom(1.0)), 0.25);
}

TEST(Flatten, BehindTheEyeStaysBoundedAndFinite) {
    const Mat4d mvp = perspective(60.0, 1.0, 0.1, 100.0);
    const std::vector<Vec3d> crossing = {{0, 0, -2}, {1, 0, 1}, {0, 1, 2}};  // passes behind the eye
    const auto poly = flattenBezier(crossing, projectionFromMatrix(mvp, 100.0, 100.0), {0.25, 10});
    EXPECT_LE(poly.size(), (1u << 10) + 1);
    for (const auto& p : poly) EXPECT_TRUE(isFinite(p));
    EXPECT_THROW(flattenBezier(kS, orthoZoom(1.0), {0.0, 10}), Error);
}
