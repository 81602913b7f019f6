// prism/raycast/intersect.h -- a ray against one plane, disk, rectangle, sphere, triangle or box.
//
// Conventions for every function here:
// - A ray is the points o + t d for t in [ray.tMin, ray.tMax]; d need not be unit length (the
//   camera's primary rays have d's camera-space z component = -1, so t is the view depth).
//   A hit at exactly tMin or tMax counts (closed interval, as Embree's [tnear, tfar]).
// - Rays with a NaN or infinite component, a zero direction, or tMin > tMax are rejected:
//   every function returns "no hit" for them (validRay() says which rays are accepted).
// - Surfaces are two-sided: a ray hits from either side; nothing is culled. The geometric
//   normal is the surface's own (a triangle's is cross(p1 - p0, p2 - p0), counter-clockwise =
//   front, as OpenGL; a sphere's points outwards); callers flip it to face the viewer when
//   two-sided lighting asks for it.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <utility>

#include "prism/math/ray.h"

namespace prism {

/// What a single-primitive intersection returns.
struct SurfaceHit {
    float t = 0;
    Vec3 point;            ///< the hit point (for triangles from the barycentrics, not o + t d)
    Vec3 geometricNormal;  ///< unit length, the primitive's own orientation (not flipped)
    Vec3 shadingNormal;    ///< unit length: interpolated vertex normals, else the geometric one
    Vec2 uv;               ///< texture coordinates
    float b1 = 0, b2 = 0;  ///< triangles: barycentric weights of p1 and p2 (p0's is 1 - b1 - b2)
};

/// True when the ray has finite components, a non-zero direction and tMin <= tMax
/// (tMax may be +inf; tMin must be finite).
inline bool validRay(const Ray& ray) {
    if (!isFinite(ray.origin) || !isFinite(ray.dir) || !std::isfinite(ray.tMin) || std::isnan(ray.tMax)) return false;
    if (ray.dir.x == 0.0f && ray.dir.y == 0.0f && ray.dir.z == 0.0f) return false;
    return ray.tMin <= ray.tMax;
}

// ---- planes ------------------------------------------------------------------------------------
/// A right-handed orthonormal frame (tangent, bitangent, normal) for a normal n: the images of
/// +x and -z under the shortest-arc rotation taking +y onto n (a half turn about +x when n is
/// -y). That rotation is the one tessellateAnalytic applies to plane() (s along +x, t along -z),
/// so for n = +y the tangent is +x and the bitangent -z, and a Plane's uv is the same for rays
/// and for the rasterizer's tessellated twin. Planes use it for their texture coordinates and
/// the square's orientation.
struct PlaneFrame {
    Vec3 tangent, bitangent, normal;
};
PlaneFrame planeFrame(const Vec3& normal);

/// The infinite plane through `point` with normal `normal` (any length > 0). t = n.(p - o) / n.d;
/// a ray parallel to the plane (n.d == 0) misses, even when it lies in it. uv = the point's
/// coordinates along planeFrame's tangent and bitangent (one texture repeat per unit length).
std::optional<SurfaceHit> intersectPlane(const Ray& ray, const Vec3& point, const Vec3& normal);
/// The disk of radius `radius` centred on `center` in that plane. uv as the plane's, mapped so
/// the disk's bounding square covers [0, 1]^2.
std::optional<SurfaceHit> intersectDisk(const Ray& ray, const Vec3& center, const Vec3& normal, float radius);
/// The square [-halfSize, halfSize]^2 in planeFrame(normal) around `center` (Scene's bounded
/// Plane); uv covers [0, 1]^2 over the square, u along the tangent, v along the bitangent.
std::optional<SurfaceHit> intersectSquare(const Ray& ray, const Vec3& center, const Vec3& normal, float halfSize);
/// The rectangle center + s a + r b for s, r in [-1, 1] (a, b: perpendicular half-edge vectors);
/// its normal is normalize(cross(a, b)); uv = ((s + 1) / 2, (r + 1) / 2).
std::optional<SurfaceHit> intersectRectangle(const Ray& ray, const Vec3& center, const Vec3& a, const Vec3& b);

// ---- spheres -----------------------------------------------------------------------------------
/// The roots of |o + t d - c|^2 = r^2, i.e. a t^2 + b t + c = 0 with a = d.d, b = 2 d.(o - c),
/// c = |o - c|^2 - r^2, solved with the stable formula q = -(b + sign(b) sqrt(disc)) / 2,
/// t0 = q / a, t1 = c / q (sorted). The discriminant is computed as 4 (a r^2 - |(o - c) x d|^2)
/// (the same value, without the cancellation of b^2 - 4ac for distant origins).
struct SphereRoots {
    double a = 0, b = 0, c = 0, discriminant = 0;
    double t0 = 0, t1 = 0;  ///< t0 <= t1; valid only when discriminant >= 0
    bool real = false;      ///< discriminant >= 0
};
SphereRoots sphereRoots(const Ray& ray, const Vec3& center, float radius);
/// The nearest root in [tMin, tMax]: the near one from outside, the far one when the origin is
/// inside. The normal points outwards; uv is uvSphere's spherical mapping s = theta / 2pi (theta =
/// pi + atan2(x, z) around +Y, in [0, 2pi): s = 0 at -z, 0.5 at +z), t = 1 - phi / pi (phi the
/// polar angle from +Y), so t = 1 at the north pole.
std::optional<SurfaceHit> intersectSphere(const Ray& ray, const Vec3& center, float radius);

// ---- triangles ---------------------------------------------------------------------------------
/// The raw result of a ray-triangle test: t and the barycentric weights of p1 (u) and p2 (v).
struct TriangleT {
    float t, u, v;
};
/// Moller-Trumbore (1997): solves o + t d = (1 - u - v) p0 + u p1 + v p2 by Cramer's rule with
/// e1 = p1 - p0, e2 = p2 - p0, P = d x e2, det = e1.P. Fast and simple, but not watertight: a
/// ray through a shared edge can miss both triangles by rounding.
std::optional<TriangleT> mollerTrumbore(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// The per-ray set-up of the watertight test of Woop, Benthin and Wald (JCGT 2013): the axis kz
/// where |d| is largest becomes "z", the others x and y (swapped if d_kz < 0 to keep the
/// winding), and the shear that maps d to (0, 0, 1).
/// The watertight test's axes for a direction: kz the dominant one, kx and ky the others in
/// cyclic order, swapped for a negative dir[kz] (keeping the winding of the projection).
inline void watertightAxes(const Vec3& dir, int& kx, int& ky, int& kz) {
    const float ax = std::abs(dir.x), ay = std::abs(dir.y), az = std::abs(dir.z);
    kz = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (dir[kz] < 0.0f) std::swap(kx, ky);
}
struct WatertightRay {
    Vec3 origin;
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;
    explicit WatertightRay(const Ray& ray) : origin(ray.origin) {
        watertightAxes(ray.dir, kx, ky, kz);
        sx = ray.dir[kx] / ray.dir[kz];
        sy = ray.dir[ky] / ray.dir[kz];
        sz = 1.0f / ray.dir[kz];
    }
};
/// The watertight test: vertices are translated to the origin and sheared, then the 2D edge
/// functions U, V, W of the projected triangle decide coverage; an edge function that rounds to
/// exactly 0 is recomputed in double, so a ray through a shared edge or vertex always hits at
/// least one of the triangles that share it. Returns a hit with t in [tMin, tMax].
std::optional<TriangleT> intersectWatertight(const WatertightRay& ray, const Vec3& p0, const Vec3& p1,
                                             const Vec3& p2, float tMin, float tMax);
inline std::optional<TriangleT> intersectWatertight(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    if (!validRay(ray)) return std::nullopt;
    return intersectWatertight(WatertightRay(ray), p0, p1, p2, ray.tMin, ray.tMax);
}

enum class TriangleTest { Watertight, MollerTrumbore };
/// The full triangle hit: point from the barycentrics, geometric normal cross(p1-p0, p2-p0)
/// normalized, shading normal from `normals` (3 vertex normals, may be null) and uv from `uvs`
/// (3, may be null: then uv = the barycentrics (u, v)).
std::optional<SurfaceHit> intersectTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2,
                                            const Vec3* normals = nullptr, const Vec2* uvs = nullptr,
                                            TriangleTest test = TriangleTest::Watertight);

// ---- boxes -------------------------------------------------------------------------------------
/// Slabs (Kay and Kajiya): the parameter interval [tEnter, tExit] where the ray is inside the box,
/// clipped to [tMin, tMax]; nullopt when it is empty. tExit is widened by 1 + 2 gamma(3) (pbrt's
/// bound) so rounding never rejects a box that a ray touches; a ray parallel to a slab with its
/// origin exactly on the slab's plane counts as inside.
std::optional<Vec2> intersectBox(const Ray& ray, const Aabb& box);

}  // namespace prism
