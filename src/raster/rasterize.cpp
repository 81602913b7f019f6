// Stage 6 and 7, rasterization inside one tile: hierarchical 8x8 block trivial reject and
// accept, incremental fixed-point edge stepping, per-sample coverage and early depth test
// (GL_LESS, window depth linear in screen space), perspective-correct attribute interpolation,
// then the fragment stage for pixels that survive.
#include <algorithm>

#include "prism/raster/pipeline.h"
#include "tile.h"

namespace prism::raster {

namespace {

/// Perspective-correct weights from screen-space barycentrics: attribute/w and 1/w are linear in
/// screen space, so  a = sum(l_k a_k / w_k) / sum(l_k / w_k).
inline void perspectiveWeights(const TriangleSetup& t, const float l[3], float q[3]) {
    q[0] = l[0] * t.invW[0];
    q[1] = l[1] * t.invW[1];
    q[2] = l[2] * t.invW[2];
    const float inv = 1.0f / (q[0] + q[1] + q[2]);
    q[0] *= inv;
    q[1] *= inv;
    q[2] *= inv;
}

inline Vec3 interp3(const float* var, int nv, int offset, const float q[3]) {
    const float* a = var + offset;
    const float* b = var + nv + offset;
    const float* c = var + 2 * nv + offset;
    return {q[0] * a[0] + q[1] * b[0] + q[2] * c[0], q[0] * a[1] + q[1] * b[1] + q[2] * c[1],
            q[0] * a[2] + q[1] * b[2] + q[2] * c[2]};
}

inline Vec2 interp2(const float* var, int nv, int offset, const float q[3]) {
    const float* a = var + offset;
    const float* b = var + nv + offset;
    const float* c = var + 2 * nv + offset;
    return {q[0] * a[0] + q[1] * b[0] + q[2] * c[0], q[0] * a[1] + q[1] * b[1] + q[2] * c[1]};
}

/// Barycentrics of the sample whose edge values are e.
inline void barycentrics(const TriangleSetup& t, const std::int64_t e[3], float l[3]) {
    l[0] = float(e[0]) * t.invArea2;
    l[1] = float(e[1]) * t.invArea2;
    l[2] = float(e[2]) * t.invArea2;
}

/// The perspective-correct uv at the pixel centre whose edge values are e.
inline Vec2 uvAt(const TriangleSetup& t, const float* var, int nv, int uvOffset, const std::int64_t e[3]) {
    float l[3], q[3];
    barycentrics(t, e, l);
    perspectiveWeights(t, l, q);
    return interp2(var, nv, uvOffset, q);
}

/// The uv derivatives of pixel (px, py), whose centre has edge values ec, over its 2x2 quad, as
/// GL's implicit derivatives: one value for the whole quad (d/dx across the quad's row
/// kQuadRowY, d/dy down its left column), with uv extrapolated at quad pixels the triangle does
/// not cover (GL's helper pixels).
inline void quadUvDerivatives(const TriangleSetup& t, const float* var, int nv, int uvOffset, const std::int64_t ec[3],
                              int px, int py, const std::int64_t stepX[3], const std::int64_t stepY[3], Vec2& ddx,
                              Vec2& ddy) {
    const std::int64_t dx = quadOriginX(px) - px, dy = quadOriginY(py) - py;
    std::int64_t e00[3], e10[3], e01[3];  // quad pixels (0, 0), (1, 0), (0, 1) relative to its origin
    for (int k = 0; k < 3; ++k) {
        e00[k] = ec[k] + dx * stepX[k] + dy * stepY[k];
        e01[k] = e00[k] + stepY[k];
        e10[k] = (kQuadRowY ? e01[k] : e00[k]) + stepX[k];
    }
    const Vec2 uv00 = uvAt(t, var, nv, uvOffset, e00), uv01 = uvAt(t, var, nv, uvOffset, e01);
    ddx = uvAt(t, var, nv, uvOffset, e10) - (kQuadRowY ? uv01 : uv00);
    ddy = uv01 - uv00;
}


template <bool Single>
void drawTriangle(const SetupChunk& chunk, const TriangleSetup& t, TileTarget& tile) {
    const DrawContext& draw = *chunk.draw;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    const float* var = chunk.varyings.data() + t.varyingOffset;
    const int x0 = std::max(t.minX, tile.x0), x1 = std::min(t.maxX + 1, tile.x1);
    const int y0 = std::max(t.minY, tile.y0), y1 = std::min(t.maxY + 1, tile.y1);
    if (x0 >= x1 || y0 >= y1) return;
    const Material& material = *draw.triangleMaterial[t.triangle];
    // Textured flat faces go through the fragment stage (which textures the face colour).
    const bool flat = draw.shade == ShadeMode::Flat && material.texture < 0;
    const bool wantUvDerivatives = L.uv >= 0 && material.texture >= 0;
    const bool gouraudOnly = draw.shade == ShadeMode::Gouraud && material.texture < 0;
    const int S = Single ? 1 : tile.samples;

    // Edge offsets from a pixel's corner to each sample and to the centre.
    std::int64_t sampleOff[kMaxSamples][3];
    for (int s = 0; s < S; ++s)
        for (int k = 0; k < 3; ++k)
            sampleOff[s][k] = std::int64_t(t.a[std::size_t(k)]) * tile.pattern[std::size_t(s)][0] +
                              std::int64_t(t.b[std::size_t(k)]) * tile.pattern[std::size_t(s)][1];
    // Window depth is affine in screen space: z = zRef + dzdx (x - xRef) + dzdy (y - yRef),
    // evaluated directly per sample (no accumulation, so no drift across a big triangle).
    float sampleDz[kMaxSamples];
    for (int s = 0; s < S; ++s)
        sampleDz[s] = t.dzdx * (float(tile.pattern[std::size_t(s)][0]) / float(kSubpixelOne)) +
                      t.dzdy * (float(tile.pattern[std::size_t(s)][1]) / float(kSubpixelOne));
    std::int64_t centreOff[3], stepX[3], stepY[3];
    for (int k = 0; k < 3; ++k) {
        centreOff[k] = (std::int64_t(t.a[std::size_t(k)]) + t.b[std::size_t(k)]) * kSubpixelHalf;
        stepX[k] = std::int64_t(t.a[std::size_t(k)]) << kSubpixelBits;
        stepY[k] = std::int64_t(t.b[std::size_t(k)]) << kSubpixelBits;
    }

    // Walk the 8x8 blocks of the tile that the triangle's bounds touch.
    const int bx0 = tile.x0 + ((x0 - tile.x0) & ~(kBlockSize - 1));
    const int by0 = tile.y0 + ((y0 - tile.y0) & ~(kBlockSize - 1));
    for (int by = by0; by < y1; by += kBlockSize) {
        const int ry0 = std::max(by, y0), ry1 = std::min(by + kBlockSize, y1);
        for (int bx = bx0; bx < x1; bx += kBlockSize) {
            const int rx0 = std::max(bx, x0), rx1 = std::min(bx + kBlockSize, x1);
            // Trivial reject: some edge is negative over the whole block.
            if (!rectMayOverlap(t, rx0, ry0, rx1, ry1)) continue;
            // Trivial accept: every sample of the block is inside; skip the coverage tests.
            const bool full = rectFullyInside(t, rx0, ry0, rx1, ry1);
            // Edge values at the corner of pixel (rx0, ry0), then stepped incrementally.
            std::int64_t row[3];
            for (int k = 0; k < 3; ++k)
                row[k] = std::int64_t(t.a[std::size_t(k)]) * (std::int64_t(rx0) << kSubpixelBits) +
                         std::int64_t(t.b[std::size_t(k)]) * (std::int64_t(ry0) << kSubpixelBits) +
                         t.c[std::size_t(k)];
            for (int py = ry0; py < ry1; ++py, row[0] += stepY[0], row[1] += stepY[1], row[2] += stepY[2]) {
                std::int64_t e[3] = {row[0], row[1], row[2]};
                for (int px = rx0; px < rx1; ++px, e[0] += stepX[0], e[1] += stepX[1], e[2] += stepX[2]) {
                    // Coverage: a bit per sample inside all three edges.
                    unsigned mask = 0;
                    std::int64_t es[kMaxSamples][3];
                    for (int s = 0; s < S; ++s) {
                        es[s][0] = e[0] + sampleOff[s][0];
                        es[s][1] = e[1] + sampleOff[s][1];
                        es[s][2] = e[2] + sampleOff[s][2];
                        if (full || (es[s][0] | es[s][1] | es[s][2]) >= 0) mask |= 1u << s;
                    }
                    if (!mask) continue;
                    const std::size_t base = tile.index(px, py);
                    if (tile.coverage) {
                        for (int s = 0; s < S; ++s)
                            if (mask & (1u << s)) ++tile.coverage[base + std::size_t(s)];
                        continue;
                    }
                    // Early depth test, per sample, before any shading.
                    float zs[kMaxSamples];
                    unsigned pass = 0;
                    const float zCorner = t.zRef + t.dzdx * (float(px) - t.xRef) + t.dzdy * (float(py) - t.yRef);
                    for (int s = 0; s < S; ++s) {
                        if (!(mask & (1u << s))) continue;
                        zs[s] = std::clamp(zCorner + sampleDz[s], 0.0f, 1.0f);
                        if (zs[s] < tile.depth[base + std::size_t(s)]) pass |= 1u << s;
                    }
                    if (!pass) continue;

                    // Shade once per pixel, at the pixel centre.
                    Rgba8 rgba = t.flatColor;
                    float dist = 0;
                    if (!flat || tile.distance) {
                        std::int64_t ec[3];
                        for (int k = 0; k < 3; ++k) ec[k] = Single ? es[0][k] : e[k] + centreOff[k];
                        float l[3], q[3];
                        barycentrics(t, ec, l);
                        perspectiveWeights(t, l, q);
                        Fragment f;
                        f.x = px;
                        f.y = py;
                        f.backFacing = t.backFacing;
                        if (L.position >= 0) f.position = interp3(var, nv, L.position, q);
                        if (!flat) {
                            if (L.color >= 0) f.color = interp3(var, nv, L.color, q);
                            if (L.normal >= 0) {
                                const Vec3 n = interp3(var, nv, L.normal, q);
                                const float len = length(n);
                                f.normal = len > 0.0f ? n / len : Vec3(0, 0, 0);
                            }
                            if (L.uv >= 0) {
                                f.uv = interp2(var, nv, L.uv, q);
                                if (wantUvDerivatives)
                                    quadUvDerivatives(t, var, nv, L.uv, ec, px, py, stepX, stepY, f.duvdx, f.duvdy);
                            }
                            // Gouraud without a texture needs no fragment stage: the colour is
                            // the interpolated (already clamped) vertex colour.
                            rgba = gouraudOnly ? quantizeRgba8(f.color)
                                               : quantizeRgba8(shadeFragment(draw, material, f));
                        }
                        if (tile.distance)
                            dist = draw.orthographic ? dot(draw.eye - f.position, draw.viewAxis)
                                                     : length(f.position - draw.eye);
                    }
                    for (int s = 0; s < S; ++s) {
                        if (!(pass & (1u << s))) continue;
                        const std::size_t k = base + std::size_t(s);
                        tile.depth[k] = zs[s];
                        tile.color[k] = rgba;
                        if (tile.distance) tile.distance[k] = dist;
                        ++tile.samplesPassed;
                    }
                }
            }
        }
    }
}

}  // namespace

void drawTriangleInTile(const SetupChunk& chunk, const TriangleSetup& tri, TileTarget& tile) {
    if (tile.samples == 1)
        drawTriangle<true>(chunk, tri, tile);
    else
        drawTriangle<false>(chunk, tri, tile);
}

}  // namespace prism::raster
