// The work split of a distributed render and the per-sample depth compositing (no MPI here).
#include "prism/distributed/share.h"

#include <algorithm>
#include <cstring>
#include <memory>
#include <type_traits>

#include "prism/scene/primitive_ids.h"
#include "prism/util/error.h"

namespace prism::distributed {

std::optional<Mode> modeFromName(std::string_view name) {
    if (name == "sort-last") return Mode::SortLast;
    if (name == "tiles") return Mode::Tiles;
    if (name == "frames") return Mode::Frames;
    return std::nullopt;
}

const char* modeName(Mode mode) {
    switch (mode) {
        case Mode::SortLast: return "sort-last";
        case Mode::Tiles: return "tiles";
        case Mode::Frames: return "frames";
    }
    return "?";
}

std::vector<std::size_t> meshTriangleCounts(const Scene& scene) {
    std::vector<std::size_t> n;
    for (const MeshInstance& inst : scene.meshes) n.push_back(inst.mesh ? inst.mesh->triangleCount() : 0);
    return n;
}

std::vector<Share> splitShares(std::span<const std::size_t> meshTriangles, int ranks, std::size_t minSplit) {
    PRISM_CHECK(ranks >= 1);
    std::vector<std::size_t> first{0};  // each mesh's first triangle in the whole sequence
    for (std::size_t n : meshTriangles) first.push_back(first.back() + n);
    const std::size_t total = first.back();
    std::vector<std::size_t> cut(std::size_t(ranks) + 1, 0);
    cut.back() = total;
    for (int k = 1; k < ranks; ++k) {
        // The even cut floor(total k / ranks), without overflowing total * k.
        const std::size_t R = std::size_t(ranks), K = std::size_t(k);
        std::size_t c = total / R * K + total % R * K / R;
        // Inside a mesh too small to split: to the nearer end of it.
        const auto it = std::upper_bound(first.begin(), first.end(), c);
        if (it != first.begin() && it != first.end()) {
            const std::size_t lo = *(it - 1), hi = *it;
            if (c > lo && c < hi && hi - lo < minSplit) c = c - lo <= hi - c ? lo : hi;
        }
        cut[std::size_t(k)] = std::max(c, cut[std::size_t(k) - 1]);
    }
    std::vector<Share> shares;
    for (int k = 0; k < ranks; ++k) shares.push_back({cut[std::size_t(k)], cut[std::size_t(k) + 1], k == ranks - 1});
    return shares;
}

Scene shareScene(const Scene& scene, const Share& share) { return shareScene(scene, share, meshTriangleCounts(scene), {}); }

Scene shareScene(const Scene& scene, const Share& share, std::span<const std::size_t> meshTriangles,
                 const PartReader& readPart) {
    PRISM_CHECK(meshTriangles.size() == scene.meshes.size());
    Scene out;
    out.camera = scene.camera;
    out.lights = scene.lights;
    out.lightModel = scene.lightModel;
    out.materials = scene.materials;
    out.textures = scene.textures;
    out.background = scene.background;
    const PrimitiveIds ids = primitiveIds(scene, meshTriangles);
    std::size_t first = 0;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshInstance& inst = scene.meshes[i];
        const std::size_t n = meshTriangles[i];
        const std::size_t b = std::max(first, share.begin), e = std::min(first + n, share.end);
        if (b < e) {
            MeshInstance part = inst;
            if (!inst.mesh || inst.mesh->triangleCount() != n) {
                PRISM_CHECK(readPart);
                readPart(i, b - first, e - first, part);
            } else if (b != first || e != first + n) {
                part.mesh = std::make_shared<const Mesh>(triangleRange(*inst.mesh, b - first, e - first));
            }
            part.firstId = ids.firstOfMesh[i] + std::int64_t(b - first);
            out.meshes.push_back(std::move(part));
        }
        first += n;
    }
    if (share.analytic) {
        out.spheres = scene.spheres;
        out.planes = scene.planes;
        out.polylines = scene.polylines;
        out.curves = scene.curves;
        out.firstAnalyticId = ids.firstSphere;
    }
    return out;
}

std::optional<std::string> sortLastRefusal(const Scene& scene, const RenderSettings& settings) {
    (void)settings;
    for (const Polyline& p : scene.polylines)
        if (p.antialiased)
            return std::string("an anti-aliased polyline blends with what is under it, which depth compositing cannot "
                               "reproduce; use --distribute tiles");
    for (const SceneCurve& c : scene.curves)
        if (c.antialiased)
            return std::string("an anti-aliased curve blends with what is under it, which depth compositing cannot "
                               "reproduce; use --distribute tiles");
    return std::nullopt;
}

// ---- packing --------------------------------------------------------------------------------

namespace {

template <typename T>
void putRun(const std::vector<T>& v, std::size_t begin, std::size_t end, std::vector<std::byte>& out) {
    if (v.empty()) return;
    const auto* first = reinterpret_cast<const std::byte*>(v.data() + begin);
    out.insert(out.end(), first, first + (end - begin) * sizeof(T));  // one pass (resize would zero first)
}

/// Where each packed sample replaces b's, by the depths (raster: packed < b, or <= when
/// `packedWinsTies`; the ray caster's t likewise), into `take` (one byte a sample); how many.
template <bool packedWinsTies>
std::size_t winners(const float* mine, const std::byte* packed, std::size_t n, std::vector<std::uint8_t>& take) {
    take.resize(n);
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
        float d;
        std::memcpy(&d, packed + i * sizeof(float), sizeof d);
        const bool t = packedWinsTies ? d <= mine[i] : d < mine[i];
        take[i] = std::uint8_t(t);
        count += t;
    }
    return count;
}

/// b[begin + i] = packed[i] where take[i] (a plane of n values of T).
template <typename T>
void copyWhere(std::vector<T>& b, std::size_t begin, const std::byte* packed, const std::vector<std::uint8_t>& take) {
    T* out = b.data() + begin;
    for (std::size_t i = 0; i < take.size(); ++i) {
        T v;
        std::memcpy(&v, packed + i * sizeof(T), sizeof(T));
        out[i] = take[i] ? v : out[i];
    }
}
template <typename T>
const std::byte* getRun(std::vector<T>& v, std::size_t begin, std::size_t end, const std::byte* in) {
    if (v.empty()) return in;
    std::memcpy(v.data() + begin, in, (end - begin) * sizeof(T));
    return in + (end - begin) * sizeof(T);
}

/// Calls f on each plane of `b` (a SampleBuffer, RaySampleBuffer or Framebuffer, const or not)
/// in the packed order; empty planes are packed as nothing. The one list that packing and
/// unpacking share.
template <typename Buffer, typename F>
void forEachPlane(Buffer& b, F&& f) {
    using B = std::remove_const_t<Buffer>;
    if constexpr (std::is_same_v<B, RaySampleBuffer>) f(b.t);
    f(b.color);
    f(b.depth);
    f(b.distance);
    f(b.normal);
    f(b.uv);
    if constexpr (std::is_same_v<B, Framebuffer>) f(b.triangleId);
    else f(b.id);
}

template <typename Buffer>
void packPlanes(const Buffer& b, std::size_t begin, std::size_t end, std::vector<std::byte>& out) {
    forEachPlane(b, [&](const auto& plane) { putRun(plane, begin, end, out); });
}
template <typename Buffer>
std::size_t unpackPlanes(Buffer& b, std::size_t begin, std::size_t end, const std::byte* packed) {
    const std::byte* p = packed;
    forEachPlane(b, [&](auto& plane) { p = getRun(plane, begin, end, p); });
    return std::size_t(p - packed);
}

/// The depth composite of packed samples [begin, end) of b's planes (packPlanes' layout) into
/// b: `key` (one of b's planes: the raster's depth, the ray caster's t) picks where a packed
/// sample wins (nearer, or as near when `packedWinsTies`), in a branch-free pass; then each
/// plane is copied where taken. Returns the bytes read.
template <typename Buffer>
std::size_t compositePlanes(Buffer& b, const std::vector<float>& key, std::size_t begin, std::size_t end,
                            const std::byte* packed, bool packedWinsTies) {
    const std::size_t n = end - begin;
    const std::byte* packedKey = nullptr;
    const std::byte* p = packed;
    forEachPlane(b, [&](auto& plane) {
        if (plane.empty()) return;
        if (static_cast<const void*>(&plane) == static_cast<const void*>(&key)) packedKey = p;
        p += n * sizeof(plane[0]);
    });
    const std::size_t bytes = std::size_t(p - packed);
    PRISM_CHECK(packedKey);
    thread_local std::vector<std::uint8_t> take;
    const std::size_t taken = packedWinsTies ? winners<true>(key.data() + begin, packedKey, n, take)
                                             : winners<false>(key.data() + begin, packedKey, n, take);
    if (taken == 0) return bytes;
    p = packed;
    forEachPlane(b, [&](auto& plane) {
        if (plane.empty()) return;
        copyWhere(plane, begin, p, take);
        p += n * sizeof(plane[0]);
    });
    return bytes;
}

}  // namespace

SampleLayout SampleLayout::of(const SampleBuffer& b) {
    return {!b.distance.empty(), !b.normal.empty(), !b.uv.empty(), !b.id.empty()};
}
SampleLayout SampleLayout::of(const RaySampleBuffer& b) {
    return {!b.distance.empty(), !b.normal.empty(), !b.uv.empty(), !b.id.empty(), true};
}
std::size_t SampleLayout::bytesPerSample() const {
    return (ray ? sizeof(float) + sizeof(Vec3) : sizeof(Rgba8)) + sizeof(float) + (distance ? sizeof(float) : 0) + (normal ? sizeof(Vec3) : 0) +
           (uv ? sizeof(Vec2) : 0) + (id ? sizeof(std::int32_t) : 0);
}

void packSamples(const SampleBuffer& b, std::size_t begin, std::size_t end, std::vector<std::byte>& out) {
    packPlanes(b, begin, end, out);
}

std::size_t unpackSamples(SampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed) {
    return unpackPlanes(b, begin, end, packed);
}

std::size_t compositePacked(SampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed,
                            bool packedIsEarlier) {
    // prism's depth test: a later fragment replaces an earlier one only when nearer.
    return compositePlanes(b, b.depth, begin, end, packed, packedIsEarlier);
}

void packSamples(const RaySampleBuffer& b, std::size_t begin, std::size_t end, std::vector<std::byte>& out) {
    packPlanes(b, begin, end, out);
}

std::size_t unpackSamples(RaySampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed) {
    return unpackPlanes(b, begin, end, packed);
}

std::size_t compositePacked(RaySampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed,
                            bool packedIsEarlier) {
    // The ray caster's nearest hit: a later primitive replaces an earlier one when as near.
    return compositePlanes(b, b.t, begin, end, packed, !packedIsEarlier);
}

void packPixels(const Framebuffer& fb, std::size_t begin, std::size_t end, std::vector<std::byte>& out) {
    packPlanes(fb, begin, end, out);
}

std::size_t unpackPixels(Framebuffer& fb, std::size_t begin, std::size_t end, const std::byte* in) {
    return unpackPlanes(fb, begin, end, in);
}

// ---- plans ----------------------------------------------------------------------------------

SwapPlan binarySwapPlan(int rank, int ranks, std::size_t pixels) {
    PRISM_CHECK(ranks >= 1 && rank >= 0 && rank < ranks);
    int P = 1;
    while (P * 2 <= ranks) P *= 2;
    const int extra = ranks - P;
    SwapPlan plan;
    plan.ownBegin = 0;
    plan.ownEnd = pixels;
    // The fold: pairs (2i, 2i + 1) for i < extra; the odd one sends and drops out.
    int v;  // this process among the P that remain
    if (rank < 2 * extra) {
        if (rank % 2) {
            plan.fold = rank - 1;
            plan.active = false;
            plan.ownBegin = plan.ownEnd = 0;
            return plan;
        }
        plan.fold = rank + 1;
        v = rank / 2;
    } else {
        v = rank - extra;
    }
    auto processOf = [&](int virt) { return virt < extra ? 2 * virt : virt + extra; };
    std::size_t lo = 0, hi = pixels;
    for (int bit = 1; bit < P; bit *= 2) {
        const std::size_t mid = lo + (hi - lo) / 2;
        SwapStep st;
        st.partner = processOf(v ^ bit);
        const bool lower = (v & bit) == 0;
        st.partnerIsEarlier = !lower;
        if (lower) {
            st.keepBegin = lo, st.keepEnd = mid, st.sendBegin = mid, st.sendEnd = hi;
            hi = mid;
        } else {
            st.keepBegin = mid, st.keepEnd = hi, st.sendBegin = lo, st.sendEnd = mid;
            lo = mid;
        }
        plan.steps.push_back(st);
    }
    plan.ownBegin = lo;
    plan.ownEnd = hi;
    return plan;
}

std::vector<std::uint8_t> tileMaskOf(int rank, int ranks, int width, int height) {
    std::vector<std::uint8_t> mask(regionTileCount(width, height), 0);
    for (std::size_t t = 0; t < mask.size(); ++t) mask[t] = int(t % std::size_t(ranks)) == rank ? 1 : 0;
    return mask;
}

std::vector<PixelRect> tilesOf(const std::vector<std::uint8_t>& mask, int width, int height) {
    const int tilesX = (width + kRegionTileSize - 1) / kRegionTileSize;
    std::vector<PixelRect> rects;
    for (std::size_t t = 0; t < mask.size(); ++t) {
        if (!mask[t]) continue;
        const int x0 = int(t % std::size_t(tilesX)) * kRegionTileSize, y0 = int(t / std::size_t(tilesX)) * kRegionTileSize;
        rects.push_back({x0, y0, std::min(x0 + kRegionTileSize, width), std::min(y0 + kRegionTileSize, height)});
    }
    return rects;
}

std::vector<int> framesOf(int rank, int ranks, int frames) {
    std::vector<int> out;
    for (int i = rank; i < frames; i += ranks) out.push_back(i);
    return out;
}

}  // namespace prism::distributed
