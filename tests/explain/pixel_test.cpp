// explainPixel: the winner it names (triangle, depth, colour) is what the renderer's own image,
// depth buffer and triangle id AOV hold at that pixel, on the demo, gallery scenes and a mesh,
// with one sample and with multisampling, in both renderers; the fragments are in drawing
// order with their depth tests; the JSON carries the contract's keys; the CLI agrees with
// `prism render --id-out --depth-out`.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "prism/explain/pixel.h"
#include "prism/image/image_io.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "support/cli_run.h"

using namespace prism;

namespace {

constexpr int kW = 96, kH = 72;

SceneFile scene(const std::string& name) {
    SceneFile f = loadSceneFile(std::string(PRISM_SOURCE_DIR) + "/scenes/" + name + ".json");
    f.settings.width = kW;
    f.settings.height = kH;
    return f;
}

/// Compares explainPixel's winner with the framebuffer at a grid of pixels; returns how many
/// had a winner (so a test can insist that the grid met some geometry).
int expectWinnersMatch(const Scene& s, RenderSettings settings, RendererKind kind, ThreadPool& pool) {
    settings.wantTriangleId = true;
    const Framebuffer fb = kind == RendererKind::Raster ? renderRaster(s, settings, pool) : renderRaycast(s, settings, pool);
    int drawn = 0;
    for (int y = 3; y < kH; y += 13)
        for (int x = 5; x < kW; x += 15) {
            const PixelExplanation e = explainPixel(s, settings, kind, x, y, pool);
            const std::size_t i = fb.index(x, kH - 1 - y);
            const Rgba8 c = fb.color[i];
            SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y) + " samples " +
                         std::to_string(settings.samples));
            EXPECT_EQ(e.winnerColor, (std::array<int, 3>{channel(c, 0), channel(c, 1), channel(c, 2)}));
            EXPECT_EQ(e.winnerDepth, fb.depth[i]);
            EXPECT_EQ(e.hasWinner, fb.triangleId[i] != Framebuffer::kAovNoPrimitive);
            if (e.hasWinner) {
                EXPECT_EQ(e.winnerTriangle, fb.triangleId[i]);
                ++drawn;
            }
            const nlohmann::json j = nlohmann::json::parse(e.json);
            EXPECT_EQ(j["pixel"], nlohmann::json::array({x, y}));
            EXPECT_TRUE(j["fragments"].is_array());
            if (e.hasWinner) {
                EXPECT_EQ(j["winner"]["triangle"].get<std::int64_t>(), fb.triangleId[i]);
                EXPECT_EQ(j["winner"]["depth"].get<float>(), fb.depth[i]);
                EXPECT_EQ(j["winner"]["color"][0].get<int>(), channel(c, 0));
            } else {
                EXPECT_TRUE(j["winner"].is_null());
            }
        }
    return drawn;
}

TEST(ExplainPixel, RasterWinnerIsWhatTheImageHoldsOneSampleAndMsaa) {
    ThreadPool pool(2);
    for (const char* name : {"demo", "teapot", "lights", "wuson", "curves"}) {
        SCOPED_TRACE(name);
        SceneFile f = scene(name);
        for (int samples : {1, 4}) {
            f.settings.samples = samples;
            EXPECT_GT(expectWinnersMatch(f.scene, f.settings, RendererKind::Raster, pool), 3);
        }
    }
}

TEST(ExplainPixel, RasterFlatAndPhongToo) {
    ThreadPool pool(2);
    SceneFile f = scene("teapot");
    for (ShadeMode m : {ShadeMode::Flat, ShadeMode::Phong}) {
        f.settings.shade = m;
        EXPECT_GT(expectWinnersMatch(f.scene, f.settings, RendererKind::Raster, pool), 3);
    }
}

TEST(ExplainPixel, RaycastWinnerIsWhatTheImageHolds) {
    ThreadPool pool(2);
    for (const char* name : {"demo", "mirrors"}) {
        SCOPED_TRACE(name);
        SceneFile f = scene(name);
        f.settings.shadows = true;
        for (int samples : {1, 4}) {
            f.settings.samples = samples;
            EXPECT_GT(expectWinnersMatch(f.scene, f.settings, RendererKind::Raycast, pool), 3);
        }
    }
}

TEST(ExplainPixel, FragmentsInDrawingOrderWithTheirDepthTests) {
    // Two quads, the far one submitted first, both covering the centre pixel: two fragments,
    // both pass (the near one is drawn second); then the order reversed: the second fails.
    ThreadPool pool(1);
    auto quad = [](float z) {
        Mesh m;
        m.positions = {{-1, -1, z}, {1, -1, z}, {1, 1, z}, {-1, 1, z}};
        m.indices = {0, 1, 2, 0, 2, 3};
        return m;
    };
    for (bool nearFirst : {false, true}) {
        Scene s;
        s.materials.push_back(Material{});
        MeshInstance a, b;
        a.mesh = std::make_shared<Mesh>(quad(nearFirst ? 0.5f : -0.5f));
        b.mesh = std::make_shared<Mesh>(quad(nearFirst ? -0.5f : 0.5f));
        s.meshes = {a, b};
        s.lights.push_back(Light{});
        RenderSettings settings;
        settings.width = 16;
        settings.height = 16;
        const PixelExplanation e = explainPixel(s, settings, RendererKind::Raster, 8, 8, pool);
        ASSERT_EQ(e.fragments.size(), 2u) << e.text;
        EXPECT_TRUE(e.fragments[0].passed);
        EXPECT_EQ(e.fragments[1].passed, !nearFirst) << e.text;
        EXPECT_EQ(e.fragments[1].before[0], e.fragments[0].depth[0]);
        EXPECT_EQ(e.fragments[0].before[0], 1.0f);
        EXPECT_LT(nearFirst ? e.fragments[0].depth[0] : e.fragments[1].depth[0],
                  nearFirst ? e.fragments[1].depth[0] : e.fragments[0].depth[0]);
        EXPECT_EQ(e.winnerTriangle, nearFirst ? e.fragments[0].triangle : e.fragments[1].triangle);
        EXPECT_NE(e.text.find(nearFirst ? "failed" : "passed"), std::string::npos);
        const PixelExplanation none = explainPixel(s, settings, RendererKind::Raster, 0, 0, pool);
        EXPECT_FALSE(none.hasWinner);
        EXPECT_TRUE(nlohmann::json::parse(none.json)["winner"].is_null());
    }
}

TEST(ExplainPixel, OutsideTheImageIsAnError) {
    ThreadPool pool(1);
    SceneFile f = scene("lights");
    EXPECT_THROW(explainPixel(f.scene, f.settings, RendererKind::Raster, kW, 0, pool), Error);
    EXPECT_THROW(explainPixel(f.scene, f.settings, RendererKind::Raster, 0, -1, pool), Error);
}

TEST(ExplainPixel, CliAgreesWithRenderFilesOnAMesh) {
    const std::string dir = test::scratchDir("explain-pixel-cli");
    const std::string mesh = std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply";
    const std::vector<std::string> view{mesh, "--fit", "--eye", "0,0.5,2.2", "--width", "64", "--height", "48", "--samples", "2"};
    std::vector<std::string> render{"render"};
    render.insert(render.end(), view.begin(), view.end());
    for (const std::string& s : std::vector<std::string>{"-o", dir + "/w.png", "--id-out", dir + "/id.pfm", "--depth-out",
                                                         dir + "/d.pfm", "-q"})
        render.push_back(s);
    const test::CliResult r = test::runCli(render);
    ASSERT_EQ(r.status, 0) << r.err;
    int w = 0, h = 0;
    const std::vector<float> ids = readPfm(dir + "/id.pfm", w, h), depth = readPfm(dir + "/d.pfm", w, h);
    const Image8 img = readImage(dir + "/w.png");
    int drawn = 0;
    for (const auto& [x, y] : std::vector<std::pair<int, int>>{{32, 24}, {30, 18}, {28, 36}, {36, 30}, {33, 33}, {2, 2}}) {
        std::vector<std::string> ex{"explain", "pixel"};
        ex.insert(ex.end(), view.begin(), view.end());
        for (const std::string& s : std::vector<std::string>{"--at", std::to_string(x) + "," + std::to_string(y), "--json"})
            ex.push_back(s);
        const test::CliResult e = test::runCli(ex);
        ASSERT_EQ(e.status, 0) << e.err;
        const nlohmann::json j = nlohmann::json::parse(e.out);
        const std::size_t i = std::size_t(h - 1 - y) * std::size_t(w) + std::size_t(x);  // PFM rows bottom to top
        if (ids[i] < 0) {
            EXPECT_TRUE(j["winner"].is_null());
            continue;
        }
        ++drawn;
        EXPECT_EQ(j["winner"]["triangle"].get<double>(), ids[i]);
        EXPECT_EQ(j["winner"]["depth"].get<float>(), depth[i]);
        for (int c = 0; c < 3; ++c)
            EXPECT_EQ(j["winner"]["color"][std::size_t(c)].get<int>(), int(channel(img.pixels[std::size_t(y) * std::size_t(w) + std::size_t(x)], c)));
    }
    EXPECT_GE(drawn, 3);
    EXPECT_EQ(test::runCli({"explain", "pixel", "--at", "1,2,3"}).status, 2);
    EXPECT_EQ(test::runCli({"explain", "pixel"}).status, 2);
    EXPECT_NE(test::runCli({"explain", "pixel", "--at", "5000,1"}).status, 0);
}

}  // namespace

// A normal-mapped (and an emissive-textured) pixel of bumps.json's studded sphere: the
// explanation perturbs the normal as the fragment stage does and recomputes the rasterizer's
// colour (within a unit of float rounding), and names the perturbed normal.
TEST(ExplainPixel, NormalMapIsRecomputed) {
    ThreadPool pool(1);
    SceneFile f = loadSceneFile(std::string(PRISM_SOURCE_DIR) + "/scenes/bumps.json");
    f.settings.width = 160;
    f.settings.height = 100;
    const PixelExplanation e = explainPixel(f.scene, f.settings, RendererKind::Raster, 52, 45, pool);
    ASSERT_TRUE(e.hasWinner) << e.text;
    EXPECT_NE(e.text.find("normal map at uv"), std::string::npos) << e.text;
    const auto j = nlohmann::json::parse(e.json);
    const auto& rc = j["winner"]["shading"]["recomputed_color"];
    ASSERT_TRUE(rc.is_array()) << e.text;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rc[std::size_t(c)].get<int>(), e.winnerColor[std::size_t(c)], 1) << e.text;
    EXPECT_TRUE(j["winner"]["shading"]["perturbed_normal"].is_array());
}
