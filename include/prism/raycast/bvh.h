// prism/raycast/bvh.h -- a bounding volume hierarchy over triangles: binned-SAH build, flat
// storage, front-to-back traversal with early exit, closest-hit and any-hit queries.
//
// The contract with the caster above it is only build / intersect / occluded; the node layout
// (4-wide, SIMD box tests) is private to it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <span>
#include <vector>

#include "prism/math/ray.h"
#include "prism/util/simd.h"

namespace prism {

class ThreadPool;

namespace detail {
struct BvhKernels;
/// An allocator whose value-initialisation leaves trivial elements uninitialised (vector::resize
/// does not zero what the builder writes anyway, and the pool's threads touch the pages first).
template <typename T> struct DefaultInitAllocator : std::allocator<T> {
    template <typename U> struct rebind {
        using other = DefaultInitAllocator<U>;
    };
    DefaultInitAllocator() = default;
    template <typename U> DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}
    template <typename U> void construct(U* p) noexcept { ::new (static_cast<void*>(p)) U; }
    template <typename U, typename... A> void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(static_cast<A&&>(a)...);
    }
};
}  // namespace detail

/// The closest (or any) triangle a ray hit: t, the barycentric weights of p1 (u) and p2 (v),
/// and the triangle's index in the input of Bvh::build.
struct BvhHit {
    float t = 0, u = 0, v = 0;
    std::uint32_t prim = ~0u;
};

struct BvhBuildOptions {
    int bins = 32;        ///< SAH bins per axis
    int maxLeafSize = 8;  ///< a node with more triangles than this is always split (clamped to 1..15)
    /// The SAH's constants: a node visit, and a test of one packet of up to 4 triangles.
    float traversalCost = 1.0f, intersectionCost = 1.0f;
    /// The traversal kernels' instruction-set path (Auto: the CPU's best; one it lacks throws).
    /// Every path gives the same hits, bit for bit.
    SimdPath simd = SimdPath::Auto;
};

struct BvhStats {
    std::size_t nodes = 0, leaves = 0, triangles = 0;
    int maxDepth = 0;
    double sahCost = 0;  ///< expected cost per ray, in units of intersectionCost
    std::size_t bytes = 0;
};

class Bvh {
public:
    Bvh() = default;
    /// Builds over triangles given as 3 corners each (corners.size() = 3 n). Triangles with a
    /// non-finite corner are left out (no ray can hit them). Uses `pool` for every phase (the
    /// top levels' binning and partitioning, the subtrees, the 4-wide collapse, the packets);
    /// the result is the same, byte for byte, for any thread count. The largest temporaries
    /// (32-byte sort keys, the binary tree) are freed before the result is allocated: the peak
    /// is about the result's bytes plus 8 per triangle.
    static Bvh build(std::span<const Vec3> corners, ThreadPool& pool, const BvhBuildOptions& options = {});

    /// Closest hit with t in [ray.tMin, ray.tMax]; on a hit sets ray.tMax = hit.t and fills
    /// `hit`. Watertight (Woop et al.): a ray through a shared edge or vertex of a closed mesh
    /// always hits one of the triangles there. Invalid rays (validRay) never hit. Of equally near
    /// triangles, the one later in the input wins, whatever the tree (so a BVH over a range of
    /// the triangles agrees with one over all of them: sort-last ray casting).
    bool intersect(Ray& ray, BvhHit& hit) const;
    /// The closest hits of `count` (1 to 8) rays in one traversal: a packet of coherent rays
    /// (primary rays of neighbouring pixels) visits the nodes together and tests each box and
    /// triangle for all of them at once. Returns a bit per ray that hit; those rays and hits are
    /// set as intersect() sets them, with the same bits (same operations per ray; an equal t goes
    /// to the same triangle in either order). Rays whose directions differ in the sign of a
    /// component or in the dominant axis are cast one by one.
    unsigned intersect8(Ray* rays, BvhHit* hits, int count) const;
    /// Any hit with t in [ray.tMin, ray.tMax] (shadow rays): returns at the first one found.
    bool occluded(const Ray& ray) const;

    /// The SIMD path the queries run (resolved: never Auto), and a change of it (throws
    /// prism::Error for a path the build or the CPU lacks).
    SimdPath simdPath() const;
    void selectSimd(SimdPath path);

    bool empty() const { return nodes_.empty(); }
    std::size_t triangleCount() const { return triangleCount_; }
    Aabb bounds() const;
    BvhStats stats(const BvhBuildOptions& options = {}) const;

    /// The node layout, exposed for tests and statistics only. The binary SAH tree is collapsed
    /// into 4-wide nodes: each holds its children's boxes as structure-of-arrays rows (row 2k:
    /// the children's lower bounds on axis k, row 2k + 1 the upper ones), so one SIMD slab test
    /// checks all four. A child reference is kEmpty (an unused slot; its box is empty), an
    /// interior node's index, or a leaf: kLeafBit | first << kCountBits | count, its count
    /// triangles in the packets [first, first + ceil(count / 4)) of four. Node 0 is the root.
    struct alignas(64) Node {
        float bounds[6][4];
        std::uint32_t child[4];
    };
    static constexpr std::uint32_t kEmpty = 0xffffffffu;
    static constexpr std::uint32_t kLeafBit = 0x80000000u;
    static constexpr int kCountBits = 4;  ///< leaves hold at most 15 triangles
    /// Four triangles of a leaf, structure of arrays, for the SIMD intersection kernel:
    /// corner[3 c + k][lane] is coordinate k of corner c. A leaf's last packet may have unused
    /// lanes (their primIds are ~0u).
    struct alignas(16) Packet {
        float corner[9][4];
    };
    std::span<const Node> nodes() const { return nodes_; }
    /// The leaves' packets and their lanes' input triangle indices (~0u for an unused lane), in
    /// the order the leaf references give; for tests.
    std::span<const Packet> packets() const { return packets_; }
    std::span<const std::uint32_t> primIds() const { return primIds_; }

private:
    std::vector<Node, detail::DefaultInitAllocator<Node>> nodes_;
    std::vector<Packet, detail::DefaultInitAllocator<Packet>> packets_;  ///< leaf order, each leaf starting a packet
    std::vector<std::uint32_t, detail::DefaultInitAllocator<std::uint32_t>> primIds_;  ///< 4 per packet: lane -> input triangle index
    std::size_t triangleCount_ = 0;
    Aabb bounds_;
    const detail::BvhKernels* kernels_ = nullptr;  ///< the chosen path's (null: not built)
};

}  // namespace prism
