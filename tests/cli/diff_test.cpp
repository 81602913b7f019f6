#include <gtest/gtest.h>

#include "prism/image/compare.h"
#include "prism/image/image_io.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {
Image8 gradient(int w, int h, int bump) {
    Image8 img{w, h, std::vector<Rgba8>(std::size_t(w) * std::size_t(h))};
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) img.pixels[std::size_t(y * w + x)] = packRgba8(std::uint8_t(x * 4), std::uint8_t(y * 4), 100);
    if (bump) img.pixels[5] = packRgba8(std::uint8_t(20 + bump), 0, 100);
    return img;
}
}  // namespace

TEST(Compare, PsnrAndCounts) {
    const Image8 a = gradient(16, 8, 0), b = gradient(16, 8, 10);
    const ImageDifference same = compareImages(a, a);
    EXPECT_TRUE(std::isinf(same.psnr));
    EXPECT_EQ(same.differingPixels, 0u);
    const ImageDifference d = compareImages(a, b);
    EXPECT_EQ(d.differingPixels, 1u);
    EXPECT_EQ(d.maxDifference, 10);  // pixel 5 was (20, 0, 100), now (30, 0, 100)
    const double mse = 100.0 / (3 * 128);
    EXPECT_NEAR(d.psnr, 10 * std::log10(255.0 * 255.0 / mse), 1e-9);
    EXPECT_THROW(compareImages(a, gradient(8, 8, 0)), Error);
}

TEST(Diff, ExitStatusGatesSnapshots) {
    const std::string dir = prism::test::scratchDir("cli-diff");
    writeImage(dir + "/a.png", gradient(16, 8, 0));
    writeImage(dir + "/b.png", gradient(16, 8, 10));
    auto r = runCli({"diff", dir + "/a.png", dir + "/a.png"});
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("psnr=inf max_diff=0 differing_pixels=0"), std::string::npos) << r.out;
    r = runCli({"diff", dir + "/a.png", dir + "/b.png", "--out", dir + "/where.png"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.out.find("max_diff=10 differing_pixels=1"), std::string::npos) << r.out;
    const Image8 where = readImage(dir + "/where.png");
    EXPECT_EQ(channel(where.pixels[5], 0), 255);
    EXPECT_EQ(channel(where.pixels[6], 0), 0);
    EXPECT_EQ(runCli({"diff", dir + "/a.png", dir + "/b.png", "--max-diff", "10"}).status, 0);
    EXPECT_EQ(runCli({"diff", dir + "/a.png", dir + "/b.png", "--min-psnr", "30"}).status, 0);
    EXPECT_EQ(runCli({"diff", dir + "/a.png", dir + "/b.png", "--min-psnr", "60"}).status, 1);
    r = runCli({"diff", dir + "/a.png", dir + "/nope.png"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("nope.png"), std::string::npos) << r.err;
    EXPECT_EQ(runCli({"diff", dir + "/a.png"}).status, 2);
}
