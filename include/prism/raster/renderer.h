// prism/raster/renderer.h -- the rasterization pipeline's entry point.
//
// renderRaster draws a Scene the way OpenGL's fixed-function pipeline does (as Mesa renders it):
// vertex stage -> primitive assembly + culling -> clipping -> divide + viewport -> triangle
// setup -> binning to 64x64 tiles -> tiles rasterized in parallel (depth test, shading) ->
// multisample resolve. See docs/architecture/raster.md for the design and
// docs/ALGORITHMS.md sections 3-6 and 8 for the algorithms.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/scene/scene.h"
#include "prism/util/parallel.h"

namespace prism {

/// Renders `scene` with the rasterizer. The bytes of the result do not depend on the number of
/// threads in `pool`. Throws prism::Error for unsupported settings (size, sample count) or a
/// material index out of range.
Framebuffer renderRaster(const Scene& scene, const RenderSettings& settings, ThreadPool& pool);

namespace raster {

/// Counts of what each stage did, for --stats and for tests. Deterministic.
struct RasterStats {
    std::uint64_t trianglesIn = 0;       ///< triangles submitted (all meshes)
    std::uint64_t trianglesCulled = 0;   ///< removed by face culling (or zero area)
    std::uint64_t trianglesOutside = 0;  ///< trivially rejected: wholly outside one frustum plane
    std::uint64_t trianglesClipped = 0;  ///< went through Sutherland-Hodgman
    std::uint64_t trianglesSetUp = 0;    ///< screen triangles after clipping (fan pieces count)
    std::uint64_t linesSetUp = 0;        ///< screen line segments (wireframe, polylines)
    std::uint64_t samplesPassed = 0;     ///< samples that passed the depth test and were written
};

/// One primitive's visit to the probed pixel (RasterDebug::probe), in drawing order: what the
/// rasterizer itself computed there. Recorded by drawing each primitive of the pixel's tile a
/// second time into a one-pixel target (the same drawTriangleInTile / drawLinesInTile code,
/// depth cleared to +inf so every covered sample reports its depth and the shaded colour),
/// then for real into the tile: no second implementation of coverage, depth or shading.
struct ProbeFragment {
    enum class Source : std::uint8_t { Mesh, Sphere, Plane, Line };
    Source source = Source::Mesh;
    /// Mesh: index into Scene::meshes; Sphere / Plane: into Scene::spheres / planes; Line: -1.
    int object = -1;
    std::uint32_t triangle = 0;  ///< the triangle of the draw's (possibly tessellated) mesh
    std::int32_t id = -1;        ///< the triangle id AOV's number (primitive_ids.h); -2 for lines
    unsigned covered = 0;        ///< bit s: sample s is inside the primitive
    unsigned passed = 0;         ///< bit s: sample s passed the depth test (GL_LESS) and was written
    /// bit s: it wrote sample s's depth (a passing triangle; an anti-aliased line only where its
    /// coverage is >= 1/2, overlays never): what the depth buffer and the id AOV then hold.
    unsigned wroteDepth = 0;
    std::array<float, 8> depth{};   ///< the fragment's window depth at each covered sample
    std::array<float, 8> before{};  ///< the depth buffer's value there before this primitive
    std::uint32_t color = 0;     ///< the fragment's shaded RGBA8 (once per pixel, at its centre)
    bool backFacing = false;
    bool shadedAtCentre = true;  ///< several samples: the colour is shaded at the pixel centre
    // The rasterizer's own numbers for the pixel centre (triangles): the edge values E_k of the
    // set-up triangle (vertex k of the set-up order, counter-clockwise), 1 / (2 area) and 1 / w
    // of its vertices, the varyings of its three vertices (layout below) and whether assembly
    // clipped it (the set-up triangle is then a piece of the mesh triangle).
    std::array<std::int64_t, 3> edge{};
    float invArea2 = 0;
    std::array<float, 3> invW{};
    std::array<std::array<float, 12>, 3> varyings{};
    int colorOffset = -1, normalOffset = -1, positionOffset = -1, uvOffset = -1;
    /// Lines: the end pixels and window depths of the segment.
    int lineX0 = 0, lineY0 = 0, lineX1 = 0, lineY1 = 0;
    float lineZ0 = 0, lineZ1 = 0;
};

/// The probe's result: every fragment that reached the pixel, and its samples at the end.
struct ProbeResult {
    std::vector<ProbeFragment> fragments;
    std::array<float, 8> finalDepth{};       ///< each sample's depth after the frame
    std::array<std::uint32_t, 8> finalColor{};  ///< each sample's RGBA8 after the frame
};

/// Test and inspection hooks that the normal renderRaster never uses.
struct RasterDebug {
    /// Record every fragment that reaches this pixel (window coordinates: x right, y up) into
    /// RasterResult::probe (prism/explain/pixel.h explains them). Off: no cost (one test per tile).
    std::optional<std::array<int, 2>> probe;
    /// Instead of depth testing and shading, count how many primitives cover each sample (no
    /// depth test): RasterResult::coverage gets width * height * samples counts.
    bool countCoverage = false;
    /// The set-up primitive budget of a batch; 0: the renderer's own (kBatchPrimitives in
    /// renderer.cpp). The frame is assembled, binned and drawn in batches of chunks, each closed
    /// once it holds this many set-up triangles and lines; any budget gives the same bytes.
    std::size_t batchPrimitives = 0;
    /// One sample: the most pixels of bounds in a tile for which a triangle takes the tiny path
    /// (the scalar per-pixel loop, no row-kernel setup); -1: the renderer's own threshold
    /// (kTinyTrianglePixels in src/raster/tile.h), 0: never. Any value gives the same bytes.
    int tinyTrianglePixels = -1;
    /// Each draw's vertex stage over its whole mesh, once (the fallback for meshes without index
    /// locality), instead of per group of chunks over the vertices those chunks index. Same bytes.
    bool wholeVertexBuffers = false;
    /// The chunks of a vertex window (rounded to whole groups of chunks); 0: the renderer's own
    /// (kWindowChunks in renderer.cpp). Any window gives the same bytes.
    std::size_t vertexWindowChunks = 0;
};

/// Wall-clock time of each phase of one render, in milliseconds (not deterministic).
struct StageTimes {
    double vertex = 0;   ///< vertex stage, all meshes
    double setup = 0;    ///< assembly, clipping, setup and binning
    double raster = 0;   ///< tile rasterization, shading and resolve
    double total = 0;    ///< including the framebuffer allocation
};

struct RasterResult {
    Framebuffer framebuffer;
    /// With RasterDebug::countCoverage: per sample counts, index (y * width + x) * samples + s.
    std::vector<std::uint32_t> coverage;
    int samples = 1;
    RasterStats stats;
    StageTimes times;
    int batches = 0;                       ///< how many batches the frame was drawn in
    std::size_t peakBatchPrimitives = 0;   ///< the most set-up triangles and lines held at once
    std::size_t peakVertices = 0;          ///< the most vertex-stage vertices held at once
    std::uint64_t verticesShaded = 0;      ///< vertices run through the vertex stage (windows overlap)
    ProbeResult probe;                     ///< with RasterDebug::probe
};

/// What the rasterizer keeps from one frame to the next, so that a repeated frame allocates
/// nothing: the vertex buffers, the set-up batches (triangles, varyings, bins), the tiles'
/// scratch and multisample storage, the per-chunk tables, and the tessellation of the analytic
/// spheres and planes (redone only when they, or for an infinite plane the camera, change).
/// One FrameStorage serves one render at a time; prism::Renderer holds one.
class FrameStorage {
public:
    FrameStorage();
    ~FrameStorage();
    FrameStorage(FrameStorage&&) noexcept;
    FrameStorage& operator=(FrameStorage&&) noexcept;
    struct Data;  ///< defined in renderer.cpp
    Data& data() { return *data_; }

private:
    std::unique_ptr<Data> data_;
};

/// renderRaster into an existing framebuffer, reusing its storage (no allocation when the size
/// is unchanged) and, when given, the storage of the frames before: for repeated frames
/// (prism::Renderer, --frames, --orbit) and benchmarks. Same bytes as renderRaster.
RasterStats renderRasterInto(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                             Framebuffer& target, FrameStorage* storage = nullptr);

/// Every sample of a frame before the multisample resolve: what renderRaster resolves into its
/// Framebuffer. Sample s of pixel (x, y) is at index (y * width + x) * samples + s; each plane
/// holds what the framebuffer's does, per sample (colour, window depth, and the AOVs that
/// RenderSettings asks for; the others empty). With one sample it is the framebuffer itself.
/// Samples can be composited by depth before the resolve (a distributed render: prism's
/// depth test keeps the first of equally near fragments, so the image of triangles drawn in
/// order is the per-sample nearest of the images of consecutive ranges of them, the earlier
/// range winning ties).
struct SampleBuffer {
    int width = 0, height = 0, samples = 1;
    std::vector<Rgba8> color;
    std::vector<float> depth, distance;
    std::vector<Vec3> normal;
    std::vector<Vec2> uv;
    std::vector<std::int32_t> id;

    std::size_t index(int x, int y, int s) const {
        return (std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(samples) + std::size_t(s);
    }
    std::size_t size() const { return color.size(); }
};

/// renderRaster without the resolve: every sample. resolveSamples(renderRasterSamples(...))
/// has the bytes of renderRaster(...).
SampleBuffer renderRasterSamples(const Scene& scene, const RenderSettings& settings, ThreadPool& pool);

/// Draws `scene` over the samples already in `target` (as OpenGL draws without a glClear):
/// depth-tested against them, blended onto them. Drawing scene A's objects, then scene B's over
/// them, gives the samples of one scene drawing A's then B's (same camera and settings). The
/// target's size, sample count and planes must be those `settings` asks for (else
/// prism::Error).
void renderRasterSamplesOver(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                             SampleBuffer& target);

/// The multisample resolve renderRaster applies: the rounded average of each pixel's sample
/// colours (box filter); depth, distance and the other AOVs of its nearest sample (the first of
/// equally near ones).
Framebuffer resolveSamples(const SampleBuffer& samples);

/// renderRaster with hooks and statistics.
RasterResult renderRasterDetailed(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                                  const RasterDebug& debug = {});

}  // namespace raster
}  // namespace prism
