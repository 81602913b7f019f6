// Lines: Bresenham's integer algorithm, depth-tested drawing of a line's pixels in a tile, and
// anti-aliased lines whose coverage comes from the distance to the segment.
#include <algorithm>
#include <cmath>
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
        const float z = l.z0 + (l.z1 - l.z0) * t - l.depthBias;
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
                if (l.depthWrite) {
                    tile.depth[k] = z;
                    if (tile.distance) tile.distance[k] = d;
                    if (tile.aov.any()) storeAov(tile, k, lineAov());
                }
                tile.color[k] = c;
                ++tile.samplesPassed;
            }
        }
        if (i == iHi) break;
        br.next();
    }
}

namespace {

/// Draws a run of anti-aliased segments of one stroke inside the tile. Pass 1 finds, for every
/// pixel near the stroke, the segment nearest to its centre (the largest coverage) and keeps that
/// coverage with the depth, colour and distance at the segment's nearest point; pass 2 depth
/// tests each sample and blends: c = coverage * line + (1 - coverage) * framebuffer. Taking the
/// maximum over the run, not blending each segment, keeps the joints of a polyline as dense as
/// its middle.
void drawAntialiasedRun(const SetupChunk& chunk, const std::uint32_t* entries, std::uint32_t count,
                        TileTarget& tile) {
    LineScratch local;
    LineScratch& sc = tile.lineScratch ? *tile.lineScratch : local;
    const int tw = tile.x1 - tile.x0;
    const std::size_t n = std::size_t(tw) * std::size_t(tile.y1 - tile.y0);
    if (sc.coverage.size() < n) {  // coverage is all zeros between runs
        sc.coverage.assign(n, 0.0f);
        sc.depth.resize(n);
        sc.distance.resize(n);
        sc.color.resize(n);
    }
    const LineSetup& first = chunk.lines[entries[0] & ~kLineBit];
    int rx0 = tile.x1, ry0 = tile.y1, rx1 = tile.x0, ry1 = tile.y0;  // the pixels touched

    // Pass 1: the nearest segment of the run for each pixel centre.
    for (std::uint32_t e = 0; e < count; ++e) {
        const LineSetup& l = chunk.lines[entries[e] & ~kLineBit];
        const int x0 = std::max(l.minX, tile.x0), x1 = std::min(l.maxX + 1, tile.x1);
        const int y0 = std::max(l.minY, tile.y0), y1 = std::min(l.maxY + 1, tile.y1);
        if (x0 >= x1 || y0 >= y1) continue;
        rx0 = std::min(rx0, x0), ry0 = std::min(ry0, y0), rx1 = std::max(rx1, x1), ry1 = std::max(ry1, y1);
        const float dx = l.fx1 - l.fx0, dy = l.fy1 - l.fy0;
        const float len2 = dx * dx + dy * dy;
        const float invLen2 = len2 > 0.0f ? 1.0f / len2 : 0.0f;
        for (int y = y0; y < y1; ++y) {
            const float cy = float(y) + 0.5f - l.fy0;
            for (int x = x0; x < x1; ++x) {
                const float cx = float(x) + 0.5f - l.fx0;
                // The nearest point of the segment: the projection, clamped to the ends.
                const float t = std::clamp((cx * dx + cy * dy) * invLen2, 0.0f, 1.0f);
                const float ex = cx - t * dx, ey = cy - t * dy;
                const float cov = lineCoverage(std::sqrt(ex * ex + ey * ey), l.halfWidth);
                const std::size_t i = std::size_t(y - tile.y0) * std::size_t(tw) + std::size_t(x - tile.x0);
                if (!(cov > sc.coverage[i])) continue;
                sc.coverage[i] = cov;
                sc.depth[i] = l.z0 + (l.z1 - l.z0) * t - l.depthBias;
                sc.color[i] = lerp(l.color0, l.color1, t);
                sc.distance[i] = l.d0 + (l.d1 - l.d0) * t;
            }
        }
    }

    // Pass 2: depth test and blend, and clear the scratch for the next run.
    for (int y = ry0; y < ry1; ++y)
        for (int x = rx0; x < rx1; ++x) {
            const std::size_t i = std::size_t(y - tile.y0) * std::size_t(tw) + std::size_t(x - tile.x0);
            const float cov = sc.coverage[i];
            if (!(cov > 0.0f)) continue;
            sc.coverage[i] = 0.0f;
            const std::size_t base = tile.index(x, y);
            if (tile.coverage) {
                for (int s = 0; s < tile.samples; ++s) ++tile.coverage[base + std::size_t(s)];
                continue;
            }
            const float z = sc.depth[i];
            const Vec3 src = sc.color[i];
            const bool writeDepth = first.depthWrite && cov >= 0.5f;
            for (int s = 0; s < tile.samples; ++s) {
                const std::size_t k = base + std::size_t(s);
                if (!(z < tile.depth[k])) continue;
                const Rgba8 dst = tile.color[k];
                const Vec3 under(float(channel(dst, 0)) / 255.0f, float(channel(dst, 1)) / 255.0f,
                                 float(channel(dst, 2)) / 255.0f);
                tile.color[k] = cov >= 1.0f ? quantizeRgba8(src) : quantizeRgba8(src * cov + under * (1.0f - cov));
                if (writeDepth) {
                    tile.depth[k] = z;
                    if (tile.distance) tile.distance[k] = sc.distance[i];
                    if (tile.aov.any()) storeAov(tile, k, lineAov());
                }
                ++tile.samplesPassed;
            }
        }
}

}  // namespace

std::uint32_t drawLinesInTile(const SetupChunk& chunk, std::uint32_t k, std::uint32_t end, TileTarget& tile) {
    const std::uint32_t* entries = chunk.bins.entries.data();
    const LineSetup& l = chunk.lines[entries[k] & ~kLineBit];
    if (!l.antialiased) {
        drawLineInTile(l, tile);
        return k + 1;
    }
    // The run of anti-aliased segments of the same stroke (bins keep submission order).
    std::uint32_t e = k + 1;
    while (l.stroke != 0 && e < end && (entries[e] & kLineBit)) {
        const LineSetup& m = chunk.lines[entries[e] & ~kLineBit];
        if (!m.antialiased || m.stroke != l.stroke) break;
        ++e;
    }
    drawAntialiasedRun(chunk, entries + k, e - k, tile);
    return e;
}

}  // namespace prism::raster
