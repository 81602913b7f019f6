// prism/geometry/tangents.h -- per-vertex tangent frames from texture coordinates, for tangent-
// space normal maps (MikkTSpace-compatible, so glTF's normal maps look as their authors saw
// them) and for bump maps. Beside normals.h: called by the scene loader for meshes whose
// materials have a normal or bump map, and by anyone building a Mesh.
#pragma once

#include <vector>

#include "prism/geometry/mesh.h"

namespace prism {

/// One triangle's tangent and bitangent directions from its texture coordinates: the unit
/// vectors along dP/ds and dP/dt of the affine map from (s, t) to the triangle's plane, and the
/// orientation of that map (+1 when (s, t) winds counter-clockwise as the triangle does, -1 when
/// the uv map is mirrored, 0 when the triangle's uv area or its dP/ds is zero: no tangent).
/// With d1 = p1 - p0, d2 = p2 - p0, (s1, t1) = uv1 - uv0, (s2, t2) = uv2 - uv0 and
/// A = s1 t2 - s2 t1:  dP/ds = (t2 d1 - t1 d2) / A,  dP/dt = (s1 d2 - s2 d1) / A.
struct TriangleTangent {
    Vec3 tangent{0, 0, 0};    ///< unit dP/ds
    Vec3 bitangent{0, 0, 0};  ///< unit dP/dt
    Vec3 dpds{0, 0, 0}, dpdt{0, 0, 0};  ///< the derivatives themselves (world units per uv unit)
    float orientation = 0;
};
TriangleTangent triangleTangent(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec2 uv0, Vec2 uv1, Vec2 uv2);

/// Computes mesh.tangents, one (x, y, z, w) per vertex: xyz a unit tangent orthogonal to the
/// vertex normal, pointing along +s, and w = +1 or -1 the handedness, so that the bitangent (the
/// direction of +t, "up" in the image) is w cross(n, xyz). The steps are MikkTSpace's
/// (mikktspace.c, EvalTspace): each triangle's unit dP/ds is projected onto the tangent plane of
/// the vertex normal, weighted by the triangle's angle at the vertex (measured between its two
/// edges projected onto the same plane) and summed; the sum is normalized; w is the orientation
/// of the triangles' uv maps. Where the triangles around a vertex disagree in orientation (a
/// mirrored uv seam that shares vertices) the vertex is split, as MikkTSpace splits it: the
/// triangles of the orientation with the smaller total angle get a copy of the vertex (every
/// attribute copied, indices renumbered), so each copy has one handedness.
/// Differences from MikkTSpace, which do not change a mesh whose vertices are already split
/// at uv seams: vertices are taken as given (no welding of equal position/normal/uv first), and
/// the triangles of one orientation around a vertex form one group even when they are not
/// connected. Triangles without a tangent (zero uv area) contribute nothing; a vertex with no
/// contribution gets a tangent orthogonal to its normal built from the normal alone, w = +1.
/// Requires uvs and normals (as long as positions); throws Error otherwise.
void computeTangents(Mesh& mesh);

/// A unit vector orthogonal to the unit vector n (the fallback tangent: continuous except near
/// n = -z, as Frisvad's / Duff et al.'s branchless basis).
Vec3 orthogonalTo(const Vec3& n);

}  // namespace prism
