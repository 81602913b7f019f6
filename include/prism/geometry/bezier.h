// prism/geometry/bezier.h -- Bezier curves of any degree, polynomial and rational.
//
// A Bezier curve of degree n has n + 1 control points P_0..P_n and is
//     C(u) = sum_k B_k^n(u) P_k,   B_k^n(u) = C(n, k) (1 - u)^(n - k) u^k,   u in [0, 1].
// prism evaluates it two ways, both kept on purpose: directly through the Bernstein basis, and by
// de Casteljau's repeated linear interpolation P_i^r = (1 - u) P_i^{r-1} + u P_{i+1}^{r-1}, whose
// intermediate points (the "pyramid") also give the subdivision of the curve at u and its tangent.
//
// Everything is templated on the point type P and instantiated (in src/geometry/bezier.cpp) for
// Vec2d, Vec3d and Vec4d (homogeneous points, which the rational curves use). Control points
// are passed as std::vector<P>; an empty vector is a bug of the caller (PRISM_CHECK).
#pragma once

#include <utility>
#include <vector>

#include "prism/math/vec.h"

namespace prism {

// ---- the Bernstein basis -----------------------------------------------------------------------
/// The binomial coefficient C(n, k) = n! / (k! (n - k)!) as a double (exact up to n = 56 or so).
double binomial(int n, int k);
/// B_k^n(u) = C(n, k) (1 - u)^(n - k) u^k; zero for k < 0 or k > n.
double bernstein(int n, int k, double u);
/// All n + 1 Bernstein weights at u, B_0^n(u) .. B_n^n(u); they sum to 1.
std::vector<double> bernsteinBasis(int n, double u);

// ---- evaluation ------------------------------------------------------------------------------
/// C(u) = sum_k B_k^n(u) P_k, the basis evaluated term by term.
template <typename P> P bezierBernstein(const std::vector<P>& ctrl, double u);
/// C(u) by de Casteljau: n rounds of linear interpolation, O(n^2), numerically very stable.
template <typename P> P deCasteljau(const std::vector<P>& ctrl, double u);
/// The whole de Casteljau pyramid at u: level 0 is the control polygon (n + 1 points), level r has
/// n + 1 - r points P_i^r, and level n is the single point C(u).
template <typename P> std::vector<std::vector<P>> deCasteljauPyramid(const std::vector<P>& ctrl, double u);

// ---- derivatives -------------------------------------------------------------------------------
/// The hodograph: the control points n (P_{k+1} - P_k) of C'(u), a Bezier curve of degree n - 1.
/// A single point (degree 0) has the hodograph {zero}.
template <typename P> std::vector<P> hodograph(const std::vector<P>& ctrl);
/// The order-th derivative C^(order)(u) (order >= 0), by repeated hodographs.
template <typename P> P bezierDerivative(const std::vector<P>& ctrl, double u, int order = 1);
/// The unit tangent at u. Where C'(u) vanishes (coincident end control points) it takes the
/// direction of the first non-zero higher derivative, which is the limit of C'(u)/|C'(u)|; a
/// curve that is a single point returns the zero vector, never NaN.
template <typename P> P bezierTangent(const std::vector<P>& ctrl, double u);

// ---- subdivision and degree elevation -----------------------------------------------------------
/// Splits the curve at u into two Bezier curves of the same degree: the left one is the pyramid's
/// first points P_0^0, P_0^1, .., P_0^n and covers [0, u]; the right one is P_0^n, P_1^{n-1}, ..,
/// P_n^0 and covers [u, 1]. Reparametrised to [0, 1], each reproduces its piece exactly.
template <typename P> std::pair<std::vector<P>, std::vector<P>> subdivide(const std::vector<P>& ctrl, double u);
/// The same curve as degree n + 1: Q_k = (k / (n+1)) P_{k-1} + (1 - k / (n+1)) P_k.
template <typename P> std::vector<P> elevateDegree(const std::vector<P>& ctrl);

// ---- rational Bezier curves ------------------------------------------------------------------
/// C(u) = sum_k w_k B_k^n(u) P_k / sum_k w_k B_k^n(u). Weights must be > 0 (positive weights keep
/// the curve in the control points' convex hull); a wrong count or weight throws prism::Error.
/// Evaluated by de Casteljau on the homogeneous points (w P, w), then divided by w.
template <typename P> P rationalBezier(const std::vector<P>& ctrl, const std::vector<double>& weights, double u);
/// The first derivative of the rational curve: (A'(u) - w'(u) C(u)) / w(u), with A = sum w_k B_k P_k.
template <typename P> P rationalBezierDerivative(const std::vector<P>& ctrl, const std::vector<double>& weights, double u);
/// Lifts P to homogeneous coordinates (w x, w y, w z, w); 2D points get z = 0. Splitting these with
/// subdivide() splits the rational curve.
std::vector<Vec4d> homogeneous(const std::vector<Vec3d>& ctrl, const std::vector<double>& weights);
/// The weights of an exact circular arc of angle `theta` (< 180 degrees) with the given end points
/// and the corner of their tangents as the middle control point: {1, cos(theta / 2), 1}.
std::vector<double> circularArcWeights(double thetaRadians);

// ---- for drawing (float points, as the raster pipeline takes them) ---------------------------------
/// The control points as a polyline (2D points get z = 0).
std::vector<Vec3> controlPolygon(const std::vector<Vec3d>& ctrl);
std::vector<Vec3> controlPolygon(const std::vector<Vec2d>& ctrl);
/// The de Casteljau construction at u as polylines, one per pyramid level: level 0 is the control
/// polygon, each next level joins the interpolated points, and the last "polyline" is the single
/// point C(u). Draw them in different colours and a learner sees how the point is built.
std::vector<std::vector<Vec3>> deCasteljauConstruction(const std::vector<Vec3d>& ctrl, double u);
std::vector<std::vector<Vec3>> deCasteljauConstruction(const std::vector<Vec2d>& ctrl, double u);

/// 2D points as 3D ones with z = 0.
std::vector<Vec3d> lift3(const std::vector<Vec2d>& pts);

#define PRISM_BEZIER_EXTERN(P)                                                                              \
    extern template P bezierBernstein(const std::vector<P>&, double);                                       \
    extern template P deCasteljau(const std::vector<P>&, double);                                           \
    extern template std::vector<std::vector<P>> deCasteljauPyramid(const std::vector<P>&, double);          \
    extern template std::vector<P> hodograph(const std::vector<P>&);                                        \
    extern template P bezierDerivative(const std::vector<P>&, double, int);                                 \
    extern template P bezierTangent(const std::vector<P>&, double);                                         \
    extern template std::pair<std::vector<P>, std::vector<P>> subdivide(const std::vector<P>&, double);     \
    extern template std::vector<P> elevateDegree(const std::vector<P>&);                                    \
    extern template P rationalBezier(const std::vector<P>&, const std::vector<double>&, double);            \
    extern template P rationalBezierDerivative(const std::vector<P>&, const std::vector<double>&, double);
PRISM_BEZIER_EXTERN(Vec2d)
PRISM_BEZIER_EXTERN(Vec3d)
PRISM_BEZIER_EXTERN(Vec4d)
#undef PRISM_BEZIER_EXTERN

}  // namespace prism
