// Framing a scene that brings no camera (prism/scene/framing.h).
#include "prism/scene/framing.h"

#include <algorithm>
#include <cmath>

#include "prism/math/transform.h"
#include "prism/util/error.h"

namespace prism {

Aabb meshAndSphereBounds(const Scene& scene) {
    Aabb box;
    for (const auto& inst : scene.meshes)
        if (inst.mesh)
            for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
    for (const auto& s : scene.spheres) {
        box.extend(s.center - Vec3(s.radius));
        box.extend(s.center + Vec3(s.radius));
    }
    return box;
}

Aabb sceneBounds(const Scene& scene) {
    Aabb box = meshAndSphereBounds(scene);
    for (const auto& pl : scene.planes)
        if (pl.halfSize > 0) {
            box.extend(pl.point - Vec3(pl.halfSize));
            box.extend(pl.point + Vec3(pl.halfSize));
        }
    return box;
}

namespace {
/// |a - b| in double: at coordinates near 1e30 the float sum of squares overflows to inf.
float distanceInDouble(const Vec3& a, const Vec3& b) { return float(distance(Vec3d(a), Vec3d(b))); }
float lengthInDouble(const Vec3& v) { return float(length(Vec3d(v))); }
}  // namespace

void frameBox(Camera& cam, const Aabb& box, const Vec3& direction, const std::optional<Vec3>& eye) {
    if (!(length(direction) > 0)) throw Error("frameBox: the direction must be non-zero");
    const Vec3 c = box.empty() ? Vec3(0, 0, 0) : box.center();
    // The diagonal's length in double: at coordinates near 1e30 its square overflows a float.
    const float diag = box.empty() ? 0.0f : lengthInDouble(box.diagonal());
    // A model of any size fills the view; only a single point (no extent) gets a radius chosen here.
    const float radius = box.empty() ? 1.0f : diag > 0 ? 0.5f * diag : 1e-6f;
    const float dist = radius / std::sin(radians(cam.fovy) * 0.5f) * 1.05f;
    cam.target = c;
    // Components of a zero direction axis stay exact (0 * dist is NaN for an infinite dist).
    const Vec3 n = normalize(direction);
    auto along = [&](float ci, float ni) { return ni == 0 ? ci : ci + ni * dist; };
    cam.eye = eye.value_or(Vec3(along(c.x, n.x), along(c.y, n.y), along(c.z, n.z)));
    // Keep "up" usable when looking straight down or up.
    if (length(cross(cam.up, normalize(direction))) < 1e-3f) cam.up = {0, 0, -1};
    const float toCentre = distanceInDouble(cam.eye, c);
    const float reach = toCentre + radius;
    cam.near = std::max(reach * 1e-3f, toCentre - radius * 1.5f);
    cam.far = reach * 1.5f;
}

Light defaultLight(const Camera& cam) {
    const auto frame = lookAtFrame(cam.eye, cam.target, cam.up);
    Light l;
    l.position = {normalize(frame.u * 0.5f + frame.v + frame.w), 0};
    return l;
}

void applyImportedCamera(Camera& cam, const ImportedCamera& c, const Aabb& box, const std::optional<float>& nearPlane) {
    cam.eye = transformPoint(c.world, Vec3(0, 0, 0));
    cam.target = cam.eye + normalize(transformVector(c.world, Vec3(0, 0, -1)));
    cam.up = normalize(transformVector(c.world, Vec3(0, 1, 0)));
    if (c.orthographic) cam.orthoHalfHeight = c.yHalfHeight;
    else cam.fovy = c.yfovDegrees;
    cam.near = nearPlane.value_or(c.znear > 0 ? c.znear : cam.near);
    const float reach = box.empty() ? 100.0f : distanceInDouble(cam.eye, box.center()) + lengthInDouble(box.diagonal());
    cam.far = c.zfar > cam.near ? c.zfar : std::max(reach * 1.5f, cam.near * 2);
}

std::vector<Light> importedLights(const std::vector<ImportedLight>& in) {
    float brightest = 0;
    for (const auto& l : in) brightest = std::max(brightest, l.intensity);
    std::vector<Light> out;
    for (const auto& l : in) {
        Light g;
        const Vec3 c = l.color * (brightest > 0 ? l.intensity / brightest : 1.0f);
        g.diffuse = g.specular = c;
        const Vec3 forward = normalize(transformVector(l.world, Vec3(0, 0, -1)));
        if (l.type == "directional") {
            g.position = {-forward, 0};
        } else {
            g.position = {transformPoint(l.world, Vec3(0, 0, 0)), 1};
            if (l.type == "spot") {
                g.spotDirection = forward;
                g.spotCutoff = std::clamp(l.outerConeDegrees, 0.0f, 90.0f);
            }
        }
        out.push_back(g);
    }
    return out;
}

}  // namespace prism
