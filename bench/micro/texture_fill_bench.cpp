// Micro-benchmark of the fill-bound textured case: one screen-filling textured quad at
// 1920x1080 (bench::fillScene; a 1024 x 1024 random texture with its mip chain, repeated 8 times
// across the quad, which overfills the view: ~3.3 texels per pixel, so trilinear minification
// between levels 1 and 2; repeat wrap, modulate), Gouraud and per-pixel Phong, with the AVX2
// row kernel (simd = 1) and the scalar per-pixel path (simd = 0).
// One thread, the framebuffer kept between frames (renderRasterInto), as the scene benchmark.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "prism/raster/renderer.h"
#include "support/bench_meshes.h"

namespace {

using namespace prism;

Scene texturedFill() {
    Scene s = bench::fillScene(1);
    std::mt19937 rng(1);
    std::vector<Rgba8> texels(1024 * 1024);
    for (Rgba8& c : texels) c = Rgba8(rng()) | 0xff000000u;
    TextureMap map;
    map.texture = std::make_shared<const Texture>(Texture::fromTexels(1024, 1024, std::move(texels)));
    map.sampler.minFilter = Filter::LinearMipmapLinear;
    map.sampler.wrapS = map.sampler.wrapT = Wrap::Repeat;
    s.textures = {map};
    for (Material& m : s.materials) m.texture = 0;
    auto mesh = std::make_shared<Mesh>(*s.meshes[0].mesh);
    mesh->uvs.clear();
    for (const Vec3& p : mesh->positions) mesh->uvs.push_back({(p.x + 1) * 4, (p.y + 1) * 4});
    s.meshes[0].mesh = mesh;
    return s;
}

/// Args: shade (0 Gouraud, 1 Phong), simd (0, 1).
void BM_TexturedFill(benchmark::State& state) {
    const Scene scene = texturedFill();
    RenderSettings rs;
    rs.width = 1920;
    rs.height = 1080;
    rs.threads = 1;
    rs.shade = state.range(0) ? ShadeMode::Phong : ShadeMode::Gouraud;
    rs.simd = state.range(1) != 0;
    ThreadPool pool(1);
    Framebuffer fb;
    for (auto _ : state) benchmark::DoNotOptimize(raster::renderRasterInto(scene, rs, pool, fb));
    state.SetItemsProcessed(state.iterations() * std::int64_t(rs.width) * rs.height);
}
BENCHMARK(BM_TexturedFill)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
