// Test-only: Intel Embree 3 behind a small interface, the reference for the BVH's hits.
#pragma once

#include <cstdint>
#include <span>

#include "prism/math/ray.h"
#include "prism/raycast/bvh.h"

namespace prism::test {

/// Whether this build has Embree (PRISM_HAVE_EMBREE); the tests skip themselves without it.
bool haveEmbree();

/// One Embree triangle-mesh scene. Triangle ids are the order of `indices` (3 per triangle).
class EmbreeMesh {
public:
    EmbreeMesh(std::span<const Vec3> positions, std::span<const std::uint32_t> indices, int threads);
    ~EmbreeMesh();
    EmbreeMesh(const EmbreeMesh&) = delete;
    EmbreeMesh& operator=(const EmbreeMesh&) = delete;

    /// rtcIntersect1: the closest hit in [tMin, tMax].
    bool intersect(const Ray& ray, BvhHit& hit) const;
    /// rtcIntersect8 over rays[0..n) (n <= 8); hit[i].prim = ~0u for misses.
    void intersect8(const Ray* rays, int n, BvhHit* hits) const;
    /// rtcOccluded1.
    bool occluded(const Ray& ray) const;
    double buildSeconds() const { return buildSeconds_; }

private:
    void* device_ = nullptr;
    void* scene_ = nullptr;
    double buildSeconds_ = 0;
};

}  // namespace prism::test
