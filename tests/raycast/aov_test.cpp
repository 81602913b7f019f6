// The ray caster's AOVs with several samples per pixel: those of the nearest sample, as depth.
#include <gtest/gtest.h>

#include "prism/raycast/raycaster.h"
#include "prism/scene/primitive_ids.h"
#include "prism/util/parallel.h"

namespace prism {
namespace {

TEST(RaycastAov, SeveralSamplesKeepTheNearestSamplesSurface) {
    // A unit sphere in front of a wall (z = -2, facing the eye): wherever any sample of a pixel
    // meets the sphere, the sphere is the nearest surface, so the pixel's id and normal are the
    // sphere's; elsewhere the wall's.
    Scene s;
    s.camera.eye = {0, 0, 5};
    s.camera.near = 1;
    s.camera.far = 20;
    s.spheres.push_back({{0, 0, 0}, 1.0f});
    Plane wall;
    wall.point = {0, 0, -2};
    wall.normal = {0, 0, 1};
    s.planes.push_back(wall);
    const PrimitiveIds ids = primitiveIds(s);
    RenderSettings rs;
    rs.width = 48;
    rs.height = 40;
    rs.samples = 9;
    rs.wantNormal = rs.wantTriangleId = true;
    ThreadPool pool(2);
    const Framebuffer fb = renderRaycast(s, rs, pool);
    const RayCamera camera(s.camera, rs.width, rs.height);
    int partial = 0;
    for (int y = 0; y < rs.height; ++y)
        for (int x = 0; x < rs.width; ++x) {
            int hits = 0;
            for (int k = 0; k < rs.samples; ++k) {
                const Vec2 p = samplePosition(x, y, k, rs.samples);
                hits += intersectSphere(camera.ray(float(x) + p.x, float(y) + p.y), {0, 0, 0}, 1.0f).has_value();
            }
            partial += hits > 0 && hits < rs.samples;
            const std::size_t i = fb.index(x, y);
            if (hits > 0) {
                EXPECT_EQ(fb.triangleId[i], ids.firstSphere) << x << "," << y;
                EXPECT_NEAR(length(fb.normal[i]), 1.0f, 1e-5f);
            } else {
                EXPECT_EQ(fb.triangleId[i], ids.firstPlane) << x << "," << y;
                EXPECT_EQ(fb.normal[i], Vec3(0, 0, 1));
            }
        }
    EXPECT_GT(partial, 20);  // the silhouette's pixels, where the rule matters
}

}  // namespace
}  // namespace prism
