// The watertight ray-triangle test on one ray and one triangle: ray_kernels.h's lane body at
// width 1, so intersectWatertight() and the BVH's kernels run the same operations and give the
// same bits.
#pragma once

#include "prism/raycast/intersect.h"
#include "raycast/ray_kernels.h"

namespace prism::detail {

/// On a hit with t in [tMin, tMax] writes t and the weights of p1 (u) and p2 (v).
inline bool watertight(const WatertightRay& r, const Vec3& p0, const Vec3& p1, const Vec3& p2, float tMin,
                       float tMax, float& tOut, float& uOut, float& vOut) {
    using F = simd::Float<1>;
    const F p[9] = {p0[r.kx], p0[r.ky], p0[r.kz], p1[r.kx], p1[r.ky], p1[r.kz], p2[r.kx], p2[r.ky], p2[r.kz]};
    const raykernels::Shear<1> s{r.origin[r.kx], r.origin[r.ky], r.origin[r.kz], r.sx, r.sy, r.sz};
    const raykernels::TriangleHit<1> h = raykernels::watertight<1>(p, s, tMin, tMax, 1u);
    if (!h.hit[0]) return false;
    tOut = h.t[0];
    uOut = h.u[0];
    vOut = h.v[0];
    return true;
}

}  // namespace prism::detail
