// prism/geometry/normals.h -- vertex normals for meshes whose file has none, and the --fit
// transform. Called by the importers (when ImportOptions asks) and by anyone building a Mesh.
#pragma once

#include <cstdint>
#include <vector>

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

/// computeVertexNormals' sum for one vertex (or welded group), built one triangle at a time, for
/// readers that stream a mesh's triangles and keep the normals of some vertices only
/// (prism/scene/import_range.h). computeVertexNormals runs these same two functions.
struct NormalSum {
    Vec3d sum{0, 0, 0};
    double weight = 0;
    Vec3 fallback{0, 0, 0};  ///< the first adjacent non-degenerate face's unit normal
};
/// Adds the triangle with these corners to the sums of its corners: sums[k] for corner k, null
/// for a corner whose vertex is not summed. Zero-area triangles add nothing.
void addToNormalSums(const Vec3 corners[3], NormalWeighting weighting, NormalSum* const sums[3]);
/// The unit normal of a finished sum (the fallback, or (0, 0, 1), where it vanishes).
Vec3 normalOfSum(const NormalSum& s);

/// One triangle's contribution to a vertex normal (see explainVertexNormal).
struct VertexNormalTerm {
    std::size_t triangle = 0;       ///< the triangle's index (its corners are indices[3t..3t+2])
    std::uint32_t corners[3] = {};  ///< its three vertex indices
    int corner = 0;                 ///< which corner (0, 1, 2) lies at the vertex (or a welded copy)
    Vec3d faceNormal{0, 0, 0};      ///< unit normal from the CCW winding; 0 for a zero-area face
    double area = 0;                ///< |(b - a) x (c - a)| / 2
    double angle = 0;               ///< the angle at the corner, radians
    double weight = 0;              ///< area or angle, as the weighting says; 0 for a zero-area face
};

/// computeVertexNormals' sum for one vertex, term by term: the triangles around the vertex (or
/// around any vertex welded to it), each with its face normal and weight, the weighted sum and
/// the result -- the same normal computeVertexNormals stores for that vertex.
struct VertexNormalExplanation {
    std::vector<std::uint32_t> welded;  ///< the vertices sharing the sum (the vertex itself first)
    std::vector<VertexNormalTerm> terms;
    Vec3d sum{0, 0, 0};      ///< sum of weight * faceNormal
    double totalWeight = 0;  ///< sum of the weights
    bool fallback = false;   ///< the sum was (near) zero: the normal is a face's or (0, 0, 1)
    Vec3 normal{0, 0, 1};    ///< the vertex normal
};
/// Throws Error if `vertex` is not a vertex of the mesh.
VertexNormalExplanation explainVertexNormal(const Mesh& mesh, std::uint32_t vertex,
                                            NormalWeighting weighting = NormalWeighting::Area,
                                            bool weldByPosition = true);

/// The unit normal of triangle (a, b, c) wound CCW, or (0, 0, 0) if its area is zero.
Vec3 faceNormal(const Vec3& a, const Vec3& b, const Vec3& c);

/// The --fit transform: translates the box's centre to the origin and scales uniformly so the
/// largest extent of the box becomes 2 (the box then fits in [-1, 1]^3). An empty box gives the
/// identity; a box of zero extent (a single point) is only translated.
Mat4 fitTransform(const Aabb& box);

}  // namespace prism
