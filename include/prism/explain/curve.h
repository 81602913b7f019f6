// prism/explain/curve.h -- `prism explain curve`'s JSON, for every shell: the CLI prints it
// (--json), the Python package returns it as a dict (prism.explain_curve).
#pragma once

#include <string>
#include <vector>

#include "prism/math/vec.h"

namespace prism {

/// `--bezier POINTS [--weights W] --u U --json`: "kind" (bezier or rational-bezier), "degree",
/// "u", "bernstein", "weights" (rational only), "pyramid" (de Casteljau, level by level),
/// "point", "derivative", "left", "right" (the subdivision at u), from explainBezier. `dimension`
/// (2 or 3) is how many components each point prints with (2D points have z = 0). Throws
/// prism::UsageError for u outside [0, 1] (the CLI's message) or what explainBezier throws.
std::string explainBezierJson(const std::vector<Vec3d>& points, int dimension, double u,
                              const std::vector<double>& weights = {}, int indent = 2);

/// `--bspline POINTS [--degree P] [--knots K] --u U --json`: "kind" (bspline), "degree",
/// "knots", "domain", "u", "span", "basis", "de_boor" (each step r with first_j, alphas and
/// points) and "point", from explainBSpline. degree < 0: the CLI's default, min(3, points - 1);
/// knots empty: clamped uniform on [0, 1].
std::string explainBSplineJson(const std::vector<Vec3d>& points, int dimension, double u, int degree = -1,
                               const std::vector<double>& knots = {}, int indent = 2);

}  // namespace prism
