// prism/geometry/bspline.h -- B-spline curves of any degree: knot vectors, the Cox-de Boor basis,
// de Boor's algorithm, knot insertion and conversion to Bezier segments.
//
// A B-spline of degree p with control points P_0..P_n (n + 1 = points.size()) needs n + p + 2
// non-decreasing knots t_0..t_{n+p+1}. It is C(u) = sum_i N_{i,p}(u) P_i on the domain
// [t_p, t_{n+1}], with the basis defined by Cox-de Boor's recurrence
//     N_{i,0}(u) = 1 if t_i <= u < t_{i+1}, else 0
//     N_{i,r}(u) = (u - t_i) / (t_{i+r} - t_i) N_{i,r-1}(u) + (t_{i+r+1} - u) / (t_{i+r+1} - t_{i+1}) N_{i+1,r-1}(u)
// (a term whose denominator is 0 is 0). At the right end of the domain the last non-empty span
// is taken as closed, so a clamped curve reaches its last control point at u = t_{n+1}.
//
// Knot vectors: clamped ("open") ones repeat the first and last knot p + 1 times, so the curve
// starts at P_0 and ends at P_n; uniform ones have equally spaced knots; periodicBSpline() wraps
// the control points to make a closed curve. Bad knots (too few or many, decreasing, an empty
// domain) throw prism::Error with a message that says which knot is wrong.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include "prism/math/vec.h"

namespace prism {

template <typename P>
struct BSpline {
    int degree = 3;
    std::vector<double> knots;  ///< points.size() + degree + 1 non-decreasing values
    std::vector<P> points;

    /// [t_p, t_{n+1}]: where the basis sums to one and the curve is defined.
    std::pair<double, double> domain() const;
    /// Throws prism::Error if the degree, the knot count or the knot order is wrong.
    void validate() const;
};

// ---- knot vectors ------------------------------------------------------------------------------
/// Throws prism::Error unless knots has nCtrl + degree + 1 non-decreasing finite values,
/// degree >= 0, nCtrl >= degree + 1 and the domain [t_p, t_{nCtrl}] is not empty.
void validateKnots(const std::vector<double>& knots, std::size_t nCtrl, int degree);
/// Clamped (open) uniform knots on [0, 1]: p + 1 zeros, equally spaced interior knots, p + 1 ones.
std::vector<double> clampedUniformKnots(std::size_t nCtrl, int degree);
/// Unclamped uniform knots t_i = i (the curve then does not reach the end control points).
std::vector<double> uniformKnots(std::size_t nCtrl, int degree);
/// A closed, periodic B-spline through the cycle of points Q_0..Q_{m-1}: the control points are
/// Q_0..Q_{m-1}, Q_0..Q_{p-1} and the knots uniform, scaled so the domain is [0, 1]. The curve
/// closes with C^{p-1} continuity. Needs m >= p + 1 points.
template <typename P> BSpline<P> periodicBSpline(const std::vector<P>& cycle, int degree);

/// The knot span k with t_k <= u < t_{k+1}, p <= k <= n; u is clamped to the domain, and at its
/// right end the last non-empty span is returned.
int findSpan(const std::vector<double>& knots, int degree, std::size_t nCtrl, double u);

// ---- the basis -------------------------------------------------------------------------------
/// N_{i,p}(u) by the Cox-de Boor recurrence, literally (recursive; for teaching and testing).
double coxDeBoor(const std::vector<double>& knots, int degree, std::size_t nCtrl, int i, double u);
/// All nCtrl basis values N_{0,p}(u) .. N_{n,p}(u) by the same recurrence, bottom-up.
std::vector<double> basisFunctions(const std::vector<double>& knots, int degree, std::size_t nCtrl, double u);

// ---- evaluation ------------------------------------------------------------------------------
/// C(u) = sum_i N_{i,p}(u) P_i.
template <typename P> P bsplineByBasis(const BSpline<P>& c, double u);
/// C(u) by de Boor's algorithm: in the span k, start from P_{k-p}..P_k and for r = 1..p set
///     d_j^r = (1 - a) d_{j-1}^{r-1} + a d_j^{r-1},  a = (u - t_j) / (t_{j+p+1-r} - t_j),
/// for j = k down to k - p + r; C(u) = d_k^p.
template <typename P> P deBoor(const BSpline<P>& c, double u);

/// De Boor's algorithm written down step by step (for `prism explain curve`).
template <typename P>
struct DeBoorSteps {
    double u = 0.0;
    int span = 0;                            ///< k, with t_k <= u < t_{k+1}
    std::vector<std::vector<P>> levels;      ///< levels[r][m] = d_{k-p+r+m}^r; level 0 = P_{k-p}..P_k
    std::vector<std::vector<double>> alphas; ///< alphas[r][m]: the a that made levels[r][m] (r >= 1)
    std::vector<int> firstIndex;             ///< j of levels[r][0], = k - p + r
    P point{};                               ///< C(u) = levels[p][0]
};
template <typename P> DeBoorSteps<P> deBoorSteps(const BSpline<P>& c, double u);

/// C'(u), from the derivative curve: degree p - 1, control points p (P_{i+1} - P_i) / (t_{i+p+1} - t_{i+1}).
template <typename P> P bsplineDerivative(const BSpline<P>& c, double u);
/// The derivative curve itself (degree p - 1, knots t_1..t_{n+p}).
template <typename P> BSpline<P> derivativeCurve(const BSpline<P>& c);

// ---- knot insertion and Bezier segments ------------------------------------------------------------
/// Boehm's knot insertion: the same curve with the knot t added once (t inside the domain,
/// t < t_{n+1}). In the span k, Q_i = (1 - a_i) P_{i-1} + a_i P_i, a_i = (t - t_i) / (t_{i+p} - t_i)
/// for k - p + 1 <= i <= k; the points before are kept, the ones after shift by one.
template <typename P> BSpline<P> insertKnot(const BSpline<P>& c, double t);
/// A clamped B-spline as its Bezier pieces, one per non-empty knot span, in order: every interior
/// knot is inserted until its multiplicity is p (a knot of multiplicity p + 1, a break in the
/// curve, is kept). Throws prism::Error if the curve is not clamped.
template <typename P> std::vector<std::vector<P>> toBezierSegments(const BSpline<P>& c);
/// The same curve with a clamped knot vector: its end knots raised to multiplicity p + 1 by knot
/// insertion, and the control points that no longer act on the domain dropped. Unclamped and
/// periodic curves become clamped ones (then toBezierSegments() applies).
template <typename P> BSpline<P> clamped(const BSpline<P>& c);
/// The same curve traversed backwards: C_r(u) = C(-u) on [-t_{n+1}, -t_p].
template <typename P> BSpline<P> reversed(const BSpline<P>& c);
/// True if the first p + 1 and the last p + 1 knots are equal.
bool isClamped(const std::vector<double>& knots, int degree);

#define PRISM_BSPLINE_EXTERN(P)                                                        \
    extern template struct BSpline<P>;                                                 \
    extern template BSpline<P> periodicBSpline(const std::vector<P>&, int);            \
    extern template P bsplineByBasis(const BSpline<P>&, double);                       \
    extern template P deBoor(const BSpline<P>&, double);                               \
    extern template DeBoorSteps<P> deBoorSteps(const BSpline<P>&, double);             \
    extern template P bsplineDerivative(const BSpline<P>&, double);                    \
    extern template BSpline<P> derivativeCurve(const BSpline<P>&);                     \
    extern template BSpline<P> insertKnot(const BSpline<P>&, double);                  \
    extern template std::vector<std::vector<P>> toBezierSegments(const BSpline<P>&); \
    extern template BSpline<P> reversed(const BSpline<P>&);                         \
    extern template BSpline<P> clamped(const BSpline<P>&);
PRISM_BSPLINE_EXTERN(Vec2d)
PRISM_BSPLINE_EXTERN(Vec3d)
PRISM_BSPLINE_EXTERN(Vec4d)
#undef PRISM_BSPLINE_EXTERN

}  // namespace prism
