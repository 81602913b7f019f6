// Renderer::render(scene, settings, kind, Image&): frames rendered into one Image reuse its
// buffers and the Renderer's frame storage, and give the bytes of a fresh render, also after
// the scene changes between frames (the cached tessellation and BVH must follow it).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <cstring>

#include "prism/prism.h"

using namespace prism;

namespace {

/// A mesh, two spheres and an infinite floor plane (tessellated by the rasterizer relative to
/// the camera), Phong shaded with every AOV.
Scene mixedScene() {
    Scene scene;
    scene.camera.eye = {0, 2, 8};
    scene.camera.target = {0, 0, 0};
    scene.camera.near = 0.5f;
    scene.camera.far = 30;
    const int red = addMaterial(scene, {.diffuse = {0.8f, 0.2f, 0.2f}, .specular = {0.5f, 0.5f, 0.5f}, .shininess = 30});
    addMesh(scene, torus(1.0f, 0.3f, 48, 24), translate(Vec3(-1.5f, 0.5f, 0)), red);
    addSphere(scene, {1.5f, 0.7f, 0}, 0.7f, red);
    addSphere(scene, {0, 0.4f, 1.5f}, 0.4f);
    Plane floor;
    floor.point = {0, -0.5f, 0};
    scene.planes.push_back(floor);
    scene.lights.push_back(pointLight({3, 5, 4}));
    return scene;
}

RenderSettings allAovs(int w, int h) {
    return {.width = w, .height = h, .shade = ShadeMode::Phong, .wantDistance = true, .wantNormal = true,
            .wantUv = true, .wantTriangleId = true};
}

/// The same bytes in two planes (memcmp is not given the null data() of empty planes).
template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameImage(const Image& a, const Image& b, const char* what) {
    SCOPED_TRACE(what);
    const Framebuffer &x = a.framebuffer(), &y = b.framebuffer();
    ASSERT_EQ(x.width, y.width);
    ASSERT_EQ(x.height, y.height);
    EXPECT_EQ(x.color, y.color);
    EXPECT_TRUE(sameBytes(x.depth, y.depth));
    EXPECT_TRUE(sameBytes(x.distance, y.distance));
    EXPECT_TRUE(sameBytes(x.normal, y.normal));
    EXPECT_TRUE(sameBytes(x.uv, y.uv));
    EXPECT_EQ(x.triangleId, y.triangleId);
    EXPECT_EQ(std::memcmp(a.rgba(), b.rgba(), a.rowBytes() * std::size_t(a.height())), 0);
}

long minorFaults() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
}

}  // namespace

TEST(RenderInto, RepeatedFramesReuseTheBuffersAndGiveTheSameBytes) {
    for (RendererKind kind : {RendererKind::Raster, RendererKind::Raycast}) {
        SCOPED_TRACE(kind == RendererKind::Raster ? "raster" : "raycast");
        Scene scene = mixedScene();
        const RenderSettings settings = allAovs(96, 64);
        Renderer renderer({.threads = 2});
        Image out;
        renderer.render(scene, settings, kind, out);
        const void* color = out.framebuffer().color.data();
        const void* normal = out.framebuffer().normal.data();
        renderer.render(scene, settings, kind, out);
        EXPECT_EQ(out.framebuffer().color.data(), color);
        EXPECT_EQ(out.framebuffer().normal.data(), normal);
        Renderer fresh({.threads = 1});
        expectSameImage(out, fresh.render(scene, settings, kind), "same scene again");

        // The scene changes between frames: a moved sphere, a moved mesh, the camera (an infinite
        // plane is tessellated relative to it), fewer AOVs, another size.
        scene.spheres[0].center.y += 0.5f;
        renderer.render(scene, settings, kind, out);
        expectSameImage(out, fresh.render(scene, settings, kind), "sphere moved");
        scene.meshes[0].model = translate(Vec3(-1.0f, 0.8f, 0)) * scene.meshes[0].model;
        renderer.render(scene, settings, kind, out);
        expectSameImage(out, fresh.render(scene, settings, kind), "mesh moved");
        scene.camera.eye = {1, 3, 7};
        renderer.render(scene, settings, kind, out);
        expectSameImage(out, fresh.render(scene, settings, kind), "camera moved");
        RenderSettings fewer = settings;
        fewer.wantNormal = fewer.wantUv = false;
        fewer.width = 50;
        renderer.render(scene, fewer, kind, out);
        EXPECT_TRUE(out.framebuffer().normal.empty());
        expectSameImage(out, fresh.render(scene, fewer, kind), "fewer AOVs, smaller");
        // Another scene at the same address's place: a new Scene object.
        const Scene other = mixedScene();
        renderer.render(other, settings, kind, out);
        expectSameImage(out, fresh.render(other, settings, kind), "another scene");
    }
}

// After the first frames, a frame of the same size touches (almost) no new memory: the page
// faults of ten more frames (counted by getrusage, not timed) stay under a tenth of the pages of
// one fresh framebuffer with these planes (each frame used to fault in all of them, and its
// vertex buffers and batches besides: about 26000 faults for these ten frames).
TEST(RenderInto, NoNewPagesAfterTheFirstFrames) {
    const Scene scene = mixedScene();
    RenderSettings settings = allAovs(512, 512);
    settings.samples = 4;
    Renderer renderer({.threads = 2});
    Image out;
    for (int i = 0; i < 3; ++i) renderer.render(scene, settings, RendererKind::Raster, out);
    const long before = minorFaults();
    for (int i = 0; i < 10; ++i) renderer.render(scene, settings, RendererKind::Raster, out);
    const long faults = minorFaults() - before;
    // One framebuffer with these AOVs is 512 * 512 * 40 bytes = 2560 pages of 4 KiB.
    EXPECT_LT(faults, 256) << faults << " minor page faults in 10 repeated frames";
}

// releaseFrameStorage drops the vertex buffers, batches and BVH kept for the next frame (what
// `prism render` does before encoding its one picture); the next render builds them again and
// gives the same bytes, also when the scene changed in between (the BVH must not be the old one).
TEST(RenderInto, ReleasedFrameStorageIsBuiltAgainWithTheSameBytes) {
    for (RendererKind kind : {RendererKind::Raster, RendererKind::Raycast}) {
        SCOPED_TRACE(kind == RendererKind::Raster ? "raster" : "raycast");
        Scene scene = mixedScene();
        const RenderSettings settings = allAovs(80, 60);
        Renderer renderer({.threads = 2}), fresh({.threads = 1});
        Image out;
        renderer.render(scene, settings, kind, out);
        renderer.releaseFrameStorage();
        renderer.releaseFrameStorage();  // twice is fine
        renderer.render(scene, settings, kind, out);
        expectSameImage(out, fresh.render(scene, settings, kind), "after a release");
        scene.meshes[0].model = translate(Vec3(0.5f, 0.3f, 0)) * scene.meshes[0].model;
        renderer.releaseFrameStorage();
        renderer.render(scene, settings, kind, out);
        expectSameImage(out, fresh.render(scene, settings, kind), "mesh moved, after a release");
    }
}
