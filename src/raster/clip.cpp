// Stage 3, clipping in homogeneous clip space (before the divide, where the view volume is the
// convex region -w <= x, y, z <= w and every attribute is still linear along an edge).
#include <algorithm>

#include "prism/raster/pipeline.h"

namespace prism::raster {

namespace {

/// Signed distance-like value of p to plane `bit`: >= 0 inside. The side planes sit at the
/// guard band (gx, gy >= 1).
inline float planeDistance(const Vec4& p, unsigned bit, float gx, float gy) {
    switch (bit) {
        case kClipNear: return p.w + p.z;
        case kClipFar: return p.w - p.z;
        case kClipLeft: return gx * p.w + p.x;
        case kClipRight: return gx * p.w - p.x;
        case kClipBottom: return gy * p.w + p.y;
        default: return gy * p.w - p.y;  // kClipTop
    }
}

/// The point where edge in -> out crosses the plane, with its varyings: always computed from
/// the inside vertex towards the outside one, so the two triangles sharing a clipped edge get
/// bit-identical vertices (no cracks) whatever their winding.
inline ClipVertex intersect(const ClipVertex& in, float dIn, const ClipVertex& out, float dOut, int nv) {
    const float t = dIn / (dIn - dOut);
    ClipVertex r;
    r.position = in.position + (out.position - in.position) * t;
    for (int k = 0; k < nv; ++k) r.v[std::size_t(k)] = in.v[std::size_t(k)] + (out.v[std::size_t(k)] - in.v[std::size_t(k)]) * t;
    return r;
}

}  // namespace

unsigned outcode(const Vec4& p) { return guardBandOutcode(p, 1.0f, 1.0f); }

unsigned guardBandOutcode(const Vec4& p, float gx, float gy) {
    unsigned code = 0;
    if (p.z < -p.w) code |= kClipNear;
    if (p.z > p.w) code |= kClipFar;
    if (p.x < -gx * p.w) code |= kClipLeft;
    if (p.x > gx * p.w) code |= kClipRight;
    if (p.y < -gy * p.w) code |= kClipBottom;
    if (p.y > gy * p.w) code |= kClipTop;
    return code;
}

ClipPolygon clipTriangle(const ClipTriangle& tri, int varyingCount, unsigned planes, float gx, float gy) {
    ClipPolygon a, b;
    a.count = 3;
    for (int i = 0; i < 3; ++i) a.v[std::size_t(i)] = tri.v[std::size_t(i)];
    ClipPolygon* src = &a;
    ClipPolygon* dst = &b;
    for (unsigned bit = 1; bit <= kClipTop; bit <<= 1) {
        if (!(planes & bit)) continue;
        // Sutherland-Hodgman: walk the edges (prev -> cur), keep inside vertices and add the
        // crossing point of every edge that changes side.
        dst->count = 0;
        const int n = src->count;
        for (int i = 0; i < n; ++i) {
            const ClipVertex& prev = src->v[std::size_t((i + n - 1) % n)];
            const ClipVertex& cur = src->v[std::size_t(i)];
            const float dp = planeDistance(prev.position, bit, gx, gy);
            const float dc = planeDistance(cur.position, bit, gx, gy);
            if ((dp >= 0) != (dc >= 0)) {
                dst->v[std::size_t(dst->count++)] =
                    dp >= 0 ? intersect(prev, dp, cur, dc, varyingCount) : intersect(cur, dc, prev, dp, varyingCount);
            }
            if (dc >= 0) dst->v[std::size_t(dst->count++)] = cur;
        }
        std::swap(src, dst);
        if (src->count < 3) {
            src->count = 0;
            break;
        }
    }
    return *src;
}

bool clipLine(const Vec4& a, const Vec4& b, float& t0, float& t1) {
    // Liang-Barsky: each plane d(t) = da + t (db - da) >= 0 bounds t from one side.
    t0 = 0;
    t1 = 1;
    for (unsigned bit = 1; bit <= kClipTop; bit <<= 1) {
        const float da = planeDistance(a, bit, 1, 1), db = planeDistance(b, bit, 1, 1);
        if (da < 0 && db < 0) return false;
        if (da >= 0 && db >= 0) continue;
        const float t = da / (da - db);
        if (da < 0) t0 = std::max(t0, t);
        else t1 = std::min(t1, t);
        if (t0 > t1) return false;
    }
    return true;
}

}  // namespace prism::raster
