// prism/distributed/share.h -- how a distributed render splits its work, and the per-sample
// depth compositing of sort-last rendering. Pure functions, no MPI: the MPI driver
// (prism/distributed/mpi.h) moves their inputs and outputs between processes.
//
// Sort-last: the scene's drawing order is one sequence (the meshes' triangles in scene order,
// then the spheres, planes, polylines and curves). Process r of N draws a consecutive range of
// it; since prism's depth test keeps the first of equally near fragments, the single-process
// image is, sample by sample, the nearest of the N images, the lower range winning ties
// (SampleBuffer, prism/raster/renderer.h). Ranges are cut by triangle count, on mesh
// boundaries for meshes too small to split, the analytic objects and lines with the last range.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/scene.h"

namespace prism::distributed {

using raster::SampleBuffer;
using prism::RaySampleBuffer;

enum class Mode { SortLast, Tiles, Frames };
std::optional<Mode> modeFromName(std::string_view name);  ///< "sort-last", "tiles", "frames"
const char* modeName(Mode mode);

/// One process's part of the scene's drawing order in sort-last rendering.
struct Share {
    std::size_t begin = 0, end = 0;  ///< the meshes' triangles [begin, end), counted in scene order
    bool analytic = false;           ///< also the spheres, planes, polylines and curves (the last share)
    std::size_t triangles() const { return end - begin; }
};

/// The shares of `ranks` processes over meshes of the given triangle counts: cut at about
/// k * total / ranks, a cut inside a mesh of fewer than `minSplit` triangles moved to the nearer
/// end of that mesh (objects stay whole, large meshes split into ranges). Shares may be empty
/// (more processes than objects). Deterministic.
std::vector<Share> splitShares(std::span<const std::size_t> meshTriangles, int ranks, std::size_t minSplit);
/// The default minSplit: meshes under this many triangles are not split.
inline constexpr std::size_t kMinSplitTriangles = 4096;

/// The triangle counts of scene.meshes (0 for an instance without a mesh).
std::vector<std::size_t> meshTriangleCounts(const Scene& scene);

/// The scene holding only `share` of `scene`: its triangles as ranges of the meshes
/// (triangleRange, ids kept through MeshInstance::firstId), the analytic objects and lines when
/// share.analytic (ids kept through Scene::firstAnalyticId); camera, lights, materials and
/// textures as they are.
Scene shareScene(const Scene& scene, const Share& share);
/// shareScene for a scene whose meshes are not all read (SceneFile::rangeMeshes):
/// meshTriangles[i] is mesh i's triangle count in the whole scene, and where an instance holds
/// fewer, readPart(i, b, e, part) puts triangles [b, e) of mesh i into `part` (a copy of the
/// instance: its mesh, and its model where that depends on the whole mesh).
using PartReader = std::function<void(std::size_t mesh, std::size_t begin, std::size_t end, MeshInstance& part)>;
Scene shareScene(const Scene& scene, const Share& share, std::span<const std::size_t> meshTriangles,
                 const PartReader& readPart);

/// Whether sort-last compositing gives the single-process bytes for this scene and settings;
/// the reason when not (anti-aliased lines and curves blend with what is under them).
std::optional<std::string> sortLastRefusal(const Scene& scene, const RenderSettings& settings);

// ---- compositing ----------------------------------------------------------------------------

/// The planes of a SampleBuffer (or of the ray caster's RaySampleBuffer: `ray`) that travel,
/// and the bytes of one sample.
struct SampleLayout {
    bool distance = false, normal = false, uv = false, id = false;
    bool ray = false;  ///< the ray caster's: t and a float colour before the depth
    static SampleLayout of(const SampleBuffer& b);
    static SampleLayout of(const RaySampleBuffer& b);
    std::size_t bytesPerSample() const;
};

/// Samples [begin, end) of `b` as bytes (each plane's run in turn), appended to `out`.
void packSamples(const SampleBuffer& b, std::size_t begin, std::size_t end, std::vector<std::byte>& out);
/// The depth composite of packed samples [begin, end) (as packSamples wrote them) into `b`:
/// a packed sample replaces b's where it is nearer, or equally near and `packedIsEarlier` (it
/// comes from an earlier range of the drawing order). Returns the bytes read.
std::size_t compositePacked(SampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed,
                            bool packedIsEarlier);
/// Samples [begin, end) of `packed` (as packSamples wrote them) copied into `b`.
std::size_t unpackSamples(SampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed);

/// The same for the ray caster's samples (sort-last ray casting without secondary rays, where a
/// sample's colour depends only on its own hit). The ray caster keeps the later of equally near
/// hits (the later triangle of the drawing order, then the spheres, then the planes: Bvh::intersect,
/// SceneAccel::intersect), so the composite compares the hits' t and a packed sample replaces
/// b's where it is nearer, or equally near and NOT `packedIsEarlier`.
void packSamples(const RaySampleBuffer& b, std::size_t begin, std::size_t end, std::vector<std::byte>& out);
std::size_t compositePacked(RaySampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed,
                            bool packedIsEarlier);
std::size_t unpackSamples(RaySampleBuffer& b, std::size_t begin, std::size_t end, const std::byte* packed);

/// Pixels [begin, end) of a framebuffer's planes (colour, depth and the AOVs it holds) as
/// bytes, appended to `out`; unpackPixels copies them back into a framebuffer with the same
/// planes and returns the bytes read. (Gathering tiles and composited regions.)
void packPixels(const Framebuffer& fb, std::size_t begin, std::size_t end, std::vector<std::byte>& out);
std::size_t unpackPixels(Framebuffer& fb, std::size_t begin, std::size_t end, const std::byte* in);

/// The plan of binary-swap compositing over `ranks` processes, each holding an image of its
/// range of the drawing order (ranks in that order). With N not a power of two, the first
/// 2 (N - P) processes (P the largest power of two <= N) first fold in pairs (2i + 1 sends its
/// whole image to 2i), so that the P that remain still hold consecutive ranges; then log2 P
/// rounds, in round k process v (of the P) exchanges half of its current pixel region with
/// v xor 2^k: it keeps the half for its side and composites the partner's half of it. Each ends
/// with 1/P of the pixels composited over all N (regions in pixels: whole pixels' samples).
struct SwapStep {
    int partner = -1;               ///< the process exchanged with
    std::size_t sendBegin = 0, sendEnd = 0;  ///< pixels sent
    std::size_t keepBegin = 0, keepEnd = 0;  ///< pixels kept (and received)
    bool partnerIsEarlier = false;  ///< the partner's range of the drawing order is before ours
};
struct SwapPlan {
    /// The pair fold: -1 none; else the process this one sends its whole image to (fold < rank)
    /// or receives one from (fold > rank).
    int fold = -1;
    bool active = true;             ///< takes part in the rounds (false: sent its image away)
    std::vector<SwapStep> steps;    ///< the rounds, in order
    std::size_t ownBegin = 0, ownEnd = 0;  ///< pixels this process holds composited at the end
};
SwapPlan binarySwapPlan(int rank, int ranks, std::size_t pixels);

/// The 64-pixel region tiles (RenderSettings::tileMask) of a width x height image drawn by
/// process `rank` of `ranks` in a tile farm: tile t (row-major from the bottom row) goes to
/// process t mod ranks, which interleaves the image's busy and empty parts across processes.
std::vector<std::uint8_t> tileMaskOf(int rank, int ranks, int width, int height);
/// The pixel rectangles [x0, x1) x [y0, y1) of the region tiles `mask` selects.
struct PixelRect {
    int x0, y0, x1, y1;
};
std::vector<PixelRect> tilesOf(const std::vector<std::uint8_t>& mask, int width, int height);

/// The frames of an orbit of `frames` that process `rank` of `ranks` renders: rank, rank + ranks...
std::vector<int> framesOf(int rank, int ranks, int frames);

}  // namespace prism::distributed
