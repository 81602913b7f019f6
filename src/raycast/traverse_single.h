// Single-ray traversal of the BVH, closest hit and any hit: one ray against a wide node's 4
// children and a leaf packet's 4 triangles, 4 lanes. Compiled once per SIMD path (kernels.h).
#pragma once

#include "raycast/traverse_common.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

/// One ray's constants for both tests, broadcast to 4 lanes once per ray.
struct SingleRay {
    Float<4> o[3], inv[3], tMin;
    int nearRow[3], farRow[3];
    int kx, ky, kz;
    Shear<4> s;
    explicit SingleRay(const RayIn& r) : tMin(r.tMin), kx(r.kx), ky(r.ky), kz(r.kz) {
        for (int k = 0; k < 3; ++k) {
            const float inverse = slabInverse(Float<1>(r.d[k]))[0];
            o[k] = Float<4>(r.o[k]);
            inv[k] = Float<4>(inverse);
            nearRow[k] = 2 * k + (inverse < 0.0f ? 1 : 0);
            farRow[k] = 2 * k + (inverse < 0.0f ? 0 : 1);
        }
        const Shear<1> s1 = shear(Float<1>(r.o[kx]), Float<1>(r.o[ky]), Float<1>(r.o[kz]), Float<1>(r.d[kx]),
                                  Float<1>(r.d[ky]), Float<1>(r.d[kz]));
        s = {Float<4>(s1.okx[0]), Float<4>(s1.oky[0]), Float<4>(s1.okz[0]), Float<4>(s1.sx[0]), Float<4>(s1.sy[0]),
             Float<4>(s1.sz[0])};
    }
    /// A bit per child of n whose box the ray enters within [tMin, limit]; the entry distances.
    unsigned boxes(const Bvh::Node& n, Float<4> limit, float* tNear) const {
        const Float<4> near[3] = {Float<4>::load(n.bounds[nearRow[0]]), Float<4>::load(n.bounds[nearRow[1]]),
                                  Float<4>::load(n.bounds[nearRow[2]])};
        const Float<4> far[3] = {Float<4>::load(n.bounds[farRow[0]]), Float<4>::load(n.bounds[farRow[1]]),
                                 Float<4>::load(n.bounds[farRow[2]])};
        const Slab<4> sl = slab(near, far, o, inv, tMin);
        sl.tNear.store(tNear);
        return simd::bits(slabEnters(sl, limit));
    }
    /// The lanes of `valid` whose triangles the ray hits within [tMin, tMax]; their t, u, v.
    unsigned triangles(const Bvh::Packet& p, unsigned valid, float tMax, float* t, float* u, float* v) const {
        Float<4> c[9];
        packetCorners(p, kx, ky, kz, c);
        const TriangleHit<4> h = watertight(c, s, tMin, Float<4>(tMax), valid);
        const unsigned mask = simd::bits(h.hit) & valid;
        if (mask) {
            h.t.store(t);
            h.u.store(u);
            h.v.store(v);
        }
        return mask;
    }
};

struct StackEntry {
    std::uint32_t ref;
    float t;
};

/// The closest hit: front to back, the nearest child first, every hit shortening the ray. An
/// equal t goes to the later triangle of the input (its index), so the result depends neither on
/// the order the leaves were visited in (packets) nor on the tree: a BVH over any subsequence of
/// the triangles resolves a tie between two of them alike (sort-last ray casting).
inline RayOut intersect1(const BvhArrays& tree, const RayIn& ray) {
    const BvhArrays bvh = tree;  // the pointers in registers: stores to the stack cannot alias them
    const SingleRay sr(ray);
    float tMax = ray.tMax;
    RayOut out{0.0f, 0.0f, 0.0f, -1};
    Float<4> tCull(cullLimit(Float<1>(tMax))[0]);
    StackEntry stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    alignas(16) float tNear[4];
    for (;;) {
        // Down: through interior nodes, nearest child first, the others pushed far to near.
        while (!(current & kLeafBit)) {
            const Bvh::Node& n = bvh.nodes[current];
            unsigned mask = sr.boxes(n, tCull, tNear);
            if (mask == 0) goto pop;
            int i = lowestBit(mask);
            mask &= mask - 1;
            if (mask == 0) {
                current = n.child[i];
                continue;
            }
            const int j = lowestBit(mask);
            if ((mask & (mask - 1)) == 0) {
                // Exactly two (the common case): the nearer next, the farther pushed.
                const bool jFirst = tNear[j] < tNear[i];
                stack[sp++] = jFirst ? StackEntry{n.child[i], tNear[i]} : StackEntry{n.child[j], tNear[j]};
                current = jFirst ? n.child[j] : n.child[i];
                continue;
            }
            const unsigned rest = mask & (mask - 1);  // hit children after i and j
            if ((rest & (rest - 1)) == 0) {
                // Exactly three: a sorting network, far to near; the nearest next.
                const int k = lowestBit(rest);
                StackEntry a{n.child[i], tNear[i]}, b{n.child[j], tNear[j]}, c{n.child[k], tNear[k]}, x;
                if (a.t < b.t) x = a, a = b, b = x;
                if (b.t < c.t) x = b, b = c, c = x;
                if (a.t < b.t) x = a, a = b, b = x;
                stack[sp++] = a;
                stack[sp++] = b;
                current = c.ref;
                continue;
            }
            // Four: sorted by entry distance (insertion sort, descending: the nearest last).
            StackEntry hits[4];
            int count = 0;
            for (;;) {
                const StackEntry e{n.child[i], tNear[i]};
                int k = count++;
                while (k > 0 && hits[k - 1].t < e.t) {
                    hits[k] = hits[k - 1];
                    --k;
                }
                hits[k] = e;
                if (mask == 0) break;
                i = lowestBit(mask);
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
                unsigned mask = sr.triangles(bvh.packets[first + j], laneMask(count, j), tMax, t, u, v);
                while (mask) {
                    const int i = lowestBit(mask);
                    mask &= mask - 1;
                    const int slot = int(4 * (first + j)) + i;
                    if (t[i] < tMax || (t[i] == tMax && (out.slot < 0 || bvh.primIds[slot] > bvh.primIds[out.slot]))) {
                        tMax = out.t = t[i];
                        out.u = u[i];
                        out.v = v[i];
                        out.slot = slot;
                        tCull = Float<4>(cullLimit(Float<1>(tMax))[0]);
                    }
                }
            }
        }
    pop:
        // Pop the next node that is still nearer than the closest hit.
        for (;;) {
            if (sp == 0) return out;
            const StackEntry e = stack[--sp];
            if (e.t <= tCull[0]) {
                current = e.ref;
                break;
            }
        }
    }
}

/// Any hit: returns at the first one found. The order only matters for finding one early: the
/// nearest hit child is entered next (an occluder near the ray's origin is found without
/// visiting the far ones), the others are pushed unsorted. No hit shortens the ray, so every
/// pushed child is still within [tMin, tMax] when popped.
inline bool occluded1(const BvhArrays& tree, const RayIn& ray) {
    const BvhArrays bvh = tree;  // the pointers in registers: stores to the stack cannot alias them
    const SingleRay sr(ray);
    const Float<4> limit(ray.tMax);
    std::uint32_t stack[kStackSize];
    int sp = 0;
    std::uint32_t current = 0;
    alignas(16) float tNear[4];
    alignas(16) float t[4], u[4], v[4];
    for (;;) {
        while (!(current & kLeafBit)) {
            const Bvh::Node& n = bvh.nodes[current];
            unsigned mask = sr.boxes(n, limit, tNear);
            if (mask == 0) goto pop;
            int nearest = lowestBit(mask);
            mask &= mask - 1;
            while (mask) {
                const int i = lowestBit(mask);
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
                if (sr.triangles(bvh.packets[first + j], laneMask(count, j), ray.tMax, t, u, v)) return true;
        }
    pop:
        if (sp == 0) return false;
        current = stack[--sp];
    }
}

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
