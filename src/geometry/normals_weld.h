// src/geometry/normals_weld.h -- keys for welding vertices at exactly the same position (vertex
// normals, mesh statistics, the STL importer). Private to src/.
#pragma once

#include <cstdint>
#include <cstring>
#include <unordered_map>

#include "prism/math/vec.h"

namespace prism::weld {

/// Bitwise key of a position, with -0 folded into +0 so the two weld together.
struct PositionKey {
    std::uint32_t b[3];
    explicit PositionKey(const Vec3& p) {
        const float v[3] = {p.x == 0.0f ? 0.0f : p.x, p.y == 0.0f ? 0.0f : p.y, p.z == 0.0f ? 0.0f : p.z};
        std::memcpy(b, v, sizeof b);
    }
    bool operator==(const PositionKey& o) const { return b[0] == o.b[0] && b[1] == o.b[1] && b[2] == o.b[2]; }
};

struct PositionKeyHash {
    std::size_t operator()(const PositionKey& k) const {
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint32_t v : k.b) h = (h ^ v) * 1099511628211ull;
        return static_cast<std::size_t>(h ^ (h >> 29));
    }
};

using PositionMap = std::unordered_map<PositionKey, std::uint32_t, PositionKeyHash>;

}  // namespace prism::weld
