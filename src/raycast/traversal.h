// What the BVH's traversal kernels take and give, shared by the path-independent code
// (bvh_traverse.cpp: the rays' set-up, the choice of path) and the kernels compiled once per SIMD
// path (kernels.h in kernels_scalar.cpp, kernels_avx2.cpp, kernels_avx512.cpp). Plain data only:
// nothing here is compiled differently per path.
#pragma once

#include <cstdint>
#include <limits>

#include "prism/raycast/bvh.h"
#include "prism/util/simd.h"

namespace prism::detail {

constexpr int kBvhStackSize = 256;  ///< traversal stack: <= 3 pushes per level, depth <= 48 + 32
constexpr float kBvhInf = std::numeric_limits<float>::infinity();
/// 1 + 2 gamma(3): widens a slab's far t so rounding never rejects a box the ray touches.
constexpr float kSlabWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

/// The tree as the kernels read it.
struct BvhArrays {
    const Bvh::Node* nodes;
    const Bvh::Packet* packets;
    const std::uint32_t* primIds;
};

/// One valid ray: origin, direction, [tMin, tMax]; and the watertight test's axes (kz the
/// dominant one; kx, ky swapped for a negative dir[kz], as WatertightRay).
struct RayIn {
    float o[3], d[3], tMin, tMax;
    int kx, ky, kz;
};
struct RayOut {
    float t, u, v;
    int slot;  ///< 4 packet + lane of the closest triangle, -1 for none
};

/// A packet's rays, lane i = ray i, and what they share: the direction signs (the box test's
/// near rows) and the watertight test's axes.
struct PacketIn {
    alignas(64) float o[3][16], d[3][16], tMin[16], tMax[16];
    int nearRow[3], farRow[3], kx, ky, kz;
    int count;
};
struct PacketOut {
    alignas(64) float t[16], u[16], v[16];
    alignas(64) std::int32_t slot[16];
};

/// One SIMD path's kernels.
struct BvhKernels {
    SimdPath path;
    RayOut (*intersect)(const BvhArrays&, const RayIn&);
    bool (*occluded)(const BvhArrays&, const RayIn&);
    /// Up to 8 rays in one traversal.
    void (*intersect8)(const BvhArrays&, const PacketIn&, PacketOut&);
};
/// Each path's table (kernels_<path>.cpp; the SIMD ones only in builds that compile them).
extern const BvhKernels kBvhKernelsScalar, kBvhKernelsAvx2, kBvhKernelsAvx512;
/// The table of a resolved path (not Auto).
const BvhKernels& bvhKernels(SimdPath path);

}  // namespace prism::detail
