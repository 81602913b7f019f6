// The vertex stage's 8-lane path (draw.simdAssembly: RenderSettings::simd on an AVX2 CPU) gives
// the same VertexBuffer bits as its scalar path, on meshes that reach every branch: with and
// without normals and vertex colours, two-sided lighting, directional, attenuated point and spot
// lights, several materials, vertices behind the eye and across the guard band, at the eye and at
// a light, zero normals, vertex counts that are not a multiple of 8 over more than one block.
// And the stage keeps world positions and normals only for the draws that read them.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <memory>
#include <random>

#include "support/same_bytes.h"
#include "prism/raster/pipeline.h"

namespace prism::raster {
namespace {


/// The first index where two Vec3 arrays differ in their bits, or -1.
long firstDifference(const VertexBuffer::Array<Vec3>& a, const VertexBuffer::Array<Vec3>& b) {
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
        if (std::memcmp(&a[i], &b[i], sizeof(Vec3)) != 0) return long(i);
    return a.size() == b.size() ? -1 : long(std::min(a.size(), b.size()));
}

void expectSameBuffers(const VertexBuffer& lanes, const VertexBuffer& scalar, const std::string& what) {
    EXPECT_EQ(lanes.perCorner, scalar.perCorner) << what;
    EXPECT_TRUE(test::sameBytes(lanes.cx, scalar.cx)) << what;
    EXPECT_TRUE(test::sameBytes(lanes.cy, scalar.cy)) << what;
    EXPECT_TRUE(test::sameBytes(lanes.cz, scalar.cz)) << what;
    EXPECT_TRUE(test::sameBytes(lanes.cw, scalar.cw)) << what;
    EXPECT_TRUE(test::sameBytes(lanes.clipCodes, scalar.clipCodes)) << what;
    EXPECT_EQ(firstDifference(lanes.worldPosition, scalar.worldPosition), -1) << what;
    EXPECT_EQ(firstDifference(lanes.worldNormal, scalar.worldNormal), -1) << what;
    EXPECT_EQ(firstDifference(lanes.litFront, scalar.litFront), -1) << what;
    EXPECT_EQ(firstDifference(lanes.litBack, scalar.litBack), -1) << what;
}

/// 4096 + 29 vertices (two blocks of the stage, 5 left over after the last group of 8) in a box
/// around the camera's view: some behind the eye, some beyond the far plane, many outside the
/// guard band; lane-fixed corner cases (the eye, the point light, a zero normal, a non-unit one).
Mesh testMesh(bool normals, bool colors, const Vec3& eye, const Vec3& bulb) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f), c01(0.0f, 1.0f);
    Mesh m;
    const std::size_t n = 4096 + 29;
    for (std::size_t i = 0; i < n; ++i) {
        const float spread = (i % 3 == 0) ? 400.0f : 3.0f;  // every third far out (guard band)
        m.positions.push_back({u(rng) * spread, u(rng) * spread, u(rng) * 8.0f});
        if (normals) m.normals.push_back({u(rng), u(rng), u(rng)});
        if (colors) m.colors.push_back({c01(rng), c01(rng), c01(rng)});
    }
    m.positions[3] = eye;
    m.positions[4100] = eye;
    m.positions[10] = bulb;
    m.positions[4123] = bulb;
    if (normals) {
        m.normals[5] = {0, 0, 0};
        m.normals[4124] = {0, 0, 0};
        m.normals[6] = {0, 0, 7};
    }
    for (std::uint32_t t = 0; t + 2 < n; t += 3) m.indices.insert(m.indices.end(), {t, t + 1, t + 2});
    return m;
}

struct StageCase {
    bool normals = true, colors = false, twoSided = false, materials = false;
    ShadeMode shade = ShadeMode::Gouraud;
    bool wantNormal = false, wantDistance = false, wireframe = false;
};

Scene testScene(const StageCase& k, std::shared_ptr<const Mesh> mesh, const Vec3& bulbAt) {
    Scene s;
    s.camera.eye = {0.5f, 0.25f, 5};
    s.lightModel.twoSided = k.twoSided;
    Light sun, bulb, spot;
    sun.position = {1, 2, 3, 0};
    sun.specular = {0.5f, 0.4f, 0.3f};
    bulb.position = Vec4(bulbAt, 1);
    bulb.diffuse = {0.3f, 0.6f, 1};
    bulb.ambient = {0.05f, 0.05f, 0.1f};
    bulb.linearAttenuation = 0.2f;
    bulb.quadraticAttenuation = 0.1f;
    spot.position = {0, 0, 4, 1};
    spot.spotDirection = {0, 0, -1};
    spot.spotCutoff = 20;
    spot.spotExponent = 3.5f;
    s.lights = {sun, bulb, spot};
    Material mat;
    mat.specular = {0.7f, 0.6f, 0.5f};
    mat.emission = {0.01f, 0, 0.02f};
    mat.shininess = 30;
    s.materials = {mat};
    MeshInstance inst;
    if (k.materials) {
        auto m = std::make_shared<Mesh>(*mesh);
        Material other = mat;
        other.diffuse = {0.9f, 0.1f, 0.2f};
        other.shininess = 0;
        m->materials = {mat, other};
        for (std::size_t t = 0; t < m->triangleCount(); ++t) m->materialIds.push_back(std::int32_t(t % 2));
        mesh = m;
    }
    inst.mesh = mesh;
    // A model matrix with rotation, non-uniform scale and translation (a real normal matrix).
    inst.model = Mat4::rows({0.8f, -0.3f, 0.1f, 0.2f}, {0.35f, 0.9f, 0, -0.1f}, {0, 0.2f, 1.3f, 0.05f}, {0, 0, 0, 1});
    s.meshes = {inst};
    return s;
}

/// The stage on both paths for one case.
void compareCase(const StageCase& k, const std::string& what) {
    const Vec3 eye{0.5f, 0.25f, 5}, bulb{-1, 1, 1.5f};
    const auto mesh = std::make_shared<const Mesh>(testMesh(k.normals, k.colors, eye, bulb));
    const Scene s = testScene(k, mesh, bulb);
    RenderSettings rs;
    rs.width = 320;
    rs.height = 200;
    rs.shade = k.shade;
    rs.wantNormal = k.wantNormal;
    rs.wireframe = k.wireframe;
    const Mat4 vp = s.camera.projection(float(rs.width) / float(rs.height)) * s.camera.view();
    DrawContext lanes = makeDrawContext(s, s.meshes[0], rs, vp, k.wantDistance);
    ASSERT_TRUE(lanes.simdAssembly);
    DrawContext scalar = lanes;
    scalar.simdAssembly = false;
    ThreadPool pool(2);
    const VertexBuffer a = runVertexStage(lanes, pool), b = runVertexStage(scalar, pool);
    ASSERT_EQ(a.size(), mesh->positions.size()) << what;
    expectSameBuffers(a, b, what);
}

TEST(VertexLanes, EightLanesGiveTheScalarBits) {
    if (!simdAssemblyAvailable()) GTEST_SKIP() << "no AVX2 on this CPU";
    for (bool colors : {false, true})
        for (bool twoSided : {false, true}) {
            StageCase k;
            k.colors = colors;
            k.twoSided = twoSided;
            compareCase(k, "gouraud colors " + std::to_string(colors) + " two-sided " + std::to_string(twoSided));
        }
    StageCase k;
    k.normals = false;  // face normals: lit per corner, transformed in lanes
    compareCase(k, "no normals");
    k = {};
    k.materials = true;
    k.twoSided = true;
    compareCase(k, "two materials");
    for (ShadeMode shade : {ShadeMode::Phong, ShadeMode::Flat}) {
        k = {};
        k.shade = shade;
        k.colors = true;
        compareCase(k, "shade " + std::to_string(int(shade)));
    }
    k = {};
    k.wantNormal = true;
    k.wantDistance = true;
    compareCase(k, "gouraud with normal and distance AOVs");
}

/// The stage's values, checked against the definitions (independent of both paths): clip =
/// MVP p, the clip codes, lit = blinnPhong(M p, normalize(N n)), for a few vertices of each group.
TEST(VertexLanes, ValuesFollowTheDefinitions) {
    const Vec3 eye{0.5f, 0.25f, 5}, bulb{-1, 1, 1.5f};
    StageCase k;
    k.twoSided = true;
    k.colors = true;
    const auto mesh = std::make_shared<const Mesh>(testMesh(true, true, eye, bulb));
    const Scene s = testScene(k, mesh, bulb);
    RenderSettings rs;
    rs.width = 320;
    rs.height = 200;
    const Mat4 vp = s.camera.projection(1.6f) * s.camera.view();
    ThreadPool pool(1);
    for (bool simd : {false, true}) {
        rs.simd = simd;
        const DrawContext d = makeDrawContext(s, s.meshes[0], rs, vp, false);
        const VertexBuffer vb = runVertexStage(d, pool);
        const Mat4 mvp = vp * s.meshes[0].model;
        const Mat3 nm = normalMatrix(s.meshes[0].model);
        const Vec2 gb = guardBand(rs.width, rs.height);
        int outside = 0, guard = 0;
        for (std::size_t i = 0; i < vb.size(); i += (i < 20 ? 1 : 37)) {
            const Vec4 c = mvp * Vec4(mesh->positions[i], 1.0f);
            EXPECT_EQ(vb.cx[i], c.x);
            EXPECT_EQ(vb.cw[i], c.w);
            const unsigned code = outcode(c) | guardBandOutcode(c, gb.x, gb.y) << VertexBuffer::kGuardBandShift;
            EXPECT_EQ(vb.clipCodes[i], code) << i;
            outside += (code & 63) != 0;
            guard += (code >> VertexBuffer::kGuardBandShift) != 0;
            const Vec3 n = nm * mesh->normals[i];
            const Vec3 unit = length(n) > 0 ? n / length(n) : Vec3(0, 0, 0);
            SurfaceColors sc = SurfaceColors::of(s.materials[0]);
            sc.ambient = sc.diffuse = mesh->colors[i];
            const Vec3 wp = transformPoint(s.meshes[0].model, mesh->positions[i]);
            const Vec3 front = blinnPhong(wp, unit, eye, sc, s.lights, s.lightModel);
            const Vec3 back = blinnPhong(wp, -unit, eye, sc, s.lights, s.lightModel);
            EXPECT_EQ(std::memcmp(&vb.litFront[i], &front, sizeof front), 0) << i << " simd " << simd;
            EXPECT_EQ(std::memcmp(&vb.litBack[i], &back, sizeof back), 0) << i << " simd " << simd;
        }
        EXPECT_GT(outside, 10);  // the mesh reaches the outcode and guard-band branches
        EXPECT_GT(guard, 5);
    }
}

/// World positions and normals stay only for the draws that read them after the stage: not for
/// Gouraud without the normal or distance AOV (sphere1M's case), yes for Phong, for the AOVs,
/// for flat shading and wireframe lines (positions), and per-corner lighting drops them after use.
TEST(VertexLanes, KeepsWorldAttributesOnlyWhenRead) {
    const Vec3 eye{0.5f, 0.25f, 5}, bulb{-1, 1, 1.5f};
    const auto mesh = std::make_shared<const Mesh>(testMesh(true, false, eye, bulb));
    const auto bare = std::make_shared<const Mesh>(testMesh(false, false, eye, bulb));
    ThreadPool pool(1);
    auto stage = [&](const StageCase& k) {
        const Scene s = testScene(k, k.normals ? mesh : bare, bulb);
        RenderSettings rs;
        rs.shade = k.shade;
        rs.wantNormal = k.wantNormal;
        rs.wireframe = k.wireframe;
        const Mat4 vp = s.camera.projection(1.0f) * s.camera.view();
        return runVertexStage(makeDrawContext(s, s.meshes[0], rs, vp, k.wantDistance), pool);
    };
    const std::size_t nv = mesh->positions.size();
    StageCase k;
    VertexBuffer vb = stage(k);
    EXPECT_TRUE(vb.worldPosition.empty() && vb.worldNormal.empty());
    EXPECT_EQ(vb.litFront.size(), nv);
    k.wantNormal = true;
    vb = stage(k);
    EXPECT_TRUE(vb.worldPosition.empty());
    EXPECT_EQ(vb.worldNormal.size(), nv);
    k = {};
    k.wantDistance = true;
    vb = stage(k);
    EXPECT_EQ(vb.worldPosition.size(), nv);
    EXPECT_TRUE(vb.worldNormal.empty());
    k = {};
    k.shade = ShadeMode::Phong;
    vb = stage(k);
    EXPECT_EQ(vb.worldPosition.size(), nv);
    EXPECT_EQ(vb.worldNormal.size(), nv);
    EXPECT_TRUE(vb.litFront.empty());
    k = {};
    k.shade = ShadeMode::Flat;
    EXPECT_EQ(stage(k).worldPosition.size(), nv);
    k = {};
    k.wireframe = true;
    EXPECT_EQ(stage(k).worldPosition.size(), nv);
    k = {};
    k.materials = true;  // per corner: lit from both, then both dropped
    vb = stage(k);
    EXPECT_TRUE(vb.perCorner);
    EXPECT_EQ(vb.litFront.size(), 3 * mesh->triangleCount());
    EXPECT_TRUE(vb.worldPosition.empty() && vb.worldNormal.empty());
    k = {};
    k.normals = false;
    vb = stage(k);
    EXPECT_TRUE(vb.perCorner);
    EXPECT_TRUE(vb.worldPosition.empty() && vb.worldNormal.empty());
}

}  // namespace
}  // namespace prism::raster
