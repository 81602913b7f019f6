// Vertex normals against hand-computed values, the sphere's radial normals, seam welding,
// degenerate input, and the --fit transform.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/geometry/normals.h"
#include "prism/geometry/primitives.h"

using namespace prism;

namespace {

void expectNear(const Vec3& a, const Vec3& b, float eps = 1e-6f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

/// The unit cube [0,1]^3 with 8 shared vertices; each face a quad (a, b, c, d) split along
/// its diagonal a-c into (a, b, c) and (a, c, d).
Mesh cube8() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
    const std::uint32_t quads[6][4] = {
        {0, 3, 2, 1},  // -z, diagonal 0-2
        {4, 5, 6, 7},  // +z, diagonal 4-6
        {0, 4, 7, 3},  // -x, diagonal 0-7
        {1, 2, 6, 5},  // +x, diagonal 1-6
        {0, 1, 5, 4},  // -y, diagonal 0-5
        {3, 7, 6, 2},  // +y, diagonal 3-6
    };
    for (const auto& q : quads) m.indices.insert(m.indices.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
    return m;
}

}  // namespace

TEST(Normals, FaceNormal) {
    expectNear(faceNormal({0, 0, 0}, {2, 0, 0}, {0, 3, 0}), {0, 0, 1});
    expectNear(faceNormal({0, 0, 0}, {0, 3, 0}, {2, 0, 0}), {0, 0, -1});
    EXPECT_EQ(faceNormal({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), (Vec3{0, 0, 0}));
}

// Area weighting on the 8-vertex cube, by hand. Each face has area A = 1, split into two
// triangles of area 1/2. A corner on a face's diagonal belongs to both triangles (weight 1);
// a corner off the diagonal to one (weight 1/2). So:
//   corner 0 (0,0,0): on the diagonals of -z, -x, -y      -> (-1,-1,-1)/sqrt(3)
//   corner 6 (1,1,1): on the diagonals of +z, +x, +y      -> ( 1, 1, 1)/sqrt(3)
//   corner 1 (1,0,0): +x 1, -y 1/2, -z 1/2                -> ( 2,-1,-1)/sqrt(6)
//   corner 2 (1,1,0): -z 1, +x 1/2, +y 1/2                -> ( 1, 1,-2)/sqrt(6)
//   corner 3 (0,1,0): +y 1, -x 1/2, -z 1/2                -> (-1, 2,-1)/sqrt(6)
//   corner 4 (0,0,1): +z 1, -x 1/2, -y 1/2                -> (-1,-1, 2)/sqrt(6)
//   corner 5 (1,0,1): -y 1, +x 1/2, +z 1/2                -> ( 1,-2, 1)/sqrt(6)
//   corner 7 (0,1,1): -x 1, +y 1/2, +z 1/2                -> (-2, 1, 1)/sqrt(6)
TEST(Normals, CubeAreaWeightedByHand) {
    Mesh m = cube8();
    computeVertexNormals(m, NormalWeighting::Area);
    ASSERT_EQ(m.normals.size(), 8u);
    const float r3 = 1 / std::sqrt(3.0f), r6 = 1 / std::sqrt(6.0f);
    expectNear(m.normals[0], Vec3{-1, -1, -1} * r3);
    expectNear(m.normals[6], Vec3{1, 1, 1} * r3);
    expectNear(m.normals[1], Vec3{2, -1, -1} * r6);
    expectNear(m.normals[2], Vec3{1, 1, -2} * r6);
    expectNear(m.normals[3], Vec3{-1, 2, -1} * r6);
    expectNear(m.normals[4], Vec3{-1, -1, 2} * r6);
    expectNear(m.normals[5], Vec3{1, -2, 1} * r6);
    expectNear(m.normals[7], Vec3{-2, 1, 1} * r6);
}

// Angle weighting: at every corner each face contributes a right angle (one 90-degree corner, or
// two 45-degree ones on the diagonal), so all corners point along the diagonal, however the
// faces are split.
TEST(Normals, CubeAngleWeightedIsTriangulationIndependent) {
    Mesh m = cube8();
    computeVertexNormals(m, NormalWeighting::Angle);
    const float r3 = 1 / std::sqrt(3.0f);
    for (std::size_t i = 0; i < 8; ++i) {
        const Vec3 p = m.positions[i];
        expectNear(m.normals[i], Vec3{2 * p.x - 1, 2 * p.y - 1, 2 * p.z - 1} * r3);
    }
}

TEST(Normals, SphereNormalsAreRadial) {
    for (NormalWeighting w : {NormalWeighting::Area, NormalWeighting::Angle}) {
        Mesh m = uvSphere(2.0f, 48, 24);
        m.normals.clear();
        computeVertexNormals(m, w);
        float worst = 1;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            EXPECT_NEAR(length(m.normals[i]), 1.0f, 1e-5f);
            worst = std::min(worst, dot(m.normals[i], normalize(m.positions[i])));
        }
        EXPECT_GT(worst, 0.9995f);  // within ~1.8 degrees everywhere, poles and seam included
    }
}

TEST(Normals, SeamVerticesWeldByPosition) {
    // The sphere duplicates its seam (s = 0 and s = 1 at one position). Welded, both copies get
    // the same normal; without welding each sees only the faces on its side.
    Mesh m = uvSphere(1.0f, 16, 8);
    computeVertexNormals(m, NormalWeighting::Area, true);
    Mesh apart = m;
    computeVertexNormals(apart, NormalWeighting::Area, false);
    int pairs = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        for (std::size_t j = i + 1; j < m.positions.size(); ++j)
            if (m.positions[i] == m.positions[j] && m.uvs[i].x == 0 && m.uvs[j].x == 1) {
                ++pairs;
                EXPECT_EQ(m.normals[i], m.normals[j]);
                EXPECT_LT(dot(apart.normals[i], apart.normals[j]), 0.99f);
            }
    EXPECT_EQ(pairs, 7);  // one per inner ring
}

TEST(Normals, ZeroAreaFacesContributeNothing) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 2, 2}, {5, 5, 5}};
    m.indices = {0, 1, 2,   // a real triangle facing +z
                 0, 3, 4,   // collinear: zero area (0, 3, 4 on the line x = y = z)
                 1, 1, 2};  // a repeated index
    computeVertexNormals(m);
    expectNear(m.normals[0], {0, 0, 1});
    expectNear(m.normals[1], {0, 0, 1});
    // Vertices only on degenerate faces: the fallback, never NaN.
    expectNear(m.normals[3], {0, 0, 1});
    expectNear(m.normals[4], {0, 0, 1});
}

TEST(Normals, CancellingFacesFallBackToAnAdjacentFace) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {7, 7, 7}};
    m.indices = {0, 2, 1, 0, 1, 2};  // the same triangle both ways: the sum is zero
    computeVertexNormals(m);
    for (int i = 0; i < 3; ++i) {
        EXPECT_TRUE(isFinite(m.normals[i]));
        EXPECT_NEAR(std::fabs(m.normals[i].z), 1.0f, 1e-6f);  // one of the two faces' normals
    }
    expectNear(m.normals[3], {0, 0, 1});  // unreferenced
}

TEST(Normals, AreaAndAngleDiffer) {
    // A vertex shared by a large triangle in the xy plane and a small one in the xz plane.
    Mesh m;
    m.positions = {{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {0, 0, -1}};
    m.indices = {0, 1, 2, 0, 3, 1};
    // Face normals: +z (area 50), (0,1,0)... cross((0,0,-1),(10,0,0)) = (0,-10,0) -> -y (area 5).
    computeVertexNormals(m, NormalWeighting::Area);
    expectNear(m.normals[0], normalize(Vec3{0, -5, 50}));
    computeVertexNormals(m, NormalWeighting::Angle);
    expectNear(m.normals[0], normalize(Vec3{0, -1, 1}));  // both right angles at vertex 0
}

TEST(Normals, EmptyMesh) {
    Mesh m;
    computeVertexNormals(m);
    EXPECT_TRUE(m.normals.empty());
}

TEST(Fit, CentresAndScalesLargestExtentToTwo) {
    Aabb b;
    b.extend(Vec3{1, 2, 3});
    b.extend(Vec3{3, 6, 4});
    const Mat4 f = fitTransform(b);
    expectNear(transformPoint(f, b.lo), {-0.5f, -1, -0.25f});
    expectNear(transformPoint(f, b.hi), {0.5f, 1, 0.25f});
    expectNear(transformPoint(f, b.center()), {0, 0, 0});
    // A single point is only moved to the origin; an empty box gives the identity.
    Aabb p;
    p.extend(Vec3{5, 5, 5});
    expectNear(transformPoint(fitTransform(p), Vec3{5, 5, 6}), {0, 0, 1});
    EXPECT_EQ(fitTransform(Aabb{}), Mat4{});
}
