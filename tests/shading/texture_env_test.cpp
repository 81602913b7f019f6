// The texture environment: GL's texture functions, before and after lighting.
#include <gtest/gtest.h>

#include "prism/shading/texenv.h"

using namespace prism;

namespace {
void expectNear(const Vec3& a, const Vec3& b, float eps = 1e-6f) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}
}  // namespace

TEST(TextureEnv, GlTextureFunctions) {
    const Vec4 f{0.5f, 0.25f, 1.0f, 0.8f}, t{0.5f, 1.0f, 0.2f, 0.25f}, cc{1, 0, 0, 0};
    const Vec4 mod = texEnvCombine(f, t, TexEnv::Modulate);
    expectNear(mod.xyz(), {0.25f, 0.25f, 0.2f});
    EXPECT_FLOAT_EQ(mod.w, 0.2f);
    EXPECT_EQ(texEnvCombine(f, t, TexEnv::Replace), t);
    const Vec4 decal = texEnvCombine(f, t, TexEnv::Decal);
    expectNear(decal.xyz(), {0.5f * 0.75f + 0.5f * 0.25f, 0.25f * 0.75f + 0.25f, 0.75f + 0.05f});
    EXPECT_FLOAT_EQ(decal.w, 0.8f);
    const Vec4 blend = texEnvCombine(f, t, TexEnv::Blend, cc);
    expectNear(blend.xyz(), {0.5f * 0.5f + 0.5f, 0.0f, 0.8f});
    const Vec4 add = texEnvCombine(f, t, TexEnv::Add);
    expectNear(add.xyz(), {1.0f, 1.0f, 1.0f});
    EXPECT_FLOAT_EQ(add.w, 0.2f);
}

TEST(TextureEnv, AfterLightingModulatesTheLitColour) {
    expectNear(applyTextureToLitColor({0.8f, 0.6f, 0.4f}, {0.5f, 0.5f, 1.0f, 1.0f}, TexEnv::Modulate), {0.4f, 0.3f, 0.4f});
    expectNear(applyTextureToLitColor({0.8f, 0.6f, 0.4f}, {0.1f, 0.2f, 0.3f, 1.0f}, TexEnv::Replace), {0.1f, 0.2f, 0.3f});
    // An opaque decal replaces; a transparent one shows the lit colour.
    expectNear(applyTextureToLitColor({0.8f, 0.6f, 0.4f}, {0.1f, 0.2f, 0.3f, 0.0f}, TexEnv::Decal), {0.8f, 0.6f, 0.4f});
}

TEST(TextureEnv, BeforeLightingTouchesOnlyAmbientAndDiffuse) {
    Material m;
    m.ambient = {0.2f, 0.4f, 0.6f};
    m.diffuse = {0.8f, 0.8f, 0.8f};
    m.specular = {1, 1, 1};
    m.emission = {0.1f, 0.1f, 0.1f};
    m.shininess = 32;
    const SurfaceColors c = applyTexture(SurfaceColors::of(m), {0.5f, 0.25f, 1.0f, 1.0f}, TexEnv::Modulate);
    expectNear(c.ambient, {0.1f, 0.1f, 0.6f});
    expectNear(c.diffuse, {0.4f, 0.2f, 0.8f});
    expectNear(c.specular, {1, 1, 1});
    expectNear(c.emission, {0.1f, 0.1f, 0.1f});
    EXPECT_EQ(c.shininess, 32);
    const SurfaceColors r = applyTexture(SurfaceColors::of(m), {0.5f, 0.25f, 1.0f, 1.0f}, TexEnv::Replace);
    expectNear(r.ambient, {0.5f, 0.25f, 1.0f});
    expectNear(r.diffuse, {0.5f, 0.25f, 1.0f});
}

TEST(TextureEnv, SeparateSpecularSplitsTheLighting) {
    Material m;
    m.diffuse = {0.3f, 0.3f, 0.3f};
    m.ambient = {0.1f, 0.1f, 0.1f};
    m.specular = {0.4f, 0.4f, 0.4f};
    m.emission = {0.05f, 0.0f, 0.0f};
    m.shininess = 10;
    Light light;
    light.position = {0, 0, 1, 0};
    const Light lights[] = {light};
    const LightModel model;
    const Vec3 p{0, 0, 0}, n{0, 0, 1}, eye{0.3f, 0.0f, 4.0f};
    const SurfaceColors sc = SurfaceColors::of(m);
    const LitColors lc = litSeparateSpecular(p, n, eye, sc, lights, model);
    // Nothing saturates here, so primary + secondary is the single-colour result.
    expectNear(lc.primary + lc.secondary, blinnPhong(p, n, eye, sc, lights, model), 1e-5f);
    EXPECT_GT(lc.secondary.x, 0.0f);
    EXPECT_NEAR(lc.primary.y, 0.1f * 0.2f + 0.3f, 1e-5f);  // ka Ia + kd Ld (n.l = 1), no specular
}
