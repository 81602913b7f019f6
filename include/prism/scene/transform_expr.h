// prism/scene/transform_expr.h -- modeling transforms written as text, e.g.
//   "translate(1,0,0) rotate(30,0,1,0) scale(2)"
// read left to right as the OpenGL calls of the same names: M = T * R * S, so the point is
// scaled first, then rotated, then translated.
#pragma once

#include <string>
#include <vector>

#include "prism/math/mat.h"

namespace prism {

/// Understands translate(x,y,z), scale(s) / scale(x,y,z), rotate(deg,ax,ay,az), rotateX(deg),
/// rotateY(deg), rotateZ(deg), shear(xy,xz,yx,yz,zx,zy) and matrix(16 numbers, row by row in reading order).
/// Throws prism::Error naming the offending character position.
Mat4d parseTransform(const std::string& text);

/// One call of a transform text and its matrix (`prism explain --point` prints each).
struct TransformFactor {
    std::string text;  ///< the call as written, e.g. "rotate(30,0,1,0)"
    Mat4d matrix;
};
/// The calls of `text` in order, each with its matrix: parseTransform is their product, left to
/// right. Throws as parseTransform does.
std::vector<TransformFactor> parseTransformFactors(const std::string& text);

}  // namespace prism
