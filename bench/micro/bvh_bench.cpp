// BVH micro-benchmarks: build and traversal of prism's BVH against Intel Embree 3, on the same
// 1M-triangle mesh and the same rays, in the same run. Every benchmark times both and reports
// counters: prism's and Embree's figures and their ratio (prism / Embree for times, prism /
// Embree for throughputs: > 1 means prism is faster).
//
// Self-contained (the mesh is generated here, Embree is called directly) so it builds as part of
// bench/'s one Google Benchmark program (bench/micro/*.cpp). Standalone, from the repository:
//   g++ -std=c++20 -O2 -DNDEBUG -Iinclude -Isrc bench/micro/bvh_bench.cpp build/libprism.a
//       -lembree3 -lbenchmark -lbenchmark_main -lpthread -o build/bvh_bench && build/bvh_bench
// (one command line).
#include <benchmark/benchmark.h>
#include <embree3/rtcore.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "prism/geometry/mesh.h"
#include "prism/raycast/bvh.h"
#include "prism/raycast/raycaster.h"
#include "prism/util/parallel.h"

using namespace prism;

namespace {

/// A closed bumpy UV sphere of slices x (stacks - 1) x 2 triangles: 1000 x 501 gives 1M.
Mesh bumpySphere(int slices, int stacks, float bump) {
    Mesh m;
    auto radius = [&](double theta, double phi) { return 1.0 + bump * std::sin(7.0 * theta) * std::sin(5.0 * phi); };
    m.positions.push_back({0, 1, 0});
    for (int j = 1; j < stacks; ++j) {
        const double phi = kPi * j / stacks;
        for (int i = 0; i < slices; ++i) {
            const double theta = 2.0 * kPi * i / slices, r = radius(theta, phi);
            m.positions.push_back({float(r * std::sin(phi) * std::cos(theta)), float(r * std::cos(phi)),
                                   float(-r * std::sin(phi) * std::sin(theta))});
        }
    }
    m.positions.push_back({0, -1, 0});
    const auto ring = [&](int j, int i) { return std::uint32_t(1 + (j - 1) * slices + (i % slices)); };
    const auto south = std::uint32_t(m.positions.size() - 1);
    for (int i = 0; i < slices; ++i) {
        for (std::uint32_t t : {0u, ring(1, i), ring(1, i + 1)}) m.indices.push_back(t);
        for (int j = 1; j + 1 < stacks; ++j)
            for (std::uint32_t t : {ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)})
                m.indices.push_back(t);
        for (std::uint32_t t : {ring(stacks - 1, i), south, ring(stacks - 1, i + 1)}) m.indices.push_back(t);
    }
    return m;
}

struct Fixture {
    Mesh mesh = bumpySphere(1000, 501, 0.05f);
    std::vector<Vec3> corners;
    std::vector<Ray> rays;  ///< primary rays, 1920 x 1080
    Fixture() {
        for (std::uint32_t i : mesh.indices) corners.push_back(mesh.positions[i]);
        Camera cam;
        cam.eye = {0.3f, 0.4f, 3.2f};
        cam.near = 0.01f;
        cam.far = 1000;
        const RayCamera rc(cam, 1920, 1080);
        for (int y = 0; y < 1080; ++y)
            for (int x = 0; x < 1920; ++x) rays.push_back(rc.ray(float(x) + 0.5f, float(y) + 0.5f));
    }
};
const Fixture& fixture() {
    static const Fixture f;
    return f;
}

/// One Embree scene over the mesh; the build time of rtcCommitScene.
struct Embree {
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    double buildSeconds = 0;
    Embree(const Mesh& m, int threads) {
        device = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
        if (!device) throw std::runtime_error("rtcNewDevice failed");
        scene = rtcNewScene(device);
        RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, m.positions.size()));
        std::memcpy(vb, m.positions.data(), m.positions.size() * 12);
        auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, m.triangleCount()));
        std::memcpy(ib, m.indices.data(), m.indices.size() * 4);
        rtcCommitGeometry(g);
        rtcAttachGeometry(scene, g);
        rtcReleaseGeometry(g);
        const auto t0 = std::chrono::steady_clock::now();
        rtcCommitScene(scene);
        buildSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    ~Embree() {
        rtcReleaseScene(scene);
        rtcReleaseDevice(device);
    }
    bool intersect1(const Ray& r) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRayHit rh{};
        rh.ray = {r.origin.x, r.origin.y, r.origin.z, r.tMin, r.dir.x, r.dir.y, r.dir.z, 0, r.tMax, ~0u, 0, 0};
        rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(scene, &ctx, &rh);
        return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    int intersect8(const Ray* rays, int n) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        alignas(32) int valid[8];
        alignas(32) RTCRayHit8 rh{};
        for (int i = 0; i < 8; ++i) {
            valid[i] = i < n ? -1 : 0;
            const Ray& r = rays[i < n ? i : 0];
            rh.ray.org_x[i] = r.origin.x;
            rh.ray.org_y[i] = r.origin.y;
            rh.ray.org_z[i] = r.origin.z;
            rh.ray.dir_x[i] = r.dir.x;
            rh.ray.dir_y[i] = r.dir.y;
            rh.ray.dir_z[i] = r.dir.z;
            rh.ray.tnear[i] = r.tMin;
            rh.ray.tfar[i] = r.tMax;
            rh.ray.mask[i] = ~0u;
            rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
        }
        rtcIntersect8(valid, scene, &ctx, &rh);
        int hits = 0;
        for (int i = 0; i < n; ++i) hits += rh.hit.geomID[i] != RTC_INVALID_GEOMETRY_ID;
        return hits;
    }
    bool occluded1(const Ray& r) const {
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        RTCRay ray{r.origin.x, r.origin.y, r.origin.z, r.tMin, r.dir.x, r.dir.y, r.dir.z, 0, r.tMax, ~0u, 0, 0};
        rtcOccluded1(scene, &ctx, &ray);
        return ray.tfar < 0.0f;
    }
};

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

// ---- build -------------------------------------------------------------------------------------
void BM_BuildVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    const int threads = int(state.range(0));
    ThreadPool pool(threads);
    double ours = 0, theirs = 0;
    for (auto _ : state) {
        const auto t0 = std::chrono::steady_clock::now();
        const Bvh bvh = Bvh::build(f.corners, pool);
        ours += since(t0);
        benchmark::DoNotOptimize(bvh.triangleCount());
        state.PauseTiming();
        theirs += Embree(f.mesh, threads).buildSeconds;
        state.ResumeTiming();
    }
    const double n = double(state.iterations());
    state.counters["prism_ms"] = 1e3 * ours / n;
    state.counters["embree_ms"] = 1e3 * theirs / n;
    state.counters["time_ratio"] = ours / theirs;  // goal <= 1.5
}
BENCHMARK(BM_BuildVsEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

// ---- primary rays ------------------------------------------------------------------------------
void BM_PrimaryRaysVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    const int threads = int(state.range(0));
    ThreadPool pool(threads);
    const Bvh bvh = Bvh::build(f.corners, pool);
    const Embree embree(f.mesh, threads);
    const std::size_t n = f.rays.size();
    double ours = 0, e1 = 0, e8 = 0;
    std::size_t hits = 0;
    for (auto _ : state) {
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
            for (std::size_t i = b; i < e; ++i) h += embree.intersect1(f.rays[i]);
            benchmark::DoNotOptimize(h);
        });
        e8 += overRays(pool, n, [&](std::size_t b, std::size_t e) {
            std::size_t h = 0;
            for (std::size_t i = b; i < e; i += 8) h += std::size_t(embree.intersect8(&f.rays[i], int(std::min<std::size_t>(8, e - i))));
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
    state.counters["vs_intersect8"] = e8 / ours;  // goal >= 0.8
}
BENCHMARK(BM_PrimaryRaysVsEmbree)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

// ---- shadow rays (any hit) ---------------------------------------------------------------------
void BM_ShadowRaysVsEmbree(benchmark::State& state) {
    const Fixture& f = fixture();
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(f.corners, pool);
    const Embree embree(f.mesh, 1);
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
            for (std::size_t i = b; i < e; ++i) h += embree.occluded1(shadow[i]);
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

}  // namespace

namespace {
// ---- small, for profiling (valgrind --tool=callgrind ... --benchmark_filter=Small) ------------
struct SmallFixture {
    Mesh mesh = bumpySphere(400, 251, 0.05f);  // 200k triangles
    std::vector<Vec3> corners;
    std::vector<Ray> rays;  ///< 480 x 270 primary rays
    SmallFixture() {
        for (std::uint32_t i : mesh.indices) corners.push_back(mesh.positions[i]);
        Camera cam;
        cam.eye = {0.3f, 0.4f, 3.2f};
        cam.near = 0.01f;
        cam.far = 1000;
        const RayCamera rc(cam, 480, 270);
        for (int y = 0; y < 270; ++y)
            for (int x = 0; x < 480; ++x) rays.push_back(rc.ray(float(x) + 0.5f, float(y) + 0.5f));
    }
};

void BM_SmallBuild(benchmark::State& state) {
    static const SmallFixture f;
    ThreadPool pool(1);
    for (auto _ : state) benchmark::DoNotOptimize(Bvh::build(f.corners, pool).triangleCount());
}
BENCHMARK(BM_SmallBuild)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SmallTrace(benchmark::State& state) {
    static const SmallFixture f;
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
}  // namespace

namespace {
void BM_SmallTraceEmbree(benchmark::State& state) {
    static const SmallFixture f;
    const Embree embree(f.mesh, 1);
    for (auto _ : state) {
        std::size_t h = 0;
        for (const Ray& r : f.rays) h += embree.intersect1(r);
        benchmark::DoNotOptimize(h);
    }
}
BENCHMARK(BM_SmallTraceEmbree)->Unit(benchmark::kMillisecond)->Iterations(1);
}  // namespace
