// Fog on the command line and in scene files: the flags and the "fog" key give the same bytes,
// fog changes the surfaces and not the background, bad values are usage errors, and
// `prism explain pixel` prints the fog coordinate and factor of the pixel.
#include <gtest/gtest.h>

#include <fstream>

#include "prism/image/image_io.h"
#include "support/cli_run.h"

using prism::test::runCli;

namespace {

const char* kScene = R"({
  "render": {"width": 96, "height": 72, "background": [0.1, 0.2, 0.3]},
  "camera": {"eye": [0, 1, 6], "target": [0, 0, 0], "near": 0.5, "far": 40},
  "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5], "color": [1, 1, 1]}],
  "objects": [{"type": "cube", "size": 1.5},
              {"type": "plane", "size": 12, "transform": {"translate": [0, -0.75, 0]}}]
})";

std::string writeScene(const std::string& dir, const std::string& name, const std::string& text) {
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

}  // namespace

TEST(RenderFog, FlagsAndSceneKeyAgreeAndTheBackgroundStays) {
    const std::string dir = prism::test::scratchDir("render-fog");
    const std::string plain = writeScene(dir, "plain.json", kScene);
    std::string fogged = kScene;
    fogged.replace(fogged.find(R"("background")"), 0,
                   R"("fog": {"mode": "linear", "start": 4, "end": 9, "color": [0.9, 0.9, 0.9]}, )");
    const std::string keyed = writeScene(dir, "fog.json", fogged);
    for (const char* renderer : {"raster", "raycast"}) {
        const auto a = runCli({"render", plain, "--renderer", renderer, "-o", dir + "/a.png", "--quiet"});
        const auto b = runCli({"render", plain, "--renderer", renderer, "--fog", "linear", "--fog-start", "4", "--fog-end",
                               "9", "--fog-color", "0.9,0.9,0.9", "-o", dir + "/b.png", "--quiet"});
        const auto c = runCli({"render", keyed, "--renderer", renderer, "-o", dir + "/c.png", "--quiet"});
        const auto d = runCli({"render", keyed, "--renderer", renderer, "--fog", "off", "-o", dir + "/d.png", "--quiet"});
        ASSERT_EQ(a.status, 0) << a.err;
        ASSERT_EQ(b.status, 0) << b.err;
        ASSERT_EQ(c.status, 0) << c.err;
        ASSERT_EQ(d.status, 0) << d.err;
        const prism::Image8 ia = prism::readImage(dir + "/a.png"), ib = prism::readImage(dir + "/b.png");
        const prism::Image8 ic = prism::readImage(dir + "/c.png"), id = prism::readImage(dir + "/d.png");
        EXPECT_EQ(ib.pixels, ic.pixels) << renderer;
        EXPECT_EQ(ia.pixels, id.pixels) << renderer;
        // The top corner shows the background in both; the fogged surfaces are lighter.
        EXPECT_EQ(ia.pixels[0], ib.pixels[0]) << renderer;
        int lighter = 0, changed = 0;
        for (std::size_t i = 0; i < ia.pixels.size(); ++i)
            if (ia.pixels[i] != ib.pixels[i]) {
                ++changed;
                lighter += prism::channel(ib.pixels[i], 0) >= prism::channel(ia.pixels[i], 0);
            }
        EXPECT_GT(changed, int(ia.pixels.size()) / 4) << renderer;
        EXPECT_EQ(lighter, changed) << renderer;
    }
}

TEST(RenderFog, BadValuesAreUsageErrors) {
    const std::string dir = prism::test::scratchDir("render-fog-bad");
    const std::string scene = writeScene(dir, "s.json", kScene);
    const auto mode = runCli({"render", scene, "--fog", "fast", "-o", dir + "/x.png"});
    EXPECT_EQ(mode.status, 2);
    EXPECT_NE(mode.err.find("linear, exp, exp2"), std::string::npos) << mode.err;
    const auto range = runCli({"render", scene, "--fog", "linear", "--fog-start", "3", "--fog-end", "3", "-o", dir + "/x.png"});
    EXPECT_EQ(range.status, 2);
    EXPECT_NE(range.err.find("end different from its start"), std::string::npos) << range.err;
    const auto density = runCli({"render", scene, "--fog", "exp", "--fog-density", "-1", "-o", dir + "/x.png"});
    EXPECT_EQ(density.status, 2);
    EXPECT_NE(density.err.find("density"), std::string::npos) << density.err;
    EXPECT_FALSE(std::ifstream(dir + "/x.png").good());
    std::string bad = kScene;
    bad.replace(bad.find(R"("background")"), 0, R"("fog": {"mode": "linear", "start": 2, "end": 2}, )");
    const auto key = runCli({"render", writeScene(dir, "bad.json", bad), "-o", dir + "/x.png"});
    EXPECT_EQ(key.status, 1);
    EXPECT_NE(key.err.find("fog"), std::string::npos) << key.err;
}

TEST(RenderFog, ExplainPixelPrintsTheFactor) {
    const std::string dir = prism::test::scratchDir("render-fog-explain");
    const std::string scene = writeScene(dir, "s.json", kScene);
    for (const char* renderer : {"raster", "raycast"}) {
        const auto r = runCli({"explain", "pixel", scene, "--renderer", renderer, "--at", "48,40", "--fog", "exp",
                               "--fog-density", "0.2", "--fog-color", "1,1,1"});
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_NE(r.out.find("fog (exp): c = |z_eye| = "), std::string::npos) << r.out;
        const auto j = runCli({"explain", "pixel", scene, "--renderer", renderer, "--at", "48,40", "--fog", "exp",
                               "--fog-density", "0.2", "--json"});
        ASSERT_EQ(j.status, 0) << j.err;
        EXPECT_NE(j.out.find("\"factor\""), std::string::npos) << j.out;
    }
}
