// The BVH's queries: each ray's set-up (validity, the box test's rows, the watertight test's
// axes; what the packet's rays must share), then the chosen SIMD path's kernels
// (raycast/kernels.h, compiled once per path) do the traversal.
#include <algorithm>
#include <cmath>

#include "prism/raycast/bvh.h"
#include "prism/raycast/intersect.h"
#include "prism/util/error.h"
#include "raycast/traversal.h"

namespace prism {

namespace detail {

const BvhKernels& bvhKernels(SimdPath path) {
    switch (path) {
#if defined(PRISM_SIMD_X86_PATHS) && !defined(PRISM_NO_SIMD)
    case SimdPath::Avx2: return kBvhKernelsAvx2;
    case SimdPath::Avx512: return kBvhKernelsAvx512;
#endif
    case SimdPath::Scalar: return kBvhKernelsScalar;
    default: break;
    }
    throw Error(std::string("the BVH has no kernels for the SIMD path ") + simdPathName(path) + " in this build");
}

}  // namespace detail

namespace {

detail::RayIn rayIn(const Ray& ray) {
    detail::RayIn r;
    r.o[0] = ray.origin.x, r.o[1] = ray.origin.y, r.o[2] = ray.origin.z;
    r.d[0] = ray.dir.x, r.d[1] = ray.dir.y, r.d[2] = ray.dir.z;
    r.tMin = ray.tMin;
    r.tMax = ray.tMax;
    watertightAxes(ray.dir, r.kx, r.ky, r.kz);  // the shear itself is the kernel's
    return r;
}

}  // namespace

SimdPath Bvh::simdPath() const { return kernels_ ? kernels_->path : resolveSimdPath(SimdPath::Auto); }

void Bvh::selectSimd(SimdPath path) { kernels_ = &detail::bvhKernels(resolveSimdPath(path)); }

bool Bvh::intersect(Ray& ray, BvhHit& hit) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    const detail::RayOut out = kernels_->intersect({nodes_.data(), packets_.data(), primIds_.data()}, rayIn(ray));
    if (out.slot < 0) return false;
    ray.tMax = out.t;
    hit = {out.t, out.u, out.v, primIds_[std::size_t(out.slot)]};
    return true;
}

bool Bvh::occluded(const Ray& ray) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    return kernels_->occluded({nodes_.data(), packets_.data(), primIds_.data()}, rayIn(ray));
}

unsigned Bvh::intersect8(Ray* rays, BvhHit* hits, int count) const {
    count = std::clamp(count, 0, 8);
    if (nodes_.empty() || count == 0) return 0;
    // Lane i = ray i (unused lanes repeat ray 0 and are masked out). One traversal needs the
    // same direction signs (the box test's near rows) and the same dominant axis (the watertight
    // test's kz) for all rays; otherwise (or with an invalid ray) the rays are cast one by one.
    detail::PacketIn in;
    unsigned signs = 0;
    int kz = 0;
    bool coherent = true;
    for (int i = 0; i < 8 && coherent; ++i) {
        const Ray& r = rays[i < count ? i : 0];
        int kx, ky, k;
        watertightAxes(r.dir, kx, ky, k);
        const unsigned s = unsigned(std::signbit(r.dir.x)) | unsigned(std::signbit(r.dir.y)) << 1 |
                           unsigned(std::signbit(r.dir.z)) << 2;
        if (i == 0) signs = s, kz = k;
        coherent = validRay(r) && s == signs && k == kz;
        for (int a = 0; a < 3; ++a) in.o[a][i] = r.origin[a], in.d[a][i] = r.dir[a];
        in.tMin[i] = r.tMin, in.tMax[i] = r.tMax;
    }
    if (!coherent) {
        unsigned mask = 0;
        for (int i = 0; i < count; ++i)
            if (intersect(rays[i], hits[i])) mask |= 1u << i;
        return mask;
    }
    // The box test's rows: a negative direction (or -0, replaced by -1e-18) enters at the upper bound.
    for (int a = 0; a < 3; ++a) {
        const int neg = int(signs >> a & 1u);
        in.nearRow[a] = 2 * a + neg;
        in.farRow[a] = 2 * a + 1 - neg;
    }
    watertightAxes(rays[0].dir, in.kx, in.ky, in.kz);  // the same for every ray of the packet
    in.count = count;
    detail::PacketOut out;
    kernels_->intersect8({nodes_.data(), packets_.data(), primIds_.data()}, in, out);
    unsigned mask = 0;
    for (int i = 0; i < count; ++i) {
        if (out.slot[i] < 0) continue;
        rays[i].tMax = out.t[i];
        hits[i] = {out.t[i], out.u[i], out.v[i], primIds_[std::size_t(out.slot[i])]};
        mask |= 1u << i;
    }
    return mask;
}

}  // namespace prism
