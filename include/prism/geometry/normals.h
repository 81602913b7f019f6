// prism/geometry/normals.h -- vertex normals for meshes whose file has none, and the --fit
// transform. Called by the importers (when ImportOptions asks) and by anyone building a Mesh.
#pragma once

#include "prism/geometry/mesh.h"
#include "prism/math/mat.h"

namespace prism {

/// How the face normals around a vertex are weighted in its average.
enum class NormalWeighting {
    Area,   ///< by the triangle's area: big faces dominate (the classic, cheapest choice)
    Angle,  ///< by the triangle's angle at the vertex: independent of how a face is triangulated
};

/// Replaces `mesh.normals` with one unit normal per vertex:
///   n(v) = normalize( sum over triangles f around v of  w(f, v) * nf ),
/// nf the unit face normal from the CCW winding, w = area(f) or angle of f at v.
/// Zero-area triangles contribute nothing. With `weldByPosition`, vertices at exactly the same
/// position share one average (so a mesh split at texture seams shades without a seam). A vertex
/// whose sum is zero gets the normal of an adjacent non-degenerate face, or (0, 0, 1) if it has
/// none: the result never holds NaN.
void computeVertexNormals(Mesh& mesh, NormalWeighting weighting = NormalWeighting::Area,
                          bool weldByPosition = true);

/// The unit normal of triangle (a, b, c) wound CCW, or (0, 0, 0) if its area is zero.
Vec3 faceNormal(const Vec3& a, const Vec3& b, const Vec3& c);

/// The --fit transform: translates the box's centre to the origin and scales uniformly so the
/// largest extent of the box becomes 2 (the box then fits in [-1, 1]^3). An empty box gives the
/// identity; a box of zero extent (a single point) is only translated.
Mat4 fitTransform(const Aabb& box);

}  // namespace prism
