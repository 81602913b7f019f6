// The BVH's traversal kernels (raycast/kernels.h) compiled for the scalar path (no intrinsics: any
// target, and the only path of a PRISM_SIMD=OFF build).
#include <string_view>

#define PRISM_LANES_FORCE_SCALAR 1  // the scalar path even in a build with -march flags

#include "raycast/kernels.h"

static_assert(std::string_view(prism::simd::kPathName) == "scalar", "kernels_scalar.cpp compiled without its instruction-set flags");

namespace prism::detail {
const BvhKernels kBvhKernelsScalar = raykernels::kernels(SimdPath::Scalar);
}  // namespace prism::detail
