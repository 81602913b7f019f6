// `prism render --normal-out / --uv-out / --id-out`: the files parse back with the values of a
// known scene, in both renderers and both formats; --orbit numbers them; bad paths are refused
// before anything is written.
//
// The scene is a textured quad [-1, 1]^2 in the plane z = 0 (normal +z, uv = (x + 1) / 2,
// (y + 1) / 2), split along its diagonal from (-1, -1) to (1, 1), seen face-on through an
// orthographic window of half height 1.25 and 40 x 40 pixels: pixel (i, j) (j up) shows world
// ((i + 0.5) / 16 - 1.25, likewise).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::CliResult;
using prism::test::runCli;

namespace {

constexpr int kSize = 40;

std::string testDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return prism::test::scratchDir(std::string("aov-") + info->name());
}

std::string writeQuad(const std::string& dir) {
    const std::string path = dir + "/quad.obj";
    std::ofstream(path) << "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                           "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";
    return path;
}

std::vector<std::string> view(const std::string& quad, const std::string& dir) {
    return {"render", quad, "--width", "40", "--height", "40", "--eye", "0,0,5", "--target", "0,0,0", "--near", "1",
            "--far", "10", "--ortho", "1.25", "--cull", "none", "-q", "-o", dir + "/img.png"};
}

double world(int i) { return (i + 0.5) / 16.0 - 1.25; }

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

TEST(RenderAov, PfmFilesHoldTheValuesInBothRenderers) {
    const std::string dir = testDir(), quad = writeQuad(dir);
    for (const char* renderer : {"raster", "raycast"}) {
        const CliResult r = runCli(view(quad, dir) + std::vector<std::string>{"--renderer", renderer, "--normal-out",
                                                                              dir + "/n.pfm", "--uv-out", dir + "/uv.pfm",
                                                                              "--id-out", dir + "/id.pfm"});
        ASSERT_EQ(r.status, 0) << r.err;
        int w = 0, h = 0;
        const std::vector<float> n = readPfm3(dir + "/n.pfm", w, h);
        ASSERT_EQ(w, kSize);
        ASSERT_EQ(h, kSize);
        const std::vector<float> uv = readPfm3(dir + "/uv.pfm", w, h);
        const std::vector<float> id = readPfm(dir + "/id.pfm", w, h);
        int inside = 0;
        for (int j = 0; j < kSize; ++j)
            for (int i = 0; i < kSize; ++i) {
                const std::size_t k = std::size_t(j) * kSize + std::size_t(i);  // PFM: bottom row first
                const double x = world(i), y = world(j);
                if (std::abs(x) > 1 || std::abs(y) > 1) {
                    EXPECT_EQ(id[k], -1.0f) << renderer << " " << i << "," << j;
                    EXPECT_EQ(n[3 * k], 0.0f);
                    EXPECT_EQ(n[3 * k + 2], 0.0f);
                    EXPECT_TRUE(std::isnan(uv[3 * k]) && std::isnan(uv[3 * k + 1]));
                    continue;
                }
                ++inside;
                EXPECT_EQ(n[3 * k + 2], 1.0f) << renderer << " " << i << "," << j;
                EXPECT_NEAR(uv[3 * k], (x + 1) / 2, 1e-4) << renderer << " " << i << "," << j;
                EXPECT_NEAR(uv[3 * k + 1], (y + 1) / 2, 1e-4);
                EXPECT_EQ(uv[3 * k + 2], 0.0f);
                if (i == j) continue;  // the diagonal passes through these centres: a tie
                EXPECT_EQ(id[k], x > y ? 0.0f : 1.0f) << renderer << " " << i << "," << j;
            }
        EXPECT_EQ(inside, 32 * 32);
    }
}

TEST(RenderAov, PngFilesAreForViewing) {
    const std::string dir = testDir(), quad = writeQuad(dir);
    const CliResult r = runCli(view(quad, dir) + std::vector<std::string>{"--normal-out", dir + "/n.png", "--uv-out",
                                                                          dir + "/uv.PNG", "--id-out", dir + "/id.png"});
    ASSERT_EQ(r.status, 0) << r.err;
    const Image8 n = readImage(dir + "/n.png"), uv = readImage(dir + "/uv.PNG"), id = readImage(dir + "/id.png");
    ASSERT_EQ(n.width, kSize);
    auto at = [](const Image8& img, int i, int j) { return img.pixels[std::size_t(kSize - 1 - j) * kSize + std::size_t(i)]; };
    EXPECT_EQ(at(n, 20, 20), packRgba8(128, 128, 255));  // 0.5 + 0.5 (0, 0, 1)
    EXPECT_EQ(at(n, 0, 0), packRgba8(0, 0, 0));          // background
    // Pixel (30, 10): world (0.65625, -0.59375), uv (0.828125, 0.203125).
    EXPECT_EQ(at(uv, 30, 10), packRgba8(211, 52, 0));
    EXPECT_EQ(at(id, 30, 10), idFalseColor(0));
    EXPECT_EQ(at(id, 10, 30), idFalseColor(1));
    EXPECT_EQ(at(id, 0, 39), packRgba8(0, 0, 0));
}

TEST(RenderAov, OrbitNumbersTheAovFiles) {
    const std::string dir = testDir(), quad = writeQuad(dir);
    const CliResult r = runCli(view(quad, dir) + std::vector<std::string>{"--orbit", "2", "--id-out", dir + "/id.pfm",
                                                                          "--normal-out", dir + "/n.png"});
    ASSERT_EQ(r.status, 0) << r.err;
    for (const char* f : {"img_0000.png", "img_0001.png", "id_0000.pfm", "id_0001.pfm", "n_0000.png", "n_0001.png"})
        EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
    EXPECT_FALSE(std::filesystem::exists(dir + "/id.pfm"));
    // Frame 1 looks from behind (half a turn): with --cull none the quad is still there, the
    // triangles mirrored.
    int w = 0, h = 0;
    const std::vector<float> id0 = readPfm(dir + "/id_0000.pfm", w, h), id1 = readPfm(dir + "/id_0001.pfm", w, h);
    const std::size_t k = std::size_t(10) * kSize + 30;  // pixel (30, 10)
    EXPECT_EQ(id0[k], 0.0f);
    EXPECT_EQ(id1[k], 1.0f);
}

TEST(RenderAov, BadOutputsAreRefusedBeforeAnythingIsWritten) {
    const std::string dir = testDir(), quad = writeQuad(dir);
    auto expectFailure = [&](const std::vector<std::string>& extra, int status, const std::string& text) {
        const CliResult r = runCli(view(quad, dir) + extra);
        EXPECT_EQ(r.status, status) << r.err;
        EXPECT_NE(r.err.find(text), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir + "/img.png")) << "the image was written despite " << extra[0];
    };
    expectFailure({"--normal-out", dir + "/n.exr"}, 2, "--normal-out: '" + dir + "/n.exr' must end in .pfm or .png");
    expectFailure({"--uv-out", dir + "/uv"}, 2, "must end in .pfm or .png");
    expectFailure({"--id-out", dir + "/id.ppm"}, 2, "--id-out");
    expectFailure({"--id-out", quad}, 2, "refusing to overwrite");
    expectFailure({"--normal-out", dir + "/none/n.png"}, 1, "does not exist");
    expectFailure({"--normal-out", dir + "/img.png"}, 2, "--output and --normal-out both write");
    expectFailure({"--uv-out", dir + "/x.pfm", "--id-out", dir + "/./x.pfm"}, 2, "--uv-out and --id-out both write");
    // An output that is the input (here through a link with an accepted extension).
    std::filesystem::create_symlink(quad, dir + "/link.png");
    expectFailure({"--id-out", dir + "/link.png"}, 2, "refusing to overwrite");
    EXPECT_TRUE(std::filesystem::is_regular_file(quad));
}

TEST(RenderAov, HelpDescribesTheAovFlags) {
    const CliResult r = runCli({"render", "--help"});
    EXPECT_EQ(r.status, 0);
    for (const char* flag : {"--normal-out FILE", "--uv-out FILE", "--id-out FILE", "--normal-out normals.png"})
        EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
    const CliResult c = runCli({"completion", "bash"});
    EXPECT_NE(c.out.find("--normal-out"), std::string::npos);
}

}  // namespace
