// prism's rasterizer against OpenGL (Mesa's OSMesa, fixed function) on the differential
// scenes: colour PSNR, depth difference and coverage agreement per scene. Every comparison
// writes <build>/test-output/diff_<scene>.png (prism | OpenGL | difference x16) and prints one
// "[ reference ]" line with its figures, which docs/CORRECTNESS.md collects.
#include <gtest/gtest.h>

#include <cstdio>

#include "prism/raster/renderer.h"
#include "reference/differential_scenes.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

namespace {

class Differential : public ::testing::TestWithParam<DifferentialScene> {};

std::string paramName(const ::testing::TestParamInfo<DifferentialScene>& info) { return info.param.name; }

}  // namespace

TEST_P(Differential, RasterMatchesOpenGL) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    const DifferentialScene& d = GetParam();
    ThreadPool pool(d.settings.threads);
    const Framebuffer prismFb = renderRaster(d.scene, d.settings, pool);
    const Framebuffer glFb = renderOsmesa(d.scene, d.settings);
    const Rgba8 background = toRgba8(d.scene.background);
    const ImageDiff diff = compare(prismFb, glFb, background, d.maxDepthDiff);
    const std::string picture = writeComparison("diff_" + d.name, prismFb, glFb, background);
    std::printf("[ reference ] %-26s %s\n", d.name.c_str(), diff.summary().c_str());
    RecordProperty("psnr_db", std::to_string(diff.psnr));
    RecordProperty("max_depth_diff", std::to_string(diff.maxDepthDiff));
    RecordProperty("coverage_mismatches", int(diff.coverageMismatches));

    EXPECT_GE(diff.psnr, d.minPsnr) << diff.summary() << "\n  see " << picture;
    EXPECT_LE(double(diff.depthOutliers), d.depthOutlierFraction * double(diff.coveredBoth))
        << diff.summary() << "\n  see " << picture;
    // Both follow GL's pixel-centre sampling and top-left rule: coverage differs, if at all, on
    // a handful of pixels whose centre lies within rounding of an edge.
    EXPECT_LE(double(diff.coverageMismatches), d.coverageMismatchFraction * double(diff.pixels())) << diff.summary() << "\n  see " << picture;
}

INSTANTIATE_TEST_SUITE_P(Scenes, Differential, ::testing::ValuesIn(differentialScenes()), paramName);

// The output does not depend on the thread count (checked here against OSMesa's scenes, which
// are the ones the benchmark times).
TEST(DifferentialDeterminism, RasterIsThreadCountIndependent) {
    const auto scenes = differentialScenes();
    for (const DifferentialScene& d : scenes) {
        ThreadPool one(1), two(2);
        const Framebuffer a = renderRaster(d.scene, d.settings, one);
        const Framebuffer b = renderRaster(d.scene, d.settings, two);
        EXPECT_EQ(a.color, b.color) << d.name;
        EXPECT_EQ(a.depth, b.depth) << d.name;
    }
}
