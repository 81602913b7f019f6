// The numbers `prism explain ray` prints come from these library functions.
#include <gtest/gtest.h>

#include <limits>

#include "prism/raycast/explain.h"

using namespace prism;

namespace {
Ray makeRay(Vec3 o, Vec3 d) {
    Ray r;
    r.origin = o;
    r.dir = d;
    return r;
}
}  // namespace

TEST(ExplainRay, SphereFromTheIssue) {
    // prism explain ray --origin 0,0,5 --dir 0,0,-1 --sphere 0,0,0,1
    const SphereExplanation e = explainSphere(makeRay({0, 0, 5}, {0, 0, -1}), {0, 0, 0}, 1);
    EXPECT_TRUE(e.validRay);
    EXPECT_DOUBLE_EQ(e.a, 1);
    EXPECT_DOUBLE_EQ(e.b, -10);
    EXPECT_DOUBLE_EQ(e.c, 24);
    EXPECT_DOUBLE_EQ(e.discriminant, 4);
    EXPECT_TRUE(e.realRoots);
    EXPECT_DOUBLE_EQ(e.t0, 4);
    EXPECT_DOUBLE_EQ(e.t1, 6);
    ASSERT_TRUE(e.hit);
    EXPECT_FLOAT_EQ(e.t, 4);
    EXPECT_FLOAT_EQ(e.point.z, 1);
    EXPECT_NE(e.reason.find("nearer root"), std::string::npos) << e.reason;
}

TEST(ExplainRay, SphereMissesSayWhy) {
    const SphereExplanation miss = explainSphere(makeRay({0, 3, 5}, {0, 0, -1}), {0, 0, 0}, 1);
    EXPECT_FALSE(miss.hit);
    EXPECT_LT(miss.discriminant, 0);
    EXPECT_NE(miss.reason.find("negative"), std::string::npos) << miss.reason;
    const SphereExplanation behind = explainSphere(makeRay({0, 0, 5}, {0, 0, 1}), {0, 0, 0}, 1);
    EXPECT_FALSE(behind.hit);
    EXPECT_NE(behind.reason.find("behind"), std::string::npos) << behind.reason;
    const SphereExplanation inside = explainSphere(makeRay({0, 0, 0}, {0, 0, 1}), {0, 0, 0}, 1);
    EXPECT_TRUE(inside.hit);
    EXPECT_TRUE(inside.originInside);
    EXPECT_FLOAT_EQ(inside.t, 1);
    EXPECT_NE(inside.reason.find("farther root"), std::string::npos) << inside.reason;
    const SphereExplanation invalid = explainSphere(makeRay({0, 0, 5}, {0, 0, 0}), {0, 0, 0}, 1);
    EXPECT_FALSE(invalid.validRay);
    EXPECT_FALSE(invalid.hit);
}

TEST(ExplainRay, Plane) {
    const PlaneExplanation e = explainPlaneEquation(makeRay({0, 5, 0}, {0, -1, 0}), {0, 2, 0}, 2);  // y = 1
    EXPECT_DOUBLE_EQ(e.nDotD, -1);
    EXPECT_DOUBLE_EQ(e.nDotOriginOffset, -4);
    ASSERT_TRUE(e.hit);
    EXPECT_FLOAT_EQ(e.t, 4);
    EXPECT_FLOAT_EQ(e.point.y, 1);
    const PlaneExplanation parallel = explainPlane(makeRay({0, 5, 0}, {1, 0, 0}), {0, 1, 0}, {0, 1, 0});
    EXPECT_FALSE(parallel.hit);
    EXPECT_NE(parallel.reason.find("parallel"), std::string::npos) << parallel.reason;
    const PlaneExplanation behind = explainPlane(makeRay({0, 5, 0}, {0, 1, 0}), {0, 1, 0}, {0, 1, 0});
    EXPECT_FALSE(behind.hit);
    EXPECT_NE(behind.reason.find("behind"), std::string::npos) << behind.reason;
}

TEST(ExplainRay, Triangle) {
    const TriangleExplanation e = explainTriangle(makeRay({0.25f, 0.25f, 2}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_DOUBLE_EQ(e.det, 1);  // e1 . (d x e2) = (1,0,0) . ((0,0,-1) x (0,1,0)) = 1
    EXPECT_TRUE(e.frontFacing);
    EXPECT_DOUBLE_EQ(e.u, 0.25);
    EXPECT_DOUBLE_EQ(e.v, 0.25);
    EXPECT_TRUE(e.hit);
    EXPECT_TRUE(e.watertightHit);
    EXPECT_FLOAT_EQ(e.t, 2);
    const TriangleExplanation out = explainTriangle(makeRay({0.8f, 0.8f, 2}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_FALSE(out.hit);
    EXPECT_NE(out.reason.find("u + v > 1"), std::string::npos) << out.reason;
    const TriangleExplanation parallel = explainTriangle(makeRay({0.2f, 0.2f, 0}, {1, 0, 0}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_FALSE(parallel.hit);
    EXPECT_EQ(parallel.det, 0);
    const TriangleExplanation back = explainTriangle(makeRay({0.25f, 0.25f, -2}, {0, 0, 1}), {0, 0, 0}, {1, 0, 0}, {0, 1, 0});
    EXPECT_TRUE(back.hit);
    EXPECT_FALSE(back.frontFacing);
}
