// The transformation chain of `prism explain`, against hand-computed cases.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/math/chain.h"
#include "prism/scene/transform_expr.h"
#include "prism/util/error.h"

using namespace prism;

TEST(Chain, OriginLandsAtTheWindowCentre) {
    ChainSetup s;  // eye (0,0,5) looking at the origin, 640 x 480, fovy 45, near 0.1, far 100
    const PointChain c = traceChain({0, 0, 0}, s);
    EXPECT_DOUBLE_EQ(c.camera.z, -5);
    EXPECT_DOUBLE_EQ(c.clip.w, 5);
    EXPECT_NEAR(c.window.x, 320, 1e-9);
    EXPECT_NEAR(c.window.y, 240, 1e-9);
    // z_ndc = (f + n) / (f - n) - 2 f n / ((f - n) d) at distance d = 5.
    const double n = 0.1, f = 100, d = 5;
    const double zndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * d);
    EXPECT_NEAR(c.ndc.z, zndc, 1e-12);
    EXPECT_NEAR(c.window.z, (zndc + 1) / 2, 1e-12);
    EXPECT_EQ(c.pixelX, 320);
    EXPECT_EQ(c.pixelRowFromBottom, 240);
    EXPECT_EQ(c.pixelRowFromTop, 239);
    EXPECT_FALSE(c.clipped);
}

TEST(Chain, PointOnTheTopEdgeOfTheFrustum) {
    ChainSetup s;
    s.width = 100;
    s.height = 100;
    s.fovy = 90;  // tan(45) = 1: at distance 5 the top edge is y = 5
    const PointChain c = traceChain({0, 4.999, 0}, s);
    EXPECT_NEAR(c.ndc.y, 4.999 / 5, 1e-12);
    EXPECT_EQ(c.pixelRowFromBottom, 99);
    EXPECT_FALSE(c.clipped);
    const PointChain above = traceChain({0, 5.01, 0}, s);
    EXPECT_TRUE(above.clipped);
    ASSERT_EQ(above.clipReasons.size(), 1u);
    EXPECT_NE(above.clipReasons[0].find("top"), std::string::npos);
}

TEST(Chain, BehindTheCameraAndBeyondFarAreClippedWithReasons) {
    ChainSetup s;
    const PointChain behind = traceChain({0, 0, 10}, s);
    EXPECT_TRUE(behind.clipped);
    EXPECT_LT(behind.clip.w, 0);
    EXPECT_NE(behind.clipReasons[0].find("behind the camera"), std::string::npos);
    const PointChain far = traceChain({0, 0, -200}, s);
    EXPECT_TRUE(far.clipped);
    EXPECT_NE(far.clipReasons[0].find("far"), std::string::npos);
    const PointChain nearClip = traceChain({0, 0, 4.95}, s);  // 0.05 in front of the eye
    EXPECT_TRUE(nearClip.clipped);
    EXPECT_NE(nearClip.clipReasons[0].find("near"), std::string::npos);
}

TEST(Chain, ModelTransformAndOrthographic) {
    ChainSetup s;
    s.model = parseTransform("translate(1,0,0) rotate(90,0,1,0) scale(2)");
    s.orthoHalfHeight = 2;
    s.width = 200;
    s.height = 100;
    // (1,0,0) scaled to (2,0,0), rotated 90 deg about y to (0,0,-2), translated to (1,0,-2).
    const PointChain c = traceChain({1, 0, 0}, s);
    EXPECT_NEAR(c.world.x, 1, 1e-12);
    EXPECT_NEAR(c.world.y, 0, 1e-12);
    EXPECT_NEAR(c.world.z, -2, 1e-12);
    // Orthographic: right = 2 * aspect = 4, so x = 1 is a quarter of the way right of centre.
    EXPECT_NEAR(c.ndc.x, 0.25, 1e-12);
    EXPECT_NEAR(c.window.x, 125, 1e-9);
    EXPECT_DOUBLE_EQ(c.clip.w, 1);
}

TEST(TransformExpr, ReadsLeftToRightLikeOpenGLCalls) {
    const Mat4d m = parseTransform("translate(1,2,3) rotateZ(90) scale(2, 3, 4)");
    const Mat4d expected = translate(Vec3d(1, 2, 3)) * rotateZ(90.0) * scale(Vec3d(2, 3, 4));
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(m(r, c), expected(r, c), 1e-12);
    EXPECT_NO_THROW(parseTransform(""));
    EXPECT_NO_THROW(parseTransform("shear(1,0,0,0,0,0) matrix(1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1)"));
}

TEST(TransformExpr, ErrorsNameThePlace) {
    auto message = [](const std::string& text) {
        try {
            parseTransform(text);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("translate(1,2)").find("takes 3 numbers"), std::string::npos);
    EXPECT_NE(message("spin(3)").find("unknown transform 'spin'"), std::string::npos);
    EXPECT_NE(message("scale(1,").find("character"), std::string::npos);
    EXPECT_NE(message("rotate(30,0,0,0)").find("zero length"), std::string::npos);
    EXPECT_NE(message("scale(2) translate(1,x,3)").find("character 22"), std::string::npos) << message("scale(2) translate(1,x,3)");
}
