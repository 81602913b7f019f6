// Alpha on the command line and in scene files (prism/shading/blend.h): --mat-opacity,
// --alpha-mode, --alpha-cutoff and --transparency give the bytes of the scene keys "opacity",
// "alpha_mode", "alpha_cutoff" and render.transparency; translucent spheres show what is behind
// them; an OBJ material's `d` blends; bad values are usage errors naming what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "support/cli_run.h"

using prism::test::runCli;

namespace {

const char* kBlendSceneJson = R"({
  "render": {"width": 96, "height": 72, "background": [0.1, 0.2, 0.3]},
  "camera": {"eye": [0, 1, 6], "target": [0, 0, 0], "near": 0.5, "far": 40},
  "lights": [{"type": "directional", "direction": [-0.3, -1, -0.5], "color": [1, 1, 1]}],
  "materials": {"glass": {"diffuse": [0.9, 0.2, 0.2]MATERIAL}},
  "objects": [{"type": "sphere", "radius": 0.7, "material": "glass", "transform": {"translate": [0.6, 0.3, 1.4]}},
              {"type": "sphere", "radius": 1.2, "material": "glass"},
              {"type": "plane", "size": 12, "material": "glass", "transform": {"translate": [0, -0.75, -1]}}]
})";

std::string blendSceneFile(const std::string& dir, const std::string& name, const std::string& material,
                  const std::string& render = "") {
    std::string text = kBlendSceneJson;
    text.replace(text.find("MATERIAL"), 8, material);
    if (!render.empty()) text.replace(text.find(R"("background")"), 0, render + ", ");
    const std::string path = dir + "/" + name;
    std::ofstream(path) << text;
    return path;
}

prism::Image8 renderBlendCli(const std::string& dir, const std::vector<std::string>& args, const std::string& out) {
    std::vector<std::string> a = {"render"};
    a.insert(a.end(), args.begin(), args.end());
    a.insert(a.end(), {"-o", dir + "/" + out + ".png", "--quiet"});
    const auto r = runCli(a);
    EXPECT_EQ(r.status, 0) << r.err;
    return prism::readImage(dir + "/" + out + ".png");
}

}  // namespace

TEST(RenderBlend, FlagsAndSceneKeysAgree) {
    const std::string dir = prism::test::scratchDir("render-blend");
    const std::string plain = blendSceneFile(dir, "plain.json", "");
    const std::string keyed = blendSceneFile(dir, "keyed.json", R"(, "opacity": 0.4)", R"("transparency": "oit")");
    for (const char* renderer : {"raster", "raycast"}) {
        const prism::Image8 opaque = renderBlendCli(dir, {plain, "--renderer", renderer}, "opaque");
        const prism::Image8 flags = renderBlendCli(dir, {plain, "--renderer", renderer, "--mat-diffuse", "0.9,0.2,0.2",
                                                 "--mat-opacity", "0.4", "--transparency", "oit"}, "flags");
        const prism::Image8 keys = renderBlendCli(dir, {keyed, "--renderer", renderer}, "keys");
        EXPECT_EQ(flags.pixels, keys.pixels) << renderer;
        // The spheres and the floor are seen through: many pixels change, the background's do not.
        int changed = 0;
        for (std::size_t i = 0; i < opaque.pixels.size(); ++i) changed += opaque.pixels[i] != keys.pixels[i];
        EXPECT_GT(changed, int(opaque.pixels.size()) / 10) << renderer;
        EXPECT_EQ(opaque.pixels[0], keys.pixels[0]) << renderer;
    }
    // Each transparency mode is its own picture of the two overlapping spheres; "opaque" ignores
    // the opacity; a mask with a cutoff above the opacity drops the spheres altogether.
    const prism::Image8 sorted = renderBlendCli(dir, {keyed, "--transparency", "sorted"}, "sorted");
    const prism::Image8 unsorted = renderBlendCli(dir, {keyed, "--transparency", "unsorted"}, "unsorted");
    const prism::Image8 oit = renderBlendCli(dir, {keyed}, "oit");
    EXPECT_NE(sorted.pixels, oit.pixels);
    EXPECT_NE(sorted.pixels, unsorted.pixels);
    EXPECT_EQ(renderBlendCli(dir, {keyed, "--alpha-mode", "opaque", "--mat-diffuse", "0.9,0.2,0.2", "--mat-opacity", "0.4"},
                             "ignored").pixels,
              renderBlendCli(dir, {plain}, "red").pixels);
    const prism::Image8 cut = renderBlendCli(dir, {blendSceneFile(dir, "cut.json", R"(, "opacity": 0.4, "alpha_mode": "mask", "alpha_cutoff": 0.5)")}, "cut");
    const prism::Image8 none = renderBlendCli(dir, {blendSceneFile(dir, "none.json", R"(, "opacity": 0)", "")}, "none");
    EXPECT_EQ(cut.pixels, none.pixels);
}

TEST(RenderBlend, ObjDissolveBlends) {
    const std::string dir = prism::test::scratchDir("render-blend-obj");
    std::ofstream(dir + "/m.mtl") << "newmtl half\nKd 1 0 0\nd 0.25\nnewmtl clear\nKd 0 1 0\nTr 0.6\nnewmtl solid\nKd 0 0 1\n";
    std::ofstream(dir + "/q.obj") << "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl half\nf 1 2 3\nusemtl clear\nf 1 2 3\n"
                                     "usemtl solid\nf 1 2 3\n";
    const prism::Mesh m = prism::loadMesh(dir + "/q.obj");
    ASSERT_EQ(m.materials.size(), 3u);
    EXPECT_FLOAT_EQ(m.materials[0].opacity, 0.25f);
    EXPECT_EQ(m.materials[0].alphaMode, prism::AlphaMode::Blend);
    EXPECT_FLOAT_EQ(m.materials[1].opacity, 0.4f);
    EXPECT_EQ(m.materials[1].alphaMode, prism::AlphaMode::Blend);
    EXPECT_FLOAT_EQ(m.materials[2].opacity, 1.0f);
    EXPECT_EQ(m.materials[2].alphaMode, prism::AlphaMode::Opaque);
}

TEST(RenderBlend, BadValuesAreErrors) {
    const std::string dir = prism::test::scratchDir("render-blend-bad");
    const std::string plain = blendSceneFile(dir, "plain.json", "");
    const auto mode = runCli({"render", plain, "--transparency", "depth-peeling", "-o", dir + "/x.png"});
    EXPECT_EQ(mode.status, 2);
    EXPECT_NE(mode.err.find("sorted, unsorted, oit"), std::string::npos) << mode.err;
    const auto alpha = runCli({"render", plain, "--alpha-mode", "glass", "-o", dir + "/x.png"});
    EXPECT_EQ(alpha.status, 2);
    EXPECT_NE(alpha.err.find("opaque, mask, blend"), std::string::npos) << alpha.err;
    const auto opacity = runCli({"render", plain, "--mat-opacity", "1.5", "-o", dir + "/x.png"});
    EXPECT_EQ(opacity.status, 2);
    EXPECT_NE(opacity.err.find("--mat-opacity"), std::string::npos) << opacity.err;
    const auto cutoff = runCli({"render", plain, "--alpha-cutoff", "-0.5", "-o", dir + "/x.png"});
    EXPECT_EQ(cutoff.status, 2);
    EXPECT_FALSE(std::ifstream(dir + "/x.png").good());
    const auto key = runCli({"render", blendSceneFile(dir, "bad.json", R"(, "alpha_mode": "glass")"), "-o", dir + "/x.png"});
    EXPECT_EQ(key.status, 1);
    EXPECT_NE(key.err.find("bad.json"), std::string::npos) << key.err;
    EXPECT_NE(key.err.find("alpha_mode"), std::string::npos) << key.err;
    const auto range = runCli({"render", blendSceneFile(dir, "range.json", R"(, "opacity": 2)"), "-o", dir + "/x.png"});
    EXPECT_EQ(range.status, 1);
    EXPECT_NE(range.err.find("opacity"), std::string::npos) << range.err;
    const auto render = runCli({"render", blendSceneFile(dir, "r.json", "", R"("transparency": "fast")"), "-o", dir + "/x.png"});
    EXPECT_EQ(render.status, 1);
    EXPECT_NE(render.err.find("transparency"), std::string::npos) << render.err;
    EXPECT_FALSE(std::ifstream(dir + "/x.png").good());
}
