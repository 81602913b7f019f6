// The scene seen by rays: flattened mesh instances in one BVH, analytic spheres and planes.
#include "prism/raycast/accel.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "prism/geometry/tangents.h"
#include "prism/raycast/intersect.h"
#include "prism/util/error.h"

namespace prism {

namespace {
const Material kDefaultMaterial{};

const Material& pick(const std::vector<Material>& list, long index) {
    return index >= 0 && std::size_t(index) < list.size() ? list[std::size_t(index)] : kDefaultMaterial;
}
}  // namespace

SceneAccel::SceneAccel(const Scene& scene, ThreadPool& pool, const BvhBuildOptions& options) : scene_(scene) {
    std::size_t total = 0;
    for (const MeshInstance& inst : scene.meshes) total += inst.mesh ? inst.mesh->triangleCount() : 0;
    std::vector<Vec3> corners;
    corners.reserve(total * 3);
    instanceOf_.reserve(total);
    std::vector<Vec3> world;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshInstance& inst = scene.meshes[i];
        firstTriangle_.push_back(std::uint32_t(instanceOf_.size()));
        normalMatrices_.push_back(inst.mesh ? normalMatrix(inst.model) : Mat3());
        if (!inst.mesh) continue;
        const Mesh& m = *inst.mesh;
        // Each vertex is transformed once, so triangles sharing it share its exact bits
        // (what keeps the watertight test watertight across instances' shared edges).
        world.resize(m.positions.size());
        for (std::size_t v = 0; v < m.positions.size(); ++v) world[v] = transformPoint(inst.model, m.positions[v]);
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t idx = m.indices[3 * t + std::size_t(k)];
                if (idx >= world.size())
                    throw Error("mesh instance " + std::to_string(i) + ": triangle " + std::to_string(t) +
                                " uses vertex " + std::to_string(idx) + " of " + std::to_string(world.size()));
                corners.push_back(world[idx]);
            }
            instanceOf_.push_back(std::uint32_t(i));
        }
    }
    bvh_ = Bvh::build(corners, pool, options);
}

bool SceneAccel::intersect(Ray& ray, Hit& hit) const {
    if (!validRay(ray)) return false;
    bool found = false;
    BvhHit bh;
    if (bvh_.intersect(ray, bh)) {
        const std::uint32_t inst = instanceOf_[bh.prim];
        hit = {bh.t, bh.u, bh.v, HitKind::Triangle, inst, bh.prim - firstTriangle_[inst]};
        found = true;
    }
    return intersectAnalytic(ray, hit, found);
}

unsigned SceneAccel::intersect8(Ray* rays, Hit* hits, int count) const {
    count = std::clamp(count, 0, 8);
    BvhHit bh[8];
    const unsigned triangles = bvh_.intersect8(rays, bh, count);
    unsigned mask = 0;
    for (int i = 0; i < count; ++i) {
        if (!validRay(rays[i])) continue;
        const bool tri = triangles & (1u << i);
        if (tri) {
            const std::uint32_t inst = instanceOf_[bh[i].prim];
            hits[i] = {bh[i].t, bh[i].u, bh[i].v, HitKind::Triangle, inst, bh[i].prim - firstTriangle_[inst]};
        }
        if (intersectAnalytic(rays[i], hits[i], tri)) mask |= 1u << i;
    }
    return mask;
}

bool SceneAccel::intersectAnalytic(Ray& ray, Hit& hit, bool found) const {
    for (std::size_t i = 0; i < scene_.spheres.size(); ++i) {
        const Sphere& s = scene_.spheres[i];
        if (const auto h = intersectSphere(ray, s.center, s.radius)) {
            ray.tMax = h->t;
            hit = {h->t, h->uv.x, h->uv.y, HitKind::Sphere, 0, std::uint32_t(i)};
            found = true;
        }
    }
    for (std::size_t i = 0; i < scene_.planes.size(); ++i) {
        const Plane& p = scene_.planes[i];
        const auto h = p.halfSize > 0 ? intersectSquare(ray, p.point, p.normal, p.halfSize)
                                      : intersectPlane(ray, p.point, p.normal);
        if (h) {
            ray.tMax = h->t;
            hit = {h->t, h->uv.x, h->uv.y, HitKind::Plane, 0, std::uint32_t(i)};
            found = true;
        }
    }
    return found;
}

bool SceneAccel::occluded(const Ray& ray) const {
    if (!validRay(ray)) return false;
    for (const Sphere& s : scene_.spheres)
        if (intersectSphere(ray, s.center, s.radius)) return true;
    for (const Plane& p : scene_.planes)
        if (p.halfSize > 0 ? intersectSquare(ray, p.point, p.normal, p.halfSize).has_value()
                           : intersectPlane(ray, p.point, p.normal).has_value())
            return true;
    return bvh_.occluded(ray);
}

const Material& SceneAccel::materialFor(std::uint32_t instance, std::uint32_t tri) const {
    const MeshInstance& inst = scene_.meshes[instance];
    const Mesh& m = *inst.mesh;
    if (!m.materials.empty()) return pick(m.materials, tri < m.materialIds.size() ? m.materialIds[tri] : 0);
    return pick(scene_.materials, inst.material);
}

namespace {
constexpr float kPiF = 3.14159265358979f;

/// The unit tangent along dP/ds and the handedness that makes w cross(n, t) point along dP/dt
/// (orthogonalTo(n), +1 where dP/ds vanishes: a pole).
Vec4 frameTangent(const Vec3& n, const Vec3& dpds, const Vec3& dpdt) {
    const float l = length(dpds);
    const Vec3 t = l > 0.0f ? dpds / l : orthogonalTo(n);
    return Vec4(t, dot(cross(n, t), dpdt) < 0.0f ? -1.0f : 1.0f);
}
}  // namespace

SurfacePoint SceneAccel::surface(const Ray& ray, const Hit& hit) const {
    SurfacePoint sp;
    switch (hit.kind) {
    case HitKind::Triangle: {
        const MeshInstance& inst = scene_.meshes[hit.instance];
        const Mesh& m = *inst.mesh;
        const std::uint32_t i0 = m.indices[3 * std::size_t(hit.prim)];
        const std::uint32_t i1 = m.indices[3 * std::size_t(hit.prim) + 1];
        const std::uint32_t i2 = m.indices[3 * std::size_t(hit.prim) + 2];
        const float w0 = 1.0f - hit.u - hit.v;
        const Vec3 p0 = transformPoint(inst.model, m.positions[i0]);
        const Vec3 p1 = transformPoint(inst.model, m.positions[i1]);
        const Vec3 p2 = transformPoint(inst.model, m.positions[i2]);
        sp.point = p0 * w0 + p1 * hit.u + p2 * hit.v;
        const Vec3 ng = cross(p1 - p0, p2 - p0);
        const float ngl = length(ng);
        sp.geometricNormal = ngl > 0.0f ? ng / ngl : -normalize(ray.dir);
        sp.shadingNormal = sp.geometricNormal;
        if (!m.normals.empty()) {
            const Vec3 n = normalMatrices_[hit.instance] * (m.normals[i0] * w0 + m.normals[i1] * hit.u + m.normals[i2] * hit.v);
            const float nl = length(n);
            if (nl > 0.0f && std::isfinite(nl)) sp.shadingNormal = n / nl;
        }
        sp.uv = m.uvs.empty() ? Vec2(hit.u, hit.v) : m.uvs[i0] * w0 + m.uvs[i1] * hit.u + m.uvs[i2] * hit.v;
        if (!m.colors.empty()) {
            sp.hasColor = true;
            sp.color = m.colors[i0] * w0 + m.colors[i1] * hit.u + m.colors[i2] * hit.v;
        }
        sp.material = &materialFor(hit.instance, hit.prim);
        if (sp.material->perturbsNormal() && !m.uvs.empty()) {
            const TriangleTangent f = triangleTangent(p0, p1, p2, m.uvs[i0], m.uvs[i1], m.uvs[i2]);
            sp.dpds = f.dpds;
            sp.dpdt = f.dpdt;
            if (m.tangents.size() == m.positions.size()) {
                // The vertex tangents interpolated, by the model matrix (handedness flipped by a mirror).
                const Mat3 tm = inst.model.upper3x3();
                const Vec4 t = m.tangents[i0] * w0 + m.tangents[i1] * hit.u + m.tangents[i2] * hit.v;
                sp.tangent = Vec4(tm * t.xyz(), (m.tangents[i0].w < 0.0f ? -1.0f : 1.0f) * (determinant(tm) < 0.0f ? -1.0f : 1.0f));
            } else {
                sp.tangent = Vec4(f.tangent, f.orientation < 0.0f ? -1.0f : 1.0f);
            }
        }
        break;
    }
    case HitKind::Sphere: {
        const Sphere& s = scene_.spheres[hit.prim];
        const Vec3 p = ray.at(hit.t);
        const Vec3 n = normalize(p - s.center);
        sp.point = s.center + n * s.radius;
        sp.geometricNormal = sp.shadingNormal = n;
        sp.uv = Vec2(hit.u, hit.v);
        sp.material = &pick(scene_.materials, s.material);
        if (sp.material->perturbsNormal()) {
            // The exact derivatives of the spherical mapping s = (pi + atan2(x, z)) / 2 pi,
            // t = 1 - acos(y) / pi of the unit normal (x, y, z).
            const float sinPhi = std::sqrt(n.x * n.x + n.z * n.z);
            sp.dpds = Vec3(n.z, 0.0f, -n.x) * (2.0f * kPiF * s.radius);
            if (sinPhi > 0.0f)
                sp.dpdt = Vec3(-n.y * n.x / sinPhi, sinPhi, -n.y * n.z / sinPhi) * (kPiF * s.radius);
            sp.tangent = frameTangent(n, sp.dpds, sp.dpdt);
        }
        break;
    }
    case HitKind::Plane: {
        const Plane& p = scene_.planes[hit.prim];
        sp.point = ray.at(hit.t);
        sp.geometricNormal = sp.shadingNormal = normalize(p.normal);
        sp.uv = Vec2(hit.u, hit.v);
        sp.material = &pick(scene_.materials, p.material);
        if (sp.material->perturbsNormal()) {
            // (s, t) along planeFrame's axes: lengths, or a square's [0, 1] over its side.
            const PlaneFrame f = planeFrame(p.normal);
            const float side = p.halfSize > 0 ? 2.0f * p.halfSize : 1.0f;
            sp.dpds = f.tangent * side;
            sp.dpdt = f.bitangent * side;
            sp.tangent = frameTangent(sp.geometricNormal, sp.dpds, sp.dpdt);
        }
        break;
    }
    case HitKind::None:
        sp.material = &kDefaultMaterial;
        break;
    }
    return sp;
}

}  // namespace prism
