// blinnPhongOf<Float8> (the row kernel's 8-lane lighting) gives the same bits as blinnPhong, the
// float instantiation of the same template, lane for lane, including the corner cases where the
// float code branches: points behind the light (n.l <= 0), outside a spot cone, at the eye or at
// the light (zero-length vectors), shininess 0, a shadowed light, NaN input.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <random>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include "raster/lanes8.h"
#include "raster/tile.h"

namespace prism::raster {
namespace {

struct Case {
    Vec3 p[8], n[8], kd[8];
};

/// 8 lanes of blinnPhongOf<Float8>, in an AVX2 function as the row kernel runs it.
__attribute__((target("avx2"))) void lanes(const Case& c, const Vec3& eye, const SurfaceColors& m,
                                           std::span<const Light> lights, const LightModel& model,
                                           std::span<const bool> shadowed, Vec3 out[8]) {
    TVec3<Float8> p, n;
    BasicSurfaceColors<Float8> sc{TVec3<Float8>(m.ambient), TVec3<Float8>(m.diffuse), TVec3<Float8>(m.specular),
                                  TVec3<Float8>(m.emission), m.shininess};
    for (int i = 0; i < 8; ++i) {
        p.x.v[i] = c.p[i].x, p.y.v[i] = c.p[i].y, p.z.v[i] = c.p[i].z;
        n.x.v[i] = c.n[i].x, n.y.v[i] = c.n[i].y, n.z.v[i] = c.n[i].z;
        sc.diffuse.x.v[i] = c.kd[i].x, sc.diffuse.y.v[i] = c.kd[i].y, sc.diffuse.z.v[i] = c.kd[i].z;
    }
    const TVec3<Float8> r = blinnPhongOf<Float8>(p, n, eye, sc, lights, model, shadowed);
    for (int i = 0; i < 8; ++i) out[i] = {r.x.v[i], r.y.v[i], r.z.v[i]};
}

bool sameBits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

TEST(PhongLanes, EightLanesGiveTheScalarBits) {
    if (!simdKernelsAvailable()) GTEST_SKIP() << "no AVX2 on this CPU";
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-2.0f, 2.0f), pos(0.0f, 1.0f);
    Light sun, bulb, spot;
    sun.position = {1, 2, 3, 0};
    sun.specular = {0.5f, 0.4f, 0.3f};
    bulb.position = {-1, 1, 1.5f, 1};
    bulb.diffuse = {0.3f, 0.6f, 1};
    bulb.ambient = {0.05f, 0.05f, 0.1f};
    bulb.linearAttenuation = 0.2f;
    bulb.quadraticAttenuation = 0.1f;
    spot.position = {0, 0, 2, 1};
    spot.spotDirection = {0, 0, -1};
    spot.spotCutoff = 20;
    spot.spotExponent = 3.5f;
    const Light lights[] = {sun, bulb, spot};
    const Vec3 eye{0.3f, 0.2f, 3};
    const LightModel model;
    int compared = 0, specularLanes = 0, darkLanes = 0;
    for (float shininess : {0.0f, 1.0f, 30.0f, 127.5f})
        for (int shadow = 0; shadow < 3; ++shadow)
            for (int round = 0; round < 40; ++round) {
                SurfaceColors m = SurfaceColors::of(Material{});
                m.specular = {0.7f, 0.6f, 0.5f};
                m.emission = {0.01f, 0, 0.02f};
                m.shininess = shininess;
                Case c;
                for (int i = 0; i < 8; ++i) {
                    c.p[i] = {u(rng) * 0.5f, u(rng) * 0.5f, u(rng) * 0.5f};
                    c.n[i] = normalize(Vec3(u(rng), u(rng), u(rng)));
                    c.kd[i] = {pos(rng), pos(rng), pos(rng)};
                }
                // Corner cases in fixed lanes: at the eye, at the bulb, a zero normal, NaN.
                if (round % 4 == 1) c.p[0] = eye;
                if (round % 4 == 2) c.p[1] = bulb.position.xyz();
                if (round % 4 == 3) c.n[2] = {0, 0, 0};
                if (round == 5) c.p[3].x = std::numeric_limits<float>::quiet_NaN();
                const bool shadowFlags[] = {shadow == 1, shadow == 2, false};
                const std::span<const bool> shadowed = shadow ? std::span<const bool>(shadowFlags) : std::span<const bool>();
                Vec3 out[8];
                lanes(c, eye, m, lights, model, shadowed, out);
                for (int i = 0; i < 8; ++i) {
                    SurfaceColors mi = m;
                    mi.diffuse = c.kd[i];
                    const Vec3 want = blinnPhong(c.p[i], c.n[i], eye, mi, lights, model, shadowed);
                    for (int k = 0; k < 3; ++k)
                        ASSERT_TRUE(sameBits(out[i][k], want[k]))
                            << "lane " << i << " channel " << k << ": " << out[i][k] << " vs " << want[k]
                            << " (shininess " << shininess << ", round " << round << ")";
                    ++compared;
                    specularLanes += dot(c.n[i], normalize(sun.position.xyz())) > 0.0f;
                    darkLanes += dot(c.n[i], normalize(sun.position.xyz())) <= 0.0f;
                }
            }
    EXPECT_EQ(compared, 4 * 3 * 40 * 8);
    // Both sides of the n.l branch were exercised.
    EXPECT_GT(specularLanes, 500);
    EXPECT_GT(darkLanes, 500);
}

}  // namespace
}  // namespace prism::raster
#endif
