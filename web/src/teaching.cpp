// web/src/teaching.cpp -- the page's Curves and Bresenham tabs: the library's curve and line
// algorithms, as data for the page to draw (the same functions `prism explain curve` and
// `prism explain line` print).
#include <string>
#include <vector>

#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <nlohmann/json.hpp>

#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/geometry/curve_explain.h"
#include "prism/raster/pipeline.h"
#include "prism/util/error.h"

namespace prism::web {

using Json = nlohmann::json;

namespace {

Json xy(const Vec3d& p) { return Json::array({p.x, p.y}); }
Json xys(const std::vector<Vec3d>& ps) {
    Json a = Json::array();
    for (const Vec3d& p : ps) a.push_back(xy(p));
    return a;
}

/// {"kind": "bezier" | "bspline", "points": [[x, y]...], "degree": p, "u": u, "samples": n}
/// -> the curve as a polyline, the basis functions sampled over the domain, and the construction
/// of C(u): de Casteljau's pyramid (Bezier) or de Boor's levels (B-spline, clamped uniform knots).
std::string curve(const std::string& request) {
    const Json q = Json::parse(request);
    std::vector<Vec3d> pts;
    for (const Json& p : q.at("points")) pts.push_back({p.at(0).get<double>(), p.at(1).get<double>(), 0.0});
    if (pts.size() < 2) throw Error("a curve needs at least two control points");
    const double u = q.at("u").get<double>();
    const int samples = std::clamp(q.value("samples", 200), 2, 2000);
    Json out;
    Json polyline = Json::array(), us = Json::array(), basis = Json::array();
    if (q.at("kind").get<std::string>() == "bezier") {
        const int n = int(pts.size()) - 1;
        for (int i = 0; i <= samples; ++i) {
            const double t = double(i) / samples;
            polyline.push_back(xy(deCasteljau(pts, t)));
            us.push_back(t);
            basis.push_back(bernsteinBasis(n, t));
        }
        const BezierExplanation e = explainBezier(pts, u);
        Json levels = Json::array();
        for (const auto& level : e.pyramid) levels.push_back(xys(level));
        out = {{"degree", n}, {"domain", {0.0, 1.0}}, {"levels", levels}, {"point", xy(e.point)},
               {"weights", e.bernstein}, {"derivative", xy(e.derivative)}};
    } else {
        const int p = std::clamp(q.value("degree", 3), 1, int(pts.size()) - 1);
        BSpline<Vec3d> c;
        c.degree = p;
        c.points = pts;
        c.knots = clampedUniformKnots(pts.size(), p);
        const auto [a, b] = c.domain();
        for (int i = 0; i <= samples; ++i) {
            const double t = a + (b - a) * double(i) / samples;
            polyline.push_back(xy(deBoor(c, t)));
            us.push_back(t);
            basis.push_back(basisFunctions(c.knots, p, pts.size(), t));
        }
        const BSplineExplanation e = explainBSpline(c, a + (b - a) * u);
        Json levels = Json::array();
        for (const auto& level : e.steps.levels) levels.push_back(xys(level));
        out = {{"degree", p},          {"domain", {a, b}},          {"levels", levels},
               {"point", xy(e.steps.point)}, {"weights", e.basis}, {"knots", c.knots},
               {"span", e.steps.span}, {"alphas", e.steps.alphas}, {"firstIndex", e.steps.firstIndex},
               {"u", e.u}};
    }
    out["curve"] = polyline;
    out["us"] = us;
    out["basis"] = basis;
    return out.dump();
}

/// The pixels Bresenham's algorithm chooses from (x0, y0) to (x1, y1), with the decision
/// variable at each step (raster::Bresenham, the rasterizer's own line walker).
std::string line(int x0, int y0, int x1, int y1) {
    raster::Bresenham b(x0, y0, x1, y1);
    Json steps = Json::array();
    b.seek(0);
    int prevMinor = b.xMajor() ? b.y() : b.x();
    for (;;) {
        const int minor = b.xMajor() ? b.y() : b.x();
        steps.push_back({{"step", b.step()}, {"x", b.x()}, {"y", b.y()}, {"e", b.error()},
                         {"minorStep", b.step() > 0 && minor != prevMinor}});
        prevMinor = minor;
        if (b.step() == b.steps()) break;
        b.next();
    }
    return Json{{"xMajor", b.xMajor()}, {"n", b.steps()}, {"dMinor", b.minorExtent()}, {"steps", steps}}.dump();
}

template <typename F>
std::string guardedText(F&& f) {
    try {
        return f();
    } catch (const std::exception& e) {
        emscripten::val::global("Error").new_(std::string(e.what())).throw_();
    }
    __builtin_unreachable();
}

}  // namespace

}  // namespace prism::web

EMSCRIPTEN_BINDINGS(prism_teaching) {
    using namespace prism::web;
    emscripten::function("curve", emscripten::optional_override(
                                      [](const std::string& q) { return guardedText([&] { return curve(q); }); }));
    emscripten::function("line", emscripten::optional_override([](int x0, int y0, int x1, int y1) {
                             return guardedText([&] { return line(x0, y0, x1, y1); });
                         }));
}
