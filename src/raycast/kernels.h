// The BVH's traversals, written once over the lane types and compiled once per SIMD path
// (kernels_scalar.cpp, kernels_avx2.cpp, kernels_avx512.cpp include this header and nothing
// else of the renderer's code): single-ray closest hit and any hit (4 lanes: a wide node's
// children, a packet's triangles) and packets of rays (a lane per ray). Only plain data crosses
// in and out (raycast/traversal.h), so the path units share no inline code with the rest of the
// library that could be compiled with the wrong instruction set.
#pragma once

#include <cstdint>

#include "raycast/ray_kernels.h"
#include "raycast/traversal.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

using detail::BvhArrays;
using detail::PacketIn;
using detail::PacketOut;
using detail::RayIn;
using detail::RayOut;
constexpr std::uint32_t kLeafBit = Bvh::kLeafBit;
constexpr int kCountBits = Bvh::kCountBits;
constexpr std::uint32_t kCountMask = (1u << kCountBits) - 1;
constexpr int kStackSize = detail::kBvhStackSize;

inline int lowestBit(unsigned m) { return __builtin_ctz(m); }
inline float absf(float x) { return __builtin_fabsf(x); }

/// The limit boxes are culled against once a hit at tMax is known: a little beyond it (2^-16
/// relative), so a box holding a triangle at exactly tMax is still opened although its entry
/// distance and the triangle's t are rounded differently. Ties between triangles then never
/// depend on the order the boxes are visited in (what keeps packets = single rays).
template <int N> inline Float<N> cullLimit(Float<N> t) { return t + simd::abs(t) * Float<N>(0x1p-16f); }

/// The lanes in use in packet j (0-based) of a leaf of `count` triangles.
inline unsigned laneMask(std::uint32_t count, std::uint32_t j) {
    const std::uint32_t left = count - 4 * j;
    return left >= 4 ? 0xfu : (1u << left) - 1;
}

/// The corners of a packet's 4 triangles on the axes kx, ky, kz (watertight's order).
inline void packetCorners(const Bvh::Packet& p, int kx, int ky, int kz, Float<4> (&c)[9]) {
    for (int k = 0; k < 3; ++k) {
        c[3 * k] = Float<4>::load(p.corner[3 * k + kx]);
        c[3 * k + 1] = Float<4>::load(p.corner[3 * k + ky]);
        c[3 * k + 2] = Float<4>::load(p.corner[3 * k + kz]);
    }
}

// ---- single rays: 4 lanes, a wide node's children or a packet's triangles ----------------------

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
inline RayOut intersect1(const BvhArrays& bvh, const RayIn& ray) {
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
inline bool occluded1(const BvhArrays& bvh, const RayIn& ray) {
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

// ---- packets: a lane per ray ---------------------------------------------------------------------

/// A far child on the packet's stack: its entry distance per ray (+inf for rays that miss it).
template <int W> struct PacketEntry {
    Float<W> tNear;
    std::uint32_t ref;
};

/// The closest hits of the W-lane packet `in` (in.count rays): per lane t, u, v and the slot
/// (4 packet + lane) of the triangle, or slot -1. Each lane runs intersect1's operations on its
/// ray, so the hits have its bits; an equal t goes to the later input triangle, as there.
template <int W> inline void intersectPacket(const BvhArrays& bvh, const PacketIn& in, PacketOut& out) {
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

inline void intersect8(const BvhArrays& bvh, const PacketIn& in, PacketOut& out) { intersectPacket<8>(bvh, in, out); }

/// This path's table.
constexpr detail::BvhKernels kernels(SimdPath path) { return {path, &intersect1, &occluded1, &intersect8}; }

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
