// A 1920x1080 render of a ~100k-triangle sphere in both shading modes, checked to be the
// sphere's disk. The timing of such renders lives in bench/ (prism_bench_scenes), since speed
// is shown by benchmarks against the references, not by tests.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/raster/renderer.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

TEST(Perf, Sphere100kTriangles1080pCoverage) {
    Scene s;
    s.camera.eye = {0, 0, 3};
    s.camera.fovy = 45;
    Light l;
    l.position = {1, 1, 1, 0};
    s.lights = {l};
    s.materials[0].specular = {0.5f, 0.5f, 0.5f};
    s.materials[0].shininess = 20;
    auto sphere = test::uvSphere(224, 226);
    s.meshes.push_back(test::instanceOf(sphere));
    ASSERT_GT(sphere->triangleCount(), 100000u);
    RenderSettings rs;
    rs.width = 1920;
    rs.height = 1080;
    ThreadPool pool(2);
    for (ShadeMode mode : {ShadeMode::Gouraud, ShadeMode::Phong}) {
        rs.shade = mode;
        const Framebuffer fb = renderRaster(s, rs, pool);
        // The projected disk: radius in pixels = H/2 * tan(asin(1/3)) / tan(22.5 deg).
        const double r = 540.0 * std::tan(std::asin(1.0 / 3.0)) / std::tan(kPi / 8);
        int covered = 0;
        for (float d : fb.depth) covered += d < 1.0f;
        EXPECT_NEAR(covered, kPi * r * r, 0.01 * kPi * r * r);
    }
}

}  // namespace
}  // namespace prism
