// RenderSettings helpers: the region tiles of a tile mask.
#include <algorithm>
#include <string>

#include "prism/scene/scene.h"
#include "prism/util/error.h"

namespace prism {

std::size_t regionTileCount(int width, int height) {
    const auto tiles = [](int n) { return std::size_t((std::max(n, 1) + kRegionTileSize - 1) / kRegionTileSize); };
    return tiles(width) * tiles(height);
}

bool tileSelected(const RenderSettings& settings, int tx, int ty) {
    if (settings.tileMask.empty()) return true;
    const std::size_t n = regionTileCount(settings.width, settings.height);
    if (settings.tileMask.size() != n)
        throw Error("the tile mask has " + std::to_string(settings.tileMask.size()) + " entries; a " +
                    std::to_string(settings.width) + " x " + std::to_string(settings.height) + " image has " +
                    std::to_string(n) + " tiles of " + std::to_string(kRegionTileSize) + " pixels");
    const std::size_t tilesX = std::size_t((std::max(settings.width, 1) + kRegionTileSize - 1) / kRegionTileSize);
    return settings.tileMask[std::size_t(ty) * tilesX + std::size_t(tx)] != 0;
}

}  // namespace prism
