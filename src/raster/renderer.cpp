// The pipeline driver: runs the stages in order over the scene, in parallel where each work
// item owns its output (vertex blocks, triangle chunks, screen tiles), so the image does not
// depend on the number of threads. Big scenes are drawn in batches of chunks, which bounds the
// set-up storage (renderInto).
#include "prism/raster/renderer.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <mutex>
#include <span>
#include <string>

#include "prism/raster/pipeline.h"
#include "prism/raster/shadow_map.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/tessellate.h"
#include "prism/util/error.h"
#include "tile.h"
#include "util/huge_pages.h"

#if !defined(PRISM_NO_SIMD)
#include <immintrin.h>
#endif

namespace prism {

namespace raster {

// Named, not anonymous: FrameStorage::Data (a class with linkage) holds these types.
namespace frame_detail {

void addStats(RasterStats& sum, const RasterStats& s) {
    sum.trianglesIn += s.trianglesIn;
    sum.trianglesCulled += s.trianglesCulled;
    sum.trianglesOutside += s.trianglesOutside;
    sum.trianglesClipped += s.trianglesClipped;
    sum.trianglesSetUp += s.trianglesSetUp;
    sum.linesSetUp += s.linesSetUp;
    sum.samplesPassed += s.samplesPassed;
}

/// The set-up primitives (triangles and lines) after which a batch of chunks is closed and
/// drawn; see renderInto. About 3 MB of set-up triangles, varyings and bin entries: on sphere1M
/// at 1080p the peak resident memory falls from 96.8 MiB (one batch) to 72.8 MiB (86.7 MiB with
/// 65536, 68.1 MiB with 4096) at the same instruction count (863 M per frame), and a batch
/// still spans several groups of chunks and dozens of tiles.
constexpr std::size_t kBatchPrimitives = std::size_t(1) << 14;
/// The most chunks assembled and binned together (in parallel) before the batch's size is
/// checked; fewer for a budget under kBatchGroupChunks chunks (budget / kChunkTriangles), so a
/// batch overshoots its budget by at most about one budget's worth.
constexpr std::size_t kBatchGroupChunks = 8;
/// A draw's vertex stage runs per window of about kWindowChunks chunks (a whole number of
/// groups), over the vertex index range the window's triangles use, when the draw spans several
/// windows and they together hold at most kWindowOverlap16 / 16 times the mesh's vertices
/// (vertices shared by two windows are transformed twice); otherwise (no index locality) once
/// over the whole mesh. 64 chunks: 131072 triangles, about 2 MB of Gouraud vertices on a
/// sphere, ~2.5% of sphere1M's vertices transformed twice (at 8 chunks, one group, the vertex
/// stage ran 19% more vertices, +10 M instructions a frame; at 32 chunks 5%, +2.5 M).
constexpr std::size_t kWindowChunks = 64;
constexpr std::size_t kWindowOverlap16 = 20;  // 1.25x

struct IndexRange {
    std::uint32_t lo, hi;  // [lo, hi]; lo > hi when empty
};

#if !defined(PRISM_NO_SIMD)
/// indexRange's first n / 8 * 8 indices in AVX2 lanes (min and max are exact: the same result);
/// sets i to where the scalar tail starts.
__attribute__((target("avx2"))) IndexRange indexRangeAvx2(const std::uint32_t* idx, std::size_t n, std::size_t& i) {
    __m256i lo = _mm256_set1_epi32(-1), hi = _mm256_setzero_si256(), lo2 = lo, hi2 = hi;
    const __m256i* v8 = reinterpret_cast<const __m256i*>(idx);
    for (i = 0; i + 32 <= n; i += 32) {  // four vectors an iteration, two chains
        const __m256i a = _mm256_loadu_si256(v8 + i / 8), b = _mm256_loadu_si256(v8 + i / 8 + 1);
        const __m256i c = _mm256_loadu_si256(v8 + i / 8 + 2), d = _mm256_loadu_si256(v8 + i / 8 + 3);
        lo = _mm256_min_epu32(lo, _mm256_min_epu32(a, b));
        hi = _mm256_max_epu32(hi, _mm256_max_epu32(a, b));
        lo2 = _mm256_min_epu32(lo2, _mm256_min_epu32(c, d));
        hi2 = _mm256_max_epu32(hi2, _mm256_max_epu32(c, d));
    }
    for (; i + 8 <= n; i += 8) {
        const __m256i v = _mm256_loadu_si256(v8 + i / 8);
        lo = _mm256_min_epu32(lo, v);
        hi = _mm256_max_epu32(hi, v);
    }
    lo = _mm256_min_epu32(lo, lo2);
    hi = _mm256_max_epu32(hi, hi2);
    alignas(32) std::uint32_t l[8], h[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(l), lo);
    _mm256_store_si256(reinterpret_cast<__m256i*>(h), hi);
    IndexRange r{l[0], h[0]};
    for (int k = 1; k < 8; ++k) r = {std::min(r.lo, l[k]), std::max(r.hi, h[k])};
    return r;
}
#endif

/// The smallest and largest of idx[0, n).
IndexRange indexRange(const std::uint32_t* idx, std::size_t n, bool simd) {
    IndexRange r{std::numeric_limits<std::uint32_t>::max(), 0};
    std::size_t i = 0;
#if !defined(PRISM_NO_SIMD)
    if (simd) r = indexRangeAvx2(idx, n, i);
#else
    (void)simd;
#endif
    for (; i < n; ++i) r = {std::min(r.lo, idx[i]), std::max(r.hi, idx[i])};
    return r;
}

/// The samples of one tile while it is drawn (several samples per pixel, or coverage counts).
struct TileSamples {
    std::vector<Rgba8> color;
    std::vector<float> depth, distance;
    std::vector<Vec3> normal;
    std::vector<Vec2> uv;
    std::vector<std::int32_t> id;
    std::vector<std::uint32_t> coverage;

    /// n samples of background, depth 1, distance +inf, empty AOVs and zero coverage, for the
    /// planes `settings` asks for.
    void clear(std::size_t n, const RenderSettings& settings, Rgba8 background, bool countCoverage) {
        color.assign(n, background);
        depth.assign(n, 1.0f);
        if (settings.wantDistance) distance.assign(n, std::numeric_limits<float>::infinity());
        if (settings.wantNormal) normal.assign(n, Vec3(0, 0, 0));
        if (settings.wantUv) uv.assign(n, Framebuffer::kAovNoUv);
        if (settings.wantTriangleId) id.assign(n, Framebuffer::kAovNoPrimitive);
        if (countCoverage) coverage.assign(n, 0);
    }
};

/// A thread's scratch, reused from tile to tile.
struct TileScratch {
    TileSamples samples;
    LineScratch lines;
};

/// Triangles [begin, end) of draw `draw`; `phase` as SetupChunk::phase.
struct ChunkRange {
    std::size_t draw, begin, end;
    std::uint8_t phase = 0;
};

bool sameSpheres(const std::vector<Sphere>& a, const std::vector<Sphere>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Sphere& x, const Sphere& y) {
        return x.center == y.center && x.radius == y.radius && x.material == y.material && x.shade == y.shade &&
               x.slices == y.slices && x.stacks == y.stacks;
    });
}
bool samePlanes(const std::vector<Plane>& a, const std::vector<Plane>& b) {
    return std::equal(a.begin(), a.end(), b.begin(), b.end(), [](const Plane& x, const Plane& y) {
        return x.point == y.point && x.normal == y.normal && x.halfSize == y.halfSize && x.material == y.material &&
               x.shade == y.shade;
    });
}

}  // namespace frame_detail
using namespace frame_detail;

/// Everything renderInto keeps from frame to frame (see FrameStorage in renderer.h). Vectors are
/// cleared or assigned, never shrunk, so their storage serves the next frame.
struct FrameStorage::Data {
    // The analytic primitives as tessellated for the last frame, and what they were made from
    // (an infinite plane's square reaches past the far plane, so it depends on the camera).
    std::vector<Sphere> spheres;
    std::vector<Plane> planes;
    Vec3 eye;
    float far = 0;
    bool analyticValid = false;
    std::vector<MeshInstance> analytic;

    std::vector<VertexBuffer> vertices;  ///< per draw, while its window is assembled
    std::vector<VertexBuffer> spare;     ///< buffers between uses
    std::vector<SetupChunk> slots;       ///< a batch's chunks
    SetupChunk lineChunk;
    std::vector<TileScratch> scratch;    ///< per thread
    std::vector<std::unique_ptr<TileSamples>> kept, keptSpare;  ///< multisampled tiles across batches
    std::vector<ChunkRange> ranges;
    std::vector<IndexRange> chunkIndices;
    std::vector<VertexWindow> windowOf;
    std::vector<char> windowFirst, windowLast, windowed;
    std::vector<std::size_t> windowSum, windowCount;
    std::vector<std::uint64_t> tilePassed;
    std::vector<Vec4> oitAccum;   ///< TransparencyMode::Oit: per sample of the frame
    std::vector<float> oitReveal;
    std::vector<std::uint8_t> blendOf;  ///< per draw: 0 no Blend triangle, 1 some, 2 all
    std::vector<std::pair<float, std::size_t>> blendOrder;

    /// The analytic primitives of `scene` as meshes, tessellated again only when they changed.
    const std::vector<MeshInstance>& analyticOf(const Scene& scene) {
        bool infinite = false;
        for (const Plane& p : scene.planes) infinite = infinite || !(p.halfSize > 0);
        const bool same = analyticValid && sameSpheres(spheres, scene.spheres) && samePlanes(planes, scene.planes) &&
                          (!infinite || (eye == scene.camera.eye && far == scene.camera.far));
        if (!same) {
            analyticValid = false;
            analytic = tessellateAnalytic(scene);
            spheres = scene.spheres;
            planes = scene.planes;
            eye = scene.camera.eye;
            far = scene.camera.far;
            analyticValid = true;
        }
        return analytic;
    }
};

FrameStorage::FrameStorage() : data_(std::make_unique<Data>()) {}
FrameStorage::~FrameStorage() = default;
FrameStorage::FrameStorage(FrameStorage&&) noexcept = default;
FrameStorage& FrameStorage::operator=(FrameStorage&&) noexcept = default;

namespace {

/// OpenGL's fog on the samples of one tile whose depth a fragment wrote (depth < 1: GL_LESS never
/// passes a fragment at the cleared depth 1, so the others hold the background, which GL does
/// not fog). Called once per tile after its last primitive, before the resolve: the visible
/// sample's colour and depth are those of the fragment that won the depth test, so this is
/// fogging that fragment (docs/ALGORITHMS.md, "Fog").
void fogTile(const Fog& fog, const FogCoordinate& coordinate, const TileTarget& tile) {
    const std::size_t n = std::size_t(tile.x1 - tile.x0) * std::size_t(tile.samples);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t row = tile.index(tile.x0, y);
        for (std::size_t i = row; i < row + n; ++i)
            if (tile.depth[i] < 1.0f) tile.color[i] = applyFog(fog, tile.color[i], coordinate(tile.depth[i]));
    }
}

/// The OIT accumulators of one tile's samples back to nothing accumulated (blend.h).
void clearOitTile(const TileTarget& tile) {
    const std::size_t n = std::size_t(tile.x1 - tile.x0) * std::size_t(tile.samples);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t o = tile.oitIndex(tile.x0, y);
        std::fill_n(tile.oitAccum + o, n, Vec4(0, 0, 0, 0));
        std::fill_n(tile.oitReveal + o, n, 1.0f);
    }
}

/// Weighted blended OIT's composite of one tile's samples over their opaque colour, after the
/// tile's last primitive (oitComposite, blend.h).
void compositeOitTile(const TileTarget& tile) {
    const std::size_t n = std::size_t(tile.x1 - tile.x0) * std::size_t(tile.samples);
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t o = tile.oitIndex(tile.x0, y), c = tile.index(tile.x0, y);
        for (std::size_t i = 0; i < n; ++i) tile.color[c + i] = oitComposite(tile.color[c + i], tile.oitAccum[o + i], tile.oitReveal[o + i]);
    }
}

/// Throws prism::Error for an image size or sample count the rasterizer does not support.
void checkSettings(const RenderSettings& settings) {
    const int W = settings.width, H = settings.height;
    if (W < 1 || H < 1 || W > kMaxFramebufferSize || H > kMaxFramebufferSize)
        throw Error("image size " + std::to_string(W) + "x" + std::to_string(H) + " is outside 1.." +
                    std::to_string(kMaxFramebufferSize));
    samplePattern(settings.samples);  // throws for unsupported counts
    static_assert(kTileSize == kRegionTileSize, "a region tile of RenderSettings::tileMask is one raster tile");
    (void)tileSelected(settings, 0, 0);  // throws for a mask of the wrong size
}

/// Sizes the AOV planes of `fb` that `settings` asks for (the tiles clear them) and drops the
/// others.
void prepareAovPlanes(Framebuffer& fb, const RenderSettings& settings, std::size_t n) {
    if (settings.wantNormal) resizeAdvised(fb.normal, n);
    else fb.normal.clear();
    if (settings.wantUv) resizeAdvised(fb.uv, n);
    else fb.uv.clear();
    if (settings.wantTriangleId) resizeAdvised(fb.triangleId, n);
    else fb.triangleId.clear();
}

/// The framebuffer's AOV planes at `origin` (a tile's first pixel); null for those it lacks.
AovPlanes aovPlanesOf(Framebuffer& fb, std::size_t origin) {
    AovPlanes a;
    if (!fb.normal.empty()) a.normal = fb.normal.data() + origin;
    if (!fb.uv.empty()) a.uv = fb.uv.data() + origin;
    if (!fb.triangleId.empty()) a.id = fb.triangleId.data() + origin;
    return a;
}
void clearAov(const AovPlanes& a, std::size_t at, std::size_t n) {
    if (a.normal) std::fill_n(a.normal + at, n, Vec3(0, 0, 0));
    if (a.uv) std::fill_n(a.uv + at, n, Framebuffer::kAovNoUv);
    if (a.id) std::fill_n(a.id + at, n, Framebuffer::kAovNoPrimitive);
}
void copyAov(const AovPlanes& from, std::size_t i, const AovPlanes& to, std::size_t o) {
    if (from.normal) to.normal[o] = from.normal[i];
    if (from.uv) to.uv[o] = from.uv[i];
    if (from.id) to.id[o] = from.id[i];
}

/// One pixel's resolve from its S samples: the rounded average colour (box filter) and which
/// sample is the nearest (the first of equally near ones), whose depth and AOVs the pixel takes.
struct ResolvedPixel {
    Rgba8 color;
    std::size_t nearest;
};
ResolvedPixel resolvePixel(const Rgba8* color, const float* depth, int S) {
    unsigned sum[4] = {0, 0, 0, 0};
    std::size_t nearest = 0;
    for (int s = 0; s < S; ++s) {
        const Rgba8 c = color[s];
        for (int ch = 0; ch < 4; ++ch) sum[ch] += channel(c, ch);
        if (depth[s] < depth[nearest]) nearest = std::size_t(s);
    }
    const unsigned half = unsigned(S) / 2;
    return {packRgba8(std::uint8_t((sum[0] + half) / unsigned(S)), std::uint8_t((sum[1] + half) / unsigned(S)),
                      std::uint8_t((sum[2] + half) / unsigned(S)), std::uint8_t((sum[3] + half) / unsigned(S))),
            nearest};
}

/// Resolves the samples `sm` of `tile` into the framebuffer (resolvePixel per pixel).
void resolveTile(const TileSamples& sm, const TileTarget& tile, Framebuffer& fb) {
    const int S = tile.samples;
    const AovPlanes fbAov = aovPlanesOf(fb, 0);
    for (int y = tile.y0; y < tile.y1; ++y)
        for (int x = tile.x0; x < tile.x1; ++x) {
            const std::size_t base = tile.index(x, y), out = fb.index(x, y);
            if (S == 1) {
                fb.color[out] = sm.color[base];
                fb.depth[out] = sm.depth[base];
                if (tile.distance) fb.distance[out] = sm.distance[base];
                copyAov(tile.aov, base, fbAov, out);
                continue;
            }
            const ResolvedPixel r = resolvePixel(sm.color.data() + base, sm.depth.data() + base, S);
            fb.color[out] = r.color;
            fb.depth[out] = sm.depth[base + r.nearest];
            if (tile.distance) fb.distance[out] = sm.distance[base + r.nearest];
            copyAov(tile.aov, base + r.nearest, fbAov, out);
        }
}

/// Copies the samples `sm` of `tile` into the frame's sample buffer (renderRasterSamples), or
/// (`load`) the frame's samples of the tile into `sm` (renderRasterSamplesOver).
void copyTileSamples(TileSamples& sm, const TileTarget& tile, SampleBuffer& frame, bool load) {
    const std::size_t S = std::size_t(tile.samples);
    auto copy = [&](auto& tilePlane, auto& framePlane, std::size_t t, std::size_t f, std::size_t n) {
        if (framePlane.empty()) return;
        if (load) std::copy_n(framePlane.data() + f, n, tilePlane.data() + t);
        else std::copy_n(tilePlane.data() + t, n, framePlane.data() + f);
    };
    for (int y = tile.y0; y < tile.y1; ++y) {
        const std::size_t t = tile.index(tile.x0, y), f = frame.index(tile.x0, y, 0);
        const std::size_t n = std::size_t(tile.x1 - tile.x0) * S;
        copy(sm.color, frame.color, t, f, n);
        copy(sm.depth, frame.depth, t, f, n);
        copy(sm.distance, frame.distance, t, f, n);
        copy(sm.normal, frame.normal, t, f, n);
        copy(sm.uv, frame.uv, t, f, n);
        copy(sm.id, frame.id, t, f, n);
    }
}

/// The whole pipeline into `fb`. `fbCleared`: fb already holds the background, depth 1 and
/// (if wanted) distance +inf everywhere; otherwise each tile clears its own pixels first.
/// `keep` (several samples a pixel): the tiles' samples go there, sized already, instead of
/// being resolved into fb; with `drawOver`, each tile starts from keep's samples instead of
/// clearing them.
RasterResult renderInto(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                        const RasterDebug& debug, Framebuffer& fb, bool fbCleared, FrameStorage::Data& st,
                        SampleBuffer* keep = nullptr, bool drawOver = false, bool fogged = true) {
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    const Clock::time_point t0 = Clock::now();
    checkSettings(settings);
    const int W = settings.width, H = settings.height;
    const int S = settings.samples;
    const std::span<const std::array<int, 2>> pattern = samplePattern(S);

    RasterResult result;
    result.samples = S;
    const Rgba8 clear = toRgba8(scene.background);
    if (!fbCleared) {
        // Reuse the storage; the tiles clear it in parallel.
        const std::size_t n = std::size_t(W) * std::size_t(H);
        fb.width = W;
        fb.height = H;
        // A new size's planes on huge pages (a 1080p plane is 2,000 4 KiB faults otherwise).
        resizeAdvised(fb.color, n);
        resizeAdvised(fb.depth, n);
        if (settings.wantDistance) resizeAdvised(fb.distance, n);
        else fb.distance.clear();
        prepareAovPlanes(fb, settings, n);
    }
    if (debug.countCoverage) result.coverage.assign(std::size_t(W) * std::size_t(H) * std::size_t(S), 0);

    const float aspect = float(W) / float(H);
    const Mat4 viewProjection = scene.camera.projection(aspect) * scene.camera.view();
    const Mat4 viewportMatrix = viewport(float(W), float(H));
    const TileGrid grid = TileGrid::of(W, H);
    // Fog: on each tile's samples after its last primitive (fogTile). Not on an overlay drawn
    // over samples already fogged (renderRasterSamplesOver), nor when counting coverage.
    const bool fogOn = fogged && scene.fog.enabled() && !debug.countCoverage;
    const FogCoordinate fogCoordinate(scene.camera.projection(aspect));

    const Clock::time_point t1 = Clock::now();
    // Stage 1 per draw: resolve state, transform and light the vertices.
    // Analytic spheres and planes are tessellated here; the ray caster keeps them exact.
    const std::vector<MeshInstance>& analytic = st.analyticOf(scene);
    // The triangle id AOV's numbering (primitive_ids.h): tessellateAnalytic makes one instance
    // per sphere, then one per plane with a usable normal.
    const PrimitiveIds ids = primitiveIds(scene);
    if (settings.wantTriangleId && ids.count > kMaxPrimitiveIds)
        throw Error("the scene has " + std::to_string(ids.count) + " primitives, more than the triangle id AOV's " +
                    std::to_string(kMaxPrimitiveIds));
    std::vector<std::int64_t> analyticIds;
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) analyticIds.push_back(ids.firstSphere + std::int64_t(i));
    for (std::size_t j = 0; j < scene.planes.size(); ++j)
        if (length(scene.planes[j].normal) > 0) analyticIds.push_back(ids.firstPlane + std::int64_t(j));
    PRISM_CHECK(analyticIds.size() == analytic.size());
    std::vector<DrawContext> draws;
    draws.reserve(scene.meshes.size() + analytic.size());
    for (const auto* list : {&scene.meshes, &analytic})
        for (std::size_t i = 0; i < list->size(); ++i) {
            const MeshInstance& inst = (*list)[i];
            if (!inst.mesh || inst.mesh->triangleCount() == 0) continue;
            draws.push_back(makeDrawContext(scene, inst, settings, viewProjection, settings.wantDistance, &pool));
            const bool isMesh = list == &scene.meshes;
            draws.back().idBase = isMesh ? ids.firstOfMesh[i] : analyticIds[i];
            draws.back().idPerTriangle = isMesh;
        }
    // Shadow maps: every light's, from every triangle of the frame, before any draw is shaded.
    std::optional<ShadowMaps> shadowMaps;
    if (settings.shadows && !scene.lights.empty() && !debug.countCoverage) {
        shadowMaps = buildShadowMaps(scene, scene.meshes, analytic, settings.shadowMap, aspect, pool);
        for (DrawContext& d : draws) d.shadowMaps = &*shadowMaps;
    }
    // Which scene object each draw is (for RasterDebug::probe).
    std::vector<ProbeFragment::Source> drawSource;
    std::vector<int> drawObject;
    for (std::size_t i = 0; i < scene.meshes.size(); ++i)
        if (scene.meshes[i].mesh && scene.meshes[i].mesh->triangleCount() > 0) {
            drawSource.push_back(ProbeFragment::Source::Mesh);
            drawObject.push_back(int(i));
        }
    {
        std::size_t a = 0;
        for (std::size_t i = 0; i < scene.spheres.size(); ++i, ++a)
            if (analytic[a].mesh && analytic[a].mesh->triangleCount() > 0) {
                drawSource.push_back(ProbeFragment::Source::Sphere);
                drawObject.push_back(int(i));
            }
        for (std::size_t j = 0; j < scene.planes.size(); ++j)
            if (length(scene.planes[j].normal) > 0) {
                if (analytic[a].mesh && analytic[a].mesh->triangleCount() > 0) {
                    drawSource.push_back(ProbeFragment::Source::Plane);
                    drawObject.push_back(int(j));
                }
                ++a;
            }
    }
    PRISM_CHECK(drawSource.size() == draws.size());
    std::vector<VertexBuffer>& vertices = st.vertices;
    for (VertexBuffer& v : vertices)
        if (v.cx.capacity() > 0) st.spare.push_back(std::move(v));  // left by an exception
    vertices.clear();
    vertices.resize(draws.size());
    const Clock::time_point t2 = Clock::now();

    // Stages 2-5 + binning run per fixed-size chunk of triangles. The frame is drawn in batches
    // of consecutive chunks, so that the set-up storage stays bounded (as llvmpipe flushes its
    // scene to the rasterizer when its bins fill): chunks are assembled and binned `group` at a
    // time, a batch is closed once its chunks hold `budget` set-up primitives, then every tile
    // draws that batch's lists on top of the earlier ones. Budget and group are fixed, never
    // derived from the thread count, and each tile still draws every chunk's list in submission
    // order, so the bytes do not depend on them.
    //
    // Blend triangles (shading/blend.h) come after every other one: the opaque phase holds the
    // draws' other triangles in scene order, then the blend phase the draws with Blend
    // triangles, sorted back to front (TransparencyMode::Sorted: the eye-plane depth of the
    // centre of the draw's bounding box, farthest first, ties in scene order) or in scene order.
    // A draw with both kinds is assembled in each phase, each keeping its own kind (phase 1, 2).
    // Wireframe draws ignore alpha (lines are opaque).
    std::vector<ChunkRange>& ranges = st.ranges;
    ranges.clear();
    std::vector<std::uint8_t>& blendOf = st.blendOf;
    blendOf.assign(draws.size(), 0);
    if (!settings.wireframe)
        for (std::size_t d = 0; d < draws.size(); ++d) {
            const DrawContext& dc = draws[d];
            const std::size_t nt = dc.mesh->triangleCount();
            std::size_t blended = 0;
            if (dc.uniformMaterial) blended = dc.material->alphaMode == AlphaMode::Blend ? nt : 0;
            else
                for (std::size_t t = 0; t < nt; ++t) blended += dc.materialOf(t).alphaMode == AlphaMode::Blend ? 1 : 0;
            blendOf[d] = blended == 0 ? 0 : blended == nt ? 2 : 1;
        }
    auto addRanges = [&](std::size_t d, std::uint8_t phase) {
        const std::size_t nt = draws[d].mesh->triangleCount();
        for (std::size_t b = 0; b < nt; b += kChunkTriangles) ranges.push_back({d, b, std::min(nt, b + kChunkTriangles), phase});
    };
    for (std::size_t d = 0; d < draws.size(); ++d)
        if (blendOf[d] != 2) addRanges(d, blendOf[d] == 1 ? 1 : 0);
    const std::size_t opaqueEnd = ranges.size();
    std::vector<std::pair<float, std::size_t>>& blendOrder = st.blendOrder;
    blendOrder.clear();
    for (std::size_t d = 0; d < draws.size(); ++d) {
        if (blendOf[d] == 0) continue;
        const Aabb box = draws[d].mesh->bounds();
        const Vec3 centre = transformPoint(draws[d].model, (box.lo + box.hi) * 0.5f);
        blendOrder.emplace_back(dot(draws[d].eye - centre, draws[d].viewAxis), d);
    }
    if (settings.transparency == TransparencyMode::Sorted)
        std::stable_sort(blendOrder.begin(), blendOrder.end(),
                         [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& [depth, d] : blendOrder) addRanges(d, blendOf[d] == 1 ? 2 : 0);
    const bool hasBlend = ranges.size() > opaqueEnd;
    const bool oitOn = hasBlend && settings.transparency == TransparencyMode::Oit && !debug.countCoverage;
    // Polylines, then curves (flattened now, with this frame's projection, and expanded into
    // their overlays): one more chunk of lines after the meshes, drawn last, as submitted.
    std::vector<Stroke> strokes;
    for (const Polyline& pl : scene.polylines) {
        Stroke st;
        st.points = pl.points;
        st.color = pl.color;
        st.width = pl.width;
        st.style.antialiased = pl.antialiased;
        strokes.push_back(std::move(st));
    }
    for (const SceneCurve& curve : scene.curves)
        for (Stroke& st : curveStrokes(curve, viewProjection, W, H, scene.background)) strokes.push_back(std::move(st));
    SetupChunk& lineChunk = st.lineChunk;
    lineChunk.reset();
    const bool hasLines = !strokes.empty();
    if (hasLines) {
        DrawContext eyeOnly;
        eyeOnly.eye = scene.camera.eye;
        eyeOnly.orthographic = scene.camera.orthographic();
        eyeOnly.viewAxis = normalize(scene.camera.eye - scene.camera.target);
        auto add = [&](const Stroke& st, const Vec3& a, const Vec3& b, const LineStyle& style) {
            std::optional<LineSetup> l =
                setupLine(viewProjection * Vec4(a, 1.0f), viewProjection * Vec4(b, 1.0f), st.color, st.color,
                          eyeDistance(eyeOnly, a), eyeDistance(eyeOnly, b), st.width, viewportMatrix, W, H, style);
            if (!l) return;
            lineChunk.order.push_back(std::uint32_t(lineChunk.lines.size()) | kLineBit);
            lineChunk.lines.push_back(*l);
            ++lineChunk.stats.linesSetUp;
        };
        for (std::size_t si = 0; si < strokes.size(); ++si) {
            const Stroke& st = strokes[si];
            LineStyle style = st.style;
            style.stroke = std::uint32_t(si) + 1;
            if (style.marker)
                for (const Vec3& p : st.points) add(st, p, p, style);
            else
                for (std::size_t i = 0; i + 1 < st.points.size(); ++i) add(st, st.points[i], st.points[i + 1], style);
        }
    }
    strokes.clear();
    const std::size_t budget = debug.batchPrimitives > 0 ? debug.batchPrimitives : kBatchPrimitives;
    const std::size_t group = std::clamp<std::size_t>(budget / kChunkTriangles, 1, kBatchGroupChunks);

    // Vertex windows. The groups are fixed (chunks [g group, (g + 1) group)), so are the spans
    // of `span` chunks (a whole number of groups) and the windows: one per draw per span, the
    // draw's triangles in the span and the vertex index range they use (never dependent on the
    // thread count; a vertex's result does not depend on its window). A draw is windowed when it
    // spans several windows and they hold at most kWindowOverlap16 / 16 of its vertices in all;
    // else its vertex stage runs once, whole.
    const std::size_t spanChunks = debug.vertexWindowChunks > 0 ? debug.vertexWindowChunks : kWindowChunks;
    const std::size_t span = std::max<std::size_t>(1, spanChunks / group) * group;
    std::vector<IndexRange>& chunkIndices = st.chunkIndices;
    chunkIndices.resize(ranges.size());
    pool.parallelFor(int(ranges.size()), [&](int k, int) {
        const ChunkRange& r = ranges[std::size_t(k)];
        const DrawContext& d = draws[r.draw];
        chunkIndices[std::size_t(k)] =
            indexRange(d.mesh->indices.data() + 3 * r.begin, 3 * (r.end - r.begin), d.simdAssembly);
    });
    std::vector<VertexWindow>& windowOf = st.windowOf;  // the window of chunk k
    windowOf.resize(ranges.size());
    std::vector<char>&windowFirst = st.windowFirst, &windowLast = st.windowLast;
    windowFirst.assign(ranges.size(), 0);
    windowLast.assign(ranges.size(), 0);
    std::vector<std::size_t>&windowSum = st.windowSum, &windowCount = st.windowCount;
    windowSum.assign(draws.size(), 0);
    windowCount.assign(draws.size(), 0);
    for (std::size_t g = 0; g < ranges.size(); g += span) {
        const std::size_t ge = std::min(ranges.size(), g + span);
        for (std::size_t k = g; k < ge;) {
            std::size_t j = k;
            IndexRange u = chunkIndices[k];
            for (; j < ge && ranges[j].draw == ranges[k].draw; ++j)
                u = {std::min(u.lo, chunkIndices[j].lo), std::max(u.hi, chunkIndices[j].hi)};
            const VertexWindow w{u.lo, std::size_t(u.hi) + 1, ranges[k].begin, ranges[j - 1].end};
            for (std::size_t i = k; i < j; ++i) windowOf[i] = w;
            windowFirst[k] = windowLast[j - 1] = 1;
            windowSum[ranges[k].draw] += w.vertexEnd - w.vertexBegin;
            ++windowCount[ranges[k].draw];
            k = j;
        }
    }
    std::vector<char>& windowed = st.windowed;
    windowed.assign(draws.size(), 0);
    for (std::size_t d = 0; d < draws.size(); ++d)
        windowed[d] = !debug.wholeVertexBuffers && windowCount[d] > 1 &&
                      16 * windowSum[d] <= kWindowOverlap16 * draws[d].mesh->positions.size();
    std::size_t verticesHeld = 0;
    auto vertexStage = [&](std::size_t d, const VertexWindow& w) {
        verticesHeld -= vertices[d].size();
        if (vertices[d].cx.capacity() == 0 && !st.spare.empty()) {
            vertices[d] = std::move(st.spare.back());
            st.spare.pop_back();
        }
        runVertexStage(draws[d], pool, w, vertices[d]);
        verticesHeld += vertices[d].size();
        result.verticesShaded += vertices[d].size();
        result.peakVertices = std::max(result.peakVertices, verticesHeld);
    };
    auto freeVertices = [&](std::size_t d) {  // back to the spare buffers, storage kept
        verticesHeld -= vertices[d].size();
        st.spare.push_back(std::move(vertices[d]));
        vertices[d] = VertexBuffer();
    };
    double vertexMs = ms(t1, t2), setupMs = ms(t2, Clock::now()), rasterMs = 0;

    // Tile state. With one sample the tiles draw straight into the framebuffer (which the first
    // batch clears unless it is cleared already). Otherwise a tile draws into scratch samples,
    // resolved into the framebuffer after the last batch: the thread's own scratch when the
    // last batch is the first to touch the tile, else samples kept for that tile from the first
    // batch that touches it until its resolve.
    const bool direct = S == 1 && !debug.countCoverage;
    const std::size_t tileSamples = std::size_t(kTileSize) * kTileSize * std::size_t(S);
    std::vector<TileScratch>& scratch = st.scratch;
    if (scratch.size() < std::size_t(pool.size())) scratch.resize(std::size_t(pool.size()));
    std::vector<std::unique_ptr<TileSamples>>& kept = st.kept;
    for (auto& k : kept)
        if (k) st.keptSpare.push_back(std::move(k));  // left by an exception
    kept.clear();
    kept.resize(direct ? 0 : std::size_t(grid.count()));
    std::vector<std::uint64_t>& tilePassed = st.tilePassed;
    tilePassed.assign(std::size_t(grid.count()), 0);
    if (oitOn) {
        // Cleared by each tile at the end of the opaque phase (clearOitTile).
        const std::size_t n = std::size_t(W) * std::size_t(H) * std::size_t(S);
        if (st.oitAccum.size() < n) st.oitAccum.resize(n);
        if (st.oitReveal.size() < n) st.oitReveal.resize(n);
    }
    // A bin entry of a draw with both kinds of triangles that belongs to the other phase.
    auto otherPhase = [](const SetupChunk& c, std::uint32_t entry) {
        if (c.phase == 0 || (entry & kLineBit)) return false;
        const bool blend = c.draw->materialOf(c.triangles[entry].triangle).alphaMode == AlphaMode::Blend;
        return blend != (c.phase == 2);
    };
    std::mutex keptMutex;  // the spare multisampled tiles, taken and given back by the tiles
    if (settings.progress) settings.progress->total += (long long)(ranges.size() + (hasLines ? 1 : 0)) + grid.count();
    const bool simd = settings.simd && simdKernelsAvailable();
    // RasterDebug::probe: the tile holding the probed pixel draws its bin primitive by primitive
    // (probeBin), recording what reaches the pixel; every other tile draws as usual.
    const std::size_t probeTile =
        debug.probe && !debug.countCoverage && (*debug.probe)[0] >= 0 && (*debug.probe)[0] < W && (*debug.probe)[1] >= 0 && (*debug.probe)[1] < H
            ? std::size_t((*debug.probe)[1] / kTileSize) * std::size_t(grid.tilesX) + std::size_t((*debug.probe)[0] / kTileSize)
            : std::size_t(-1);
    auto probeBin = [&](std::span<const SetupChunk> batch, TileTarget& tile, ProbeResult& out) {
        const int px = (*debug.probe)[0], py = (*debug.probe)[1];
        const std::size_t at = tile.index(px, py);
        // A one-pixel target: the same drawing code, depth +inf so each covered sample keeps
        // the fragment's depth, the colour it starts from the tile's (anti-aliased lines blend).
        std::array<Rgba8, kMaxSamples> pc{};
        std::array<float, kMaxSamples> pd{};
        std::array<std::int32_t, kMaxSamples> pid{};
        TileTarget one;
        one.x0 = px;
        one.y0 = py;
        one.x1 = px + 1;
        one.y1 = py + 1;
        one.samples = S;
        one.stride = 1;
        one.pattern = pattern;
        one.color = pc.data();
        one.depth = pd.data();
        one.aov.id = pid.data();
        one.simd = false;
        for (const SetupChunk& c : batch) {
            const std::uint32_t b = c.bins.start[probeTile], e = c.bins.start[probeTile + 1];
            for (std::uint32_t k = b; k < e;) {
                const std::uint32_t entry = c.bins.entries[k];
                if (otherPhase(c, entry)) {
                    ++k;
                    continue;
                }
                for (int s = 0; s < S; ++s) {
                    pc[std::size_t(s)] = tile.color[at + std::size_t(s)];
                    pd[std::size_t(s)] = std::numeric_limits<float>::infinity();
                    pid[std::size_t(s)] = Framebuffer::kAovNoPrimitive;
                }
                ProbeFragment f;
                for (int s = 0; s < S; ++s) f.before[std::size_t(s)] = tile.depth[at + std::size_t(s)];
                const std::array<Rgba8, kMaxSamples> colorBefore = pc;
                std::uint32_t next = k + 1;
                const bool line = (entry & kLineBit) != 0;
                if (line) {
                    drawLinesInTile(c, k, e, one);
                    next = drawLinesInTile(c, k, e, tile);
                } else {
                    drawTriangleInTile(c, c.triangles[entry], one);
                    drawTriangleInTile(c, c.triangles[entry], tile);
                }
                for (int s = 0; s < S; ++s) {
                    const std::size_t i = std::size_t(s);
                    if (pd[i] != std::numeric_limits<float>::infinity() || pc[i] != colorBefore[i]) f.covered |= 1u << s;
                    f.depth[i] = pd[i] == std::numeric_limits<float>::infinity() ? f.before[i] : pd[i];
                    if (tile.depth[at + i] != f.before[i] || tile.color[at + i] != colorBefore[i]) f.passed |= 1u << s;
                    if (tile.depth[at + i] != f.before[i]) f.wroteDepth |= 1u << s;
                    if (f.covered & (1u << s)) f.color = pc[i];
                }
                k = next;
                if (!f.covered) continue;
                f.shadedAtCentre = S > 1;
                if (line) {
                    const LineSetup& l = c.lines[entry & ~kLineBit];
                    f.source = ProbeFragment::Source::Line;
                    f.id = Framebuffer::kAovLine;
                    f.lineX0 = l.x0;
                    f.lineY0 = l.y0;
                    f.lineX1 = l.x1;
                    f.lineY1 = l.y1;
                    f.lineZ0 = l.z0;
                    f.lineZ1 = l.z1;
                    out.fragments.push_back(f);
                    continue;
                }
                const TriangleSetup& tri = c.triangles[entry];
                const DrawContext& d = *c.draw;
                const std::size_t di = std::size_t(&d - draws.data());
                f.source = drawSource[di];
                f.object = drawObject[di];
                f.triangle = tri.triangle;
                f.id = std::int32_t(d.idPerTriangle ? d.idBase + std::int64_t(tri.triangle) : d.idBase);
                f.backFacing = tri.backFacing;
                const std::int64_t X = (std::int64_t(px) << kSubpixelBits) + kSubpixelHalf;
                const std::int64_t Y = (std::int64_t(py) << kSubpixelBits) + kSubpixelHalf;
                for (std::size_t j = 0; j < 3; ++j) f.edge[j] = std::int64_t(tri.a[j]) * X + std::int64_t(tri.b[j]) * Y + tri.c[j];
                f.invArea2 = tri.invArea2;
                f.invW = tri.invW;
                const int nv = d.layout.count;
                for (int v = 0; v < 3; ++v)
                    for (int j = 0; j < nv && j < 12; ++j)
                        f.varyings[std::size_t(v)][std::size_t(j)] = c.varyings[tri.varyingOffset + std::size_t(v * nv + j)];
                f.colorOffset = d.layout.color;
                f.normalOffset = d.layout.normal;
                f.positionOffset = d.layout.position;
                f.uvOffset = d.layout.uv;
                out.fragments.push_back(f);
            }
        }
    };
    auto probeFinal = [&](const TileTarget& tile, ProbeResult& out) {
        const std::size_t at = tile.index((*debug.probe)[0], (*debug.probe)[1]);
        for (int s = 0; s < S; ++s) {
            out.finalDepth[std::size_t(s)] = tile.depth[at + std::size_t(s)];
            out.finalColor[std::size_t(s)] = tile.color[at + std::size_t(s)];
        }
    };
    // `endsOpaque`: the batch closes the opaque phase (fog it, clear the OIT accumulators).
    auto drawBatch = [&](std::span<const SetupChunk> batch, bool firstBatch, bool lastBatch, bool endsOpaque) {
        pool.parallelFor(grid.count(), [&](int tileIndex, int thread) {
            const std::size_t t = std::size_t(tileIndex);
            if (lastBatch && settings.progress) ++settings.progress->done;
            // A tile the mask leaves out draws nothing (it is cleared, and resolved as cleared).
            const bool drawn = tileSelected(settings, tileIndex % grid.tilesX, tileIndex / grid.tilesX);
            bool any = false;
            if (drawn)
                for (const SetupChunk& c : batch)
                    if (c.bins.start[t] != c.bins.start[t + 1]) {
                        any = true;
                        break;
                    }
            const bool clearDirect = direct && firstBatch && !fbCleared;
            if (!any && !clearDirect && !(lastBatch && (!direct || oitOn)) && !(endsOpaque && (fogOn || oitOn))) return;
            TileScratch& sc = scratch[std::size_t(thread)];
            TileTarget tile;
            tile.x0 = (tileIndex % grid.tilesX) * kTileSize;
            tile.y0 = (tileIndex / grid.tilesX) * kTileSize;
            tile.x1 = std::min(tile.x0 + kTileSize, W);
            tile.y1 = std::min(tile.y0 + kTileSize, H);
            tile.samples = S;
            tile.pattern = pattern;
            tile.lineScratch = &sc.lines;
            tile.simd = simd;
            if (debug.tinyTrianglePixels >= 0) tile.tinyPixels = debug.tinyTrianglePixels;
            tile.eyeDepth = &fogCoordinate;
            if (fogOn) tile.fog = &scene.fog;
            if (oitOn) {
                const std::size_t o = (std::size_t(tile.y0) * std::size_t(W) + std::size_t(tile.x0)) * std::size_t(S);
                tile.oitAccum = st.oitAccum.data() + o;
                tile.oitReveal = st.oitReveal.data() + o;
                tile.oitStride = W;
            }
            TileSamples* sm = nullptr;
            if (direct) {
                const std::size_t origin = fb.index(tile.x0, tile.y0);
                tile.stride = W;
                tile.color = fb.color.data() + origin;
                tile.depth = fb.depth.data() + origin;
                tile.distance = settings.wantDistance ? fb.distance.data() + origin : nullptr;
                tile.aov = aovPlanesOf(fb, origin);
                if (clearDirect)
                    for (int y = tile.y0; y < tile.y1; ++y) {
                        const std::size_t row = fb.index(tile.x0, y), n = std::size_t(tile.x1 - tile.x0);
                        std::fill_n(fb.color.data() + row, n, clear);
                        std::fill_n(fb.depth.data() + row, n, 1.0f);
                        if (tile.distance) std::fill_n(fb.distance.data() + row, n, std::numeric_limits<float>::infinity());
                        clearAov(tile.aov, row - origin, n);
                    }
            } else {
                sm = kept[t].get();
                if (!sm) {
                    if (lastBatch) {
                        sm = &sc.samples;
                    } else {
                        {
                            std::lock_guard lock(keptMutex);
                            if (!st.keptSpare.empty()) {
                                kept[t] = std::move(st.keptSpare.back());
                                st.keptSpare.pop_back();
                            }
                        }
                        if (!kept[t]) kept[t] = std::make_unique<TileSamples>();
                        sm = kept[t].get();
                    }
                    sm->clear(tileSamples, settings, clear, debug.countCoverage);
                    if (keep && drawOver) copyTileSamples(*sm, tile, *keep, true);
                }
                tile.color = sm->color.data();
                tile.depth = sm->depth.data();
                tile.distance = settings.wantDistance ? sm->distance.data() : nullptr;
                tile.aov.normal = settings.wantNormal ? sm->normal.data() : nullptr;
                tile.aov.uv = settings.wantUv ? sm->uv.data() : nullptr;
                tile.aov.id = settings.wantTriangleId ? sm->id.data() : nullptr;
                if (debug.countCoverage) tile.coverage = sm->coverage.data();
            }

            // The tile's bin in this batch: every chunk's list for this tile, in submission order.
            const bool probing = t == probeTile && drawn;
            if (probing) {
                probeBin(batch, tile, result.probe);
            } else {
                for (const SetupChunk& c : batch) {
                    if (!drawn) break;  // cleared only
                    const std::uint32_t b = c.bins.start[t], e = c.bins.start[t + 1];
                    for (std::uint32_t k = b; k < e;) {
                        const std::uint32_t entry = c.bins.entries[k];
                        if (otherPhase(c, entry)) {
                            ++k;
                        } else if (entry & kLineBit) {
                            k = drawLinesInTile(c, k, e, tile);  // a line, or a run of one anti-aliased stroke
                        } else {
                            drawTriangleInTile(c, c.triangles[entry], tile);
                            ++k;
                        }
                    }
                }
            }
            tilePassed[t] += tile.samplesPassed;
            if (endsOpaque && fogOn) fogTile(scene.fog, fogCoordinate, tile);
            if (endsOpaque && oitOn) clearOitTile(tile);
            if (lastBatch && oitOn) compositeOitTile(tile);
            if (probing && lastBatch && !direct) probeFinal(tile, result.probe);
            if (direct || !lastBatch) return;

            if (debug.countCoverage)
                for (int y = tile.y0; y < tile.y1; ++y)
                    for (int x = tile.x0; x < tile.x1; ++x)
                        for (int s = 0; s < S; ++s)
                            result.coverage[fb.index(x, y) * std::size_t(S) + std::size_t(s)] =
                                sm->coverage[tile.index(x, y) + std::size_t(s)];
            if (keep) copyTileSamples(*sm, tile, *keep, false);
            else resolveTile(*sm, tile, fb);
            if (kept[t]) {
                std::lock_guard lock(keptMutex);
                st.keptSpare.push_back(std::move(kept[t]));
            }
        });
    };

    // The batches: assemble and bin a group of chunks at a time (a windowed draw's vertex stage
    // runs when a window's first chunk comes up, freed after its last; a whole draw's when its first chunk
    // comes up, freed after its last: only assembly reads the vertex buffers), until the batch reaches the budget or the chunks run out; then draw it. The
    // chunks' storage is reused by the next batch. The line chunk goes last, with the last group.
    // A batch closes at the end of the opaque phase (opaqueEnd), with the line chunk, so that
    // the opaque image is complete (and fogged) before any Blend triangle is drawn over it; with
    // no opaque chunk that batch is the line chunk alone, or empty.
    std::vector<SetupChunk>& slots = st.slots;
    std::size_t next = 0;
    bool first = true, last = false, opaqueDone = false;
    while (!last) {
        std::size_t used = 0, held = 0;
        bool endsOpaque = false;
        for (;;) {
            const Clock::time_point a = Clock::now();
            std::size_t end = std::min(ranges.size(), next + group);
            if (!opaqueDone) end = std::min(end, opaqueEnd);
            last = end == ranges.size();
            const bool linesHere = !opaqueDone && end == opaqueEnd && hasLines;
            if (!opaqueDone && end == opaqueEnd) endsOpaque = opaqueDone = true;
            for (std::size_t k = next; k < end; ++k) {
                const std::size_t d = ranges[k].draw;
                if (windowed[d] ? windowFirst[k] != 0 : ranges[k].begin == 0)
                    vertexStage(d, windowed[d] ? windowOf[k] : VertexWindow());
            }
            const Clock::time_point b = Clock::now();
            const std::size_t meshCount = end - next, count = meshCount + (linesHere ? 1 : 0);
            if (slots.size() < used + count) slots.resize(used + count);
            for (std::size_t i = 0; i < count; ++i) slots[used + i].reset();
            if (count > meshCount) std::swap(slots[used + meshCount], lineChunk);
            pool.parallelFor(int(count), [&](int i, int) {
                SetupChunk& c = slots[used + std::size_t(i)];
                if (std::size_t(i) < meshCount) {
                    const ChunkRange& r = ranges[next + std::size_t(i)];
                    c.draw = &draws[r.draw];
                    c.vertices = &vertices[r.draw];
                    c.phase = r.phase;
                    assembleChunk(c, r.begin, r.end, viewportMatrix, W, H);
                }
                binChunk(c, grid);
                if (settings.progress) ++settings.progress->done;
            });
            for (std::size_t k = next; k < end; ++k) {
                const std::size_t d = ranges[k].draw;
                if (windowed[d] ? windowLast[k] != 0 : ranges[k].end == draws[d].mesh->triangleCount())
                    freeVertices(d);
            }
            for (std::size_t i = used; i < used + count; ++i) {
                // A draw with both kinds is assembled in both phases: its triangles are counted
                // in (culled, outside, clipped) once, by the opaque phase.
                RasterStats cs = slots[i].stats;
                if (slots[i].phase == 2) cs.trianglesIn = cs.trianglesCulled = cs.trianglesOutside = cs.trianglesClipped = 0;
                addStats(result.stats, cs);
                held += slots[i].primitives();
            }
            used += count;
            next = end;
            vertexMs += ms(a, b);
            setupMs += ms(b, Clock::now());
            if (last || endsOpaque || held >= budget) break;
        }
        result.peakBatchPrimitives = std::max(result.peakBatchPrimitives, held);
        ++result.batches;
        const Clock::time_point a = Clock::now();
        drawBatch(std::span<const SetupChunk>(slots.data(), used), first, last, endsOpaque);
        rasterMs += ms(a, Clock::now());
        first = false;
    }
    if (probeTile != std::size_t(-1) && direct) {
        const std::size_t at = fb.index((*debug.probe)[0], (*debug.probe)[1]);
        result.probe.finalDepth[0] = fb.depth[at];
        result.probe.finalColor[0] = fb.color[at];
    }
    for (std::uint64_t p : tilePassed) result.stats.samplesPassed += p;
    result.times = {vertexMs, setupMs, rasterMs, ms(t0, Clock::now())};
    return result;
}

/// A framebuffer of the settings' size, cleared to the background, with the AOV planes they ask for.
Framebuffer framebufferFor(const Scene& scene, const RenderSettings& settings) {
    Framebuffer fb(settings.width, settings.height, toRgba8(scene.background));
    if (settings.wantDistance) fb.enableDistance();
    if (settings.wantNormal) fb.enableNormal();
    if (settings.wantUv) fb.enableUv();
    if (settings.wantTriangleId) fb.enableTriangleId();
    return fb;
}

/// One sample a pixel: a framebuffer's planes are a sample buffer's, moved without copies.
void movePlanes(Framebuffer& from, SampleBuffer& to) {
    to.color = std::move(from.color);
    to.depth = std::move(from.depth);
    to.distance = std::move(from.distance);
    to.normal = std::move(from.normal);
    to.uv = std::move(from.uv);
    to.id = std::move(from.triangleId);
}
void movePlanes(SampleBuffer& from, Framebuffer& to) {
    to.color = std::move(from.color);
    to.depth = std::move(from.depth);
    to.distance = std::move(from.distance);
    to.normal = std::move(from.normal);
    to.uv = std::move(from.uv);
    to.triangleId = std::move(from.id);
}

}  // namespace

RasterResult renderRasterDetailed(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                                  const RasterDebug& debug) {
    checkSettings(settings);
    // A fresh image is filled once by its constructor (a resize would zero it, then the tiles
    // would clear it again).
    Framebuffer fb = framebufferFor(scene, settings);
    FrameStorage::Data storage;
    RasterResult r = renderInto(scene, settings, pool, debug, fb, true, storage);
    r.framebuffer = std::move(fb);
    return r;
}

RasterStats renderRasterInto(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                             Framebuffer& target, FrameStorage* storage) {
    if (storage) return renderInto(scene, settings, pool, {}, target, false, storage->data()).stats;
    FrameStorage::Data local;
    return renderInto(scene, settings, pool, {}, target, false, local).stats;
}

SampleBuffer renderRasterSamples(const Scene& scene, const RenderSettings& settings, ThreadPool& pool) {
    checkSettings(settings);
    SampleBuffer out;
    out.width = settings.width;
    out.height = settings.height;
    out.samples = settings.samples;
    Framebuffer fb = framebufferFor(scene, settings);
    if (settings.samples == 1) {
        // One sample a pixel: the framebuffer is the sample buffer.
        FrameStorage::Data storage;
        renderInto(scene, settings, pool, {}, fb, true, storage);
        movePlanes(fb, out);
        return out;
    }
    const std::size_t n = std::size_t(settings.width) * std::size_t(settings.height) * std::size_t(settings.samples);
    out.color.resize(n);
    out.depth.resize(n);
    if (settings.wantDistance) out.distance.resize(n);
    if (settings.wantNormal) out.normal.resize(n);
    if (settings.wantUv) out.uv.resize(n);
    if (settings.wantTriangleId) out.id.resize(n);
    FrameStorage::Data storage;
    renderInto(scene, settings, pool, {}, fb, true, storage, &out);
    return out;
}

void renderRasterSamplesOver(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                             SampleBuffer& target) {
    checkSettings(settings);
    const std::size_t n = std::size_t(settings.width) * std::size_t(settings.height) * std::size_t(settings.samples);
    auto planeOk = [&](std::size_t size, bool wanted) { return size == (wanted ? n : 0); };
    if (target.width != settings.width || target.height != settings.height || target.samples != settings.samples ||
        !planeOk(target.color.size(), true) || !planeOk(target.depth.size(), true) ||
        !planeOk(target.distance.size(), settings.wantDistance) || !planeOk(target.normal.size(), settings.wantNormal) ||
        !planeOk(target.uv.size(), settings.wantUv) || !planeOk(target.id.size(), settings.wantTriangleId))
        throw Error("renderRasterSamplesOver: the sample buffer's size or planes are not those the settings ask for");
    if (settings.samples > 1) {
        Framebuffer fb = framebufferFor(scene, settings);
        FrameStorage::Data storage;
        renderInto(scene, settings, pool, {}, fb, true, storage, &target, true, false);
        return;
    }
    // One sample a pixel: the samples are a framebuffer, drawn on as it is.
    Framebuffer fb;
    fb.width = target.width;
    fb.height = target.height;
    movePlanes(target, fb);
    FrameStorage::Data storage;
    renderInto(scene, settings, pool, {}, fb, true, storage, nullptr, false, false);
    movePlanes(fb, target);
}

Framebuffer resolveSamples(const SampleBuffer& sb) {
    PRISM_CHECK(sb.samples >= 1 && sb.color.size() == std::size_t(sb.width) * std::size_t(sb.height) * std::size_t(sb.samples));
    Framebuffer fb(sb.width, sb.height, 0);
    const std::size_t S = std::size_t(sb.samples);
    if (!sb.distance.empty()) fb.enableDistance();
    if (!sb.normal.empty()) fb.enableNormal();
    if (!sb.uv.empty()) fb.enableUv();
    if (!sb.id.empty()) fb.enableTriangleId();
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        const std::size_t base = i * S;
        const ResolvedPixel r = S == 1 ? ResolvedPixel{sb.color[base], 0}
                                       : resolvePixel(sb.color.data() + base, sb.depth.data() + base, int(S));
        const std::size_t k = base + r.nearest;
        fb.color[i] = r.color;
        fb.depth[i] = sb.depth[k];
        if (!sb.distance.empty()) fb.distance[i] = sb.distance[k];
        if (!sb.normal.empty()) fb.normal[i] = sb.normal[k];
        if (!sb.uv.empty()) fb.uv[i] = sb.uv[k];
        if (!sb.id.empty()) fb.triangleId[i] = sb.id[k];
    }
    return fb;
}

}  // namespace raster

Framebuffer renderRaster(const Scene& scene, const RenderSettings& settings, ThreadPool& pool) {
    return raster::renderRasterDetailed(scene, settings, pool).framebuffer;
}

}  // namespace prism
