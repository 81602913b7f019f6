// prism/geometry/curve_explain.h -- how a curve point is built, step by step, as data.
//
// `prism explain curve` prints these; they are plain data so a test, a notebook or a drawing of
// the construction can use them too. Points are 3D; 2D input has z = 0 (`dimension` says which).
#pragma once

#include <utility>
#include <vector>

#include "prism/geometry/bspline.h"

namespace prism {

struct BezierExplanation {
    int degree = 0;
    double u = 0.0;
    std::vector<double> bernstein;             ///< B_k^n(u), k = 0..n
    std::vector<std::vector<Vec3d>> pyramid;   ///< de Casteljau levels; level 0 = the control points
    Vec3d point;                               ///< C(u) by de Casteljau (pyramid's apex)
    Vec3d bernsteinPoint;                      ///< C(u) by the Bernstein sum (the same, to rounding)
    Vec3d derivative;                          ///< C'(u) = n (P_1^{n-1} - P_0^{n-1})
    std::vector<Vec3d> left, right;            ///< the two halves of the subdivision at u
    std::vector<double> weights;               ///< rational curves: the weights (else empty)
};
/// Explains C(u) of the Bezier curve with these control points (weights empty: polynomial;
/// else a rational curve, whose pyramid is then that of the homogeneous points, divided by w).
BezierExplanation explainBezier(const std::vector<Vec3d>& ctrl, double u, const std::vector<double>& weights = {});

struct BSplineExplanation {
    int degree = 0;
    std::vector<double> knots;
    std::pair<double, double> domain;
    double u = 0.0;
    std::vector<double> basis;   ///< N_{i,p}(u) for every control point (Cox-de Boor)
    DeBoorSteps<Vec3d> steps;    ///< the knot span, the alphas and each level of de Boor's algorithm
    Vec3d basisPoint;            ///< sum N_i P_i (the same point, to rounding)
};
/// Explains C(u) of the B-spline; u must lie in the domain (prism::Error otherwise).
BSplineExplanation explainBSpline(const BSpline<Vec3d>& curve, double u);

}  // namespace prism
