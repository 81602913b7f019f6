#include "prism/scene/tessellate.h"

#include <cmath>
#include <utility>

#include "prism/geometry/primitives.h"
#include "prism/geometry/tangents.h"

namespace prism {

namespace {
/// The rotation taking +y onto the unit vector n.
Mat4 rotateYOnto(const Vec3& n) {
    const Vec3 y(0, 1, 0);
    const float c = std::clamp(dot(y, n), -1.0f, 1.0f);
    if (c > 1.0f - 1e-7f) return Mat4();
    if (c < -1.0f + 1e-7f) return rotate(180.0f, Vec3(1, 0, 0));
    return rotate(degrees(std::acos(c)), cross(y, n));
}
/// Whether material `index` of the scene has a normal or bump map (the tessellated mesh then
/// carries MikkTSpace tangents, as a loaded mesh does).
bool perturbs(const Scene& scene, int index) {
    return index >= 0 && std::size_t(index) < scene.materials.size() && scene.materials[std::size_t(index)].perturbsNormal();
}
}  // namespace

std::vector<MeshInstance> tessellateAnalytic(const Scene& scene) {
    std::vector<MeshInstance> out;
    for (const Sphere& s : scene.spheres) {
        MeshInstance inst;
        Mesh m = uvSphere(1.0f, s.slices, s.stacks);
        if (perturbs(scene, s.material)) computeTangents(m);
        inst.mesh = std::make_shared<Mesh>(std::move(m));
        inst.model = translate(s.center) * prism::scale(Vec3(s.radius));
        inst.material = s.material;
        inst.shade = s.shade;
        out.push_back(inst);
    }
    for (const Plane& p : scene.planes) {
        const float len = length(p.normal);
        if (!(len > 0)) continue;
        float half = p.halfSize;
        if (!(half > 0)) half = 2.0f * (scene.camera.far + distance(scene.camera.eye, p.point));
        MeshInstance inst;
        Mesh m = plane(half, 1.0f, p.halfSize > 0 ? 8 : 64);
        // An infinite plane repeats its texture once per unit length, as the ray caster's does:
        // uv = the point's coordinates along +x and -z (planeFrame's tangent and bitangent).
        if (!(p.halfSize > 0))
            for (std::size_t v = 0; v < m.positions.size(); ++v) m.uvs[v] = {m.positions[v].x, -m.positions[v].z};
        if (perturbs(scene, p.material)) computeTangents(m);
        inst.mesh = std::make_shared<Mesh>(std::move(m));
        inst.model = translate(p.point) * rotateYOnto(p.normal / len);
        inst.material = p.material;
        inst.shade = p.shade;
        out.push_back(inst);
    }
    return out;
}

}  // namespace prism
