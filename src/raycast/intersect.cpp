// Single-primitive intersections: planes, disks, squares, rectangles, spheres, triangles, boxes.
// Analytic primitives are solved in double (there are few of them); triangles run in float, as
// the BVH's inner loop does.
#include "prism/raycast/intersect.h"

#include "raycast/watertight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace prism {

namespace {

Vec3d toD(const Vec3& v) { return Vec3d(v); }

bool inRange(double t, const Ray& ray) { return t >= double(ray.tMin) && t <= double(ray.tMax); }

/// The shared part of plane, disk and squares: t and the hit point, or nullopt.
struct PlaneT {
    double t;
    Vec3d point;
};
std::optional<PlaneT> planeT(const Ray& ray, const Vec3d& p, const Vec3d& n) {
    const Vec3d o = toD(ray.origin), d = toD(ray.dir);
    const double nd = dot(n, d);
    if (nd == 0.0 || !std::isfinite(nd)) return std::nullopt;  // parallel: no single point
    const double t = dot(n, p - o) / nd;
    if (!inRange(t, ray)) return std::nullopt;
    return PlaneT{t, o + d * t};
}

SurfaceHit planeHit(double t, const Vec3& point, const Vec3& normal, Vec2 uv) {
    SurfaceHit h;
    h.t = float(t);
    h.point = point;
    h.geometricNormal = normal;
    h.shadingNormal = normal;
    h.uv = uv;
    return h;
}

}  // namespace

// ---- planes ------------------------------------------------------------------------------------
PlaneFrame planeFrame(const Vec3& normal) {
    // The shortest-arc rotation R taking +y onto n (the one tessellateAnalytic applies to
    // plane()), applied to plane()'s s direction +x and t direction -z: R = I + [v]x + [v]x^2 / (1 + c)
    // with v = y x n = (nz, 0, -nx), c = ny. Near n = -y the arc is undefined and, as there, a
    // half turn about +x is used.
    const Vec3d n = normalize(Vec3d(normal));
    Vec3d t(1, 0, 0), b(0, 0, -1);
    if (n.y < -1.0 + 1e-7) {
        b = Vec3d(0, 0, 1);
    } else if (n.y <= 1.0 - 1e-7) {
        const double k = 1.0 / (1.0 + n.y);
        t = normalize(Vec3d(1.0 - n.x * n.x * k, -n.x, -n.x * n.z * k));
        b = normalize(cross(n, t));
    }
    return {Vec3(t), Vec3(b), Vec3(n)};
}

std::optional<SurfaceHit> intersectPlane(const Ray& ray, const Vec3& point, const Vec3& normal) {
    if (!validRay(ray)) return std::nullopt;
    const PlaneFrame f = planeFrame(normal);
    const auto pt = planeT(ray, toD(point), toD(f.normal));
    if (!pt) return std::nullopt;
    const Vec3d rel = pt->point - toD(point);
    const Vec2 uv(float(dot(rel, toD(f.tangent))), float(dot(rel, toD(f.bitangent))));
    return planeHit(pt->t, Vec3(pt->point), f.normal, uv);
}

std::optional<SurfaceHit> intersectDisk(const Ray& ray, const Vec3& center, const Vec3& normal, float radius) {
    if (!validRay(ray) || !(radius > 0.0f)) return std::nullopt;
    const PlaneFrame f = planeFrame(normal);
    const auto pt = planeT(ray, toD(center), toD(f.normal));
    if (!pt) return std::nullopt;
    const Vec3d rel = pt->point - toD(center);
    const double s = dot(rel, toD(f.tangent)), r = dot(rel, toD(f.bitangent));
    if (s * s + r * r > double(radius) * double(radius)) return std::nullopt;
    const Vec2 uv(float((s / radius + 1.0) * 0.5), float((r / radius + 1.0) * 0.5));
    return planeHit(pt->t, Vec3(pt->point), f.normal, uv);
}

std::optional<SurfaceHit> intersectSquare(const Ray& ray, const Vec3& center, const Vec3& normal, float halfSize) {
    if (!validRay(ray) || !(halfSize > 0.0f)) return std::nullopt;
    const PlaneFrame f = planeFrame(normal);
    return intersectRectangle(ray, center, f.tangent * halfSize, f.bitangent * halfSize);
}

std::optional<SurfaceHit> intersectRectangle(const Ray& ray, const Vec3& center, const Vec3& a, const Vec3& b) {
    if (!validRay(ray)) return std::nullopt;
    const Vec3d ad = toD(a), bd = toD(b);
    const Vec3d n = cross(ad, bd);
    const double nn = length(n);
    if (!(nn > 0.0)) return std::nullopt;  // degenerate rectangle
    const auto pt = planeT(ray, toD(center), n / nn);
    if (!pt) return std::nullopt;
    const Vec3d rel = pt->point - toD(center);
    const double s = dot(rel, ad) / dot(ad, ad), r = dot(rel, bd) / dot(bd, bd);
    if (std::abs(s) > 1.0 || std::abs(r) > 1.0) return std::nullopt;
    const Vec2 uv(float((s + 1.0) * 0.5), float((r + 1.0) * 0.5));
    return planeHit(pt->t, Vec3(pt->point), Vec3(n / nn), uv);
}

// ---- spheres -----------------------------------------------------------------------------------
SphereRoots sphereRoots(const Ray& ray, const Vec3& center, float radius) {
    SphereRoots s;
    const Vec3d oc = toD(ray.origin) - toD(center), d = toD(ray.dir);
    const double r = radius;
    s.a = dot(d, d);
    s.b = 2.0 * dot(d, oc);
    s.c = dot(oc, oc) - r * r;
    // b^2 - 4ac by Lagrange's identity: 4 (a r^2 - |oc x d|^2), no cancellation far away.
    s.discriminant = 4.0 * (s.a * r * r - lengthSquared(cross(oc, d)));
    s.real = s.discriminant >= 0.0 && s.a > 0.0;
    if (!s.real) return s;
    const double sq = std::sqrt(s.discriminant);
    // q = -(b + sign(b) sqrt(disc)) / 2 never subtracts nearly equal numbers.
    const double q = -0.5 * (s.b + (s.b >= 0.0 ? sq : -sq));
    double t0 = q / s.a;
    double t1 = q != 0.0 ? s.c / q : t0;  // q == 0 only when b == 0 and disc == 0: a double root
    if (t0 > t1) std::swap(t0, t1);
    s.t0 = t0;
    s.t1 = t1;
    return s;
}

std::optional<SurfaceHit> intersectSphere(const Ray& ray, const Vec3& center, float radius) {
    if (!validRay(ray) || !(radius > 0.0f)) return std::nullopt;
    const SphereRoots s = sphereRoots(ray, center, radius);
    if (!s.real) return std::nullopt;
    // The near root, or the far one when the near one is behind tMin (origin inside).
    if (!inRange(s.t0, ray) && !inRange(s.t1, ray)) return std::nullopt;
    const double t = inRange(s.t0, ray) ? s.t0 : s.t1;
    const Vec3d c = toD(center);
    const Vec3d p = toD(ray.origin) + toD(ray.dir) * t;
    const Vec3d radial = p - c;
    const double len = length(radial);
    const Vec3d n = len > 0.0 ? radial / len : Vec3d(0, 1, 0);
    SurfaceHit h;
    h.t = float(t);
    h.point = Vec3(c + n * double(radius));  // re-projected onto the sphere: no drift off it
    h.geometricNormal = Vec3(n);
    h.shadingNormal = h.geometricNormal;
    // The geometry's convention (primitives.h): theta = pi + atan2(x, z), s = 0 at -z.
    double theta = kPi + std::atan2(n.x, n.z);
    if (theta >= 2.0 * kPi) theta = 0.0;
    const double phi = std::acos(std::clamp(n.y, -1.0, 1.0));
    h.uv = Vec2(float(theta / (2.0 * kPi)), float(1.0 - phi / kPi));
    return h;
}

// ---- triangles ---------------------------------------------------------------------------------
std::optional<TriangleT> mollerTrumbore(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    if (!validRay(ray)) return std::nullopt;
    const Vec3 e1 = p1 - p0, e2 = p2 - p0;
    const Vec3 pv = cross(ray.dir, e2);
    const float det = dot(e1, pv);
    if (det == 0.0f || !std::isfinite(det)) return std::nullopt;  // ray parallel to the plane
    const float inv = 1.0f / det;
    const Vec3 tv = ray.origin - p0;
    const float u = dot(tv, pv) * inv;
    if (u < 0.0f || u > 1.0f) return std::nullopt;
    const Vec3 qv = cross(tv, e1);
    const float v = dot(ray.dir, qv) * inv;
    if (v < 0.0f || u + v > 1.0f) return std::nullopt;
    const float t = dot(e2, qv) * inv;
    if (!(t >= ray.tMin && t <= ray.tMax)) return std::nullopt;
    return TriangleT{t, u, v};
}

std::optional<TriangleT> intersectWatertight(const WatertightRay& r, const Vec3& p0, const Vec3& p1,
                                             const Vec3& p2, float tMin, float tMax) {
    TriangleT h{};
    if (!detail::watertight(r, p0, p1, p2, tMin, tMax, h.t, h.u, h.v)) return std::nullopt;
    return h;
}

std::optional<SurfaceHit> intersectTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                            const Vec3* normals, const Vec2* uvs, TriangleTest test) {
    if (!validRay(ray)) return std::nullopt;
    const auto tt = test == TriangleTest::Watertight ? intersectWatertight(WatertightRay(ray), p0, p1, p2, ray.tMin, ray.tMax)
                                                     : mollerTrumbore(ray, p0, p1, p2);
    if (!tt) return std::nullopt;
    const float w0 = 1.0f - tt->u - tt->v;
    SurfaceHit h;
    h.t = tt->t;
    h.b1 = tt->u;
    h.b2 = tt->v;
    h.point = p0 * w0 + p1 * tt->u + p2 * tt->v;
    const Vec3 ng = cross(p1 - p0, p2 - p0);
    const float len = length(ng);
    h.geometricNormal = len > 0.0f ? ng / len : Vec3(0, 0, 1);
    h.shadingNormal = h.geometricNormal;
    if (normals) {
        const Vec3 ns = normals[0] * w0 + normals[1] * tt->u + normals[2] * tt->v;
        const float nl = length(ns);
        if (nl > 0.0f && std::isfinite(nl)) h.shadingNormal = ns / nl;
    }
    h.uv = uvs ? uvs[0] * w0 + uvs[1] * tt->u + uvs[2] * tt->v : Vec2(tt->u, tt->v);
    return h;
}

// ---- boxes -------------------------------------------------------------------------------------
std::optional<Vec2> intersectBox(const Ray& ray, const Aabb& box) {
    if (!validRay(ray) || box.empty()) return std::nullopt;
    // 1 + 2 gamma(3), gamma(n) = n eps / (1 - n eps), eps = 2^-24: the rounding of (lo - o) / d.
    constexpr float kWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);
    float tEnter = ray.tMin, tExit = ray.tMax;
    for (int k = 0; k < 3; ++k) {
        const float inv = 1.0f / ray.dir[k];
        float t0 = (box.lo[k] - ray.origin[k]) * inv;
        float t1 = (box.hi[k] - ray.origin[k]) * inv;
        if (t0 > t1) std::swap(t0, t1);
        t1 *= kWiden;
        // NaN (0 * inf: parallel, origin on the slab plane) leaves the interval as it was.
        tEnter = t0 > tEnter ? t0 : tEnter;
        tExit = t1 < tExit ? t1 : tExit;
        if (tEnter > tExit) return std::nullopt;
    }
    return Vec2(tEnter, tExit);
}

}  // namespace prism
