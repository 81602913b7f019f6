// prism/geometry/flatten.h -- adaptive flattening of curves to polylines, to a tolerance in pixels.
//
// A curve is drawn as a polyline. How many segments it needs depends on how large it appears:
// so the tolerance is given in window pixels after projection, and the curve is subdivided
// (de Casteljau at u = 1/2) until each piece's control polygon, projected, lies within the
// tolerance of the piece's chord. Because a Bezier curve lies in the convex hull of its control
// points, and a perspective projection maps a curve in front of the eye to a rational curve whose
// control points are the projected ones (with positive weights), the whole projected piece is
// then within the tolerance of the chord: the bound is rigorous, not a heuristic. A depth limit
// stops the recursion for curves that cross the eye plane or are absurdly magnified.
#pragma once

#include <functional>
#include <vector>

#include "prism/geometry/bspline.h"
#include "prism/math/mat.h"

namespace prism {

/// Maps a world-space point to window pixels (x right, y up, as after glViewport).
using PixelProjection = std::function<Vec2d(const Vec3d&)>;

/// p -> viewport(width, height) * mvp * (p, 1), divided by w. A point at or behind the eye plane
/// (clip w <= 0) has no image; it is mapped with w clamped to a tiny positive value, so such a
/// curve is simply subdivided to the depth limit (clip the polyline afterwards, as the raster
/// pipeline does for lines).
PixelProjection projectionFromMatrix(const Mat4d& mvp, double width, double height);
PixelProjection projectionFromMatrix(const Mat4& mvp, int width, int height);

struct FlattenOptions {
    double tolerancePx = 0.25;  ///< the largest distance, in pixels, between the curve and the polyline
    int maxDepth = 14;          ///< subdivision limit: at most 2^maxDepth segments per Bezier piece
};

/// The distance in pixels from the projected control points P_1..P_{n-1} to the projected chord
/// P_0 P_n (as a segment, so loops are caught): the flatness measure of one piece.
double projectedFlatness(const std::vector<Vec4d>& homogeneousCtrl, const PixelProjection& project);

/// Polyline vertices in world space, from C(0) to C(1); consecutive vertices are curve points.
std::vector<Vec3d> flattenBezier(const std::vector<Vec3d>& ctrl, const PixelProjection& project,
                                 const FlattenOptions& options = {});
/// A rational curve (weights > 0), subdivided in homogeneous coordinates.
std::vector<Vec3d> flattenRationalBezier(const std::vector<Vec3d>& ctrl, const std::vector<double>& weights,
                                         const PixelProjection& project, const FlattenOptions& options = {});
/// Any B-spline (clamped, unclamped or periodic): its Bezier pieces flattened one after another.
std::vector<Vec3d> flattenBSpline(const BSpline<Vec3d>& curve, const PixelProjection& project,
                                  const FlattenOptions& options = {});

/// The same, as float points for the raster pipeline's polylines.
std::vector<Vec3> flatten(const std::vector<Vec3d>& bezierCtrl, const PixelProjection& project,
                          const FlattenOptions& options = {});
std::vector<Vec3> flatten(const BSpline<Vec3d>& curve, const PixelProjection& project,
                          const FlattenOptions& options = {});

/// Float copies of double points.
std::vector<Vec3> toFloat(const std::vector<Vec3d>& pts);

}  // namespace prism
