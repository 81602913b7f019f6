// prism/raycast/explain.h -- the algebra of one ray meeting one primitive, as numbers, for
// `prism explain ray`. The library computes; the CLI (src/cli/explain_ray.cpp) prints.
#pragma once

#include <string>

#include "prism/math/ray.h"

namespace prism {

/// The common part: whether the ray hit, where, and if not, why.
struct RayVerdict {
    bool validRay = true;  ///< false: NaN/inf component or zero direction
    bool hit = false;
    float t = 0;           ///< the chosen root (hit only)
    Vec3 point, normal;    ///< hit only; normal as the primitive's (not flipped)
    std::string reason;    ///< one sentence: why it hit, or why it missed
};

/// Ray-sphere: |o + t d - c|^2 = r^2 as a t^2 + b t + c = 0.
struct SphereExplanation : RayVerdict {
    Vec3 center;
    float radius = 0;
    double a = 0, b = 0, c = 0, discriminant = 0;
    bool realRoots = false;
    double t0 = 0, t1 = 0;   ///< both roots (t0 <= t1), when real
    bool originInside = false;  ///< c < 0
};
SphereExplanation explainSphere(const Ray& ray, const Vec3& center, float radius);

/// Ray-plane: n.(o + t d) = n.p, so t = (n.p - n.o) / (n.d) (n normalized).
struct PlaneExplanation : RayVerdict {
    Vec3 planePoint, planeNormal;  ///< the normal normalized
    double nDotD = 0;              ///< n.d: 0 means parallel
    double nDotOriginOffset = 0;   ///< n.(p - o): the signed distance from the origin to the plane
};
/// The plane through `point` with normal `normal`.
PlaneExplanation explainPlane(const Ray& ray, const Vec3& point, const Vec3& normal);
/// The plane n.x = d (n need not be unit; the plane is scaled with it).
PlaneExplanation explainPlaneEquation(const Ray& ray, const Vec3& normal, float d);

/// Ray-triangle by Moller-Trumbore: e1 = p1 - p0, e2 = p2 - p0, P = d x e2, det = e1.P,
/// T = o - p0, u = T.P / det, Q = T x e1, v = d.Q / det, t = e2.Q / det.
struct TriangleExplanation : RayVerdict {
    Vec3 p0, p1, p2;
    Vec3 e1, e2, pvec, tvec, qvec;
    double det = 0, u = 0, v = 0;  ///< u, v: barycentric weights of p1, p2 (p0's is 1 - u - v)
    bool frontFacing = false;      ///< det > 0: the ray sees the counter-clockwise side
    bool watertightHit = false;    ///< the watertight test's verdict (what the BVH uses)
};
TriangleExplanation explainTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2);

}  // namespace prism
