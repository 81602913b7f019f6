// OpenGL's fog factor (fog.h) against the formulas of the OpenGL 2.1 specification, section 3.10,
// written out here independently, and the checks on what GL refuses.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/shading/fog.h"
#include "prism/util/error.h"

namespace prism {
namespace {

TEST(Fog, FactorsAreTheSpecificationsFormulas) {
    Fog fog;
    fog.start = 2;
    fog.end = 10;
    fog.density = 0.15f;
    for (float c : {0.0f, 1.0f, 2.0f, 3.5f, 6.0f, 9.99f, 10.0f, 25.0f}) {
        fog.mode = FogMode::Linear;
        EXPECT_NEAR(fogFactor(fog, c), std::clamp((10.0 - c) / (10.0 - 2.0), 0.0, 1.0), 1e-6) << c;
        fog.mode = FogMode::Exp;
        EXPECT_NEAR(fogFactor(fog, c), std::exp(-0.15 * c), 1e-6) << c;
        fog.mode = FogMode::Exp2;
        EXPECT_NEAR(fogFactor(fog, c), std::exp(-(0.15 * c) * (0.15 * c)), 1e-6) << c;
        fog.mode = FogMode::Off;
        EXPECT_EQ(fogFactor(fog, c), 1.0f);
    }
    // start > end is allowed (fog thins with distance); the factor is still clamped.
    fog.mode = FogMode::Linear;
    fog.start = 10;
    fog.end = 2;
    EXPECT_NEAR(fogFactor(fog, 4), 0.25, 1e-6);
    EXPECT_EQ(fogFactor(fog, 0), 0.0f);
    EXPECT_EQ(fogFactor(fog, 20), 1.0f);
}

TEST(Fog, BlendsTowardsTheFogColour) {
    Fog fog;
    fog.mode = FogMode::Linear;
    fog.start = 0;
    fog.end = 4;
    fog.color = {0.5f, 0.6f, 1.0f};
    // c = 1: f = 3/4.
    const Vec3 c = applyFog(fog, Vec3{0.2f, 0.4f, 0.0f}, 1.0f);
    EXPECT_NEAR(c.x, 0.75 * 0.2 + 0.25 * 0.5, 1e-6);
    EXPECT_NEAR(c.y, 0.75 * 0.4 + 0.25 * 0.6, 1e-6);
    EXPECT_NEAR(c.z, 0.25 * 1.0, 1e-6);
    // The 8-bit form: decoded, fogged, rounded; alpha kept.
    const Rgba8 in = packRgba8(204, 102, 0, 77);
    const Rgba8 out = applyFog(fog, in, 1.0f);
    EXPECT_EQ(channel(out, 0), std::lround((0.75 * 204 / 255 + 0.25 * 0.5) * 255));
    EXPECT_EQ(channel(out, 1), std::lround((0.75 * 102 / 255 + 0.25 * 0.6) * 255));
    EXPECT_EQ(channel(out, 2), std::lround(0.25 * 255));
    EXPECT_EQ(channel(out, 3), 77);
    fog.mode = FogMode::Off;
    EXPECT_EQ(applyFog(fog, in, 100.0f), in);
}

TEST(Fog, NamesAndChecks) {
    EXPECT_EQ(fogModeFromName("linear"), FogMode::Linear);
    EXPECT_EQ(fogModeFromName("exp"), FogMode::Exp);
    EXPECT_EQ(fogModeFromName("exp2"), FogMode::Exp2);
    EXPECT_EQ(fogModeFromName("off"), FogMode::Off);
    EXPECT_FALSE(fogModeFromName("GL_LINEAR"));
    for (FogMode m : {FogMode::Off, FogMode::Linear, FogMode::Exp, FogMode::Exp2})
        EXPECT_EQ(fogModeFromName(fogModeName(m)), m);
    Fog fog;
    fog.mode = FogMode::Linear;
    fog.start = fog.end = 3;
    EXPECT_THROW(checkFog(fog), Error);
    fog.mode = FogMode::Exp;  // start == end matters only to linear fog
    EXPECT_NO_THROW(checkFog(fog));
    fog.density = -1;
    EXPECT_THROW(checkFog(fog), Error);
    fog.density = NAN;
    EXPECT_THROW(checkFog(fog), Error);
}

}  // namespace
}  // namespace prism
