#include "prism/explain/curve.h"

#include <algorithm>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "prism/geometry/bspline.h"
#include "prism/geometry/curve_explain.h"
#include "prism/util/error.h"

namespace prism {

namespace {

nlohmann::json curvePointJson(const Vec3d& p, int dim) {
    return dim == 3 ? nlohmann::json::array({p.x, p.y, p.z}) : nlohmann::json::array({p.x, p.y});
}
nlohmann::json curvePointsJson(const std::vector<Vec3d>& ps, int dim) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& p : ps) a.push_back(curvePointJson(p, dim));
    return a;
}

}  // namespace

std::string explainBezierJson(const std::vector<Vec3d>& points, int dim, double u, const std::vector<double>& weights,
                              int indent) {
    if (u < 0.0 || u > 1.0) {
        char b[32];
        std::snprintf(b, sizeof b, "%.6g", u);
        throw UsageError(std::string("--u: a Bezier curve is defined for u in [0, 1], got ") + b);
    }
    const BezierExplanation e = explainBezier(points, u, weights);
    nlohmann::json j;
    j["kind"] = e.weights.empty() ? "bezier" : "rational-bezier";
    j["degree"] = e.degree;
    j["u"] = e.u;
    j["bernstein"] = e.bernstein;
    if (!e.weights.empty()) j["weights"] = e.weights;
    nlohmann::json levels = nlohmann::json::array();
    for (const auto& l : e.pyramid) levels.push_back(curvePointsJson(l, dim));
    j["pyramid"] = levels;
    j["point"] = curvePointJson(e.point, dim);
    j["derivative"] = curvePointJson(e.derivative, dim);
    j["left"] = curvePointsJson(e.left, dim);
    j["right"] = curvePointsJson(e.right, dim);
    return j.dump(indent);
}

std::string explainBSplineJson(const std::vector<Vec3d>& points, int dim, double u, int degree,
                               const std::vector<double>& knots, int indent) {
    BSpline<Vec3d> c;
    c.points = points;
    c.degree = degree >= 0 ? degree : std::min(3, int(c.points.size()) - 1);
    c.knots = knots.empty() ? clampedUniformKnots(c.points.size(), std::min(c.degree, int(c.points.size()) - 1)) : knots;
    const BSplineExplanation e = explainBSpline(c, u);
    nlohmann::json j;
    j["kind"] = "bspline";
    j["degree"] = e.degree;
    j["knots"] = e.knots;
    j["domain"] = {e.domain.first, e.domain.second};
    j["u"] = e.u;
    j["span"] = e.steps.span;
    j["basis"] = e.basis;
    nlohmann::json steps = nlohmann::json::array();
    for (std::size_t r = 0; r < e.steps.levels.size(); ++r)
        steps.push_back({{"r", r}, {"first_j", e.steps.firstIndex[r]}, {"alphas", e.steps.alphas[r]},
                         {"points", curvePointsJson(e.steps.levels[r], dim)}});
    j["de_boor"] = steps;
    j["point"] = curvePointJson(e.steps.point, dim);
    return j.dump(indent);
}

}  // namespace prism
