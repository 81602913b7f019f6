// The BVH's traversal kernels (raycast/kernels.h) compiled for the avx512 path (this file has its
// own instruction-set flags in CMakeLists.txt and is compiled only in x86-64 builds with PRISM_SIMD).
#include <string_view>

#include "raycast/kernels.h"

static_assert(std::string_view(prism::simd::kPathName) == "avx512", "kernels_avx512.cpp compiled without its instruction-set flags");

namespace prism::detail {
const BvhKernels kBvhKernelsAvx512 = raykernels::kernels(SimdPath::Avx512);
}  // namespace prism::detail
