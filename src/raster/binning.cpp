// Binning: sorts a chunk's primitives into per-tile lists (llvmpipe's lp_setup_bin_triangle,
// in spirit). A triangle whose bounds span several tiles is tested against each tile with its
// edge functions, so the long thin triangles of a fine mesh only land where they have pixels.
#include <utility>

#include "prism/raster/pipeline.h"

namespace prism::raster {

void binChunk(SetupChunk& chunk, const TileGrid& grid) {
    // (tile, entry), submission order; the chunk's own scratch, kept from frame to frame.
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& hits = chunk.bins.hits;
    hits.clear();
    hits.reserve(chunk.order.size() + chunk.order.size() / 4);
    for (std::uint32_t entry : chunk.order) {
        int minX, minY, maxX, maxY;
        const TriangleSetup* tri = nullptr;
        if (entry & kLineBit) {
            const LineSetup& l = chunk.lines[entry & ~kLineBit];
            minX = l.minX, minY = l.minY, maxX = l.maxX, maxY = l.maxY;
        } else {
            tri = &chunk.triangles[entry];
            minX = tri->minX, minY = tri->minY, maxX = tri->maxX, maxY = tri->maxY;
        }
        if (minX > maxX || minY > maxY) continue;
        const int tx0 = minX >> kTileOrder, tx1 = maxX >> kTileOrder;
        const int ty0 = minY >> kTileOrder, ty1 = maxY >> kTileOrder;
        const bool single = tx0 == tx1 && ty0 == ty1;
        for (int ty = ty0; ty <= ty1; ++ty)
            for (int tx = tx0; tx <= tx1; ++tx) {
                // Tile-level trivial reject by the edge functions.
                if (tri && !single &&
                    !rectMayOverlap(*tri, tx * kTileSize, ty * kTileSize, (tx + 1) * kTileSize, (ty + 1) * kTileSize))
                    continue;
                hits.emplace_back(std::uint32_t(ty * grid.tilesX + tx), entry);
            }
    }
    // Counting sort by tile, stable: each tile's list keeps submission order.
    TileBins& bins = chunk.bins;
    bins.start.assign(std::size_t(grid.count()) + 1, 0);
    for (const auto& h : hits) ++bins.start[h.first + 1];
    for (std::size_t i = 1; i < bins.start.size(); ++i) bins.start[i] += bins.start[i - 1];
    bins.entries.resize(hits.size());
    std::vector<std::uint32_t>& fill = bins.fill;
    fill.assign(bins.start.begin(), bins.start.end() - 1);
    for (const auto& h : hits) bins.entries[fill[h.first]++] = h.second;
}

}  // namespace prism::raster
