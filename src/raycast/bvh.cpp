// The BVH: binned SAH build (parallel, deterministic) and scalar front-to-back traversal.
//
// Build, in two phases:
//  1. Top: nodes with more than kSubtreeGrain triangles are split one after another in
//     breadth-first order; their binning pass runs over fixed-size chunks in parallel.
//  2. Subtrees: every remaining node is a task; tasks run in parallel, each building its own
//     node array, and the arrays are appended in task order.
// Neither the chunking nor the task list depends on the thread count, and bin bounds are min/max
// (exact in any order), so the tree is bit-identical for any number of threads.
#include "prism/raycast/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "raycast/watertight.h"

namespace prism {

namespace {

constexpr int kMaxBins = 64;
constexpr std::uint32_t kSubtreeGrain = 8192;  ///< top-phase nodes are larger than this
constexpr std::uint32_t kBinChunk = 32768;     ///< triangles per parallel binning chunk
constexpr int kMaxDepth = 48;                  ///< below this, splits fall back to the median
constexpr int kStackSize = 128;                ///< traversal stack (depth <= kMaxDepth + log2 n)
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Four floats in one SSE/NEON register (GCC/Clang vector extension): the builder's boxes.
typedef float F4 __attribute__((vector_size(16)));
inline F4 min4(F4 a, F4 b) { return a < b ? a : b; }
inline F4 max4(F4 a, F4 b) { return a > b ? a : b; }
constexpr float kBig = std::numeric_limits<float>::infinity();

/// A triangle's box (lanes x, y, z; lane 3 unused) and input index: what the builder sorts.
struct alignas(16) PrimRef {
    F4 lo, hi;
    std::uint32_t id;
    F4 centroid2() const { return lo + hi; }  // twice the box centre: saves a multiply
};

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

void binRange(const PrimRef* refs, std::size_t count, const Binner& b, Bins& out) {
    for (std::size_t i = 0; i < count; ++i) {
        const PrimRef& r = refs[i];
        const F4 c2 = r.centroid2();
        for (int k = 0; k < 3; ++k) {
            Bin& bin = out.axis[k][std::size_t(b.bin(c2, k))];
            bin.box.extend(r.lo, r.hi);
            ++bin.count;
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

/// Chooses the cheapest binned SAH split of `task` (or a leaf) and partitions its refs.
/// `bins` holds the task's bins (computed by the caller, serially or in parallel).
Split chooseAndPartition(PrimRef* refs, const Task& task, const Bins& bins, const Binner& binner,
                         const BvhBuildOptions& opt) {
    const std::uint32_t n = task.size();
    const int nb = binner.n;
    Split s;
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
                rightCost[i] = acc.area() * float(cnt);
            }
            // Sweep from the left, evaluating the split before bin i.
            acc = Box4();
            cnt = 0;
            for (int i = 1; i < nb; ++i) {
                acc.extend(ab[i - 1].box);
                cnt += ab[i - 1].count;
                if (cnt == 0 || cnt == n) continue;
                const float cost = acc.area() * float(cnt) + rightCost[i];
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
    const float leafCost = opt.intersectionCost * float(n);
    if (n == 1 || (n <= std::uint32_t(opt.maxLeafSize) && leafCost <= splitCost)) return s;

    PrimRef* first = refs + task.begin;
    PrimRef* last = refs + task.end;
    s.leaf = false;
    if (bestAxis >= 0) {
        PrimRef* mid = std::partition(first, last, [&](const PrimRef& r) { return binner.bin(r.centroid2(), bestAxis) < bestBin; });
        s.mid = std::uint32_t(mid - refs);
    } else {
        // No usable SAH split (identical centroids, or too deep): split at the median along
        // the longest centroid axis.
        const int axis = task.cbox.longestAxis();
        s.mid = task.begin + n / 2;
        std::nth_element(first, refs + s.mid, last, [&](const PrimRef& a, const PrimRef& b) {
            const float ca = a.centroid2()[axis], cb = b.centroid2()[axis];
            return ca < cb || (ca == cb && a.id < b.id);
        });
    }
    // The halves' boxes and centroid boxes, in one pass.
    Box4 box[2], cbox[2];
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
        const int side = i < s.mid ? 0 : 1;
        box[side].extend(refs[i].lo, refs[i].hi);
        cbox[side].extend(refs[i].centroid2());
    }
    s.leftBox = box[0].aabb();
    s.rightBox = box[1].aabb();
    s.leftCbox = cbox[0].aabb();
    s.rightCbox = cbox[1].aabb();
    return s;
}

Bvh::Node makeLeaf(const Task& t) { return {t.box.lo, t.begin, t.box.hi, t.size()}; }
Bvh::Node makeInterior(const Aabb& box, std::uint32_t children) { return {box.lo, children, box.hi, 0}; }

/// Phase 2: builds the subtree of `root` serially into `nodes` (nodes[0] is the root; children
/// come in adjacent pairs from index 1).
void buildSubtree(PrimRef* refs, const Task& root, const BvhBuildOptions& opt, std::vector<Bvh::Node>& nodes) {
    nodes.clear();
    nodes.push_back({});
    std::vector<Task> stack{root};
    stack.back().node = 0;
    Bins bins;
    while (!stack.empty()) {
        const Task t = stack.back();
        stack.pop_back();
        // Fewer bins for small nodes: the sweep costs O(bins), the binning O(n).
        const Binner binner(t.cbox, std::min(opt.bins, std::max(8, int(t.size()))));
        resetBins(bins, binner.n);
        binRange(refs + t.begin, t.size(), binner, bins);
        const Split s = chooseAndPartition(refs, t, bins, binner, opt);
        if (s.leaf) {
            nodes[t.node] = makeLeaf(t);
            continue;
        }
        const auto child = std::uint32_t(nodes.size());
        nodes.resize(nodes.size() + 2);
        nodes[t.node] = makeInterior(t.box, child);
        // Right first so the left subtree is laid out next to its parent (depth first).
        stack.push_back({s.mid, t.end, child + 1, t.depth + 1, s.rightBox, s.rightCbox});
        stack.push_back({t.begin, s.mid, child, t.depth + 1, s.leftBox, s.leftCbox});
    }
}

/// The per-ray constants of the box test: origin and reciprocal direction (zero components
/// replaced by +-1e-18 so no 0 * inf NaN arises; Embree does the same).
struct BoxRay {
    Vec3 o, inv;
    explicit BoxRay(const Ray& r) : o(r.origin) {
        for (int k = 0; k < 3; ++k) {
            const float d = std::abs(r.dir[k]) < 1e-18f ? std::copysign(1e-18f, r.dir[k]) : r.dir[k];
            inv[k] = 1.0f / d;
        }
    }
};

/// 1 + 2 gamma(3): widens a slab's far t so rounding never rejects a box the ray touches.
constexpr float kWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

inline bool hitNode(const Bvh::Node& n, const BoxRay& r, float tMin, float tMax, float& tEnter) {
    const float x0 = (n.lo.x - r.o.x) * r.inv.x, x1 = (n.hi.x - r.o.x) * r.inv.x;
    const float y0 = (n.lo.y - r.o.y) * r.inv.y, y1 = (n.hi.y - r.o.y) * r.inv.y;
    const float z0 = (n.lo.z - r.o.z) * r.inv.z, z1 = (n.hi.z - r.o.z) * r.inv.z;
    const float tNear = std::max(std::max(std::min(x0, x1), std::min(y0, y1)), std::max(std::min(z0, z1), tMin));
    const float tFar = std::min(std::min(std::max(x0, x1), std::max(y0, y1)), std::max(z0, z1)) * kWiden;
    tEnter = tNear;
    return tNear <= std::min(tFar, tMax);
}

}  // namespace

Bvh Bvh::build(std::span<const Vec3> corners, ThreadPool& pool, const BvhBuildOptions& options) {
    PRISM_CHECK(corners.size() % 3 == 0);
    BvhBuildOptions opt = options;
    opt.bins = std::clamp(opt.bins, 2, kMaxBins);
    opt.maxLeafSize = std::max(opt.maxLeafSize, 1);
    Bvh bvh;
    const std::size_t triCount = corners.size() / 3;
    PRISM_CHECK(triCount < std::size_t(std::numeric_limits<std::uint32_t>::max()));

    // Triangle references in parallel chunks; non-finite triangles are marked, then dropped.
    std::vector<PrimRef> refs(triCount);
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
                refs[i].id = ~0u;
                chunkBad[std::size_t(c)] = 1;
                continue;
            }
            PrimRef& r = refs[i];
            r = {toF4(min(p0, min(p1, p2))), toF4(max(p0, max(p1, p2))), std::uint32_t(i)};
            chunkBox[std::size_t(c)].extend(r.lo, r.hi);
            chunkCbox[std::size_t(c)].extend(r.centroid2());
        }
    });
    Box4 rootBox, rootCbox;
    for (int c = 0; c < refChunks; ++c) {
        rootBox.extend(chunkBox[std::size_t(c)]);
        rootCbox.extend(chunkCbox[std::size_t(c)]);
    }
    if (std::find(chunkBad.begin(), chunkBad.end(), 1) != chunkBad.end())
        refs.erase(std::remove_if(refs.begin(), refs.end(), [](const PrimRef& r) { return r.id == ~0u; }), refs.end());
    if (refs.empty()) return bvh;

    // Phase 1: the top of the tree, breadth first.
    bvh.nodes_.resize(2);  // the root and the padding node
    std::vector<Task> top{{0, std::uint32_t(refs.size()), 0, 0, rootBox.aabb(), rootCbox.aabb()}};
    std::vector<Task> subtrees;
    std::vector<Bins> chunkBins;
    for (std::size_t q = 0; q < top.size(); ++q) {
        const Task t = top[q];
        if (t.size() <= kSubtreeGrain) {
            subtrees.push_back(t);
            continue;
        }
        const Binner binner(t.cbox, opt.bins);
        const int chunks = int((t.size() + kBinChunk - 1) / kBinChunk);
        chunkBins.assign(std::size_t(chunks), Bins{});
        pool.parallelFor(chunks, [&](int c, int) {
            const std::uint32_t b = t.begin + std::uint32_t(c) * kBinChunk;
            const std::uint32_t e = std::min(t.end, b + kBinChunk);
            binRange(refs.data() + b, e - b, binner, chunkBins[std::size_t(c)]);
        });
        for (int c = 1; c < chunks; ++c) mergeBins(chunkBins[0], chunkBins[std::size_t(c)], opt.bins);
        const Split s = chooseAndPartition(refs.data(), t, chunkBins[0], binner, opt);
        if (s.leaf) {
            bvh.nodes_[t.node] = makeLeaf(t);
            continue;
        }
        const auto child = std::uint32_t(bvh.nodes_.size());
        bvh.nodes_.resize(bvh.nodes_.size() + 2);
        bvh.nodes_[t.node] = makeInterior(t.box, child);
        top.push_back({t.begin, s.mid, child, t.depth + 1, s.leftBox, s.leftCbox});
        top.push_back({s.mid, t.end, child + 1, t.depth + 1, s.rightBox, s.rightCbox});
    }

    // Phase 2: the subtrees, in parallel, appended in task order.
    std::vector<std::vector<Node>> local(subtrees.size());
    pool.parallelFor(int(subtrees.size()), [&](int i, int) {
        buildSubtree(refs.data(), subtrees[std::size_t(i)], opt, local[std::size_t(i)]);
    });
    for (std::size_t i = 0; i < subtrees.size(); ++i) {
        const std::vector<Node>& sub = local[i];
        // Local node j >= 1 lands at offset + j - 1 (offset is even: pairs stay in one line).
        const auto offset = std::uint32_t(bvh.nodes_.size());
        auto remap = [&](Node n) {
            if (n.count == 0) n.index = offset + n.index - 1;
            return n;
        };
        bvh.nodes_[subtrees[i].node] = remap(sub[0]);
        for (std::size_t j = 1; j < sub.size(); ++j) bvh.nodes_.push_back(remap(sub[j]));
    }

    // Triangles in leaf order.
    bvh.tris_.resize(refs.size());
    bvh.primIds_.resize(refs.size());
    pool.parallelFor(int((refs.size() + kBinChunk - 1) / kBinChunk), [&](int c, int) {
        const std::size_t b = std::size_t(c) * kBinChunk, e = std::min(refs.size(), b + kBinChunk);
        for (std::size_t i = b; i < e; ++i) {
            const std::size_t id = refs[i].id;
            bvh.tris_[i] = {corners[3 * id], corners[3 * id + 1], corners[3 * id + 2]};
            bvh.primIds_[i] = std::uint32_t(id);
        }
    });
    return bvh;
}

Aabb Bvh::bounds() const {
    Aabb b;
    if (!nodes_.empty()) {
        b.lo = nodes_[0].lo;
        b.hi = nodes_[0].hi;
    }
    return b;
}

bool Bvh::intersect(Ray& ray, BvhHit& hit) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    const WatertightRay wr(ray);
    const BoxRay br(ray);
    const Node* nodes = nodes_.data();
    const Triangle* tris = tris_.data();
    std::uint32_t hitSlot = ~0u;
    float tEnter;
    if (!hitNode(nodes[0], br, ray.tMin, ray.tMax, tEnter)) return false;

    struct Entry {
        std::uint32_t node;
        float t;
    };
    Entry stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    for (;;) {
        const Node& n = nodes[current];
        if (n.count == 0) {
            // Interior: test both children, descend into the nearer, push the farther.
            const std::uint32_t l = n.index;
            float tl, tr;
            const bool hl = hitNode(nodes[l], br, ray.tMin, ray.tMax, tl);
            const bool hr = hitNode(nodes[l + 1], br, ray.tMin, ray.tMax, tr);
            if (hl && hr) {
                if (tr < tl) {
                    stack[sp++] = {l, tl};
                    current = l + 1;
                } else {
                    stack[sp++] = {l + 1, tr};
                    current = l;
                }
                continue;
            }
            if (hl || hr) {
                current = hl ? l : l + 1;
                continue;
            }
        } else {
            // Leaf: test its triangles; every hit shortens the ray.
            for (std::uint32_t i = n.index, e = n.index + n.count; i < e; ++i) {
                const Triangle& tri = tris[i];
                if (detail::watertight(wr, tri.p0, tri.p1, tri.p2, ray.tMin, ray.tMax, hit.t, hit.u, hit.v)) {
                    ray.tMax = hit.t;
                    hitSlot = i;
                }
            }
        }
        // Pop the next node that is still nearer than the closest hit.
        for (;;) {
            if (sp == 0) {
                if (hitSlot == ~0u) return false;
                hit.prim = primIds_[hitSlot];
                return true;
            }
            const Entry e = stack[--sp];
            if (e.t <= ray.tMax) {
                current = e.node;
                break;
            }
        }
    }
}

bool Bvh::occluded(const Ray& ray) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    const WatertightRay wr(ray);
    const BoxRay br(ray);
    const Node* nodes = nodes_.data();
    const Triangle* tris = tris_.data();
    float tEnter;
    if (!hitNode(nodes[0], br, ray.tMin, ray.tMax, tEnter)) return false;
    std::uint32_t stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    for (;;) {
        const Node& n = nodes[current];
        if (n.count == 0) {
            const std::uint32_t l = n.index;
            float tl, tr;
            const bool hl = hitNode(nodes[l], br, ray.tMin, ray.tMax, tl);
            const bool hr = hitNode(nodes[l + 1], br, ray.tMin, ray.tMax, tr);
            if (hl && hr) {
                stack[sp++] = tr < tl ? l : l + 1;
                current = tr < tl ? l + 1 : l;
                continue;
            }
            if (hl || hr) {
                current = hl ? l : l + 1;
                continue;
            }
        } else {
            float t, u, v;
            for (std::uint32_t i = n.index, e = n.index + n.count; i < e; ++i) {
                const Triangle& tri = tris[i];
                if (detail::watertight(wr, tri.p0, tri.p1, tri.p2, ray.tMin, ray.tMax, t, u, v)) return true;
            }
        }
        if (sp == 0) return false;
        current = stack[--sp];
    }
}

BvhStats Bvh::stats(const BvhBuildOptions& opt) const {
    BvhStats s;
    s.triangles = tris_.size();
    s.bytes = nodes_.size() * sizeof(Node) + tris_.size() * sizeof(Triangle) + primIds_.size() * sizeof(std::uint32_t);
    if (nodes_.empty()) return s;
    const float rootArea = Aabb{nodes_[0].lo, nodes_[0].hi}.surfaceArea();
    struct Item {
        std::uint32_t node;
        int depth;
    };
    std::vector<Item> stack{{0, 1}};
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const Node& n = nodes_[it.node];
        ++s.nodes;
        s.maxDepth = std::max(s.maxDepth, it.depth);
        const double rel = rootArea > 0.0f ? double(Aabb{n.lo, n.hi}.surfaceArea()) / rootArea : 1.0;
        if (n.count > 0) {
            ++s.leaves;
            s.sahCost += rel * opt.intersectionCost * n.count;
        } else {
            s.sahCost += rel * opt.traversalCost;
            stack.push_back({n.index, it.depth + 1});
            stack.push_back({n.index + 1, it.depth + 1});
        }
    }
    return s;
}

}  // namespace prism
