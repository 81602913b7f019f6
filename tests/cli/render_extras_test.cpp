// prism render --orbit, --gamma and output checks; prism bench.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "prism/image/compare.h"
#include "prism/image/image_io.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;
namespace fs = std::filesystem;

TEST(RenderOrbit, WritesNumberedFramesThatDiffer) {
    const std::string dir = test::scratchDir("cli-orbit");
    const auto r = runCli({"render", "--orbit", "3", "--width", "64", "--height", "48", "-o", dir + "/turn.png", "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* f : {"/turn_0000.png", "/turn_0001.png", "/turn_0002.png"}) EXPECT_TRUE(fs::exists(dir + f)) << f;
    EXPECT_FALSE(fs::exists(dir + "/turn.png"));
    EXPECT_FALSE(fs::exists(dir + "/turn_0003.png"));
    // Frame 0 is the unrotated camera: the same picture as a plain render.
    ASSERT_EQ(runCli({"render", "--width", "64", "--height", "48", "-o", dir + "/plain.png", "--quiet"}).status, 0);
    EXPECT_EQ(compareImages(readImage(dir + "/turn_0000.png"), readImage(dir + "/plain.png")).maxDifference, 0);
    EXPECT_GT(compareImages(readImage(dir + "/turn_0000.png"), readImage(dir + "/turn_0001.png")).differingPixels, 100u);
}

TEST(RenderGamma, EncodesWithTheSrgbCurve) {
    const std::string dir = test::scratchDir("cli-gamma");
    ASSERT_EQ(runCli({"render", "--width", "32", "--height", "24", "--background", "0.2,0.5,1", "-o", dir + "/lin.png", "--quiet"}).status, 0);
    ASSERT_EQ(runCli({"render", "--width", "32", "--height", "24", "--background", "0.2,0.5,1", "--gamma", "-o", dir + "/srgb.png", "--quiet"}).status, 0);
    const Image8 lin = readImage(dir + "/lin.png"), srgb = readImage(dir + "/srgb.png");
    // The top-left corner is background: 0.2 -> 51 linear; sRGB(51/255) = 124.
    EXPECT_EQ(channel(lin.pixels[0], 0), 51);
    EXPECT_EQ(channel(srgb.pixels[0], 0), 124);
    EXPECT_EQ(channel(srgb.pixels[0], 1), 188);  // sRGB(128/255)
    EXPECT_EQ(channel(srgb.pixels[0], 2), 255);
}

TEST(RenderOutput, BadOutputPathsFailBeforeRendering) {
    const std::string dir = test::scratchDir("cli-output");
    auto r = runCli({"render", "-o", dir + "/x.bmp"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("must end in .png or .ppm"), std::string::npos) << r.err;
    r = runCli({"render", "-o", dir + "/nope/x.png"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
    // A device is never replaced (the atomic write would rename over it).
    r = runCli({"render", "-o", "/dev/null"});
    EXPECT_NE(r.status, 0);
    r = runCli({"render", "-o", dir + "/x.png", "--depth-out", dir + "/d.jpg"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("--depth-out"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/x.png"));
    r = runCli({"render", "-o", dir + "/x.ppm", "--width", "8", "--height", "8", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readImage(dir + "/x.ppm").width, 8);
}

TEST(Bench, PrintsOneLinePerRenderer) {
    const auto r = runCli({"bench", "--frames", "2", "--width", "64", "--height", "48", "--threads", "2"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("renderer=raster triangles=[1-9][0-9]* pixels=3072 threads=2 "
                                                    "frame_ms_median=[0-9.]+ frame_ms_min=[0-9.]+")))
        << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("renderer=raycast .* build_ms=[0-9.]+ .*mrays_per_s=[0-9.]+"))) << r.out;
    EXPECT_EQ(runCli({"bench", "--frames", "0"}).status, 2);
}
