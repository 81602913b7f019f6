// The two renderers agree: the same scene drawn by the rasterizer (Phong shading) and by the ray
// caster (shadows and bounces off) gives the same picture, the same covered pixels and the same
// depths. Several scenes (lit mesh spheres with attenuated and spot lights, orthographic, real
// models from assimp-testmodels), plus analytic spheres and planes against their finely
// tessellated twin, with a bound derived from the tessellation's error. Also: the analytic
// primitives' texture coordinates equal those of their tessellated twins.
//
// The figures are printed ([agree] lines) and recorded in docs/CORRECTNESS.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>

#include "prism/geometry/primitives.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/import.h"
#include "prism/scene/tessellate.h"
#include "prism/util/parallel.h"
#include "support/image_compare.h"

using namespace prism;
using prism::test::ImageDiff;

namespace {

constexpr int kWidth = 400, kHeight = 300;

/// The thresholds of the issue: PSNR >= 40 dB, masks equal on >= 99.5% of pixels, depths within
/// 1e-4 where both are covered.
struct Bounds {
    double psnr = 40.0;
    double maskAgreement = 0.995;
    double depthTolerance = 1e-4;
    double depthOutlierFraction = 0.0;  ///< of pixels covered in both, allowed beyond the tolerance
};

RenderSettings settingsFor(int w = kWidth, int h = kHeight) {
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.shade = ShadeMode::Phong;
    rs.shadows = false;
    rs.bounces = 0;
    return rs;
}

/// Renders `scene` both ways and checks the bounds; prints the figures.
ImageDiff expectAgreement(const std::string& name, const Scene& scene, const RenderSettings& rs, const Bounds& b = {}) {
    ThreadPool pool(2);
    const Framebuffer raster = renderRaster(scene, rs, pool);
    const Framebuffer rays = renderRaycast(scene, rs, pool);
    const Rgba8 bg = toRgba8(scene.background);
    const ImageDiff d = prism::test::compare(raster, rays, bg, b.depthTolerance);
    const double mask = 1.0 - double(d.coverageMismatches) / double(d.pixels());
    std::size_t covered = 0;
    for (float z : rays.depth) covered += z < 1.0f;
    std::printf("[agree] %-28s %dx%d: PSNR %.2f dB, mask %.4f%% (%zu differ), covered %zu, depth max %.2e mean %.2e, "
                "beyond %.0e: %zu, max channel diff %d\n",
                name.c_str(), rs.width, rs.height, d.psnr, 100.0 * mask, d.coverageMismatches, covered, d.maxDepthDiff,
                d.meanDepthDiff, b.depthTolerance, d.depthOutliers, d.maxChannelDiff);
    EXPECT_GT(covered, d.pixels() / 20) << name << ": the scene must fill part of the picture";
    EXPECT_LT(covered, d.pixels()) << name;
    EXPECT_GE(d.psnr, b.psnr) << name << ": " << d.summary();
    EXPECT_GE(mask, b.maskAgreement) << name << ": " << d.summary();
    EXPECT_LE(double(d.depthOutliers), b.depthOutlierFraction * double(d.coveredBoth)) << name << ": " << d.summary();
    if (::testing::Test::HasFailure()) prism::test::writeComparison("agreement_" + name, raster, rays, bg);
    return d;
}

Light pointLight(const Vec3& p, const Vec3& color, float kc, float kl, float kq) {
    Light L;
    L.position = Vec4(p, 1.0f);
    L.diffuse = color;
    L.specular = color;
    L.constantAttenuation = kc;
    L.linearAttenuation = kl;
    L.quadraticAttenuation = kq;
    return L;
}

Material material(const Vec3& diffuse, float shininess) {
    Material m;
    m.ambient = diffuse * 0.2f;
    m.diffuse = diffuse;
    m.specular = {0.6f, 0.6f, 0.6f};
    m.shininess = shininess;
    return m;
}

/// Three mesh spheres (uvSphere) under a directional light, an attenuated point light and a spot.
Scene litMeshSpheres() {
    Scene s;
    s.camera.eye = {0.5f, 1.5f, 6};
    s.camera.target = {0, 0, 0};
    s.camera.near = 0.5f;
    s.camera.far = 30;
    s.background = {0.05f, 0.1f, 0.15f};
    Light sun;
    sun.position = {-0.5f, 1, 0.7f, 0};
    sun.diffuse = {0.5f, 0.5f, 0.45f};
    sun.specular = {0.4f, 0.4f, 0.4f};
    s.lights.push_back(sun);
    s.lights.push_back(pointLight({2, 2, 2}, {0.9f, 0.7f, 0.5f}, 1.0f, 0.1f, 0.05f));
    Light spot = pointLight({-1, 3, 1}, {0.4f, 0.6f, 1.0f}, 1.0f, 0.0f, 0.02f);
    spot.spotDirection = normalize(Vec3(0.3f, -1, -0.3f));
    spot.spotCutoff = 30;
    spot.spotExponent = 8;
    s.lights.push_back(spot);
    s.materials = {material({0.8f, 0.2f, 0.2f}, 40), material({0.2f, 0.7f, 0.3f}, 10), material({0.7f, 0.7f, 0.9f}, 90)};
    const auto sphere = std::make_shared<Mesh>(uvSphere(1.0f, 64, 32));
    s.meshes.push_back({sphere, translate(Vec3(-1.3f, 0, 0)), 0});
    s.meshes.push_back({sphere, translate(Vec3(1.2f, 0.2f, -0.8f)) * scale(Vec3(0.9f)), 1});
    s.meshes.push_back({sphere, translate(Vec3(0.1f, -0.4f, 1.4f)) * scale(Vec3(0.5f, 0.6f, 0.5f)), 2});
    return s;
}

/// A camera looking at `box` from direction `dir`, far enough to see all of it.
Camera frame(const Aabb& box, const Vec3& dir, float fovy = 35) {
    Camera c;
    const float r = 0.5f * length(box.diagonal());
    c.target = box.center();
    c.eye = c.target + normalize(dir) * (r / std::tan(radians(fovy) * 0.5f) * 1.1f);
    c.fovy = fovy;
    c.near = 0.05f * r;
    c.far = 10 * r;
    return c;
}

std::string model(const std::string& rel) { return std::string(PRISM_ASSIMP_MODELS) + "/" + rel; }

/// One real model, lit by a headlight and an attenuated point light, both sides drawn (open
/// models): back faces are not culled in the rasterizer, as rays never cull.
Scene realModel(const std::string& path, const Vec3& viewDir) {
    Scene s;
    const auto mesh = std::make_shared<Mesh>(loadMesh(path));
    const Aabb box = mesh->bounds();
    s.camera = frame(box, viewDir);
    s.background = {0.1f, 0.1f, 0.1f};
    Light head;
    head.position = Vec4(normalize(viewDir), 0.0f);
    head.diffuse = {0.7f, 0.7f, 0.7f};
    s.lights.push_back(head);
    const float r = length(box.diagonal());
    s.lights.push_back(pointLight(box.center() + Vec3(r, r, 0.3f * r), {0.6f, 0.5f, 0.4f}, 1.0f, 0.2f / r, 0.1f / (r * r)));
    s.materials = {material({0.7f, 0.6f, 0.5f}, 30)};
    s.meshes.push_back({mesh, Mat4(), 0});
    return s;
}

}  // namespace

TEST(Agreement, LitMeshSpheresWithAttenuationAndSpot) {
    expectAgreement("mesh spheres, 3 lights", litMeshSpheres(), settingsFor());
}

TEST(Agreement, Orthographic) {
    Scene s = litMeshSpheres();
    s.camera.orthoHalfHeight = 2.2f;
    expectAgreement("mesh spheres, orthographic", s, settingsFor());
}

TEST(Agreement, TwoSidedLightingOnAnOpenModel) {
    Scene s = litMeshSpheres();
    s.lightModel.twoSided = true;
    // A half sphere (the top stacks only) seen from inside is lit on its back faces.
    Mesh cup = uvSphere(1.0f, 48, 24);
    cup.indices.resize(cup.indices.size() / 2);
    s.meshes = {{std::make_shared<Mesh>(std::move(cup)), rotate(160.0f, Vec3(1, 0, 0)), 0}};
    RenderSettings rs = settingsFor();
    rs.cull = CullMode::None;
    expectAgreement("open cup, two-sided", s, rs);
}

TEST(Agreement, RealModelWuson) {
    const std::string path = model("PLY/Wuson.ply");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not installed (assimp-testmodels)";
    RenderSettings rs = settingsFor();
    rs.cull = CullMode::None;
    for (const Vec3& dir : {Vec3(0.3f, 0.4f, 1), Vec3(-1, 0.2f, -0.4f)})
        expectAgreement("Wuson.ply", realModel(path, dir), rs);
}

TEST(Agreement, RealModelObjWithMaterials) {
    const std::string path = model("OBJ/spider.obj");
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not installed (assimp-testmodels)";
    Scene s = realModel(path, {0.4f, 0.8f, 1});
    ASSERT_GT(s.meshes[0].mesh->materials.size(), 1u) << "the OBJ's MTL materials";
    RenderSettings rs = settingsFor();
    rs.cull = CullMode::None;
    expectAgreement("spider.obj (MTL)", s, rs);
}

namespace {

/// Analytic spheres on a square and an infinite plane, seen by the rasterizer as the twin that
/// tessellateAnalytic makes with `slices` x `stacks` spheres.
Scene analyticScene(int slices, int stacks) {
    Scene s = litMeshSpheres();
    s.meshes.clear();
    s.camera.far = 40;
    s.spheres.push_back({{-1.3f, 0, 0}, 1.0f, 0, std::nullopt, slices, stacks});
    s.spheres.push_back({{1.2f, 0.2f, -0.8f}, 0.9f, 1, std::nullopt, slices, stacks});
    s.spheres.push_back({{0.1f, -0.5f, 1.4f}, 0.5f, 2, std::nullopt, slices, stacks});
    s.planes.push_back({{0, -1.0f, 0}, {0, 1, 0}, 0, 1});                      // infinite floor
    s.planes.push_back({{0.5f, 0.5f, -3}, normalize(Vec3(0.1f, 0.2f, 1)), 2.0f, 2});  // a tilted square
    return s;
}

}  // namespace

// The tessellated twin differs from the analytic scene by the tessellation's error. A UV sphere
// of radius r with S slices and T stacks has its vertices on the sphere and flat quads between
// them: a quad spanning dtheta = 2pi/S and dphi = pi/T lies inside the sphere by at most
//     delta = r (1 - cos(dtheta/2)) + r (1 - cos(dphi/2))  ~  r (dtheta^2 + dphi^2) / 8.
// Consequences, for S = 256, T = 128 (delta = 1.5e-4 r):
// - silhouettes move inwards by delta: with r = 1 at distance 6 and 300 rows at fovy 45 a pixel
//   spans 0.033 units, so the shift is 0.005 px and only pixels whose centre lies that close to
//   a silhouette see something else: ~perimeter x 0.005 = a few pixels of 120000. Against the
//   background they change coverage (bound: the usual 99.5%); against the floor behind they
//   change depth by a lot (counted below);
// - depth elsewhere: along a ray at incidence i the hit moves by delta / cos i; the window depth
//   changes by f n / ((f - n) z^2) per unit of view depth, 2e-3 at z = 6 with n = 0.5, f = 40:
//   3e-7 / cos i, within 1e-4 unless cos i < 3e-3, i.e. on the last 1/300 of the radius before
//   a silhouette. With the silhouette pixels above that is a few pixels of the 100000 covered;
//   the bound is 0.1% of the pixels covered in both beyond 1e-4;
// - shading: the rasterizer's normal is interpolated between exact vertex normals at a point
//   that is up to delta off the analytic hit; the normal's direction differs by about
//   dtheta^2 / 8 + delta tan(i) / r rad, a fraction of an 8-bit step for the diffuse term and a
//   few steps in the sharpest highlight (exponent 90). The few silhouette pixels that see
//   another object dominate the error: each costs up to the full colour difference (~100
//   steps), so with n of them among N = 120000 pixels PSNR ~ 10 log10(255^2 N / (n 100^2)):
//   ~ 49 dB for n = 10, 39 dB for n = 100. The stated bound is 38 dB (up to ~100 such pixels).
// The planes are flat, so their twins are exact but for rounding (the square is 8 x 8 quads,
// the infinite plane a 64 x 64 square reaching past the far plane).
TEST(Agreement, AnalyticPrimitivesAgainstTessellatedTwin) {
    const int slices = 256, stacks = 128;
    const Scene s = analyticScene(slices, stacks);
    const double dtheta = 2.0 * kPi / slices, dphi = kPi / stacks;
    const double delta = (1.0 - std::cos(dtheta / 2)) + (1.0 - std::cos(dphi / 2));  // per unit radius
    std::printf("[agree] tessellation %d x %d: quads lie within %.2e r inside the sphere\n", slices, stacks, delta);
    Bounds b;
    b.psnr = 38.0;
    b.maskAgreement = 0.995;
    b.depthOutlierFraction = 0.001;
    const ImageDiff fine = expectAgreement("analytic vs 256x128 twin", s, settingsFor(), b);
    // The bound follows the tessellation: a coarse twin (48 x 24, delta = 4.3e-3 r, 28x more)
    // agrees measurably worse, so the test sees the tessellation error and not only noise.
    ThreadPool pool(2);
    const Scene coarse = analyticScene(48, 24);
    const ImageDiff c = prism::test::compare(renderRaster(coarse, settingsFor(), pool), renderRaycast(coarse, settingsFor(), pool),
                                             toRgba8(coarse.background), 1e-4);
    std::printf("[agree] analytic vs 48x24 twin (for scale): PSNR %.2f dB, %zu mask mismatches, %zu depth outliers\n", c.psnr,
                c.coverageMismatches, c.depthOutliers);
    EXPECT_LT(c.psnr, fine.psnr - 6.0);
    EXPECT_GT(c.depthOutliers, 10 * fine.depthOutliers);
}

// ---- texture coordinates of the analytic primitives and their twins ---------------------------

namespace {
/// The uv the tessellated twin has at the point where `ray` meets it (barycentric
/// interpolation of the mesh's uvs), or nothing when the ray misses the twin.
std::optional<Vec2> twinUv(const MeshInstance& inst, const Ray& ray) {
    const Mesh& m = *inst.mesh;
    std::optional<Vec2> uv;
    Ray r = ray;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const std::uint32_t i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
        const Vec2 uvs[3] = {m.uvs[i0], m.uvs[i1], m.uvs[i2]};
        if (const auto h = intersectTriangle(r, transformPoint(inst.model, m.positions[i0]), transformPoint(inst.model, m.positions[i1]),
                                             transformPoint(inst.model, m.positions[i2]), nullptr, uvs)) {
            r.tMax = h->t;
            uv = h->uv;
        }
    }
    return uv;
}
}  // namespace

TEST(Agreement, SphereUvMatchesTessellatedTwin) {
    Scene s;
    s.spheres.push_back({{0.3f, -0.2f, 0.1f}, 1.5f, 0, std::nullopt, 96, 48});
    const MeshInstance twin = tessellateAnalytic(s)[0];
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    int checked = 0;
    for (int i = 0; i < 400; ++i) {
        Ray r;
        r.origin = Vec3(u(rng), u(rng), u(rng)) * 0.2f + s.spheres[0].center;  // from inside: every ray hits
        r.dir = normalize(Vec3(u(rng), u(rng), u(rng)));
        const auto h = intersectSphere(r, s.spheres[0].center, s.spheres[0].radius);
        const auto t = twinUv(twin, r);
        ASSERT_TRUE(h && t);
        // Away from the seam (s = 0 / 1 at -z) and the poles, where s is ambiguous.
        if (h->uv.x < 0.02f || h->uv.x > 0.98f || h->uv.y < 0.05f || h->uv.y > 0.95f) continue;
        ++checked;
        // A slice spans 1/96 of s; linear interpolation of s across a flat facet is exact in
        // theta along a ring and off by O(dtheta^2) between rings: 1e-3 is a tenth of a slice.
        EXPECT_NEAR(h->uv.x, t->x, 1e-3f) << "ray " << i;
        EXPECT_NEAR(h->uv.y, t->y, 1e-3f) << "ray " << i;
    }
    EXPECT_GT(checked, 300);
    // The convention itself: s = 0.5 faces +z, s = 0.75 faces +x... as uvSphere: theta = pi + atan2(x, z).
    Ray toPlusZ;
    toPlusZ.origin = s.spheres[0].center;
    toPlusZ.dir = {0, 0, 1};
    EXPECT_NEAR(intersectSphere(toPlusZ, s.spheres[0].center, 1.5f)->uv.x, 0.5f, 1e-6f);
    toPlusZ.dir = {1, 0, 0};
    EXPECT_NEAR(intersectSphere(toPlusZ, s.spheres[0].center, 1.5f)->uv.x, 0.75f, 1e-6f);
}

TEST(Agreement, PlaneUvMatchesTessellatedTwin) {
    std::mt19937 rng(6);
    std::uniform_real_distribution<float> u(-1, 1);
    std::normal_distribution<float> g;
    int checked = 0;
    for (int p = 0; p < 40; ++p) {
        Scene s;
        s.camera.far = 20;
        Vec3 n = p == 0 ? Vec3(0, 1, 0) : p == 1 ? Vec3(0, -1, 0) : p == 2 ? Vec3(0, 0, 1) : Vec3(g(rng), g(rng), g(rng));
        const float half = p % 2 ? 0.0f : 1.7f;  // squares and infinite planes
        s.planes.push_back({{u(rng), u(rng), u(rng)}, n, half, 0});
        const Plane& pl = s.planes[0];
        const MeshInstance twin = tessellateAnalytic(s)[0];
        const PlaneFrame f = planeFrame(pl.normal);
        for (int i = 0; i < 20; ++i) {
            // A ray from above the plane to a point on it within the square.
            const Vec3 target = pl.point + f.tangent * (1.6f * u(rng)) + f.bitangent * (1.6f * u(rng));
            Ray r;
            r.origin = target + normalize(f.normal + Vec3(u(rng), u(rng), u(rng)) * 0.3f) * 3.0f;
            r.dir = target - r.origin;
            const auto h = half > 0 ? intersectSquare(r, pl.point, pl.normal, half) : intersectPlane(r, pl.point, pl.normal);
            const auto t = twinUv(twin, r);
            ASSERT_TRUE(h && t) << "plane " << p << " ray " << i;
            ++checked;
            EXPECT_NEAR(h->uv.x, t->x, 1e-4f) << "plane " << p << " ray " << i;
            EXPECT_NEAR(h->uv.y, t->y, 1e-4f) << "plane " << p << " ray " << i;
        }
    }
    EXPECT_EQ(checked, 800);
    // For the default floor (n = +y): s along +x, t along -z, as plane().
    const PlaneFrame up = planeFrame({0, 1, 0});
    EXPECT_EQ(up.tangent, Vec3(1, 0, 0));
    EXPECT_EQ(up.bitangent, Vec3(0, 0, -1));
}
