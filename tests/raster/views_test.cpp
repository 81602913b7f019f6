// The pipeline's pictures: overdraw counts, the wireframe over the shaded image, the clip-space
// picture before and after clipping.
#include <gtest/gtest.h>

#include "prism/geometry/primitives.h"
#include "prism/raster/renderer.h"
#include "prism/raster/views.h"

using namespace prism;

namespace {

std::shared_ptr<Mesh> quad(float x0, float x1, float z) {
    auto m = std::make_shared<Mesh>();
    m->positions = {{x0, -1, z}, {x1, -1, z}, {x1, 1, z}, {x0, 1, z}};
    m->indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Scene twoQuads() {
    Scene s;
    s.materials.push_back(Material{});
    s.lights.push_back(Light{});
    s.camera.eye = {0, 0, 5};
    s.camera.orthoHalfHeight = 2;
    for (auto m : {quad(-1.5f, 0.5f, 0), quad(-0.5f, 1.5f, 0.5f)}) {
        MeshInstance i;
        i.mesh = m;
        s.meshes.push_back(i);
    }
    return s;
}

}  // namespace

TEST(Views, OverdrawCountsFragmentsWithoutDepthTest) {
    ThreadPool pool(2);
    const Scene s = twoQuads();
    RenderSettings settings;
    settings.width = 40;
    settings.height = 40;
    settings.samples = 4;  // counted at one sample per pixel all the same
    const auto c = overdrawCounts(s, settings, pool);
    ASSERT_EQ(c.size(), 1600u);
    // x = -1 (only the first quad), 0 (both), 1 (only the second), 1.9 (none); ortho half width 2.
    auto at = [&](double x) { return c[20 * 40 + std::size_t((x + 2) / 4 * 40)]; };
    EXPECT_EQ(at(-1.2), 1u);
    EXPECT_EQ(at(0.0), 2u);
    EXPECT_EQ(at(1.2), 1u);
    EXPECT_EQ(at(1.9), 0u);
}

TEST(Views, WireOverDrawsOnlyVisibleEdges) {
    ThreadPool pool(2);
    Scene s;
    s.materials.push_back(Material{});
    s.lights.push_back(Light{});
    s.camera.eye = {2.5f, 2, 3};
    MeshInstance cube;
    cube.mesh = std::make_shared<Mesh>(prism::cube(1.0f));
    s.meshes.push_back(cube);
    RenderSettings settings;
    settings.width = 64;
    settings.height = 64;
    const Vec3 color(1, 0, 1);
    const Framebuffer shaded = renderRaster(s, settings, pool);
    const Framebuffer over = renderRasterWireOver(s, settings, pool, color);
    RenderSettings w = settings;
    w.wireframe = true;
    w.wantTriangleId = true;
    const Framebuffer wire = renderRaster(s, w, pool);
    int lines = 0, covered = 0;
    for (std::size_t i = 0; i < shaded.color.size(); ++i) {
        if (over.color[i] == toRgba8(color)) {
            ++lines;
            EXPECT_EQ(wire.triangleId[i], Framebuffer::kAovLine);
        } else {
            EXPECT_EQ(over.color[i], shaded.color[i]);
        }
        covered += shaded.depth[i] < 1.0f;
    }
    EXPECT_GT(lines, 60);
    EXPECT_GT(covered, 500);
    EXPECT_EQ(over.depth, shaded.depth);
}

TEST(Views, WireOverHidesEdgesBehindASurface) {
    // A small quad entirely behind a big one: its edges are front-facing lines of the wire pass
    // but hidden, so the picture is the big quad's alone.
    ThreadPool pool(1);
    Scene s;
    s.materials.push_back(Material{});
    s.lights.push_back(Light{});
    s.camera.eye = {0, 0, 5};
    MeshInstance big, small;
    big.mesh = quad(-1, 1, 0.5f);
    auto behind = quad(-0.4f, 0.4f, -0.5f);
    for (Vec3& p : behind->positions) p.y *= 0.4f;
    small.mesh = behind;
    s.meshes = {big};
    RenderSettings settings;
    settings.width = 48;
    settings.height = 48;
    const Framebuffer alone = renderRasterWireOver(s, settings, pool);
    s.meshes.push_back(small);
    const Framebuffer both = renderRasterWireOver(s, settings, pool);
    EXPECT_EQ(both.color, alone.color);
    // In front instead, its edges show.
    auto front = std::make_shared<Mesh>(*behind);
    for (Vec3& p : front->positions) p.z = 1.0f;
    s.meshes[1].mesh = front;
    EXPECT_NE(renderRasterWireOver(s, settings, pool).color, alone.color);
}

TEST(Views, ClipSpacePictureStaysInsideTheSquareAfterClipping) {
    Scene s;
    s.materials.push_back(Material{});
    s.camera.eye = {0, 0, 3};
    auto m = std::make_shared<Mesh>();
    m->positions = {{-0.5f, -0.5f, 0}, {4, 0, 0}, {-0.5f, 0.5f, 0}};  // far out beyond the right plane
    m->indices = {0, 1, 2};
    MeshInstance i;
    i.mesh = m;
    s.meshes.push_back(i);
    RenderSettings settings;
    settings.width = 64;
    settings.height = 64;
    const int size = 200;
    auto outside = [&](const Image8& img) {
        // Pixels right of the square's right edge (x = 1 in NDC -> 3/4 of the image) that are lit.
        int n = 0;
        for (int y = 0; y < size; ++y)
            for (int x = size * 3 / 4 + 2; x < size; ++x)
                n += img.pixels[std::size_t(y * size + x)] != packRgba8(16, 16, 20);
        return n;
    };
    const Image8 before = clipSpacePicture(s, settings, false, size), after = clipSpacePicture(s, settings, true, size);
    EXPECT_GT(outside(before), 20);
    EXPECT_EQ(outside(after), 0);
    // Inside the square both show the triangle's left edge.
    int left = 0;
    for (int y = 0; y < size; ++y)
        for (int x = size / 4 + 2; x < size / 2; ++x) left += after.pixels[std::size_t(y * size + x)] != packRgba8(16, 16, 20);
    EXPECT_GT(left, 10);
}
