// prism render's viewable buffers: --depth-out / --distance-out as PNG, --overdraw-out,
// --wire-over, --clip-out / --clipped-out: the files decode to what the library computes, and
// bad uses are refused before anything is written.
#include <gtest/gtest.h>

#include <filesystem>

#include "prism/image/image_io.h"
#include "prism/image/viewable.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

TEST(RenderViews, ViewableDepthDistanceAndOverdraw) {
    const std::string dir = prism::test::scratchDir("render-views");
    const std::vector<std::string> base{"render", "scenes/lights.json", "--width", "64", "--height", "48", "-q"};
    std::vector<std::string> a = base;
    a[1] = std::string(PRISM_SOURCE_DIR) + "/" + a[1];
    for (const std::string& s : std::vector<std::string>{"-o", dir + "/c.png", "--depth-out", dir + "/d.png",
                                                         "--distance-out", dir + "/r.png", "--overdraw-out",
                                                         dir + "/o.png"})
        a.push_back(s);
    ASSERT_EQ(runCli(a).status, 0);
    std::vector<std::string> p = base;
    p[1] = a[1];
    for (const std::string& s : std::vector<std::string>{"-o", dir + "/c2.png", "--depth-out", dir + "/d.pfm"}) p.push_back(s);
    ASSERT_EQ(runCli(p).status, 0);
    const Image8 d = readImage(dir + "/d.png"), r = readImage(dir + "/r.png"), o = readImage(dir + "/o.png");
    int w = 0, h = 0;
    const std::vector<float> raw = readPfm(dir + "/d.pfm", w, h);
    ASSERT_EQ(d.width, 64);
    // The PNG is grey, 255 at the nearest drawn pixel and black exactly where the raw depth is 1.
    int white = 0, dark = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Rgba8 c = d.pixels[std::size_t(y * w + x)];
            EXPECT_EQ(channel(c, 0), channel(c, 1));
            const bool drawn = raw[std::size_t((h - 1 - y) * w + x)] < 1.0f;
            EXPECT_EQ(channel(c, 0) != 0, drawn) << x << "," << y;
            white += channel(c, 0) == 255;
            dark += channel(c, 0) == 40;
        }
    EXPECT_GE(white, 1);
    EXPECT_GE(dark, 1);
    EXPECT_EQ(r.width, 64);
    EXPECT_EQ(o.height, 48);
    int hot = 0;
    for (Rgba8 c : o.pixels) hot += c == packRgba8(255, 255, 255);
    EXPECT_GE(hot, 1);  // the largest count is white
}

TEST(RenderViews, RefusedWhereTheyDoNotApply) {
    const std::string dir = prism::test::scratchDir("render-views-bad");
    EXPECT_EQ(runCli({"render", "--renderer", "raycast", "--wire-over", "-q", "-o", dir + "/a.png"}).status, 2);
    EXPECT_EQ(runCli({"render", "--renderer", "raycast", "--overdraw-out", dir + "/o.png", "-q", "-o", dir + "/a.png"}).status, 2);
    EXPECT_EQ(runCli({"render", "--clip-out", dir + "/c.pfm", "-q", "-o", dir + "/a.png"}).status, 2);
    EXPECT_EQ(runCli({"render", "--overdraw-out", dir + "/a.png", "-q", "-o", dir + "/a.png"}).status, 2);
    EXPECT_FALSE(std::filesystem::exists(dir + "/a.png"));
    EXPECT_EQ(runCli({"explain", "pixel", "--at", "1,1", "--wire-over"}).status, 2);
}
