// Built-in primitives: counts, unit outward normals, CCW winding seen from outside, texture
// coordinates (ranges, seams, poles, not mirrored), watertightness after welding.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "prism/geometry/mesh_stats.h"
#include "prism/geometry/normals.h"
#include "prism/geometry/primitives.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

/// Checks what every primitive promises. `outward(p)` is a direction that points out of the
/// surface at p (for the stored normal to agree with).
void checkCommon(const Mesh& m, const std::function<Vec3(const Vec3&)>& outward, float uvMax = 1) {
    const std::size_t n = m.positions.size();
    ASSERT_EQ(m.normals.size(), n);
    ASSERT_EQ(m.uvs.size(), n);
    ASSERT_EQ(m.indices.size() % 3, 0u);
    const MeshStats s = stats(m);
    EXPECT_EQ(s.outOfRangeIndices, 0u);
    EXPECT_EQ(s.degenerateTriangles, 0u);
    EXPECT_EQ(s.unreferencedVertices, 0u);
    EXPECT_EQ(s.nonManifoldEdges, 0u);
    for (std::size_t i = 0; i < n; ++i) {
        EXPECT_NEAR(length(m.normals[i]), 1.0f, 1e-5f);
        EXPECT_GT(dot(m.normals[i], outward(m.positions[i])), 0.0f) << "vertex " << i;
        EXPECT_GE(m.uvs[i].x, 0.0f);
        EXPECT_LE(m.uvs[i].x, uvMax);
        EXPECT_GE(m.uvs[i].y, 0.0f);
        EXPECT_LE(m.uvs[i].y, uvMax);
    }
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const std::uint32_t a = m.indices[3 * t], b = m.indices[3 * t + 1], c = m.indices[3 * t + 2];
        // CCW seen from outside: the winding's normal agrees with the stored ones and points out.
        const Vec3 fn = faceNormal(m.positions[a], m.positions[b], m.positions[c]);
        const Vec3 centroid = (m.positions[a] + m.positions[b] + m.positions[c]) / 3.0f;
        EXPECT_GT(dot(fn, outward(centroid)), 0.0f) << "triangle " << t;
        for (std::uint32_t v : {a, b, c}) EXPECT_GT(dot(fn, m.normals[v]), 0.0f) << "triangle " << t;
        // The texture is not mirrored: the uv triangle winds CCW too.
        EXPECT_GT(cross(m.uvs[b] - m.uvs[a], m.uvs[c] - m.uvs[a]), 0.0f) << "triangle " << t;
    }
}

/// Number of seam pairs: vertices at one position with s = 0 and s = 1.
int seamPairs(const Mesh& m) {
    int pairs = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        for (std::size_t j = 0; j < m.positions.size(); ++j)
            if (m.positions[i] == m.positions[j] && m.uvs[i].x == 0 && m.uvs[j].x == 1 &&
                m.normals[i] == m.normals[j])
                ++pairs;
    return pairs;
}

Vec3 radial(const Vec3& p) { return p; }

}  // namespace

TEST(Primitives, UvSphere) {
    const int S = 12, T = 7;
    const Mesh m = uvSphere(1.5f, S, T);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * S * (T - 1)));
    EXPECT_EQ(m.positions.size(), std::size_t(2 * S + (T - 1) * (S + 1)));
    checkCommon(m, radial);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_NEAR(length(m.positions[i]), 1.5f, 1e-5f);
        // Spherical mapping: t = 1 - phi / pi.
        const float phi = std::acos(std::clamp(m.positions[i].y / 1.5f, -1.0f, 1.0f));
        EXPECT_NEAR(m.uvs[i].y, 1 - phi / float(kPi), 1e-5f);
    }
    EXPECT_EQ(seamPairs(m), T - 1);
    EXPECT_EQ(stats(m).boundaryEdges, 0u);  // watertight once the seam and poles are welded
    // Poles: one vertex per slice, s at the slice's middle.
    for (int i = 0; i < S; ++i) {
        EXPECT_EQ(m.positions[i], (Vec3{0, 1.5f, 0}));
        EXPECT_FLOAT_EQ(m.uvs[i].x, (i + 0.5f) / S);
        EXPECT_FLOAT_EQ(m.uvs[i].y, 1.0f);
    }
    // The convention: s = 0.5 faces +z, s = 0.75 faces +x, the seam faces -z.
    const Mesh e = uvSphere(1, 4, 2);
    for (std::size_t i = 0; i < e.positions.size(); ++i) {
        const Vec3 p = e.positions[i];
        if (std::fabs(p.y) > 1e-6f) continue;
        if (p.z > 0.99f) { EXPECT_FLOAT_EQ(e.uvs[i].x, 0.5f); }
        if (p.x > 0.99f) { EXPECT_FLOAT_EQ(e.uvs[i].x, 0.75f); }
        if (p.z < -0.99f) { EXPECT_TRUE(e.uvs[i].x == 0 || e.uvs[i].x == 1); }
    }
}

TEST(Primitives, Cylinder) {
    const int S = 10;
    const float r = 0.5f, h = 3;
    const Mesh open = cylinder(r, h, S, false);
    EXPECT_EQ(open.triangleCount(), std::size_t(2 * S));
    checkCommon(open, [](const Vec3& p) { return Vec3{p.x, 0, p.z}; });
    EXPECT_EQ(seamPairs(open), 2);
    EXPECT_EQ(stats(open).boundaryEdges, std::size_t(2 * S));  // the two rims
    for (std::size_t i = 0; i < open.positions.size(); ++i)
        EXPECT_FLOAT_EQ(open.uvs[i].y, open.positions[i].y / h);  // t = y / height

    const Mesh closed = cylinder(r, h, S, true);
    EXPECT_EQ(closed.triangleCount(), std::size_t(4 * S));
    checkCommon(closed, [&](const Vec3& p) { return p - Vec3{0, h / 2, 0}; });
    EXPECT_EQ(stats(closed).boundaryEdges, 0u);
    const Aabb b = closed.bounds();
    EXPECT_FLOAT_EQ(b.lo.y, 0);
    EXPECT_FLOAT_EQ(b.hi.y, h);
}

TEST(Primitives, Cone) {
    const int S = 9;
    const float r = 1, h = 2;
    const Mesh m = cone(r, h, S, true);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * S));
    checkCommon(m, [&](const Vec3& p) { return p - Vec3{0, h / 3, 0}; });
    EXPECT_EQ(stats(m).boundaryEdges, 0u);
    EXPECT_EQ(seamPairs(m), 1);
    // The side normal is perpendicular to the slant line from the rim to the apex.
    for (std::size_t i = 0; i < std::size_t(S); ++i) {
        const Vec3 n = m.normals[i];
        const Vec3 rim = normalize(Vec3{n.x, 0, n.z}) * r;
        EXPECT_NEAR(dot(n, Vec3{0, h, 0} - rim), 0.0f, 1e-5f);
    }
    const Mesh open = cone(r, h, S, false);
    EXPECT_EQ(open.triangleCount(), std::size_t(S));
    EXPECT_EQ(stats(open).boundaryEdges, std::size_t(S));
}

TEST(Primitives, Plane) {
    const Mesh m = plane(2, 4, 3);
    EXPECT_EQ(m.triangleCount(), 18u);
    checkCommon(m, [](const Vec3&) { return Vec3{0, 1, 0}; }, 4);
    EXPECT_EQ(stats(m).boundaryEdges, 12u);
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        EXPECT_EQ(m.positions[i].y, 0.0f);
        EXPECT_NEAR(m.uvs[i].x, (m.positions[i].x + 2) / 4 * 4, 1e-5f);   // s along +x
        EXPECT_NEAR(m.uvs[i].y, (2 - m.positions[i].z) / 4 * 4, 1e-5f);   // t along -z
    }
    EXPECT_EQ(plane().triangleCount(), 2u);
}

TEST(Primitives, Cube) {
    const Mesh m = cube(0.5f);
    EXPECT_EQ(m.positions.size(), 24u);
    EXPECT_EQ(m.triangleCount(), 12u);
    checkCommon(m, radial);
    EXPECT_EQ(stats(m).boundaryEdges, 0u);
    EXPECT_EQ(stats(m).duplicatePositions, 16u);  // 24 vertices at 8 corners
    for (std::size_t i = 0; i < 24; ++i) {
        // Per-face normals: an axis, and the vertex lies on that face.
        const Vec3 n = m.normals[i];
        EXPECT_FLOAT_EQ(std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z), 1.0f);
        EXPECT_FLOAT_EQ(dot(m.positions[i], n), 0.5f);
    }
    // Side faces are upright: t grows with y.
    for (std::size_t i = 0; i < 24; ++i)
        if (m.normals[i].y == 0) { EXPECT_FLOAT_EQ(m.uvs[i].y, m.positions[i].y + 0.5f); }
}

TEST(Primitives, Torus) {
    const float R = 2, r = 0.5f;
    const int S = 16, Rg = 8;
    const Mesh m = torus(R, r, S, Rg);
    EXPECT_EQ(m.triangleCount(), std::size_t(2 * S * Rg));
    auto tubeOut = [&](const Vec3& p) {
        const Vec3 c = normalize(Vec3{p.x, 0, p.z}) * R;  // the tube's centre circle
        return p - c;
    };
    checkCommon(m, tubeOut);
    EXPECT_EQ(stats(m).boundaryEdges, 0u);
    for (std::size_t i = 0; i < m.positions.size(); ++i) EXPECT_NEAR(length(tubeOut(m.positions[i])), r, 1e-5f);
}

TEST(Primitives, BadParametersAreErrors) {
    EXPECT_THROW(uvSphere(1, 2, 8), Error);
    EXPECT_THROW(uvSphere(1, 8, 1), Error);
    EXPECT_THROW(uvSphere(-1, 8, 8), Error);
    EXPECT_THROW(cylinder(1, 0, 8), Error);
    EXPECT_THROW(cone(1, 1, 2), Error);
    EXPECT_THROW(plane(1, 1, 0), Error);
    EXPECT_THROW(cube(0), Error);
    EXPECT_THROW(torus(1, std::nanf(""), 8, 8), Error);
}
