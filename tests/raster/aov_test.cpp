// The normal, uv and triangle id AOVs of both renderers: values at known pixels against the
// analytic surface, the id numbering, the background sentinels, agreement between the
// rasterizer and the ray caster, and determinism (threads, SIMD, reused framebuffers).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "prism/geometry/primitives.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/scene_file.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

enum class Kind { Raster, Raycast };

Framebuffer render(const Scene& s, const RenderSettings& rs, Kind kind, int threads = 2) {
    ThreadPool pool(threads);
    return kind == Kind::Raster ? renderRaster(s, rs, pool) : renderRaycast(s, rs, pool);
}

RenderSettings aovSettings(int w, int h) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.wantNormal = rs.wantUv = rs.wantTriangleId = true;
    rs.cull = CullMode::None;
    return rs;
}

/// A quad [-1, 1]^2 in the plane z = 0, normal +z, uv = ((x + 1) / 2, (y + 1) / 2), split along
/// the diagonal from corner 0 (-1, -1) to corner 2 (1, 1): triangle 0 holds corner 1 (1, -1)
/// (below the diagonal, x > y), triangle 1 holds corner 3 (-1, 1).
std::shared_ptr<Mesh> quadMesh(bool withUvs = true) {
    auto m = std::make_shared<Mesh>();
    m->positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m->normals.assign(4, Vec3(0, 0, 1));
    if (withUvs) m->uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m->indices = {0, 1, 2, 0, 2, 3};
    return m;
}

/// The ray through pixel (x, y)'s centre, as both renderers' cameras define it.
Ray pixelRay(const Scene& s, int w, int h, int x, int y) {
    return RayCamera(s.camera, w, h).ray(float(x) + 0.5f, float(y) + 0.5f);
}

// ---- normals ------------------------------------------------------------------------------------

Scene unitSphereScene(bool analytic) {
    Scene s;
    s.camera.eye = {0.3f, 0.4f, 4.0f};
    s.camera.near = 1;
    s.camera.far = 10;
    if (analytic) s.spheres.push_back({{0, 0, 0}, 1.0f});
    else s.meshes.push_back(test::instanceOf(test::uvSphere(48, 96)));
    return s;
}

/// The analytic unit normal where the ray through pixel (x, y) meets the unit sphere at the
/// origin, and the cosine between it and the direction to the eye.
std::optional<std::pair<Vec3, float>> analyticSphereNormal(const Scene& s, int w, int h, int x, int y) {
    const Ray r = pixelRay(s, w, h, x, y);
    const Vec3 d = normalize(r.dir);
    const float b = dot(r.origin, d), c = dot(r.origin, r.origin) - 1.0f;
    const float disc = b * b - c;
    if (disc < 0) return std::nullopt;
    const Vec3 p = r.origin + d * (-b - std::sqrt(disc));
    const Vec3 n = normalize(p);
    return std::pair(n, -dot(n, d));
}

TEST(Aov, SphereNormalsEqualTheAnalyticNormalInBothRenderers) {
    constexpr int W = 97, H = 81;
    for (Kind kind : {Kind::Raster, Kind::Raycast})
        for (bool analytic : {true, false}) {
            const Scene s = unitSphereScene(analytic);
            RenderSettings rs = aovSettings(W, H);
            rs.cull = CullMode::Back;
            const Framebuffer fb = render(s, rs, kind);
            ASSERT_EQ(fb.normal.size(), std::size_t(W * H));
            int checked = 0;
            for (int y = 0; y < H; ++y)
                for (int x = 0; x < W; ++x) {
                    const Vec3 got = fb.normal[fb.index(x, y)];
                    const auto expect = analyticSphereNormal(s, W, H, x, y);
                    if (!expect) {
                        // Well outside the silhouette: the background's zero normal.
                        if (fb.depth[fb.index(x, y)] == 1.0f) {
                            EXPECT_EQ(got, Vec3(0, 0, 0)) << x << "," << y;
                        }
                        continue;
                    }
                    // Away from the silhouette (where the tessellation's outline differs).
                    if (expect->second < 0.2f) continue;
                    ASSERT_NEAR(length(got), 1.0f, 1e-5f) << x << "," << y;
                    // Exact sphere: float rounding; tessellated: interpolated vertex normals.
                    const float tol = (kind == Kind::Raycast && analytic) ? 1e-5f : 2e-3f;
                    EXPECT_GT(dot(got, expect->first), 1.0f - tol)
                        << (kind == Kind::Raster ? "raster" : "raycast") << (analytic ? " sphere" : " mesh") << " at "
                        << x << "," << y;
                    ++checked;
                }
            EXPECT_GT(checked, 1500);
        }
}

TEST(Aov, TwoSidedLightingFlipsTheBackFaceNormalTowardsTheViewer) {
    // The quad (normal +z) seen from behind.
    Scene s;
    s.camera.eye = {0, 0, -4};
    s.meshes.push_back(test::instanceOf(quadMesh()));
    for (Kind kind : {Kind::Raster, Kind::Raycast})
        for (bool twoSided : {false, true}) {
            s.lightModel.twoSided = twoSided;
            const Framebuffer fb = render(s, aovSettings(33, 33), kind);
            const Vec3 n = fb.normal[fb.index(16, 16)];
            EXPECT_EQ(n, twoSided ? Vec3(0, 0, -1) : Vec3(0, 0, 1)) << int(kind) << " two-sided " << twoSided;
        }
}

TEST(Aov, NormalIsThePerPixelNormalInEveryShadingMode) {
    const Scene s = unitSphereScene(false);
    RenderSettings rs = aovSettings(64, 48);
    rs.shade = ShadeMode::Phong;
    const Framebuffer phong = render(s, rs, Kind::Raster);
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud}) {
        rs.shade = mode;
        const Framebuffer fb = render(s, rs, Kind::Raster);
        EXPECT_EQ(fb.normal, phong.normal) << int(mode);
        EXPECT_EQ(std::memcmp(fb.uv.data(), phong.uv.data(), fb.uv.size() * sizeof(Vec2)), 0);
        EXPECT_EQ(fb.triangleId, phong.triangleId);
    }
}

// ---- texture coordinates ------------------------------------------------------------------------

TEST(Aov, UvOfATiltedQuadIsPerspectiveCorrectInBothRenderers) {
    // The quad turned 60 degrees about x, close to the eye: affine interpolation in screen space
    // would be off by several hundredths; the expected uv is where the pixel's ray meets the quad.
    Scene s;
    s.camera.eye = {0, 0, 2.2f};
    s.camera.fovy = 60;
    s.camera.near = 0.1f;
    MeshInstance inst = test::instanceOf(quadMesh());
    inst.model = rotate(-60.0f, Vec3(1, 0, 0));
    s.meshes.push_back(inst);
    constexpr int W = 80, H = 80;
    const Vec3 origin = transformPoint(inst.model, Vec3(-1, -1, 0));
    const Vec3 ex = transformPoint(inst.model, Vec3(1, -1, 0)) - origin;  // u axis, length 2
    const Vec3 ey = transformPoint(inst.model, Vec3(-1, 1, 0)) - origin;  // v axis, length 2
    const Vec3 n = normalize(cross(ex, ey));
    for (Kind kind : {Kind::Raster, Kind::Raycast}) {
        const Framebuffer fb = render(s, aovSettings(W, H), kind);
        int checked = 0;
        float affineError = 0;  // how far a screen-linear uv would be: proves the test can fail
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const Ray r = pixelRay(s, W, H, x, y);
                const float t = dot(origin - r.origin, n) / dot(r.dir, n);
                const Vec3 p = r.origin + r.dir * t - origin;
                const Vec2 uv(dot(p, ex) / 4.0f, dot(p, ey) / 4.0f);
                const Vec2 got = fb.uv[fb.index(x, y)];
                const bool inside = uv.x > 0.02f && uv.x < 0.98f && uv.y > 0.02f && uv.y < 0.98f;
                const bool outside = uv.x < -0.02f || uv.x > 1.02f || uv.y < -0.02f || uv.y > 1.02f || !(t > 0);
                if (outside) {
                    EXPECT_TRUE(std::isnan(got.x) && std::isnan(got.y)) << x << "," << y;
                    EXPECT_EQ(fb.triangleId[fb.index(x, y)], Framebuffer::kAovNoPrimitive);
                }
                if (!inside) continue;
                EXPECT_NEAR(got.x, uv.x, 1e-3f) << x << "," << y;
                EXPECT_NEAR(got.y, uv.y, 1e-3f) << x << "," << y;
                affineError = std::max(affineError, std::abs(uv.y - float(y + 0.5f) / float(H)));
                ++checked;
            }
        EXPECT_GT(checked, 1500);
        EXPECT_GT(affineError, 0.05f);
    }
}

TEST(Aov, MeshWithoutTextureCoordinatesHasNoUv) {
    Scene s;
    s.meshes.push_back(test::instanceOf(quadMesh(false)));
    for (Kind kind : {Kind::Raster, Kind::Raycast}) {
        const Framebuffer fb = render(s, aovSettings(21, 21), kind);
        EXPECT_EQ(fb.triangleId[fb.index(12, 8)], 0);  // drawn...
        EXPECT_TRUE(std::isnan(fb.uv[fb.index(12, 8)].x));  // ... without uv
    }
}

// ---- triangle ids -------------------------------------------------------------------------------

TEST(Aov, EachTriangleOfAQuadCoversItsSideOfTheDiagonal) {
    // Face-on, orthographic, the quad filling the window exactly: window pixel (x, y) shows world
    // (x + 0.5, y + 0.5) / 32 - 1. A mesh before it moves its ids by its triangle count.
    Scene s;
    s.camera.orthoHalfHeight = 1;
    MeshInstance hidden = test::instanceOf(test::uvSphere(3, 5));
    hidden.model = translate(Vec3(0, 0, -50));  // behind the camera's far plane
    s.meshes.push_back(hidden);
    s.meshes.push_back(test::instanceOf(quadMesh()));
    const std::int64_t first = std::int64_t(hidden.mesh->triangleCount());
    ASSERT_EQ(primitiveIds(s).firstOfMesh[1], first);
    for (Kind kind : {Kind::Raster, Kind::Raycast}) {
        const Framebuffer fb = render(s, aovSettings(64, 64), kind);
        int counts[2] = {0, 0};
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                const std::int32_t id = fb.triangleId[fb.index(x, y)];
                if (x == y) {  // the diagonal runs through these centres: either side may win the tie
                    EXPECT_TRUE(id == first || id == first + 1) << x << "," << y << ": " << id;
                    continue;
                }
                EXPECT_EQ(id, x > y ? first : first + 1) << (kind == Kind::Raster ? "raster " : "raycast ") << x << "," << y;
                ++counts[id - first];
            }
        EXPECT_EQ(counts[0], 64 * 63 / 2);
        EXPECT_EQ(counts[1], 64 * 63 / 2);
    }
}

TEST(Aov, SpheresAndPlanesHaveOneIdEachAfterTheMeshTriangles) {
    Scene s;
    s.camera.eye = {0, 2, 6};
    s.camera.near = 1;
    MeshInstance quad = test::instanceOf(quadMesh());
    quad.model = translate(Vec3(-1.6f, 0.2f, 0));
    s.meshes.push_back(quad);                                 // ids 0, 1
    s.spheres.push_back({{1.4f, 0.6f, 0}, 0.7f});             // id 2
    s.spheres.push_back({{0, 0.5f, -30}, 0.1f});              // id 3 (too small to see)
    Plane floor;
    floor.point = {0, -1, 0};
    floor.halfSize = 4;
    s.planes.push_back(floor);                                // id 4
    const PrimitiveIds ids = primitiveIds(s);
    EXPECT_EQ(ids.firstSphere, 2);
    EXPECT_EQ(ids.firstPlane, 4);
    EXPECT_EQ(ids.count, 5);
    constexpr int W = 120, H = 90;
    for (Kind kind : {Kind::Raster, Kind::Raycast}) {
        const Framebuffer fb = render(s, aovSettings(W, H), kind);
        auto idAt = [&](const Vec3& world) {
            const Vec4 c = s.camera.projection(float(W) / float(H)) * s.camera.view() * Vec4(world, 1.0f);
            const int x = int((c.x / c.w + 1) * 0.5f * W), y = int((c.y / c.w + 1) * 0.5f * H);
            return fb.triangleId[fb.index(x, y)];
        };
        EXPECT_EQ(idAt({1.4f, 0.6f, 0.69f}), 2);
        EXPECT_EQ(idAt({1.4f, 0.1f, 0.4f}), 2);  // the whole sphere, not one triangle of it
        EXPECT_EQ(idAt({0, -1, 2.5f}), 4);
        EXPECT_EQ(idAt({-1.6f + 0.5f, 0.2f - 0.5f, 0}), 0);
        EXPECT_EQ(idAt({-1.6f - 0.5f, 0.2f + 0.5f, 0}), 1);
        EXPECT_EQ(fb.triangleId[fb.index(0, H - 1)], Framebuffer::kAovNoPrimitive);  // the sky
        EXPECT_EQ(fb.normal[fb.index(0, H - 1)], Vec3(0, 0, 0));
        EXPECT_TRUE(std::isnan(fb.uv[fb.index(0, H - 1)].y));
    }
}

TEST(Aov, RasterAndRayCasterAgreeOnAMesh) {
    // A tessellated sphere and a box: the id masks match except where an edge passes (almost)
    // through a pixel centre, and there normals and uv match too.
    Scene s;
    s.camera.eye = {1.2f, 1.5f, 4.5f};
    s.camera.near = 1;
    s.meshes.push_back(test::instanceOf(test::uvSphere(24, 48)));
    MeshInstance box = test::instanceOf(std::make_shared<Mesh>(cube(0.8f)));
    box.model = translate(Vec3(1.3f, -0.4f, 0.6f)) * rotate(30.0f, Vec3(0, 1, 0));
    s.meshes.push_back(box);
    constexpr int W = 256, H = 192;
    RenderSettings rs = aovSettings(W, H);
    rs.cull = CullMode::Back;
    const Framebuffer a = render(s, rs, Kind::Raster), b = render(s, rs, Kind::Raycast);
    int covered = 0, differ = 0;
    for (std::size_t i = 0; i < a.triangleId.size(); ++i) {
        if (a.triangleId[i] < 0 && b.triangleId[i] < 0) continue;
        ++covered;
        if (a.triangleId[i] != b.triangleId[i]) {
            ++differ;
            continue;
        }
        EXPECT_GT(dot(a.normal[i], b.normal[i]), 0.9999f) << i;
        ASSERT_EQ(std::isnan(a.uv[i].x), std::isnan(b.uv[i].x)) << i;
        if (std::isnan(a.uv[i].x)) continue;  // a mesh without texture coordinates
        EXPECT_NEAR(a.uv[i].x, b.uv[i].x, 1e-3f) << i;
        EXPECT_NEAR(a.uv[i].y, b.uv[i].y, 1e-3f) << i;
    }
    EXPECT_GT(covered, 8000);
    EXPECT_LT(double(differ), 0.001 * covered) << differ << " of " << covered;
}

TEST(Aov, RasterAndRayCasterAgreeOnARealModel) {
    // scenes/wuson.json (assimp-testmodels' Wuson.ply, 3732 triangles), one sample per pixel and
    // no culling (the ray caster culls nothing; the model is not closed everywhere).
    const std::string model = "/usr/share/assimp/models/PLY/Wuson.ply";
    if (!std::filesystem::exists(model)) GTEST_SKIP() << model << " is not installed";
    const SceneFile file = loadSceneFile(PRISM_SOURCE_DIR "/scenes/wuson.json");
    RenderSettings rs = aovSettings(400, 300);
    const Framebuffer a = render(file.scene, rs, Kind::Raster), b = render(file.scene, rs, Kind::Raycast);
    int covered = 0, differ = 0;
    for (std::size_t i = 0; i < a.triangleId.size(); ++i) {
        if (a.triangleId[i] < 0 && b.triangleId[i] < 0) continue;
        ++covered;
        differ += a.triangleId[i] != b.triangleId[i];
    }
    EXPECT_GT(covered, 20000);
    EXPECT_LT(double(differ), 0.001 * covered) << differ << " of " << covered;
}

TEST(Aov, LinesWriteTheLineIdWhereTheyWriteDepth) {
    Scene s;
    s.camera.orthoHalfHeight = 1;
    s.meshes.push_back(test::instanceOf(quadMesh()));
    s.polylines.push_back({{{-1, 0.52f, 0.5f}, {1, 0.52f, 0.5f}}, {1, 1, 0}, 1});  // in front of the quad
    RenderSettings rs = aovSettings(64, 64);
    const Framebuffer fb = render(s, rs, Kind::Raster);
    int lines = 0;
    for (std::size_t i = 0; i < fb.triangleId.size(); ++i)
        if (fb.triangleId[i] == Framebuffer::kAovLine) {
            ++lines;
            EXPECT_EQ(fb.normal[i], Vec3(0, 0, 0));
            EXPECT_TRUE(std::isnan(fb.uv[i].x));
        }
    EXPECT_EQ(lines, 64);  // one row across the window
    rs.wireframe = true;
    const Framebuffer wire = render(s, rs, Kind::Raster);
    for (std::int32_t id : wire.triangleId) EXPECT_TRUE(id == Framebuffer::kAovLine || id == Framebuffer::kAovNoPrimitive);
}

// ---- multisampling and determinism -----------------------------------------------------------------

TEST(Aov, MultisamplingKeepsTheNearestSamplesValues) {
    // Inside a triangle every sample sees it, and the AOVs (evaluated at the pixel centre) are the
    // single-sample image's; a pixel on the quad's edge over the background still has its id.
    Scene s = unitSphereScene(false);
    s.meshes[0] = test::instanceOf(test::uvSphere(6, 12));  // triangles many pixels wide
    RenderSettings rs = aovSettings(64, 48);
    const Framebuffer one = render(s, rs, Kind::Raster);
    rs.samples = 4;
    const Framebuffer four = render(s, rs, Kind::Raster);
    int same = 0, edgeCovered = 0;
    for (int y = 1; y + 1 < 48; ++y)
        for (int x = 1; x + 1 < 64; ++x) {
            const std::size_t i = one.index(x, y);
            const std::int32_t id = one.triangleId[i];
            bool interior = id >= 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) interior = interior && one.triangleId[one.index(x + dx, y + dy)] == id;
            if (interior) {
                EXPECT_EQ(four.triangleId[i], id);
                EXPECT_EQ(four.normal[i], one.normal[i]);
                EXPECT_EQ(four.uv[i].x, one.uv[i].x);
                ++same;
            }
            if (id < 0 && four.triangleId[i] >= 0) ++edgeCovered;  // a sample off the centre hit it
        }
    EXPECT_GT(same, 80);
    EXPECT_GT(edgeCovered, 0);
}

Scene busyScene() {
    Scene s;
    s.camera.eye = {0.4f, 0.9f, 3.2f};
    s.camera.near = 0.5f;  // clips the nearest sphere
    Light light;
    light.position = {1, 2, 3, 0};
    s.lights = {light};
    s.materials[0].specular = {0.7f, 0.7f, 0.7f};
    s.materials[0].shininess = 30;
    auto sphere = test::uvSphere(40, 60);
    for (int i = 0; i < 3; ++i) {
        MeshInstance inst = test::instanceOf(sphere);
        inst.model = translate(Vec3(float(i) - 1.0f, 0.0f, -float(i) * 0.7f + 1.6f)) * scale(Vec3(0.8f));
        s.meshes.push_back(inst);
    }
    s.spheres.push_back({{0, -0.6f, 0}, 0.5f});
    s.polylines.push_back({{{-2, -1, 0}, {2, 1, -1}, {0, 2, -2}}, {1, 1, 0}, 2});
    return s;
}

TEST(Aov, SameBytesAtAnyThreadCountWithAndWithoutSimd) {
    const Scene s = busyScene();
    for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong})
        for (int samples : {1, 4}) {
            RenderSettings plain;
            plain.width = 203;  // not a multiple of the tile size
            plain.height = 157;
            plain.shade = mode;
            plain.samples = samples;
            // Without AOVs: the reference colour and depth (the fast kernel where it applies).
            const Framebuffer reference = render(s, plain, Kind::Raster, 2);
            RenderSettings rs = plain;
            rs.wantNormal = rs.wantUv = rs.wantTriangleId = true;
            Framebuffer first;
            for (int threads : {1, 2, 8})
                for (bool simd : {true, false}) {
                    rs.simd = simd;
                    const Framebuffer fb = render(s, rs, Kind::Raster, threads);
                    // Asking for AOVs changes no colour or depth.
                    ASSERT_EQ(fb.color, reference.color) << threads << " threads, simd " << simd;
                    ASSERT_EQ(fb.depth, reference.depth);
                    if (threads == 1 && simd) {
                        first = fb;
                        continue;
                    }
                    ASSERT_EQ(fb.triangleId, first.triangleId) << threads << " threads, simd " << simd;
                    ASSERT_EQ(std::memcmp(fb.normal.data(), first.normal.data(), fb.normal.size() * sizeof(Vec3)), 0);
                    ASSERT_EQ(std::memcmp(fb.uv.data(), first.uv.data(), fb.uv.size() * sizeof(Vec2)), 0);
                }
        }
    // The ray caster likewise.
    RenderSettings rs = aovSettings(120, 90);
    const Framebuffer a = render(s, rs, Kind::Raycast, 1), b = render(s, rs, Kind::Raycast, 8);
    EXPECT_EQ(a.triangleId, b.triangleId);
    EXPECT_EQ(std::memcmp(a.normal.data(), b.normal.data(), a.normal.size() * sizeof(Vec3)), 0);
    EXPECT_EQ(std::memcmp(a.uv.data(), b.uv.data(), a.uv.size() * sizeof(Vec2)), 0);
}

TEST(Aov, DistanceAloneKeepsTheRowKernelAndItsBytes) {
    // The distance AOV alone runs through the 8-lane row kernel (the Python depth and distance
    // arrays come from it): the same distance bytes as the scalar loop, the colour and depth of
    // the render without it, in perspective and orthographic views.
    Scene s = busyScene();
    for (bool ortho : {false, true})
        for (ShadeMode mode : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
            s.camera.orthoHalfHeight = ortho ? 2.5f : 0.0f;
            RenderSettings plain;
            plain.width = 203;
            plain.height = 157;
            plain.shade = mode;
            const Framebuffer reference = render(s, plain, Kind::Raster, 2);
            RenderSettings rs = plain;
            rs.wantDistance = true;
            rs.simd = false;
            const Framebuffer scalar = render(s, rs, Kind::Raster, 1);
            int covered = 0;
            for (float d : scalar.distance) covered += std::isfinite(d);
            ASSERT_GT(covered, plain.width * plain.height / 8);
            for (int threads : {1, 2, 8}) {
                rs.simd = true;
                const Framebuffer fb = render(s, rs, Kind::Raster, threads);
                SCOPED_TRACE(::testing::Message() << "ortho " << ortho << " shade " << int(mode) << " threads " << threads);
                ASSERT_EQ(fb.color, reference.color);
                ASSERT_EQ(fb.depth, reference.depth);
                ASSERT_EQ(fb.distance.size(), scalar.distance.size());
                ASSERT_EQ(std::memcmp(fb.distance.data(), scalar.distance.data(), fb.distance.size() * sizeof(float)), 0);
            }
        }
}

TEST(Aov, ReusedFramebufferIsClearedAndDropsPlanesNotAskedFor) {
    const Scene s = busyScene();
    const Scene s2 = [] {
        Scene o = busyScene();
        o.meshes.pop_back();
        o.spheres.clear();
        return o;
    }();
    RenderSettings rs = aovSettings(130, 70);
    ThreadPool pool(2);
    Framebuffer reused;
    for (const Scene* sc : {&s, &s2, &s}) {
        raster::renderRasterInto(*sc, rs, pool, reused);
        const Framebuffer fresh = renderRaster(*sc, rs, pool);
        EXPECT_EQ(reused.triangleId, fresh.triangleId);
        EXPECT_EQ(std::memcmp(reused.normal.data(), fresh.normal.data(), fresh.normal.size() * sizeof(Vec3)), 0);
        EXPECT_EQ(std::memcmp(reused.uv.data(), fresh.uv.data(), fresh.uv.size() * sizeof(Vec2)), 0);
    }
    rs.wantNormal = rs.wantUv = rs.wantTriangleId = false;
    raster::renderRasterInto(s, rs, pool, reused);
    EXPECT_TRUE(reused.normal.empty() && reused.uv.empty() && reused.triangleId.empty());
}

TEST(Aov, PlanesAreEmptyUnlessAskedFor) {
    const Scene s = unitSphereScene(true);
    RenderSettings rs;
    rs.width = 16;
    rs.height = 16;
    for (Kind kind : {Kind::Raster, Kind::Raycast}) {
        const Framebuffer fb = render(s, rs, kind);
        EXPECT_TRUE(fb.normal.empty() && fb.uv.empty() && fb.triangleId.empty());
    }
}

}  // namespace
}  // namespace prism
