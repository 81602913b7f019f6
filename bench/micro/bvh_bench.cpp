// BVH micro-benchmarks: build and traversal of prism's BVH against Intel Embree 3, on the same
// 1M-triangle mesh and the same rays, in the same run. Every benchmark times both and reports
// counters: prism's and Embree's figures and their ratio (prism / Embree for times, prism /
// Embree for throughputs: > 1 means prism is faster).
//
// The mesh (a closed bumpy UV sphere) and the Embree scene are the tests' own
// (tests/support/raycast_models.h, raycast_embree.h), so the benchmark measures the mesh and the
// Embree calls that the agreement tests check. Part of bench/'s Google Benchmark program
// (bench/micro/*.cpp): build/bench/prism_bench_micro --benchmark_filter=Bvh
#include <benchmark/benchmark.h>

#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "prism/geometry/mesh.h"
#include "prism/raycast/bvh.h"
#include "prism/raycast/raycaster.h"
#include "prism/util/parallel.h"
#include "support/raycast_embree.h"
#include "support/raycast_models.h"

using namespace prism;
using prism::test::EmbreeMesh;

namespace {

/// The mesh, its corners and the 1920 x 1080 (or smaller) primary rays of a camera at (0.3, 0.4, 3.2).
struct Fixture {
    Mesh mesh;
    std::vector<Vec3> corners;
    std::vector<Ray> rays;
    Fixture(int slices, int stacks, int width, int height)
        : mesh(prism::test::closedSphere(slices, stacks, 0.05f)), corners(prism::test::corners(mesh)) {
        Camera cam;
        cam.eye = {0.3f, 0.4f, 3.2f};
        cam.near = 0.01f;
        cam.far = 1000;
        const RayCamera rc(cam, width, height);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) rays.push_back(rc.ray(float(x) + 0.5f, float(y) + 0.5f));
    }
};
/// 1000 x 501 quads: 1M triangles.
const Fixture& fixture() {
    static const Fixture f(1000, 501, 1920, 1080);
    return f;
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Runs body(begin, end) over the rays in chunks of 4096 on the pool; returns the seconds.
template <typename F> double overRays(ThreadPool& pool, std::size_t n, F&& body) {
    const auto t0 = std::chrono::steady_clock::now();
    constexpr std::size_t kChunk = 4096;
    pool.parallelFor(int((n + kChunk - 1) / kChunk), [&](int c, int) {
        const std::size_t b = std::size_t(c) * kChunk;
        body(b, std::min(n, b + kChunk));
    });
    return since(t0);
}

/// A field of /proc/self/status in bytes (Linux; 0 elsewhere).
double statusBytes(const char* field) {
    std::ifstream in("/proc/self/status");
    const std::string key = std::string(field) + ":";
    for (std::string line; std::getline(in, line);)
        if (line.compare(0, key.size(), key) == 0) return 1024.0 * std::atof(line.c_str() + key.size());
    return 0;
}

// ---- build -------------------------------------------------------------------------------------
void BM_BuildVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    const int threads = int(state.range(0));
    ThreadPool pool(threads);
    double ours = 0, theirs = 0, peakRise = 0, bvhBytes = 0;
    for (auto _ : state) {
        // The peak RSS rise of the build: freed heap memory returned first, the peak reset.
        malloc_trim(0);
        std::ofstream("/proc/self/clear_refs") << "5";
        const double rssBefore = statusBytes("VmRSS");
        const auto t0 = std::chrono::steady_clock::now();
        const Bvh bvh = Bvh::build(f.corners, pool);
        ours += since(t0);
        peakRise = std::max(peakRise, statusBytes("VmHWM") - rssBefore);
        bvhBytes = double(bvh.stats().bytes);
        benchmark::DoNotOptimize(bvh.triangleCount());
        state.PauseTiming();
        theirs += EmbreeMesh(f.mesh.positions, f.mesh.indices, threads).buildSeconds();
        state.ResumeTiming();
    }
    const double n = double(state.iterations());
    state.counters["prism_ms"] = 1e3 * ours / n;
    state.counters["embree_ms"] = 1e3 * theirs / n;
    state.counters["time_ratio"] = ours / theirs;  // goal <= 1.5
    state.counters["peak_rise_MiB"] = peakRise / (1024.0 * 1024.0);
    state.counters["bvh_MiB"] = bvhBytes / (1024.0 * 1024.0);
}
BENCHMARK(BM_BuildVsEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// ---- primary rays ------------------------------------------------------------------------------
void BM_PrimaryRaysVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    const int threads = int(state.range(0));
    ThreadPool pool(threads);
    const Bvh bvh = Bvh::build(f.corners, pool);
    const EmbreeMesh embree(f.mesh.positions, f.mesh.indices, threads);
    const std::size_t n = f.rays.size();
    double ours = 0, ours8 = 0, e1 = 0, e8 = 0;
    std::size_t hits = 0;
    for (auto _ : state) {
        ours8 += overRays(pool, n, [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            Ray r[8];
            BvhHit hit[8];
            for (std::size_t i = b; i < e; i += 8) {
                const int m = int(std::min<std::size_t>(8, e - i));
                for (int k = 0; k < m; ++k) r[k] = f.rays[i + std::size_t(k)];
                h += std::size_t(__builtin_popcount(bvh.intersect8(r, hit, m)));
            }
            benchmark::DoNotOptimize(h);
        });
        ours += overRays(pool, n, [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            for (std::size_t i = b; i < e; ++i) {
                Ray r = f.rays[i];
                BvhHit hit;
                h += bvh.intersect(r, hit);
            }
            benchmark::DoNotOptimize(h);
        });
        state.PauseTiming();
        e1 += overRays(pool, n, [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            for (std::size_t i = b; i < e; ++i) {
                BvhHit hit;
                h += embree.intersect(f.rays[i], hit);
            }
            benchmark::DoNotOptimize(h);
        });
        e8 += overRays(pool, n, [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            BvhHit hits[8];
            for (std::size_t i = b; i < e; i += 8) {
                const int m = int(std::min<std::size_t>(8, e - i));
                embree.intersect8(&f.rays[i], m, hits);
                for (int k = 0; k < m; ++k) h += hits[k].prim != ~0u;
            }
            benchmark::DoNotOptimize(h);
        });
        state.ResumeTiming();
        ++hits;
    }
    const double it = double(state.iterations()), rays = double(n) * it;
    state.counters["prism_Mrays"] = rays / ours / 1e6;
    state.counters["embree1_Mrays"] = rays / e1 / 1e6;
    state.counters["embree8_Mrays"] = rays / e8 / 1e6;
    state.counters["vs_intersect1"] = e1 / ours;  // goal >= 1.0
    state.counters["vs_intersect8"] = e8 / ours;
    state.counters["prism8_Mrays"] = rays / ours8 / 1e6;
    state.counters["packets_vs_intersect1"] = e1 / ours8;  // goal >= 1.0
    state.counters["packets_vs_intersect8"] = e8 / ours8;  // goal >= 0.8
}
BENCHMARK(BM_PrimaryRaysVsEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// ---- shadow rays (any hit) ---------------------------------------------------------------------
void BM_ShadowRaysVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(f.corners, pool);
    const EmbreeMesh embree(f.mesh.positions, f.mesh.indices, 1);
    // From the primary hits towards a light: half of them blocked by the bumps and the far side.
    std::vector<Ray> shadow;
    for (std::size_t i = 0; i < f.rays.size(); i += 4) {
        Ray r = f.rays[i];
        BvhHit h;
        if (!bvh.intersect(r, h)) continue;
        Ray s;
        const Vec3 p = r.at(h.t);
        s.origin = p + normalize(p) * 1e-4f;
        s.dir = Vec3(2, 3, -1) - s.origin;
        s.tMax = 1.0f;
        shadow.push_back(s);
    }
    double ours = 0, theirs = 0;
    for (auto _ : state) {
        ours += overRays(pool, shadow.size(), [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            for (std::size_t i = b; i < e; ++i) h += bvh.occluded(shadow[i]);
            benchmark::DoNotOptimize(h);
        });
        state.PauseTiming();
        theirs += overRays(pool, shadow.size(), [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            for (std::size_t i = b; i < e; ++i) h += embree.occluded(shadow[i]);
            benchmark::DoNotOptimize(h);
        });
        state.ResumeTiming();
    }
    const double rays = double(shadow.size()) * double(state.iterations());
    state.counters["prism_Mrays"] = rays / ours / 1e6;
    state.counters["embree_Mrays"] = rays / theirs / 1e6;
    state.counters["vs_occluded1"] = theirs / ours;
}
BENCHMARK(BM_ShadowRaysVsEmbree)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// ---- small, for profiling (valgrind --tool=callgrind ... --benchmark_filter=Small) ------------
/// 200k triangles, 480 x 270 primary rays.
const Fixture& smallFixture() {
    static const Fixture f(400, 251, 480, 270);
    return f;
}

void BM_SmallBuild(benchmark::State& state) {
    const Fixture& f = smallFixture();
    ThreadPool pool(1);
    for (auto _ : state) benchmark::DoNotOptimize(Bvh::build(f.corners, pool).triangleCount());
}
BENCHMARK(BM_SmallBuild)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SmallTrace(benchmark::State& state) {
    const Fixture& f = smallFixture();
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(f.corners, pool);
    for (auto _ : state) {
        std::size_t h = 0;
        for (const Ray& r0 : f.rays) {
            Ray r = r0;
            BvhHit hit;
            h += bvh.intersect(r, hit);
        }
        benchmark::DoNotOptimize(h);
    }
}
BENCHMARK(BM_SmallTrace)->Unit(benchmark::kMillisecond)->Iterations(1);

/// The same rays in packets of 8 (rows of 8 pixels) through Bvh::intersect8.
void BM_SmallTrace8(benchmark::State& state) {
    const Fixture& f = smallFixture();
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(f.corners, pool);
    for (auto _ : state) {
        std::size_t h = 0;
        Ray r[8];
        BvhHit hit[8];
        for (std::size_t i = 0; i < f.rays.size(); i += 8) {
            for (int k = 0; k < 8; ++k) r[k] = f.rays[i + std::size_t(k)];
            h += std::size_t(__builtin_popcount(bvh.intersect8(r, hit, 8)));
        }
        benchmark::DoNotOptimize(h);
    }
}
BENCHMARK(BM_SmallTrace8)->Unit(benchmark::kMillisecond)->Iterations(1);

/// Shadow rays from the primary hits of the small case towards a light (Bvh::occluded).
void BM_SmallShadow(benchmark::State& state) {
    const Fixture& f = smallFixture();
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(f.corners, pool);
    std::vector<Ray> shadow;
    for (const Ray& r0 : f.rays) {
        Ray r = r0;
        BvhHit h;
        if (!bvh.intersect(r, h)) continue;
        Ray s;
        const Vec3 p = r.at(h.t);
        s.origin = p + normalize(p) * 1e-4f;
        s.dir = Vec3(2, 3, -1) - s.origin;
        s.tMax = 1.0f;
        shadow.push_back(s);
    }
    for (auto _ : state) {
        std::size_t h = 0;
        for (const Ray& s : shadow) h += bvh.occluded(s);
        benchmark::DoNotOptimize(h);
    }
    state.counters["rays"] = double(shadow.size());
}
BENCHMARK(BM_SmallShadow)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SmallTraceEmbree(benchmark::State& state) {
    const Fixture& f = smallFixture();
    const EmbreeMesh embree(f.mesh.positions, f.mesh.indices, 1);
    for (auto _ : state) {
        std::size_t h = 0;
        for (const Ray& r : f.rays) {
            BvhHit hit;
            h += embree.intersect(r, hit);
        }
        benchmark::DoNotOptimize(h);
    }
}
BENCHMARK(BM_SmallTraceEmbree)->Unit(benchmark::kMillisecond)->Iterations(1);
}  // namespace
