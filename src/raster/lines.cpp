// Lines: Bresenham's integer algorithm, and depth-tested drawing of a line's pixels in a tile.
#include <cstdlib>

#include "prism/raster/pipeline.h"
#include "tile.h"

namespace prism::raster {

namespace {
inline std::int64_t floorDiv(std::int64_t a, std::int64_t b) {  // b > 0
    return a / b - ((a % b != 0) && (a < 0) ? 1 : 0);
}
inline std::int64_t ceilDiv(std::int64_t a, std::int64_t b) { return -floorDiv(-a, b); }
}  // namespace

Bresenham::Bresenham(int x0, int y0, int x1, int y1) {
    const int dx = x1 - x0, dy = y1 - y0;
    xMajor_ = std::abs(dx) >= std::abs(dy);
    major0_ = xMajor_ ? x0 : y0;
    minor0_ = xMajor_ ? y0 : x0;
    const int dMajor = xMajor_ ? dx : dy, dMinor = xMajor_ ? dy : dx;
    sMajor_ = dMajor >= 0 ? 1 : -1;
    sMinor_ = dMinor >= 0 ? 1 : -1;
    n_ = std::abs(dMajor);
    dMinor_ = std::abs(dMinor);
    // Ties go to the smaller minor coordinate: when walking towards smaller minor coordinates
    // that means stepping at an exact half.
    roundUp_ = sMinor_ < 0;
    seek(0);
}

void Bresenham::seek(int i) {
    // After i steps the ideal minor offset is r = i dMinor / n; k = r rounded (ties as above) and
    // err = 2 (i dMinor - k n) is twice the distance from the pixel to the ideal line, times n.
    i_ = i;
    major_ = major0_ + sMajor_ * i;
    std::int64_t k = 0;
    if (n_ > 0) {
        const std::int64_t num = 2 * std::int64_t(i) * dMinor_, den = 2 * std::int64_t(n_);
        k = roundUp_ ? floorDiv(num + n_, den) : ceilDiv(num - n_, den);
    }
    err_ = 2 * std::int64_t(i) * dMinor_ - 2 * k * n_;
    minor_ = minor0_ + sMinor_ * int(k);
}

void Bresenham::next() {
    // One step along the major axis; one along the minor axis when the ideal line has moved
    // more than half a pixel (at least half, walking down) away from the current row.
    ++i_;
    major_ += sMajor_;
    err_ += 2 * dMinor_;
    if (roundUp_ ? err_ >= n_ : err_ > n_) {
        minor_ += sMinor_;
        err_ -= 2 * std::int64_t(n_);
    }
}

void drawLineInTile(const LineSetup& l, TileTarget& tile) {
    Bresenham br(l.x0, l.y0, l.x1, l.y1);
    const int n = br.steps();
    const bool xm = br.xMajor();
    // The steps whose major coordinate falls inside the tile.
    const int start = xm ? l.x0 : l.y0, end = xm ? l.x1 : l.y1;
    const int m0 = xm ? tile.x0 : tile.y0, m1 = (xm ? tile.x1 : tile.y1) - 1;
    int iLo, iHi;
    if (end >= start) {
        iLo = m0 - start;
        iHi = m1 - start;
    } else {
        iLo = start - m1;
        iHi = start - m0;
    }
    iLo = std::max(iLo, 0);
    iHi = std::min(iHi, n);
    if (iLo > iHi) return;
    // Wide lines replicate each pixel along the minor axis (OpenGL's non-antialiased wide lines).
    const int lo = -((l.width - 1) / 2), hi = l.width / 2;
    const float invN = n > 0 ? 1.0f / float(n) : 0.0f;
    br.seek(iLo);
    for (int i = iLo;; ++i) {
        const float t = float(i) * invN;
        const float z = l.z0 + (l.z1 - l.z0) * t;
        for (int j = lo; j <= hi; ++j) {
            const int x = br.x() + (xm ? 0 : j), y = br.y() + (xm ? j : 0);
            if (x < tile.x0 || x >= tile.x1 || y < tile.y0 || y >= tile.y1) continue;
            const std::size_t base = tile.index(x, y);
            if (tile.coverage) {
                for (int s = 0; s < tile.samples; ++s) ++tile.coverage[base + std::size_t(s)];
                continue;
            }
            // Depth test (GL_LESS) on every sample of the pixel; the colour is computed once.
            bool any = false;
            for (int s = 0; s < tile.samples; ++s) any |= z < tile.depth[base + std::size_t(s)];
            if (!any) continue;
            const Rgba8 c = quantizeRgba8(lerp(l.color0, l.color1, t));
            const float d = l.d0 + (l.d1 - l.d0) * t;
            for (int s = 0; s < tile.samples; ++s) {
                const std::size_t k = base + std::size_t(s);
                if (!(z < tile.depth[k])) continue;
                tile.depth[k] = z;
                tile.color[k] = c;
                if (tile.distance) tile.distance[k] = d;
                ++tile.samplesPassed;
            }
        }
        if (i == iHi) break;
        br.next();
    }
}

}  // namespace prism::raster
