// Generated texture coordinates: orientation, seams and poles.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "prism/scene/texturing.h"
#include "prism/shading/texcoords.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

/// A latitude-longitude unit sphere with ONE vertex per pole and no duplicated seam column
/// (the seam vertices are shared by the triangles on both sides), counter-clockwise outside.
Mesh sharedSeamSphere(int slices, int stacks) {
    Mesh m;
    m.positions.push_back({0, 1, 0});  // north pole, vertex 0
    for (int i = 1; i < stacks; ++i) {
        const float phi = float(kPi) * float(i) / float(stacks);
        for (int j = 0; j < slices; ++j) {
            const float theta = float(2 * kPi) * float(j) / float(slices);
            m.positions.push_back({std::sin(phi) * std::sin(theta), std::cos(phi), std::sin(phi) * std::cos(theta)});
        }
    }
    m.positions.push_back({0, -1, 0});  // south pole
    const auto south = std::uint32_t(m.positions.size() - 1);
    auto ring = [&](int i, int j) { return std::uint32_t(1 + (i - 1) * slices + ((j % slices) + slices) % slices); };
    for (int j = 0; j < slices; ++j) {
        m.indices.insert(m.indices.end(), {0u, ring(1, j), ring(1, j + 1)});
        for (int i = 1; i + 1 < stacks; ++i) {
            m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
            m.indices.insert(m.indices.end(), {ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
        }
        m.indices.insert(m.indices.end(), {ring(stacks - 1, j), south, ring(stacks - 1, j + 1)});
    }
    for (const Vec3& p : m.positions) m.normals.push_back(normalize(p));
    return m;
}

/// A capped cylinder of radius 1 from y = 0 to y = 2, cap centres on the axis, seam shared.
Mesh sharedSeamCylinder(int slices) {
    Mesh m;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < slices; ++j) {
            const float theta = float(2 * kPi) * float(j) / float(slices);
            m.positions.push_back({std::sin(theta), 2.0f * float(k), std::cos(theta)});
        }
    m.positions.push_back({0, 0, 0});
    m.positions.push_back({0, 2, 0});
    const auto bottom = std::uint32_t(2 * slices), top = bottom + 1;
    auto v = [&](int k, int j) { return std::uint32_t(k * slices + (j % slices)); };
    for (int j = 0; j < slices; ++j) {
        m.indices.insert(m.indices.end(), {v(0, j), v(0, j + 1), v(1, j + 1)});
        m.indices.insert(m.indices.end(), {v(0, j), v(1, j + 1), v(1, j)});
        m.indices.insert(m.indices.end(), {bottom, v(0, j + 1), v(0, j)});
        m.indices.insert(m.indices.end(), {top, v(1, j), v(1, j + 1)});
    }
    return m;
}

float sRange(const Mesh& m, std::size_t tri) {
    float lo = 10, hi = -10;
    for (int c = 0; c < 3; ++c) {
        const float s = m.uvs[m.indices[tri * 3 + std::size_t(c)]].x;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
    }
    return hi - lo;
}

}  // namespace

TEST(TexCoords, SphericalOrientation) {
    // Seam at -z; s grows counter-clockwise seen from +y: -z (0) -> -x (1/4) -> +z (1/2) -> +x (3/4).
    EXPECT_NEAR(sphericalUV({0, 0, -1}).x, 0.0f, 1e-6);
    EXPECT_NEAR(sphericalUV({-1, 0, 0}).x, 0.25f, 1e-6);
    EXPECT_NEAR(sphericalUV({0, 0, 1}).x, 0.5f, 1e-6);
    EXPECT_NEAR(sphericalUV({1, 0, 0}).x, 0.75f, 1e-6);
    EXPECT_NEAR(sphericalUV({0, 1, 0}).y, 1.0f, 1e-6);   // north pole: t = 1
    EXPECT_NEAR(sphericalUV({0, -1, 0}).y, 0.0f, 1e-6);  // south pole: t = 0
    EXPECT_NEAR(sphericalUV({1, 0, 0}).y, 0.5f, 1e-6);
    // Seen from +z the texture is not mirrored: moving right (+x) increases s.
    EXPECT_GT(sphericalUV({0.1f, 0, 1}).x, sphericalUV({-0.1f, 0, 1}).x);
    // Another frame: centre moved, axis +z, seam +x.
    const UvFrame f{{1, 2, 3}, {0, 0, 2}, {1, 0, 0}};
    EXPECT_NEAR(sphericalUV({2, 2, 3}, f).x, 0.0f, 1e-6);
    EXPECT_NEAR(sphericalUV({1, 3, 3}, f).x, 0.25f, 1e-6);  // z x x = y
    EXPECT_NEAR(sphericalUV({1, 2, 4}, f).y, 1.0f, 1e-6);
}

TEST(TexCoords, CylindricalCoordinates) {
    EXPECT_NEAR(cylindricalUV({0, 1, 1}, {}, 2.0f).y, 0.5f, 1e-6);
    EXPECT_NEAR(cylindricalUV({0, 1, 1}, {}, 2.0f).x, 0.5f, 1e-6);
    EXPECT_THROW(cylindricalUV({0, 1, 1}, {{0, 0, 0}, {0, 0, 0}, {1, 0, 0}}), Error);
    EXPECT_THROW(cylindricalUV({0, 1, 1}, {{0, 0, 0}, {0, 1, 0}, {0, 3, 0}}), Error);
}

TEST(TexCoords, SphereSeamNoTriangleWrapsBack) {
    Mesh m = sharedSeamSphere(16, 8);
    const std::size_t before = m.positions.size();
    const std::size_t tris = m.triangleCount();
    generateSphericalUVs(m);
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    ASSERT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.triangleCount(), tris);
    EXPECT_GT(m.positions.size(), before);  // seam and pole duplicates
    float maxS = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        EXPECT_LE(sRange(m, t), 0.5f) << "triangle " << t;
        for (int c = 0; c < 3; ++c) maxS = std::max(maxS, m.uvs[m.indices[t * 3 + std::size_t(c)]].x);
    }
    EXPECT_NEAR(maxS, 1.0f, 1e-5);  // s runs on to 1 at the seam
    // Every non-pole corner's uv is the projection of its position (s modulo 1), and the
    // duplicates kept their position and normal.
    for (std::uint32_t i : m.indices) {
        const Vec3 p = m.positions[i];
        EXPECT_NEAR(length(m.normals[i] - normalize(p)), 0.0f, 1e-5);
        if (std::abs(p.y) > 0.999f) continue;
        const Vec2 uv = sphericalUV(p);
        EXPECT_NEAR(std::fmod(m.uvs[i].x, 1.0f), uv.x, 1e-5);
        EXPECT_NEAR(m.uvs[i].y, uv.y, 1e-5);
    }
}

TEST(TexCoords, SpherePolesGetTheirTrianglesMeanS) {
    Mesh m = sharedSeamSphere(16, 8);
    generateSphericalUVs(m);
    std::map<std::uint32_t, int> uses;
    for (std::uint32_t i : m.indices) ++uses[i];
    int poleCorners = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        for (int c = 0; c < 3; ++c) {
            const std::uint32_t i = m.indices[t * 3 + std::size_t(c)];
            if (std::abs(m.positions[i].y) < 0.999f) continue;
            ++poleCorners;
            EXPECT_EQ(uses[i], 1) << "a pole vertex is shared";
            const float a = m.uvs[m.indices[t * 3 + std::size_t((c + 1) % 3)]].x;
            const float b = m.uvs[m.indices[t * 3 + std::size_t((c + 2) % 3)]].x;
            EXPECT_NEAR(m.uvs[i].x, 0.5f * (a + b), 1e-6);
            EXPECT_NEAR(m.uvs[i].y, m.positions[i].y > 0 ? 1.0f : 0.0f, 1e-6);
        }
    }
    EXPECT_EQ(poleCorners, 32);  // 16 triangles in each fan
}

TEST(TexCoords, CylinderSeamAndCaps) {
    Mesh m = sharedSeamCylinder(12);
    generateCylindricalUVs(m);  // height fitted: t = y / 2
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (std::size_t t = 0; t < m.triangleCount(); ++t) EXPECT_LE(sRange(m, t), 0.5f) << t;
    for (std::uint32_t i : m.indices) EXPECT_NEAR(m.uvs[i].y, m.positions[i].y / 2.0f, 1e-6);
    // An explicit height and base.
    Mesh n = sharedSeamCylinder(12);
    generateCylindricalUVs(n, {{0, 1, 0}, {0, 1, 0}, {0, 0, -1}}, 4.0f);
    for (std::uint32_t i : n.indices) EXPECT_NEAR(n.uvs[i].y, (n.positions[i].y - 1.0f) / 4.0f, 1e-6);
}

TEST(TexCoords, SeamAwareDelta) {
    EXPECT_NEAR(seamAwareDelta({0.98f, 0.1f}).x, -0.02f, 1e-6);
    EXPECT_NEAR(seamAwareDelta({-0.97f, 0.1f}).x, 0.03f, 1e-6);
    EXPECT_NEAR(seamAwareDelta({0.01f, 0.1f}).x, 0.01f, 1e-6);
    EXPECT_EQ(seamAwareDelta({0.01f, 0.1f}).y, 0.1f);
}

// The course's spherical mapping (docs/ALGORITHMS.md section 9): theta = atan2(z, x),
// s = theta / 2pi, t = 1 - phi / pi; courseSphereFrame gives it exactly, and prism's default
// frame gives s = (0.75 - s_course) mod 1 with the same t.
TEST(SphericalUv, CourseFrameIsTheTextbookFormulaAndDefaultIsItsMirror) {
    const Vec3 c(0.5f, -1, 2);
    for (int i = 0; i < 200; ++i) {
        const float th = 0.37f * float(i), ph = 0.05f + 3.0f * float(i % 19) / 19.0f;
        const Vec3 d(std::sin(ph) * std::cos(th), std::cos(ph), std::sin(ph) * std::sin(th));
        const Vec3 p = c + d * 1.7f;
        double theta = std::atan2(double(d.z), double(d.x));
        if (theta < 0) theta += 2 * M_PI;
        const double sCourse = theta / (2 * M_PI), tCourse = 1 - std::acos(double(d.y)) / M_PI;
        const Vec2 course = sphericalUV(p, courseSphereFrame(c));
        EXPECT_NEAR(std::fmod(double(course.x) - sCourse + 1.5, 1.0) - 0.5, 0, 1e-5) << i;
        EXPECT_NEAR(course.y, tCourse, 1e-5) << i;
        UvFrame prismFrame;
        prismFrame.center = c;
        const Vec2 ours = sphericalUV(p, prismFrame);
        const double expected = std::fmod(0.75 - sCourse + 2.0, 1.0);
        EXPECT_NEAR(std::fmod(double(ours.x) - expected + 1.5, 1.0) - 0.5, 0, 1e-5) << i;
        EXPECT_NEAR(ours.y, course.y, 1e-6) << i;
    }
    // A mesh through the scene-level mapping gets the course's coordinates too.
    Mesh m;
    m.positions = {{1, 0, 0}, {0, 0, 1}, {-1, 0, 0}, {0, 0, -1}, {0.5f, 0.5f, 0.5f}, {0, 1, 0}, {0, -1, 0}};
    m.indices = {1, 2, 4};
    applyUvMapping(m, UvMapping::SphereCourse);  // about the box centre, the origin
    EXPECT_NEAR(m.uvs[m.indices[0]].x, 0.25, 1e-5);  // +z
    EXPECT_NEAR(m.uvs[m.indices[1]].x, 0.5, 1e-5);   // -x
}
