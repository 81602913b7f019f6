// SceneAccel's packets of rays against its single rays, with triangles, spheres and planes.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "prism/math/transform.h"
#include "prism/raycast/accel.h"
#include "prism/raycast/raycaster.h"
#include "prism/util/parallel.h"
#include "support/raycast_models.h"

using namespace prism;

TEST(SceneAccel, PacketsGiveTheSameHitsAsSingleRays) {
    Scene s;
    const auto sphereMesh = std::make_shared<Mesh>(prism::test::closedSphere(120, 60, 0.05f));
    s.meshes.push_back({sphereMesh, translate(Vec3(-0.6f, 0, 0)), 0});
    s.meshes.push_back({std::make_shared<Mesh>(prism::test::closedCube()), translate(Vec3(1.2f, 0.3f, -1.0f)) * scale(Vec3(0.5f)), 0});
    s.spheres.push_back({Vec3(0.5f, -0.4f, 0.6f), 0.35f});
    s.planes.push_back({Vec3(0, -1.2f, 0), Vec3(0, 1, 0), 0.0f});
    s.planes.push_back({Vec3(0, 0, -2.5f), Vec3(0, 0, 1), 1.5f});
    s.camera.eye = {0.2f, 0.5f, 4.0f};
    s.camera.target = {0, 0, 0};
    ThreadPool pool(2);
    const SceneAccel accel(s, pool);
    const int width = 160, height = 120;
    const RayCamera camera(s.camera, width, height);
    int kinds[4] = {0, 0, 0, 0};
    for (int by = 0; by < height; by += 2)
        for (int bx = 0; bx < width; bx += 4) {
            Ray rays[8], single[8];
            Hit hits[8];
            int n = 0;
            for (int y = by; y < by + 2; ++y)
                for (int x = bx; x < bx + 4; ++x) single[n] = rays[n] = camera.ray(float(x) + 0.5f, float(y) + 0.5f), ++n;
            // Every fifth packet: fewer rays; every seventh: one ray turned away (not coherent).
            if (by % 10 == 4) n = 3;
            if ((bx / 4) % 7 == 3) single[5].dir = rays[5].dir = -rays[5].dir;
            const unsigned mask = accel.intersect8(rays, hits, n);
            EXPECT_EQ(mask >> n, 0u);
            for (int i = 0; i < n; ++i) {
                Hit h;
                const bool hit = accel.intersect(single[i], h);
                ASSERT_EQ(hit, bool(mask & (1u << i))) << bx << "," << by << " ray " << i;
                EXPECT_EQ(single[i].tMax, rays[i].tMax);
                if (!hit) continue;
                ++kinds[int(h.kind)];
                EXPECT_EQ(h.kind, hits[i].kind);
                EXPECT_EQ(h.instance, hits[i].instance);
                EXPECT_EQ(h.prim, hits[i].prim);
                EXPECT_EQ(h.t, hits[i].t);
                EXPECT_EQ(h.u, hits[i].u);
                EXPECT_EQ(h.v, hits[i].v);
            }
        }
    // Every kind of surface was hit.
    EXPECT_GT(kinds[int(HitKind::Triangle)], 1000);
    EXPECT_GT(kinds[int(HitKind::Sphere)], 100);
    EXPECT_GT(kinds[int(HitKind::Plane)], 1000);
}
