// What the BVH's build phases share (bvh.cpp: phases 1 and 2, the binary SAH tree and the
// leaves' packets; bvh_collapse.cpp: phase 3, the 4-wide tree): the binary nodes, the leaves'
// packet spans, and uninitialised storage.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <type_traits>
#include <vector>

#if defined(__unix__)
#include <sys/mman.h>
#endif

#include "prism/raycast/bvh.h"

namespace prism {

class ThreadPool;

namespace bvhbuild {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr std::uint32_t kLeafBit = Bvh::kLeafBit;
constexpr int kCountBits = Bvh::kCountBits;
constexpr std::uint32_t kCountMask = (1u << kCountBits) - 1;

/// Storage whose elements are left uninitialised (T trivially copyable): its pages are first
/// touched by whoever fills them, on the pool's threads, and nothing is zeroed first. Large
/// arrays are mapped from the system directly (POSIX), so freeing one always returns its pages:
/// with malloc, a freed block of up to 32 MiB may stay in the heap (glibc raises its mmap
/// threshold after the first such free) and add to the peak of the next build.
template <typename T> class RawArray {
public:
    explicit RawArray(std::size_t n) : bytes_(std::max<std::size_t>(1, n * sizeof(T))) {
        static_assert(std::is_trivially_copyable_v<T> && alignof(T) <= 64);
#if defined(__unix__)
        if (bytes_ >= kMapBytes) {
            void* m = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
            if (m == MAP_FAILED) throw std::bad_alloc();
            p_ = static_cast<T*>(m);
            return;
        }
#endif
        p_ = static_cast<T*>(::operator new(bytes_, std::align_val_t(64)));
    }
    ~RawArray() { reset(); }
    RawArray(const RawArray&) = delete;
    RawArray& operator=(const RawArray&) = delete;
    T* data() { return p_; }
    T& operator[](std::size_t i) { return p_[i]; }
    void reset() {
        if (!p_) return;
#if defined(__unix__)
        if (bytes_ >= kMapBytes) {
            munmap(p_, bytes_);
            p_ = nullptr;
            return;
        }
#endif
        ::operator delete(p_, std::align_val_t(64));
        p_ = nullptr;
    }

private:
    static constexpr std::size_t kMapBytes = std::size_t(1) << 20;
    std::size_t bytes_;
    T* p_ = nullptr;
};

/// A binary node of the build: interior nodes (count 0) have their children at index and
/// index + 1; leaves hold refs [index, index + count).
struct Node2 {
    Vec3 lo;
    std::uint32_t index;
    Vec3 hi;
    std::uint32_t count;
};

/// A leaf of the wide tree: its refs [begin, begin + count) fill packets from `packet` on.
struct LeafSpan {
    std::uint32_t begin, count, packet;
};

using WideNodes = std::vector<Bvh::Node, detail::DefaultInitAllocator<Bvh::Node>>;

/// Phase 3's result besides the nodes: the leaves' packet spans, in groups that can be filled in
/// parallel (the top's, then one per collapsed unit), and the number of packets.
struct CollapsedTree {
    std::vector<std::vector<LeafSpan>> leaves;
    std::uint32_t packets = 0;
};

/// Phase 3: the binary tree `bin` (nodes [0, topCount) from the top phase; subtreeOf: the
/// subtree whose root a top node is, else ~0u; subtree i's other nodes at [base[i], base[i] +
/// used[i])) collapsed into 4-wide nodes, laid out depth first, into `wide`. The units below the
/// top are collapsed in parallel by `pool`; the nodes are the same, bit for bit, as a serial
/// collapse from the root.
CollapsedTree collapse(const Node2* bin, std::uint32_t topCount, const std::vector<std::uint32_t>& subtreeOf,
                       const std::vector<std::uint32_t>& base, const std::vector<std::uint32_t>& used, ThreadPool& pool,
                       WideNodes& wide);

}  // namespace bvhbuild
}  // namespace prism
