// prism render --renderer raycast from the command line: shadows, bounces, samples, the depth and
// distance PFMs, and bad values.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include "prism/image/image_io.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {

/// A unit sphere at the origin over a square floor at y = -1, lit from above; the camera at
/// (0, 0, 5) looks at the origin. `floorMaterial` is the floor's material as JSON.
std::string writeScene(const std::string& dir, const std::string& floorMaterial) {
    const std::string path = dir + "/scene.json";
    std::ofstream(path) << R"({
  "render": {"width": 64, "height": 48, "background": [0.1, 0.2, 0.3]},
  "camera": {"eye": [0, 0, 5], "target": [0, 0, 0], "fovy": 45, "near": 0.1, "far": 100},
  "lights": [{"type": "directional", "direction": [0.2, 1, 0.3], "color": [1, 1, 1]}],
  "materials": {
    "red": {"diffuse": [0.9, 0.1, 0.1], "specular": [0.5, 0.5, 0.5], "shininess": 30},
    "floor": )" + floorMaterial + R"(
  },
  "objects": [
    {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"},
    {"type": "plane", "size": 12, "material": "floor", "transform": {"translate": [0, -1, 0]}}
  ]
})";
    return path;
}

const std::string kMatte = R"({"diffuse": [0.7, 0.7, 0.7]})";
const std::string kMirror = R"({"diffuse": [0.7, 0.7, 0.7], "reflectivity": 0.8})";

Image8 render(const std::string& dir, const std::string& scene, const std::vector<std::string>& extra, const std::string& name) {
    std::vector<std::string> args = {"render", scene, "--renderer", "raycast", "-q", "-o", dir + "/" + name + ".png"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = runCli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return readImage(dir + "/" + name + ".png");
}

std::size_t differing(const Image8& a, const Image8& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i];
    return n;
}

}  // namespace

TEST(RenderRaycast, ShadowsDarkenTheFloorOnly) {
    const std::string dir = prism::test::scratchDir("cli-raycast-shadows");
    const std::string scene = writeScene(dir, kMatte);
    const Image8 lit = render(dir, scene, {}, "lit");
    const Image8 shadowed = render(dir, scene, {"--shadows"}, "shadowed");
    ASSERT_EQ(lit.pixels.size(), 64u * 48u);
    std::size_t changed = 0, darker = 0;
    for (std::size_t i = 0; i < lit.pixels.size(); ++i) {
        if (lit.pixels[i] == shadowed.pixels[i]) continue;
        ++changed;
        int sum = 0;
        bool brighter = false;
        for (int k = 0; k < 3; ++k) {
            sum += channel(shadowed.pixels[i], k) - channel(lit.pixels[i], k);
            brighter |= channel(shadowed.pixels[i], k) > channel(lit.pixels[i], k);
        }
        darker += sum < 0 && !brighter;
    }
    EXPECT_GT(changed, 20u);  // the sphere's shadow on the floor
    EXPECT_EQ(darker, changed);
    EXPECT_LT(changed, lit.pixels.size() / 3);
}

TEST(RenderRaycast, BouncesShowTheSphereInAMirrorFloor) {
    const std::string dir = prism::test::scratchDir("cli-raycast-bounces");
    const std::string scene = writeScene(dir, kMirror);
    const Image8 flat = render(dir, scene, {}, "flat");
    const Image8 mirrored = render(dir, scene, {"--bounces", "2"}, "mirrored");
    std::size_t changed = 0, reddish = 0;
    for (std::size_t i = 0; i < flat.pixels.size(); ++i) {
        if (flat.pixels[i] == mirrored.pixels[i]) continue;
        ++changed;
        reddish += channel(mirrored.pixels[i], 0) > channel(mirrored.pixels[i], 1) + 20;
    }
    EXPECT_GT(changed, 100u);
    EXPECT_GT(reddish, 10u);  // the red sphere reflected in the floor
    // --bounces 0 is the same picture as none.
    EXPECT_EQ(differing(flat, render(dir, scene, {"--bounces", "0"}, "zero")), 0u);
}

TEST(RenderRaycast, SamplesAntiAliasEdges) {
    const std::string dir = prism::test::scratchDir("cli-raycast-samples");
    const std::string scene = writeScene(dir, kMatte);
    const Image8 one = render(dir, scene, {}, "one");
    const Image8 four = render(dir, scene, {"--samples", "4"}, "four");
    // Only pixels with an edge through them change...
    const std::size_t changed = differing(one, four);
    EXPECT_GT(changed, 30u);
    EXPECT_LT(changed, one.pixels.size() / 4);
    // ... and along the sphere's silhouette against the background (the top half of the picture,
    // above the floor) they take colours between the two sides: more distinct colours there.
    auto distinct = [](const Image8& img) {
        std::set<Rgba8> colours;
        for (int y = 0; y < 24; ++y)  // image rows 0..23 (the top half): the sphere's top and the background
            for (int x = 0; x < img.width; ++x) colours.insert(img.pixels[std::size_t(y * img.width + x)]);
        return colours.size();
    };
    EXPECT_GT(distinct(four), distinct(one));
}

TEST(RenderRaycast, DepthAndDistanceAtTheCentre) {
    const std::string dir = prism::test::scratchDir("cli-raycast-aov");
    const std::string scene = writeScene(dir, kMatte);
    const auto r = runCli({"render", scene, "--renderer", "raycast", "-q", "-o", dir + "/img.png", "--depth-out",
                           dir + "/depth.pfm", "--distance-out", dir + "/dist.pfm"});
    ASSERT_EQ(r.status, 0) << r.err;
    int w = 0, h = 0;
    const std::vector<float> depth = readPfm(dir + "/depth.pfm", w, h);
    ASSERT_EQ(w, 64);
    ASSERT_EQ(h, 48);
    const std::vector<float> dist = readPfm(dir + "/dist.pfm", w, h);
    // Pixel (32, 24) (rows bottom to top): its centre ray (32.5, 24.5) leaves the eye along
    // (x, y, -1) with x = (2 * 32.5 / 64 - 1) tan(22.5 deg) 64 / 48, y = (2 * 24.5 / 48 - 1) tan(22.5 deg)
    // and meets the unit sphere near (0, 0, 1): t from the quadratic, distance t |d|, view depth t.
    const std::size_t c = 24 * 64 + 32;
    const double th = std::tan(22.5 * 3.14159265358979 / 180);
    const double dx = (65.0 / 64 - 1) * th * 64 / 48, dy = (49.0 / 48 - 1) * th;
    const double a = dx * dx + dy * dy + 1, b = -10, cc = 24;  // |(0,0,5) + t d|^2 = 1
    const double t = (-b - std::sqrt(b * b - 4 * a * cc)) / (2 * a);
    EXPECT_NEAR(dist[c], t * std::sqrt(a), 1e-4);
    EXPECT_NEAR(t, 4.0, 2e-3);
    const double n = 0.1, f = 100, ze = -t;
    const double zndc = ((f + n) / (n - f) * ze + 2 * f * n / (n - f)) / -ze;
    EXPECT_NEAR(depth[c], (zndc + 1) / 2, 2e-5);
    // The top corner sees the background: depth 1, distance +inf.
    const std::size_t corner = 47 * 64;
    EXPECT_EQ(depth[corner], 1.0f);
    EXPECT_TRUE(std::isinf(dist[corner]));
}

TEST(RenderRaycast, BadValuesAreErrors) {
    const std::string dir = prism::test::scratchDir("cli-raycast-bad");
    const std::string scene = writeScene(dir, kMatte);
    for (const std::vector<std::string>& bad : std::vector<std::vector<std::string>>{
             {"--bounces", "-1"}, {"--bounces", "17"}, {"--bounces", "two"}, {"--samples", "0"}, {"--samples", "65"},
             {"--renderer", "pathtracer"}, {"--threads", "0"}}) {
        std::vector<std::string> args = {"render", scene, "--renderer", "raycast", "-q", "-o", dir + "/x.png"};
        args.insert(args.end(), bad.begin(), bad.end());
        const auto r = runCli(args);
        EXPECT_EQ(r.status, 2) << bad[0] << " " << bad[1] << ": " << r.err;
        EXPECT_NE(r.err.find(bad[0]), std::string::npos) << r.err;
    }
    EXPECT_FALSE(std::ifstream(dir + "/x.png").good());  // nothing written
}
