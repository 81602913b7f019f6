// MeshStats: counts and every kind of problem, on meshes broken on purpose.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/geometry/mesh_stats.h"
#include "prism/geometry/primitives.h"

using namespace prism;

TEST(MeshStats, CleanPrimitive) {
    const MeshStats s = stats(uvSphere(1, 8, 4));
    EXPECT_EQ(s.triangles, 48u);
    EXPECT_TRUE(s.hasNormals && s.hasUvs && !s.hasColors);
    EXPECT_EQ(s.degenerateTriangles, 0u);
    EXPECT_EQ(s.boundaryEdges, 0u);
    EXPECT_FLOAT_EQ(s.bounds.hi.y, 1.0f);
    EXPECT_FALSE(s.clean());  // the seam and pole duplicates are reported
    EXPECT_GT(s.duplicatePositions, 0u);
}

TEST(MeshStats, ProblemsAreCounted) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {std::nanf(""), 0, 0}, {2, 2, 2}, {0, 0, 0}};
    m.normals = {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    m.uvs = {{0, 0}};  // wrong length
    m.indices = {0, 1, 2, 0, 0, 1, 1, 2, 9, 5, 1, 2, 7};
    m.materialIds = {0, 3, 0, 0};
    const MeshStats s = stats(m);
    EXPECT_EQ(s.vertices, 6u);
    EXPECT_EQ(s.triangles, 4u);
    EXPECT_EQ(s.indexCountNotMultipleOf3, 1u);
    EXPECT_EQ(s.outOfRangeIndices, 1u);
    EXPECT_EQ(s.nonFinitePositions, 1u);
    EXPECT_EQ(s.zeroLengthNormals, 1u);
    EXPECT_EQ(s.badArraySizes, 1u);
    EXPECT_EQ(s.badMaterialIds, 1u);
    EXPECT_EQ(s.duplicatePositions, 1u);           // vertex 5 repeats vertex 0
    EXPECT_EQ(s.degenerateTriangles, 1u);          // (0,0,1); (1,2,9) is out of range
    EXPECT_EQ(s.unreferencedVertices, 2u);         // 3 and 4
    EXPECT_FALSE(s.clean());
}

TEST(MeshStats, EmptyMesh) {
    const MeshStats s = stats(Mesh{});
    EXPECT_EQ(s.vertices, 0u);
    EXPECT_TRUE(s.bounds.empty());
    EXPECT_TRUE(s.clean());
}
