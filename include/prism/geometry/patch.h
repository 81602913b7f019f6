// prism/geometry/patch.h -- tensor-product Bezier and B-spline surface patches, tessellated to
// triangle meshes with exact normals.
//
// A tensor-product patch is a curve of curves: S(u, v) = sum_i sum_j B_i(u) B_j(v) P_ij, with
// Bernstein (Bezier) or B-spline basis functions in each direction. Row j of the control net
// (fixed j, i running) is a curve in u; evaluating every row at u gives the control points of a
// curve in v whose point at v is S(u, v). The partial derivatives S_u and S_v come the same way
// (derivative rows), and the normal is n = S_u x S_v / |S_u x S_v|, exact, not averaged from
// triangles.
//
// Where a boundary row collapses to a point (the teapot's lid and bottom poles), S_u = 0 there and
// the cross product vanishes. The normal is then the limit from inside the patch: near v = v0,
// S_u(u, v0 + h) ~ h S_uv, so n ~ sign(h) S_uv x S_v (and symmetrically when S_v = 0). If that too
// vanishes, a sample a little inside the patch is used. A normal is never NaN.
#pragma once

#include <utility>
#include <vector>

#include "prism/geometry/flatten.h"
#include "prism/geometry/mesh.h"

namespace prism {

/// (degreeU + 1) x (degreeV + 1) control points, row by row: points[j * (degreeU + 1) + i] is P_ij,
/// i along u, j along v. The domain is [0, 1]^2.
struct BezierPatch {
    int degreeU = 3, degreeV = 3;
    std::vector<Vec3d> points;

    const Vec3d& at(int i, int j) const { return points[std::size_t(j * (degreeU + 1) + i)]; }
    /// Throws prism::Error if the point count does not match the degrees.
    void validate() const;
};

/// countU x countV control points, row by row (points[j * countU + i]), with a knot vector per
/// direction (countU + degreeU + 1 knots in u, etc.). The domain is the product of the two curve
/// domains [t_p, t_{n+1}].
struct BSplinePatch {
    int degreeU = 3, degreeV = 3;
    int countU = 0, countV = 0;
    std::vector<double> knotsU, knotsV;
    std::vector<Vec3d> points;

    void validate() const;
    std::pair<double, double> domainU() const;
    std::pair<double, double> domainV() const;
};

/// A surface point with its first and second partial derivatives and unit normal.
struct PatchPoint {
    Vec3d position, du, dv;
    Vec3d duu, duv, dvv;
    Vec3d normal;  ///< unit, S_u x S_v direction (the limit at degenerate points)
};

/// S(u, v) and its derivatives; u, v in [0, 1].
PatchPoint evaluate(const BezierPatch& patch, double u, double v);
/// S(u, v) and its derivatives; u, v in the patch's domain.
PatchPoint evaluate(const BSplinePatch& patch, double u, double v);

/// The same surface with the u direction reversed: its normals point the other way.
BezierPatch reversedU(const BezierPatch& patch);
/// The patch with every control point mapped by M (an affine transform).
BezierPatch transformed(const BezierPatch& patch, const Mat4d& m);

struct TessellationOptions {
    int segmentsU = 16;  ///< quads along u
    int segmentsV = 16;  ///< quads along v
    /// Triangles whose area is below this fraction of the squared patch size are dropped (the
    /// slivers at a collapsed edge, which would have no area anyway).
    double degenerateArea = 1e-14;
};

/// A (segmentsU + 1) x (segmentsV + 1) grid of samples, two triangles per quad (fewer at
/// collapsed edges), CCW seen from the side the normals point to, uvs = (u, v) mapped to [0, 1].
Mesh tessellate(const BezierPatch& patch, const TessellationOptions& options = {});
Mesh tessellate(const BSplinePatch& patch, const TessellationOptions& options = {});
/// Appends the tessellation to `mesh` (its normals and uvs arrays must be as long as positions).
void appendTessellation(Mesh& mesh, const BezierPatch& patch, const TessellationOptions& options = {});

/// Segments per direction so that, after projection, a uniform grid deviates from the surface by
/// about tolPx pixels: n = ceil(sqrt(d (d - 1) max |second difference of projected control
/// points| / (8 tolPx))), the classic chord-error bound for Bezier curves applied to every row
/// and column. Clamped to [1, maxSegments].
std::pair<int, int> segmentsForTolerance(const BezierPatch& patch, const PixelProjection& project, double tolPx,
                                         int maxSegments = 64);

}  // namespace prism
