// The numbers behind one ray-primitive intersection, for `prism explain ray`.
#include "prism/raycast/explain.h"

#include <cmath>
#include <sstream>

#include "prism/raycast/intersect.h"

namespace prism {

namespace {

std::string num(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

/// Fills the verdict from the same function the renderer uses, so explanation and image agree.
bool verdict(RayVerdict& out, const Ray& ray, const std::optional<SurfaceHit>& h) {
    out.validRay = validRay(ray);
    out.hit = h.has_value();
    if (h) {
        out.t = h->t;
        out.point = h->point;
        out.normal = h->geometricNormal;
    }
    return out.validRay;
}

const char* kInvalid = "the ray is invalid (a NaN or infinite component, or a zero direction): rays like it never hit";

std::string range(const Ray& ray) {
    std::ostringstream s;
    s.precision(6);
    s << '[' << ray.tMin << ", " << ray.tMax << ']';
    return s.str();
}

}  // namespace

SphereExplanation explainSphere(const Ray& ray, const Vec3& center, float radius) {
    SphereExplanation e;
    e.center = center;
    e.radius = radius;
    if (!verdict(e, ray, intersectSphere(ray, center, radius))) {
        e.reason = kInvalid;
        return e;
    }
    const SphereRoots r = sphereRoots(ray, center, radius);
    e.a = r.a;
    e.b = r.b;
    e.c = r.c;
    e.discriminant = r.discriminant;
    e.realRoots = r.real;
    e.t0 = r.t0;
    e.t1 = r.t1;
    e.originInside = r.c < 0.0;
    if (!(radius > 0.0f)) {
        e.reason = "the radius is not positive: there is no sphere";
    } else if (!r.real) {
        e.reason = "the discriminant b^2 - 4ac = " + num(r.discriminant) +
                   " is negative: the line misses the sphere (no real roots)";
    } else if (e.hit) {
        const bool nearRoot = double(e.t) == double(float(r.t0));
        std::string why;
        if (nearRoot)
            why = "the nearer root t0";
        else if (e.originInside)
            why = "the origin is inside the sphere (c < 0), so t0 = " + num(r.t0) + " is behind it: the farther root t1";
        else
            why = "the origin is outside the sphere (c > 0) but t0 = " + num(r.t0) + " is below tMin = " + num(ray.tMin) +
                  ": the farther root t1";
        e.reason = why + " = " + num(e.t) + " lies in " + range(ray);
    } else if (r.t1 < ray.tMin) {
        e.reason = "both roots (" + num(r.t0) + ", " + num(r.t1) + ") are before tMin = " + num(ray.tMin) + ": the sphere is behind the ray";
    } else {
        e.reason = "neither root (" + num(r.t0) + ", " + num(r.t1) + ") lies in " + range(ray);
    }
    return e;
}

PlaneExplanation explainPlane(const Ray& ray, const Vec3& point, const Vec3& normal) {
    PlaneExplanation e;
    e.planePoint = point;
    const double nl = length(Vec3d(normal));
    if (!verdict(e, ray, nl > 0.0 ? intersectPlane(ray, point, normal) : std::nullopt)) {
        e.reason = kInvalid;
        return e;
    }
    if (!(nl > 0.0) || !std::isfinite(nl)) {
        e.hit = false;
        e.reason = "the plane's normal is zero: there is no plane";
        return e;
    }
    const Vec3d n = Vec3d(normal) / nl;
    e.planeNormal = Vec3(n);
    e.nDotD = dot(n, Vec3d(ray.dir));
    e.nDotOriginOffset = dot(n, Vec3d(point) - Vec3d(ray.origin));
    if (e.nDotD == 0.0) {
        e.reason = e.nDotOriginOffset == 0.0 ? "n.d = 0 and the origin lies in the plane: the ray runs inside it (counted as a miss)"
                                             : "n.d = 0: the ray is parallel to the plane";
    } else if (e.hit) {
        e.reason = "t = n.(p - o) / n.d = " + num(e.nDotOriginOffset) + " / " + num(e.nDotD) + " = " + num(e.t) + " lies in " + range(ray);
    } else {
        e.reason = "t = n.(p - o) / n.d = " + num(e.nDotOriginOffset / e.nDotD) + " is outside " + range(ray) +
                   (e.nDotOriginOffset / e.nDotD < 0.0 ? ": the plane is behind the ray" : "");
    }
    return e;
}

PlaneExplanation explainPlaneEquation(const Ray& ray, const Vec3& normal, float d) {
    const float nn = dot(normal, normal);
    // The point of the plane nearest the world origin: n d / |n|^2.
    const Vec3 point = nn > 0.0f ? normal * (d / nn) : Vec3(0.0f);
    return explainPlane(ray, point, normal);
}

TriangleExplanation explainTriangle(const Ray& ray, const Vec3& p0, const Vec3& p1, const Vec3& p2) {
    TriangleExplanation e;
    e.p0 = p0;
    e.p1 = p1;
    e.p2 = p2;
    const auto wt = intersectTriangle(ray, p0, p1, p2, nullptr, nullptr, TriangleTest::Watertight);
    if (!verdict(e, ray, wt)) {
        e.reason = kInvalid;
        return e;
    }
    e.watertightHit = wt.has_value();
    e.e1 = p1 - p0;
    e.e2 = p2 - p0;
    e.pvec = cross(ray.dir, e.e2);
    e.tvec = ray.origin - p0;
    e.qvec = cross(e.tvec, e.e1);
    const Vec3d e1(e.e1), e2(e.e2), d(ray.dir), tv(e.tvec);
    const Vec3d pv = cross(d, e2), qv = cross(tv, e1);
    e.det = dot(e1, pv);
    e.frontFacing = e.det > 0.0;
    if (lengthSquared(cross(e1, e2)) == 0.0) {
        e.reason = "the triangle is degenerate (its corners are collinear): it has no area";
        return e;
    }
    if (e.det == 0.0) {
        e.reason = "det = e1.(d x e2) = 0: the ray is parallel to the triangle's plane";
        return e;
    }
    e.u = dot(tv, pv) / e.det;
    e.v = dot(d, qv) / e.det;
    const double t = dot(e2, qv) / e.det;
    if (e.hit) {
        e.reason = "u = " + num(e.u) + ", v = " + num(e.v) + " and 1 - u - v = " + num(1.0 - e.u - e.v) +
                   " are all >= 0 and t = " + num(e.t) + " lies in " + range(ray);
    } else if (e.u < 0.0 || e.v < 0.0 || e.u + e.v > 1.0) {
        const char* edge = e.u < 0.0 ? "u < 0: it passes outside edge p0-p2"
                           : e.v < 0.0 ? "v < 0: it passes outside edge p0-p1"
                                       : "u + v > 1: it passes outside edge p1-p2";
        e.reason = std::string("the ray meets the triangle's plane outside the triangle (") + edge + ")";
    } else {
        e.reason = "the ray meets the triangle at t = " + num(t) + ", outside " + range(ray) +
                   (t < 0.0 ? ": the triangle is behind the ray" : "");
    }
    return e;
}

}  // namespace prism
