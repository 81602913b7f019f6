// Texture sampling against OpenGL's rules, with hand-computed texels.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "prism/image/image_io.h"
#include "prism/shading/texture.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

/// A width x 1 texture whose texel i has red = reds[i] / 255.
Texture row(std::initializer_list<int> reds) {
    std::vector<Rgba8> t;
    for (int r : reds) t.push_back(packRgba8(std::uint8_t(r), 0, 0, 255));
    return Texture::fromTexels(int(t.size()), 1, t);
}

float red(int v) { return float(v) / 255.0f; }

Sampler nearestSampler(Wrap s) {
    Sampler sm;
    sm.wrapS = s;
    sm.wrapT = Wrap::ClampToEdge;
    sm.magFilter = sm.minFilter = Filter::Nearest;
    sm.borderColor = {0.25f, 0.5f, 0.75f, 1.0f};
    return sm;
}
Sampler linearSampler(Wrap s) {
    Sampler sm = nearestSampler(s);
    sm.magFilter = sm.minFilter = Filter::Linear;
    return sm;
}

/// The level-0 sample at s (t in the middle of the single row).
Vec4 at(const Texture& tex, const Sampler& sm, float s, int level = 0) {
    return sampleLevel(tex, sm, {s, 0.5f}, level, sm.magFilter == Filter::Linear);
}

/// A square texture of 1-texel checker cells: texel (i, j) white if i + j is even.
Texture pixelChecker(int n) { return checkerTexture(n, n, n, n); }

}  // namespace

// ---- wrap(): the integer rules -------------------------------------------------------------

TEST(TextureWrap, RepeatIsTheNonNegativeMod) {
    EXPECT_EQ(wrapIndex(Wrap::Repeat, -6, 4), 2);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, -1, 4), 3);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, 0, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, 3, 4), 3);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, 4, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, 9, 4), 1);
    EXPECT_EQ(wrapIndex(Wrap::Repeat, 7, 1), 0);
}

TEST(TextureWrap, ClampToEdge) {
    EXPECT_EQ(wrapIndex(Wrap::ClampToEdge, -5, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::ClampToEdge, -1, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::ClampToEdge, 2, 4), 2);
    EXPECT_EQ(wrapIndex(Wrap::ClampToEdge, 4, 4), 3);
    EXPECT_EQ(wrapIndex(Wrap::ClampToEdge, 100, 4), 3);
}

TEST(TextureWrap, ClampToBorderMarksOutsideTexels) {
    EXPECT_EQ(wrapIndex(Wrap::ClampToBorder, -1, 4), -1);
    EXPECT_EQ(wrapIndex(Wrap::ClampToBorder, 0, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::ClampToBorder, 3, 4), 3);
    EXPECT_EQ(wrapIndex(Wrap::ClampToBorder, 4, 4), -1);
}

TEST(TextureWrap, MirroredRepeatPeriodIsTwiceTheSize) {
    // Over one period i = 0..7 the texels are 0 1 2 3 3 2 1 0.
    const int expected[8] = {0, 1, 2, 3, 3, 2, 1, 0};
    for (int i = -16; i < 16; ++i) EXPECT_EQ(wrapIndex(Wrap::MirroredRepeat, i, 4), expected[((i % 8) + 8) % 8]) << i;
    EXPECT_EQ(wrapIndex(Wrap::MirroredRepeat, -1, 4), 0);
    EXPECT_EQ(wrapIndex(Wrap::MirroredRepeat, 4, 4), 3);
    EXPECT_EQ(wrapIndex(Wrap::MirroredRepeat, -1, 1), 0);
}

// ---- nearest: texel selection at and beyond the edges ---------------------------------------

TEST(TextureNearest, EveryWrapModeAtAndBeyondTheEdges) {
    const Texture tex = row({10, 20, 30, 40});
    struct Case {
        float s;
        int repeat, clamp, mirror;  // expected texel index; -1 = border
        int border;
    };
    // u = 4 s; i = wrap(floor(u)).
    const Case cases[] = {
        {-1.5f, 2, 0, 2, -1},  // u = -6
        {-0.5f, 2, 0, 1, -1},  // u = -2
        {-0.01f, 3, 0, 0, -1},
        {0.0f, 0, 0, 0, 0},
        {0.2499f, 0, 0, 0, 0},
        {0.25f, 1, 1, 1, 1},   // an exact texel boundary belongs to the right texel
        {0.99f, 3, 3, 3, 3},
        {1.0f, 0, 3, 3, -1},   // u = 4
        {1.5f, 2, 3, 1, -1},   // u = 6
    };
    const int reds[4] = {10, 20, 30, 40};
    auto value = [&](int i) { return i < 0 ? 0.25f : red(reds[i]); };
    for (const Case& c : cases) {
        EXPECT_FLOAT_EQ(at(tex, nearestSampler(Wrap::Repeat), c.s).x, value(c.repeat)) << "repeat s=" << c.s;
        EXPECT_FLOAT_EQ(at(tex, nearestSampler(Wrap::ClampToEdge), c.s).x, value(c.clamp)) << "clamp s=" << c.s;
        EXPECT_FLOAT_EQ(at(tex, nearestSampler(Wrap::MirroredRepeat), c.s).x, value(c.mirror)) << "mirror s=" << c.s;
        EXPECT_FLOAT_EQ(at(tex, nearestSampler(Wrap::ClampToBorder), c.s).x, value(c.border)) << "border s=" << c.s;
    }
}

TEST(TextureNearest, BorderColourIsReturnedWhole) {
    const Texture tex = row({10, 20, 30, 40});
    const Vec4 b = at(tex, nearestSampler(Wrap::ClampToBorder), 1.25f);
    EXPECT_EQ(b, (Vec4{0.25f, 0.5f, 0.75f, 1.0f}));
}

// ---- linear: i0 = wrap(floor(u - 1/2)), i1 = wrap(i0 + 1), alpha = frac(u - 1/2) ------------

TEST(TextureLinear, InteriorBlendsTheTwoNearestTexelCentres) {
    const Texture tex = row({10, 20, 30, 40});
    const Sampler sm = linearSampler(Wrap::Repeat);
    EXPECT_NEAR(at(tex, sm, 0.5f).x, 0.5f * (red(20) + red(30)), 1e-6);       // u = 2
    EXPECT_NEAR(at(tex, sm, 0.375f).x, red(20), 1e-6);                         // a texel centre
    EXPECT_NEAR(at(tex, sm, 0.4375f).x, 0.75f * red(20) + 0.25f * red(30), 1e-6);  // u = 1.75
}

TEST(TextureLinear, EveryWrapModeAtTheEdges) {
    const Texture tex = row({10, 20, 30, 40});
    const float b = 0.25f;  // border red
    // s = 0: u - 1/2 = -1/2, i0 = wrap(-1), i1 = 0, alpha = 1/2.
    EXPECT_NEAR(at(tex, linearSampler(Wrap::Repeat), 0.0f).x, 0.5f * (red(40) + red(10)), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToEdge), 0.0f).x, red(10), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::MirroredRepeat), 0.0f).x, red(10), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToBorder), 0.0f).x, 0.5f * (b + red(10)), 1e-6);
    // s = 1: u - 1/2 = 3.5, i0 = 3, i1 = wrap(4).
    EXPECT_NEAR(at(tex, linearSampler(Wrap::Repeat), 1.0f).x, 0.5f * (red(40) + red(10)), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToEdge), 1.0f).x, red(40), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::MirroredRepeat), 1.0f).x, red(40), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToBorder), 1.0f).x, 0.5f * (red(40) + b), 1e-6);
    // Far outside: s = -1.5 -> u - 1/2 = -6.5, i0 = -7, alpha = 1/2.
    EXPECT_NEAR(at(tex, linearSampler(Wrap::Repeat), -1.5f).x, 0.5f * (red(20) + red(30)), 1e-6);  // -7 -> 1, -6 -> 2
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToEdge), -1.5f).x, red(10), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::MirroredRepeat), -1.5f).x, 0.5f * (red(20) + red(30)), 1e-6);  // -7 -> 1, -6 -> 2
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToBorder), -1.5f).x, b, 1e-6);
    // s = 1.5 -> u - 1/2 = 5.5: repeat 5 -> 1, 6 -> 2; mirror 5 -> 2, 6 -> 1.
    EXPECT_NEAR(at(tex, linearSampler(Wrap::Repeat), 1.5f).x, 0.5f * (red(20) + red(30)), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::MirroredRepeat), 1.5f).x, 0.5f * (red(30) + red(20)), 1e-6);
    EXPECT_NEAR(at(tex, linearSampler(Wrap::ClampToEdge), 1.5f).x, red(40), 1e-6);
}

TEST(TextureLinear, WrapsPerAxisIndependently) {
    // 2x2: bottom row (t = 0) 0, 100; top row 200, 250 (red).
    const Texture tex = Texture::fromTexels(2, 2, {packRgba8(0, 0, 0), packRgba8(100, 0, 0), packRgba8(200, 0, 0), packRgba8(250, 0, 0)});
    Sampler sm;
    sm.magFilter = sm.minFilter = Filter::Linear;
    sm.wrapS = Wrap::ClampToEdge;
    sm.wrapT = Wrap::Repeat;
    // s = 0 clamps to column 0; t = 0 repeats: rows 1 and 0 blended equally.
    EXPECT_NEAR(sampleLevel(tex, sm, {0, 0}, 0, true).x, 0.5f * (red(0) + red(200)), 1e-6);
}

TEST(TextureLinear, HugeAndNanCoordinatesStayInRange) {
    const Texture tex = row({10, 20, 30, 40});
    for (float s : {1e20f, -1e20f, NAN, INFINITY}) {
        const Vec4 c = at(tex, linearSampler(Wrap::Repeat), s);
        EXPECT_TRUE(std::isfinite(c.x)) << s;
    }
}

// ---- the mip chain ----------------------------------------------------------------------------

TEST(TextureMip, LevelSizesForNonPowerOfTwo) {
    const auto s = mipLevelSizes(5, 3);
    ASSERT_EQ(s.size(), 3u);
    EXPECT_EQ(s[0], (Vec2i{5, 3}));
    EXPECT_EQ(s[1], (Vec2i{2, 1}));
    EXPECT_EQ(s[2], (Vec2i{1, 1}));
    EXPECT_EQ(mipLevelSizes(256, 256).size(), 9u);
    EXPECT_EQ(mipLevelSizes(1, 1).size(), 1u);
    const auto tall = mipLevelSizes(1, 10);
    ASSERT_EQ(tall.size(), 4u);
    EXPECT_EQ(tall[1], (Vec2i{1, 5}));
    EXPECT_EQ(tall[2], (Vec2i{1, 2}));
    EXPECT_EQ(tall[3], (Vec2i{1, 1}));
    const auto odd = mipLevelSizes(7, 1);
    ASSERT_EQ(odd.size(), 3u);
    EXPECT_EQ(odd[1], (Vec2i{3, 1}));
    // The texture builds exactly these levels.
    const Texture t = Texture::fromTexels(5, 3, std::vector<Rgba8>(15, packRgba8(1, 2, 3)));
    ASSERT_EQ(t.levelCount(), 3);
    EXPECT_EQ(t.level(1).width, 2);
    EXPECT_EQ(t.level(1).height, 1);
    EXPECT_EQ(t.level(2).width, 1);
}

TEST(TextureMip, BoxFilterSplitsTheMiddleTexelOfAnOddRow) {
    // 5 -> 2: destination 0 covers source [0, 2.5), destination 1 covers [2.5, 5).
    const Texture t = row({0, 50, 100, 150, 200});
    EXPECT_EQ(channel(t.level(1).at(0, 0), 0), 40);   // (0 + 50 + 100/2) / 2.5
    EXPECT_EQ(channel(t.level(1).at(1, 0), 0), 160);  // (100/2 + 150 + 200) / 2.5
    EXPECT_EQ(channel(t.level(2).at(0, 0), 0), 100);
}

TEST(TextureMip, BoxFilterAveragesSquareBlocks) {
    const Texture t = Texture::fromTexels(2, 2, {packRgba8(0, 10, 0, 255), packRgba8(100, 10, 0, 255),
                                                 packRgba8(200, 10, 0, 0), packRgba8(100, 10, 0, 0)});
    const Rgba8 c = t.level(1).at(0, 0);
    EXPECT_EQ(channel(c, 0), 100);
    EXPECT_EQ(channel(c, 1), 10);
    EXPECT_EQ(channel(c, 3), 128);  // 127.5 rounds up
    // 3x3 -> 1x1 is the mean of all nine.
    std::vector<Rgba8> nine;
    for (int i = 0; i < 9; ++i) nine.push_back(packRgba8(std::uint8_t(i * 10), 0, 0));
    EXPECT_EQ(channel(Texture::fromTexels(3, 3, nine).level(1).at(0, 0), 0), 40);
    // The public single-step filter agrees with the chain.
    const TextureLevel l = boxDownsample(row({0, 50, 100, 150, 200}).level(0), 2, 1, ColorSpace::Linear);
    EXPECT_EQ(channel(l.at(1, 0), 0), 160);
}

TEST(TextureMip, SrgbLevelsAreAveragedInLinearLight) {
    const Texture t = Texture::fromTexels(2, 1, {packRgba8(0, 0, 0), packRgba8(255, 255, 255)}, ColorSpace::Srgb);
    EXPECT_NEAR(t.texel(1, 0, 0).x, 0.5f, 0.01f);
    // Linear interpretation: the raw mean.
    const Texture l = Texture::fromTexels(2, 1, {packRgba8(0, 0, 0), packRgba8(255, 255, 255)});
    EXPECT_NEAR(l.texel(1, 0, 0).x, 128.0f / 255.0f, 1e-6);
}

// ---- level of detail ------------------------------------------------------------------------

TEST(TextureLod, FromDerivatives) {
    const Texture tex = pixelChecker(64);
    const float d = 1.0f / 64.0f;
    EXPECT_NEAR(lodFromDerivatives(tex, {d, 0}, {0, d}), 0.0f, 1e-6);            // 1:1
    EXPECT_NEAR(lodFromDerivatives(tex, {4 * d, 0}, {0, 4 * d}), 2.0f, 1e-6);    // 4x minified
    EXPECT_NEAR(lodFromDerivatives(tex, {4 * d, 0}, {0, d}), 2.0f, 1e-6);        // the longer axis
    EXPECT_NEAR(lodFromDerivatives(tex, {0.5f * d, 0}, {0, 0.5f * d}), -1.0f, 1e-6);  // magnified
    EXPECT_NEAR(lodFromDerivatives(tex, {3 * d, 4 * d}, {0, 0}, LodMode::Exact), std::log2(5.0f), 1e-6);  // a length
    // llvmpipe: the same length squared (25) through the piecewise-linear log2: (4 + 9/16) / 2.
    EXPECT_NEAR(lodFromDerivatives(tex, {3 * d, 4 * d}, {0, 0}, LodMode::Llvmpipe), 0.5f * (4 + 0.5625f), 1e-6);
    // llvmpipe's piecewise-linear log2 between powers of two: rho = 1.5 -> fastLog2(2.25) / 2.
    EXPECT_NEAR(lodFromDerivatives(tex, {1.5f * d, 0}, {0, 0}, LodMode::Llvmpipe), 0.5f * (1 + 0.125f), 1e-6);
    EXPECT_NEAR(lodFromDerivatives(tex, {1.5f * d, 0}, {0, 0}, LodMode::Exact), std::log2(1.5f), 1e-6);
    EXPECT_TRUE(std::isinf(lodFromDerivatives(tex, {0, 0}, {0, 0})));
    // Scaled by the texture's own size per axis.
    const Texture wide = Texture::fromTexels(128, 32, std::vector<Rgba8>(128 * 32, 0));
    EXPECT_NEAR(lodFromDerivatives(wide, {0, 1.0f / 32}, {1.0f / 128, 0}), 0.0f, 1e-6);
}

TEST(TextureLod, OneToOneMagnifiesAndFourXUsesLevelTwo) {
    // 16x16 1-texel checker: level 0 alternates, every level from 1 on is mid grey.
    const Texture tex = pixelChecker(16);
    Sampler sm;
    sm.magFilter = Filter::Nearest;
    sm.minFilter = Filter::NearestMipmapNearest;
    const float d = 1.0f / 16.0f;
    const Vec2 uv{0.5f / 16, 0.5f / 16};  // the centre of texel (0, 0), white
    EXPECT_FLOAT_EQ(sample(tex, sm, uv, {d, 0}, {0, d}).x, 1.0f);
    EXPECT_NEAR(sample(tex, sm, uv, {4 * d, 0}, {0, 4 * d}).x, 128.0f / 255.0f, 1e-6);
}

TEST(TextureLod, BiasAndClamp) {
    const Texture tex = pixelChecker(16);
    Sampler sm;
    sm.magFilter = Filter::Nearest;
    sm.minFilter = Filter::NearestMipmapNearest;
    const Vec2 uv{0.5f / 16, 0.5f / 16};
    sm.maxLod = 0.25f;  // never leaves level 0
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 3.0f).x, 1.0f);
    sm.maxLod = 1000;
    sm.lodBias = 2.0f;  // a 1:1 mapping biased to level 2
    EXPECT_NEAR(sampleLod(tex, sm, uv, 0.0f).x, 128.0f / 255.0f, 1e-6);
    sm.lodBias = 0;
    sm.maxLevel = 0;  // only level 0 exists for sampling
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 3.0f).x, 1.0f);
}

TEST(TextureLod, NearestMipmapLevelSelectionRoundsHalfDown) {
    // Distinct levels: a 1-texel checker on 8x8 has level 0 alternating; paint levels apart
    // with a gradient texture instead: texel value depends on the level through averaging.
    std::vector<Rgba8> t(8 * 8);
    for (int j = 0; j < 8; ++j)
        for (int i = 0; i < 8; ++i) t[std::size_t(j * 8 + i)] = packRgba8(std::uint8_t(i * 32), 0, 0);
    const Texture tex = Texture::fromTexels(8, 8, t);
    // Level k texel 0 red: level 0: 0, level 1: 16, level 2: 48, level 3: 112.
    Sampler sm;
    sm.magFilter = Filter::Nearest;
    sm.minFilter = Filter::NearestMipmapNearest;
    const Vec2 uv{0.01f, 0.01f};
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 0.5f).x, red(0));
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 0.51f).x, red(16));
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 1.5f).x, red(16));
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 1.51f).x, red(48));
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 9.0f).x, red(112));  // clamped to the last level
}

TEST(TextureLod, FastLog2IsPiecewiseLinear) {
    EXPECT_FLOAT_EQ(fastLog2(1.0f), 0.0f);
    EXPECT_FLOAT_EQ(fastLog2(8.0f), 3.0f);
    EXPECT_FLOAT_EQ(fastLog2(0.25f), -2.0f);
    EXPECT_FLOAT_EQ(fastLog2(3.0f), 1.5f);   // 2 * 1.5: 1 + 0.5
    EXPECT_FLOAT_EQ(fastLog2(0.75f), -0.5f); // 0.5 * 1.5
    EXPECT_TRUE(std::isinf(fastLog2(0.0f)));
}

TEST(TextureLod, MagnificationIsLambdaAtMostZero) {
    const Texture tex = pixelChecker(4);
    Sampler sm;
    sm.magFilter = Filter::Linear;
    sm.minFilter = Filter::NearestMipmapNearest;
    const Vec2 uv{0.25f, 0.125f};  // between texels (0,0) white and (1,0) black
    // lambda = 0: magnification, bilinear: the mean of white and black.
    EXPECT_NEAR(sampleLod(tex, sm, uv, 0.0f).x, 0.5f, 1e-6);
    // lambda = 0.4 > c = 0 (GL 3.1+, llvmpipe): minification, level 0 nearest: texel (1, 0).
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 0.4f).x, 0.0f);
}

TEST(TextureTrilinear, BlendsAdjacentLevelsByTheFraction) {
    const Texture tex = pixelChecker(4);  // level 0 alternates, level 1 and 2 are 128
    Sampler sm;
    sm.magFilter = Filter::Linear;
    sm.minFilter = Filter::LinearMipmapLinear;
    const Vec2 uv{0.125f, 0.125f};  // the centre of texel (0, 0): level 0 bilinear gives white
    const float grey = 128.0f / 255.0f;
    EXPECT_NEAR(sampleLod(tex, sm, uv, 0.25f).x, 0.75f * 1.0f + 0.25f * grey, 1e-6);
    EXPECT_NEAR(sampleLod(tex, sm, uv, 0.75f).x, 0.25f * 1.0f + 0.75f * grey, 1e-6);
    EXPECT_NEAR(sampleLod(tex, sm, uv, 1.0f).x, grey, 1e-6);
    EXPECT_NEAR(sampleLod(tex, sm, uv, 5.0f).x, grey, 1e-6);
    EXPECT_FLOAT_EQ(sampleLod(tex, sm, uv, 0.0f).x, 1.0f);  // lambda <= 0 magnifies
    // The same through the derivatives: rho = 2^0.25.
    sm.lodMode = LodMode::Exact;
    const float d = std::pow(2.0f, 0.25f) / 4.0f;
    EXPECT_NEAR(sample(tex, sm, uv, {d, 0}, {0, d}).x, 0.75f + 0.25f * grey, 1e-5);
}

TEST(TextureAnisotropic, KeepsDetailAlongTheMinorAxis) {
    // Horizontal stripes 4 texels high: constant along s, alternating along t.
    std::vector<Rgba8> t(64 * 64);
    for (int j = 0; j < 64; ++j)
        for (int i = 0; i < 64; ++i) t[std::size_t(j * 64 + i)] = (j / 4) % 2 == 0 ? packRgba8(255, 255, 255) : packRgba8(0, 0, 0);
    const Texture tex = Texture::fromTexels(64, 64, t);
    Sampler sm;
    sm.minFilter = Filter::LinearMipmapLinear;
    const Vec2 uv{0.3f, 2.0f / 64};           // inside a white stripe, 2 texels from its edges
    const Vec2 dx{8.0f / 64, 0}, dy{0, 1.0f / 64};  // 8 texels across s per pixel, 1 along t
    const float iso = sample(tex, sm, uv, dx, dy).x;
    sm.maxAnisotropy = 8;
    const float aniso = sample(tex, sm, uv, dx, dy).x;
    EXPECT_NEAR(iso, 0.5f, 0.05f);  // level 3: the stripes are averaged away
    EXPECT_GT(aniso, 0.95f);        // 8 probes along s at level 0: the stripe stays white
    // An isotropic footprint is unchanged by the option.
    const Vec2 dd{8.0f / 64, 0}, de{0, 8.0f / 64};
    sm.maxAnisotropy = 1;
    const float a = sample(tex, sm, uv, dd, de).x;
    sm.maxAnisotropy = 16;
    EXPECT_FLOAT_EQ(sample(tex, sm, uv, dd, de).x, a);
}

// ---- images and procedural textures --------------------------------------------------------

TEST(TextureImage, TZeroIsTheBottomRowOfAPng) {
    // File order: row 0 (top) red, green; row 1 (bottom) blue, white.
    Image8 img{2, 2, {packRgba8(255, 0, 0), packRgba8(0, 255, 0), packRgba8(0, 0, 255), packRgba8(255, 255, 255)}};
    const std::string path = (std::filesystem::temp_directory_path() / "prism_texture_test_rows.png").string();
    writeImage(path, img);
    const Texture tex = Texture::load(path);
    std::filesystem::remove(path);
    ASSERT_EQ(tex.width(), 2);
    ASSERT_EQ(tex.height(), 2);
    EXPECT_EQ(tex.texel(0, 0, 0), (Vec4{0, 0, 1, 1}));  // t = 0: the image's bottom-left, blue
    EXPECT_EQ(tex.texel(0, 0, 1), (Vec4{1, 0, 0, 1}));  // t = 1 side: the top-left, red
    Sampler sm;
    sm.magFilter = Filter::Nearest;
    EXPECT_EQ(sampleLevel(tex, sm, {0.25f, 0.25f}, 0, false), (Vec4{0, 0, 1, 1}));
    EXPECT_EQ(sampleLevel(tex, sm, {0.75f, 0.75f}, 0, false), (Vec4{0, 1, 0, 1}));
}

TEST(TextureImage, ColourSpaces) {
    Image8 img{1, 1, {packRgba8(128, 128, 128, 128)}};
    EXPECT_FLOAT_EQ(Texture::fromImage(img).texel(0, 0, 0).x, 128.0f / 255.0f);  // GL: raw values
    const Vec4 s = Texture::fromImage(img, ColorSpace::Srgb).texel(0, 0, 0);
    EXPECT_NEAR(s.x, 0.2158f, 1e-4);
    EXPECT_FLOAT_EQ(s.w, 128.0f / 255.0f);  // alpha is never decoded
    EXPECT_THROW(Texture::load("/nonexistent/prism.png"), Error);
    EXPECT_THROW(Texture::fromTexels(0, 4, {}), Error);
    EXPECT_THROW(Texture::fromTexels(2, 2, {0, 0, 0}), Error);
}

TEST(TextureImage, EmptyTextureSamplesWhite) {
    EXPECT_EQ(sample(Texture{}, Sampler{}, {0.3f, 0.3f}, {0, 0}, {0, 0}), (Vec4{1, 1, 1, 1}));
    EXPECT_EQ(sample(TextureMap{}, {0.3f, 0.3f}, {0, 0}, {0, 0}), (Vec4{1, 1, 1, 1}));
}

TEST(TextureProcedural, Checker) {
    const Texture t = checkerTexture(8, 8, 2, 2, {1, 0, 0, 1}, {0, 0, 1, 1});
    EXPECT_EQ(t.texel(0, 0, 0), (Vec4{1, 0, 0, 1}));
    EXPECT_EQ(t.texel(0, 3, 3), (Vec4{1, 0, 0, 1}));
    EXPECT_EQ(t.texel(0, 4, 0), (Vec4{0, 0, 1, 1}));
    EXPECT_EQ(t.texel(0, 0, 4), (Vec4{0, 0, 1, 1}));
    EXPECT_EQ(t.texel(0, 4, 4), (Vec4{1, 0, 0, 1}));
    EXPECT_EQ(t.levelCount(), 4);
}

TEST(TextureProcedural, GridTilesSeamlessly) {
    const Texture t = gridTexture(32, 32, 4, 4, 2, {1, 1, 1, 1}, {0, 0, 0, 1});
    EXPECT_EQ(t.texel(0, 0, 0), (Vec4{1, 1, 1, 1}));
    EXPECT_EQ(t.texel(0, 1, 5), (Vec4{1, 1, 1, 1}));
    EXPECT_EQ(t.texel(0, 8, 3), (Vec4{1, 1, 1, 1}));
    EXPECT_EQ(t.texel(0, 9, 20), (Vec4{1, 1, 1, 1}));
    EXPECT_EQ(t.texel(0, 3, 3), (Vec4{0, 0, 0, 1}));
    EXPECT_EQ(t.texel(0, 31, 31), (Vec4{0, 0, 0, 1}));  // no line on the far edges
    EXPECT_EQ(t.texel(0, 10, 12), (Vec4{0, 0, 0, 1}));
}

TEST(TextureProcedural, UvTestShowsOrientation) {
    const Texture t = uvTestTexture(256, 8);  // 32-texel cells
    auto px = [&](int cx, int cy, double fx, double fy) {
        return t.texel(0, int(cx * 32 + fx * 32), int(cy * 32 + fy * 32));
    };
    // Cell colours: red grows with s, green with t.
    const Vec4 c00 = px(0, 0, 0.1, 0.1), c50 = px(5, 0, 0.1, 0.1), c05 = px(0, 5, 0.1, 0.1);
    EXPECT_NEAR(c00.x, 0.5f / 8, 0.01f);
    EXPECT_NEAR(c50.x, 5.5f / 8, 0.01f);
    EXPECT_NEAR(c05.y, 5.5f / 8, 0.01f);
    EXPECT_NEAR(c05.x, 0.5f / 8, 0.01f);
    // The origin cell's outline is white, other outlines dark.
    EXPECT_EQ(t.texel(0, 0, 0), (Vec4{1, 1, 1, 1}));
    EXPECT_LT(t.texel(0, 64, 64).x, 0.1f);
    // The "F": its top bar reaches +s at the +t end; at the -t end only the stem (on -s).
    const Vec4 white{1, 1, 1, 1};
    EXPECT_EQ(px(2, 2, 0.65, 0.77), white);
    EXPECT_NE(px(2, 2, 0.65, 0.23), white);
    EXPECT_EQ(px(2, 2, 0.33, 0.23), white);
    EXPECT_NE(px(2, 2, 0.69, 0.23), white);
}
