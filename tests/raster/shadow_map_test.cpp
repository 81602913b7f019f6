// The rasterizer's shadow maps (raster/shadow_map.h):
//  - against the ray caster's shadow rays on the same scenes (a spot light, a point light's cube
//    map, a directional light's orthographic map): the lit / shadowed classification of every
//    pixel agrees on >= 99 % of the covered, directly lit pixels away from shadow edges;
//  - bias: with no bias a plane tilted to the light shadows itself (acne) on a large fraction of
//    its pixels; the slope-scaled bias removes it;
//  - PCF gives intermediate visibilities (multiples of 1 / N^2) across a shadow's edge;
//  - the same bytes at any thread count and SIMD choice.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "prism/raster/renderer.h"
#include "prism/raster/shadow_map.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/tessellate.h"
#include "support/same_bytes.h"

namespace prism {
namespace {

constexpr int kW = 320, kH = 240;

/// A floor, a sphere and a box above it; one light (spot, point or directional).
Scene shadowScene(const Light& light) {
    Scene s;
    s.camera.eye = {0.5f, 4.5f, 6.5f};
    s.camera.target = {0, 0.3f, 0};
    s.camera.fovy = 45;
    s.camera.near = 0.5f;
    s.camera.far = 40;
    s.background = {0, 0, 1};
    s.lightModel.ambient = {0.2f, 0.2f, 0.2f};
    Material m;
    m.ambient = {0.3f, 0.3f, 0.3f};
    m.diffuse = {0.7f, 0.7f, 0.7f};
    s.materials = {m};
    s.planes.push_back({{0, 0, 0}, {0, 1, 0}, 5.0f, 0, {}});
    s.spheres.push_back({{-0.8f, 1.0f, 0.2f}, 0.7f, 0, {}, 96, 48});
    // A box as a mesh (12 triangles, face normals by duplicated vertices).
    auto box = std::make_shared<Mesh>();
    const Vec3 lo{0.6f, 0.0f, -0.6f}, hi{1.6f, 1.2f, 0.4f};
    auto quad = [&](Vec3 a, Vec3 b, Vec3 c, Vec3 d, Vec3 n) {
        const auto base = std::uint32_t(box->positions.size());
        for (const Vec3& p : {a, b, c, d}) {
            box->positions.push_back(p);
            box->normals.push_back(n);
        }
        for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) box->indices.push_back(base + k);
    };
    quad({lo.x, lo.y, hi.z}, {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}, {0, 0, 1});
    quad({hi.x, lo.y, lo.z}, {lo.x, lo.y, lo.z}, {lo.x, hi.y, lo.z}, {hi.x, hi.y, lo.z}, {0, 0, -1});
    quad({hi.x, lo.y, hi.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {hi.x, hi.y, hi.z}, {1, 0, 0});
    quad({lo.x, lo.y, lo.z}, {lo.x, lo.y, hi.z}, {lo.x, hi.y, hi.z}, {lo.x, hi.y, lo.z}, {-1, 0, 0});
    quad({lo.x, hi.y, hi.z}, {hi.x, hi.y, hi.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z}, {0, 1, 0});
    MeshInstance inst;
    inst.mesh = box;
    s.meshes.push_back(inst);
    s.lights = {light};
    return s;
}

Light spotLight() {
    Light l;
    l.position = {-1.5f, 5, 2, 1};
    l.spotDirection = normalize(Vec3(0.3f, -1, -0.4f));
    l.spotCutoff = 45;
    return l;
}
Light pointLight() {
    Light l;
    l.position = {-2, 3.5f, 1.5f, 1};
    return l;
}
Light directionalLight() {
    Light l;
    l.position = {-1, 2, 0.8f, 0};
    return l;
}

int sum(Rgba8 c) { return int(channel(c, 0)) + int(channel(c, 1)) + int(channel(c, 2)); }

/// Per pixel: -1 not classified (background, or little direct light even unshadowed), 0 lit,
/// 1 shadowed: the shadowed render is darker than the unshadowed one by most of the direct light
/// (unshadowed minus the render with the light's diffuse off).
std::vector<int> classify(const Framebuffer& on, const Framebuffer& off, const Framebuffer& ambient) {
    std::vector<int> c(on.color.size(), -1);
    for (std::size_t i = 0; i < c.size(); ++i) {
        if (off.color[i] == toRgba8(Vec3(0, 0, 1))) continue;
        const int direct = sum(off.color[i]) - sum(ambient.color[i]);
        if (direct < 60) continue;
        const int lost = sum(off.color[i]) - sum(on.color[i]);
        c[i] = lost > direct / 2 ? 1 : 0;
    }
    return c;
}

std::vector<int> classifyWith(const Scene& scene, bool raycast, const RenderSettings& base, ThreadPool& pool) {
    auto render = [&](const Scene& s, bool shadows) {
        RenderSettings r = base;
        r.shadows = shadows;
        return raycast ? renderRaycast(s, r, pool) : renderRaster(s, r, pool);
    };
    Scene dark = scene;
    for (Light& l : dark.lights) l.diffuse = l.specular = {0, 0, 0};
    return classify(render(scene, true), render(scene, false), render(dark, false));
}

/// The agreement of the two renderers' classifications on pixels away from shadow edges: a
/// pixel counts when every pixel of its 5 x 5 neighbourhood is classified by both renderers and
/// the ray caster gives all 25 the same class (so silhouettes, shadow boundaries and the
/// terminator, within 2 pixels, are left out). Returns the fraction that agree.
double agreement(const Scene& scene, int& counted, int& shadowedCounted) {
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.shade = ShadeMode::Phong;
    rs.shadowMap.resolution = 1024;
    const std::vector<int> ras = classifyWith(scene, false, rs, pool);
    const std::vector<int> ray = classifyWith(scene, true, rs, pool);
    int agree = 0;
    counted = shadowedCounted = 0;
    for (int y = 2; y < kH - 2; ++y)
        for (int x = 2; x < kW - 2; ++x) {
            const int c = ray[std::size_t(y * kW + x)];
            bool interior = c >= 0;
            for (int dy = -2; dy <= 2 && interior; ++dy)
                for (int dx = -2; dx <= 2 && interior; ++dx) {
                    const std::size_t k = std::size_t((y + dy) * kW + x + dx);
                    interior = ray[k] == c && ras[k] >= 0;
                }
            if (!interior) continue;
            ++counted;
            shadowedCounted += c;
            agree += ras[std::size_t(y * kW + x)] == c;
        }
    return counted ? double(agree) / counted : 0.0;
}

void expectAgreement(const Light& light, const char* what) {
    int counted = 0, shadowed = 0;
    const double a = agreement(shadowScene(light), counted, shadowed);
    ::testing::Test::RecordProperty(std::string(what) + "_agreement", std::to_string(a));
    // Enough of both classes that the comparison means something.
    EXPECT_GT(counted, kW * kH / 4) << what;
    EXPECT_GT(shadowed, 600) << what;
    EXPECT_GT(counted - shadowed, 5000) << what;
    EXPECT_GE(a, 0.99) << what << ": " << counted << " pixels compared, " << shadowed << " shadowed";
    std::printf("%s: %.4f of %d pixels agree (%d shadowed)\n", what, a, counted, shadowed);
}

TEST(ShadowMap, AgreesWithRayCasterSpotLight) { expectAgreement(spotLight(), "spot"); }
TEST(ShadowMap, AgreesWithRayCasterPointLightCube) { expectAgreement(pointLight(), "point"); }
TEST(ShadowMap, AgreesWithRayCasterDirectionalLight) { expectAgreement(directionalLight(), "directional"); }

TEST(ShadowMap, LightKinds) {
    ThreadPool pool(1);
    const Scene s = shadowScene(spotLight());
    const auto analytic = tessellateAnalytic(s);
    ShadowMapSettings ms;
    ms.resolution = 64;
    auto kindOf = [&](const Light& l) {
        Scene t = s;
        t.lights = {l};
        const raster::ShadowMaps maps = raster::buildShadowMaps(t, t.meshes, analytic, ms, 4.0f / 3, pool);
        return std::pair(maps.lights[0].kind, maps.lights[0].faces.size());
    };
    using K = raster::LightShadowMap::Kind;
    EXPECT_EQ(kindOf(spotLight()), std::pair(K::Spot, std::size_t(1)));
    EXPECT_EQ(kindOf(pointLight()), std::pair(K::Cube, std::size_t(6)));
    EXPECT_EQ(kindOf(directionalLight()), std::pair(K::Directional, std::size_t(1)));
    Light wide = spotLight();
    wide.spotCutoff = 80;  // too wide for one perspective map: a cube
    EXPECT_EQ(kindOf(wide), std::pair(K::Cube, std::size_t(6)));
}

/// A plane tilted 60 degrees to a directional light, alone: nothing else can shadow it, so every
/// shadowed pixel is self-shadowing (acne). Returns the fraction of its lit pixels that the
/// shadow map darkens.
double acneFraction(float bias, float slopeBias) {
    Scene s;
    s.camera.eye = {0, 2, 6};
    s.camera.target = {0, 0, 0};
    s.background = {0, 0, 1};
    Material m;
    m.ambient = {0.2f, 0.2f, 0.2f};
    m.diffuse = {0.8f, 0.8f, 0.8f};
    s.materials = {m};
    s.planes.push_back({{0, 0, 0}, normalize(Vec3(0, 1, 0.15f)), 3.0f, 0, {}});
    Light l;
    // 60 degrees from the plane's normal (0, 1, 0.15) about the x axis.
    const float a = std::atan2(0.15f, 1.0f) + radians(60.0f);
    l.position = {0, std::cos(a), std::sin(a), 0};
    s.lights = {l};
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.shade = ShadeMode::Phong;
    rs.shadowMap.resolution = 256;
    rs.shadowMap.bias = bias;
    rs.shadowMap.slopeBias = slopeBias;
    const Framebuffer off = renderRaster(s, rs, pool);
    rs.shadows = true;
    const Framebuffer on = renderRaster(s, rs, pool);
    int lit = 0, dark = 0;
    for (std::size_t i = 0; i < on.color.size(); ++i) {
        if (off.color[i] == toRgba8(Vec3(0, 0, 1))) continue;
        ++lit;
        dark += sum(on.color[i]) + 30 < sum(off.color[i]);
    }
    EXPECT_GT(lit, kW * kH / 4);
    return double(dark) / lit;
}

TEST(ShadowMap, AcneWithoutBiasGoneWithSlopeBias) {
    const double none = acneFraction(0, 0);
    const double constantOnly = acneFraction(0.002f, 0);
    const double slope = acneFraction(0, 1.0f);
    const double defaults = acneFraction(ShadowMapSettings{}.bias, ShadowMapSettings{}.slopeBias);
    std::printf("self-shadowed fraction: no bias %.3f, bias 0.002 %.3f, slope bias 1 %.4f, defaults %.4f\n", none,
                constantOnly, slope, defaults);
    EXPECT_GT(none, 0.2);          // acne: a large part of the plane shadows itself
    EXPECT_GT(constantOnly, 0.1);  // a small constant bias does not cover a 60-degree slope
    EXPECT_LT(slope, 0.005);       // the slope-scaled bias does
    EXPECT_LT(defaults, 0.005);
}

TEST(ShadowMap, PcfGivesIntermediateValuesAtEdges) {
    ThreadPool pool(2);
    const Scene s = shadowScene(directionalLight());
    const auto analytic = tessellateAnalytic(s);
    ShadowMapSettings ms;
    ms.resolution = 512;
    const raster::ShadowMaps none = raster::buildShadowMaps(s, s.meshes, analytic, ms, 4.0f / 3, pool);
    ms.filter = ShadowFilter::Pcf;
    ms.pcfSize = 5;
    const raster::ShadowMaps pcf = raster::buildShadowMaps(s, s.meshes, analytic, ms, 4.0f / 3, pool);
    // Floor points on a line through the sphere's shadow (the light comes from (-1, 2, 0.8): the
    // shadow of the centre (-0.8, 1, 0.2) falls at (-0.3, 0, -0.2)).
    int intermediateNone = 0, intermediatePcf = 0, shadowed = 0, lit = 0;
    for (int k = 0; k <= 400; ++k) {
        const Vec3 p{-2.5f + 5.0f * float(k) / 400, 0.0f, -0.2f};
        const float vn = raster::shadowVisibility(none, 0, p), vp = raster::shadowVisibility(pcf, 0, p);
        EXPECT_TRUE(vn == 0 || vn == 1);
        intermediateNone += vn > 0 && vn < 1;
        intermediatePcf += vp > 0 && vp < 1;
        shadowed += vp == 0;
        lit += vp == 1;
        // Multiples of 1/25.
        EXPECT_NEAR(vp * 25, std::round(vp * 25), 1e-4);
        // Far from the edge the filtered and unfiltered answers agree.
        if (vp == 0 || vp == 1) {
            EXPECT_EQ(vn, vp);
        }
    }
    EXPECT_EQ(intermediateNone, 0);
    EXPECT_GE(intermediatePcf, 4);  // both edges of the shadow
    EXPECT_GT(shadowed, 20);
    EXPECT_GT(lit, 100);
}

TEST(ShadowMap, SameBytesAtAnyThreadCountAndSimdPath) {
    Scene s = shadowScene(pointLight());
    s.lights.push_back(directionalLight());
    s.lights.back().diffuse = {0.3f, 0.3f, 0.5f};
    s.lights.push_back(spotLight());
    s.spheres[0].shade = ShadeMode::Flat;
    s.meshes[0].shade = ShadeMode::Phong;
    RenderSettings rs;
    rs.width = 200;
    rs.height = 150;
    rs.shadows = true;
    rs.shadowMap.resolution = 300;
    for (ShadowFilter f : {ShadowFilter::None, ShadowFilter::Pcf}) {
        rs.shadowMap.filter = f;
        ThreadPool one(1);
        rs.simd = false;
        const Framebuffer ref = renderRaster(s, rs, one);
        for (int threads : {2, 5})
            for (bool simd : {false, true}) {
                ThreadPool pool(threads);
                rs.simd = simd;
                const Framebuffer fb = renderRaster(s, rs, pool);
                test::expectSameFramebuffer(ref, fb);
            }
        // The maps themselves.
        ThreadPool p1(1), p4(4);
        const auto analytic = tessellateAnalytic(s);
        const raster::ShadowMaps a = raster::buildShadowMaps(s, s.meshes, analytic, rs.shadowMap, 4.0f / 3, p1);
        const raster::ShadowMaps b = raster::buildShadowMaps(s, s.meshes, analytic, rs.shadowMap, 4.0f / 3, p4);
        for (std::size_t i = 0; i < a.lights.size(); ++i)
            for (std::size_t k = 0; k < a.lights[i].faces.size(); ++k) {
                EXPECT_TRUE(test::sameBytes(a.lights[i].faces[k].depth, b.lights[i].faces[k].depth));
                EXPECT_TRUE(test::sameBytes(a.lights[i].faces[k].slope, b.lights[i].faces[k].slope));
            }
    }
}

TEST(ShadowMap, ShadowsChangeOnlyDirectLight) {
    // Gouraud under shadows: a lit pixel keeps its unshadowed colour; a shadowed one has exactly
    // the colour with the light's diffuse and specular off (the ambient term stays).
    Scene s = shadowScene(spotLight());
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.shade = ShadeMode::Gouraud;
    rs.shadowMap.resolution = 1024;
    const Framebuffer off = renderRaster(s, rs, pool);
    rs.shadows = true;
    const Framebuffer on = renderRaster(s, rs, pool);
    Scene dark = s;
    dark.lights[0].diffuse = dark.lights[0].specular = {0, 0, 0};
    rs.shadows = false;
    const Framebuffer amb = renderRaster(dark, rs, pool);
    int same = 0, ambient = 0, other = 0;
    for (std::size_t i = 0; i < on.color.size(); ++i) {
        if (on.color[i] == off.color[i]) ++same;
        else if (std::abs(sum(on.color[i]) - sum(amb.color[i])) <= 3) ++ambient;
        else ++other;
    }
    EXPECT_GT(ambient, 2000);
    EXPECT_GT(same, 20000);
    EXPECT_LT(other, int(on.color.size()) / 100);
}

}  // namespace
}  // namespace prism
