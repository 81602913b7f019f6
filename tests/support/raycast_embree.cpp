#include "support/raycast_embree.h"

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>

#ifdef PRISM_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace prism::test {

#ifdef PRISM_HAVE_EMBREE
bool haveEmbree() { return true; }

EmbreeMesh::EmbreeMesh(std::span<const Vec3> positions, std::span<const std::uint32_t> indices, int threads) {
    const std::string config = "threads=" + std::to_string(threads);
    RTCDevice device = rtcNewDevice(config.c_str());
    if (!device) throw std::runtime_error("rtcNewDevice failed");
    device_ = device;
    RTCScene scene = rtcNewScene(device);
    scene_ = scene;
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    // rtcSetNewGeometryBuffer pads the buffer as Embree's 16-byte vertex loads need.
    auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                           3 * sizeof(float), positions.size()));
    for (std::size_t i = 0; i < positions.size(); ++i) {
        vb[3 * i] = positions[i].x;
        vb[3 * i + 1] = positions[i].y;
        vb[3 * i + 2] = positions[i].z;
    }
    auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                              3 * sizeof(unsigned), indices.size() / 3));
    std::memcpy(ib, indices.data(), indices.size() * sizeof(unsigned));
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
    const auto t0 = std::chrono::steady_clock::now();
    rtcCommitScene(scene);
    buildSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

EmbreeMesh::~EmbreeMesh() {
    rtcReleaseScene(static_cast<RTCScene>(scene_));
    rtcReleaseDevice(static_cast<RTCDevice>(device_));
}

bool EmbreeMesh::intersect(const Ray& ray, BvhHit& hit) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray.org_x = ray.origin.x;
    rh.ray.org_y = ray.origin.y;
    rh.ray.org_z = ray.origin.z;
    rh.ray.dir_x = ray.dir.x;
    rh.ray.dir_y = ray.dir.y;
    rh.ray.dir_z = ray.dir.z;
    rh.ray.tnear = ray.tMin;
    rh.ray.tfar = ray.tMax;
    rh.ray.mask = ~0u;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(static_cast<RTCScene>(scene_), &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return false;
    hit = {rh.ray.tfar, rh.hit.u, rh.hit.v, rh.hit.primID};
    return true;
}

void EmbreeMesh::intersect8(const Ray* rays, int n, BvhHit* hits) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    alignas(32) int valid[8];
    alignas(32) RTCRayHit8 rh{};
    for (int i = 0; i < 8; ++i) {
        valid[i] = i < n ? -1 : 0;
        const Ray& r = rays[i < n ? i : 0];
        rh.ray.org_x[i] = r.origin.x;
        rh.ray.org_y[i] = r.origin.y;
        rh.ray.org_z[i] = r.origin.z;
        rh.ray.dir_x[i] = r.dir.x;
        rh.ray.dir_y[i] = r.dir.y;
        rh.ray.dir_z[i] = r.dir.z;
        rh.ray.tnear[i] = r.tMin;
        rh.ray.tfar[i] = r.tMax;
        rh.ray.mask[i] = ~0u;
        rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, static_cast<RTCScene>(scene_), &context, &rh);
    for (int i = 0; i < n; ++i)
        hits[i] = rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID ? BvhHit{0, 0, 0, ~0u}
                                                               : BvhHit{rh.ray.tfar[i], rh.hit.u[i], rh.hit.v[i], rh.hit.primID[i]};
}

bool EmbreeMesh::occluded(const Ray& ray) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay r{};
    r.org_x = ray.origin.x;
    r.org_y = ray.origin.y;
    r.org_z = ray.origin.z;
    r.dir_x = ray.dir.x;
    r.dir_y = ray.dir.y;
    r.dir_z = ray.dir.z;
    r.tnear = ray.tMin;
    r.tfar = ray.tMax;
    r.mask = ~0u;
    rtcOccluded1(static_cast<RTCScene>(scene_), &context, &r);
    return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}
#else
bool haveEmbree() { return false; }
EmbreeMesh::EmbreeMesh(std::span<const Vec3>, std::span<const std::uint32_t>, int) {
    throw std::runtime_error("built without Embree");
}
EmbreeMesh::~EmbreeMesh() = default;
bool EmbreeMesh::intersect(const Ray&, BvhHit&) const { return false; }
void EmbreeMesh::intersect8(const Ray*, int, BvhHit*) const {}
bool EmbreeMesh::occluded(const Ray&) const { return false; }
#endif

}  // namespace prism::test
