// The ray caster as a renderer: camera, depth and distance, shading, shadows, bounces, samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <memory>

#include "prism/image/image_io.h"
#include "prism/raycast/raycaster.h"
#include "prism/shading/illumination.h"
#include "prism/util/parallel.h"
#include "support/raycast_models.h"

using namespace prism;

namespace {

Scene sphereOnPlane(float scale = 1.0f) {
    Scene s;
    s.camera.eye = Vec3(0, 3, 5) * scale;
    s.camera.target = {0, 0, 0};
    s.camera.near = 0.1f * scale;
    s.camera.far = 100 * scale;
    Light sun;
    sun.position = {0.3f, 1, 0.2f, 0};  // directional, from above
    s.lights.push_back(sun);
    Material red;
    red.diffuse = {0.9f, 0.1f, 0.1f};
    red.specular = {0.5f, 0.5f, 0.5f};
    red.shininess = 32;
    s.materials.push_back(red);
    s.spheres.push_back({Vec3(0, 1, 0) * scale, 0.7f * scale, 1});
    s.planes.push_back({Vec3(0, 0, 0), Vec3(0, 1, 0), 0, 0});
    s.background = {0.1f, 0.2f, 0.3f};
    return s;
}

RenderSettings settings(int w, int h) {
    RenderSettings r;
    r.width = w;
    r.height = h;
    r.wantDistance = true;
    return r;
}

}  // namespace

TEST(RayCamera, CentreRayAndDepthMatchTheProjection) {
    Camera cam;  // eye (0,0,5) looking at the origin, fovy 45
    const RayCamera rc(cam, 64, 48);
    const Ray r = rc.ray(32, 24);  // the exact centre of the window
    EXPECT_FLOAT_EQ(r.dir.x, 0);
    EXPECT_FLOAT_EQ(r.dir.y, 0);
    EXPECT_FLOAT_EQ(r.dir.z, -1);
    EXPECT_FLOAT_EQ(r.tMin, cam.near);
    EXPECT_FLOAT_EQ(r.tMax, cam.far);
    // Window depth of a point at view depth 4: (z_ndc + 1) / 2 with gluPerspective's z.
    const float n = cam.near, f = cam.far, ze = -4;
    const float zndc = ((f + n) / (n - f) * ze + 2 * f * n / (n - f)) / -ze;
    EXPECT_NEAR(rc.windowDepth({0, 0, 1}), (zndc + 1) / 2, 1e-6f);
    // A corner ray goes through the frustum's corner: x/z = tan(fovy/2) * aspect.
    const Ray c = rc.ray(64, 48);
    EXPECT_NEAR(c.dir.y / -c.dir.z, std::tan(radians(22.5f)), 1e-6f);
    EXPECT_NEAR(c.dir.x / -c.dir.z, std::tan(radians(22.5f)) * 64.0f / 48.0f, 1e-6f);
}

TEST(Raycaster, AnalyticSphereClosedForm) {
    Scene s;
    s.spheres.push_back({{0, 0, 0}, 1, 0});
    Light L;
    L.position = {0, 0, 1, 0};
    s.lights.push_back(L);
    ThreadPool pool(2);
    const Framebuffer fb = renderRaycast(s, settings(64, 64), pool);
    const RayCamera rc(s.camera, 64, 64);
    // Pixel (32, 32): its centre ray (32.5, 32.5) hits near the front pole.
    const Ray r = rc.ray(32.5f, 32.5f);
    const auto h = intersectSphere(r, {0, 0, 0}, 1);
    ASSERT_TRUE(h);
    const std::size_t i = fb.index(32, 32);
    EXPECT_NEAR(fb.distance[i], h->t * length(r.dir), 1e-5f);
    EXPECT_NEAR(fb.depth[i], rc.windowDepth(h->point), 1e-6f);
    const Vec3 expect = blinnPhong(h->point, h->shadingNormal, s.camera.eye, SurfaceColors::of(s.materials[0]), s.lights, s.lightModel);
    EXPECT_EQ(fb.color[i], toRgba8(expect));
    // Corners: background, depth 1, distance +inf.
    EXPECT_EQ(fb.color[0], toRgba8(s.background));
    EXPECT_EQ(fb.depth[0], 1.0f);
    EXPECT_TRUE(std::isinf(fb.distance[0]));
    // Coverage: the sphere's silhouette has angular radius asin(1/5); in pixels
    // r = tan(asin(0.2)) / tan(22.5 deg) * 32.
    const double rpx = std::tan(std::asin(0.2)) / std::tan(radians(22.5)) * 32.0;
    int covered = 0;
    for (float d : fb.depth) covered += d < 1.0f;
    EXPECT_NEAR(covered, kPi * rpx * rpx, 0.03 * kPi * rpx * rpx);
}

TEST(Raycaster, OrthographicCamera) {
    Scene s;
    s.camera.orthoHalfHeight = 2;
    s.spheres.push_back({{0, 0, 0}, 1, 0});
    ThreadPool pool(1);
    const Framebuffer fb = renderRaycast(s, settings(64, 64), pool);
    int covered = 0;
    for (float d : fb.depth) covered += d < 1.0f;
    EXPECT_NEAR(covered, kPi * 16 * 16, 0.03 * kPi * 16 * 16);  // radius 1 of half-height 2 = 16 px
    EXPECT_NEAR(fb.distance[fb.index(32, 32)], 4.0f, 1e-3f);     // from the eye plane z = 5
}

TEST(Raycaster, MeshInstanceMaterialsAndVertexColors) {
    auto mesh = std::make_shared<Mesh>(prism::test::closedCube());
    Scene s;
    s.camera.eye = {0, 0, 6};
    Light L;
    L.position = {0, 0, 1, 0};
    s.lights.push_back(L);
    Material green;
    green.diffuse = {0, 1, 0};
    green.ambient = {0, 0, 0};
    s.materials.push_back(green);
    s.meshes.push_back({mesh, translate(Vec3(0, 0, 1)), 1});  // front face at z = 2
    ThreadPool pool(2);
    const RenderSettings rs = settings(32, 32);
    Framebuffer fb = renderRaycast(s, rs, pool);
    const std::size_t c = fb.index(16, 16);
    EXPECT_EQ(fb.color[c], toRgba8({0, 1, 0}));  // n.l = 1, kd = green, no ambient
    EXPECT_NEAR(fb.distance[c], 4.0f, 1e-3f);  // the pixel centre is half a pixel off axis
    // The mesh's own materials win over the instance's.
    Material blue;
    blue.diffuse = {0, 0, 1};
    blue.ambient = {0, 0, 0};
    mesh->materials = {blue};
    fb = renderRaycast(s, rs, pool);
    EXPECT_EQ(fb.color[c], toRgba8({0, 0, 1}));
    // Per-vertex colours replace ambient and diffuse.
    mesh->colors.assign(mesh->positions.size(), Vec3(1, 1, 0));
    fb = renderRaycast(s, rs, pool);
    const Vec3 yellow = blinnPhong({0, 0, 2}, {0, 0, 1}, s.camera.eye, {{1, 1, 0}, {1, 1, 0}, {0, 0, 0}, {0, 0, 0}, 0}, s.lights, s.lightModel);
    EXPECT_EQ(fb.color[c], toRgba8(yellow));
}

TEST(Raycaster, TwoSidedLightingFlipsBackFaces) {
    auto tri = std::make_shared<Mesh>();
    tri->positions = {{-1, -1, 0}, {0, 1, 0}, {1, -1, 0}};  // clockwise from the camera: a back face
    tri->indices = {0, 1, 2};
    Scene s;
    Light L;
    L.position = {0, 0, 1, 0};
    s.lights.push_back(L);
    s.meshes.push_back({tri, Mat4(), 0});
    ThreadPool pool(1);
    const Framebuffer one = renderRaycast(s, settings(16, 16), pool);
    s.lightModel.twoSided = true;
    const Framebuffer two = renderRaycast(s, settings(16, 16), pool);
    const std::size_t c = one.index(8, 7);
    ASSERT_LT(one.depth[c], 1.0f);  // rays do not cull back faces
    const Material m;
    EXPECT_EQ(one.color[c], toRgba8(m.ambient * s.lightModel.ambient));  // lit from behind: ambient only
    EXPECT_GT(channel(two.color[c], 0), channel(one.color[c], 0));
}

TEST(Raycaster, ShadowsWithoutAcneAtAnyScale) {
    ThreadPool pool(2);
    std::size_t changedAtUnit = 0;
    for (float scale : {1.0f, 1e-4f, 1e5f}) {
        Scene s = sphereOnPlane(scale);
        RenderSettings rs = settings(96, 64);
        const Framebuffer lit = renderRaycast(s, rs, pool);
        rs.shadows = true;
        const Framebuffer shadowed = renderRaycast(s, rs, pool);
        Scene sphereOnly = s;
        sphereOnly.planes.clear();
        const Framebuffer mask = renderRaycast(sphereOnly, settings(96, 64), pool);
        std::size_t spherePixels = 0, changed = 0, darker = 0;
        for (std::size_t i = 0; i < lit.color.size(); ++i) {
            if (mask.depth[i] < 1.0f) {
                ++spherePixels;
                // A convex sphere lit from above shadows nothing of itself: no acne.
                EXPECT_EQ(lit.color[i], shadowed.color[i]) << "scale " << scale << " pixel " << i;
                continue;
            }
            if (lit.color[i] != shadowed.color[i]) {
                ++changed;
                darker += channel(shadowed.color[i], 0) < channel(lit.color[i], 0);
            }
        }
        EXPECT_GT(spherePixels, 200u);
        EXPECT_GT(changed, 50u) << "scale " << scale;  // the sphere's shadow on the plane
        EXPECT_EQ(darker, changed);
        EXPECT_LT(changed, lit.color.size() / 4) << "scale " << scale;  // not acne all over
        if (scale == 1.0f) changedAtUnit = changed;
        else EXPECT_NEAR(double(changed), double(changedAtUnit), 0.05 * double(changedAtUnit)) << "scale " << scale;
    }
}

TEST(Raycaster, MirrorReflectsWithBounces) {
    Scene s = sphereOnPlane();
    Material mirror;
    mirror.reflectivity = 1;
    s.materials.push_back(mirror);
    s.planes[0].material = 2;
    ThreadPool pool(2);
    RenderSettings rs = settings(64, 48);
    const Framebuffer flat = renderRaycast(s, rs, pool);
    rs.bounces = 2;
    const Framebuffer mirrored = renderRaycast(s, rs, pool);
    // Plane pixels now show the red sphere or the background.
    std::size_t reddish = 0, bg = 0;
    for (std::size_t i = 0; i < flat.color.size(); ++i) {
        if (flat.color[i] == mirrored.color[i]) continue;
        reddish += channel(mirrored.color[i], 0) > 2 * channel(mirrored.color[i], 1) + 10;
        bg += mirrored.color[i] == toRgba8(s.background);
    }
    EXPECT_GT(reddish, 10u);
    EXPECT_GT(bg, 100u);
    // A glass sphere refracts: the picture changes, stays deterministic.
    s.materials[1].transparency = 0.8f;
    s.materials[1].ior = 1.5f;
    const Framebuffer glass = renderRaycast(s, rs, pool);
    ThreadPool pool1(1);
    EXPECT_EQ(renderRaycast(s, rs, pool1).color, glass.color);
    EXPECT_NE(glass.color, mirrored.color);
}

TEST(Raycaster, SamplePositionsAreStratified) {
    for (int n : {4, 9, 16, 5, 7}) {
        const int grid = int(std::lround(std::sqrt(double(n))));
        std::vector<int> cols(std::size_t(n), 0), rows(std::size_t(n), 0);
        for (int k = 0; k < n; ++k) {
            const Vec2 p = samplePosition(3, 7, k, n);
            ASSERT_GE(p.x, 0.0f);
            ASSERT_LT(p.x, 1.0f);
            ASSERT_GE(p.y, 0.0f);
            ASSERT_LT(p.y, 1.0f);
            EXPECT_EQ(p.x, samplePosition(3, 7, k, n).x);  // deterministic
            if (grid * grid == n) {
                EXPECT_EQ(int(p.x * float(grid)), k % grid);
                EXPECT_EQ(int(p.y * float(grid)), k / grid);
            } else {
                ++cols[std::size_t(p.x * float(n))];
                ++rows[std::size_t(p.y * float(n))];
            }
        }
        if (grid * grid != n)
            for (int i = 0; i < n; ++i) {
                EXPECT_EQ(cols[std::size_t(i)], 1);  // n-rooks: one sample per column and row
                EXPECT_EQ(rows[std::size_t(i)], 1);
            }
    }
    EXPECT_EQ(samplePosition(5, 5, 0, 1).x, 0.5f);
}

TEST(Raycaster, SupersamplingSmoothsEdges) {
    Scene s = sphereOnPlane();
    ThreadPool pool(2);
    RenderSettings rs = settings(64, 48);
    const Framebuffer one = renderRaycast(s, rs, pool);
    rs.samples = 16;
    const Framebuffer many = renderRaycast(s, rs, pool);
    std::size_t differ = 0;
    for (std::size_t i = 0; i < one.color.size(); ++i) differ += one.color[i] != many.color[i];
    EXPECT_GT(differ, 50u);
    EXPECT_LT(differ, one.color.size() / 2);
}

TEST(Raycaster, BytesIndependentOfThreadCount) {
    Scene s = sphereOnPlane();
    auto mesh = std::make_shared<Mesh>(prism::test::closedSphere(48, 24, 0.1f));
    s.meshes.push_back({mesh, translate(Vec3(1.5f, 0.8f, -0.5f)) * scale(Vec3(0.6f, 0.8f, 0.6f)), 1});
    Light point;
    point.position = {-2, 4, 3, 1};
    point.quadraticAttenuation = 0.02f;
    s.lights.push_back(point);
    s.materials[1].reflectivity = 0.3f;
    RenderSettings rs = settings(75, 61);  // not a multiple of the tile size
    rs.shadows = true;
    rs.bounces = 2;
    rs.samples = 4;
    ThreadPool p1(1), p2(2), p3(3);
    const Framebuffer a = renderRaycast(s, rs, p1);
    const Framebuffer b = renderRaycast(s, rs, p2);
    const Framebuffer c = renderRaycast(s, rs, p3);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(a.color, c.color);
    EXPECT_EQ(a.depth, b.depth);
    EXPECT_EQ(a.depth, c.depth);
    EXPECT_EQ(a.distance, b.distance);
    // PRISM_RAYCAST_DUMP=dir writes a bigger version of this picture there, to look at.
    if (const char* dir = std::getenv("PRISM_RAYCAST_DUMP")) {
        rs.width = 640;
        rs.height = 480;
        writeImage(std::string(dir) + "/raycast_scene.png", toImage(renderRaycast(s, rs, p2)));
    }
}
