// Tangent frames from texture coordinates (geometry/tangents.h): a triangle's dP/ds and dP/dt
// against hand-computed values, MikkTSpace's per-vertex sums, handedness under uv flips, and the
// split of vertices shared by mirrored uv halves.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/geometry/tangents.h"
#include "prism/util/error.h"

namespace prism {
namespace {

void expectNear(const Vec3& a, const Vec3& b, float tol = 1e-6f) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}

// p0 = 0, p1 = (2, 0, 0), p2 = (0, 3, 0) with uv (0, 0), (1, 0.5), (0, 1): A = 1 * 1 - 0.5 * 0 = 1,
// dP/ds = t2 d1 - t1 d2 = (2, 0, 0) - 0.5 (0, 3, 0) = (2, -1.5, 0), dP/dt = s1 d2 - s2 d1 = (0, 3, 0).
// (Check: p0 + 1 dP/ds + 0.5 dP/dt = (2, 0, 0) = p1.)
TEST(Tangents, TriangleAgainstHandComputed) {
    const TriangleTangent t = triangleTangent({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {0, 0}, {1, 0.5f}, {0, 1});
    expectNear(t.dpds, {2, -1.5f, 0});
    expectNear(t.dpdt, {0, 3, 0});
    expectNear(t.tangent, Vec3(2, -1.5f, 0) / 2.5f);
    expectNear(t.bitangent, {0, 1, 0});
    EXPECT_EQ(t.orientation, 1.0f);
    // The same triangle with s mirrored: dP/ds reverses, the orientation flips, dP/dt stays.
    const TriangleTangent m = triangleTangent({0, 0, 0}, {2, 0, 0}, {0, 3, 0}, {1, 0}, {0, 0.5f}, {1, 1});
    expectNear(m.dpds, {-2, 1.5f, 0});
    expectNear(m.dpdt, {0, 3, 0});
    EXPECT_EQ(m.orientation, -1.0f);
    // No uv area: no tangent.
    EXPECT_EQ(triangleTangent({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0}, {1, 1}, {2, 2}).orientation, 0.0f);
}

/// A unit quad in the z = 0 plane facing +z, uv = (x, y) mapped by `uv`.
Mesh quad(Vec2 (*uv)(Vec2)) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.normals.assign(4, {0, 0, 1});
    for (const Vec3& p : m.positions) m.uvs.push_back(uv({p.x, p.y}));
    m.indices = {0, 1, 2, 0, 2, 3};
    return m;
}

// Whatever way the uvs are flipped, the frame (T, w cross(n, T)) follows (+s, +t) on the
// surface: T along dP/ds, the bitangent along dP/dt (the handedness w absorbs the mirror).
TEST(Tangents, HandednessFollowsUvFlips) {
    struct Case {
        Vec2 (*uv)(Vec2);
        Vec3 ds, dt;  // the directions of +s and +t on the quad
        float w;
    };
    const Case cases[] = {
        {[](Vec2 p) { return p; }, {1, 0, 0}, {0, 1, 0}, 1},
        {[](Vec2 p) { return Vec2(1 - p.x, p.y); }, {-1, 0, 0}, {0, 1, 0}, -1},
        {[](Vec2 p) { return Vec2(p.x, 1 - p.y); }, {1, 0, 0}, {0, -1, 0}, -1},
        {[](Vec2 p) { return Vec2(1 - p.x, 1 - p.y); }, {-1, 0, 0}, {0, -1, 0}, 1},
        {[](Vec2 p) { return Vec2(p.y, p.x); }, {0, 1, 0}, {1, 0, 0}, -1},  // s and t swapped: a mirror
    };
    for (const Case& c : cases) {
        Mesh m = quad(c.uv);
        computeTangents(m);
        ASSERT_EQ(m.tangents.size(), 4u);
        for (const Vec4& t : m.tangents) {
            expectNear(t.xyz(), c.ds);
            EXPECT_EQ(t.w, c.w);
            expectNear(cross(Vec3(0, 0, 1), t.xyz()) * t.w, c.dt);
        }
    }
}

// MikkTSpace's per-vertex step: each triangle's unit dP/ds projected onto the vertex normal's
// plane, weighted by the corner angle there (between the projected edges), summed, normalized.
// Vertex 0 of a fan of two triangles with different dP/ds and corner angles 90 and 135 degrees,
// its normal tilted: the hand-computed sum.
TEST(Tangents, AngleWeightedSumOfProjectedTangents) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, -1, 0}};
    const Vec3 n0 = normalize(Vec3(0.3f, 0, 1));
    m.normals = {n0, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    // Triangle A (0, 1, 2): uv = (x, y), dP/ds = +x. Triangle B (0, 2, 3): uv = (y, -x), whose
    // dP/ds = (0, 1, 0)... solved: s = y, t = -x gives dP/ds = +y, dP/dt = -x, A = +1.
    m.uvs = {{0, 0}, {1, 0}, {0, 1}, {0, 0}};
    m.indices = {0, 1, 2};
    // B uses its own copies of the shared corners (uv differs there).
    m.positions.insert(m.positions.end(), {{0, 0, 0}, {0, 1, 0}, {-1, -1, 0}});
    m.normals.insert(m.normals.end(), {n0, {0, 0, 1}, {0, 0, 1}});
    m.uvs.insert(m.uvs.end(), {{0, 0}, {1, 0}, {-1, 1}});
    m.indices.insert(m.indices.end(), {4, 5, 6});
    // Weld A's vertex 0 and B's vertex 4 into one by pointing B at vertex 0 (same uv (0, 0)).
    m.indices[3] = 0;
    computeTangents(m);
    // By hand, with P(v) = v - n0 (n0 . v) normalized:
    auto proj = [&](Vec3 v) { return normalize(v - n0 * dot(n0, v)); };
    const float angleA = std::acos(dot(proj({1, 0, 0}), proj({0, 1, 0})));
    const float angleB = std::acos(dot(proj({0, 1, 0}), proj({-1, -1, 0})));
    const Vec3 want = normalize(proj({1, 0, 0}) * angleA + proj({0, 1, 0}) * angleB);
    expectNear(m.tangents[0].xyz(), want, 1e-5f);
    EXPECT_NEAR(dot(m.tangents[0].xyz(), n0), 0.0f, 1e-6f);  // orthogonal to the vertex normal
    EXPECT_EQ(m.tangents[0].w, 1.0f);
    EXPECT_GT(angleA, 1.0f);  // about 90 degrees against about 135: the weights differ
    EXPECT_GT(angleB, angleA);
}

// Two quads side by side whose uvs mirror about their shared edge (x = 1), sharing its two
// vertices: those are split, each copy with one handedness; the rest keep theirs.
TEST(Tangents, MirroredSeamSplitsSharedVertices) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 0, 0}, {2, 1, 0}};
    m.normals.assign(6, {0, 0, 1});
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}, {0, 1}};  // right quad: s = 2 - x
    m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
    computeTangents(m);
    ASSERT_EQ(m.positions.size(), 8u);  // vertices 1 and 2 copied
    ASSERT_EQ(m.tangents.size(), 8u);
    for (std::size_t t = 0; t < 4; ++t) {
        const bool right = t >= 2;
        for (int k = 0; k < 3; ++k) {
            const Vec4 tg = m.tangents[m.indices[3 * t + std::size_t(k)]];
            expectNear(tg.xyz(), right ? Vec3(-1, 0, 0) : Vec3(1, 0, 0));
            EXPECT_EQ(tg.w, right ? -1.0f : 1.0f);
        }
    }
    EXPECT_EQ(m.positions[6], m.positions[1]);
    EXPECT_EQ(m.uvs[7], m.uvs[2]);
}

TEST(Tangents, NeedsUvsAndNormals) {
    Mesh m = quad([](Vec2 p) { return p; });
    m.uvs.clear();
    EXPECT_THROW(computeTangents(m), Error);
    m = quad([](Vec2 p) { return p; });
    m.normals.clear();
    EXPECT_THROW(computeTangents(m), Error);
    // A vertex whose triangles have no uv area gets a unit tangent orthogonal to its normal.
    m = quad([](Vec2) { return Vec2(0.5f, 0.5f); });
    computeTangents(m);
    for (const Vec4& t : m.tangents) {
        EXPECT_NEAR(length(t.xyz()), 1.0f, 1e-6f);
        EXPECT_NEAR(t.z, 0.0f, 1e-6f);
    }
}

}  // namespace
}  // namespace prism
