// The BVH's build: binned SAH (parallel, deterministic), collapsed into 4-wide nodes. The
// concepts have a file each: the build here, the collapse in bvh_collapse.cpp, the queries in
// bvh_traverse.cpp (the rays' set-up and the choice of SIMD path), the single-ray and packet
// traversals in traverse_single.h and traverse_packet.h (compiled once per path, kernels.h).
//
// Build, in three phases:
//  1. Top: nodes with more than subtreeGrain(n) triangles (8192 for large meshes, 1/16 of a
//     small one) are split level by level. A node of more than kBigNode refs is binned and
//     partitioned by the pool in fixed chunks (ParallelPartition: the same order of refs as
//     std::partition); the smaller ones are split one task each. Node indices are given in
//     queue order after each level.
//  2. Subtrees: every remaining node is a task; tasks run in parallel, each writing its nodes
//     into its own range of one array.
//  3. Collapse (bvh_collapse.cpp): the binary tree becomes a 4-wide one, the parts below the top
//     collapsed in parallel. Then the leaves' packets.
// Neither the chunking nor the task list depends on the thread count, and bin bounds are min/max
// (exact in any order), so the tree is bit-identical for any number of threads (and the same as
// a serial build's).
//
// Memory: the refs are 32 bytes per triangle and are freed (keeping 4-byte indices) before the
// wide nodes and packets are allocated; arrays that are completely written are not zeroed
// first, and their pages are first touched by the threads that fill them.
#include "prism/raycast/bvh.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <new>
#include <type_traits>

#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "raycast/bvh_build.h"

namespace prism {

using namespace bvhbuild;

namespace {

constexpr int kMaxBins = 64;
/// Top-phase nodes are larger than subtreeGrain(n): 1/16 of the triangles, within
/// [kMinGrain, kSubtreeGrain], so a small mesh still makes a few subtrees for the threads. Any
/// grain of at least 4 kMaxBins gives the same tree: a node splits with the same bins in
/// either phase (buildSubtree's min(bins, max(8, n / 4)) is `bins` for n >= 4 bins).
constexpr std::uint32_t kSubtreeGrain = 8192, kMinGrain = 512;
static_assert(kMinGrain >= 4 * kMaxBins);
inline std::uint32_t subtreeGrain(std::uint32_t n) { return std::clamp(n / 16, kMinGrain, kSubtreeGrain); }
constexpr std::uint32_t kBinChunk = 32768;     ///< triangles per parallel binning chunk
constexpr std::uint32_t kBigNode = 2 * kBinChunk;  ///< top-phase nodes binned and partitioned in parallel chunks
constexpr int kMaxDepth = 48;                  ///< below this, splits fall back to the median



/// Four floats in one SSE/NEON register (GCC/Clang vector extension): the builder's boxes.
typedef float F4 __attribute__((vector_size(16)));
inline F4 min4(F4 a, F4 b) { return a < b ? a : b; }
inline F4 max4(F4 a, F4 b) { return a > b ? a : b; }
constexpr float kBig = std::numeric_limits<float>::infinity();

/// A triangle's box and input index, what the builder sorts: 32 bytes, as Embree's PrimRef.
/// Lanes x, y, z of lo and hi are the box; lane 3 of lo holds the index as the bits of a float
/// (index + 2^23: a positive normal float, so the vector arithmetic on lane 3 never meets a
/// denormal or a NaN), lane 3 of hi is 0. Only lanes 0-2 of any result are ever read.
constexpr std::uint32_t kIdBias = 0x00800000u;
// (memcpy rather than std::bit_cast: the libc++ of the WebAssembly build, web/, lacks it.)
inline std::uint32_t bitsOf(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, sizeof u);
    return u;
}
inline float floatOfBits(std::uint32_t u) {
    float f;
    std::memcpy(&f, &u, sizeof f);
    return f;
}
struct alignas(16) PrimRef {
    F4 lo, hi;
    std::uint32_t id() const { return bitsOf(lo[3]) - kIdBias; }
    F4 centroid2() const { return lo + hi; }  // twice the box centre: saves a multiply
};
static_assert(sizeof(PrimRef) == 32);
PrimRef makeRef(F4 lo, F4 hi, std::uint32_t id) {
    lo[3] = floatOfBits(id + kIdBias);
    hi[3] = 0.0f;
    return {lo, hi};
}

/// A box in registers, empty by default.
struct Box4 {
    F4 lo{kBig, kBig, kBig, kBig}, hi{-kBig, -kBig, -kBig, -kBig};
    void extend(F4 p) { lo = min4(lo, p); hi = max4(hi, p); }
    void extend(F4 l, F4 h) { lo = min4(lo, l); hi = max4(hi, h); }
    void extend(const Box4& b) { extend(b.lo, b.hi); }
    Aabb aabb() const { return Aabb{{lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}}; }
    float area() const {
        const F4 d = hi - lo;
        return lo[0] > hi[0] ? 0.0f : 2.0f * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
    }
};
F4 toF4(const Vec3& v) { return F4{v.x, v.y, v.z, 0.0f}; }

struct Bin {
    Box4 box;  // union of the triangles' boxes
    std::uint32_t count = 0;
};
struct Bins {
    std::array<std::array<Bin, kMaxBins>, 3> axis;
};

/// Where a node's triangles go: bin index along each axis from the doubled centroid.
struct Binner {
    Vec3 lo, scale;
    int n;
    Binner(const Aabb& cbox, int bins) : lo(cbox.lo), n(bins) {
        const Vec3 ext = cbox.diagonal();
        for (int k = 0; k < 3; ++k) scale[k] = ext[k] > 0.0f ? float(bins) * 0.99999f / ext[k] : 0.0f;
    }
    int bin(F4 c2, int k) const { return std::clamp(int((c2[k] - lo[k]) * scale[k]), 0, n - 1); }
};

typedef std::int32_t I4 __attribute__((vector_size(16)));

void binRange(const PrimRef* refs, std::size_t count, const Binner& b, Bins& out) {
    // The three axes' bin indices at once: Binner::bin's operations per lane (a truncating
    // conversion, then the clamp), so the bins are the same.
    const F4 lo = toF4(b.lo), scale = toF4(b.scale);
    const I4 zero{0, 0, 0, 0}, last = (b.n - 1) + I4{};
    for (std::size_t i = 0; i < count; ++i) {
        const PrimRef& r = refs[i];
        I4 bin = __builtin_convertvector((r.centroid2() - lo) * scale, I4);
        bin = bin < zero ? zero : bin;
        bin = bin > last ? last : bin;
        for (int k = 0; k < 3; ++k) {
            Bin& target = out.axis[k][std::size_t(bin[k])];
            target.box.extend(r.lo, r.hi);
            ++target.count;
        }
    }
}

void resetBins(Bins& bins, int n) {
    for (auto& axis : bins.axis) std::fill(axis.begin(), axis.begin() + n, Bin{});
}

void mergeBins(Bins& into, const Bins& from, int n) {
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < n; ++i) {
            into.axis[k][i].box.extend(from.axis[k][i].box);
            into.axis[k][i].count += from.axis[k][i].count;
        }
}

/// A node under construction: a range of refs, its box and the box of its doubled centroids.
struct Task {
    std::uint32_t begin, end;
    std::uint32_t node;  // where its Node goes (global index in phase 1, local in phase 2)
    int depth;
    Aabb box, cbox;
    std::uint32_t size() const { return end - begin; }
};

struct Split {
    bool leaf = true;
    std::uint32_t mid = 0;
    Aabb leftBox, leftCbox, rightBox, rightCbox;
};

/// Leaves are tested four triangles at a time, so the SAH counts packets of four, as Embree's
/// builders count blocks: a leaf of 1 to 4 triangles costs the same.
inline float blocks(std::uint32_t n) { return float((n + 3) / 4); }

/// What to do with a node: a leaf, a SAH split before bin `bin` on `axis`, or (no usable SAH
/// split) a split at the median.
struct Choice {
    enum Kind { Leaf, Sah, Median } kind = Leaf;
    int axis = -1, bin = 0;
};

/// Chooses the cheapest binned SAH split of `task` (or a leaf). `bins` holds the task's bins
/// (computed by the caller, serially or in parallel).
Choice chooseSplit(const Task& task, const Bins& bins, const Binner& binner, const BvhBuildOptions& opt) {
    const std::uint32_t n = task.size();
    const int nb = binner.n;
    float bestCost = kInf;
    int bestAxis = -1, bestBin = 0;
    if (task.depth < kMaxDepth) {
        for (int k = 0; k < 3; ++k) {
            if (binner.scale[k] == 0.0f) continue;
            const auto& ab = bins.axis[k];
            // Sweep from the right: the area and count of bins [i, nb).
            std::array<float, kMaxBins> rightCost{};
            Box4 acc;
            std::uint32_t cnt = 0;
            for (int i = nb - 1; i > 0; --i) {
                acc.extend(ab[i].box);
                cnt += ab[i].count;
                rightCost[i] = acc.area() * blocks(cnt);
            }
            // Sweep from the left, evaluating the split before bin i.
            acc = Box4();
            cnt = 0;
            for (int i = 1; i < nb; ++i) {
                acc.extend(ab[i - 1].box);
                cnt += ab[i - 1].count;
                if (cnt == 0 || cnt == n) continue;
                const float cost = acc.area() * blocks(cnt) + rightCost[i];
                if (cost < bestCost) {
                    bestCost = cost;
                    bestAxis = k;
                    bestBin = i;
                }
            }
        }
    }
    const float area = task.box.surfaceArea();
    const float splitCost = bestAxis >= 0 && area > 0.0f
                                ? opt.traversalCost + opt.intersectionCost * bestCost / area
                                : kInf;
    const float leafCost = opt.intersectionCost * blocks(n);
    Choice c;
    if (n == 1 || (n <= std::uint32_t(opt.maxLeafSize) && leafCost <= splitCost)) return c;
    c.kind = bestAxis >= 0 ? Choice::Sah : Choice::Median;
    c.axis = bestAxis;
    c.bin = bestBin;
    return c;
}

/// Whether a ref goes left in a SAH split.
struct GoesLeft {
    const Binner& binner;
    int axis, bin;
    bool operator()(const PrimRef& r) const { return binner.bin(r.centroid2(), axis) < bin; }
};

/// The boxes and centroid boxes of a split's two halves.
struct HalfBoxes {
    Box4 box[2], cbox[2];
    void add(int side, const PrimRef& r) {
        box[side].extend(r.lo, r.hi);
        cbox[side].extend(r.centroid2());
    }
    void merge(const HalfBoxes& o) {
        for (int s = 0; s < 2; ++s) box[s].extend(o.box[s]), cbox[s].extend(o.cbox[s]);
    }
    void into(Split& s) const {
        s.leftBox = box[0].aabb();
        s.rightBox = box[1].aabb();
        s.leftCbox = cbox[0].aabb();
        s.rightCbox = cbox[1].aabb();
    }
};

/// Partitions `task`'s refs as `c` says (not a leaf), on this thread.
Split partitionSerial(PrimRef* refs, const Task& task, const Choice& c, const Binner& binner) {
    PrimRef* first = refs + task.begin;
    PrimRef* last = refs + task.end;
    Split s;
    s.leaf = false;
    if (c.kind == Choice::Sah) {
        PrimRef* mid = std::partition(first, last, GoesLeft{binner, c.axis, c.bin});
        s.mid = std::uint32_t(mid - refs);
    } else {
        // No usable SAH split (identical centroids, or too deep): split at the median along
        // the longest centroid axis.
        const int axis = task.cbox.longestAxis();
        s.mid = task.begin + task.size() / 2;
        std::nth_element(first, refs + s.mid, last, [&](const PrimRef& a, const PrimRef& b) {
            const float ca = a.centroid2()[axis], cb = b.centroid2()[axis];
            return ca < cb || (ca == cb && a.id() < b.id());
        });
    }
    // The halves' boxes and centroid boxes, in one pass.
    HalfBoxes hb;
    for (std::uint32_t i = task.begin; i < task.end; ++i) hb.add(i < s.mid ? 0 : 1, refs[i]);
    hb.into(s);
    return s;
}

/// A SAH split of a large node, partitioned by the pool in fixed chunks of kBinChunk refs, into
/// exactly the order std::partition gives (so the tree does not depend on the node's size
/// threshold or on the thread count). std::partition swaps, from both ends inwards, the i-th
/// ref of the right side found in the left part [begin, mid) (counting up) with the i-th ref of
/// the left side found in the right part [mid, end) (counting down). So: (1) count each
/// chunk's left refs (and their boxes), which gives mid; (2) number the misplaced refs of
/// both parts by chunk; (3) swap them pair by pair, in blocks of ranks, in parallel: no two
/// blocks touch the same ref.
struct ParallelPartition {
    struct Chunk {
        std::uint32_t begin, end;
        std::uint32_t left = 0;                  // refs going left
        std::uint32_t misRight = 0, misLeft = 0;  // right refs before mid, left refs from mid on
        std::uint32_t rankRight = 0, rankLeft = 0;  // rank of the chunk's first of each (left refs: from the end)
        HalfBoxes boxes;
    };
    const Task* task = nullptr;
    GoesLeft goesLeft;
    std::vector<Chunk> chunks;
    std::uint32_t mid = 0, misplaced = 0;

    ParallelPartition(const Task& t, const Binner& binner, const Choice& c) : task(&t), goesLeft{binner, c.axis, c.bin} {
        for (std::uint32_t b = t.begin; b < t.end; b += kBinChunk) chunks.push_back({b, std::min(t.end, b + kBinChunk)});
    }
    /// Pass 1 over chunk `c`.
    void count(const PrimRef* refs, std::size_t c) {
        Chunk& ch = chunks[c];
        for (std::uint32_t i = ch.begin; i < ch.end; ++i) {
            const bool l = goesLeft(refs[i]);
            ch.left += l;
            ch.boxes.add(l ? 0 : 1, refs[i]);
        }
    }
    /// After pass 1, on one thread: mid, each chunk's misplaced refs and their ranks.
    void number(const PrimRef* refs) {
        mid = task->begin;
        for (const Chunk& ch : chunks) mid += ch.left;
        for (Chunk& ch : chunks) {
            if (ch.end <= mid) {
                ch.misRight = (ch.end - ch.begin) - ch.left;
            } else if (ch.begin >= mid) {
                ch.misLeft = ch.left;
            } else {
                std::uint32_t leftBelow = 0;
                for (std::uint32_t i = ch.begin; i < mid; ++i) leftBelow += goesLeft(refs[i]);
                ch.misRight = (mid - ch.begin) - leftBelow;
                ch.misLeft = ch.left - leftBelow;
            }
        }
        std::uint32_t r = 0;
        for (Chunk& ch : chunks) ch.rankRight = r, r += ch.misRight;
        misplaced = r;
        std::uint32_t l = 0;
        for (std::size_t c = chunks.size(); c-- > 0;) chunks[c].rankLeft = l, l += chunks[c].misLeft;
        PRISM_CHECK(l == r);
        starts.resize(blocks());
    }
    std::uint32_t blocks() const { return (misplaced + kBinChunk - 1) / kBinChunk; }
    /// Where block j's pairs start: the right ref of rank j kBinChunk before mid, and the left
    /// ref of that rank from mid on. Found for every block before any swaps (a swap changes
    /// which side the refs it moves are on).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> starts;
    void locate(const PrimRef* refs, std::uint32_t j) {
        const std::uint32_t r0 = j * kBinChunk;
        std::size_t c = 0;
        while (chunks[c].rankRight + chunks[c].misRight <= r0) ++c;
        std::uint32_t lo = chunks[c].begin;
        for (std::uint32_t skip = r0 - chunks[c].rankRight;; ++lo)
            if (!goesLeft(refs[lo]) && skip-- == 0) break;
        c = chunks.size() - 1;
        while (chunks[c].rankLeft + chunks[c].misLeft <= r0) --c;
        std::uint32_t hi = chunks[c].end - 1;
        for (std::uint32_t skip = r0 - chunks[c].rankLeft;; --hi)
            if (goesLeft(refs[hi]) && skip-- == 0) break;
        starts[j] = {lo, hi};
    }
    /// Pass 2: swaps the pairs of ranks [j kBinChunk, (j + 1) kBinChunk).
    void swapBlock(PrimRef* refs, std::uint32_t j) const {
        const std::uint32_t r1 = std::min(misplaced, (j + 1) * kBinChunk);
        auto [lo, hi] = starts[j];
        for (std::uint32_t r = j * kBinChunk;;) {
            std::swap(refs[lo], refs[hi]);
            if (++r == r1) break;
            do ++lo; while (goesLeft(refs[lo]));
            do --hi; while (!goesLeft(refs[hi]));
        }
    }
    Split result() const {
        HalfBoxes hb;
        for (const Chunk& ch : chunks) hb.merge(ch.boxes);
        Split s;
        s.leaf = false;
        s.mid = mid;
        hb.into(s);
        return s;
    }
};

Node2 makeLeaf(const Task& t) { return {t.box.lo, t.begin, t.box.hi, t.size()}; }
Node2 makeInterior(const Aabb& box, std::uint32_t children) { return {box.lo, children, box.hi, 0}; }

/// The most nodes below the root of a subtree of n triangles (a leaf per triangle).
inline std::uint32_t subtreeSlots(std::uint32_t n) { return 2 * n - 2; }

/// Phase 2: builds the subtree of `root` serially: the root's node at nodes[root.node], the
/// others in adjacent pairs from nodes[base] on (at most subtreeSlots(root.size()) of them).
/// Returns how many it wrote there.
std::uint32_t buildSubtree(PrimRef* refs, const Task& root, const BvhBuildOptions& opt, Node2* nodes, std::uint32_t base,
                           std::vector<Task>& stack) {
    stack.assign(1, root);
    std::uint32_t next = base;
    Bins bins;
    while (!stack.empty()) {
        const Task t = stack.back();
        stack.pop_back();
        // Fewer bins for small nodes: the sweep costs O(bins), the binning O(n).
        const Binner binner(t.cbox, std::min(opt.bins, std::max(8, int(t.size() / 4))));
        resetBins(bins, binner.n);
        binRange(refs + t.begin, t.size(), binner, bins);
        const Choice c = chooseSplit(t, bins, binner, opt);
        if (c.kind == Choice::Leaf) {
            nodes[t.node] = makeLeaf(t);
            continue;
        }
        const Split s = partitionSerial(refs, t, c, binner);
        const std::uint32_t child = next;
        next += 2;
        nodes[t.node] = makeInterior(t.box, child);
        // Right first so the left subtree is laid out next to its parent (depth first).
        stack.push_back({s.mid, t.end, child + 1, t.depth + 1, s.rightBox, s.rightCbox});
        stack.push_back({t.begin, s.mid, child, t.depth + 1, s.leftBox, s.leftCbox});
    }
    return next - base;
}

}  // namespace

Bvh Bvh::build(std::span<const Vec3> corners, ThreadPool& pool, const BvhBuildOptions& options) {
    PRISM_CHECK(corners.size() % 3 == 0);
    BvhBuildOptions opt = options;
    opt.bins = std::clamp(opt.bins, 2, kMaxBins);
    opt.maxLeafSize = std::clamp(opt.maxLeafSize, 1, (1 << kCountBits) - 1);
    Bvh bvh;
    bvh.selectSimd(opt.simd);  // first: a path this CPU lacks is an error before any work
    const std::size_t triCount = corners.size() / 3;
    PRISM_CHECK(triCount < (std::size_t(1) << (31 - kCountBits)));  // leaf refs: 27 bits of index
    if (triCount == 0) return bvh;

    // Triangle references in parallel chunks (the chunks' threads touch the pages first; nothing
    // is zeroed before); non-finite triangles are marked (lane 3 of lo all zero bits), then dropped.
    RawArray<PrimRef> refs(triCount);
    const int refChunks = int((triCount + kBinChunk - 1) / kBinChunk);
    const auto chunkCount = static_cast<std::size_t>(refChunks);
    std::vector<Box4> chunkBox(chunkCount), chunkCbox(chunkCount);
    std::vector<char> chunkBad(chunkCount, 0);
    pool.parallelFor(refChunks, [&](int c, int) {
        const std::size_t b = std::size_t(c) * kBinChunk, e = std::min(triCount, b + kBinChunk);
        for (std::size_t i = b; i < e; ++i) {
            const Vec3& p0 = corners[3 * i];
            const Vec3& p1 = corners[3 * i + 1];
            const Vec3& p2 = corners[3 * i + 2];
            if (!isFinite(p0) || !isFinite(p1) || !isFinite(p2)) {
                refs[i].lo = F4{0.0f, 0.0f, 0.0f, 0.0f};
                chunkBad[std::size_t(c)] = 1;
                continue;
            }
            PrimRef& r = refs[i];
            r = makeRef(toF4(min(p0, min(p1, p2))), toF4(max(p0, max(p1, p2))), std::uint32_t(i));
            chunkBox[std::size_t(c)].extend(r.lo, r.hi);
            chunkCbox[std::size_t(c)].extend(r.centroid2());
        }
    });
    Box4 rootBox, rootCbox;
    for (int c = 0; c < refChunks; ++c) {
        rootBox.extend(chunkBox[std::size_t(c)]);
        rootCbox.extend(chunkCbox[std::size_t(c)]);
    }
    std::uint32_t n = std::uint32_t(triCount);
    if (std::find(chunkBad.begin(), chunkBad.end(), 1) != chunkBad.end()) {
        n = 0;
        for (std::size_t i = 0; i < triCount; ++i)
            if (bitsOf(refs[i].lo[3]) != 0) refs[n++] = refs[i];
    }
    if (n == 0) return bvh;

    // Phase 1: the top of the tree, breadth first, one level at a time. A node of more than
    // kBigNode refs is binned and partitioned by the pool in fixed chunks (the same bins and
    // the same order of refs as on one thread); the others of more than the grain are split
    // in parallel, one task each. Node indices are given in queue order after each level: the
    // layout does not depend on which task finished first.
    const std::uint32_t grain = subtreeGrain(n);
    std::vector<Node2> top(2);  // the root and the padding node
    std::vector<Task> level{{0, n, 0, 0, rootBox.aabb(), rootCbox.aabb()}};
    std::vector<Task> subtrees, next;
    std::vector<Split> splits;
    struct BinItem {
        std::uint32_t q, begin, end;
    };
    std::vector<BinItem> binItems;
    std::vector<Bins> chunkBins;
    std::vector<std::size_t> medium;
    std::vector<ParallelPartition> parts;
    std::vector<std::size_t> partOf;
    while (!level.empty()) {
        splits.assign(level.size(), Split{});
        std::vector<Binner> binners;
        binners.reserve(level.size());
        binItems.clear();
        medium.clear();
        for (std::size_t q = 0; q < level.size(); ++q) {
            const Task& t = level[q];
            binners.emplace_back(t.cbox, opt.bins);
            if (t.size() <= grain) continue;
            if (t.size() <= kBigNode) {
                medium.push_back(q);
                continue;
            }
            for (std::uint32_t b = t.begin; b < t.end; b += kBinChunk)
                binItems.push_back({std::uint32_t(q), b, std::min(t.end, b + kBinChunk)});
        }
        // The medium nodes whole, and the big nodes' binning chunks.
        chunkBins.assign(binItems.size(), Bins{});
        pool.parallelFor(int(medium.size() + binItems.size()), [&](int w, int) {
            if (std::size_t(w) < medium.size()) {
                const std::size_t q = medium[std::size_t(w)];
                const Task& t = level[q];
                Bins bins;
                binRange(refs.data() + t.begin, t.size(), binners[q], bins);
                const Choice c = chooseSplit(t, bins, binners[q], opt);
                if (c.kind != Choice::Leaf) splits[q] = partitionSerial(refs.data(), t, c, binners[q]);
                return;
            }
            const std::size_t i = std::size_t(w) - medium.size();
            const BinItem& it = binItems[i];
            binRange(refs.data() + it.begin, it.end - it.begin, binners[it.q], chunkBins[i]);
        });
        // The big nodes' splits: bins merged in chunk order, then partitioned in parallel.
        parts.clear();
        partOf.clear();
        for (std::size_t i = 0; i < binItems.size();) {
            const std::size_t q = binItems[i].q;
            const std::size_t first = i;
            for (++i; i < binItems.size() && binItems[i].q == q; ++i) mergeBins(chunkBins[first], chunkBins[i], opt.bins);
            const Choice c = chooseSplit(level[q], chunkBins[first], binners[q], opt);
            if (c.kind == Choice::Median) splits[q] = partitionSerial(refs.data(), level[q], c, binners[q]);
            if (c.kind == Choice::Sah) {
                parts.emplace_back(level[q], binners[q], c);
                partOf.push_back(q);
            }
        }
        if (!parts.empty()) {
            std::vector<std::pair<std::uint32_t, std::uint32_t>> work;  // (part, chunk or block)
            for (std::size_t p = 0; p < parts.size(); ++p)
                for (std::size_t c = 0; c < parts[p].chunks.size(); ++c) work.emplace_back(std::uint32_t(p), std::uint32_t(c));
            pool.parallelFor(int(work.size()), [&](int w, int) {
                parts[work[std::size_t(w)].first].count(refs.data(), work[std::size_t(w)].second);
            });
            work.clear();
            for (std::size_t p = 0; p < parts.size(); ++p) {
                parts[p].number(refs.data());
                for (std::uint32_t j = 0; j < parts[p].blocks(); ++j) work.emplace_back(std::uint32_t(p), j);
            }
            pool.parallelFor(int(work.size()), [&](int w, int) {
                parts[work[std::size_t(w)].first].locate(refs.data(), work[std::size_t(w)].second);
            });
            pool.parallelFor(int(work.size()), [&](int w, int) {
                parts[work[std::size_t(w)].first].swapBlock(refs.data(), work[std::size_t(w)].second);
            });
            for (std::size_t p = 0; p < parts.size(); ++p) splits[partOf[p]] = parts[p].result();
        }
        next.clear();
        for (std::size_t q = 0; q < level.size(); ++q) {
            const Task& t = level[q];
            const Split& s = splits[q];
            if (t.size() <= grain) {
                subtrees.push_back(t);
                continue;
            }
            if (s.leaf) {
                top[t.node] = makeLeaf(t);
                continue;
            }
            const auto child = std::uint32_t(top.size());
            top.resize(top.size() + 2);
            top[t.node] = makeInterior(t.box, child);
            next.push_back({t.begin, s.mid, child, t.depth + 1, s.leftBox, s.leftCbox});
            next.push_back({s.mid, t.end, child + 1, t.depth + 1, s.rightBox, s.rightCbox});
        }
        level.swap(next);
    }

    // Phase 2: the subtrees, in parallel, each into its own range of the node array after the
    // top's (of its most nodes: even, so sibling pairs stay in one cache line). Only the nodes
    // written are touched: the rest of each range is never resident.
    std::vector<std::uint32_t> base(subtrees.size()), used(subtrees.size());
    std::size_t slots = top.size();
    for (std::size_t i = 0; i < subtrees.size(); ++i) {
        base[i] = std::uint32_t(slots);
        slots += subtreeSlots(subtrees[i].size());
    }
    RawArray<Node2> bin(slots);
    std::copy(top.begin(), top.end(), bin.data());
    std::vector<std::vector<Task>> stacks(std::size_t(pool.size()));
    pool.parallelFor(int(subtrees.size()), [&](int i, int thread) {
        const std::size_t s = std::size_t(i);
        used[s] = buildSubtree(refs.data(), subtrees[s], opt, bin.data(), base[s], stacks[std::size_t(thread)]);
    });
    const auto topCount = std::uint32_t(top.size());
    std::vector<Node2>().swap(top);
    std::vector<std::uint32_t> subtreeOf(topCount, ~0u);
    for (std::size_t i = 0; i < subtrees.size(); ++i) subtreeOf[subtrees[i].node] = std::uint32_t(i);

    // The input indices in ref order: all the packets need of the refs (8 times smaller).
    RawArray<std::uint32_t> ids(n);
    pool.parallelFor(int((n + kBinChunk - 1) / kBinChunk), [&](int c, int) {
        const std::uint32_t b = std::uint32_t(c) * kBinChunk, e = std::min(n, b + kBinChunk);
        for (std::uint32_t i = b; i < e; ++i) ids[i] = refs[i].id();
    });
    refs.reset();

    // Phase 3: the 4-wide tree (the units below the top collapsed in parallel), and the leaves'
    // packets.
    bvh.bounds_ = rootBox.aabb();
    bvh.triangleCount_ = n;
    CollapsedTree wide = collapse(bin.data(), topCount, subtreeOf, base, used, pool, bvh.nodes_);
    bin.reset();

    // Triangles in leaf order, four to a packet (every lane written below: nothing zeroed first),
    // one task per unit and one for the top's leaves.
    bvh.packets_.resize(wide.packets);
    bvh.primIds_.resize(std::size_t(wide.packets) * 4);
    pool.parallelFor(int(wide.leaves.size()), [&](int item, int) {
        const std::vector<LeafSpan>& leaves = wide.leaves[std::size_t(item)];
        for (const LeafSpan& leaf : leaves) {
            for (std::uint32_t j = 0; j < leaf.count; ++j) {
                Packet& p = bvh.packets_[leaf.packet + j / 4];
                const std::size_t lane = j % 4, id = ids[leaf.begin + j];
                for (int corner = 0; corner < 3; ++corner)
                    for (int k = 0; k < 3; ++k) p.corner[3 * corner + k][lane] = corners[3 * id + std::size_t(corner)][k];
                bvh.primIds_[4 * std::size_t(leaf.packet) + j] = std::uint32_t(id);
            }
            // Unused lanes: copies of the first triangle (never reported: masked out).
            for (std::uint32_t j = leaf.count; j % 4 != 0; ++j) {
                Packet& p = bvh.packets_[leaf.packet + j / 4];
                for (int r = 0; r < 9; ++r) p.corner[r][j % 4] = p.corner[r][0];
                bvh.primIds_[4 * std::size_t(leaf.packet) + j] = ~0u;
            }
        }
    });
    return bvh;
}

Aabb Bvh::bounds() const { return nodes_.empty() ? Aabb{} : bounds_; }

BvhStats Bvh::stats(const BvhBuildOptions& opt) const {
    BvhStats s;
    s.triangles = triangleCount_;
    s.bytes = nodes_.size() * sizeof(Node) + packets_.size() * sizeof(Packet) + primIds_.size() * sizeof(std::uint32_t);
    if (nodes_.empty()) return s;
    const float rootArea = bounds_.surfaceArea();
    auto rel = [&](const Aabb& b) { return rootArea > 0.0f ? double(b.surfaceArea()) / rootArea : 1.0; };
    struct Item {
        std::uint32_t node;
        int depth;
        Aabb box;
    };
    std::vector<Item> stack{{0, 1, bounds_}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const Node& n = nodes_[it.node];
        ++s.nodes;
        s.maxDepth = std::max(s.maxDepth, it.depth);
        s.sahCost += rel(it.box) * opt.traversalCost;
        for (int i = 0; i < 4; ++i) {
            const std::uint32_t c = n.child[i];
            if (c == kEmpty) continue;
            const Aabb box{{n.bounds[0][i], n.bounds[2][i], n.bounds[4][i]}, {n.bounds[1][i], n.bounds[3][i], n.bounds[5][i]}};
            if (c & kLeafBit) {
                ++s.leaves;
                s.maxDepth = std::max(s.maxDepth, it.depth + 1);
                s.sahCost += rel(box) * opt.intersectionCost * double(((c & kCountMask) + 3) / 4);
            } else {
                stack.push_back({c, it.depth + 1, box});
            }
        }
    }
    return s;
}

}  // namespace prism
