// The JSON scene reader: what it builds, and how it reports mistakes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "prism/scene/demo.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;

namespace {
std::string errorOf(const std::string& text, const std::string& path = "test.json") {
    try {
        parseSceneFile(text, path);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}
void write(const std::string& path, const std::string& text) { std::ofstream(path) << text; }
}  // namespace

TEST(SceneFile, ReadsEverySection) {
    const SceneFile f = parseSceneFile(R"({
      "render": {"width": 320, "height": 200, "shade": "phong", "cull": "none", "samples": 4,
                 "background": [0.1, 0.2, 0.3], "renderer": "raycast", "two_sided": true},
      "camera": {"eye": [1, 2, 3], "target": [0, 1, 0], "up": [0, 1, 0], "fovy": 60, "near": 0.5, "far": 50},
      "lights": [
        {"type": "ambient", "color": [0.3, 0.3, 0.3]},
        {"type": "directional", "direction": [0, -1, 0], "color": [0.5, 0.5, 0.5]},
        {"type": "point", "position": [1, 5, 1], "attenuation": [1, 0.1, 0.01], "specular": [0.2, 0.2, 0.2]},
        {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "cutoff": 20, "exponent": 5}
      ],
      "materials": {"red": {"diffuse": [1, 0, 0], "shininess": 20}},
      "objects": [
        {"type": "sphere", "center": [0, 1, 0], "radius": 2, "material": "red"},
        {"type": "cube", "size": 1, "material": {"diffuse": [0, 1, 0]}, "transform": {"translate": [3, 0, 0]}}
      ]})", "t.json");
    EXPECT_EQ(f.settings.width, 320);
    EXPECT_EQ(f.settings.height, 200);
    EXPECT_EQ(f.settings.shade, ShadeMode::Phong);
    EXPECT_EQ(f.settings.cull, CullMode::None);
    EXPECT_EQ(f.settings.samples, 4);
    EXPECT_EQ(f.renderer, RendererKind::Raycast);
    EXPECT_TRUE(f.scene.lightModel.twoSided);
    EXPECT_EQ(f.scene.background, Vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(f.scene.camera.eye, Vec3(1, 2, 3));
    EXPECT_FLOAT_EQ(f.scene.camera.fovy, 60);
    EXPECT_EQ(f.scene.lightModel.ambient, Vec3(0.3f));
    ASSERT_EQ(f.scene.lights.size(), 3u);
    EXPECT_EQ(f.scene.lights[0].position, Vec4(0, 1, 0, 0));  // towards the light
    EXPECT_EQ(f.scene.lights[1].position, Vec4(1, 5, 1, 1));
    EXPECT_FLOAT_EQ(f.scene.lights[1].linearAttenuation, 0.1f);
    EXPECT_EQ(f.scene.lights[1].specular, Vec3(0.2f));
    EXPECT_FLOAT_EQ(f.scene.lights[2].spotCutoff, 20);
    ASSERT_EQ(f.scene.spheres.size(), 1u);  // analytic
    EXPECT_FLOAT_EQ(f.scene.spheres[0].radius, 2);
    EXPECT_EQ(f.scene.materials[std::size_t(f.scene.spheres[0].material)].diffuse, Vec3(1, 0, 0));
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    EXPECT_EQ(f.scene.materials[std::size_t(f.scene.meshes[0].material)].diffuse, Vec3(0, 1, 0));
    EXPECT_FLOAT_EQ(f.scene.meshes[0].model(0, 3), 3);
}

TEST(SceneFile, TransformHierarchyComposesParentThenChild) {
    const SceneFile f = parseSceneFile(R"({"objects": [
      {"type": "group", "transform": [{"translate": [10, 0, 0]}, {"scale": 2}], "children": [
        {"type": "cube", "transform": [{"translate": [1, 0, 0]}, {"rotate": {"angle": 90, "axis": [0, 0, 1]}}]},
        {"type": "sphere", "center": [1, 0, 0], "radius": 1}
      ]}]})", "t.json");
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    // parent: T(10) S(2); child: T(1) Rz(90). (1,0,0) -> Rz -> (0,1,0) -> T -> (1,1,0) -> S -> (2,2,0) -> T -> (12,2,0)
    const Vec3 p = transformPoint(f.scene.meshes[0].model, Vec3(1, 0, 0));
    EXPECT_NEAR(p.x, 12, 1e-5);
    EXPECT_NEAR(p.y, 2, 1e-5);
    // The analytic sphere follows the group: centre 10 + 2 * 1, radius 2.
    ASSERT_EQ(f.scene.spheres.size(), 1u);
    EXPECT_NEAR(f.scene.spheres[0].center.x, 12, 1e-5);
    EXPECT_NEAR(f.scene.spheres[0].radius, 2, 1e-6);
    // Euler angles and row-major matrices.
    const SceneFile g = parseSceneFile(R"({"objects": [
      {"type": "cube", "transform": {"euler": [0, 0, 90]}},
      {"type": "cube", "transform": {"matrix": [1,0,0,5, 0,1,0,6, 0,0,1,7, 0,0,0,1]}},
      {"type": "sphere", "transform": {"scale": [1, 2, 1]}}]})", "t.json");
    const Vec3 q = transformPoint(g.scene.meshes[0].model, Vec3(1, 0, 0));
    EXPECT_NEAR(q.y, 1, 1e-6);
    EXPECT_FLOAT_EQ(g.scene.meshes[1].model(1, 3), 6);
    // A non-uniformly scaled sphere becomes a mesh.
    EXPECT_EQ(g.scene.spheres.size(), 0u);
    EXPECT_EQ(g.scene.meshes.size(), 3u);
}

TEST(SceneFile, ErrorsNameThePlaceAndSuggest) {
    EXPECT_EQ(errorOf(R"({"objects": [{"type": "sphere", "radus": 1}]})"),
              "test.json: /objects/0/radus: unknown key 'radus' (did you mean 'radius'?)");
    EXPECT_NE(errorOf(R"({"camra": {}})").find("did you mean 'camera'"), std::string::npos);
    EXPECT_EQ(errorOf(R"({"lights": [{"type": "point"}]})"), "test.json: /lights/0: a point light needs \"position\"");
    EXPECT_NE(errorOf(R"({"lights": [{"type": "point", "position": [0, 0]}]})").find("/lights/0/position: expected an array of 3 numbers"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"objects": [{"type": "cube", "material": "gren"}], "materials": {"green": {}}})")
                  .find("no material named 'gren' (did you mean 'green'?)"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"render": {"shade": "smooth"}})").find("/render/shade: 'smooth' is not one of flat, gouraud, phong"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"camera": {"eye": [0, 5, 0], "target": [0, 0, 0], "up": [0, 1, 0]}})").find("/camera: the up vector is parallel"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"objects": [{"type": "cube", "transform": {"rotate": {"angle": 3, "axis": [0, 0, 0]}}}]})")
                  .find("/objects/0/transform: rotation axis has zero length"),
              std::string::npos);
    EXPECT_NE(errorOf(R"({"objects": [{"type": "blob"}]})").find("/objects/0/type: 'blob' is not an object type"), std::string::npos);
    EXPECT_NE(errorOf(R"({"render": {"width": 0}})").find("/render/width: expected an integer in [1, 16384]"), std::string::npos);
    EXPECT_NE(errorOf(R"({"materials": {"m": {"shininess": 500}}})").find("/materials/m/shininess"), std::string::npos);
    EXPECT_NE(errorOf("[1, 2]").find("expected a scene (a JSON object)"), std::string::npos);
}

TEST(SceneFile, SyntaxErrorsGiveLineAndColumn) {
    const std::string e = errorOf("{\n  \"camera\": {\n    \"eye\": [0, 0 5]\n  }\n}");
    EXPECT_EQ(e.rfind("test.json:3:", 0), 0u) << e;
    EXPECT_NE(e.find("invalid JSON"), std::string::npos) << e;
    EXPECT_NE(errorOf("").find("invalid JSON"), std::string::npos);
}

TEST(SceneFile, RelativePathsIncludesAndSelfInclusion) {
    const std::string dir = prism::test::scratchDir("scene-file-includes");
    std::filesystem::create_directories(dir + "/sub");
    write(dir + "/sub/tri.stl",
          "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
    write(dir + "/sub/part.json", R"({"objects": [{"type": "mesh", "file": "tri.stl"}]})");
    write(dir + "/main.json", R"({"objects": [{"type": "include", "file": "sub/part.json", "transform": {"translate": [0, 0, 1]}}]})");
    const SceneFile f = loadSceneFile(dir + "/main.json");
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    EXPECT_EQ(f.scene.meshes[0].mesh->triangleCount(), 1u);
    EXPECT_FLOAT_EQ(f.scene.meshes[0].model(2, 3), 1);

    write(dir + "/loop-a.json", R"({"objects": [{"type": "include", "file": "loop-b.json"}]})");
    write(dir + "/loop-b.json", R"({"objects": [{"type": "include", "file": "loop-a.json"}]})");
    try {
        loadSceneFile(dir + "/loop-a.json");
        FAIL() << "a scene that includes itself must be an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
    }
    write(dir + "/missing.json", R"({"objects": [{"type": "mesh", "file": "nope.obj"}]})");
    try {
        loadSceneFile(dir + "/missing.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/objects/0/file"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("nope.obj"), std::string::npos) << e.what();
    }
}

TEST(SceneFile, TheDemoSceneParses) {
    const SceneFile f = demoSceneFile();
    EXPECT_FALSE(f.scene.meshes.empty());
    EXPECT_FALSE(f.scene.lights.empty());
    EXPECT_GT(f.settings.width, 0);
}

TEST(SceneFile, EveryGalleryScenePasses) {
    const std::filesystem::path scenes = std::filesystem::path(PRISM_SOURCE_DIR) / "scenes";
    int count = 0;
    for (const auto& e : std::filesystem::directory_iterator(scenes)) {
        if (e.path().extension() != ".json") continue;
        EXPECT_NO_THROW(loadSceneFile(e.path().string())) << e.path();
        ++count;
    }
    EXPECT_GE(count, 1);
}

TEST(SceneFile, RayCasterSettingsAndFit) {
    const std::string dir = prism::test::scratchDir("scene-file-fit");
    write(dir + "/big.stl",
          "solid t\nfacet normal 0 0 1\nouter loop\nvertex 10 10 0\nvertex 50 10 0\nvertex 10 30 0\nendloop\nendfacet\nendsolid t\n");
    write(dir + "/s.json", R"({"render": {"shadows": true, "bounces": 3},
        "objects": [{"type": "mesh", "file": "big.stl", "fit": true, "transform": {"translate": [0, 5, 0]}}]})");
    const SceneFile f = loadSceneFile(dir + "/s.json");
    EXPECT_TRUE(f.settings.shadows);
    EXPECT_EQ(f.settings.bounces, 3);
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    // The box [10, 50] x [10, 30] is centred and its largest extent (40) scaled to 2, then moved up 5.
    const Vec3 a = transformPoint(f.scene.meshes[0].model, Vec3(10, 10, 0));
    const Vec3 b = transformPoint(f.scene.meshes[0].model, Vec3(50, 30, 0));
    EXPECT_NEAR(a.x, -1, 1e-5);
    EXPECT_NEAR(b.x, 1, 1e-5);
    EXPECT_NEAR(a.y, 5 - 0.5, 1e-5);
    EXPECT_NEAR(b.y, 5 + 0.5, 1e-5);
    EXPECT_NE(errorOf(R"({"render": {"bounces": 99}})").find("/render/bounces"), std::string::npos);
}

TEST(SceneFile, CameraListStartsFromTheCamera) {
    const SceneFile f = parseSceneFile(R"({
      "camera": {"eye": [0, 2, 6], "target": [0, 0.5, 0], "fovy": 40},
      "cameras": [{"eye": [6, 2, 0]}, {"fovy": 60, "near": 0.5}, {"eye": [1, 1, 1], "target": [0, 0, 0], "ortho": 2}]
    })", "cams.json");
    ASSERT_EQ(f.cameras.size(), 3u);
    EXPECT_EQ(f.scene.camera.eye, Vec3(0, 2, 6));
    EXPECT_EQ(f.cameras[0].eye, Vec3(6, 2, 0));
    EXPECT_EQ(f.cameras[0].target, Vec3(0, 0.5f, 0));  // kept from "camera"
    EXPECT_FLOAT_EQ(f.cameras[0].fovy, 40.0f);
    EXPECT_EQ(f.cameras[1].eye, Vec3(0, 2, 6));
    EXPECT_FLOAT_EQ(f.cameras[1].fovy, 60.0f);
    EXPECT_FLOAT_EQ(f.cameras[1].near, 0.5f);
    EXPECT_FLOAT_EQ(f.cameras[2].orthoHalfHeight, 2.0f);
    EXPECT_TRUE(parseSceneFile(R"({"camera": {"eye": [0, 0, 3]}})", "one.json").cameras.empty());
}

TEST(SceneFile, CameraListErrorsNameTheEntry) {
    EXPECT_NE(errorOf(R"({"cameras": []})").find("/cameras: expected a non-empty array of cameras"), std::string::npos)
        << errorOf(R"({"cameras": []})");
    EXPECT_NE(errorOf(R"({"cameras": {"eye": [0, 0, 1]}})").find("/cameras"), std::string::npos);
    const std::string bad = errorOf(R"({"cameras": [{"eye": [0, 0, 5]}, {"eye": [0, 5, 0], "up": [0, 1, 0]}]})");
    EXPECT_NE(bad.find("/cameras/1"), std::string::npos) << bad;
    const std::string key = errorOf(R"({"cameras": [{"eyes": [0, 0, 5]}]})");
    EXPECT_NE(key.find("/cameras/0"), std::string::npos) << key;
}

TEST(SceneFile, CameraListRendersOneFramePerCamera) {
    // prism render of a scene with a camera list: numbered files, each the render of that camera
    // given on its own (--eye, --fovy on a scene without the list); --fovy applies to every camera.
    const std::string dir = prism::test::scratchDir("camera_list");
    const std::string objects = R"("render": {"width": 64, "height": 48}, "lights": [{"type": "point", "position": [3, 5, 4]}],
      "objects": [{"type": "cube", "size": 1}, {"type": "sphere", "center": [1, 0, 0], "radius": 0.5}])";
    write(dir + "/list.json", "{" + objects + R"(, "camera": {"target": [0, 0, 0]},
      "cameras": [{"eye": [0, 2, 5]}, {"eye": [4, 1, 1]}]})");
    write(dir + "/one.json", "{" + objects + "}");
    auto r = prism::test::runCli({"render", dir + "/list.json", "-o", dir + "/f.png", "--fovy", "50", "-q"});
    ASSERT_EQ(r.status, 0) << r.err;
    ASSERT_FALSE(std::filesystem::exists(dir + "/f.png"));
    ASSERT_FALSE(std::filesystem::exists(dir + "/f_0002.png"));
    const char* eyes[] = {"0,2,5", "4,1,1"};
    for (int i = 0; i < 2; ++i) {
        const std::string single = dir + "/single" + std::to_string(i) + ".png";
        r = prism::test::runCli({"render", dir + "/one.json", "-o", single, "--eye", eyes[i], "--fovy", "50", "-q"});
        ASSERT_EQ(r.status, 0) << r.err;
        std::ifstream a(dir + "/f_000" + std::to_string(i) + ".png", std::ios::binary), b(single, std::ios::binary);
        const std::string x((std::istreambuf_iterator<char>(a)), {}), y((std::istreambuf_iterator<char>(b)), {});
        EXPECT_FALSE(x.empty());
        EXPECT_EQ(x, y) << "frame " << i;
    }
    r = prism::test::runCli({"render", dir + "/list.json", "-o", dir + "/g.png", "--orbit", "3", "-q"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("\"cameras\" list"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/g_0000.png"));
}

// "double_sided" (glTF's doubleSided) on a material: never culled, lit on both sides.
TEST(SceneFile, MaterialSidedness) {
    const SceneFile f = parseSceneFile(R"({"materials": {"leaf": {"double_sided": true}, "wall": {"diffuse": [1, 1, 1]}},
      "objects": [{"type": "cube", "material": "leaf"}, {"type": "cube", "material": "wall"}]})", "t.json");
    ASSERT_EQ(f.scene.meshes.size(), 2u);
    EXPECT_TRUE(f.scene.materials[std::size_t(f.scene.meshes[0].material)].doubleSided);
    EXPECT_FALSE(f.scene.materials[std::size_t(f.scene.meshes[1].material)].doubleSided);
    EXPECT_NE(errorOf(R"({"materials": {"leaf": {"double_sided": 1}}})").find("double_sided"), std::string::npos)
        << errorOf(R"({"materials": {"leaf": {"double_sided": 1}}})");
}
