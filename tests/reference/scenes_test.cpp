// The differential scenes drawn by the OpenGL reference alone: each draws something, but not
// everything, and its picture lands in <build>/test-output/ for a human to look at.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "reference/differential_scenes.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

TEST(ReferenceScenes, EachDrawsPartOfTheImage) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    const auto scenes = differentialScenes();
    EXPECT_GE(scenes.size(), 9u);
    OsmesaRenderer gl;
    for (const DifferentialScene& d : scenes) {
        const Framebuffer fb = gl.render(d.scene, d.settings);
        std::size_t covered = 0;
        for (float z : fb.depth) covered += z < 1.0f;
        const double fraction = double(covered) / double(fb.depth.size());
        std::printf("[ reference ] scene %-26s %6zu triangles, %5.1f%% covered -> %s\n", d.name.c_str(),
                    gl.triangleCount(), 100 * fraction, writeFramebuffer("osmesa_" + d.name, fb).c_str());
        EXPECT_GT(fraction, 0.02) << d.name;
        EXPECT_LT(fraction, 0.999) << d.name;
    }
}

TEST(ReferenceScenes, WusonIsTheRealModel) {
    if (!std::filesystem::exists(wusonPath())) GTEST_SKIP() << wusonPath() << " is not installed";
    const Mesh m = loadMesh(wusonPath());
    EXPECT_EQ(m.positions.size(), 11184u);
    EXPECT_EQ(m.normals.size(), 11184u);
    EXPECT_EQ(m.triangleCount(), 3732u);
}

// Not a test: how long llvmpipe takes per frame on the Wuson scene at 1920x1080 (run with
// --gtest_also_run_disabled_tests; LP_NUM_THREADS in the environment sets its threads). The
// benchmark under bench/ does this properly; this is a quick look.
TEST(ReferenceScenes, DISABLED_DrawTime) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    for (const DifferentialScene& d : differentialScenes()) {
        if (d.name != "wuson" && d.name != "several_lights") continue;
        RenderSettings rs = d.settings;
        rs.width = 1920;
        rs.height = 1080;
        OsmesaRenderer gl;
        gl.prepare(d.scene, rs);
        gl.draw();  // warm-up: compiles the shaders
        std::vector<double> ms;
        for (int i = 0; i < 15; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            gl.draw();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        const char* threads = std::getenv("LP_NUM_THREADS");
        std::printf("[ reference ] llvmpipe %s 1920x1080 %zu triangles LP_NUM_THREADS=%s: median %.2f ms, min %.2f ms\n",
                    d.name.c_str(), gl.triangleCount(), threads ? threads : "(default)", ms[ms.size() / 2], ms[0]);
    }
}
