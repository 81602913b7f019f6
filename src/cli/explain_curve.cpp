// prism explain curve: the de Casteljau pyramid and Bernstein weights of a Bezier curve, or the
// de Boor steps of a B-spline, at a parameter u, as text or JSON.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "prism/explain/curve.h"
#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/geometry/curve_explain.h"

namespace prism::cli {

int runExplainCurve(const std::vector<std::string>& args);

namespace {

const char* kHelp =
    "usage: prism explain curve (--bezier POINTS | --bspline POINTS [--degree P] [--knots KNOTS]) [--u U]\n"
    "                           [--weights W] [--json]\n"
    "\n"
    "Shows how a curve point is built, with numbers.\n"
    "  --bezier \"x,y;x,y;...\"   Bezier control points, 2D or 3D (x,y,z); prints the Bernstein\n"
    "                           weights and the de Casteljau pyramid level by level\n"
    "  --weights \"w0,w1,...\"    makes the Bezier curve rational (weights > 0)\n"
    "  --bspline \"x,y;...\"      B-spline control points; prints the knot span, the basis and\n"
    "                           each step of de Boor's algorithm with its alphas\n"
    "  --degree P               B-spline degree (default 3, or fewer if there are few points)\n"
    "  --knots \"t0,t1,...\"      points + degree + 1 non-decreasing knots (default: clamped uniform on [0, 1])\n"
    "  --u U                    the parameter (default 0.5)\n"
    "  --json                   machine-readable output\n"
    "\n"
    "examples:\n"
    "  prism explain curve --bezier \"0,0;1,2;3,3;4,0\" --u 0.3\n"
    "  prism explain curve --bspline \"0,0;1,2;3,3;4,0;5,2\" --degree 3 --knots \"0,0,0,0,1,2,2,2,2\" --u 0.5\n";

/// "a,b,c": any number of comma-separated finite numbers.
std::vector<double> parseList(const std::string& text, const std::string& what) {
    std::vector<double> out;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, ',')) out.push_back(parseDouble(item, what));
    if (text.empty() || text.back() == ',') out.push_back(parseDouble("", what));
    return out;
}

/// "x,y;x,y;..." or "x,y,z;...": every point with the same number of components (2 or 3).
std::vector<Vec3d> parsePoints(const std::string& text, const std::string& what, int& dimension) {
    std::vector<Vec3d> pts;
    std::istringstream in(text);
    std::string item;
    dimension = 0;
    while (std::getline(in, item, ';')) {
        if (item.find_first_not_of(" \t") == std::string::npos) continue;  // allow a trailing ';'
        const auto c = parseList(item, what);
        if (c.size() != 2 && c.size() != 3)
            throw UsageError(what + ": point '" + item + "' must have 2 or 3 components");
        if (dimension == 0) dimension = int(c.size());
        if (int(c.size()) != dimension)
            throw UsageError(what + ": point '" + item + "' has " + std::to_string(c.size()) +
                             " components but the first point has " + std::to_string(dimension));
        pts.emplace_back(c[0], c[1], c.size() == 3 ? c[2] : 0.0);
    }
    if (pts.empty()) throw UsageError(what + ": no control points in '" + text + "'");
    return pts;
}

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}
std::string fmt(const Vec3d& p, int dim) {
    std::string s = "(";  // appended piecewise: GCC 12 warns (-Wrestrict) on a long operator+ chain
    s += fmt(p.x);
    s += ", ";
    s += fmt(p.y);
    if (dim == 3) {
        s += ", ";
        s += fmt(p.z);
    }
    s += ")";
    return s;
}
void printBezier(const BezierExplanation& e, int dim) {
    const int n = e.degree;
    const double u = e.u;
    std::printf("%s Bezier curve of degree %d (%d control points, %dD) at u = %s\n\n", e.weights.empty() ? "A" : "A rational",
                n, n + 1, dim, fmt(u).c_str());
    std::printf("Bernstein weights B_k^%d(u) = C(%d,k) (1-u)^(%d-k) u^k:\n", n, n, n);
    double sum = 0.0;
    for (int k = 0; k <= n; ++k) {
        const double b = e.bernstein[std::size_t(k)];
        sum += b;
        std::printf("  B_%d = %s * %s^%d * %s^%d = %s\n", k, fmt(binomial(n, k)).c_str(), fmt(1 - u).c_str(), n - k,
                    fmt(u).c_str(), k, fmt(b).c_str());
    }
    std::printf("  sum = %s (a partition of unity)\n", fmt(sum).c_str());
    if (e.weights.empty())
        std::printf("  C(u) = sum_k B_k P_k = %s\n\n", fmt(e.bernsteinPoint, dim).c_str());
    else
        std::printf("  C(u) = sum_k w_k B_k P_k / sum_k w_k B_k = %s\n\n", fmt(e.bernsteinPoint, dim).c_str());
    std::printf("de Casteljau: P_i^r = (1-u) P_i^(r-1) + u P_(i+1)^(r-1) = %s P_i^(r-1) + %s P_(i+1)^(r-1)%s\n",
                fmt(1 - u).c_str(), fmt(u).c_str(), e.weights.empty() ? "" : "  (on (w P, w), shown divided by w)");
    for (std::size_t r = 0; r < e.pyramid.size(); ++r) {
        std::printf("  r = %zu:", r);
        for (std::size_t i = 0; i < e.pyramid[r].size(); ++i)
            std::printf("  P_%zu^%zu = %s", i, r, fmt(e.pyramid[r][i], dim).c_str());
        std::printf("\n");
    }
    std::printf("  C(%s) = P_0^%d = %s\n\n", fmt(u).c_str(), n, fmt(e.point, dim).c_str());
    std::printf("tangent: C'(u) = %s", fmt(e.derivative, dim).c_str());
    if (e.weights.empty() && n >= 1) std::printf("  = %d (P_1^%d - P_0^%d)", n, n - 1, n - 1);
    std::printf("\nsubdivision at u: left  =");
    for (const auto& p : e.left) std::printf(" %s", fmt(p, dim).c_str());
    std::printf("  (P_0^r, r = 0..%d)\n                  right =", n);
    for (const auto& p : e.right) std::printf(" %s", fmt(p, dim).c_str());
    std::printf("  (P_%d-r^r, r = %d..0)\n", n, n);
}

void printBSpline(const BSplineExplanation& e, std::size_t nCtrl, int dim) {
    const int p = e.degree;
    const auto& s = e.steps;
    const int k = s.span;
    const auto& t = e.knots;
    std::printf("A B-spline of degree %d with %zu control points (%dD) at u = %s\n", p, nCtrl, dim, fmt(e.u).c_str());
    std::printf("knots:");
    for (std::size_t i = 0; i < t.size(); ++i) std::printf(" t_%zu=%s", i, fmt(t[i]).c_str());
    std::printf("\ndomain [t_%d, t_%zu] = [%s, %s]\n\n", p, nCtrl, fmt(e.domain.first).c_str(), fmt(e.domain.second).c_str());
    std::printf("knot span: k = %d, t_%d = %s <= u < t_%d = %s; only N_%d..N_%d are non-zero\n", k, k,
                fmt(t[std::size_t(k)]).c_str(), k + 1, fmt(t[std::size_t(k) + 1]).c_str(), k - p, k);
    std::printf("basis N_i,%d(u) by Cox-de Boor:", p);
    for (std::size_t i = 0; i < e.basis.size(); ++i) std::printf(" N_%zu=%s", i, fmt(e.basis[i]).c_str());
    std::printf("\n  C(u) = sum_i N_i P_i = %s\n\n", fmt(e.basisPoint, dim).c_str());
    std::printf("de Boor: d_j^0 = P_j for j = %d..%d, then for r = 1..%d and j = %d down to k-%d+r:\n", k - p, k, p, k, p);
    std::printf("  d_j^r = (1 - a) d_(j-1)^(r-1) + a d_j^(r-1),  a = (u - t_j) / (t_(j+%d-r) - t_j)\n", p + 1);
    std::printf("  r = 0:");
    for (std::size_t m = 0; m < s.levels[0].size(); ++m)
        std::printf("  d_%zu^0 = %s", std::size_t(s.firstIndex[0]) + m, fmt(s.levels[0][m], dim).c_str());
    std::printf("\n");
    for (std::size_t r = 1; r < s.levels.size(); ++r) {
        std::printf("  r = %zu:\n", r);
        for (std::size_t m = 0; m < s.levels[r].size(); ++m) {
            const int j = s.firstIndex[r] + int(m);
            const int hiIdx = j + p + 1 - int(r);
            std::printf("    j = %d: a = (%s - %s) / (%s - %s) = %s   d_%d^%zu = %s\n", j, fmt(e.u).c_str(),
                        fmt(t[std::size_t(j)]).c_str(), fmt(t[std::size_t(hiIdx)]).c_str(), fmt(t[std::size_t(j)]).c_str(),
                        fmt(s.alphas[r][m]).c_str(), j, r, fmt(s.levels[r][m], dim).c_str());
        }
    }
    std::printf("  C(%s) = d_%d^%d = %s\n", fmt(e.u).c_str(), k, p, fmt(s.point, dim).c_str());
}

}  // namespace

int runExplainCurve(const std::vector<std::string>& args) {
    std::string bezier, bspline, knotText, weightText;
    double u = 0.5;
    int degree = -1;
    bool json = false;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") {
            std::fputs(kHelp, stdout);
            return 0;
        } else if (f == "--bezier") {
            bezier = r.value();
        } else if (f == "--bspline") {
            bspline = r.value();
        } else if (f == "--knots") {
            knotText = r.value();
        } else if (f == "--weights") {
            weightText = r.value();
        } else if (f == "--degree") {
            degree = r.intValue(0, 64);
        } else if (f == "--u") {
            u = parseDouble(r.value(), "--u");
        } else if (f == "--json") {
            json = true;
        } else {
            throw UsageError("explain curve: unknown argument '" + f + "' (try --help)");
        }
    }
    if (bezier.empty() == bspline.empty()) throw UsageError("explain curve: give exactly one of --bezier or --bspline (try --help)");
    int dim = 0;
    if (!bezier.empty()) {
        if (!knotText.empty() || degree >= 0) throw UsageError("explain curve: --knots and --degree are for --bspline");
        const auto pts = parsePoints(bezier, "--bezier", dim);
        if (u < 0.0 || u > 1.0) throw UsageError("--u: a Bezier curve is defined for u in [0, 1], got " + fmt(u));
        const auto w = weightText.empty() ? std::vector<double>{} : parseList(weightText, "--weights");
        if (json) {
            std::printf("%s\n", explainBezierJson(pts, dim, u, w).c_str());
            return 0;
        }
        printBezier(explainBezier(pts, u, w), dim);
        return 0;
    }
    if (!weightText.empty()) throw UsageError("explain curve: --weights is for --bezier");
    BSpline<Vec3d> c;
    c.points = parsePoints(bspline, "--bspline", dim);
    const std::vector<double> knots = knotText.empty() ? std::vector<double>{} : parseList(knotText, "--knots");
    if (json) {
        std::printf("%s\n", explainBSplineJson(c.points, dim, u, degree, knots).c_str());
        return 0;
    }
    c.degree = degree >= 0 ? degree : std::min(3, int(c.points.size()) - 1);
    c.knots = knotText.empty() ? clampedUniformKnots(c.points.size(), std::min(c.degree, int(c.points.size()) - 1))
                               : knots;
    printBSpline(explainBSpline(c, u), c.points.size(), dim);
    return 0;
}

const char* explainCurveHelp() { return kHelp; }

}  // namespace prism::cli
