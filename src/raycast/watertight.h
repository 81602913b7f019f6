// The watertight ray-triangle kernel (Woop, Benthin, Wald, JCGT 2013), inline so the BVH's leaf
// loop and the public intersectWatertight() run the same instructions and give the same bits.
#pragma once

#include "prism/raycast/intersect.h"

namespace prism::detail {

/// On a hit with t in [tMin, tMax] writes t and the weights of p1 (u) and p2 (v).
inline bool watertight(const WatertightRay& r, const Vec3& p0, const Vec3& p1, const Vec3& p2, float tMin,
                       float tMax, float& tOut, float& uOut, float& vOut) {
    // Vertices relative to the origin.
    const Vec3 a = p0 - r.origin, b = p1 - r.origin, c = p2 - r.origin;
    // Shear so the ray runs along +z; (x, y) is the projection onto the plane it pierces.
    const float az0 = a[r.kz], bz0 = b[r.kz], cz0 = c[r.kz];
    const float ax = a[r.kx] - r.sx * az0, ay = a[r.ky] - r.sy * az0;
    const float bx = b[r.kx] - r.sx * bz0, by = b[r.ky] - r.sy * bz0;
    const float cx = c[r.kx] - r.sx * cz0, cy = c[r.ky] - r.sy * cz0;
    // 2D edge functions: u for edge bc (weight of p0), v for ca (p1), w for ab (p2).
    float u = cx * by - cy * bx;
    float v = ax * cy - ay * cx;
    float w = bx * ay - by * ax;
    // Exactly on an edge in float: decide it in double, where the products are exact.
    if (u == 0.0f || v == 0.0f || w == 0.0f) [[unlikely]] {
        u = float(double(cx) * double(by) - double(cy) * double(bx));
        v = float(double(ax) * double(cy) - double(ay) * double(cx));
        w = float(double(bx) * double(ay) - double(by) * double(ax));
    }
    // Mixed signs: the ray passes outside an edge.
    if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) return false;
    const float det = u + v + w;
    if (det == 0.0f) return false;  // seen edge-on, or a degenerate triangle
    // The scaled hit distance; one division gives t.
    const float tScaled = u * (r.sz * az0) + v * (r.sz * bz0) + w * (r.sz * cz0);
    const float inv = 1.0f / det;
    const float t = tScaled * inv;
    if (!(t >= tMin && t <= tMax)) return false;
    tOut = t;
    uOut = v * inv;
    vOut = w * inv;
    return true;
}

}  // namespace prism::detail
