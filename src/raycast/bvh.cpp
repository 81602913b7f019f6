// The BVH: binned SAH build (parallel, deterministic), collapsed into 4-wide nodes, traversed
// front to back with SIMD box tests.
//
// Build, in three phases:
//  1. Top: nodes with more than kSubtreeGrain triangles are split level by level: the root's
//     binning pass runs over fixed-size chunks in parallel, the nodes of a deeper level are
//     split in parallel, one task each (node indices are given in queue order afterwards).
//  2. Subtrees: every remaining node is a task; tasks run in parallel, each building its own
//     node array, and the arrays are appended in task order.
//  3. Collapse: the binary tree becomes a 4-wide one (each wide node opens its largest interior
//     children until it has four), laid out depth first.
// Neither the chunking nor the task list depends on the thread count, and bin bounds are min/max
// (exact in any order), so the tree is bit-identical for any number of threads.
#include "prism/raycast/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
#include <immintrin.h>
#endif

#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "raycast/watertight.h"

namespace prism {

namespace {

constexpr int kMaxBins = 64;
constexpr std::uint32_t kSubtreeGrain = 8192;  ///< top-phase nodes are larger than this
constexpr std::uint32_t kBinChunk = 32768;     ///< triangles per parallel binning chunk
constexpr int kMaxDepth = 48;                  ///< below this, splits fall back to the median
constexpr int kStackSize = 256;                ///< traversal stack: <= 3 pushes per level, depth <= kMaxDepth + 32
constexpr float kInf = std::numeric_limits<float>::infinity();

/// A binary node of the build: interior nodes (count 0) have their children at index and
/// index + 1; leaves hold refs [index, index + count).
struct Node2 {
    Vec3 lo;
    std::uint32_t index;
    Vec3 hi;
    std::uint32_t count;
};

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

Node2 makeLeaf(const Task& t) { return {t.box.lo, t.begin, t.box.hi, t.size()}; }
Node2 makeInterior(const Aabb& box, std::uint32_t children) { return {box.lo, children, box.hi, 0}; }

/// Phase 2: builds the subtree of `root` serially into `nodes` (nodes[0] is the root; children
/// come in adjacent pairs from index 1).
void buildSubtree(PrimRef* refs, const Task& root, const BvhBuildOptions& opt, std::vector<Node2>& nodes) {
    nodes.clear();
    nodes.push_back({});
    std::vector<Task> stack{root};
    stack.back().node = 0;
    Bins bins;
    while (!stack.empty()) {
        const Task t = stack.back();
        stack.pop_back();
        // Fewer bins for small nodes: the sweep costs O(bins), the binning O(n).
        const Binner binner(t.cbox, std::min(opt.bins, std::max(8, int(t.size() / 4))));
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

// ---- the 4-wide tree ---------------------------------------------------------------------------

constexpr std::uint32_t kLeafBit = Bvh::kLeafBit;
constexpr int kCountBits = Bvh::kCountBits;
constexpr std::uint32_t kCountMask = (1u << kCountBits) - 1;

void initEmpty(Bvh::Node& n) {
    for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 4; ++i) {
            n.bounds[2 * k][i] = kInf;
            n.bounds[2 * k + 1][i] = -kInf;
        }
    for (std::uint32_t& c : n.child) c = Bvh::kEmpty;
}

void setChildBox(Bvh::Node& n, int i, const Vec3& lo, const Vec3& hi) {
    for (int k = 0; k < 3; ++k) {
        n.bounds[2 * k][i] = lo[k];
        n.bounds[2 * k + 1][i] = hi[k];
    }
}

/// A leaf of the wide tree: its refs [begin, begin + count) fill packets from `packet` on.
struct LeafSpan {
    std::uint32_t begin, count, packet;
};

/// Gives binary leaf `n` its packets and returns its wide child reference.
std::uint32_t leafRef(const Node2& n, std::vector<LeafSpan>& leaves, std::uint32_t& packets) {
    leaves.push_back({n.index, n.count, packets});
    const std::uint32_t ref = kLeafBit | (packets << kCountBits) | n.count;
    packets += (n.count + 3) / 4;
    return ref;
}

/// Collapses the binary tree into 4-wide nodes, depth first: a wide node takes its binary
/// node's two children and, while it has fewer than 4, opens the interior child with the
/// largest surface area (the one a ray is most likely to enter).
struct Collapser {
    const std::vector<Node2>& bin;
    std::vector<Bvh::Node>& wide;
    std::vector<LeafSpan>& leaves;
    std::uint32_t packets = 0;

    static float area(const Node2& n) { return Aabb{n.lo, n.hi}.surfaceArea(); }

    std::uint32_t collapse(std::uint32_t b) {
        std::array<std::uint32_t, 4> kids{bin[b].index, bin[b].index + 1, 0, 0};
        std::size_t n = 2;
        while (n < 4) {
            std::size_t best = 4;
            float bestArea = -1.0f;
            for (std::size_t i = 0; i < n; ++i) {
                const Node2& c = bin[kids[i]];
                if (c.count == 0 && area(c) > bestArea) {
                    bestArea = area(c);
                    best = i;
                }
            }
            if (best == 4) break;
            const std::uint32_t opened = kids[best];
            kids[best] = bin[opened].index;
            kids[n++] = bin[opened].index + 1;
        }
        const auto self = std::uint32_t(wide.size());
        wide.emplace_back();
        initEmpty(wide[self]);
        for (std::size_t i = 0; i < n; ++i) {
            const Node2& c = bin[kids[i]];
            setChildBox(wide[self], int(i), c.lo, c.hi);
            const std::uint32_t ref = c.count > 0 ? leafRef(c, leaves, packets) : collapse(kids[i]);
            wide[self].child[i] = ref;  // after the recursion: `wide` may have moved
        }
        return self;
    }
};

/// The limit boxes are culled against once a hit at tMax is known: a little beyond it (2^-16
/// relative), so a box holding a triangle at exactly tMax is still opened although its entry
/// distance and the triangle's t are rounded differently. Ties between triangles then never
/// depend on the order the boxes are visited in (what keeps intersect8 = intersect).
inline float cullLimit(float tMax) { return tMax + std::abs(tMax) * 0x1p-16f; }

/// 1 + 2 gamma(3): widens a slab's far t so rounding never rejects a box the ray touches.
constexpr float kWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

/// The per-ray constants of the box test: origin and reciprocal direction (zero components
/// replaced by +-1e-18 so no 0 * inf NaN arises; Embree does the same), and for each axis the
/// bounds row that is nearer the origin (the lower bounds when the direction is positive).
/// Near and far then need no min/max: (lo - o) * inv <= (hi - o) * inv for inv > 0 exactly,
/// since rounding is monotonic, so the values are those of the min/max formulation.
struct BoxRay {
    Vec3 o, inv;
    int nearRow[3], farRow[3];
    explicit BoxRay(const Ray& r) : o(r.origin) {
        for (int k = 0; k < 3; ++k) {
            const float d = std::abs(r.dir[k]) < 1e-18f ? std::copysign(1e-18f, r.dir[k]) : r.dir[k];
            inv[k] = 1.0f / d;
            nearRow[k] = 2 * k + (inv[k] < 0.0f ? 1 : 0);
            farRow[k] = 2 * k + (inv[k] < 0.0f ? 0 : 1);
        }
    }
};

#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
/// The slab test of a wide node's four children at once (SSE, the x86-64 baseline): a bit per
/// child whose box the ray enters within [tMin, tMax], and the entry distances. Everything that
/// depends on the ray alone is held here, in registers for the whole traversal: the broadcast
/// origin, reciprocal direction and tMin, and the byte offsets of the near and far rows (no
/// per-node index arithmetic or reloads of BoxRay's rows).
struct WideBoxRay {
    __m128 ox, oy, oz, ix, iy, iz, tMin;
    std::ptrdiff_t nx, ny, nz, fx, fy, fz;
    WideBoxRay(const BoxRay& br, float tMinRay)
        : ox(_mm_set1_ps(br.o.x)), oy(_mm_set1_ps(br.o.y)), oz(_mm_set1_ps(br.o.z)), ix(_mm_set1_ps(br.inv.x)),
          iy(_mm_set1_ps(br.inv.y)), iz(_mm_set1_ps(br.inv.z)), tMin(_mm_set1_ps(tMinRay)),
          nx(16 * br.nearRow[0]), ny(16 * br.nearRow[1]), nz(16 * br.nearRow[2]), fx(16 * br.farRow[0]),
          fy(16 * br.farRow[1]), fz(16 * br.farRow[2]) {}

    static __m128 row(const Bvh::Node& n, std::ptrdiff_t offset) {
        return _mm_load_ps(reinterpret_cast<const float*>(reinterpret_cast<const char*>(n.bounds) + offset));
    }
    /// tMax4: the cull limit broadcast (the caller updates it on a hit).
    int hit(const Bvh::Node& n, __m128 tMax4, float* tNear) const {
        const __m128 tnx = _mm_mul_ps(_mm_sub_ps(row(n, nx), ox), ix);
        const __m128 tny = _mm_mul_ps(_mm_sub_ps(row(n, ny), oy), iy);
        const __m128 tnz = _mm_mul_ps(_mm_sub_ps(row(n, nz), oz), iz);
        const __m128 tfx = _mm_mul_ps(_mm_sub_ps(row(n, fx), ox), ix);
        const __m128 tfy = _mm_mul_ps(_mm_sub_ps(row(n, fy), oy), iy);
        const __m128 tfz = _mm_mul_ps(_mm_sub_ps(row(n, fz), oz), iz);
        const __m128 tn = _mm_max_ps(_mm_max_ps(tnx, tny), _mm_max_ps(tnz, tMin));
        const __m128 tf = _mm_mul_ps(_mm_min_ps(_mm_min_ps(tfx, tfy), tfz), _mm_set1_ps(kWiden));
        _mm_store_ps(tNear, tn);
        return _mm_movemask_ps(_mm_cmple_ps(tn, _mm_min_ps(tf, tMax4)));
    }
    static __m128 limit(float t) { return _mm_set1_ps(t); }
};
#else
/// The same test one child at a time, with the same operations (no SSE on this target).
struct WideBoxRay {
    const BoxRay& r;
    float tMin;
    WideBoxRay(const BoxRay& br, float tMinRay) : r(br), tMin(tMinRay) {}
    int hit(const Bvh::Node& n, float tMax, float* tNear) const {
        int mask = 0;
        for (int i = 0; i < 4; ++i) {
            const float nx = (n.bounds[r.nearRow[0]][i] - r.o.x) * r.inv.x;
            const float ny = (n.bounds[r.nearRow[1]][i] - r.o.y) * r.inv.y;
            const float nz = (n.bounds[r.nearRow[2]][i] - r.o.z) * r.inv.z;
            const float fx = (n.bounds[r.farRow[0]][i] - r.o.x) * r.inv.x;
            const float fy = (n.bounds[r.farRow[1]][i] - r.o.y) * r.inv.y;
            const float fz = (n.bounds[r.farRow[2]][i] - r.o.z) * r.inv.z;
            const float tn = std::max(std::max(nx, ny), std::max(nz, tMin));
            const float tf = std::min(std::min(fx, fy), fz) * kWiden;
            tNear[i] = tn;
            mask |= (tn <= std::min(tf, tMax)) << i;
        }
        return mask;
    }
    static float limit(float t) { return t; }
};
#endif

/// The watertight ray-triangle test (raycast/watertight.h) on the four lanes of a packet. Each
/// lane runs exactly the scalar kernel's float operations in the same order (no FMA, a true
/// division), so its t, u, v have the scalar kernel's bits and the hits do not depend on which
/// kernel ran; an edge function that rounds to 0 is redone in double, as there.
struct PacketRay {
    const WatertightRay& r;
#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
    __m128 okx, oky, okz, sx, sy, sz;
    explicit PacketRay(const WatertightRay& wr)
        : r(wr), okx(_mm_set1_ps(wr.origin[wr.kx])), oky(_mm_set1_ps(wr.origin[wr.ky])), okz(_mm_set1_ps(wr.origin[wr.kz])),
          sx(_mm_set1_ps(wr.sx)), sy(_mm_set1_ps(wr.sy)), sz(_mm_set1_ps(wr.sz)) {}

    /// The lanes of `valid` that hit with t in [tMin, tMax]; their t, u, v in the arrays.
    int hit(const Bvh::Packet& p, int valid, float tMin, float tMax, float* tOut, float* uOut, float* vOut) const {
        // Coordinate k of the three corners: rows k, 3 + k, 6 + k, i.e. one base per axis and
        // fixed displacements (the compiler folds rows 3 + k and 6 + k into constant offsets from
        // row k: 3 address adds per packet, not 9 offsets to keep or reload).
        const float *px = p.corner[r.kx], *px1 = p.corner[3 + r.kx], *px2 = p.corner[6 + r.kx];
        const float *py = p.corner[r.ky], *py1 = p.corner[3 + r.ky], *py2 = p.corner[6 + r.ky];
        const float *pz = p.corner[r.kz], *pz1 = p.corner[3 + r.kz], *pz2 = p.corner[6 + r.kz];
        const __m128 az0 = _mm_sub_ps(_mm_load_ps(pz), okz);
        const __m128 bz0 = _mm_sub_ps(_mm_load_ps(pz1), okz);
        const __m128 cz0 = _mm_sub_ps(_mm_load_ps(pz2), okz);
        const __m128 ax = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(px), okx), _mm_mul_ps(sx, az0));
        const __m128 ay = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(py), oky), _mm_mul_ps(sy, az0));
        const __m128 bx = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(px1), okx), _mm_mul_ps(sx, bz0));
        const __m128 by = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(py1), oky), _mm_mul_ps(sy, bz0));
        const __m128 cx = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(px2), okx), _mm_mul_ps(sx, cz0));
        const __m128 cy = _mm_sub_ps(_mm_sub_ps(_mm_load_ps(py2), oky), _mm_mul_ps(sy, cz0));
        __m128 u = _mm_sub_ps(_mm_mul_ps(cx, by), _mm_mul_ps(cy, bx));
        __m128 v = _mm_sub_ps(_mm_mul_ps(ax, cy), _mm_mul_ps(ay, cx));
        __m128 w = _mm_sub_ps(_mm_mul_ps(bx, ay), _mm_mul_ps(by, ax));
        const __m128 zero = _mm_setzero_ps();
        const int zeros = valid & _mm_movemask_ps(_mm_or_ps(_mm_or_ps(_mm_cmpeq_ps(u, zero), _mm_cmpeq_ps(v, zero)), _mm_cmpeq_ps(w, zero)));
        if (zeros) [[unlikely]] {
            alignas(16) float U[4], V[4], W[4], AX[4], AY[4], BX[4], BY[4], CX[4], CY[4];
            _mm_store_ps(U, u), _mm_store_ps(V, v), _mm_store_ps(W, w);
            _mm_store_ps(AX, ax), _mm_store_ps(AY, ay), _mm_store_ps(BX, bx), _mm_store_ps(BY, by);
            _mm_store_ps(CX, cx), _mm_store_ps(CY, cy);
            for (int i = 0; i < 4; ++i)
                if (zeros & (1 << i)) {
                    U[i] = float(double(CX[i]) * double(BY[i]) - double(CY[i]) * double(BX[i]));
                    V[i] = float(double(AX[i]) * double(CY[i]) - double(AY[i]) * double(CX[i]));
                    W[i] = float(double(BX[i]) * double(AY[i]) - double(BY[i]) * double(AX[i]));
                }
            u = _mm_load_ps(U), v = _mm_load_ps(V), w = _mm_load_ps(W);
        }
        // Inside when no edge function has the other sign (NaN lanes fail both).
        const __m128 allPos = _mm_and_ps(_mm_and_ps(_mm_cmpge_ps(u, zero), _mm_cmpge_ps(v, zero)), _mm_cmpge_ps(w, zero));
        const __m128 allNeg = _mm_and_ps(_mm_and_ps(_mm_cmple_ps(u, zero), _mm_cmple_ps(v, zero)), _mm_cmple_ps(w, zero));
        const __m128 det = _mm_add_ps(_mm_add_ps(u, v), w);
        const __m128 tScaled = _mm_add_ps(_mm_add_ps(_mm_mul_ps(u, _mm_mul_ps(sz, az0)), _mm_mul_ps(v, _mm_mul_ps(sz, bz0))),
                                          _mm_mul_ps(w, _mm_mul_ps(sz, cz0)));
        const __m128 inv = _mm_div_ps(_mm_set1_ps(1.0f), det);
        const __m128 t = _mm_mul_ps(tScaled, inv);
        const __m128 ok = _mm_and_ps(_mm_and_ps(_mm_or_ps(allPos, allNeg), _mm_cmpneq_ps(det, zero)),
                                     _mm_and_ps(_mm_cmpge_ps(t, _mm_set1_ps(tMin)), _mm_cmple_ps(t, _mm_set1_ps(tMax))));
        const int mask = valid & _mm_movemask_ps(ok);
        if (mask) {
            _mm_storeu_ps(tOut, t);
            _mm_storeu_ps(uOut, _mm_mul_ps(v, inv));
            _mm_storeu_ps(vOut, _mm_mul_ps(w, inv));
        }
        return mask;
    }
#else
    explicit PacketRay(const WatertightRay& wr) : r(wr) {}
    int hit(const Bvh::Packet& p, int valid, float tMin, float tMax, float* tOut, float* uOut, float* vOut) const {
        int mask = 0;
        for (int i = 0; i < 4; ++i) {
            if (!(valid & (1 << i))) continue;
            const Vec3 p0(p.corner[0][i], p.corner[1][i], p.corner[2][i]);
            const Vec3 p1(p.corner[3][i], p.corner[4][i], p.corner[5][i]);
            const Vec3 p2(p.corner[6][i], p.corner[7][i], p.corner[8][i]);
            if (detail::watertight(r, p0, p1, p2, tMin, tMax, tOut[i], uOut[i], vOut[i])) mask |= 1 << i;
        }
        return mask;
    }
#endif
};

/// The lanes in use in packet j (0-based) of a leaf of `count` triangles.
inline int laneMask(std::uint32_t count, std::uint32_t j) {
    const std::uint32_t left = count - 4 * j;
    return left >= 4 ? 0xf : (1 << left) - 1;
}

struct StackEntry {
    std::uint32_t ref;
    float t;
};

}  // namespace
Bvh Bvh::build(std::span<const Vec3> corners, ThreadPool& pool, const BvhBuildOptions& options) {
    PRISM_CHECK(corners.size() % 3 == 0);
    BvhBuildOptions opt = options;
    opt.bins = std::clamp(opt.bins, 2, kMaxBins);
    opt.maxLeafSize = std::clamp(opt.maxLeafSize, 1, (1 << kCountBits) - 1);
    Bvh bvh;
    const std::size_t triCount = corners.size() / 3;
    PRISM_CHECK(triCount < (std::size_t(1) << (31 - kCountBits)));  // leaf refs: 27 bits of index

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

    // Phase 1: the top of the tree, breadth first, one level at a time. A level of one node
    // bins in parallel chunks; a level of several splits its nodes in parallel, one task each
    // (each node's own partition is the serial one, so the refs' order, and the tree, are the
    // same as when the nodes are split one after another). Node indices are given in queue
    // order after each level: the layout does not depend on which task finished first.
    std::vector<Node2> bin(2);  // the root and the padding node
    std::vector<Task> level{{0, std::uint32_t(refs.size()), 0, 0, rootBox.aabb(), rootCbox.aabb()}};
    std::vector<Task> subtrees, next;
    std::vector<Split> splits;
    std::vector<Bins> chunkBins;
    while (!level.empty()) {
        splits.assign(level.size(), Split{});
        if (level.size() == 1) {
            const Task& t = level[0];
            if (t.size() > kSubtreeGrain) {
                const Binner binner(t.cbox, opt.bins);
                const int chunks = int((t.size() + kBinChunk - 1) / kBinChunk);
                chunkBins.assign(std::size_t(chunks), Bins{});
                pool.parallelFor(chunks, [&](int c, int) {
                    const std::uint32_t b = t.begin + std::uint32_t(c) * kBinChunk;
                    const std::uint32_t e = std::min(t.end, b + kBinChunk);
                    binRange(refs.data() + b, e - b, binner, chunkBins[std::size_t(c)]);
                });
                for (int c = 1; c < chunks; ++c) mergeBins(chunkBins[0], chunkBins[std::size_t(c)], opt.bins);
                splits[0] = chooseAndPartition(refs.data(), t, chunkBins[0], binner, opt);
            }
        } else {
            chunkBins.assign(level.size(), Bins{});
            pool.parallelFor(int(level.size()), [&](int i, int) {
                const Task& t = level[std::size_t(i)];
                if (t.size() <= kSubtreeGrain) return;
                const Binner binner(t.cbox, opt.bins);
                binRange(refs.data() + t.begin, t.size(), binner, chunkBins[std::size_t(i)]);
                splits[std::size_t(i)] = chooseAndPartition(refs.data(), t, chunkBins[std::size_t(i)], binner, opt);
            });
        }
        next.clear();
        for (std::size_t q = 0; q < level.size(); ++q) {
            const Task& t = level[q];
            const Split& s = splits[q];
            if (t.size() <= kSubtreeGrain) {
                subtrees.push_back(t);
                continue;
            }
            if (s.leaf) {
                bin[t.node] = makeLeaf(t);
                continue;
            }
            const auto child = std::uint32_t(bin.size());
            bin.resize(bin.size() + 2);
            bin[t.node] = makeInterior(t.box, child);
            next.push_back({t.begin, s.mid, child, t.depth + 1, s.leftBox, s.leftCbox});
            next.push_back({s.mid, t.end, child + 1, t.depth + 1, s.rightBox, s.rightCbox});
        }
        level.swap(next);
    }

    // Phase 2: the subtrees, in parallel, appended in task order.
    std::vector<std::vector<Node2>> local(subtrees.size());
    pool.parallelFor(int(subtrees.size()), [&](int i, int) {
        buildSubtree(refs.data(), subtrees[std::size_t(i)], opt, local[std::size_t(i)]);
    });
    for (std::size_t i = 0; i < subtrees.size(); ++i) {
        const std::vector<Node2>& sub = local[i];
        // Local node j >= 1 lands at offset + j - 1 (offset is even: pairs stay in one line).
        const auto offset = std::uint32_t(bin.size());
        auto remap = [&](Node2 n) {
            if (n.count == 0) n.index = offset + n.index - 1;
            return n;
        };
        bin[subtrees[i].node] = remap(sub[0]);
        for (std::size_t j = 1; j < sub.size(); ++j) bin.push_back(remap(sub[j]));
    }

    // Phase 3: the 4-wide tree, and the leaves' packets.
    bvh.bounds_ = rootBox.aabb();
    bvh.triangleCount_ = refs.size();
    bvh.nodes_.reserve(bin.size() / 3 + 1);
    std::vector<LeafSpan> leaves;
    leaves.reserve(bin.size() / 2 + 1);
    Collapser collapser{bin, bvh.nodes_, leaves};
    if (bin[0].count > 0) {
        bvh.nodes_.emplace_back();
        initEmpty(bvh.nodes_[0]);
        setChildBox(bvh.nodes_[0], 0, bin[0].lo, bin[0].hi);
        bvh.nodes_[0].child[0] = leafRef(bin[0], leaves, collapser.packets);
    } else {
        collapser.collapse(0);
    }

    // Triangles in leaf order, four to a packet.
    bvh.packets_.resize(collapser.packets);
    bvh.primIds_.assign(std::size_t(collapser.packets) * 4, ~0u);
    constexpr int kLeafChunk = 8192;
    pool.parallelFor(int((leaves.size() + kLeafChunk - 1) / kLeafChunk), [&](int c, int) {
        const std::size_t b = std::size_t(c) * kLeafChunk, e = std::min(leaves.size(), b + kLeafChunk);
        for (std::size_t l = b; l < e; ++l) {
            const LeafSpan& leaf = leaves[l];
            for (std::uint32_t j = 0; j < leaf.count; ++j) {
                Packet& p = bvh.packets_[leaf.packet + j / 4];
                const std::size_t lane = j % 4, id = refs[leaf.begin + j].id;
                for (int corner = 0; corner < 3; ++corner)
                    for (int k = 0; k < 3; ++k) p.corner[3 * corner + k][lane] = corners[3 * id + std::size_t(corner)][k];
                bvh.primIds_[4 * std::size_t(leaf.packet) + j] = std::uint32_t(id);
            }
            // Unused lanes: copies of the first triangle (never reported: masked out).
            for (std::uint32_t j = leaf.count; j % 4 != 0; ++j) {
                Packet& p = bvh.packets_[leaf.packet + j / 4];
                for (int r = 0; r < 9; ++r) p.corner[r][j % 4] = p.corner[r][0];
            }
        }
    });
    return bvh;
}

Aabb Bvh::bounds() const { return nodes_.empty() ? Aabb{} : bounds_; }

// x86-64: an AVX2 clone besides the baseline (SSE2) one, chosen at load time by the CPU (the
// 3-operand VEX forms save register copies). Both run the same operations (no FMA contraction in
// ISO C++ mode), so the hits are the same bits.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(PRISM_NO_SIMD)
#define PRISM_BVH_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PRISM_BVH_CLONES
#endif

PRISM_BVH_CLONES bool Bvh::intersect(Ray& ray, BvhHit& hit) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    const BoxRay br(ray);
    const WatertightRay wr(ray);
    const WideBoxRay wb(br, ray.tMin);
    const Node* nodes = nodes_.data();
    const Packet* packets = packets_.data();
    const PacketRay pr(wr);
    int hitSlot = -1;  // 4 packet + lane of the closest hit so far
    float tCull = ray.tMax;
    auto tCull4 = WideBoxRay::limit(tCull);
    StackEntry stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    alignas(16) float tNear[4];
    for (;;) {
        // Down: through interior nodes, nearest child first, the others pushed far to near.
        while (!(current & kLeafBit)) {
            const Node& n = nodes[current];
            int mask = wb.hit(n, tCull4, tNear);
            if (mask == 0) goto pop;
            int i = __builtin_ctz(unsigned(mask));
            mask &= mask - 1;
            if (mask == 0) {
                current = n.child[i];
                continue;
            }
            const int j = __builtin_ctz(unsigned(mask));
            if ((mask & (mask - 1)) == 0) {
                // Exactly two (the common case): the nearer next, the farther pushed.
                const bool jFirst = tNear[j] < tNear[i];
                stack[sp++] = jFirst ? StackEntry{n.child[i], tNear[i]} : StackEntry{n.child[j], tNear[j]};
                current = jFirst ? n.child[j] : n.child[i];
                continue;
            }
            const unsigned rest = unsigned(mask) & (unsigned(mask) - 1);  // hit children after i and j
            if ((rest & (rest - 1)) == 0) {
                // Exactly three: a sorting network, far to near; the nearest next.
                const int k = __builtin_ctz(rest);
                StackEntry a{n.child[i], tNear[i]}, b{n.child[j], tNear[j]}, c{n.child[k], tNear[k]};
                if (a.t < b.t) std::swap(a, b);
                if (b.t < c.t) std::swap(b, c);
                if (a.t < b.t) std::swap(a, b);
                stack[sp++] = a;
                stack[sp++] = b;
                current = c.ref;
                continue;
            }
            // Four: sort them by entry distance (insertion sort).
            StackEntry hits[4];
            int count = 0;
            for (;;) {
                StackEntry e{n.child[i], tNear[i]};
                int j = count++;
                while (j > 0 && hits[j - 1].t < e.t) {  // descending: the nearest last
                    hits[j] = hits[j - 1];
                    --j;
                }
                hits[j] = e;
                if (mask == 0) break;
                i = __builtin_ctz(unsigned(mask));
                mask &= mask - 1;
            }
            for (int k = 0; k + 1 < count; ++k) stack[sp++] = hits[k];
            current = hits[count - 1].ref;
        }
        {
            // Leaf: its packets of four triangles; every hit shortens the ray.
            const std::uint32_t first = (current & ~kLeafBit) >> kCountBits, count = current & kCountMask;
            alignas(16) float t[4], u[4], v[4];
            for (std::uint32_t j = 0; 4 * j < count; ++j) {
                int mask = pr.hit(packets[first + j], laneMask(count, j), ray.tMin, ray.tMax, t, u, v);
                // The nearest; an equal t goes to the later slot (leaf order, then lane), so the
                // result does not depend on the order the leaves were visited in (intersect8).
                while (mask) {
                    const int i = __builtin_ctz(unsigned(mask));
                    mask &= mask - 1;
                    const int slot = int(4 * (first + j)) + i;
                    if (t[i] < ray.tMax || (t[i] == ray.tMax && slot > hitSlot)) {
                        ray.tMax = hit.t = t[i];
                        hit.u = u[i];
                        hit.v = v[i];
                        hitSlot = slot;
                        tCull = cullLimit(ray.tMax);
                        tCull4 = WideBoxRay::limit(tCull);
                    }
                }
            }
        }
    pop:
        // Pop the next node that is still nearer than the closest hit.
        for (;;) {
            if (sp == 0) {
                if (hitSlot < 0) return false;
                hit.prim = primIds_[std::size_t(hitSlot)];
                return true;
            }
            const StackEntry e = stack[--sp];
            if (e.t <= tCull) {
                current = e.ref;
                break;
            }
        }
    }
}

PRISM_BVH_CLONES bool Bvh::occluded(const Ray& ray) const {
    if (nodes_.empty() || !validRay(ray)) return false;
    const BoxRay br(ray);
    const WatertightRay wr(ray);
    const WideBoxRay wb(br, ray.tMin);
    const auto tMax4 = WideBoxRay::limit(ray.tMax);
    const Node* nodes = nodes_.data();
    const Packet* packets = packets_.data();
    const PacketRay pr(wr);
    // Any hit ends the search, so the order only matters for finding one early: the nearest hit
    // child is entered next (an occluder near the ray's origin is found without visiting the
    // far ones), the others are pushed unsorted. No hit shortens the ray, so every pushed child
    // is still within [tMin, tMax] when popped.
    std::uint32_t stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    alignas(16) float tNear[4];
    alignas(16) float t[4], u[4], v[4];
    for (;;) {
        while (!(current & kLeafBit)) {
            const Node& n = nodes[current];
            unsigned mask = unsigned(wb.hit(n, tMax4, tNear));
            if (mask == 0) goto pop;
            int nearest = __builtin_ctz(mask);
            mask &= mask - 1;
            while (mask) {
                const int i = __builtin_ctz(mask);
                mask &= mask - 1;
                const bool nearer = tNear[i] < tNear[nearest];
                stack[sp++] = n.child[nearer ? nearest : i];
                nearest = nearer ? i : nearest;
            }
            current = n.child[nearest];
        }
        {
            const std::uint32_t first = (current & ~kLeafBit) >> kCountBits, count = current & kCountMask;
            for (std::uint32_t j = 0; 4 * j < count; ++j)
                if (pr.hit(packets[first + j], laneMask(count, j), ray.tMin, ray.tMax, t, u, v)) return true;
        }
    pop:
        if (sp == 0) return false;
        current = stack[--sp];
    }
}

// ---- packets of 8 rays -------------------------------------------------------------------------

// The 8-lane code takes and returns 32-byte vectors in inline functions only; GCC's note on their
// ABI without AVX does not apply (it reports it at the end of the file: silenced to the end).
#pragma GCC diagnostic ignored "-Wpsabi"

namespace {

/// Eight lanes (GCC/Clang vector extensions).
typedef float F8 __attribute__((vector_size(32)));
typedef std::int32_t I8 __attribute__((vector_size(32)));
constexpr std::int32_t kAbs = 0x7fffffff;  ///< the bits of |x|

/// A packet's rays, lane i = ray i: what the traversal loads into vectors (and turns into the
/// per-ray constants of BoxRay and WatertightRay, with the same operations, 8 lanes at a time).
struct PacketIn {
    alignas(32) float o[3][8], d[3][8], tMin[8], tMax[8];
    int nearRow[3], farRow[3], kx, ky, kz;  // the same for every ray of the packet
    int count;
};
struct PacketOut {
    alignas(32) float t[8], u[8], v[8];
    alignas(32) std::int32_t slot[8];
};

/// A far child on the packet's stack: its entry distance per ray (+inf for rays that miss it).
struct PacketEntry {
    F8 tNear;
    std::uint32_t ref;
};

namespace base {
#if defined(__SSE2__) && !defined(PRISM_NO_SIMD)
inline unsigned bits2(I8 m) {
    __m128 lo, hi;
    __builtin_memcpy(&lo, &m, 16);
    __builtin_memcpy(&hi, reinterpret_cast<const char*>(&m) + 16, 16);
    return unsigned(_mm_movemask_ps(lo) | (_mm_movemask_ps(hi) << 4));
}
#define PRISM_PACKET_BITS(m) bits2(m)
#else
inline unsigned bitsScalar(I8 m) {
    unsigned b = 0;
    for (int i = 0; i < 8; ++i) b |= unsigned(m[i] != 0) << i;
    return b;
}
#define PRISM_PACKET_BITS(m) bitsScalar(m)
#endif
#include "raycast/bvh_packet.inc"
#undef PRISM_PACKET_BITS
}  // namespace base

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(PRISM_NO_SIMD)
#define PRISM_PACKET_AVX2 1
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
#define PRISM_PACKET_BITS(m) unsigned(_mm256_movemask_ps(reinterpret_cast<__m256>(m)))
#include "raycast/bvh_packet.inc"
#undef PRISM_PACKET_BITS
}  // namespace avx2
#pragma GCC pop_options
#endif

}  // namespace

unsigned Bvh::intersect8(Ray* rays, BvhHit* hits, int count, bool useAvx2) const {
    count = std::clamp(count, 0, 8);
    if (nodes_.empty() || count == 0) return 0;
    // Lane i = ray i (unused lanes repeat ray 0 and are masked out). One traversal needs the
    // same direction signs (BoxRay's near rows) and the same dominant axis (WatertightRay's kz)
    // for all rays; otherwise (or with an invalid ray) the rays are cast one by one.
    PacketIn in;
    unsigned signs = 0;
    int kz = 0;
    bool coherent = true;
    for (int i = 0; i < 8 && coherent; ++i) {
        const Ray& r = rays[i < count ? i : 0];
        const float ax = std::abs(r.dir.x), ay = std::abs(r.dir.y), az = std::abs(r.dir.z);
        const int k = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);  // as WatertightRay
        const unsigned s = unsigned(std::signbit(r.dir.x)) | unsigned(std::signbit(r.dir.y)) << 1 |
                           unsigned(std::signbit(r.dir.z)) << 2;
        if (i == 0) signs = s, kz = k;
        coherent = validRay(r) && s == signs && k == kz;
        for (int a = 0; a < 3; ++a) in.o[a][i] = r.origin[a], in.d[a][i] = r.dir[a];
        in.tMin[i] = r.tMin, in.tMax[i] = r.tMax;
    }
    if (!coherent) {
        unsigned mask = 0;
        for (int i = 0; i < count; ++i)
            if (intersect(rays[i], hits[i])) mask |= 1u << i;
        return mask;
    }
    // BoxRay's rows: a negative direction (or -0, which it replaces by -1e-18) enters at the upper bound.
    for (int a = 0; a < 3; ++a) {
        const int neg = int(signs >> a & 1u);
        in.nearRow[a] = 2 * a + neg;
        in.farRow[a] = 2 * a + 1 - neg;
    }
    in.kz = kz;
    in.kx = (kz + 1) % 3;
    in.ky = (in.kx + 1) % 3;
    if (signs >> kz & 1u) std::swap(in.kx, in.ky);  // as WatertightRay: keep the winding
    in.count = count;
    PacketOut out;
#if !defined(PRISM_PACKET_AVX2)
    (void)useAvx2;
#endif
#if defined(PRISM_PACKET_AVX2)
    static const bool haveAvx2 = __builtin_cpu_supports("avx2");
    if (haveAvx2 && useAvx2)
        avx2::traverse8(nodes_.data(), packets_.data(), in, out);
    else
#endif
        base::traverse8(nodes_.data(), packets_.data(), in, out);
    unsigned mask = 0;
    for (int i = 0; i < count; ++i) {
        if (out.slot[i] < 0) continue;
        rays[i].tMax = out.t[i];
        hits[i] = {out.t[i], out.u[i], out.v[i], primIds_[std::size_t(out.slot[i])]};
        mask |= 1u << i;
    }
    return mask;
}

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
