// The AOVs through the library facade: Image's getters (top row first, like its pixels), the
// errors without the AOV, and the save functions.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "prism/prism.h"
#include "support/cli_run.h"

using namespace prism;

namespace {

/// A cube (12 triangles, ids 0-11) on the left and a sphere (id 12) on the right, seen from +z.
Scene cubeAndSphere() {
    Scene scene;
    scene.camera.eye = {0, 0, 8};
    scene.camera.near = 1;
    scene.camera.far = 20;
    addMesh(scene, cube(1), translate(Vec3(-2, 0, 0)));
    addSphere(scene, {2, 0, 0}, 1);
    return scene;
}

TEST(ApiAov, GettersReturnTheVisibleSurface) {
    Renderer renderer({.threads = 2});
    RenderSettings settings;
    settings.width = 160;
    settings.height = 80;
    settings.wantNormal = settings.wantUv = settings.wantTriangleId = true;
    for (RendererKind kind : {RendererKind::Raster, RendererKind::Raycast}) {
        const Image img = renderer.render(cubeAndSphere(), settings, kind);
        ASSERT_TRUE(img.hasNormal() && img.hasUv() && img.hasTriangleId());
        // Where the sphere's and the cube's front points project (y = 0 the top row).
        const Scene scene = cubeAndSphere();
        const Mat4 vp = scene.camera.projection(2.0f) * scene.camera.view();
        auto column = [&](const Vec3& p) {
            const Vec4 c = vp * Vec4(p, 1.0f);
            return int((c.x / c.w + 1) * 0.5f * 160);
        };
        const int sx = column({2, 0, 1}), cx = column({-2, 0, 1}), y = 40;
        EXPECT_EQ(img.triangleId(sx, y), primitiveIds(cubeAndSphere()).firstSphere);
        EXPECT_GT(dot(img.normal(sx, y), normalize(Vec3(0, 0, 8) - Vec3(2, 0, 0))), 0.95f);
        EXPECT_GE(img.triangleId(cx, y), 0);
        EXPECT_LT(img.triangleId(cx, y), 12);
        EXPECT_GT(img.normal(cx, y).z, 0.99f);
        EXPECT_EQ(img.triangleId(0, 0), -1);  // top-left corner: background
        EXPECT_EQ(img.normal(0, 0), Vec3(0, 0, 0));
        EXPECT_TRUE(std::isnan(img.uv(0, 0).x));
        EXPECT_TRUE(std::isfinite(img.uv(sx, y).x));
        EXPECT_THROW(img.triangleId(160, 0), std::out_of_range);
    }
}

TEST(ApiAov, MissingAovsThrowAndSaveWritesFiles) {
    Renderer renderer({.threads = 1});
    RenderSettings settings;
    settings.width = 32;
    settings.height = 16;
    const Image plain = renderer.render(cubeAndSphere(), settings);
    EXPECT_FALSE(plain.hasNormal() || plain.hasUv() || plain.hasTriangleId());
    EXPECT_THROW(plain.normal(0, 0), std::out_of_range);
    EXPECT_THROW(plain.uv(0, 0), std::out_of_range);
    EXPECT_THROW(plain.triangleId(0, 0), std::out_of_range);
    const std::string dir = prism::test::scratchDir("api-aov");
    EXPECT_THROW(plain.saveNormal(dir + "/n.pfm"), Error);
    settings.wantNormal = settings.wantUv = settings.wantTriangleId = true;
    const Image img = renderer.render(cubeAndSphere(), settings);
    img.saveNormal(dir + "/n.pfm");
    img.saveUv(dir + "/uv.png");
    img.saveTriangleId(dir + "/id.pfm");
    EXPECT_THROW(img.saveTriangleId(dir + "/id.tif"), Error);
    int w = 0, h = 0;
    const std::vector<float> ids = readPfm(dir + "/id.pfm", w, h);
    EXPECT_EQ(w, 32);
    // PFM rows are bottom to top: the file's row 0 is the image's last row.
    for (int x = 0; x < 32; ++x) EXPECT_EQ(ids[std::size_t(x)], float(img.triangleId(x, 15))) << x;
    EXPECT_EQ(readPfm3(dir + "/n.pfm", w, h).size(), std::size_t(32 * 16 * 3));
    EXPECT_EQ(readImage(dir + "/uv.png").width, 32);
}

}  // namespace
