// src/raster/tile.h -- private to the rasterizer: the tile a thread is drawing into.
#pragma once

#include <cstdint>
#include <span>

#include "prism/raster/pipeline.h"

namespace prism::raster {

/// The samples of one screen tile, owned by exactly one thread while it draws the tile's bin.
/// Sample s of pixel (x, y) is at index ((y - y0) * kTileSize + (x - x0)) * samples + s.
struct TileTarget {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< pixel rectangle [x0, x1) x [y0, y1)
    int samples = 1;
    std::span<const std::array<int, 2>> pattern;  ///< sample offsets, fixed point
    Rgba8* color = nullptr;
    float* depth = nullptr;
    float* distance = nullptr;           ///< null unless the distance AOV is wanted
    std::uint32_t* coverage = nullptr;   ///< non-null: count coverage instead of shading
    std::uint64_t samplesPassed = 0;

    std::size_t index(int x, int y) const {
        return (std::size_t(y - y0) * kTileSize + std::size_t(x - x0)) * std::size_t(samples);
    }
};

/// Rasterizes one set-up triangle of `chunk` inside the tile: block reject/accept, coverage,
/// early depth test, then the fragment stage for surviving pixels (rasterize.cpp).
void drawTriangleInTile(const SetupChunk& chunk, const TriangleSetup& tri, TileTarget& tile);

/// Draws the part of a Bresenham line inside the tile, depth tested (lines.cpp).
void drawLineInTile(const LineSetup& line, TileTarget& tile);

}  // namespace prism::raster
