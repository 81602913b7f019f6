// The ray caster's two tests, each written once over the lane types (src/simd/lanes.h): the
// ray-box slab test and the watertight ray-triangle test (Woop, Benthin, Wald, JCGT 2013). The
// lanes are whatever the caller needs: one ray against a wide node's 4 children or a packet's 4
// triangles (single-ray traversal), 8 or 16 rays against one box or triangle (packets), or one
// ray against one triangle (intersectWatertight). Each lane runs the same IEEE operations in the
// same order on every path and at every width (no FMA, true divisions), so a hit has the same
// bits whichever kernel found it.
#pragma once

#include "simd/lanes.h"

namespace prism::raykernels {
inline namespace PRISM_LANES_NS {

using simd::Float;
using simd::Int;
using simd::Mask;

/// 1 + 2 gamma(3): widens a slab's far t so rounding never rejects a box the ray touches.
constexpr float kWiden = 1.0f + 2.0f * (3.0f * 0x1p-24f) / (1.0f - 3.0f * 0x1p-24f);

/// The box test's reciprocal direction: a zero (or tiny) component replaced by +-1e-18 first, so
/// no 0 * inf NaN arises (Embree does the same).
template <int N> inline Float<N> slabInverse(Float<N> d) {
    const Float<N> tiny(1e-18f);
    return Float<N>(1.0f) / simd::select(simd::abs(d) < tiny, simd::copysign(tiny, d), d);
}

/// Slabs (Kay and Kajiya) per lane: near / far are the box's bounds on each axis in the order the
/// ray meets them (the lower bound first for a positive direction), o and inv the ray's origin
/// and slabInverse(direction). Gives the entry distance (clipped below by tMin) and the widened
/// exit distance; the ray enters the box within [tMin, limit] when tNear <= min(tFar, limit).
/// (lo - o) * inv <= (hi - o) * inv for inv > 0 exactly, since rounding is monotonic: no min/max
/// per axis is needed.
template <int N> struct Slab {
    Float<N> tNear, tFar;
};
template <int N>
inline Slab<N> slab(const Float<N> (&near)[3], const Float<N> (&far)[3], const Float<N> (&o)[3], const Float<N> (&inv)[3],
                    Float<N> tMin) {
    const Float<N> nx = (near[0] - o[0]) * inv[0];
    const Float<N> ny = (near[1] - o[1]) * inv[1];
    const Float<N> nz = (near[2] - o[2]) * inv[2];
    const Float<N> fx = (far[0] - o[0]) * inv[0];
    const Float<N> fy = (far[1] - o[1]) * inv[1];
    const Float<N> fz = (far[2] - o[2]) * inv[2];
    return {simd::max(simd::max(nx, ny), simd::max(nz, tMin)), simd::min(simd::min(fx, fy), fz) * Float<N>(kWiden)};
}
template <int N> inline Mask<N> slabEnters(const Slab<N>& s, Float<N> limit) { return s.tNear <= simd::min(s.tFar, limit); }

/// The watertight test's per-ray constants (WatertightRay): the origin on the sheared axes and
/// the shear.
template <int N> struct Shear {
    Float<N> okx, oky, okz, sx, sy, sz;
};
/// dx, dy, dz: the direction's components on the axes kx, ky, kz.
template <int N> inline Shear<N> shear(Float<N> okx, Float<N> oky, Float<N> okz, Float<N> dx, Float<N> dy, Float<N> dz) {
    return {okx, oky, okz, dx / dz, dy / dz, Float<N>(1.0f) / dz};
}

template <int N> struct TriangleHit {
    Mask<N> hit;
    Float<N> t, u, v;  ///< u, v: the weights of the 2nd and 3rd corners
};
/// p: the corners' coordinates on the ray's axes: a.kx, a.ky, a.kz, b.kx, ..., c.kz. A hit has no
/// edge function of the other sign and t in [tMin, tMax]; an edge function that rounds to exactly
/// 0 is recomputed in double (the products are exact there), so a ray through a shared edge or
/// vertex always hits one of the triangles that share it. `valid`: the lanes worth that
/// recomputation.
template <int N>
inline TriangleHit<N> watertight(const Float<N> (&p)[9], const Shear<N>& r, Float<N> tMin, Float<N> tMax, unsigned valid) {
    // Vertices relative to the origin, sheared so the ray runs along +z.
    const Float<N> az0 = p[2] - r.okz, bz0 = p[5] - r.okz, cz0 = p[8] - r.okz;
    const Float<N> ax = (p[0] - r.okx) - r.sx * az0, ay = (p[1] - r.oky) - r.sy * az0;
    const Float<N> bx = (p[3] - r.okx) - r.sx * bz0, by = (p[4] - r.oky) - r.sy * bz0;
    const Float<N> cx = (p[6] - r.okx) - r.sx * cz0, cy = (p[7] - r.oky) - r.sy * cz0;
    // 2D edge functions: u for edge bc (weight of a), v for ca (b), w for ab (c).
    Float<N> u = cx * by - cy * bx;
    Float<N> v = ax * cy - ay * cx;
    Float<N> w = bx * ay - by * ax;
    const Float<N> zero(0.0f);
    const unsigned zeros = simd::bits((u == zero) | (v == zero) | (w == zero)) & valid;
    if (zeros) [[unlikely]] {
        for (int i = 0; i < N; ++i) {
            if (!(zeros >> i & 1u)) continue;
            u.set(i, float(double(cx[i]) * double(by[i]) - double(cy[i]) * double(bx[i])));
            v.set(i, float(double(ax[i]) * double(cy[i]) - double(ay[i]) * double(cx[i])));
            w.set(i, float(double(bx[i]) * double(ay[i]) - double(by[i]) * double(ax[i])));
        }
    }
    // Inside when no edge function has the other sign (NaN lanes fail both).
    const Mask<N> allPos = (u >= zero) & (v >= zero) & (w >= zero);
    const Mask<N> allNeg = (u <= zero) & (v <= zero) & (w <= zero);
    const Float<N> det = (u + v) + w;
    // The scaled hit distance; one division gives t.
    const Float<N> tScaled = (u * (r.sz * az0) + v * (r.sz * bz0)) + w * (r.sz * cz0);
    const Float<N> inv = Float<N>(1.0f) / det;
    const Float<N> t = tScaled * inv;
    const Mask<N> hit = (allPos | allNeg) & (det != zero) & (t >= tMin) & (t <= tMax);
    return {hit, t, v * inv, w * inv};
}

}  // inline namespace PRISM_LANES_NS
}  // namespace prism::raykernels
