// Stage 5, triangle and line setup: snap window coordinates to fixed point, build the three
// edge functions with the fill rule folded in, and the bounds in pixels.
#include <algorithm>
#include <cmath>

#include "prism/raster/pipeline.h"

namespace prism::raster {

namespace {
/// llround(v * 256) without the libm call: v * 256 is exact in double and below 2^31 in magnitude
/// (the guard band), so adding +-0.5 is exact too and truncation gives round-half-away-from-zero,
/// llround's rule. Non-finite input never gets here (assembly drops such triangles).
inline std::int64_t snap(float v) {
    const double d = double(v) * double(kSubpixelOne);
    return std::int64_t(d < 0.0 ? d - 0.5 : d + 0.5);
}
inline std::int64_t floorShift(std::int64_t v, int shift) { return v >> shift; }  // arithmetic: floor
}  // namespace

std::array<double, 3> windowDepthPlane(const Vec4& p0, const Vec4& p1, const Vec4& p2, double det, int width,
                                       int height) {
    // Cramer's rule on [x_k y_k w_k] (a, b, c)^T = z_k.
    const double x0 = p0.x, y0 = p0.y, w0 = p0.w, x1 = p1.x, y1 = p1.y, w1 = p1.w, x2 = p2.x, y2 = p2.y, w2 = p2.w;
    const double z0 = p0.z, z1 = p1.z, z2 = p2.z;
    const double a = (z0 * (y1 * w2 - w1 * y2) - y0 * (z1 * w2 - w1 * z2) + w0 * (z1 * y2 - y1 * z2)) / det;
    const double b = (x0 * (z1 * w2 - w1 * z2) - z0 * (x1 * w2 - w1 * x2) + w0 * (x1 * z2 - z1 * x2)) / det;
    const double c = (x0 * (y1 * z2 - z1 * y2) - y0 * (x1 * z2 - z1 * x2) + z0 * (x1 * y2 - y1 * x2)) / det;
    // x_ndc = 2 x_w / W - 1, y_ndc = 2 y_w / H - 1, z_w = (z_ndc + 1) / 2.
    return {a / width, b / height, (c - a - b + 1.0) / 2.0};
}

const std::array<double, 3>& LazyDepthPlane::get() {
    if (!ready_) {
        plane_ = windowDepthPlane(*p_[0], *p_[1], *p_[2], det_, width_, height_);
        ready_ = true;
    }
    return plane_;
}

std::optional<TriangleSetup> setupTriangle(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2,
                                           bool backFacing, int width, int height, std::array<int, 3>* order,
                                           LazyDepthPlane* depthPlane, bool* noCentreSample) {
    TriangleSetup t;
    if (!setupTriangleInPlace(t, v0, v1, v2, backFacing, width, height, order, depthPlane, noCentreSample))
        return std::nullopt;
    return t;
}

bool setupTriangleInPlace(TriangleSetup& t, const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2,
                          bool backFacing, int width, int height, std::array<int, 3>* order,
                          LazyDepthPlane* depthPlane, bool* noCentreSample) {
    const WindowVertex* in[3] = {&v0, &v1, &v2};
    std::int64_t X[3], Y[3];
    for (int k = 0; k < 3; ++k) {
        X[k] = snap(in[k]->x);
        Y[k] = snap(in[k]->y);
    }
    // Twice the signed area of the snapped triangle (> 0: counter-clockwise, y up).
    std::int64_t area2 = (X[1] - X[0]) * (Y[2] - Y[0]) - (Y[1] - Y[0]) * (X[2] - X[0]);
    if (area2 == 0) return false;
    // A sliver that snapping turned over: its neighbours cover its pixels already.
    if ((area2 < 0) != backFacing) return false;
    std::array<int, 3> idx{0, 1, 2};
    if (area2 < 0) {
        std::swap(idx[1], idx[2]);
        std::swap(X[1], X[2]);
        std::swap(Y[1], Y[2]);
        area2 = -area2;
    }

    // Pixel bounds (conservative for any sample position), clamped to the viewport.
    const std::int64_t minXf = std::min({X[0], X[1], X[2]}), maxXf = std::max({X[0], X[1], X[2]});
    const std::int64_t minYf = std::min({Y[0], Y[1], Y[2]}), maxYf = std::max({Y[0], Y[1], Y[2]});
    t.minX = int(std::max<std::int64_t>(0, floorShift(minXf, kSubpixelBits)));
    t.minY = int(std::max<std::int64_t>(0, floorShift(minYf, kSubpixelBits)));
    t.maxX = int(std::min<std::int64_t>(width - 1, floorShift(maxXf - 1, kSubpixelBits)));
    t.maxY = int(std::min<std::int64_t>(height - 1, floorShift(maxYf - 1, kSubpixelBits)));
    if (t.minX > t.maxX || t.minY > t.maxY) return false;
    // One sample per pixel: the pixel centres X = 256 px + 128 with minXf <= X <= maxXf (a
    // centre outside the snapped bounds is outside the triangle), px from
    // ceil((minXf - 128) / 256) to floor((maxXf - 128) / 256) by arithmetic shifts; the same in y.
    // None: nothing to draw. At most kMaxCandidates: each tested against the edges below.
    constexpr int kMaxCandidates = 4;
    bool fewCandidates = false;
    int sx0 = 0, sx1 = -1, sy0 = 0, sy1 = -1;
    if (noCentreSample) {
        sx0 = std::max(t.minX, int(-((kSubpixelHalf - minXf) >> kSubpixelBits)));
        sx1 = std::min(t.maxX, int((maxXf - kSubpixelHalf) >> kSubpixelBits));
        sy0 = std::max(t.minY, int(-((kSubpixelHalf - minYf) >> kSubpixelBits)));
        sy1 = std::min(t.maxY, int((maxYf - kSubpixelHalf) >> kSubpixelBits));
        if (sx0 > sx1 || sy0 > sy1) {
            *noCentreSample = true;
            return false;
        }
        fewCandidates = std::int64_t(sx1 - sx0 + 1) * std::int64_t(sy1 - sy0 + 1) <= kMaxCandidates;
    }

    // Edge k runs from vertex k+1 to vertex k+2 (opposite vertex k):
    //   E_k(X, Y) = (Yi - Yj) X + (Xj - Xi) Y + (Xi Yj - Yi Xj),  >= 0 on the inner side.
    // Samples exactly on an edge (E = 0) belong to the triangle only for top and left edges:
    // subtracting 1 from the others turns "E >= 0 or (E == 0 and top-left)" into "E >= 0".
    for (int k = 0; k < 3; ++k) {
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        t.a[std::size_t(k)] = std::int32_t(Y[i] - Y[j]);
        t.b[std::size_t(k)] = std::int32_t(X[j] - X[i]);
        t.c[std::size_t(k)] = X[i] * Y[j] - Y[i] * X[j] - (isTopLeftEdge(X[i], Y[i], X[j], Y[j]) ? 0 : 1);
    }
    if (fewCandidates) {
        // A few candidate centres: the rasterizer's own test, E_k >= 0 for all k, at each.
        // Edge values at the first candidate, then stepped by whole pixels (exact integers).
        const std::int64_t SX = (std::int64_t(sx0) << kSubpixelBits) + kSubpixelHalf;
        const std::int64_t SY = (std::int64_t(sy0) << kSubpixelBits) + kSubpixelHalf;
        std::int64_t rowE[3];
        for (std::size_t k = 0; k < 3; ++k) rowE[k] = std::int64_t(t.a[k]) * SX + std::int64_t(t.b[k]) * SY + t.c[k];
        bool any = false;
        for (int py = sy0; py <= sy1 && !any; ++py) {
            std::int64_t e[3] = {rowE[0], rowE[1], rowE[2]};
            for (int px = sx0; px <= sx1 && !any; ++px) {
                any = (e[0] | e[1] | e[2]) >= 0;
                for (std::size_t k = 0; k < 3; ++k) e[k] += std::int64_t(t.a[k]) << kSubpixelBits;
            }
            for (std::size_t k = 0; k < 3; ++k) rowE[k] += std::int64_t(t.b[k]) << kSubpixelBits;
        }
        if (!any) {
            *noCentreSample = true;
            return false;
        }
    }
    t.invArea2 = float(1.0 / double(area2));
    for (int k = 0; k < 3; ++k) {
        t.invW[std::size_t(k)] = in[idx[std::size_t(k)]]->invW;
    }
    // The depth plane through the three unsnapped vertices (double: the gradients come from
    // differences of nearby numbers). A sliver whose float area is tiny or of the other sign
    // uses its snapped positions instead.
    if (depthPlane) {
        // Evaluated relative to the bounds' corner, so the float sum stays small.
        const std::array<double, 3>& p = depthPlane->get();
        t.xRef = float(t.minX);
        t.yRef = float(t.minY);
        t.zRef = float(p[0] * t.xRef + p[1] * t.yRef + p[2]);
        t.dzdx = float(p[0]);
        t.dzdy = float(p[1]);
    } else {
        const WindowVertex& A = *in[idx[0]];
        const WindowVertex& B = *in[idx[1]];
        const WindowVertex& C = *in[idx[2]];
        double bx = double(B.x) - A.x, by = double(B.y) - A.y, cx = double(C.x) - A.x, cy = double(C.y) - A.y;
        double det = bx * cy - cx * by;
        if (!(det > 1.0 / 4096.0)) {
            const double s = 1.0 / double(kSubpixelOne);
            bx = double(X[1] - X[0]) * s, by = double(Y[1] - Y[0]) * s;
            cx = double(X[2] - X[0]) * s, cy = double(Y[2] - Y[0]) * s;
            det = double(area2) * s * s;
        }
        const double dz1 = double(B.z) - A.z, dz2 = double(C.z) - A.z;
        t.xRef = A.x;
        t.yRef = A.y;
        t.zRef = A.z;
        t.dzdx = float((dz1 * cy - dz2 * by) / det);
        t.dzdy = float((bx * dz2 - cx * dz1) / det);
    }
    t.backFacing = backFacing;
    if (order) *order = idx;
    return true;
}

std::optional<LineSetup> setupLine(const Vec4& a, const Vec4& b, const Vec3& colorA, const Vec3& colorB,
                                   float distA, float distB, float width, const Mat4& viewportMatrix,
                                   int fbWidth, int fbHeight, const LineStyle& style) {
    float t0 = 0, t1 = 1;
    if (!clipLine(a, b, t0, t1)) return std::nullopt;
    const Vec4 pa = a + (b - a) * t0, pb = a + (b - a) * t1;
    if (pa.w <= 0.0f || pb.w <= 0.0f) return std::nullopt;
    const Vec3 wa = transformPoint(viewportMatrix, pa.xyz() / pa.w);
    const Vec3 wb = transformPoint(viewportMatrix, pb.xyz() / pb.w);
    LineSetup l;
    // The pixel containing each end; an end exactly on the right/top border belongs to the last
    // pixel.
    auto px = [](float v, int n) { return std::clamp(int(std::floor(v)), 0, n - 1); };
    l.x0 = px(wa.x, fbWidth);
    l.y0 = px(wa.y, fbHeight);
    l.x1 = px(wb.x, fbWidth);
    l.y1 = px(wb.y, fbHeight);
    l.z0 = std::clamp(wa.z, 0.0f, 1.0f);
    l.z1 = std::clamp(wb.z, 0.0f, 1.0f);
    l.color0 = lerp(colorA, colorB, t0);
    l.color1 = lerp(colorA, colorB, t1);
    l.d0 = distA + (distB - distA) * t0;
    l.d1 = distA + (distB - distA) * t1;
    l.width = std::max(1, int(std::lround(width)));
    l.antialiased = style.antialiased;
    l.depthWrite = style.depthWrite;
    l.depthBias = style.depthBias;
    l.stroke = style.stroke;
    if (style.antialiased) {
        // Exact ends; the bounds reach half the width plus the one-pixel falloff.
        l.fx0 = wa.x, l.fy0 = wa.y, l.fx1 = wb.x, l.fy1 = wb.y;
        l.halfWidth = std::max(width, 0.05f) * 0.5f;
        const float r = l.halfWidth + 0.5f;
        l.minX = std::max(0, int(std::floor(std::min(wa.x, wb.x) - r)));
        l.minY = std::max(0, int(std::floor(std::min(wa.y, wb.y) - r)));
        l.maxX = std::min(fbWidth - 1, int(std::floor(std::max(wa.x, wb.x) + r)));
        l.maxY = std::min(fbHeight - 1, int(std::floor(std::max(wa.y, wb.y) + r)));
        return l;
    }
    if (style.marker) {
        // A width x width square around the first end's pixel: a horizontal line of that width.
        const int lo = (l.width - 1) / 2, hi = l.width / 2;
        l.x1 = l.x0 + hi;
        l.x0 -= lo;
        l.y1 = l.y0;
        l.z1 = l.z0;
        l.color1 = l.color0;
        l.d1 = l.d0;
    }
    // Bounds include the width, replicated along the minor axis.
    const bool xMajor = std::abs(l.x1 - l.x0) >= std::abs(l.y1 - l.y0);
    const int lo = (l.width - 1) / 2, hi = l.width / 2;
    l.minX = std::min(l.x0, l.x1) - (xMajor ? 0 : lo);
    l.maxX = std::max(l.x0, l.x1) + (xMajor ? 0 : hi);
    l.minY = std::min(l.y0, l.y1) - (xMajor ? lo : 0);
    l.maxY = std::max(l.y0, l.y1) + (xMajor ? hi : 0);
    l.minX = std::max(l.minX, 0);
    l.minY = std::max(l.minY, 0);
    l.maxX = std::min(l.maxX, fbWidth - 1);
    l.maxY = std::min(l.maxY, fbHeight - 1);
    return l;
}

}  // namespace prism::raster
