// src/raster/tile.h -- private to the rasterizer: the tile a thread is drawing into.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "prism/raster/pipeline.h"

namespace prism::raster {

/// Per-thread scratch for anti-aliased strokes: the best coverage found so far for each pixel of
/// the tile, with the depth, colour and distance of the segment that gave it (lines.cpp).
struct LineScratch {
    std::vector<float> coverage, depth, distance;
    std::vector<Vec3> color;
};

/// The normal, uv and id AOV planes of a tile (same indexing as its colour); each null unless
/// that AOV is wanted (aov.cpp writes them).
struct AovPlanes {
    Vec3* normal = nullptr;
    Vec2* uv = nullptr;
    std::int32_t* id = nullptr;
    bool any() const { return normal || uv || id; }
};

/// The samples of one screen tile, owned by exactly one thread while it draws the tile's bin.
/// Sample s of pixel (x, y) is at index ((y - y0) * stride + (x - x0)) * samples + s. With one
/// sample the pointers go straight into the framebuffer (stride = its width); with several they
/// point to the thread's scratch tile (stride = kTileSize), resolved afterwards.
/// drawTriangle1's tiny-triangle threshold (pixels of bounds in the tile), chosen by callgrind
/// instruction counts per frame at 1080p: sphere1M 503.6 M (off), 499.3 (2), 484.1 (4), 464.9 (6),
/// 446.2 (9), 445.0 (16); sphere100k 115.4 (off), 115.0 (4), 114.4 (6), 112.2 (16).
inline constexpr int kTinyTrianglePixels = 16;

struct TileTarget {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixel rectangle [x0, x1) x [y0, y1)
    int samples = 1;
    int stride = kTileSize;
    std::span<const std::array<int, 2>> pattern;  ///< sample offsets, fixed point
    Rgba8* color = nullptr;
    float* depth = nullptr;
    float* distance = nullptr;           ///< null unless the distance AOV is wanted
    AovPlanes aov;                       ///< normal, uv, id: null unless wanted
    std::uint32_t* coverage = nullptr;   ///< non-null: count coverage instead of shading
    std::uint64_t samplesPassed = 0;
    LineScratch* lineScratch = nullptr;  ///< null: drawLinesInTile uses its own
    bool simd = false;                   ///< one sample: the AVX2 row kernel (same bytes as the scalar loop)
    /// One sample: a triangle whose bounds in the tile hold at most this many pixels takes the
    /// scalar per-pixel loop without block tests or row-kernel setup (same bytes either way).
    int tinyPixels = kTinyTrianglePixels;
    /// Blend fragments (shading/blend.h): `fog` non-null, each is fogged at its own depth before
    /// it is blended (the eye-plane depth from its window depth by `eyeDepth`); oitAccum and
    /// oitReveal non-null (TransparencyMode::Oit), it is accumulated there instead of blended,
    /// sample s of pixel (x, y) at oitIndex(x, y) + s.
    const Fog* fog = nullptr;
    const FogCoordinate* eyeDepth = nullptr;
    Vec4* oitAccum = nullptr;
    float* oitReveal = nullptr;
    int oitStride = 0;

    std::size_t index(int x, int y) const {
        return (std::size_t(y - y0) * std::size_t(stride) + std::size_t(x - x0)) * std::size_t(samples);
    }
    std::size_t oitIndex(int x, int y) const {
        return (std::size_t(y - y0) * std::size_t(oitStride) + std::size_t(x - x0)) * std::size_t(samples);
    }
};

/// toRgba8, bit for bit, without the libm call: for v >= 0, lround(v) = floor(double(v) + 0.5)
/// exactly (a float plus 0.5 is exact in double).
inline Rgba8 quantizeRgba8(const Vec3& c) {
    auto q = [](float v) {
        const float x = (v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f) * 255.0f;  // NaN -> 0
        return std::uint32_t(double(x) + 0.5);
    };
    return q(c.x) | (q(c.y) << 8) | (q(c.z) << 16) | (255u << 24);
}

/// The AOV values of one visible point (aov.cpp).
struct AovSample {
    Vec3 normal;
    Vec2 uv;
    std::int32_t id = 0;
};

/// The AOVs of triangle `tri` at the sample whose edge values are e: perspective-correct normal
/// (renormalized, flipped for a back face under two-sided lighting) and uv, and its id.
AovSample triangleAov(const SetupChunk& chunk, const TriangleSetup& tri, const std::int64_t e[3]);
/// The AOVs a line leaves where it writes depth: no normal, no uv, id Framebuffer::kAovLine.
AovSample lineAov();
/// Stores `a` into the planes of `tile` that are wanted, at sample index k.
inline void storeAov(const TileTarget& tile, std::size_t k, const AovSample& a) {
    if (tile.aov.normal) tile.aov.normal[k] = a.normal;
    if (tile.aov.uv) tile.aov.uv[k] = a.uv;
    if (tile.aov.id) tile.aov.id[k] = a.id;
}

/// Rasterizes one set-up triangle of `chunk` inside the tile: block reject/accept, coverage,
/// early depth test, then the fragment stage for surviving pixels (rasterize.cpp).
void drawTriangleInTile(const SetupChunk& chunk, const TriangleSetup& tri, TileTarget& tile);

/// Whether this build and CPU have the rasterizer's SIMD kernels (AVX2 on x86-64).
bool simdKernelsAvailable();

/// Draws the part of a Bresenham line inside the tile, depth tested (lines.cpp).
void drawLineInTile(const LineSetup& line, TileTarget& tile);

/// Draws the line at bin entry k of `chunk`'s list for this tile (entries[k .. end) of
/// chunk.bins): one aliased line, or the run of consecutive anti-aliased segments of one stroke,
/// which share their coverage by maximum. Returns the index of the next entry (lines.cpp).
std::uint32_t drawLinesInTile(const SetupChunk& chunk, std::uint32_t k, std::uint32_t end, TileTarget& tile);

}  // namespace prism::raster
