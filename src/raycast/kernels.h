// The BVH's traversals, written once over the lane types and compiled once per SIMD path
// (kernels_scalar.cpp, kernels_avx2.cpp, kernels_avx512.cpp include this header and nothing
// else of the renderer's code): single-ray closest hit and any hit (4 lanes: a wide node's
// children, a packet's triangles) and packets of rays (a lane per ray). Only plain data crosses
// in and out (raycast/traversal.h), so the path units share no inline code with the rest of the
// library that could be compiled with the wrong instruction set.
#pragma once

#include "raycast/traverse_packet.h"
#include "raycast/traverse_single.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

inline void intersect8(const BvhArrays& bvh, const PacketIn& in, PacketOut& out) { intersectPacket<8>(bvh, in, out); }

/// This path's table.
constexpr detail::BvhKernels kernels(SimdPath path) { return {path, &intersect1, &occluded1, &intersect8}; }

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
