// prism/util/simd.h -- which instruction-set path the kernels run: scalar, AVX2 or AVX-512.
//
// Every kernel that has SIMD paths is written once over the lane types of src/simd/lanes.h and
// compiled once per path; the path is chosen when a renderer or a BVH is set up (the CPU's best
// by default, found once from CPUID) and every path gives the same bytes.
#pragma once

#include <cstdint>
#include <string_view>

namespace prism {

enum class SimdPath : std::uint8_t { Auto, Scalar, Avx2, Avx512 };

/// "scalar", "avx2", "avx512" ("auto" for Auto).
const char* simdPathName(SimdPath path);
/// Reads a PRISM_SIMD value: scalar (or 0), avx2, avx512, auto. Throws prism::Error naming the
/// accepted values otherwise.
SimdPath parseSimdPath(std::string_view text);
/// Whether this build has `path` compiled in and this CPU runs it (Auto and Scalar: always).
bool simdPathAvailable(SimdPath path);
/// The CPU's best compiled path (the answer of one CPUID query, made once).
SimdPath bestSimdPath();
/// Auto becomes bestSimdPath(); a path the build or the CPU lacks throws prism::Error (never a
/// silent fallback).
SimdPath resolveSimdPath(SimdPath requested);

}  // namespace prism
