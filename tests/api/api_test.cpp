// The library facade, include/prism/prism.h: scenes built in code, both renderers, the Image
// view (top row first), the loaders and their errors, and the example program's output.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>

#include "prism/prism.h"
#include "support/cli_run.h"

using namespace prism;

namespace {

/// A unit sphere at the origin seen from +z, lit from the eye, emissive only in the top half
/// of the picture (a second sphere above), so the Image's row order can be checked.
Scene twoSpheres() {
    Scene scene;
    scene.camera.eye = {0, 0, 10};
    scene.camera.near = 1;
    scene.camera.far = 20;
    const int red = addMaterial(scene, {.ambient = {0, 0, 0}, .diffuse = {0, 0, 0}, .emission = {1, 0, 0}});
    const int blue = addMaterial(scene, {.ambient = {0, 0, 0}, .diffuse = {0, 0, 0}, .emission = {0, 0, 1}});
    addSphere(scene, {0, 2, 0}, 1, red);    // top of the picture
    addSphere(scene, {0, -2, 0}, 1, blue);  // bottom
    return scene;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST(Api, Version) {
    EXPECT_TRUE(std::regex_match(std::string(version()), std::regex(R"(\d+\.\d+\.\d+)"))) << version();
}

TEST(Api, ImageRowsAreTopFirst) {
    Renderer renderer({.threads = 2});
    EXPECT_EQ(renderer.threads(), 2);
    const Image img = renderer.render(twoSpheres(), {.width = 64, .height = 64});
    ASSERT_EQ(img.width(), 64);
    ASSERT_EQ(img.height(), 64);
    // The red sphere is at y = +2: the upper part of the picture, small row numbers.
    const Image::Pixel top = img.pixel(32, 16), bottom = img.pixel(32, 47);
    EXPECT_EQ(top, (Image::Pixel{255, 0, 0, 255}));
    EXPECT_EQ(bottom, (Image::Pixel{0, 0, 255, 255}));
    EXPECT_EQ(img.pixel(0, 0), (Image::Pixel{0, 0, 0, 255}));
    // rgba() holds the same bytes, row 0 first, 4 per pixel.
    const std::uint8_t* row16 = img.rgba() + 16 * img.rowBytes();
    EXPECT_EQ(row16[32 * 4 + 0], 255);
    EXPECT_EQ(row16[32 * 4 + 2], 0);
    EXPECT_EQ(img.rowBytes(), 64u * 4);
    // Depth in the same order: something drawn at the top, nothing in the corner.
    EXPECT_LT(img.depth(32, 16), 1.0f);
    EXPECT_EQ(img.depth(0, 0), 1.0f);
    // The framebuffer keeps OpenGL's order: row 16 from the top is window row 47.
    EXPECT_EQ(img.framebuffer().pixel(32, 47), packRgba8(255, 0, 0));
    EXPECT_THROW(img.pixel(64, 0), std::out_of_range);
    EXPECT_THROW(img.depth(0, -1), std::out_of_range);
    EXPECT_FALSE(img.hasDistance());
    EXPECT_THROW(img.distance(0, 0), std::out_of_range);
}

TEST(Api, BothRenderersAgreeOnASimpleScene) {
    Renderer renderer({.threads = 1});
    const Scene scene = twoSpheres();
    const RenderSettings s{.width = 48, .height = 48, .wantDistance = true};
    const Image raster = renderer.render(scene, s);
    const Image ray = renderer.render(scene, s, RendererKind::Raycast);
    EXPECT_EQ(raster.pixel(24, 12), ray.pixel(24, 12));
    EXPECT_EQ(raster.pixel(24, 36), ray.pixel(24, 36));
    // The ray caster's distance at the red sphere's centre pixel column: about 10 - 1 from the eye.
    ASSERT_TRUE(ray.hasDistance());
    const float d = ray.distance(24, 12);
    EXPECT_GT(d, 8.5f);
    EXPECT_LT(d, 10.0f);
    EXPECT_TRUE(std::isinf(ray.distance(0, 0)));
}

TEST(Api, ThreadCountDoesNotChangeThePixels) {
    Scene scene = twoSpheres();
    scene.lights.push_back(pointLight({2, 3, 5}));
    addMesh(scene, cube(0.5f), translate(Vec3(0, 0, 1)) * rotate(30.0f, Vec3(1, 1, 0)));
    const RenderSettings s{.width = 80, .height = 60, .shade = ShadeMode::Phong};
    Renderer one({.threads = 1}), four({.threads = 4});
    const Image a = one.render(scene, s), b = four.render(scene, s);
    EXPECT_EQ(std::memcmp(a.rgba(), b.rgba(), a.rowBytes() * std::size_t(a.height())), 0);
}

TEST(Api, LightsAsTheSceneFileWritesThem) {
    const Light d = directionalLight({0, -1, 0}, {0.5f, 0.5f, 0.5f});
    EXPECT_EQ(d.position.w, 0.0f);
    EXPECT_EQ(d.position.y, 1.0f);  // OpenGL's position points towards the light
    EXPECT_EQ(d.diffuse.x, 0.5f);
    EXPECT_EQ(d.specular.x, 0.5f);
    const Light p = pointLight({1, 2, 3}, {1, 1, 1}, {1, 0.5f, 0.25f});
    EXPECT_EQ(p.position.w, 1.0f);
    EXPECT_EQ(p.linearAttenuation, 0.5f);
    EXPECT_EQ(p.quadraticAttenuation, 0.25f);
    const Light s = spotLight({0, 5, 0}, {0, -1, 0}, 30, 4);
    EXPECT_EQ(s.spotCutoff, 30.0f);
    EXPECT_EQ(s.spotExponent, 4.0f);
    EXPECT_THROW(directionalLight({0, 0, 0}), Error);
    EXPECT_THROW(pointLight({0, 0, 0}, {1, 1, 1}, {0, 0, 0}), Error);
    EXPECT_THROW(spotLight({0, 0, 0}, {0, -1, 0}, 95), Error);
    EXPECT_THROW(addSphere(*std::make_unique<Scene>(), {0, 0, 0}, 0), Error);
}

TEST(Api, DirectionalLightShadesAsLambert) {
    // A square facing the eye, lit at 60 degrees: n.l = 0.5, diffuse 1 -> 128.
    Scene scene;
    scene.lightModel.ambient = {0, 0, 0};
    scene.materials[0] = Material{.ambient = {0, 0, 0}, .diffuse = {1, 1, 1}};
    addMesh(scene, plane(2), rotateX(90.0f));  // the xz square turned to face +z
    scene.lights.push_back(directionalLight({0, -std::sqrt(3.0f) / 2, -0.5f}));
    const Image img = Renderer({.threads = 1}).render(scene, {.width = 33, .height = 33});
    const Image::Pixel p = img.pixel(16, 16);
    EXPECT_NEAR(p.r, 128, 1);
    EXPECT_EQ(p.r, p.g);
    EXPECT_EQ(p.r, p.b);
}

TEST(Api, BoundsAndFraming) {
    Scene scene;
    EXPECT_TRUE(bounds(scene).empty());
    addMesh(scene, cube(1), translate(Vec3(10, 0, 0)));
    addSphere(scene, {0, 0, 0}, 2);
    const Aabb box = bounds(scene);
    EXPECT_EQ(box.lo.x, -2.0f);
    EXPECT_EQ(box.hi.x, 11.0f);
    EXPECT_EQ(box.hi.y, 2.0f);
    frameCamera(scene);
    EXPECT_EQ(scene.camera.target.x, 4.5f);
    EXPECT_GT(scene.camera.eye.z, 6.5f);
    // Everything is in view: the framed picture's border is empty, its centre is not.
    const Image img = Renderer({.threads = 2}).render(scene, {.width = 64, .height = 48});
    int border = 0, inside = 0;
    for (int x = 0; x < 64; ++x) border += img.pixel(x, 0).r + img.pixel(x, 47).r;
    for (int y = 1; y < 47; ++y)
        for (int x = 0; x < 64; ++x) inside += img.pixel(x, y).r > 0;
    EXPECT_EQ(border, 0);
    EXPECT_GT(inside, 100);
}

TEST(Api, LoadSceneReadsSceneAndMeshFiles) {
    const std::string dir = test::scratchDir("api-load");
    {
        std::ofstream(dir + "/tri.obj") << "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n";
        std::ofstream(dir + "/scene.json")
            << R"({"render": {"width": 40, "height": 30, "renderer": "raycast"},
                   "objects": [{"type": "mesh", "file": "tri.obj"}, {"type": "sphere", "radius": 0.5}]})";
    }
    const SceneFile mesh = loadScene(dir + "/tri.obj");
    ASSERT_EQ(mesh.scene.meshes.size(), 1u);
    EXPECT_EQ(mesh.scene.meshes[0].mesh->triangleCount(), 1u);
    EXPECT_FALSE(mesh.scene.meshes[0].mesh->normals.empty());  // computed, as the CLI does
    EXPECT_EQ(mesh.scene.lights.size(), 1u);
    EXPECT_NEAR(mesh.scene.camera.target.x, 0.0f, 1e-6f);
    Renderer renderer({.threads = 1});
    const Image tri = renderer.render(mesh);
    EXPECT_EQ(tri.width(), 800);  // as `prism render tri.obj`
    EXPECT_EQ(tri.height(), 600);
    EXPECT_GT(tri.pixel(400, 300).g, 0);  // the framed triangle covers the centre

    const SceneFile file = loadScene(dir + "/scene.json");
    EXPECT_EQ(file.renderer, RendererKind::Raycast);
    EXPECT_EQ(file.scene.spheres.size(), 1u);
    const Image img = renderer.render(file);
    EXPECT_EQ(img.width(), 40);
    EXPECT_EQ(img.height(), 30);

    // Errors name the file.
    try {
        loadScene(dir + "/missing.ply");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing.ply"), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadScene(dir + "/scene.xyz"), Error);
    EXPECT_THROW(loadMesh(dir + "/scene.json"), Error);
}

TEST(Api, SaveWritesFilesAndRefusesBadOnes) {
    const std::string dir = test::scratchDir("api-save");
    Renderer renderer({.threads = 1});
    const Image img = renderer.render(twoSpheres(), {.width = 32, .height = 24, .wantDistance = true});
    img.save(dir + "/a.png");
    img.save(dir + "/a.ppm");
    img.saveDepth(dir + "/a.pfm");
    img.saveDistance(dir + "/d.pfm");
    const Image8 back = readImage(dir + "/a.png");
    ASSERT_EQ(back.width, 32);
    EXPECT_EQ(channel(back.pixels[std::size_t(6 * 32 + 16)], 0), img.pixel(16, 6).r);
    EXPECT_EQ(slurp(dir + "/a.ppm").substr(0, 2), "P6");
    int w = 0, h = 0;
    EXPECT_EQ(readPfm(dir + "/a.pfm", w, h).size(), 32u * 24);
    EXPECT_THROW(img.save(dir + "/a.bmp"), Error);
    EXPECT_THROW(img.saveDepth(dir + "/a.png"), Error);
    EXPECT_THROW(Image().save(dir + "/empty.png"), Error);
    const Image noDistance = renderer.render(twoSpheres(), {.width = 8, .height = 8});
    EXPECT_THROW(noDistance.saveDistance(dir + "/x.pfm"), Error);
}

TEST(Api, BadSettingsAndCamerasThrowError) {
    Renderer renderer({.threads = 1});
    Scene scene = twoSpheres();
    EXPECT_THROW(renderer.render(scene, {.width = 0, .height = 10}), Error);
    scene.camera.up = {0, 0, 1};  // parallel to the gaze
    EXPECT_THROW(renderer.render(scene), Error);
    scene = twoSpheres();
    scene.camera.near = 0;
    EXPECT_THROW(renderer.render(scene, {}, RendererKind::Raycast), Error);
    EXPECT_THROW(Renderer({.threads = -1}), Error);
    EXPECT_THROW(addTexture(scene, "/no/such/texture.png"), Error);
}

TEST(Api, ExampleProgramRendersAndPrintsAPixel) {
#ifndef PRISM_HELLO_PATH
    GTEST_SKIP() << "built without PRISM_BUILD_EXAMPLES";
#else
    const std::string dir = test::scratchDir("api-hello");
    const std::string out = dir + "/hello.png";
    const std::string model = std::string(PRISM_SOURCE_DIR) + "/tests/api/data/tetra.obj";
    const std::string cmd = std::string(PRISM_HELLO_PATH) + " " + out + " " + model + " > " + dir + "/stdout 2>&1";
    const int status = std::system(cmd.c_str());
    const std::string text = slurp(dir + "/stdout");
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << text;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(text, m,
                                  std::regex(R"(wrote (\S+) \(320 x 240\)\npixel 160,100 = (\d+) (\d+) (\d+) depth ([0-9.]+)\n)")))
        << text;
    EXPECT_EQ(m[1], out);
    // The printed pixel is the PNG's pixel, and it is the red sphere.
    const Image8 png = readImage(out);
    ASSERT_EQ(png.width, 320);
    const Rgba8 p = png.pixels[std::size_t(100 * 320 + 160)];
    EXPECT_EQ(std::stoi(m[2]), channel(p, 0));
    EXPECT_EQ(std::stoi(m[3]), channel(p, 1));
    EXPECT_EQ(std::stoi(m[4]), channel(p, 2));
    EXPECT_GT(channel(p, 0), 2 * channel(p, 1));
    EXPECT_LT(std::stod(m[5]), 1.0);
    EXPECT_NE(text.find("raycast pixel 160,100 = "), std::string::npos) << text;
    EXPECT_NE(text.find("-mesh.png (4 triangles)"), std::string::npos) << text;
    EXPECT_TRUE(std::filesystem::exists(dir + "/hello-mesh.png"));
    // A bad input is reported as prism::Error, exit status 1.
    EXPECT_NE(std::system((std::string(PRISM_HELLO_PATH) + " " + dir + "/x.png /no/such.obj 2>/dev/null >/dev/null").c_str()), 0);
#endif
}
