// Bezier curves: the Bernstein basis, de Casteljau, hodographs, subdivision, degree elevation and
// rational curves. See include/prism/geometry/bezier.h for the formulas.
#include "prism/geometry/bezier.h"

#include <cmath>
#include <string>

#include "prism/util/error.h"

namespace prism {

namespace {

/// De Casteljau on anything with + and * double (points, doubles): n rounds of lerps in place.
template <typename T>
T casteljauInPlace(std::vector<T> pts, double u) {
    const double s = 1.0 - u;
    for (std::size_t r = 1; r < pts.size(); ++r)         // level r
        for (std::size_t i = 0; i + r < pts.size(); ++i)  // P_i^r from P_i^{r-1}, P_{i+1}^{r-1}
            pts[i] = pts[i] * s + pts[i + 1] * u;
    return pts[0];
}

/// The largest |P_k - P_0|: a length scale of the control polygon for relative tolerances.
template <typename P>
double polygonScale(const std::vector<P>& ctrl) {
    double s = 0.0;
    for (const P& p : ctrl) s = std::max(s, length(p - ctrl[0]));
    return s;
}

void checkWeights(std::size_t nCtrl, const std::vector<double>& weights) {
    if (weights.size() != nCtrl)
        throw Error("rational Bezier: " + std::to_string(weights.size()) + " weights for " +
                    std::to_string(nCtrl) + " control points (need one weight per point)");
    for (std::size_t k = 0; k < weights.size(); ++k)
        if (!(weights[k] > 0.0) || !std::isfinite(weights[k]))
            throw Error("rational Bezier: weight " + std::to_string(k) + " is " + std::to_string(weights[k]) +
                        "; weights must be finite and > 0");
}

}  // namespace

// ---- Bernstein basis ---------------------------------------------------------------------------
double binomial(int n, int k) {
    if (k < 0 || k > n) return 0.0;
    k = std::min(k, n - k);
    double c = 1.0;
    for (int i = 1; i <= k; ++i) c = c * double(n - k + i) / double(i);  // exact: each step an integer
    return std::round(c);
}

double bernstein(int n, int k, double u) {
    if (k < 0 || k > n) return 0.0;
    return binomial(n, k) * std::pow(1.0 - u, n - k) * std::pow(u, k);
}

std::vector<double> bernsteinBasis(int n, double u) {
    PRISM_CHECK(n >= 0);
    std::vector<double> b(std::size_t(n) + 1);
    for (int k = 0; k <= n; ++k) b[std::size_t(k)] = bernstein(n, k, u);
    return b;
}

// ---- evaluation ------------------------------------------------------------------------------
template <typename P>
P bezierBernstein(const std::vector<P>& ctrl, double u) {
    PRISM_CHECK(!ctrl.empty());
    const int n = int(ctrl.size()) - 1;
    P c{};
    for (int k = 0; k <= n; ++k) c += ctrl[std::size_t(k)] * bernstein(n, k, u);  // B_k^n(u) P_k
    return c;
}

template <typename P>
P deCasteljau(const std::vector<P>& ctrl, double u) {
    PRISM_CHECK(!ctrl.empty());
    return casteljauInPlace(ctrl, u);
}

template <typename P>
std::vector<std::vector<P>> deCasteljauPyramid(const std::vector<P>& ctrl, double u) {
    PRISM_CHECK(!ctrl.empty());
    std::vector<std::vector<P>> levels{ctrl};
    while (levels.back().size() > 1) {
        const std::vector<P>& prev = levels.back();
        std::vector<P> next(prev.size() - 1);
        for (std::size_t i = 0; i < next.size(); ++i) next[i] = prev[i] * (1.0 - u) + prev[i + 1] * u;
        levels.push_back(std::move(next));
    }
    return levels;
}

// ---- derivatives -------------------------------------------------------------------------------
template <typename P>
std::vector<P> hodograph(const std::vector<P>& ctrl) {
    PRISM_CHECK(!ctrl.empty());
    if (ctrl.size() == 1) return {P{}};
    const double n = double(ctrl.size() - 1);
    std::vector<P> d(ctrl.size() - 1);
    for (std::size_t k = 0; k < d.size(); ++k) d[k] = (ctrl[k + 1] - ctrl[k]) * n;  // n (P_{k+1} - P_k)
    return d;
}

template <typename P>
P bezierDerivative(const std::vector<P>& ctrl, double u, int order) {
    PRISM_CHECK(order >= 0);
    std::vector<P> d = ctrl;
    for (int i = 0; i < order; ++i) d = hodograph(d);
    return deCasteljau(d, u);
}

template <typename P>
P bezierTangent(const std::vector<P>& ctrl, double u) {
    const double scale = polygonScale(ctrl);
    if (scale == 0.0) return P{};
    std::vector<P> d = ctrl;
    for (std::size_t order = 1; order < ctrl.size(); ++order) {
        d = hodograph(d);
        const P t = deCasteljau(d, u);
        // A derivative that is zero up to rounding (relative to the curve's size) carries no
        // direction; the first one that does not vanish is the limit direction of the tangent.
        if (length(t) > 1e-12 * scale) {
            // C(u + h) - C(u) ~ h^m C^(m)(u) / m! for the first non-vanishing order m. Forward
            // of u that is the direction of C^(m); at u = 1 only the backward side exists, where
            // C(u) - C(u - h) ~ (-1)^(m+1) h^m C^(m) / m!, so an even order flips.
            const bool flip = u >= 1.0 && order % 2 == 0;
            return normalize(flip ? -t : t);
        }
    }
    return P{};
}

// ---- subdivision and degree elevation -----------------------------------------------------------
template <typename P>
std::pair<std::vector<P>, std::vector<P>> subdivide(const std::vector<P>& ctrl, double u) {
    const auto levels = deCasteljauPyramid(ctrl, u);
    const std::size_t n = ctrl.size() - 1;
    std::vector<P> left(n + 1), right(n + 1);
    for (std::size_t r = 0; r <= n; ++r) {
        left[r] = levels[r].front();      // P_0^r
        right[n - r] = levels[r].back();  // P_{n-r}^r
    }
    return {std::move(left), std::move(right)};
}

template <typename P>
std::vector<P> elevateDegree(const std::vector<P>& ctrl) {
    PRISM_CHECK(!ctrl.empty());
    const std::size_t n = ctrl.size() - 1;
    std::vector<P> q(n + 2);
    q[0] = ctrl[0];
    q[n + 1] = ctrl[n];
    for (std::size_t k = 1; k <= n; ++k) {
        const double a = double(k) / double(n + 1);
        q[k] = ctrl[k - 1] * a + ctrl[k] * (1.0 - a);
    }
    return q;
}

// ---- rational --------------------------------------------------------------------------------
template <typename P>
P rationalBezier(const std::vector<P>& ctrl, const std::vector<double>& weights, double u) {
    PRISM_CHECK(!ctrl.empty());
    checkWeights(ctrl.size(), weights);
    std::vector<P> wp(ctrl.size());
    for (std::size_t k = 0; k < ctrl.size(); ++k) wp[k] = ctrl[k] * weights[k];  // homogeneous (w P, w)
    return casteljauInPlace(std::move(wp), u) / casteljauInPlace(weights, u);
}

template <typename P>
P rationalBezierDerivative(const std::vector<P>& ctrl, const std::vector<double>& weights, double u) {
    PRISM_CHECK(!ctrl.empty());
    checkWeights(ctrl.size(), weights);
    if (ctrl.size() == 1) return P{};
    std::vector<P> wp(ctrl.size());
    for (std::size_t k = 0; k < ctrl.size(); ++k) wp[k] = ctrl[k] * weights[k];
    const P a = casteljauInPlace(wp, u);
    const P da = casteljauInPlace(hodograph(wp), u);
    const double w = casteljauInPlace(weights, u);
    std::vector<double> dw(weights.size() - 1);
    for (std::size_t k = 0; k < dw.size(); ++k) dw[k] = double(dw.size()) * (weights[k + 1] - weights[k]);
    const double dwu = casteljauInPlace(std::move(dw), u);
    return (da - (a / w) * dwu) / w;  // quotient rule: (A' - w' C) / w
}

std::vector<Vec4d> homogeneous(const std::vector<Vec3d>& ctrl, const std::vector<double>& weights) {
    checkWeights(ctrl.size(), weights);
    std::vector<Vec4d> h(ctrl.size());
    for (std::size_t k = 0; k < ctrl.size(); ++k) h[k] = Vec4d(ctrl[k] * weights[k], weights[k]);
    return h;
}

std::vector<double> circularArcWeights(double thetaRadians) {
    if (!(thetaRadians > 0.0 && thetaRadians < kPi))
        throw Error("circular arc: the angle must be in (0, pi) for a single quadratic segment");
    return {1.0, std::cos(thetaRadians / 2.0), 1.0};
}

// ---- drawing helpers ---------------------------------------------------------------------------
std::vector<Vec3d> lift3(const std::vector<Vec2d>& pts) {
    std::vector<Vec3d> out;
    out.reserve(pts.size());
    for (const Vec2d& p : pts) out.emplace_back(p.x, p.y, 0.0);
    return out;
}

std::vector<Vec3> controlPolygon(const std::vector<Vec3d>& ctrl) {
    std::vector<Vec3> out;
    out.reserve(ctrl.size());
    for (const Vec3d& p : ctrl) out.emplace_back(p);
    return out;
}
std::vector<Vec3> controlPolygon(const std::vector<Vec2d>& ctrl) { return controlPolygon(lift3(ctrl)); }

std::vector<std::vector<Vec3>> deCasteljauConstruction(const std::vector<Vec3d>& ctrl, double u) {
    std::vector<std::vector<Vec3>> out;
    for (const auto& level : deCasteljauPyramid(ctrl, u)) out.push_back(controlPolygon(level));
    return out;
}
std::vector<std::vector<Vec3>> deCasteljauConstruction(const std::vector<Vec2d>& ctrl, double u) {
    return deCasteljauConstruction(lift3(ctrl), u);
}

#define PRISM_BEZIER_INSTANTIATE(P)                                                                   \
    template P bezierBernstein(const std::vector<P>&, double);                                        \
    template P deCasteljau(const std::vector<P>&, double);                                            \
    template std::vector<std::vector<P>> deCasteljauPyramid(const std::vector<P>&, double);           \
    template std::vector<P> hodograph(const std::vector<P>&);                                         \
    template P bezierDerivative(const std::vector<P>&, double, int);                                  \
    template P bezierTangent(const std::vector<P>&, double);                                          \
    template std::pair<std::vector<P>, std::vector<P>> subdivide(const std::vector<P>&, double);      \
    template std::vector<P> elevateDegree(const std::vector<P>&);                                     \
    template P rationalBezier(const std::vector<P>&, const std::vector<double>&, double);             \
    template P rationalBezierDerivative(const std::vector<P>&, const std::vector<double>&, double);
PRISM_BEZIER_INSTANTIATE(Vec2d)
PRISM_BEZIER_INSTANTIATE(Vec3d)
PRISM_BEZIER_INSTANTIATE(Vec4d)
#undef PRISM_BEZIER_INSTANTIATE

}  // namespace prism
