// prism/raycast/accel.h -- everything a ray can hit in a Scene: the mesh instances flattened
// into one world-space BVH, plus the analytic spheres and planes, intersected exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "prism/raycast/bvh.h"
#include "prism/raycast/intersect.h"
#include "prism/scene/scene.h"

namespace prism {

enum class HitKind : std::uint8_t { None, Triangle, Sphere, Plane };

/// The nearest hit of a ray in a scene: what was hit and where on it.
struct Hit {
    float t = 0;
    float u = 0, v = 0;  ///< triangles: barycentric weights of the triangle's 2nd and 3rd corners
    HitKind kind = HitKind::None;
    std::uint32_t instance = 0;  ///< Triangle: index into Scene::meshes
    std::uint32_t prim = 0;      ///< Triangle: triangle of that mesh; Sphere/Plane: index into the list
};

/// The surface at a hit, ready for shading.
struct SurfacePoint {
    Vec3 point;
    Vec3 geometricNormal;  ///< unit, the primitive's own orientation
    Vec3 shadingNormal;    ///< unit, interpolated vertex normals (world space) or geometric
    Vec2 uv;
    const Material* material = nullptr;
    bool hasColor = false;  ///< per-vertex colour present: it replaces ambient and diffuse
    Vec3 color;
    /// Only for a material with a normal or bump map (Material::perturbsNormal): the world
    /// tangent along +s with its handedness in w (a mesh's interpolated tangents, or its
    /// triangle's own where it has none; the analytic primitives' exact ones) and the
    /// surface's dP/ds, dP/dt (a triangle's, or the primitive's exact derivatives).
    Vec4 tangent{0, 0, 0, 0};
    Vec3 dpds{0, 0, 0}, dpdt{0, 0, 0};
};

/// The BVH options a renderer with `settings` builds with: its SIMD path (settings.simd false:
/// scalar; else settings.simdPath).
inline BvhBuildOptions bvhOptionsFor(const RenderSettings& settings) {
    BvhBuildOptions o;
    o.simd = settings.simd ? settings.simdPath : SimdPath::Scalar;
    return o;
}

class SceneAccel {
public:
    /// Flattens every mesh instance into world space (the model matrix applied to each vertex)
    /// and builds one BVH over all triangles. The scene must outlive this object.
    SceneAccel(const Scene& scene, ThreadPool& pool, const BvhBuildOptions& options = {});

    /// Nearest hit among triangles, spheres and planes in [ray.tMin, ray.tMax]; shortens the ray.
    bool intersect(Ray& ray, Hit& hit) const;
    /// intersect() on `count` (1 to 8) rays, the triangles in one BVH packet traversal
    /// (Bvh::intersect8): a bit per ray that hit; rays and hits as intersect() leaves them.
    unsigned intersect8(Ray* rays, Hit* hits, int count) const;
    /// Whether anything lies on the ray within [tMin, tMax].
    bool occluded(const Ray& ray) const;
    /// Position, normals, uv and material of a hit returned by intersect() for `ray`.
    SurfacePoint surface(const Ray& ray, const Hit& hit) const;

    const Bvh& bvh() const { return bvh_; }
    const Scene& scene() const { return scene_; }
    /// Triangles in the BVH input (all instances, flattened).
    std::size_t triangleCount() const { return instanceOf_.size(); }

private:
    const Material& materialFor(std::uint32_t instance, std::uint32_t tri) const;
    /// The spheres and planes after the triangles: `found` says whether `hit` holds a triangle.
    bool intersectAnalytic(Ray& ray, Hit& hit, bool found) const;

    const Scene& scene_;
    Bvh bvh_;
    std::vector<std::uint32_t> firstTriangle_;  ///< per instance: its first global triangle id
    std::vector<std::uint32_t> instanceOf_;     ///< global triangle id -> instance
    std::vector<Mat3> normalMatrices_;          ///< per instance
};

}  // namespace prism
