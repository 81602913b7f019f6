// prism explain ray: prints the algebra of one ray meeting a sphere, a plane or a triangle.
#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/explain/ray.h"
#include "prism/raycast/explain.h"

namespace prism::cli {

int runExplainRay(const std::vector<std::string>& args);

namespace {

const char* kUsage =
    "usage: prism explain ray --origin x,y,z --dir x,y,z PRIMITIVE [--tmin T] [--tmax T] [--json]\n"
    "\n"
    "PRIMITIVE is one of\n"
    "  --sphere cx,cy,cz,r                  a sphere: centre and radius\n"
    "  --plane nx,ny,nz,d                   the plane n.x = d (4 numbers)\n"
    "  --plane px,py,pz,nx,ny,nz            the plane through p with normal n (6 numbers)\n"
    "  --triangle x0,y0,z0,x1,y1,z1,x2,y2,z2  a triangle (counter-clockwise = front)\n"
    "\n"
    "Prints the quadratic's coefficients, discriminant and roots (sphere), n.d and t (plane), or\n"
    "Moller-Trumbore's determinant, barycentrics and t (triangle), and why the ray hits or misses.\n"
    "\n"
    "example: prism explain ray --origin 0,0,5 --dir 0,0,-1 --sphere 0,0,0,1\n";

// Numbers as every explain topic prints them (explain_format.h): 6 significant digits, so a
// float's last-digit noise (0.9055385 for 0.905539) does not show, and -0 as 0.
std::string fmt(double v) { return num(v); }
std::string fmt(const Vec3& v) { return vec(v, 3); }
void printVerdict(const RayVerdict& v) {
    if (v.hit) {
        std::printf("hit:        t = %s at %s, normal %s\n", fmt(v.t).c_str(), fmt(v.point).c_str(), fmt(v.normal).c_str());
    } else {
        std::printf("miss\n");
    }
    std::printf("because:    %s\n", v.reason.c_str());
}

}  // namespace

int runExplainRay(const std::vector<std::string>& args) {
    Ray ray;
    bool haveOrigin = false, haveDir = false, json = false;
    enum class Kind { None, Sphere, Plane4, Plane6, Triangle } kind = Kind::None;
    std::vector<float> prim;
    ArgReader r(args);
    while (r.next()) {
        const std::string f = r.current();
        if (f == "--help" || f == "-h") {
            std::fputs(kUsage, stdout);
            return 0;
        } else if (f == "--origin") {
            ray.origin = r.vec3Value();
            haveOrigin = true;
        } else if (f == "--dir") {
            ray.dir = r.vec3Value();
            haveDir = true;
        } else if (f == "--tmin") {
            ray.tMin = r.floatValue();
        } else if (f == "--tmax") {
            ray.tMax = r.floatValue();
        } else if (f == "--json") {
            json = true;
        } else if (f == "--sphere" || f == "--plane" || f == "--triangle") {
            if (kind != Kind::None) throw UsageError("give one primitive only");
            const std::string v = r.value();
            if (f == "--sphere") {
                prim = parseFloats(v, 4, f);
                kind = Kind::Sphere;
            } else if (f == "--triangle") {
                prim = parseFloats(v, 9, f);
                kind = Kind::Triangle;
            } else {
                const auto commas = std::count(v.begin(), v.end(), ',');
                prim = parseFloats(v, commas == 5 ? 6 : 4, f + " (nx,ny,nz,d or px,py,pz,nx,ny,nz)");
                kind = commas == 5 ? Kind::Plane6 : Kind::Plane4;
            }
        } else {
            throw UsageError("unknown argument '" + f + "'\n" + kUsage);
        }
    }
    if (!haveOrigin || !haveDir) throw UsageError(std::string("--origin and --dir are required\n") + kUsage);
    if (kind == Kind::None) throw UsageError(std::string("give --sphere, --plane or --triangle\n") + kUsage);

    if (json) {
        RayPrimitive primitive;
        primitive.kind = kind == Kind::Sphere   ? RayPrimitive::Kind::Sphere
                         : kind == Kind::Plane4 ? RayPrimitive::Kind::PlaneEquation
                         : kind == Kind::Plane6 ? RayPrimitive::Kind::PlanePoint
                                                : RayPrimitive::Kind::Triangle;
        std::copy(prim.begin(), prim.end(), primitive.values.begin());
        std::printf("%s\n", explainRayJson(ray, primitive).c_str());
        return 0;
    }
    std::printf("ray:        o = %s, d = %s, t in [%s, %s]\n", fmt(ray.origin).c_str(), fmt(ray.dir).c_str(),
                fmt(ray.tMin).c_str(), fmt(ray.tMax).c_str());
    if (kind == Kind::Sphere) {
        const SphereExplanation e = explainSphere(ray, {prim[0], prim[1], prim[2]}, prim[3]);
        std::printf("sphere:     centre C = %s, radius r = %s\n", fmt(e.center).c_str(), fmt(e.radius).c_str());
        std::printf("quadratic:  a t^2 + b t + c = 0 with a = d.d = %s, b = 2 d.(o - C) = %s, c = |o - C|^2 - r^2 = %s\n",
                    fmt(e.a).c_str(), fmt(e.b).c_str(), fmt(e.c).c_str());
        std::printf("discriminant b^2 - 4ac, computed as 4 (a r^2 - |(o - C) x d|^2) = %s%s\n", fmt(e.discriminant).c_str(), e.originInside ? " (origin inside: c < 0)" : "");
        if (e.realRoots)
            std::printf("roots:      q = -(b + sign(b) sqrt(disc)) / 2; t0 = %s, t1 = %s\n", fmt(e.t0).c_str(), fmt(e.t1).c_str());
        printVerdict(e);
    } else if (kind == Kind::Plane4 || kind == Kind::Plane6) {
        const PlaneExplanation e = kind == Kind::Plane4
                                       ? explainPlaneEquation(ray, {prim[0], prim[1], prim[2]}, prim[3])
                                       : explainPlane(ray, {prim[0], prim[1], prim[2]}, {prim[3], prim[4], prim[5]});
        std::printf("plane:      through %s, unit normal n = %s\n", fmt(e.planePoint).c_str(), fmt(e.planeNormal).c_str());
        std::printf("n.d = %s, n.(p - o) = %s\n", fmt(e.nDotD).c_str(), fmt(e.nDotOriginOffset).c_str());
        printVerdict(e);
    } else {
        const TriangleExplanation e = explainTriangle(ray, {prim[0], prim[1], prim[2]}, {prim[3], prim[4], prim[5]},
                                                      {prim[6], prim[7], prim[8]});
        std::printf("triangle:   p0 %s, p1 %s, p2 %s\n", fmt(e.p0).c_str(), fmt(e.p1).c_str(), fmt(e.p2).c_str());
        std::printf("Moller-Trumbore: e1 = p1 - p0 = %s, e2 = p2 - p0 = %s\n", fmt(e.e1).c_str(), fmt(e.e2).c_str());
        std::printf("            P = d x e2 = %s, det = e1.P = %s (%s)\n", fmt(e.pvec).c_str(), fmt(e.det).c_str(),
                    e.det > 0 ? "front side" : (e.det < 0 ? "back side" : "parallel"));
        std::printf("            T = o - p0 = %s, Q = T x e1 = %s\n", fmt(e.tvec).c_str(), fmt(e.qvec).c_str());
        if (e.det == 0)
            std::printf("barycentrics: none (det = 0: u = T.P/det and v = d.Q/det are undefined)\n");
        else
            std::printf("barycentrics: u = T.P/det = %s, v = d.Q/det = %s, 1-u-v = %s\n", fmt(e.u).c_str(), fmt(e.v).c_str(),
                        fmt(1.0 - e.u - e.v).c_str());
        printVerdict(e);
    }
    return 0;
}

const char* explainRayHelp() { return kUsage; }

}  // namespace prism::cli
