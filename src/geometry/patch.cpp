// Tensor-product Bezier and B-spline patches: evaluation with derivatives, robust normals,
// tessellation to meshes, a pixel-tolerance density estimate.
#include "prism/geometry/patch.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include "prism/geometry/bezier.h"
#include "prism/geometry/bspline.h"
#include "prism/util/error.h"

namespace prism {

namespace {

/// The largest distance between control points and the first one: a length scale for tolerances.
double netScale(const std::vector<Vec3d>& pts) {
    double s = 0.0;
    for (const Vec3d& p : pts) s = std::max(s, length(p - pts[0]));
    return s;
}

using Evaluator = std::function<PatchPoint(double, double)>;

/// Fills in the unit normal: S_u x S_v where it exists, else the limit from inside the domain
/// [u0, u1] x [v0, v1], else a sample slightly inside. `raw` evaluates without normals.
void setNormal(PatchPoint& s, double u, double v, double u0, double u1, double v0, double v1, double scale,
               const Evaluator& raw) {
    const double eps = 1e-12 * scale * scale;  // |cross| below this: no direction
    Vec3d n = cross(s.du, s.dv);
    if (length(n) > eps) {
        s.normal = normalize(n);
        return;
    }
    // One partial vanishes along a collapsed edge. Towards the inside of the domain:
    //   S_u(u, v + h) ~ h S_uv  =>  n ~ h (S_uv x S_v),   S_v(u + h, v) ~ h S_uv  =>  n ~ h (S_u x S_uv).
    const double hv = v < 0.5 * (v0 + v1) ? 1.0 : -1.0;
    const double hu = u < 0.5 * (u0 + u1) ? 1.0 : -1.0;
    if (length(s.du) <= length(s.dv))
        n = cross(s.duv, s.dv) * hv;
    else
        n = cross(s.du, s.duv) * hu;
    if (length(n) > eps) {
        s.normal = normalize(n);
        return;
    }
    // Higher-order degeneracy: a sample a little towards the middle of the domain.
    for (double f : {1e-5, 1e-4, 1e-3, 1e-2, 5e-2}) {
        const double uu = u + f * (0.5 * (u0 + u1) - u), vv = v + f * (0.5 * (v0 + v1) - v);
        const PatchPoint t = raw(uu, vv);
        n = cross(t.du, t.dv);
        if (length(n) > eps) {
            s.normal = normalize(n);
            return;
        }
    }
    s.normal = Vec3d(0, 0, 1);  // a patch collapsed to a curve or point: any unit vector
}

/// Evaluates a "curve of curves": rows(u) gives, per row j, the row's point and its first and
/// second u-derivatives; colEval(points, v, order) evaluates the column curve or its derivative.
PatchPoint combine(const std::vector<Vec3d>& r0, const std::vector<Vec3d>& r1, const std::vector<Vec3d>& r2,
                     const std::function<Vec3d(const std::vector<Vec3d>&, int)>& col) {
    PatchPoint s;
    s.position = col(r0, 0);
    s.du = col(r1, 0);
    s.dv = col(r0, 1);
    s.duu = col(r2, 0);
    s.duv = col(r1, 1);
    s.dvv = col(r0, 2);
    return s;
}

PatchPoint rawBezier(const BezierPatch& p, double u, double v) {
    const int nu = p.degreeU + 1, nv = p.degreeV + 1;
    const auto snv = static_cast<std::size_t>(nv);
    std::vector<Vec3d> r0(snv), r1(snv), r2(snv), row(static_cast<std::size_t>(nu));
    for (int j = 0; j < nv; ++j) {
        for (int i = 0; i < nu; ++i) row[std::size_t(i)] = p.at(i, j);
        r0[std::size_t(j)] = deCasteljau(row, u);
        r1[std::size_t(j)] = bezierDerivative(row, u, 1);
        r2[std::size_t(j)] = bezierDerivative(row, u, 2);
    }
    return combine(r0, r1, r2, [v](const std::vector<Vec3d>& c, int order) { return bezierDerivative(c, v, order); });
}

PatchPoint rawBSpline(const BSplinePatch& p, double u, double v) {
    std::vector<Vec3d> r0, r1, r2;
    BSpline<Vec3d> row{p.degreeU, p.knotsU, std::vector<Vec3d>(std::size_t(p.countU))};
    for (int j = 0; j < p.countV; ++j) {
        for (int i = 0; i < p.countU; ++i) row.points[std::size_t(i)] = p.points[std::size_t(j * p.countU + i)];
        r0.push_back(deBoor(row, u));
        const auto d1 = p.degreeU > 0 ? derivativeCurve(row) : row;
        r1.push_back(p.degreeU > 0 ? deBoor(d1, u) : Vec3d{});
        r2.push_back(p.degreeU > 1 ? bsplineDerivative(d1, u) : Vec3d{});
    }
    const int dv = p.degreeV;
    const auto& kv = p.knotsV;
    return combine(r0, r1, r2, [&, v](const std::vector<Vec3d>& c, int order) {
        BSpline<Vec3d> col{dv, kv, c};
        for (int k = 0; k < order; ++k) {
            if (col.degree == 0) return Vec3d{};
            col = derivativeCurve(col);
        }
        return deBoor(col, v);
    });
}

/// The shared grid tessellation of a parametric surface over [u0, u1] x [v0, v1].
void appendGrid(Mesh& mesh, const Evaluator& eval, double u0, double u1, double v0, double v1, double scale,
                const TessellationOptions& o) {
    if (o.segmentsU < 1 || o.segmentsV < 1)
        throw Error("patch tessellation: segments must be >= 1, got " + std::to_string(o.segmentsU) + " x " +
                    std::to_string(o.segmentsV));
    PRISM_CHECK(mesh.normals.size() == mesh.positions.size() && mesh.uvs.size() == mesh.positions.size());
    const auto base = std::uint32_t(mesh.positions.size());
    const int nu = o.segmentsU + 1, nv = o.segmentsV + 1;
    std::vector<Vec3d> pos;
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            const double a = double(i) / o.segmentsU, b = double(j) / o.segmentsV;
            const double u = u0 + a * (u1 - u0), v = v0 + b * (v1 - v0);
            PatchPoint s = eval(u, v);
            setNormal(s, u, v, u0, u1, v0, v1, scale, eval);
            pos.push_back(s.position);
            mesh.positions.emplace_back(s.position);
            mesh.normals.emplace_back(s.normal);
            mesh.uvs.emplace_back(float(a), float(b));
        }
    const double minArea2 = o.degenerateArea * scale * scale;
    const auto emit = [&](int a, int b, int c) {
        const Vec3d pa = pos[std::size_t(a)], pb = pos[std::size_t(b)], pc = pos[std::size_t(c)];
        if (length(cross(pb - pa, pc - pa)) <= minArea2) return;  // a sliver at a collapsed edge
        for (int k : {a, b, c}) mesh.indices.push_back(base + std::uint32_t(k));
    };
    for (int j = 0; j < o.segmentsV; ++j)
        for (int i = 0; i < o.segmentsU; ++i) {
            const int a = j * nu + i, b = a + 1, c = a + nu + 1, d = a + nu;  // +u then +v: CCW about S_u x S_v
            emit(a, b, c);
            emit(a, c, d);
        }
}

}  // namespace

void BezierPatch::validate() const {
    if (degreeU < 1 || degreeV < 1)
        throw Error("Bezier patch: degrees must be >= 1, got " + std::to_string(degreeU) + " x " + std::to_string(degreeV));
    const std::size_t want = std::size_t(degreeU + 1) * std::size_t(degreeV + 1);
    if (points.size() != want)
        throw Error("Bezier patch: degree " + std::to_string(degreeU) + " x " + std::to_string(degreeV) + " needs " +
                    std::to_string(want) + " control points, got " + std::to_string(points.size()));
}

void BSplinePatch::validate() const {
    if (countU < 1 || countV < 1 || points.size() != std::size_t(countU) * std::size_t(countV))
        throw Error("B-spline patch: " + std::to_string(countU) + " x " + std::to_string(countV) + " control points expected, got " +
                    std::to_string(points.size()));
    validateKnots(knotsU, std::size_t(countU), degreeU);
    validateKnots(knotsV, std::size_t(countV), degreeV);
}

std::pair<double, double> BSplinePatch::domainU() const {
    validate();
    return {knotsU[std::size_t(degreeU)], knotsU[std::size_t(countU)]};
}
std::pair<double, double> BSplinePatch::domainV() const {
    validate();
    return {knotsV[std::size_t(degreeV)], knotsV[std::size_t(countV)]};
}

PatchPoint evaluate(const BezierPatch& patch, double u, double v) {
    patch.validate();
    PatchPoint s = rawBezier(patch, u, v);
    setNormal(s, u, v, 0, 1, 0, 1, netScale(patch.points), [&](double a, double b) { return rawBezier(patch, a, b); });
    return s;
}

PatchPoint evaluate(const BSplinePatch& patch, double u, double v) {
    const auto [u0, u1] = patch.domainU();
    const auto [v0, v1] = patch.domainV();
    PatchPoint s = rawBSpline(patch, u, v);
    setNormal(s, u, v, u0, u1, v0, v1, netScale(patch.points),
              [&](double a, double b) { return rawBSpline(patch, a, b); });
    return s;
}

BezierPatch reversedU(const BezierPatch& patch) {
    patch.validate();
    BezierPatch r = patch;
    for (int j = 0; j <= patch.degreeV; ++j)
        for (int i = 0; i <= patch.degreeU; ++i)
            r.points[std::size_t(j * (patch.degreeU + 1) + i)] = patch.at(patch.degreeU - i, j);
    return r;
}

BezierPatch transformed(const BezierPatch& patch, const Mat4d& m) {
    BezierPatch r = patch;
    for (Vec3d& p : r.points) p = transformPoint(m, p);
    return r;
}

void appendTessellation(Mesh& mesh, const BezierPatch& patch, const TessellationOptions& options) {
    patch.validate();
    appendGrid(mesh, [&](double u, double v) { return rawBezier(patch, u, v); }, 0, 1, 0, 1, netScale(patch.points),
               options);
}

Mesh tessellate(const BezierPatch& patch, const TessellationOptions& options) {
    Mesh mesh;
    appendTessellation(mesh, patch, options);
    return mesh;
}

Mesh tessellate(const BSplinePatch& patch, const TessellationOptions& options) {
    const auto [u0, u1] = patch.domainU();
    const auto [v0, v1] = patch.domainV();
    Mesh mesh;
    appendGrid(mesh, [&](double u, double v) { return rawBSpline(patch, u, v); }, u0, u1, v0, v1,
               netScale(patch.points), options);
    return mesh;
}

std::pair<int, int> segmentsForTolerance(const BezierPatch& patch, const PixelProjection& project, double tolPx,
                                         int maxSegments) {
    patch.validate();
    if (!(tolPx > 0.0)) throw Error("patch tessellation: the tolerance must be > 0 pixels");
    const int nu = patch.degreeU + 1, nv = patch.degreeV + 1;
    std::vector<Vec2d> q;
    for (const Vec3d& p : patch.points) q.push_back(project(p));
    const auto Q = [&](int i, int j) { return q[std::size_t(j * nu + i)]; };
    double du = 0.0, dv = 0.0;  // the largest second differences of the projected net
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i + 2 < nu; ++i) du = std::max(du, length(Q(i, j) - Q(i + 1, j) * 2.0 + Q(i + 2, j)));
    for (int j = 0; j + 2 < nv; ++j)
        for (int i = 0; i < nu; ++i) dv = std::max(dv, length(Q(i, j) - Q(i, j + 1) * 2.0 + Q(i, j + 2)));
    const auto count = [&](int d, double m) {
        const double n = std::ceil(std::sqrt(double(d) * (d - 1) * m / (8.0 * tolPx)));
        return std::clamp(int(std::min(n, 1e6)), 1, maxSegments);
    };
    return {count(patch.degreeU, du), count(patch.degreeV, dv)};
}

}  // namespace prism
