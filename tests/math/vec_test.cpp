#include <gtest/gtest.h>

#include "prism/math/ray.h"
#include "prism/math/vec.h"

using namespace prism;

TEST(Vec, CrossIsRightHanded) {
    const Vec3d z = cross(Vec3d(1, 0, 0), Vec3d(0, 1, 0));
    EXPECT_EQ(z, Vec3d(0, 0, 1));
    EXPECT_EQ(cross(Vec3d(0, 1, 0), Vec3d(1, 0, 0)), Vec3d(0, 0, -1));
}

TEST(Vec, DotLengthNormalize) {
    const Vec3d v(3, 4, 12);
    EXPECT_DOUBLE_EQ(dot(v, v), 169);
    EXPECT_DOUBLE_EQ(length(v), 13);
    EXPECT_NEAR(length(normalize(v)), 1.0, 1e-15);
    EXPECT_DOUBLE_EQ(dot(Vec4d(1, 2, 3, 4), Vec4d(5, 6, 7, 8)), 70);
    EXPECT_EQ(reflect(Vec3d(1, -1, 0), Vec3d(0, 1, 0)), Vec3d(1, 1, 0));
    EXPECT_EQ(clamp01(Vec3d(-1, 0.5, 2)), Vec3d(0, 0.5, 1));
}

TEST(Aabb, ExtendAreaAxis) {
    Aabb b;
    EXPECT_TRUE(b.empty());
    EXPECT_EQ(b.surfaceArea(), 0.0f);
    b.extend(Vec3(0, 0, 0));
    b.extend(Vec3(1, 2, 3));
    EXPECT_FALSE(b.empty());
    EXPECT_FLOAT_EQ(b.surfaceArea(), 2 * (2 + 6 + 3));
    EXPECT_EQ(b.longestAxis(), 2);
    EXPECT_TRUE(b.contains(Vec3(0.5f, 1, 1)));
    EXPECT_FALSE(b.contains(Vec3(0.5f, 1, 4)));
    EXPECT_EQ(b.center(), Vec3(0.5f, 1, 1.5f));
}

TEST(Ray, At) {
    const Ray r{{1, 1, 1}, {0, 0, -2}};
    EXPECT_EQ(r.at(1.5f), Vec3(1, 1, -2));
}
