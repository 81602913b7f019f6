// Micro-benchmarks of the rasterizer's kernels and the shared shading function, each on the
// inputs the scene benchmark draws (bench/support/bench_meshes.h).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <vector>

#include "prism/raster/pipeline.h"
#include "prism/shading/illumination.h"
#include "raster/tile.h"
#include "support/bench_meshes.h"

namespace {

using namespace prism;
using namespace prism::raster;

const Mesh& sphere(std::size_t n) {
    static std::map<std::size_t, std::unique_ptr<Mesh>> cache;
    auto& m = cache[n];
    if (!m) m = std::make_unique<Mesh>(bench::bumpySphere(n));
    return *m;
}

struct Draw {
    Scene scene;
    RenderSettings settings;
    DrawContext draw;
    Draw(std::size_t triangles, ShadeMode shade, int w = 1920, int h = 1080) {
        scene = bench::benchScene(std::shared_ptr<const Mesh>(&sphere(triangles), [](const Mesh*) {}));
        settings.width = w;
        settings.height = h;
        settings.shade = shade;
        const Mat4 vp = scene.camera.projection(float(w) / float(h)) * scene.camera.view();
        draw = makeDrawContext(scene, scene.meshes[0], settings, vp, false);
    }
};

/// Stage 1: transform + per-vertex lighting of a 1M-triangle mesh (~500k vertices); threads, then
/// 1 for the 8-lane path (RenderSettings::simd, where the CPU has AVX2) or 0 for the scalar one.
void BM_VertexStage(benchmark::State& state) {
    Draw d(std::size_t(state.range(0)), ShadeMode::Gouraud);
    d.draw.simdAssembly = d.draw.simdAssembly && state.range(2) != 0;
    if (state.range(2) != 0 && !d.draw.simdAssembly) state.SkipWithError("no AVX2 on this CPU");
    ThreadPool pool(int(state.range(1)));
    for (auto _ : state) benchmark::DoNotOptimize(runVertexStage(d.draw, pool));
    state.SetItemsProcessed(state.iterations() * std::int64_t(d.draw.mesh->positions.size()));
}
BENCHMARK(BM_VertexStage)
    ->ArgNames({"tris", "threads", "lanes"})
    ->Args({1'000'000, 1, 0})
    ->Args({1'000'000, 1, 1})
    ->Args({1'000'000, 2, 0})
    ->Args({1'000'000, 2, 1})
    ->Unit(benchmark::kMillisecond);

/// Stages 2-5 + binning of one chunk of triangles (assembly, culling, clipping, setup, bins).
void BM_AssembleAndBin(benchmark::State& state) {
    Draw d(std::size_t(state.range(0)), ShadeMode::Gouraud);
    ThreadPool pool(1);
    const VertexBuffer vb = runVertexStage(d.draw, pool);
    const Mat4 vpm = viewport(1920.0f, 1080.0f);
    const TileGrid grid = TileGrid::of(1920, 1080);
    const std::size_t nt = d.draw.mesh->triangleCount();
    for (auto _ : state) {
        for (std::size_t b = 0; b < nt; b += kChunkTriangles) {
            SetupChunk c;
            c.draw = &d.draw;
            c.vertices = &vb;
            assembleChunk(c, b, std::min(nt, b + kChunkTriangles), vpm, 1920, 1080);
            binChunk(c, grid);
            benchmark::DoNotOptimize(c.bins.entries.data());
        }
    }
    state.SetItemsProcessed(state.iterations() * std::int64_t(nt));
}
BENCHMARK(BM_AssembleAndBin)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);

/// Stage 5 alone: setupTriangle on window-space triangles of a few pixels.
void BM_TriangleSetup(benchmark::State& state) {
    std::vector<WindowVertex> v(3 * 4096);
    for (std::size_t i = 0; i < 4096; ++i) {
        const float x = float((i * 37) % 1900) + 0.3f, y = float((i * 91) % 1060) + 0.7f;
        v[3 * i] = {x, y, 0.5f, 1.0f, {}};
        v[3 * i + 1] = {x + 3.1f, y + 0.4f, 0.5f, 1.0f, {}};
        v[3 * i + 2] = {x + 1.2f, y + 2.9f, 0.5f, 1.0f, {}};
    }
    for (auto _ : state)
        for (std::size_t i = 0; i < 4096; ++i)
            benchmark::DoNotOptimize(setupTriangle(v[3 * i], v[3 * i + 1], v[3 * i + 2], false, 1920, 1080));
    state.SetItemsProcessed(state.iterations() * 4096);
}
BENCHMARK(BM_TriangleSetup);

/// Stage 7: one 64x64 tile covered by a big triangle (4096 pixels, Gouraud or Phong), depth
/// cleared every iteration so every pixel passes; range(1) = 1: the AVX2 row kernel, 0: scalar.
void BM_TileRasterizeFull(benchmark::State& state) {
    const bool phong = state.range(0) != 0;
    Draw d(1000, phong ? ShadeMode::Phong : ShadeMode::Gouraud);
    SetupChunk chunk;
    chunk.draw = &d.draw;
    const int nv = d.draw.layout.count;
    WindowVertex a{-10, -10, 0.3f, 1, {}}, b{200, -10, 0.5f, 1, {}}, c{-10, 200, 0.7f, 1, {}};
    for (int k = 0; k < nv; ++k) a.v[std::size_t(k)] = 0.2f, b.v[std::size_t(k)] = 0.5f, c.v[std::size_t(k)] = 0.9f;
    if (d.draw.layout.normal >= 0)
        for (WindowVertex* w : {&a, &b, &c}) w->v[std::size_t(d.draw.layout.normal) + 2] = 1.0f;
    auto t = setupTriangle(a, b, c, false, 64, 64);
    t->varyingOffset = 0;
    for (const WindowVertex* w : {&a, &b, &c}) chunk.varyings.insert(chunk.varyings.end(), w->v.begin(), w->v.begin() + nv);
    std::vector<Rgba8> color(64 * 64);
    std::vector<float> depth(64 * 64);
    const std::array<int, 2> centre{int(kSubpixelHalf), int(kSubpixelHalf)};
    for (auto _ : state) {
        std::fill(depth.begin(), depth.end(), 1.0f);
        TileTarget tile;
        tile.x1 = tile.y1 = 64;
        tile.stride = 64;
        tile.pattern = std::span<const std::array<int, 2>>(&centre, 1);
        tile.color = color.data();
        tile.depth = depth.data();
        tile.simd = state.range(1) != 0 && simdKernelsAvailable();
        drawTriangleInTile(chunk, *t, tile);
        benchmark::DoNotOptimize(tile.samplesPassed);
    }
    state.SetItemsProcessed(state.iterations() * 64 * 64);
}
BENCHMARK(BM_TileRasterizeFull)->ArgNames({"phong", "simd"})->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1});

/// The shared illumination function, one attenuated point light (per vertex for Gouraud, per
/// pixel for Phong).
void BM_BlinnPhong(benchmark::State& state) {
    const Scene s = bench::fillScene(1);
    const SurfaceColors sc = SurfaceColors::of(s.materials[0]);
    Vec3 p{0.1f, 0.2f, 0.0f}, n = normalize(Vec3{0.1f, 0.2f, 1.0f});
    for (auto _ : state) {
        p.x += 1e-6f;
        benchmark::DoNotOptimize(blinnPhong(p, n, s.camera.eye, sc, s.lights, s.lightModel));
    }
    state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BlinnPhong);

}  // namespace
