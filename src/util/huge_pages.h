// src/util/huge_pages.h -- large buffers backed by transparent huge pages. Private to src/.
#pragma once

#include <cstddef>
#include <cstdint>

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#endif

namespace prism {

/// Asks the kernel to back the 2 MiB-aligned part of [p, p + bytes) with transparent huge pages
/// (madvise MADV_HUGEPAGE), to be called before the buffer is first written: one page fault per
/// 2 MiB instead of one per 4 KiB (on the 2-core build machine, a virtual machine, a 4 KiB fault
/// costs about 5 us: 24 MiB written for the first time took 126 ms, 16-31 ms advised; see
/// docs/PERFORMANCE.md, "Loading"). Only whole 2 MiB blocks inside the buffer; a no-op where there is no
/// madvise or the kernel refuses.
inline void adviseHugePages(const void* p, std::size_t bytes) {
#if defined(__linux__) && !defined(__EMSCRIPTEN__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
    if (p == nullptr || bytes < kHuge) return;
    const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
    if (end > begin) (void)::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}

/// v.reserve(n), the new storage advised as above (before anything is written to it).
template <class Vector>
void reserveAdvised(Vector& v, std::size_t n) {
    if (n <= v.capacity()) return;
    v.reserve(n);
    adviseHugePages(v.data(), n * sizeof(typename Vector::value_type));
}

/// v.resize(n) (value-initialized), new storage advised first: the zeroing then faults in 2 MiB
/// pages. For planes and buffers that are written whole, each frame or each call.
template <class Vector>
void resizeAdvised(Vector& v, std::size_t n) {
    reserveAdvised(v, n);
    v.resize(n);
}

/// v.assign(n, value), new storage advised first.
template <class Vector, class T>
void assignAdvised(Vector& v, std::size_t n, const T& value) {
    reserveAdvised(v, n);
    v.assign(n, value);
}

}  // namespace prism
