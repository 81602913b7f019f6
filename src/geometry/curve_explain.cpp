// The data behind `prism explain curve`.
#include "prism/geometry/curve_explain.h"

#include <sstream>
#include <tuple>

#include "prism/geometry/bezier.h"
#include "prism/util/error.h"

namespace prism {

BezierExplanation explainBezier(const std::vector<Vec3d>& ctrl, double u, const std::vector<double>& weights) {
    if (ctrl.empty()) throw Error("Bezier curve: no control points");
    BezierExplanation e;
    e.degree = int(ctrl.size()) - 1;
    e.u = u;
    e.weights = weights;
    e.bernstein = bernsteinBasis(e.degree, u);
    if (weights.empty()) {
        e.pyramid = deCasteljauPyramid(ctrl, u);
        e.point = e.pyramid.back()[0];
        e.bernsteinPoint = bezierBernstein(ctrl, u);
        e.derivative = bezierDerivative(ctrl, u);
        std::tie(e.left, e.right) = subdivide(ctrl, u);
        return e;
    }
    // rational: de Casteljau on (w P, w), each level shown divided by its w
    const auto h = homogeneous(ctrl, weights);
    for (const auto& level : deCasteljauPyramid(h, u)) {
        std::vector<Vec3d> pts;
        for (const Vec4d& q : level) pts.push_back(q.xyz() / q.w);
        e.pyramid.push_back(std::move(pts));
    }
    e.point = e.pyramid.back()[0];
    e.bernsteinPoint = rationalBezier(ctrl, weights, u);
    e.derivative = rationalBezierDerivative(ctrl, weights, u);
    const auto [l, r] = subdivide(h, u);
    for (const Vec4d& q : l) e.left.push_back(q.xyz() / q.w);
    for (const Vec4d& q : r) e.right.push_back(q.xyz() / q.w);
    return e;
}

BSplineExplanation explainBSpline(const BSpline<Vec3d>& curve, double u) {
    BSplineExplanation e;
    e.domain = curve.domain();  // validates
    if (u < e.domain.first || u > e.domain.second) {
        std::ostringstream s;
        s << "B-spline: u = " << u << " is outside the domain [t_" << curve.degree << ", t_" << curve.points.size()
          << "] = [" << e.domain.first << ", " << e.domain.second << "]";
        throw Error(s.str());
    }
    e.degree = curve.degree;
    e.knots = curve.knots;
    e.u = u;
    e.basis = basisFunctions(curve.knots, curve.degree, curve.points.size(), u);
    e.steps = deBoorSteps(curve, u);
    e.basisPoint = bsplineByBasis(curve, u);
    return e;
}

}  // namespace prism
