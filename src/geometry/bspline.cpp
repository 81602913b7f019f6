// B-splines: knot vectors, Cox-de Boor, de Boor, Boehm's knot insertion, Bezier extraction.
// See include/prism/geometry/bspline.h for the formulas.
#include "prism/geometry/bspline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "prism/util/error.h"

namespace prism {

namespace {

std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
}

/// a / b with 0 / 0 = 0: the Cox-de Boor convention for repeated knots.
double ratio(double a, double b) { return b == 0.0 ? 0.0 : a / b; }

}  // namespace

// ---- knot vectors ------------------------------------------------------------------------------
void validateKnots(const std::vector<double>& knots, std::size_t nCtrl, int degree) {
    if (degree < 0) throw Error("B-spline: the degree must be >= 0, got " + std::to_string(degree));
    if (nCtrl < std::size_t(degree) + 1)
        throw Error("B-spline: degree " + std::to_string(degree) + " needs at least " + std::to_string(degree + 1) +
                    " control points, got " + std::to_string(nCtrl));
    const std::size_t want = nCtrl + std::size_t(degree) + 1;
    if (knots.size() != want)
        throw Error("B-spline: " + std::to_string(nCtrl) + " control points of degree " + std::to_string(degree) +
                    " need " + std::to_string(want) + " knots (points + degree + 1), got " +
                    std::to_string(knots.size()));
    for (std::size_t i = 0; i < knots.size(); ++i) {
        if (!std::isfinite(knots[i])) throw Error("B-spline: knot " + std::to_string(i) + " is not finite");
        if (i > 0 && knots[i] < knots[i - 1])
            throw Error("B-spline: knots must be non-decreasing, but knot " + std::to_string(i) + " (" +
                        num(knots[i]) + ") is less than knot " + std::to_string(i - 1) + " (" + num(knots[i - 1]) + ")");
    }
    if (!(knots[std::size_t(degree)] < knots[nCtrl]))
        throw Error("B-spline: the domain [t_" + std::to_string(degree) + ", t_" + std::to_string(nCtrl) + "] = [" +
                    num(knots[std::size_t(degree)]) + ", " + num(knots[nCtrl]) + "] is empty");
}

std::vector<double> clampedUniformKnots(std::size_t nCtrl, int degree) {
    PRISM_CHECK(degree >= 0 && nCtrl >= std::size_t(degree) + 1);
    const std::size_t p = std::size_t(degree);
    const std::size_t spans = nCtrl - p;  // number of non-empty spans
    std::vector<double> k;
    for (std::size_t i = 0; i <= p; ++i) k.push_back(0.0);
    for (std::size_t i = 1; i < spans; ++i) k.push_back(double(i) / double(spans));
    for (std::size_t i = 0; i <= p; ++i) k.push_back(1.0);
    return k;
}

std::vector<double> uniformKnots(std::size_t nCtrl, int degree) {
    PRISM_CHECK(degree >= 0);
    std::vector<double> k(nCtrl + std::size_t(degree) + 1);
    for (std::size_t i = 0; i < k.size(); ++i) k[i] = double(i);
    return k;
}

bool isClamped(const std::vector<double>& knots, int degree) {
    const std::size_t p = std::size_t(degree);
    if (knots.size() < 2 * (p + 1)) return false;
    for (std::size_t i = 1; i <= p; ++i)
        if (knots[i] != knots[0] || knots[knots.size() - 1 - i] != knots.back()) return false;
    return true;
}

template <typename P>
BSpline<P> periodicBSpline(const std::vector<P>& cycle, int degree) {
    if (degree < 1 || cycle.size() < std::size_t(degree) + 1)
        throw Error("periodic B-spline: degree " + std::to_string(degree) + " needs degree >= 1 and at least " +
                    std::to_string(degree + 1) + " points, got " + std::to_string(cycle.size()));
    BSpline<P> c;
    c.degree = degree;
    c.points = cycle;
    for (int i = 0; i < degree; ++i) c.points.push_back(cycle[std::size_t(i)]);  // wrap p points
    const double m = double(cycle.size());
    c.knots.resize(c.points.size() + std::size_t(degree) + 1);
    for (std::size_t i = 0; i < c.knots.size(); ++i) c.knots[i] = (double(i) - degree) / m;  // domain [0, 1]
    return c;
}

int findSpan(const std::vector<double>& knots, int degree, std::size_t nCtrl, double u) {
    const int n = int(nCtrl) - 1;
    const double lo = knots[std::size_t(degree)], hi = knots[std::size_t(n) + 1];
    if (u >= hi) {  // the right end: the last non-empty span, taken as closed
        int k = n;
        while (k > degree && !(knots[std::size_t(k)] < knots[std::size_t(k) + 1])) --k;
        return k;
    }
    u = std::max(u, lo);
    // the last k <= n with t_k <= u (then u < t_{k+1} because u < t_{n+1})
    const auto it = std::upper_bound(knots.begin(), knots.begin() + n + 1, u);
    return std::max(degree, int(it - knots.begin()) - 1);
}

// ---- the basis -------------------------------------------------------------------------------
namespace {
double coxDeBoorRec(const std::vector<double>& t, int i, int r, double u, int span) {
    if (r == 0) return i == span ? 1.0 : 0.0;  // N_{i,0}: 1 on [t_i, t_{i+1})
    const std::size_t a = std::size_t(i);
    return ratio(u - t[a], t[a + std::size_t(r)] - t[a]) * coxDeBoorRec(t, i, r - 1, u, span) +
           ratio(t[a + std::size_t(r) + 1] - u, t[a + std::size_t(r) + 1] - t[a + 1]) *
               coxDeBoorRec(t, i + 1, r - 1, u, span);
}
}  // namespace

double coxDeBoor(const std::vector<double>& knots, int degree, std::size_t nCtrl, int i, double u) {
    validateKnots(knots, nCtrl, degree);
    PRISM_CHECK(i >= 0 && std::size_t(i) < nCtrl);
    u = std::clamp(u, knots[std::size_t(degree)], knots[nCtrl]);
    return coxDeBoorRec(knots, i, degree, u, findSpan(knots, degree, nCtrl, u));
}

std::vector<double> basisFunctions(const std::vector<double>& knots, int degree, std::size_t nCtrl, double u) {
    validateKnots(knots, nCtrl, degree);
    u = std::clamp(u, knots[std::size_t(degree)], knots[nCtrl]);
    const int span = findSpan(knots, degree, nCtrl, u);
    const std::size_t m = knots.size() - 1;  // number of degree-0 functions
    std::vector<double> n(m, 0.0);
    n[std::size_t(span)] = 1.0;
    for (std::size_t r = 1; r <= std::size_t(degree); ++r)  // raise the degree; N_{i,r} for i < m - r
        for (std::size_t i = 0; i + r < m; ++i)
            n[i] = ratio(u - knots[i], knots[i + r] - knots[i]) * n[i] +
                   ratio(knots[i + r + 1] - u, knots[i + r + 1] - knots[i + 1]) * n[i + 1];
    n.resize(nCtrl);
    return n;
}

// ---- the curve -------------------------------------------------------------------------------
template <typename P>
std::pair<double, double> BSpline<P>::domain() const {
    validate();
    return {knots[std::size_t(degree)], knots[points.size()]};
}

template <typename P>
void BSpline<P>::validate() const {
    validateKnots(knots, points.size(), degree);
}

template <typename P>
P bsplineByBasis(const BSpline<P>& c, double u) {
    const auto n = basisFunctions(c.knots, c.degree, c.points.size(), u);
    P s{};
    for (std::size_t i = 0; i < n.size(); ++i) s += c.points[i] * n[i];
    return s;
}

template <typename P>
DeBoorSteps<P> deBoorSteps(const BSpline<P>& c, double u) {
    c.validate();
    const auto& t = c.knots;
    const int p = c.degree;
    const auto [lo, hi] = std::pair{t[std::size_t(p)], t[c.points.size()]};
    DeBoorSteps<P> s;
    s.u = std::clamp(u, lo, hi);
    const int k = s.span = findSpan(t, p, c.points.size(), s.u);
    s.levels.emplace_back(c.points.begin() + (k - p), c.points.begin() + k + 1);  // d_j^0 = P_j
    s.alphas.emplace_back();
    s.firstIndex.push_back(k - p);
    for (int r = 1; r <= p; ++r) {
        const auto& prev = s.levels.back();  // d_j^{r-1}, j = k - p + r - 1 .. k
        std::vector<P> next;
        std::vector<double> alpha;
        for (int j = k - p + r; j <= k; ++j) {
            const double a = (s.u - t[std::size_t(j)]) / (t[std::size_t(j + p + 1 - r)] - t[std::size_t(j)]);
            const std::size_t m = std::size_t(j - (k - p + r - 1));  // index of d_j^{r-1} in prev
            next.push_back(prev[m - 1] * (1.0 - a) + prev[m] * a);
            alpha.push_back(a);
        }
        s.levels.push_back(std::move(next));
        s.alphas.push_back(std::move(alpha));
        s.firstIndex.push_back(k - p + r);
    }
    s.point = s.levels.back()[0];
    return s;
}

template <typename P>
P deBoor(const BSpline<P>& c, double u) {
    c.validate();
    const auto& t = c.knots;
    const int p = c.degree;
    u = std::clamp(u, t[std::size_t(p)], t[c.points.size()]);
    const int k = findSpan(t, p, c.points.size(), u);
    std::vector<P> d(c.points.begin() + (k - p), c.points.begin() + k + 1);  // d[m] = d_{k-p+m}
    for (int r = 1; r <= p; ++r)
        for (int j = k; j >= k - p + r; --j) {  // downwards, so d[m - 1] is still level r - 1
            const std::size_t m = std::size_t(j - (k - p));
            const double a = (u - t[std::size_t(j)]) / (t[std::size_t(j + p + 1 - r)] - t[std::size_t(j)]);
            d[m] = d[m - 1] * (1.0 - a) + d[m] * a;
        }
    return d[std::size_t(p)];
}

template <typename P>
BSpline<P> derivativeCurve(const BSpline<P>& c) {
    c.validate();
    BSpline<P> d;
    if (c.degree == 0) {  // piecewise constant: the derivative is zero
        d.degree = 0;
        d.points = std::vector<P>(c.points.size(), P{});
        d.knots = c.knots;
        return d;
    }
    const int p = c.degree;
    d.degree = p - 1;
    d.knots.assign(c.knots.begin() + 1, c.knots.end() - 1);
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i)
        d.points.push_back((c.points[i + 1] - c.points[i]) *
                           ratio(double(p), c.knots[i + std::size_t(p) + 1] - c.knots[i + 1]));
    return d;
}

template <typename P>
P bsplineDerivative(const BSpline<P>& c, double u) {
    if (c.degree == 0) return P{};
    return deBoor(derivativeCurve(c), u);
}

// ---- knot insertion and Bezier segments ------------------------------------------------------------
template <typename P>
BSpline<P> insertKnot(const BSpline<P>& c, double t) {
    c.validate();
    const int p = c.degree;
    const auto& k0 = c.knots;
    if (!(t >= k0[std::size_t(p)] && t < k0[c.points.size()]))
        throw Error("B-spline knot insertion: t = " + num(t) + " is outside the domain [" + num(k0[std::size_t(p)]) +
                    ", " + num(k0[c.points.size()]) + ")");
    const int k = findSpan(k0, p, c.points.size(), t);
    BSpline<P> out;
    out.degree = p;
    out.knots = k0;
    out.knots.insert(out.knots.begin() + k + 1, t);  // t goes right after t_k
    out.points.resize(c.points.size() + 1);
    for (int i = 0; i <= int(c.points.size()); ++i) {
        const std::size_t ui = std::size_t(i);
        if (i <= k - p) {
            out.points[ui] = c.points[ui];  // before the span: unchanged
        } else if (i <= k) {
            const double a = ratio(t - k0[ui], k0[ui + std::size_t(p)] - k0[ui]);
            out.points[ui] = c.points[ui - 1] * (1.0 - a) + c.points[ui] * a;
        } else {
            out.points[ui] = c.points[ui - 1];  // after: shifted by one
        }
    }
    return out;
}

template <typename P>
std::vector<std::vector<P>> toBezierSegments(const BSpline<P>& c) {
    c.validate();
    const int p = c.degree;
    if (!isClamped(c.knots, p))
        throw Error("B-spline to Bezier: the knot vector must be clamped (its first and last knot repeated degree + 1 = " +
                    std::to_string(p + 1) + " times)");
    if (p == 0) {
        std::vector<std::vector<P>> segs;
        for (const P& q : c.points) segs.push_back({q});
        return segs;
    }
    BSpline<P> b = c;
    const double hi = c.knots.back();
    // Raise every interior knot to multiplicity >= p; then each non-empty span k has its own
    // p + 1 control points P_{k-p} .. P_k, which are the Bezier points of that piece.
    std::size_t i = std::size_t(p) + 1;
    while (b.knots[i] < hi) {
        const double v = b.knots[i];
        std::size_t s = 0;
        while (b.knots[i + s] == v) ++s;
        for (std::size_t add = s; add < std::size_t(p); ++add) b = insertKnot(b, v);
        i += std::max(s, std::size_t(p));
    }
    std::vector<std::vector<P>> segs;
    for (std::size_t k = std::size_t(p); k < b.points.size(); ++k)
        if (b.knots[k] < b.knots[k + 1])
            segs.emplace_back(b.points.begin() + std::ptrdiff_t(k - std::size_t(p)), b.points.begin() + std::ptrdiff_t(k) + 1);
    return segs;
}

template <typename P>
BSpline<P> reversed(const BSpline<P>& c) {
    c.validate();
    BSpline<P> r;
    r.degree = c.degree;
    r.points.assign(c.points.rbegin(), c.points.rend());
    for (auto it = c.knots.rbegin(); it != c.knots.rend(); ++it) r.knots.push_back(-*it);  // t'_i = -t_{m-i}
    return r;
}

namespace {
/// The same curve on its domain, with the left end knot of multiplicity p + 1.
template <typename P>
BSpline<P> clampLeft(BSpline<P> c) {
    const int p = c.degree;
    const double t0 = c.knots[std::size_t(p)];
    const auto count = std::size_t(std::count(c.knots.begin(), c.knots.end(), t0));
    for (std::size_t s = count; s < std::size_t(p); ++s) c = insertKnot(c, t0);
    // k0: the last knot equal to t0. The first span's Bezier points are P_{k0-p} .. P_{k0}; the
    // points before it (and the knot t_{k0-p}, never used on the domain) can go.
    const std::size_t k0 = std::size_t(std::upper_bound(c.knots.begin(), c.knots.end(), t0) - c.knots.begin()) - 1;
    const std::size_t start = k0 - std::size_t(p);
    BSpline<P> out;
    out.degree = p;
    out.points.assign(c.points.begin() + std::ptrdiff_t(start), c.points.end());
    out.knots.assign(c.knots.begin() + std::ptrdiff_t(start), c.knots.end());
    out.knots[0] = t0;
    return out;
}
}  // namespace

template <typename P>
BSpline<P> clamped(const BSpline<P>& c) {
    c.validate();
    if (isClamped(c.knots, c.degree)) return c;
    return reversed(clampLeft(reversed(clampLeft(c))));
}

#define PRISM_BSPLINE_INSTANTIATE(P)                                         \
    template struct BSpline<P>;                                              \
    template BSpline<P> periodicBSpline(const std::vector<P>&, int);         \
    template P bsplineByBasis(const BSpline<P>&, double);                    \
    template P deBoor(const BSpline<P>&, double);                            \
    template DeBoorSteps<P> deBoorSteps(const BSpline<P>&, double);          \
    template P bsplineDerivative(const BSpline<P>&, double);                 \
    template BSpline<P> derivativeCurve(const BSpline<P>&);                  \
    template BSpline<P> insertKnot(const BSpline<P>&, double);               \
    template std::vector<std::vector<P>> toBezierSegments(const BSpline<P>&); \
    template BSpline<P> reversed(const BSpline<P>&);                         \
    template BSpline<P> clamped(const BSpline<P>&);
PRISM_BSPLINE_INSTANTIATE(Vec2d)
PRISM_BSPLINE_INSTANTIATE(Vec3d)
PRISM_BSPLINE_INSTANTIATE(Vec4d)
#undef PRISM_BSPLINE_INSTANTIATE

}  // namespace prism
