// The pipeline driver: runs the stages in order over the scene, in parallel where each work
// item owns its output (vertex blocks, triangle chunks, screen tiles), so the image does not
// depend on the number of threads.
#include "prism/raster/renderer.h"

#include <algorithm>
#include <chrono>
#include <limits>
#include <string>

#include "prism/raster/pipeline.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/tessellate.h"
#include "prism/util/error.h"
#include "tile.h"

namespace prism {

namespace raster {

namespace {

void addStats(RasterStats& sum, const RasterStats& s) {
    sum.trianglesIn += s.trianglesIn;
    sum.trianglesCulled += s.trianglesCulled;
    sum.trianglesOutside += s.trianglesOutside;
    sum.trianglesClipped += s.trianglesClipped;
    sum.trianglesSetUp += s.trianglesSetUp;
    sum.linesSetUp += s.linesSetUp;
    sum.samplesPassed += s.samplesPassed;
}

/// A tile's sample storage, reused by one thread from tile to tile.
struct TileScratch {
    std::vector<Rgba8> color;
    std::vector<float> depth, distance;
    std::vector<Vec3> normal;
    std::vector<Vec2> uv;
    std::vector<std::int32_t> id;
    std::vector<std::uint32_t> coverage;
    LineScratch lines;
};

}  // namespace

namespace {

/// Throws prism::Error for an image size or sample count the rasterizer does not support.
void checkSettings(const RenderSettings& settings) {
    const int W = settings.width, H = settings.height;
    if (W < 1 || H < 1 || W > kMaxFramebufferSize || H > kMaxFramebufferSize)
        throw Error("image size " + std::to_string(W) + "x" + std::to_string(H) + " is outside 1.." +
                    std::to_string(kMaxFramebufferSize));
    samplePattern(settings.samples);  // throws for unsupported counts
}

/// Sizes the AOV planes of `fb` that `settings` asks for (the tiles clear them) and drops the
/// others.
void prepareAovPlanes(Framebuffer& fb, const RenderSettings& settings, std::size_t n) {
    if (settings.wantNormal) fb.normal.resize(n);
    else fb.normal.clear();
    if (settings.wantUv) fb.uv.resize(n);
    else fb.uv.clear();
    if (settings.wantTriangleId) fb.triangleId.resize(n);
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

/// The whole pipeline into `fb`. `fbCleared`: fb already holds the background, depth 1 and
/// (if wanted) distance +inf everywhere; otherwise each tile clears its own pixels first.
RasterResult renderInto(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                        const RasterDebug& debug, Framebuffer& fb, bool fbCleared) {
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
        fb.color.resize(n);
        fb.depth.resize(n);
        if (settings.wantDistance) fb.distance.resize(n);
        else fb.distance.clear();
        prepareAovPlanes(fb, settings, n);
    }
    if (debug.countCoverage) result.coverage.assign(std::size_t(W) * std::size_t(H) * std::size_t(S), 0);

    const float aspect = float(W) / float(H);
    const Mat4 viewProjection = scene.camera.projection(aspect) * scene.camera.view();
    const Mat4 viewportMatrix = viewport(float(W), float(H));
    const TileGrid grid = TileGrid::of(W, H);

    const Clock::time_point t1 = Clock::now();
    // Stage 1 per draw: resolve state, transform and light the vertices.
    // Analytic spheres and planes are tessellated here; the ray caster keeps them exact.
    const std::vector<MeshInstance> analytic = tessellateAnalytic(scene);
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
            draws.push_back(makeDrawContext(scene, inst, settings, viewProjection, settings.wantDistance));
            const bool isMesh = list == &scene.meshes;
            draws.back().idBase = isMesh ? ids.firstOfMesh[i] : analyticIds[i];
            draws.back().idPerTriangle = isMesh;
        }
    std::vector<VertexBuffer> vertices(draws.size());
    for (std::size_t d = 0; d < draws.size(); ++d) vertices[d] = runVertexStage(draws[d], pool);

    const Clock::time_point t2 = Clock::now();
    // Stages 2-5 + binning, per fixed-size chunk of triangles.
    struct Range { std::size_t begin, end; };
    std::vector<SetupChunk> chunks;
    std::vector<Range> ranges;
    for (std::size_t d = 0; d < draws.size(); ++d) {
        const std::size_t nt = draws[d].mesh->triangleCount();
        for (std::size_t b = 0; b < nt; b += kChunkTriangles) {
            SetupChunk c;
            c.draw = &draws[d];
            c.vertices = &vertices[d];
            chunks.push_back(std::move(c));
            ranges.push_back({b, std::min(nt, b + kChunkTriangles)});
        }
    }
    const std::size_t meshChunks = chunks.size();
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
    if (!strokes.empty()) {
        SetupChunk c;
        DrawContext eyeOnly;
        eyeOnly.eye = scene.camera.eye;
        eyeOnly.orthographic = scene.camera.orthographic();
        eyeOnly.viewAxis = normalize(scene.camera.eye - scene.camera.target);
        auto add = [&](const Stroke& st, const Vec3& a, const Vec3& b, const LineStyle& style) {
            std::optional<LineSetup> l =
                setupLine(viewProjection * Vec4(a, 1.0f), viewProjection * Vec4(b, 1.0f), st.color, st.color,
                          eyeDistance(eyeOnly, a), eyeDistance(eyeOnly, b), st.width, viewportMatrix, W, H, style);
            if (!l) return;
            c.order.push_back(std::uint32_t(c.lines.size()) | kLineBit);
            c.lines.push_back(*l);
            ++c.stats.linesSetUp;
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
        chunks.push_back(std::move(c));
    }
    pool.parallelFor(int(chunks.size()), [&](int i, int) {
        SetupChunk& c = chunks[std::size_t(i)];
        if (std::size_t(i) < meshChunks) assembleChunk(c, ranges[std::size_t(i)].begin, ranges[std::size_t(i)].end,
                                                       viewportMatrix, W, H);
        binChunk(c, grid);
    });
    for (const SetupChunk& c : chunks) addStats(result.stats, c.stats);
    const Clock::time_point t3 = Clock::now();

    // Rasterize the tiles in parallel; each tile is drawn by one thread into its own scratch
    // samples, then resolved into the framebuffer, which no other tile touches.
    std::vector<TileScratch> scratch(std::size_t(pool.size()));
    std::vector<std::uint64_t> tilePassed(std::size_t(grid.count()), 0);
    const std::size_t tileSamples = std::size_t(kTileSize) * kTileSize * std::size_t(S);
    if (settings.progress) settings.progress->total += grid.count();
    const bool simd = settings.simd && simdKernelsAvailable();
    pool.parallelFor(grid.count(), [&](int tileIndex, int thread) {
        if (settings.progress) ++settings.progress->done;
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
        if (debug.countCoverage) {
            sc.coverage.assign(tileSamples, 0);
            tile.coverage = sc.coverage.data();
        }
        // One sample: draw straight into the (cleared) framebuffer; the coverage hook uses scratch.
        const bool direct = S == 1 && !debug.countCoverage;
        if (direct) {
            const std::size_t origin = fb.index(tile.x0, tile.y0);
            tile.stride = W;
            tile.color = fb.color.data() + origin;
            tile.depth = fb.depth.data() + origin;
            tile.distance = settings.wantDistance ? fb.distance.data() + origin : nullptr;
            tile.aov = aovPlanesOf(fb, origin);
            if (!fbCleared)
                for (int y = tile.y0; y < tile.y1; ++y) {
                    const std::size_t row = fb.index(tile.x0, y), n = std::size_t(tile.x1 - tile.x0);
                    std::fill_n(fb.color.data() + row, n, clear);
                    std::fill_n(fb.depth.data() + row, n, 1.0f);
                    if (tile.distance) std::fill_n(fb.distance.data() + row, n, std::numeric_limits<float>::infinity());
                    clearAov(tile.aov, row - origin, n);
                }
        } else {
            sc.color.assign(tileSamples, clear);
            sc.depth.assign(tileSamples, 1.0f);
            if (settings.wantDistance) sc.distance.assign(tileSamples, std::numeric_limits<float>::infinity());
            tile.color = sc.color.data();
            tile.depth = sc.depth.data();
            tile.distance = settings.wantDistance ? sc.distance.data() : nullptr;
            if (settings.wantNormal) sc.normal.assign(tileSamples, Vec3(0, 0, 0));
            if (settings.wantUv) sc.uv.assign(tileSamples, Framebuffer::kAovNoUv);
            if (settings.wantTriangleId) sc.id.assign(tileSamples, Framebuffer::kAovNoPrimitive);
            tile.aov.normal = settings.wantNormal ? sc.normal.data() : nullptr;
            tile.aov.uv = settings.wantUv ? sc.uv.data() : nullptr;
            tile.aov.id = settings.wantTriangleId ? sc.id.data() : nullptr;
        }

        // The tile's bin: every chunk's list for this tile, in submission order.
        for (const SetupChunk& c : chunks) {
            const std::uint32_t b = c.bins.start[std::size_t(tileIndex)], e = c.bins.start[std::size_t(tileIndex) + 1];
            for (std::uint32_t k = b; k < e;) {
                const std::uint32_t entry = c.bins.entries[k];
                if (entry & kLineBit) {
                    k = drawLinesInTile(c, k, e, tile);  // a line, or a run of one anti-aliased stroke
                } else {
                    drawTriangleInTile(c, c.triangles[entry], tile);
                    ++k;
                }
            }
        }
        tilePassed[std::size_t(tileIndex)] = tile.samplesPassed;

        if (debug.countCoverage)
            for (int y = tile.y0; y < tile.y1; ++y)
                for (int x = tile.x0; x < tile.x1; ++x)
                    for (int s = 0; s < S; ++s)
                        result.coverage[fb.index(x, y) * std::size_t(S) + std::size_t(s)] =
                            sc.coverage[tile.index(x, y) + std::size_t(s)];
        if (direct) return;

        // Resolve: average the samples (box filter); depth, distance and the other AOVs of the
        // nearest sample (the first of equally near ones).
        const AovPlanes fbAov = aovPlanesOf(fb, 0);
        for (int y = tile.y0; y < tile.y1; ++y)
            for (int x = tile.x0; x < tile.x1; ++x) {
                const std::size_t base = tile.index(x, y), out = fb.index(x, y);
                if (S == 1) {
                    fb.color[out] = sc.color[base];
                    fb.depth[out] = sc.depth[base];
                    if (tile.distance) fb.distance[out] = sc.distance[base];
                    copyAov(tile.aov, base, fbAov, out);
                    continue;
                }
                unsigned sum[4] = {0, 0, 0, 0};
                int nearest = 0;
                for (int s = 0; s < S; ++s) {
                    const Rgba8 c = sc.color[base + std::size_t(s)];
                    for (int ch = 0; ch < 4; ++ch) sum[ch] += channel(c, ch);
                    if (sc.depth[base + std::size_t(s)] < sc.depth[base + std::size_t(nearest)]) nearest = s;
                }
                const unsigned half = unsigned(S) / 2;
                fb.color[out] = packRgba8(std::uint8_t((sum[0] + half) / unsigned(S)), std::uint8_t((sum[1] + half) / unsigned(S)),
                                          std::uint8_t((sum[2] + half) / unsigned(S)), std::uint8_t((sum[3] + half) / unsigned(S)));
                fb.depth[out] = sc.depth[base + std::size_t(nearest)];
                if (tile.distance) fb.distance[out] = sc.distance[base + std::size_t(nearest)];
                copyAov(tile.aov, base + std::size_t(nearest), fbAov, out);
            }
    });
    for (std::uint64_t p : tilePassed) result.stats.samplesPassed += p;
    const Clock::time_point t4 = Clock::now();
    result.times = {ms(t1, t2), ms(t2, t3), ms(t3, t4), ms(t0, t4)};
    return result;
}

}  // namespace

RasterResult renderRasterDetailed(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                                  const RasterDebug& debug) {
    checkSettings(settings);
    // A fresh image is filled once by its constructor (a resize would zero it, then the tiles
    // would clear it again).
    Framebuffer fb(settings.width, settings.height, toRgba8(scene.background));
    if (settings.wantDistance) fb.enableDistance();
    if (settings.wantNormal) fb.enableNormal();
    if (settings.wantUv) fb.enableUv();
    if (settings.wantTriangleId) fb.enableTriangleId();
    RasterResult r = renderInto(scene, settings, pool, debug, fb, true);
    r.framebuffer = std::move(fb);
    return r;
}

RasterStats renderRasterInto(const Scene& scene, const RenderSettings& settings, ThreadPool& pool,
                             Framebuffer& target) {
    return renderInto(scene, settings, pool, {}, target, false).stats;
}

}  // namespace raster

Framebuffer renderRaster(const Scene& scene, const RenderSettings& settings, ThreadPool& pool) {
    return raster::renderRasterDetailed(scene, settings, pool).framebuffer;
}

}  // namespace prism
