// The AVX2 row kernel's textured pixels: LaneSampler gives the bits of sample() lane by lane, and
// rendering textured triangles with RenderSettings::simd on (8 pixels at a time through the lane
// sampler) gives the bytes of the scalar per-pixel path, over filters, wrap modes, texture
// environments, shading modes, magnification and minification, perspective, non-power-of-two
// sizes and texture coordinates far outside [0, 1].
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "prism/math/transform.h"
#include "prism/raster/renderer.h"
#include "prism/shading/texture.h"

using namespace prism;

namespace {

Texture randomTexture(int w, int h, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<Rgba8> t(std::size_t(w) * std::size_t(h));
    for (Rgba8& c : t) c = Rgba8(rng());
    return Texture::fromTexels(w, h, std::move(t));
}

constexpr Filter kFilters[] = {Filter::Nearest, Filter::Linear, Filter::NearestMipmapNearest,
                               Filter::LinearMipmapNearest, Filter::NearestMipmapLinear, Filter::LinearMipmapLinear};
constexpr Wrap kWraps[] = {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat, Wrap::ClampToBorder};

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(TextureLanes, LaneSamplerGivesTheBitsOfSample) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> uvDist(-6.0f, 7.0f), unit(0.0f, 1.0f), expDist(-12.0f, 6.0f);
    // Derivatives from 2^-12 to 2^6 of the texture per pixel: magnification to far minification.
    auto deriv = [&] {
        const float sign = unit(rng) < 0.5f ? -1.0f : 1.0f;
        return unit(rng) < 0.05f ? 0.0f : sign * std::exp2(expDist(rng));
    };
    const Texture textures[] = {randomTexture(64, 32, 1), randomTexture(37, 23, 2), randomTexture(1, 5, 3)};
    int checked = 0;
    for (const Texture& tex : textures)
        for (Filter mag : {Filter::Nearest, Filter::Linear})
            for (Filter min : kFilters)
                for (Wrap ws : kWraps)
                    for (Wrap wt : {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToBorder})
                        for (LodMode mode : {LodMode::Llvmpipe, LodMode::Exact}) {
                            Sampler s;
                            s.magFilter = mag;
                            s.minFilter = min;
                            s.wrapS = ws;
                            s.wrapT = wt;
                            s.lodMode = mode;
                            s.borderColor = {0.25f, 0.5f, 0.75f, 0.125f};
                            if (checked % 3 == 1) {
                                s.lodBias = 0.7f;
                                s.minLod = 0.5f;
                                s.maxLod = 3.25f;
                                s.maxLevel = 2;
                            }
                            const LaneSampler lanes(tex, s);
                            if (!lanes.supported()) GTEST_SKIP() << "no AVX2";
                            for (int round = 0; round < 4; ++round) {
                                alignas(32) float u[8], v[8], dsdx[8], dtdx[8], dsdy[8], dtdy[8], out[4][8];
                                for (int i = 0; i < 8; ++i) {
                                    u[i] = uvDist(rng);
                                    v[i] = uvDist(rng);
                                    dsdx[i] = deriv();
                                    dtdx[i] = deriv();
                                    dsdy[i] = deriv();
                                    dtdy[i] = deriv();
                                }
                                if (round == 3) {  // wild values: huge, infinite, NaN coordinates and derivatives
                                    u[0] = 3.0e9f;
                                    v[1] = -std::numeric_limits<float>::infinity();
                                    u[2] = std::numeric_limits<float>::quiet_NaN();
                                    dsdx[3] = std::numeric_limits<float>::infinity();
                                    dtdy[4] = std::numeric_limits<float>::quiet_NaN();
                                    dsdx[5] = dtdx[5] = dsdy[5] = dtdy[5] = 1.0e-30f;  // rho^2 denormal or 0
                                    dsdx[6] = dtdx[6] = dsdy[6] = dtdy[6] = 2.0e-21f;  // rho^2 denormal
                                }
                                lanes.sample8(u, v, dsdx, dtdx, dsdy, dtdy, out);
                                for (int i = 0; i < 8; ++i) {
                                    const Vec4 e = sample(tex, s, {u[i], v[i]}, {dsdx[i], dtdx[i]}, {dsdy[i], dtdy[i]});
                                    const float ev[4] = {e.x, e.y, e.z, e.w};
                                    for (int c = 0; c < 4; ++c)
                                        ASSERT_TRUE(sameBits(out[c][i], ev[c]))
                                            << "texture " << tex.width() << "x" << tex.height() << " mag " << int(mag)
                                            << " min " << int(min) << " wrap " << int(ws) << "/" << int(wt) << " lod "
                                            << int(mode) << " lane " << i << " channel " << c << ": " << out[c][i]
                                            << " vs " << ev[c] << " at uv " << u[i] << "," << v[i];
                                }
                            }
                            ++checked;
                        }
    EXPECT_EQ(checked, 3 * 2 * 6 * 4 * 3 * 2);
}

// Lanes that all start at one mip level (what a coherent row gives, and the random derivatives
// above rarely do): the short path of GL_REPEAT, trilinear, power-of-two textures, with lanes at
// exactly an integer lambda (no blend), magnified lanes among level-0 lanes, lanes past the last
// level, and coordinates far outside [0, 1], against sample().
TEST(TextureLanes, LaneSamplerLanesAtOneLevelGiveTheBitsOfSample) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> uvDist(-40.0f, 40.0f), unit(0.0f, 1.0f);
    const Texture textures[] = {randomTexture(64, 32, 8), randomTexture(16, 16, 9), randomTexture(37, 16, 10)};
    int checked = 0;
    for (const Texture& tex : textures)
        for (LodMode mode : {LodMode::Llvmpipe, LodMode::Exact})
            for (bool alpha : {true, false}) {
                Sampler s;  // GL_REPEAT, GL_LINEAR, GL_LINEAR_MIPMAP_LINEAR
                s.lodMode = mode;
                const LaneSampler lanes(tex, s);
                if (!lanes.supported()) GTEST_SKIP() << "no AVX2";
                const int q = tex.levelCount() - 1;
                for (int level = 0; level <= q; ++level)
                    for (int round = 0; round < 6; ++round) {
                        alignas(32) float u[8], v[8], dsdx[8], dtdx[8], dsdy[8], dtdy[8], out[4][8];
                        for (int i = 0; i < 8; ++i) {
                            u[i] = uvDist(rng);
                            v[i] = uvDist(rng);
                            // lambda in [level, level + 1): 2^(level + f) texels a pixel; f = 0 in
                            // lane 1 (no blend); lane 2 magnified at level 0; lane 3 past the
                            // last level at level q.
                            float f = i == 1 ? 0.0f : unit(rng);
                            if (level == 0 && i == 2) f = -3.0f;
                            if (level == q && i == 3) f = 4.0f;
                            const float texels = std::exp2(float(level) + f);
                            const bool alongX = (round + i) % 2 == 0;
                            dsdx[i] = alongX ? texels / float(tex.width()) : 0.0f;
                            dtdx[i] = alongX ? 0.0f : texels / float(tex.height()) * (round % 3 == 0 ? -1.0f : 1.0f);
                            dsdy[i] = round % 2 ? 0.5f * dsdx[i] : 0.0f;
                            dtdy[i] = 0.0f;
                        }
                        lanes.sample8(u, v, dsdx, dtdx, dsdy, dtdy, out, alpha);
                        for (int i = 0; i < 8; ++i) {
                            const Vec4 e = sample(tex, s, {u[i], v[i]}, {dsdx[i], dtdx[i]}, {dsdy[i], dtdy[i]});
                            const float ev[4] = {e.x, e.y, e.z, e.w};
                            for (int c = 0; c < (alpha ? 4 : 3); ++c)
                                ASSERT_TRUE(sameBits(out[c][i], ev[c]))
                                    << "texture " << tex.width() << "x" << tex.height() << " lod " << int(mode)
                                    << " level " << level << " lane " << i << " channel " << c << ": " << out[c][i]
                                    << " vs " << ev[c];
                        }
                        ++checked;
                    }
            }
    EXPECT_GT(checked, 0);
}

TEST(TextureLanes, LaneSamplerRefusesWhatItDoesNotCover) {
    const Texture tex = randomTexture(16, 16, 4);
    Sampler s;
    s.maxAnisotropy = 4;
    EXPECT_FALSE(LaneSampler(tex, s).supported());
    std::vector<Rgba8> t(16 * 16, 0xff808080u);
    const Texture srgb = Texture::fromTexels(16, 16, std::move(t), ColorSpace::Srgb);
    EXPECT_FALSE(LaneSampler(srgb, Sampler{}).supported());
    EXPECT_FALSE(LaneSampler(Texture{}, Sampler{}).supported());
}

namespace {

/// A quad with uvs from uv0 to uv1, tilted by `tilt` degrees about x (perspective), in front of
/// the camera, with one positional light, lit with a highlight; two-sided so a tilted back face
/// shows too.
Scene quadScene(std::shared_ptr<const Texture> tex, const Sampler& sampler, TexEnv env, Vec2 uv0, Vec2 uv1, float tilt,
                float distance) {
    auto m = std::make_shared<Mesh>();
    m->positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m->normals = {{0, 0, 1}, {0.2f, 0, 1}, {0, 0.3f, 1}, {-0.1f, 0.1f, 1}};
    m->uvs = {{uv0.x, uv0.y}, {uv1.x, uv0.y}, {uv1.x, uv1.y}, {uv0.x, uv1.y}};
    m->colors = {{1, 0.5f, 0.25f}, {0.25f, 1, 0.5f}, {0.5f, 0.25f, 1}, {1, 1, 1}};
    m->indices = {0, 1, 2, 0, 2, 3};
    Scene s;
    s.camera.eye = {0, 0, distance};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 50;
    Light l;
    l.position = {0.5f, 0.8f, 2.0f, 1.0f};
    l.specular = {1, 1, 1};
    s.lights = {l};
    s.materials[0].specular = {0.6f, 0.6f, 0.6f};
    s.materials[0].shininess = 20;
    s.materials[0].texture = 0;
    TextureMap map;
    map.texture = std::move(tex);
    map.sampler = sampler;
    map.env = env;
    map.envColor = {0.2f, 0.7f, 0.4f};
    s.textures = {map};
    MeshInstance inst;
    inst.mesh = m;
    inst.model = rotate(tilt, {1, 0, 0});
    s.meshes = {inst};
    return s;
}

}  // namespace

TEST(TextureLanes, SimdAndScalarTexturedRowsGiveTheSameBytes) {
    auto pow2 = std::make_shared<const Texture>(randomTexture(64, 64, 5));
    auto odd = std::make_shared<const Texture>(randomTexture(45, 27, 6));
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = 90;
    rs.height = 61;
    rs.threads = 2;
    rs.cull = CullMode::None;
    struct View {
        Vec2 uv0, uv1;
        float tilt, distance;
    };
    // Magnified (a quarter of the texture over the image), minified (uv far outside [0, 1]),
    // and a perspective view whose level of detail changes across the image.
    const View views[] = {{{0.3f, 0.2f}, {0.55f, 0.45f}, 0, 2.2f}, {{-7.5f, -3.0f}, {9.0f, 12.5f}, 0, 2.4f},
                          {{-1.0f, 0.0f}, {3.0f, 8.0f}, -72, 1.6f}};
    int renders = 0;
    for (const auto& tex : {pow2, odd})
        for (Filter min : {Filter::Nearest, Filter::LinearMipmapNearest, Filter::NearestMipmapLinear,
                           Filter::LinearMipmapLinear})
            for (Wrap wrap : kWraps)
                for (TexEnv env : {TexEnv::Modulate, TexEnv::Replace, TexEnv::Decal, TexEnv::Blend, TexEnv::Add}) {
                    Sampler s;
                    s.minFilter = min;
                    s.magFilter = min == Filter::Nearest ? Filter::Nearest : Filter::Linear;
                    s.wrapS = s.wrapT = wrap;
                    s.borderColor = {0.9f, 0.1f, 0.3f, 0.6f};
                    // One view and shading mode per combination, rotating through all of them.
                    const View& v = views[std::size_t(renders % 3)];
                    const ShadeMode shade = std::array{ShadeMode::Phong, ShadeMode::Gouraud, ShadeMode::Flat,
                                                       ShadeMode::Phong}[std::size_t((renders / 3) % 4)];
                    const Scene scene = quadScene(tex, s, env, v.uv0, v.uv1, v.tilt, v.distance);
                    rs.shade = shade;
                    // Every other combination with the distance AOV, which the lanes compute too.
                    rs.wantDistance = renders % 2 == 1;
                    rs.simd = false;
                    const Framebuffer scalar = renderRaster(scene, rs, pool);
                    rs.simd = true;
                    const Framebuffer simd = renderRaster(scene, rs, pool);
                    ASSERT_EQ(simd.color, scalar.color) << "texture " << tex->width() << " min " << int(min) << " wrap "
                                                        << int(wrap) << " env " << int(env) << " shade " << int(shade)
                                                        << " view " << renders % 3;
                    ASSERT_EQ(simd.depth, scalar.depth);
                    ASSERT_EQ(simd.distance.size(), rs.wantDistance ? scalar.color.size() : 0u);
                    if (rs.wantDistance) {  // (memcmp is not given the null data() of empty planes)
                        ASSERT_EQ(std::memcmp(simd.distance.data(), scalar.distance.data(), simd.distance.size() * sizeof(float)), 0);
                    }
                    ++renders;
                }
    EXPECT_EQ(renders, 2 * 4 * 4 * 5);
}
