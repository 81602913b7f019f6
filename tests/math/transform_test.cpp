#include <gtest/gtest.h>

#include "prism/math/transform.h"

using namespace prism;

TEST(Transform, Placeholder) { EXPECT_EQ(translate(Vec3(1, 2, 3))(0, 3), 1.0f); }
