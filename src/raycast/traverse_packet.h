// Packet traversal of the BVH: W rays at once, a lane per ray, against each box and triangle.
// Compiled once per SIMD path (kernels.h).
#pragma once

#include "raycast/traverse_common.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

/// A far child on the packet's stack: its entry distance per ray (+inf for rays that miss it).
template <int W> struct PacketEntry {
    Float<W> tNear;
    std::uint32_t ref;
};

/// The closest hits of the W-lane packet `in` (in.count rays): per lane t, u, v and the slot
/// (4 packet + lane) of the triangle, or slot -1. Each lane runs intersect1's operations on its
/// ray, so the hits have its bits; an equal t goes to the later input triangle, as there.
template <int W> inline void intersectPacket(const BvhArrays& tree, const PacketIn& in, PacketOut& out) {
    const BvhArrays bvh = tree;  // the pointers in registers: stores to the stack cannot alias them
    using F = Float<W>;
    using I = Int<W>;
    const unsigned lanes = in.count >= 32 ? ~0u : (1u << in.count) - 1;
    const int nr0 = in.nearRow[0], nr1 = in.nearRow[1], nr2 = in.nearRow[2];
    const int fr0 = in.farRow[0], fr1 = in.farRow[1], fr2 = in.farRow[2];
    const int kx = in.kx, ky = in.ky, kz = in.kz;
    F o[3], d[3], inv[3];
    for (int a = 0; a < 3; ++a) {
        o[a] = F::load(in.o[a]);
        d[a] = F::load(in.d[a]);
        inv[a] = slabInverse(d[a]);
    }
    const Shear<W> s = shear(o[kx], o[ky], o[kz], d[kx], d[ky], d[kz]);
    const F tMin = F::load(in.tMin);
    F tMax = F::load(in.tMax);
    const F inf(detail::kBvhInf);
    F hitU(0.0f), hitV(0.0f), tCull = tMax;
    I hitSlot(-1), hitPrim(-1);  // hitPrim: the input triangle of hitSlot (< 2^27: fits)
    PacketEntry<W> stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    for (;;) {
        while (!(current & kLeafBit)) {
            const Bvh::Node& n = bvh.nodes[current];
            // Each child's box against the W rays.
            F near[4];
            float key[4];
            unsigned hitChildren = 0;
            for (int c = 0; c < 4; ++c) {
                if (n.child[c] == Bvh::kEmpty) continue;
                const F nb[3] = {F(n.bounds[nr0][c]), F(n.bounds[nr1][c]), F(n.bounds[nr2][c])};
                const F fb[3] = {F(n.bounds[fr0][c]), F(n.bounds[fr1][c]), F(n.bounds[fr2][c])};
                const Slab<W> sl = slab(nb, fb, o, inv, tMin);
                const Mask<W> enter = slabEnters(sl, tCull);
                if (!(simd::bits(enter) & lanes)) continue;
                near[c] = simd::select(enter, sl.tNear, inf);
                key[c] = simd::hmin(near[c]);
                hitChildren |= 1u << c;
            }
            if (hitChildren == 0) goto pop;
            // Nearest (by the packet's smallest entry distance) next, the others pushed far to near.
            int order[4], m = 0;
            for (unsigned h = hitChildren; h; h &= h - 1) {
                const int c = lowestBit(h);
                int j = m++;
                while (j > 0 && key[order[j - 1]] < key[c]) {
                    order[j] = order[j - 1];
                    --j;
                }
                order[j] = c;
            }
            for (int j = 0; j + 1 < m; ++j) stack[sp++] = {near[order[j]], n.child[order[j]]};
            current = n.child[order[m - 1]];
        }
        {
            // Leaf: each triangle against the W rays.
            const std::uint32_t firstPacket = (current & ~kLeafBit) >> kCountBits, triCount = current & kCountMask;
            for (std::uint32_t j = 0; j < triCount; ++j) {
                const Bvh::Packet& p = bvh.packets[firstPacket + j / 4];
                const std::uint32_t lane = j % 4;
                const F c[9] = {F(p.corner[kx][lane]),     F(p.corner[ky][lane]),     F(p.corner[kz][lane]),
                                F(p.corner[3 + kx][lane]), F(p.corner[3 + ky][lane]), F(p.corner[3 + kz][lane]),
                                F(p.corner[6 + kx][lane]), F(p.corner[6 + ky][lane]), F(p.corner[6 + kz][lane])};
                const TriangleHit<W> h = watertight(c, s, tMin, tMax, lanes);
                const int slot = int(4 * (firstPacket + j / 4) + lane);
                const I primV(std::int32_t(bvh.primIds[slot]));
                const Mask<W> ok = h.hit & ((h.t < tMax) | (primV > hitPrim));
                if (!(simd::bits(ok) & lanes)) continue;
                tMax = simd::select(ok, h.t, tMax);
                hitU = simd::select(ok, h.u, hitU);
                hitV = simd::select(ok, h.v, hitV);
                hitSlot = simd::select(ok, I(slot), hitSlot);
                hitPrim = simd::select(ok, primV, hitPrim);
                tCull = simd::select(ok, cullLimit(h.t), tCull);
            }
        }
    pop:
        for (;;) {
            if (sp == 0) {
                tMax.store(out.t);
                hitU.store(out.u);
                hitV.store(out.v);
                hitSlot.store(out.slot);
                return;
            }
            const PacketEntry<W>& e = stack[--sp];
            if (simd::bits(e.tNear <= tCull) & lanes) {
                current = e.ref;
                break;
            }
        }
    }
}

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
