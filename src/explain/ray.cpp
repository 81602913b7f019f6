#include "prism/explain/ray.h"

#include <nlohmann/json.hpp>

#include "prism/raycast/explain.h"

namespace prism {

namespace {

nlohmann::json rayVec3Json(const Vec3& v) { return nlohmann::json::array({v.x, v.y, v.z}); }

void rayVerdictJson(nlohmann::json& j, const RayVerdict& v) {
    j["valid_ray"] = v.validRay;
    j["hit"] = v.hit;
    if (v.hit) {
        j["t"] = v.t;
        j["point"] = rayVec3Json(v.point);
        j["normal"] = rayVec3Json(v.normal);
    }
    j["reason"] = v.reason;
}

}  // namespace

std::string explainRayJson(const Ray& ray, const RayPrimitive& primitive, int indent) {
    const auto& p = primitive.values;
    nlohmann::json j;
    j["ray"] = {{"origin", rayVec3Json(ray.origin)}, {"dir", rayVec3Json(ray.dir)}, {"tmin", ray.tMin}, {"tmax", ray.tMax}};
    switch (primitive.kind) {
    case RayPrimitive::Kind::Sphere: {
        const SphereExplanation e = explainSphere(ray, {p[0], p[1], p[2]}, p[3]);
        j["primitive"] = {{"type", "sphere"}, {"center", rayVec3Json(e.center)}, {"radius", e.radius}};
        j["a"] = e.a;
        j["b"] = e.b;
        j["c"] = e.c;
        j["discriminant"] = e.discriminant;
        j["real_roots"] = e.realRoots;
        if (e.realRoots) j["roots"] = {e.t0, e.t1};
        j["origin_inside"] = e.originInside;
        rayVerdictJson(j, e);
        break;
    }
    case RayPrimitive::Kind::PlaneEquation:
    case RayPrimitive::Kind::PlanePoint: {
        const PlaneExplanation e = primitive.kind == RayPrimitive::Kind::PlaneEquation
                                       ? explainPlaneEquation(ray, {p[0], p[1], p[2]}, p[3])
                                       : explainPlane(ray, {p[0], p[1], p[2]}, {p[3], p[4], p[5]});
        j["primitive"] = {{"type", "plane"}, {"point", rayVec3Json(e.planePoint)}, {"normal", rayVec3Json(e.planeNormal)}};
        j["n_dot_d"] = e.nDotD;
        j["n_dot_p_minus_o"] = e.nDotOriginOffset;
        rayVerdictJson(j, e);
        break;
    }
    case RayPrimitive::Kind::Triangle: {
        const TriangleExplanation e = explainTriangle(ray, {p[0], p[1], p[2]}, {p[3], p[4], p[5]}, {p[6], p[7], p[8]});
        j["primitive"] = {{"type", "triangle"}, {"p0", rayVec3Json(e.p0)}, {"p1", rayVec3Json(e.p1)}, {"p2", rayVec3Json(e.p2)}};
        j["e1"] = rayVec3Json(e.e1);
        j["e2"] = rayVec3Json(e.e2);
        j["p"] = rayVec3Json(e.pvec);
        j["q"] = rayVec3Json(e.qvec);
        j["det"] = e.det;
        j["u"] = e.det == 0 ? nlohmann::json(nullptr) : nlohmann::json(e.u);
        j["v"] = e.det == 0 ? nlohmann::json(nullptr) : nlohmann::json(e.v);
        j["front_facing"] = e.frontFacing;
        j["watertight_hit"] = e.watertightHit;
        rayVerdictJson(j, e);
        break;
    }
    }
    return j.dump(indent);
}

}  // namespace prism
