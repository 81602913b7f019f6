// The differential scenes drawn by the OpenGL reference alone: each draws something, but not
// everything, and its picture lands in <build>/test-output/ for a human to look at.
#include <gtest/gtest.h>

#include <cstdio>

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
