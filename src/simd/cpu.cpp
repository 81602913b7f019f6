// The one CPU check: which of the compiled SIMD paths this processor (and its operating system)
// runs, from CPUID and XGETBV, asked once.
#include "prism/util/simd.h"

#include <string>

#include "prism/util/error.h"

#if defined(__x86_64__) && !defined(PRISM_NO_SIMD) && (defined(__GNUC__) || defined(__clang__))
#define PRISM_SIMD_X86 1
#include <cpuid.h>
#endif

namespace prism {

namespace {

#if defined(PRISM_SIMD_X86)
/// The register state the OS saves (XCR0): bits 1-2 SSE and AVX, 5-7 the AVX-512 masks and
/// upper halves.
std::uint64_t xcr0() {
    std::uint32_t lo = 0, hi = 0;
    __asm__ volatile("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return (std::uint64_t(hi) << 32) | lo;
}

SimdPath detect() {
    unsigned a = 0, b = 0, c = 0, d = 0;
    if (!__get_cpuid(1, &a, &b, &c, &d)) return SimdPath::Scalar;
    const bool fma = c & (1u << 12), osxsave = c & (1u << 27), avx = c & (1u << 28);
    if (!(osxsave && avx && fma)) return SimdPath::Scalar;
    const std::uint64_t state = xcr0();
    if ((state & 0x6) != 0x6) return SimdPath::Scalar;
    if (!__get_cpuid_count(7, 0, &a, &b, &c, &d)) return SimdPath::Scalar;
    const bool avx2 = b & (1u << 5);
    if (!avx2) return SimdPath::Scalar;
    const bool f = b & (1u << 16), dq = b & (1u << 17), bw = b & (1u << 30), vl = b & (1u << 31);
    if (f && dq && bw && vl && (state & 0xe0) == 0xe0) return SimdPath::Avx512;
    return SimdPath::Avx2;
}
#else
SimdPath detect() { return SimdPath::Scalar; }
#endif

int rank(SimdPath p) { return p == SimdPath::Avx512 ? 2 : p == SimdPath::Avx2 ? 1 : 0; }

}  // namespace

const char* simdPathName(SimdPath path) {
    switch (path) {
    case SimdPath::Auto: return "auto";
    case SimdPath::Scalar: return "scalar";
    case SimdPath::Avx2: return "avx2";
    case SimdPath::Avx512: return "avx512";
    }
    return "?";
}

SimdPath parseSimdPath(std::string_view text) {
    if (text == "scalar" || text == "0") return SimdPath::Scalar;
    if (text == "avx2") return SimdPath::Avx2;
    if (text == "avx512") return SimdPath::Avx512;
    if (text == "auto" || text.empty()) return SimdPath::Auto;
    throw Error("PRISM_SIMD: '" + std::string(text) + "' is not a SIMD path (scalar or 0, avx2, avx512, auto)");
}

SimdPath bestSimdPath() {
    static const SimdPath best = detect();
    return best;
}

bool simdPathAvailable(SimdPath path) {
    return path == SimdPath::Auto || rank(path) <= rank(bestSimdPath());
}

SimdPath resolveSimdPath(SimdPath requested) {
    if (requested == SimdPath::Auto) return bestSimdPath();
    if (!simdPathAvailable(requested)) {
#if defined(PRISM_SIMD_X86)
        throw Error(std::string("SIMD path ") + simdPathName(requested) + " requested, but this CPU does not have it (its best: " +
                    simdPathName(bestSimdPath()) + ")");
#else
        throw Error(std::string("SIMD path ") + simdPathName(requested) +
                    " requested, but this build has the scalar path only (PRISM_SIMD=OFF or not x86-64)");
#endif
    }
    return requested;
}

}  // namespace prism
