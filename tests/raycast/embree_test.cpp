// Differential test against Intel Embree 3: the same rays must hit the same triangles at the
// same t, on a real model (assimp's PLY/Wuson.ply) and on a generated 1M-triangle mesh. Also
// prints build times and primary-ray throughput of both, measured in the same run (a report,
// not a timed test: nothing here fails on speed).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "prism/raycast/bvh.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/import.h"
#include "prism/util/parallel.h"
#include "support/raycast_embree.h"
#include "support/raycast_models.h"

using namespace prism;
using prism::test::EmbreeMesh;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// width x height primary rays of a camera looking at `target` from `eye`.
std::vector<Ray> cameraRays(const Vec3& eye, const Vec3& target, int width, int height, float fovy = 45) {
    Camera cam;
    cam.eye = eye;
    cam.target = target;
    cam.fovy = fovy;
    cam.near = 0.01f;
    cam.far = 1000;
    const RayCamera rc(cam, width, height);
    std::vector<Ray> rays;
    rays.reserve(std::size_t(width) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) rays.push_back(rc.ray(float(x) + 0.5f, float(y) + 0.5f));
    return rays;
}

/// Random rays starting inside the box, in random directions (they see the mesh from inside
/// and between its parts, unlike camera rays).
std::vector<Ray> randomRays(const Aabb& box, int count, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0, 1), s(-1, 1);
    std::vector<Ray> rays(static_cast<std::size_t>(count));
    for (Ray& r : rays) {
        r.origin = box.lo + box.diagonal() * Vec3(u(rng), u(rng), u(rng));
        do r.dir = Vec3(s(rng), s(rng), s(rng));
        while (length(r.dir) < 0.1f);
    }
    return rays;
}

struct Agreement {
    std::size_t rays = 0, hits = 0, sameHitMiss = 0, sameId = 0, tClose = 0, tStrict = 0, agree = 0;
    double maxRelT = 0;
    double fraction() const { return rays ? double(agree) / double(rays) : 1.0; }
    void print(const char* name) const {
        std::printf("[embree] %-28s rays %zu, hits %zu: same hit/miss %.5f%%, same triangle id %.5f%%, "
                    "t within 1e-5 rel %.5f%% (max rel dt %.2e; within 1e-5 rel or 1e-7 diag abs %.5f%%), agree %.5f%%\n",
                    name, rays, hits, 100.0 * double(sameHitMiss) / double(rays), 100.0 * double(sameId) / double(rays),
                    100.0 * double(tStrict) / double(rays), maxRelT, 100.0 * double(tClose) / double(rays), 100.0 * fraction());
    }
};

/// t of the ray's intersection with the plane of triangle `prim`, in double: the reference.
double exactT(std::span<const Vec3> c, std::uint32_t prim, const Ray& r) {
    const Vec3d p0(c[3 * prim]), p1(c[3 * prim + 1]), p2(c[3 * prim + 2]);
    const Vec3d n = cross(p1 - p0, p2 - p0);
    return dot(n, p0 - Vec3d(r.origin)) / dot(n, Vec3d(r.dir));
}

/// A ray agrees when both miss, or both hit the same triangle with t within 1e-5 relative.
/// Near the origin (t |d| below 1% of the model's size) float rounding of the vertices,
/// about 1e-7 of the model's size, dominates t's error for both prism and Embree (each is as
/// far from the double-precision t as the other), so there |dt| |d| <= 1e-7 diag also counts.
Agreement compare(const Bvh& bvh, const EmbreeMesh& embree, const std::vector<Ray>& rays,
                  std::span<const Vec3> corners = {}) {
    const double diag = length(Vec3d(bvh.bounds().diagonal()));
    Agreement a;
    for (const Ray& r0 : rays) {
        Ray r = r0;
        BvhHit ours, theirs;
        const bool ho = bvh.intersect(r, ours);
        const bool he = embree.intersect(r0, theirs);
        ++a.rays;
        a.hits += ho;
        if (ho != he) continue;
        ++a.sameHitMiss;
        if (!ho) {
            ++a.sameId;
            ++a.tClose;
            ++a.tStrict;
            ++a.agree;
            continue;
        }
        const double rel = std::abs(double(ours.t) - double(theirs.t)) / std::max(std::abs(double(theirs.t)), 1e-30);
        const double absErr = std::abs(double(ours.t) - double(theirs.t)) * length(Vec3d(r0.dir));
        const bool idOk = ours.prim == theirs.prim, tOk = rel <= 1e-5 || absErr <= 1e-7 * diag;
        a.sameId += idOk;
        a.tClose += tOk;
        a.tStrict += rel <= 1e-5;
        a.agree += idOk && tOk;
        if (idOk && !tOk && std::getenv("PRISM_EMBREE_VERBOSE"))
            std::printf("  t mismatch: prism t %.9g, Embree t %.9g, exact %.9g, |d| %.3g, prim %u\n", ours.t, theirs.t,
                        corners.empty() ? 0.0 : exactT(corners, ours.prim, r0), length(r0.dir), ours.prim);
        if (idOk) a.maxRelT = std::max(a.maxRelT, rel);
    }
    return a;
}


}  // namespace

TEST(Embree, SameHitsOnRealModel) {
    if (!prism::test::haveEmbree()) GTEST_SKIP() << "built without Embree";
    const std::string path = std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not installed (assimp-testmodels)";
    const Mesh mesh = loadMesh(path);
    ASSERT_GT(mesh.triangleCount(), 3000u);
    ThreadPool pool(1);
    const Bvh bvh = Bvh::build(prism::test::corners(mesh), pool);
    const EmbreeMesh embree(mesh.positions, mesh.indices, 1);
    const Aabb box = mesh.bounds();
    const Vec3 c = box.center();
    const float r = length(box.diagonal());
    std::vector<Ray> rays;
    for (const Vec3& dir : {Vec3(0, 0, 1), Vec3(1, 0.3f, 0), Vec3(-0.5f, 0.7f, -1)}) {
        const auto cr = cameraRays(c + normalize(dir) * (1.6f * r), c, 320, 240, 30);
        rays.insert(rays.end(), cr.begin(), cr.end());
    }
    const auto rr = randomRays(box, 100000, 17);
    rays.insert(rays.end(), rr.begin(), rr.end());
    const Agreement a = compare(bvh, embree, rays, prism::test::corners(mesh));
    a.print("Wuson.ply (3.7k triangles)");
    EXPECT_GT(a.hits, rays.size() / 6);
    EXPECT_GE(a.fraction(), 0.9999);
}

TEST(Embree, SameHitsAndSpeedOnMillionTriangles) {
    if (!prism::test::haveEmbree()) GTEST_SKIP() << "built without Embree";
    const Mesh mesh = prism::test::closedSphere(1000, 501, 0.05f);
    ASSERT_EQ(mesh.triangleCount(), 1000000u);
    const std::vector<Vec3> corners = prism::test::corners(mesh);

    ThreadPool pool1(1);
    auto t0 = std::chrono::steady_clock::now();
    const Bvh bvh = Bvh::build(corners, pool1);
    const double oursBuild1 = seconds(t0);
    const EmbreeMesh embree(mesh.positions, mesh.indices, 1);
    const BvhStats st = bvh.stats();
    std::printf("[embree] build 1M triangles, 1 thread: prism %.1f ms, Embree %.1f ms, ratio %.2f "
                "(prism: %zu nodes, depth %d, SAH %.1f, %.1f MB)\n",
                oursBuild1 * 1e3, embree.buildSeconds() * 1e3, oursBuild1 / embree.buildSeconds(), st.nodes, st.maxDepth,
                st.sahCost, double(st.bytes) / 1e6);

    // Primary rays at 1920x1080, plus random rays from inside.
    const std::vector<Ray> rays = cameraRays({0.3f, 0.4f, 3.2f}, {0, 0, 0}, 1920, 1080);
    Agreement a = compare(bvh, embree, rays);
    a.print("1M sphere, 1920x1080 camera");
    EXPECT_GT(a.hits, rays.size() / 4);
    EXPECT_GE(a.fraction(), 0.9999);
    const Agreement b = compare(bvh, embree, randomRays(bvh.bounds(), 100000, 5));
    b.print("1M sphere, random rays");
    EXPECT_GE(b.fraction(), 0.9999);

    // Throughput, 1 thread: the same rays, one at a time; Embree also in packets of 8.
    std::atomic<std::size_t> sink{0};
    auto timeOurs = [&](ThreadPool& pool) {
        const auto s = std::chrono::steady_clock::now();
        const int chunk = 4096;
        pool.parallelFor(int((rays.size() + chunk - 1) / chunk), [&](int c, int) {
            std::size_t hits = 0;
            for (std::size_t i = std::size_t(c) * chunk, e = std::min(rays.size(), i + chunk); i < e; ++i) {
                Ray r = rays[i];
                BvhHit h;
                hits += bvh.intersect(r, h);
            }
            sink += hits;
        });
        return double(rays.size()) / seconds(s) / 1e6;
    };
    auto timeEmbree = [&](ThreadPool& pool, bool packets) {
        const auto s = std::chrono::steady_clock::now();
        const int chunk = 4096;
        pool.parallelFor(int((rays.size() + chunk - 1) / chunk), [&](int c, int) {
            std::size_t hits = 0;
            BvhHit h[8];
            const std::size_t begin = std::size_t(c) * chunk, end = std::min(rays.size(), begin + chunk);
            if (packets) {
                for (std::size_t i = begin; i < end; i += 8) {
                    const int n = int(std::min<std::size_t>(8, end - i));
                    embree.intersect8(&rays[i], n, h);
                    for (int k = 0; k < n; ++k) hits += h[k].prim != ~0u;
                }
            } else {
                for (std::size_t i = begin; i < end; ++i) hits += embree.intersect(rays[i], h[0]);
            }
            sink += hits;
        });
        return double(rays.size()) / seconds(s) / 1e6;
    };
    const double o1 = timeOurs(pool1), e1 = timeEmbree(pool1, false), e8 = timeEmbree(pool1, true);
    std::printf("[embree] primary rays 1920x1080 on 1M triangles, 1 thread: prism %.2f Mrays/s, Embree rtcIntersect1 "
                "%.2f Mrays/s (ratio %.2f), rtcIntersect8 %.2f Mrays/s (ratio %.2f)\n",
                o1, e1, o1 / e1, e8, o1 / e8);
    ThreadPool pool2(2);
    t0 = std::chrono::steady_clock::now();
    const Bvh bvh2 = Bvh::build(corners, pool2);
    const double oursBuild2 = seconds(t0);
    const EmbreeMesh embree2(mesh.positions, mesh.indices, 2);
    const double o2 = timeOurs(pool2), e2 = timeEmbree(pool2, false);
    std::printf("[embree] 2 threads: build prism %.1f ms, Embree %.1f ms (ratio %.2f); primary rays prism %.2f Mrays/s, "
                "Embree rtcIntersect1 %.2f Mrays/s (ratio %.2f); prism scaling 2/1 threads %.2f\n",
                oursBuild2 * 1e3, embree2.buildSeconds() * 1e3, oursBuild2 / embree2.buildSeconds(), o2, e2, o2 / e2, o2 / o1);
    EXPECT_EQ(bvh2.nodes().size(), bvh.nodes().size());
    EXPECT_GT(sink.load(), 0u);
}
