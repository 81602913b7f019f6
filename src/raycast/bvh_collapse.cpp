// The BVH's phase 3: the binary SAH tree collapsed into 4-wide nodes (each wide node opens its
// largest interior children until it has four), laid out depth first; the parts below the top
// collapse in parallel and are then moved into place (ParallelCollapser), the same nodes as a
// serial collapse.
#include <array>
#include <cstring>

#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "raycast/bvh_build.h"

namespace prism::bvhbuild {

namespace {

void initEmpty(Bvh::Node& n) {
    std::memset(&n, 0, sizeof n);  // the padding too: the node's bytes are all defined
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

/// Gives binary leaf `n` its packets and returns its wide child reference.
std::uint32_t leafRef(const Node2& n, std::vector<LeafSpan>& leaves, std::uint32_t& packets) {
    leaves.push_back({n.index, n.count, packets});
    const std::uint32_t ref = kLeafBit | (packets << kCountBits) | n.count;
    packets += (n.count + 3) / 4;
    return ref;
}

/// The children of the wide node over binary node b: b's two and, while it has fewer than 4,
/// the interior child with the largest surface area (the one a ray is most likely to enter)
/// opened. Returns how many.
std::size_t openKids(const Node2* bin, std::uint32_t b, std::array<std::uint32_t, 4>& kids) {
    auto area = [](const Node2& n) { return Aabb{n.lo, n.hi}.surfaceArea(); };
    kids = {bin[b].index, bin[b].index + 1, 0, 0};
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
    return n;
}

/// Collapses the binary tree below b into 4-wide nodes (openKids), laid out depth first.
template <typename NodeVector> struct Collapser {
    const Node2* bin;
    NodeVector& wide;
    std::vector<LeafSpan>& leaves;
    std::uint32_t packets = 0;

    std::uint32_t collapse(std::uint32_t b) {
        std::array<std::uint32_t, 4> kids;
        const std::size_t n = openKids(bin, b, kids);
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

/// The same collapse, in parallel: the wide nodes over the top's binary nodes are few; below
/// them, every interior child that lies in a phase-2 subtree (a "unit") is collapsed on its
/// own, into its own arrays, by the pool. The top's nodes are then laid out by the same depth-
/// first walk, each unit taking the node and packet ranges its serial collapse would have taken
/// at that point, and the units are copied in with their references moved by those offsets:
/// the same nodes and packets, bit for bit, as Collapser from the root.
struct ParallelCollapser {
    const Node2* bin;
    std::uint32_t topCount;                    // binary nodes [0, topCount) are the top's...
    const std::vector<std::uint32_t>& subtreeOf;  // ... but those that are subtree i's root (else ~0u)
    const std::vector<std::uint32_t>& base;    // subtree i's other nodes: [base[i], base[i] + used[i])
    const std::vector<std::uint32_t>& used;

    struct Unit {
        std::uint32_t root = 0, nodeOffset = 0, packetOffset = 0;
        std::uint32_t scratch = 0, bound = 0;  // its range in the scratch array: at most `bound` nodes
        std::uint32_t nodes = 0, packets = 0;
        std::vector<LeafSpan> leaves;
    };
    std::vector<Unit> units;
    std::uint32_t topNodes = 0, scratchSize = 0;
    std::vector<LeafSpan> topLeaves;
    std::uint32_t nodeCount = 0, packetCount = 0;
    std::size_t nextUnit = 0;

    bool inUnit(std::uint32_t b) const { return b >= topCount || subtreeOf[b] != ~0u; }
    /// The subtree that binary node b (inUnit) lies in.
    std::size_t subtree(std::uint32_t b) const {
        if (b < topCount) return subtreeOf[b];
        return std::size_t(std::upper_bound(base.begin(), base.end(), b) - base.begin()) - 1;
    }
    /// Finds the units below the top node b, in depth-first order, and their scratch ranges:
    /// a unit has at most as many wide nodes as its subtree has interior binary nodes.
    void plan(std::uint32_t b) {
        std::array<std::uint32_t, 4> kids;
        const std::size_t n = openKids(bin, b, kids);
        ++topNodes;
        for (std::size_t i = 0; i < n; ++i) {
            if (bin[kids[i]].count > 0) continue;
            if (inUnit(kids[i])) {
                Unit& unit = units.emplace_back();
                unit.root = kids[i];
                unit.scratch = scratchSize;
                unit.bound = used[subtree(kids[i])] / 2 + 1;
                scratchSize += unit.bound;
            } else {
                plan(kids[i]);
            }
        }
    }
    /// Wide nodes written in place into a range of an array.
    struct Sink {
        Bvh::Node* p;
        std::uint32_t n = 0;
        std::size_t size() const { return n; }
        void emplace_back() { ++n; }
        Bvh::Node& operator[](std::size_t i) { return p[i]; }
    };
    void collapseUnit(std::size_t u, Bvh::Node* scratch) {
        Unit& unit = units[u];
        Sink sink{scratch + unit.scratch};
        Collapser<Sink> c{bin, sink, unit.leaves};
        c.collapse(unit.root);
        PRISM_CHECK(sink.n <= unit.bound);
        unit.nodes = sink.n;
        unit.packets = c.packets;
    }
    /// Lays out the top node b and the ranges of the units below it (after collapseUnit).
    std::uint32_t place(std::uint32_t b, Bvh::Node* wide) {
        std::array<std::uint32_t, 4> kids;
        const std::size_t n = openKids(bin, b, kids);
        const std::uint32_t self = nodeCount++;
        initEmpty(wide[self]);
        for (std::size_t i = 0; i < n; ++i) {
            const Node2& c = bin[kids[i]];
            setChildBox(wide[self], int(i), c.lo, c.hi);
            std::uint32_t ref;
            if (c.count > 0) {
                ref = leafRef(c, topLeaves, packetCount);
            } else if (inUnit(kids[i])) {
                Unit& unit = units[nextUnit++];
                unit.nodeOffset = ref = nodeCount;
                unit.packetOffset = packetCount;
                nodeCount += unit.nodes;
                packetCount += unit.packets;
            } else {
                ref = place(kids[i], wide);
            }
            wide[self].child[i] = ref;
        }
        return self;
    }
    /// Copies unit u's nodes to their place, its references moved; moves its leaves' packets.
    void copyUnit(std::size_t u, const Bvh::Node* scratch, Bvh::Node* wide) {
        Unit& unit = units[u];
        for (std::uint32_t j = 0; j < unit.nodes; ++j) {
            Bvh::Node& node = wide[unit.nodeOffset + j];
            std::memcpy(&node, &scratch[unit.scratch + j], sizeof node);  // the padding too (initEmpty's zeros)
            for (std::uint32_t& ref : node.child) {
                if (ref == Bvh::kEmpty) continue;
                ref += ref & kLeafBit ? unit.packetOffset << kCountBits : unit.nodeOffset;
            }
        }
        for (LeafSpan& leaf : unit.leaves) leaf.packet += unit.packetOffset;
    }
};

}  // namespace

CollapsedTree collapse(const Node2* bin, std::uint32_t topCount, const std::vector<std::uint32_t>& subtreeOf,
                       const std::vector<std::uint32_t>& base, const std::vector<std::uint32_t>& used, ThreadPool& pool,
                       WideNodes& wide) {
    ParallelCollapser pc{bin, topCount, subtreeOf, base, used};
    if (bin[0].count > 0) {
        // A single leaf.
        wide.resize(1);
        initEmpty(wide[0]);
        setChildBox(wide[0], 0, bin[0].lo, bin[0].hi);
        wide[0].child[0] = leafRef(bin[0], pc.topLeaves, pc.packetCount);
    } else if (pc.inUnit(0)) {
        // The root is a subtree's (a small mesh): collapsed here, as one unit.
        wide.reserve(used[0] / 2 + 1);
        Collapser<WideNodes> c{bin, wide, pc.topLeaves};
        c.collapse(0);
        pc.packetCount = c.packets;
    } else {
        // The units into one scratch array (freed whole: its pages go back to the system).
        pc.plan(0);
        RawArray<Bvh::Node> scratch(pc.scratchSize);
        pool.parallelFor(int(pc.units.size()), [&](int u, int) { pc.collapseUnit(std::size_t(u), scratch.data()); });
        std::size_t total = pc.topNodes;
        for (const auto& unit : pc.units) total += unit.nodes;
        wide.resize(total);
        pc.place(0, wide.data());
        pool.parallelFor(int(pc.units.size()), [&](int u, int) { pc.copyUnit(std::size_t(u), scratch.data(), wide.data()); });
    }
    CollapsedTree out;
    out.packets = pc.packetCount;
    out.leaves.reserve(pc.units.size() + 1);
    out.leaves.push_back(std::move(pc.topLeaves));
    for (auto& unit : pc.units) out.leaves.push_back(std::move(unit.leaves));
    return out;
}

}  // namespace prism::bvhbuild
