// glTF cameras and KHR_lights_punctual lights, read with the meshes.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;

namespace {
// One triangle in the z = 0 plane facing +z, a camera at z = 3 and a point light and a spot.
void writeLitTriangle(const std::string& dir, const std::string& lightsJson) {
    const float pos[9] = {-1, -1, 0, 1, -1, 0, 0, 1, 0};
    std::ofstream(dir + "/tri.bin", std::ios::binary).write(reinterpret_cast<const char*>(pos), sizeof pos);
    std::ofstream(dir + "/tri.gltf") << R"({
      "asset": {"version": "2.0"},
      "extensionsUsed": ["KHR_lights_punctual"],
      "extensions": {"KHR_lights_punctual": {"lights": )" << lightsJson << R"(}},
      "scenes": [{"nodes": [0, 1, 2]}],
      "nodes": [
        {"mesh": 0},
        {"translation": [0, 0, 3], "camera": 0},
        {"translation": [0, 0, 2], "extensions": {"KHR_lights_punctual": {"light": 0}}}
      ],
      "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.5, "zfar": 10}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "buffers": [{"uri": "tri.bin", "byteLength": 36}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                     "min": [-1, -1, 0], "max": [1, 1, 0]}]
    })";
}
}  // namespace

TEST(ImportGltfScene, CamerasFromTheSamplePackage) {
    ImportedScene sc;
    ImportOptions opt;
    opt.scene = &sc;
    loadMesh(std::string(PRISM_ASSIMP_MODELS) + "/glTF2/cameras/Cameras.gltf", opt);
    ASSERT_EQ(sc.cameras.size(), 2u);
    EXPECT_FALSE(sc.cameras[0].orthographic);
    EXPECT_NEAR(sc.cameras[0].yfovDegrees, 0.7 * 180 / kPi, 1e-4);
    EXPECT_FLOAT_EQ(sc.cameras[0].znear, 0.01f);
    EXPECT_FLOAT_EQ(sc.cameras[0].world(0, 3), 0.5f);
    EXPECT_FLOAT_EQ(sc.cameras[0].world(2, 3), 3.0f);
    EXPECT_TRUE(sc.cameras[1].orthographic);
    EXPECT_FLOAT_EQ(sc.cameras[1].yHalfHeight, 1.0f);
}

TEST(ImportGltfScene, LightsAndTheirUseByRender) {
    const std::string dir = test::scratchDir("gltf-lights");
    writeLitTriangle(dir, R"([{"type": "point", "color": [1, 0.5, 0.25], "intensity": 4}])");
    ImportedScene sc;
    ImportOptions opt;
    opt.scene = &sc;
    loadMesh(dir + "/tri.gltf", opt);
    ASSERT_EQ(sc.lights.size(), 1u);
    EXPECT_EQ(sc.lights[0].type, "point");
    EXPECT_FLOAT_EQ(sc.lights[0].intensity, 4);
    EXPECT_FLOAT_EQ(sc.lights[0].world(2, 3), 2);
    ASSERT_EQ(sc.cameras.size(), 1u);

    // prism render uses the file's camera and light (Phong, so per pixel): the light straight in front of the
    // triangle's centre lights it with its full colour (n.l = 1 there), the default material's
    // diffuse 0.8 times (1, 0.5, 0.25) plus ambient 0.2 * 0.2.
    const auto r = test::runCli({"render", dir + "/tri.gltf", "--width", "64", "--height", "64", "--shade", "phong", "-o", dir + "/out.png", "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
    const Image8 img = readImage(dir + "/out.png");
    // The centre pixel of the window sees the point (0, 0, 0) of the triangle (camera at z = 3).
    const Rgba8 c = img.pixels[std::size_t(32 * 64 + 32)];
    EXPECT_NEAR(channel(c, 0), std::lround(255 * (0.04 + 0.8 * 1.0)), 2);
    EXPECT_NEAR(channel(c, 1), std::lround(255 * (0.04 + 0.8 * 0.5)), 2);
    EXPECT_NEAR(channel(c, 2), std::lround(255 * (0.04 + 0.8 * 0.25)), 2);
}

TEST(ImportGltfScene, BadLightReferenceIsAnError) {
    const std::string dir = test::scratchDir("gltf-bad-light");
    writeLitTriangle(dir, "[]");  // node 2 points at light 0, which does not exist
    ImportedScene sc;
    ImportOptions opt;
    opt.scene = &sc;
    try {
        loadMesh(dir + "/tri.gltf", opt);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("nodes[2]"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("light index out of range"), std::string::npos) << e.what();
    }
}
