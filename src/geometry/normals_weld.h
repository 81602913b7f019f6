// src/geometry/normals_weld.h -- keys for welding vertices at exactly the same position (vertex
// normals, mesh statistics, the STL importer). Private to src/.
#pragma once

#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "prism/math/vec.h"
#include "util/huge_pages.h"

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

/// Positions to ids: an open-addressing table (linear probing, a power of two of slots, at most
/// half full), one array for the whole table. (A std::unordered_map allocated a node per vertex:
/// for a million-triangle mesh its mallocs and frees were most of computeVertexNormals' time.)
class PositionMap {
public:
    /// Room for `n` keys without growing.
    void reserve(std::size_t n) {
        std::size_t want = 16;
        while (want < 2 * n) want *= 2;
        if (want > slots_.size()) rehash(want);
    }
    /// The id stored for `key`, or `id` stored for it if the key is new; second: it was new.
    std::pair<std::uint32_t, bool> try_emplace(const PositionKey& key, std::uint32_t id) {
        if (2 * (size_ + 1) > slots_.size()) rehash(slots_.empty() ? 16 : 2 * slots_.size());
        Slot& s = slot(key);
        if (s.used) return {s.id, false};
        s = Slot{{key.b[0], key.b[1], key.b[2]}, id, true};
        ++size_;
        return {id, true};
    }
    /// The id stored for `key`, or null if it has none.
    const std::uint32_t* find(const PositionKey& key) const {
        if (slots_.empty()) return nullptr;
        const Slot& s = const_cast<PositionMap*>(this)->slot(key);
        return s.used ? &s.id : nullptr;
    }
    std::size_t size() const { return size_; }

private:
    struct Slot {
        std::uint32_t b[3] = {0, 0, 0};
        std::uint32_t id = 0;
        bool used = false;
    };
    static std::uint64_t hash(const std::uint32_t b[3]) {
        // A multiply-xorshift mix of the three words (the low bits pick the slot).
        std::uint64_t h = (std::uint64_t(b[0]) | std::uint64_t(b[1]) << 32) * 0x9e3779b97f4a7c15ull;
        h ^= (std::uint64_t(b[2]) + (h >> 31)) * 0xbf58476d1ce4e5b9ull;
        h ^= h >> 29;
        h *= 0x94d049bb133111ebull;
        return h ^ (h >> 32);
    }
    /// The slot holding `key`, or the empty slot where it goes (the table is never full).
    Slot& slot(const PositionKey& key) {
        const std::size_t mask = slots_.size() - 1;
        for (std::size_t i = std::size_t(hash(key.b)) & mask;; i = (i + 1) & mask) {
            Slot& s = slots_[i];
            if (!s.used || (s.b[0] == key.b[0] && s.b[1] == key.b[1] && s.b[2] == key.b[2])) return s;
        }
    }
    void rehash(std::size_t slots) {
        std::vector<Slot> old;
        reserveAdvised(old, slots);  // (a large table: huge pages)
        old.resize(slots);
        old.swap(slots_);
        for (const Slot& s : old)
            if (s.used) {
                const std::size_t mask = slots_.size() - 1;
                std::size_t i = std::size_t(hash(s.b)) & mask;
                while (slots_[i].used) i = (i + 1) & mask;
                slots_[i] = s;
            }
    }
    std::vector<Slot> slots_;
    std::size_t size_ = 0;
};

}  // namespace prism::weld
