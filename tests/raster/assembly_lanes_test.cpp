// Assembly's vector pre-pass, with the records it builds for the triangles it keeps, gives the
// chunk the scalar path gives: the same TriangleSetup fields (bit for bit), varyings, submission
// order, lines and RasterStats counts, over triangles that reach every branch of both.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "prism/raster/pipeline.h"

namespace prism::raster {
namespace {

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

void expectSameRecord(const TriangleSetup& a, const TriangleSetup& b, const std::string& where) {
    EXPECT_EQ(a.c, b.c) << where;
    EXPECT_EQ(a.a, b.a) << where;
    EXPECT_EQ(a.b, b.b) << where;
    EXPECT_EQ(a.minX, b.minX) << where;
    EXPECT_EQ(a.minY, b.minY) << where;
    EXPECT_EQ(a.maxX, b.maxX) << where;
    EXPECT_EQ(a.maxY, b.maxY) << where;
    EXPECT_EQ(bits(a.invArea2), bits(b.invArea2)) << where;
    EXPECT_EQ(bits(a.xRef), bits(b.xRef)) << where;
    EXPECT_EQ(bits(a.yRef), bits(b.yRef)) << where;
    EXPECT_EQ(bits(a.zRef), bits(b.zRef)) << where;
    EXPECT_EQ(bits(a.dzdx), bits(b.dzdx)) << where;
    EXPECT_EQ(bits(a.dzdy), bits(b.dzdy)) << where;
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(bits(a.invW[k]), bits(b.invW[k])) << where << " invW " << k;
    EXPECT_EQ(a.varyingOffset, b.varyingOffset) << where;
    EXPECT_EQ(a.triangle, b.triangle) << where;
    EXPECT_EQ(a.backFacing, b.backFacing) << where;
    EXPECT_EQ(a.flatColor, b.flatColor) << where;
}

void expectSameChunk(const SetupChunk& simd, const SetupChunk& scalar, const std::string& where) {
    ASSERT_EQ(simd.triangles.size(), scalar.triangles.size()) << where;
    for (std::size_t i = 0; i < simd.triangles.size(); ++i) {
        expectSameRecord(simd.triangles[i], scalar.triangles[i], where + " record " + std::to_string(i));
        if (::testing::Test::HasFailure()) return;  // one record's report is enough
    }
    EXPECT_EQ(simd.order, scalar.order) << where;
    ASSERT_EQ(simd.varyings.size(), scalar.varyings.size()) << where;
    EXPECT_EQ(0, std::memcmp(simd.varyings.data(), scalar.varyings.data(), simd.varyings.size() * sizeof(float)))
        << where;
    EXPECT_EQ(simd.lines.size(), scalar.lines.size()) << where;
    const RasterStats &a = simd.stats, &b = scalar.stats;
    EXPECT_EQ(a.trianglesIn, b.trianglesIn) << where;
    EXPECT_EQ(a.trianglesCulled, b.trianglesCulled) << where;
    EXPECT_EQ(a.trianglesOutside, b.trianglesOutside) << where;
    EXPECT_EQ(a.trianglesClipped, b.trianglesClipped) << where;
    EXPECT_EQ(a.trianglesSetUp, b.trianglesSetUp) << where;
    EXPECT_EQ(a.linesSetUp, b.linesSetUp) << where;
}

constexpr int kWidth = 128, kHeight = 64;

/// Triangles given in window pixels, drawn with an identity view-projection (clip = NDC, w = 1):
/// sub-pixel and small ones, ones with vertices and edges exactly on pixel centres (the fill
/// rule's ties), slivers that snapping flattens or turns over, larger ones, ones off the
/// viewport inside the guard band and ones beyond it (clipped); both windings, shuffled.
std::shared_ptr<Mesh> pixelMesh() {
    auto m = std::make_shared<Mesh>();
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    auto ndc = [](float px, float py, float z) {
        return Vec3(px * (2.0f / kWidth) - 1.0f, py * (2.0f / kHeight) - 1.0f, z);
    };
    std::vector<std::array<Vec2, 3>> tris;
    auto around = [&](float cx, float cy, float size) {
        std::array<Vec2, 3> t;
        for (Vec2& p : t) p = {cx + (u(rng) - 0.5f) * size, cy + (u(rng) - 0.5f) * size};
        tris.push_back(t);
    };
    for (int i = 0; i < 600; ++i) around(u(rng) * (kWidth + 8) - 4, u(rng) * (kHeight + 8) - 4, 0.05f + 1.5f * u(rng));
    for (int i = 0; i < 300; ++i) around(u(rng) * kWidth, u(rng) * kHeight, 1.0f + 4.0f * u(rng));
    for (int i = 0; i < 100; ++i) around(u(rng) * kWidth, u(rng) * kHeight, 10.0f + 40.0f * u(rng));
    for (int i = 0; i < 300; ++i) {
        // Vertices on pixel centres: edges through centres, horizontal and vertical edges.
        auto centre = [&](float range) { return std::floor(u(rng) * range) + 0.5f; };
        const float x = centre(kWidth), y = centre(kHeight);
        const float dx = std::floor(u(rng) * 4.0f) - 1.0f, dy = std::floor(u(rng) * 4.0f) - 1.0f;
        tris.push_back({Vec2(x, y), Vec2(x + dx + 1.0f, y), Vec2(x + (i % 3 == 0 ? 0.0f : dx), y + dy + 1.0f)});
    }
    for (int i = 0; i < 300; ++i) {
        // Slivers: a third vertex within a few 1/256 px of the line through the other two.
        const Vec2 a{u(rng) * kWidth, u(rng) * kHeight};
        const Vec2 b{a.x + (u(rng) - 0.5f) * 12.0f, a.y + (u(rng) - 0.5f) * 12.0f};
        const float t = u(rng), off = (u(rng) - 0.5f) * (4.0f / 256.0f);
        const Vec2 d = b - a;
        tris.push_back({a, b, Vec2(a.x + d.x * t - d.y * off, a.y + d.y * t + d.x * off)});
    }
    for (int i = 0; i < 150; ++i) around(-200.0f - 3000.0f * u(rng), u(rng) * kHeight, 1.0f + 30.0f * u(rng));
    for (int i = 0; i < 150; ++i) around(u(rng) * kWidth, kHeight + 100.0f + 3000.0f * u(rng), 1.0f + 30.0f * u(rng));
    for (int i = 0; i < 60; ++i) around(u(rng) * kWidth, u(rng) * kHeight, 20000.0f + 20000.0f * u(rng));
    for (int i = 0; i < 200; ++i) {
        // Large triangles (bounds of 60 to 200 px) of which only a tip reaches into a corner of
        // the viewport, over a few pixel centres.
        const float ox = i % 2 ? float(kWidth) : 0.0f, sx = i % 2 ? -1.0f : 1.0f;  // sx, sy: inwards
        const float oy = i % 4 < 2 ? 0.0f : float(kHeight), sy = i % 4 < 2 ? 1.0f : -1.0f;
        const float far = 60.0f + 140.0f * u(rng);
        tris.push_back({Vec2(ox + sx * 2.5f * u(rng), oy + sy * 2.5f * u(rng)),
                        Vec2(ox - sx * far, oy + sy * (0.5f + 2.0f * u(rng))),
                        Vec2(ox - sx * (0.5f + far * u(rng)), oy - sy * far)});
    }
    std::shuffle(tris.begin(), tris.end(), rng);
    for (const auto& t : tris) {
        const bool flip = u(rng) < 0.5f;
        for (int k = 0; k < 3; ++k) {
            const Vec2& p = t[std::size_t(flip ? (3 - k) % 3 : k)];
            m->indices.push_back(std::uint32_t(m->positions.size()));
            m->positions.push_back(ndc(p.x, p.y, u(rng) * 1.8f - 0.9f));
            m->normals.push_back(normalize(Vec3(u(rng) - 0.5f, u(rng) - 0.5f, 1.0f)));
            m->uvs.push_back({u(rng), u(rng)});
        }
    }
    return m;
}

/// World-space triangles around a perspective camera: far away (sub-pixel), in view, behind
/// the eye, through the near plane, with a vertex at the eye, and non-finite ones. No normals
/// (face normals, per-corner lighting).
std::shared_ptr<Mesh> worldMesh(const Vec3& eye) {
    auto m = std::make_shared<Mesh>();
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    auto add = [&](const Vec3& c, float size, int kind) {
        for (int k = 0; k < 3; ++k) {
            Vec3 p = c + Vec3(u(rng), u(rng), u(rng)) * size;
            if (kind == 1 && k == 1) p = eye;
            if (kind == 2 && k == 2) p.x = std::numeric_limits<float>::quiet_NaN();
            if (kind == 3 && k == 0) p.y = std::numeric_limits<float>::infinity();
            m->indices.push_back(std::uint32_t(m->positions.size()));
            m->positions.push_back(p);
        }
    };
    for (int i = 0; i < 800; ++i) add(Vec3(u(rng) * 3.0f, u(rng) * 2.0f, -40.0f + u(rng) * 5.0f), 0.08f, 0);
    for (int i = 0; i < 500; ++i) add(Vec3(u(rng) * 1.5f, u(rng), u(rng)), 0.2f, 0);
    for (int i = 0; i < 200; ++i) add(eye + Vec3(u(rng) * 2.0f, u(rng) * 2.0f, 1.0f + std::abs(u(rng))), 0.5f, 0);
    for (int i = 0; i < 200; ++i) add(eye + Vec3(u(rng) * 0.5f, u(rng) * 0.5f, -0.5f), 0.6f, 0);
    for (int i = 0; i < 8; ++i) add(eye + Vec3(0, 0, -1.0f), 0.5f, 1 + i % 3);
    // Shuffle whole triangles so every group of 8 mixes the kinds.
    std::vector<std::size_t> perm(m->indices.size() / 3);
    for (std::size_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Vec3> positions;
    for (std::size_t t : perm)
        for (int k = 0; k < 3; ++k) positions.push_back(m->positions[3 * t + std::size_t(k)]);
    m->positions = positions;
    return m;
}

struct Case {
    std::shared_ptr<Mesh> mesh;
    Mat4 viewProjection;
    const char* name;
};

TEST(AssemblyLanes, KeptTrianglesGiveTheScalarPathsRecords) {
    if (!simdAssemblyAvailable()) GTEST_SKIP() << "no AVX2: the scalar path only";
    Scene scene;
    Light light;
    light.position = {1, 2, 3, 0};
    scene.lights = {light};
    scene.camera.eye = {0.2f, 0.3f, 4.0f};
    scene.camera.near = 0.5f;
    const Case cases[2] = {
        {pixelMesh(), Mat4(), "pixels"},
        {worldMesh(scene.camera.eye),
         scene.camera.projection(float(kWidth) / float(kHeight)) * scene.camera.view(), "world"},
    };
    const Mat4 vpm = viewport(float(kWidth), float(kHeight));
    ThreadPool pool(1);
    std::uint64_t backRecords = 0, records = 0;
    for (const Case& c : cases) {
        MeshInstance inst;
        inst.mesh = c.mesh;
        const std::size_t n = c.mesh->triangleCount();
        for (int samples : {1, 4})
            for (CullMode cull : {CullMode::Back, CullMode::Front, CullMode::None})
                for (ShadeMode shade : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
                    RenderSettings rs;
                    rs.width = kWidth;
                    rs.height = kHeight;
                    rs.samples = samples;
                    rs.cull = cull;
                    rs.shade = shade;
                    DrawContext draw = makeDrawContext(scene, inst, rs, c.viewProjection, true);
                    const VertexBuffer vb = runVertexStage(draw, pool);
                    // The whole mesh, and a range that starts and ends off the groups of 8.
                    for (const auto& [begin, end] : {std::pair<std::size_t, std::size_t>{0, n}, {5, n - 3}}) {
                        SetupChunk chunk[2];
                        for (int simd = 0; simd < 2; ++simd) {
                            draw.simdAssembly = simd == 1;
                            chunk[simd].draw = &draw;
                            chunk[simd].vertices = &vb;
                            assembleChunk(chunk[simd], begin, end, vpm, kWidth, kHeight);
                        }
                        const std::string where = std::string(c.name) + " samples " + std::to_string(samples) +
                                                  " cull " + std::to_string(int(cull)) + " shade " +
                                                  std::to_string(int(shade)) + " from " + std::to_string(begin);
                        expectSameChunk(chunk[1], chunk[0], where);
                        if (HasFailure()) return;
                        const RasterStats& s = chunk[0].stats;
                        // The triangles reach every branch: outside, culled (or zero area),
                        // clipped, set up but covering no centre, kept.
                        EXPECT_GT(s.trianglesOutside, 100u) << where;
                        if (cull != CullMode::None) {
                            EXPECT_GT(s.trianglesCulled, 500u) << where;
                        }
                        EXPECT_GT(s.trianglesClipped, 10u) << where;
                        EXPECT_GT(chunk[0].triangles.size(), 200u) << where;
                        if (samples == 1) {
                            EXPECT_GT(s.trianglesSetUp, chunk[0].triangles.size() + 50) << where;
                        }
                        records += chunk[0].triangles.size();
                        for (const TriangleSetup& t : chunk[0].triangles) backRecords += t.backFacing;
                    }
                }
    }
    // Back faces (set up in the swapped vertex order) among the records.
    EXPECT_GT(backRecords, records / 5);
}

}  // namespace
}  // namespace prism::raster
