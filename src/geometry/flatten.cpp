// Adaptive flattening of Bezier, rational Bezier and B-spline curves to a pixel tolerance.
#include "prism/geometry/flatten.h"

#include <algorithm>
#include <cmath>

#include "prism/geometry/bezier.h"
#include "prism/util/error.h"

namespace prism {

namespace {

/// Distance from q to the segment [a, b].
double distanceToSegment(const Vec2d& q, const Vec2d& a, const Vec2d& b) {
    const Vec2d ab = b - a;
    const double len2 = dot(ab, ab);
    const double t = len2 > 0.0 ? std::clamp(dot(q - a, ab) / len2, 0.0, 1.0) : 0.0;
    return length(q - (a + ab * t));
}

Vec2d projectHomogeneous(const Vec4d& h, const PixelProjection& project) { return project(h.xyz() / h.w); }

/// Emits the end points of the flat pieces of one Bezier piece, C(0) excluded.
void flattenPiece(const std::vector<Vec4d>& h, const PixelProjection& project, const FlattenOptions& o, int depth,
                  std::vector<Vec3d>& out) {
    if (depth >= o.maxDepth || projectedFlatness(h, project) <= o.tolerancePx) {
        out.push_back(h.back().xyz() / h.back().w);  // the chord is close enough: keep its end
        return;
    }
    const auto [left, right] = subdivide(h, 0.5);  // de Casteljau halves
    flattenPiece(left, project, o, depth + 1, out);
    flattenPiece(right, project, o, depth + 1, out);
}

std::vector<Vec3d> flattenHomogeneous(const std::vector<Vec4d>& h, const PixelProjection& project,
                                      const FlattenOptions& o) {
    if (!(o.tolerancePx > 0.0)) throw Error("flatten: the tolerance must be > 0 pixels");
    PRISM_CHECK(!h.empty());
    std::vector<Vec3d> out{h.front().xyz() / h.front().w};
    if (h.size() > 1) flattenPiece(h, project, o, 0, out);
    return out;
}

}  // namespace

PixelProjection projectionFromMatrix(const Mat4d& mvp, double width, double height) {
    return [mvp, width, height](const Vec3d& p) {
        const Vec4d c = mvp * Vec4d(p, 1.0);
        const double w = std::max(c.w, 1e-12);  // behind the eye: no image; keep it finite
        return Vec2d((c.x / w + 1.0) * 0.5 * width, (c.y / w + 1.0) * 0.5 * height);
    };
}

PixelProjection projectionFromMatrix(const Mat4& mvp, int width, int height) {
    return projectionFromMatrix(Mat4d(mvp), double(width), double(height));
}

double projectedFlatness(const std::vector<Vec4d>& h, const PixelProjection& project) {
    const Vec2d a = projectHomogeneous(h.front(), project), b = projectHomogeneous(h.back(), project);
    double d = 0.0;
    for (std::size_t i = 1; i + 1 < h.size(); ++i) d = std::max(d, distanceToSegment(projectHomogeneous(h[i], project), a, b));
    return d;
}

std::vector<Vec3d> flattenBezier(const std::vector<Vec3d>& ctrl, const PixelProjection& project,
                                 const FlattenOptions& options) {
    return flattenHomogeneous(homogeneous(ctrl, std::vector<double>(ctrl.size(), 1.0)), project, options);
}

std::vector<Vec3d> flattenRationalBezier(const std::vector<Vec3d>& ctrl, const std::vector<double>& weights,
                                         const PixelProjection& project, const FlattenOptions& options) {
    return flattenHomogeneous(homogeneous(ctrl, weights), project, options);
}

std::vector<Vec3d> flattenBSpline(const BSpline<Vec3d>& curve, const PixelProjection& project,
                                  const FlattenOptions& options) {
    std::vector<Vec3d> out;
    for (const auto& seg : toBezierSegments(clamped(curve))) {
        auto piece = flattenBezier(seg, project, options);
        out.insert(out.end(), piece.begin() + (out.empty() ? 0 : 1), piece.end());  // shared end points once
    }
    return out;
}

std::vector<Vec3> toFloat(const std::vector<Vec3d>& pts) {
    std::vector<Vec3> out;
    out.reserve(pts.size());
    for (const Vec3d& p : pts) out.emplace_back(p);
    return out;
}

std::vector<Vec3> flatten(const std::vector<Vec3d>& bezierCtrl, const PixelProjection& project,
                          const FlattenOptions& options) {
    return toFloat(flattenBezier(bezierCtrl, project, options));
}

std::vector<Vec3> flatten(const BSpline<Vec3d>& curve, const PixelProjection& project, const FlattenOptions& options) {
    return toFloat(flattenBSpline(curve, project, options));
}

}  // namespace prism
