// What the BVH's traversals share (traverse_single.h, traverse_packet.h): the kernels' input and
// output (raycast/traversal.h), the node and leaf encodings, the cull limit. Compiled once per
// SIMD path, as they are (kernels.h).
#pragma once

#include <cstdint>

#include "raycast/ray_kernels.h"
#include "raycast/traversal.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

using detail::BvhArrays;
using detail::PacketIn;
using detail::PacketOut;
using detail::RayIn;
using detail::RayOut;
constexpr std::uint32_t kLeafBit = Bvh::kLeafBit;
constexpr int kCountBits = Bvh::kCountBits;
constexpr std::uint32_t kCountMask = (1u << kCountBits) - 1;
constexpr int kStackSize = detail::kBvhStackSize;

inline int lowestBit(unsigned m) { return __builtin_ctz(m); }

/// The limit boxes are culled against once a hit at tMax is known: a little beyond it (2^-16
/// relative), so a box holding a triangle at exactly tMax is still opened although its entry
/// distance and the triangle's t are rounded differently. Ties between triangles then never
/// depend on the order the boxes are visited in (what keeps packets = single rays).
template <int N> inline Float<N> cullLimit(Float<N> t) { return t + simd::abs(t) * Float<N>(0x1p-16f); }

/// The lanes in use in packet j (0-based) of a leaf of `count` triangles.
inline unsigned laneMask(std::uint32_t count, std::uint32_t j) {
    const std::uint32_t left = count - 4 * j;
    return left >= 4 ? 0xfu : (1u << left) - 1;
}

/// The corners of a packet's 4 triangles on the axes kx, ky, kz (watertight's order).
inline void packetCorners(const Bvh::Packet& p, int kx, int ky, int kz, Float<4> (&c)[9]) {
    for (int k = 0; k < 3; ++k) {
        c[3 * k] = Float<4>::load(p.corner[3 * k + kx]);
        c[3 * k + 1] = Float<4>::load(p.corner[3 * k + ky]);
        c[3 * k + 2] = Float<4>::load(p.corner[3 * k + kz]);
    }
}

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
