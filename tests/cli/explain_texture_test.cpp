// prism explain texture: the printed figures against the library's sampler and hand-computed
// cases, and explainSample's parts against sample() itself.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "prism/image/image_io.h"
#include "prism/shading/texcoords.h"
#include "prism/shading/texture_explain.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {

nlohmann::json runJson(std::vector<std::string> args) {
    args.insert(args.begin(), {"explain", "texture"});
    args.push_back("--json");
    const auto r = runCli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

Vec4 jsonVec4(const nlohmann::json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>(), j[3].get<float>()}; }

Texture randomTexture(int w, int h, unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<Rgba8> texels(std::size_t(w) * std::size_t(h));
    for (auto& t : texels) t = Rgba8(rng());
    return Texture::fromTexels(w, h, std::move(texels));
}

/// The explanation's parts recombined: the weighted texels of each level, the levels blended.
Vec4 recombine(const SampleExplanation& e) {
    Vec4 levels[2];
    for (std::size_t k = 0; k < e.levels.size(); ++k) {
        Vec4 sum{0, 0, 0, 0};
        for (int q = 0; q < e.levels[k].count; ++q) sum += e.levels[k].values[q] * e.levels[k].weights[q];
        levels[k] = sum;
    }
    return e.levels.size() == 2 ? levels[0] + (levels[1] - levels[0]) * e.levelBlend : levels[0];
}

void expectNear(const Vec4& a, const Vec4& b, float tol, const std::string& what) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tol) << what << " channel " << c;
}

}  // namespace

TEST(TextureExplain, PartsAddUpToTheSamplersResult) {
    // A non-power-of-two texture (5x3 -> 2x1 -> 1x1), every wrap and filter, random coordinates
    // and derivatives: each level's weighted texels give sampleLevel's colour, the levels blend
    // to sample()'s, and the colour carried is sample()'s own.
    const Texture tex = randomTexture(5, 3, 7);
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> coord(-2.5f, 2.5f), deriv(-0.8f, 0.8f);
    const Wrap wraps[] = {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat, Wrap::ClampToBorder};
    const Filter filters[] = {Filter::Nearest, Filter::Linear, Filter::NearestMipmapNearest, Filter::LinearMipmapNearest,
                              Filter::NearestMipmapLinear, Filter::LinearMipmapLinear};
    int minified = 0, blended = 0;
    for (int i = 0; i < 2000; ++i) {
        Sampler s;
        s.wrapS = wraps[i % 4];
        s.wrapT = wraps[(i / 4) % 4];
        s.minFilter = filters[(i / 16) % 6];
        s.magFilter = i % 2 ? Filter::Linear : Filter::Nearest;
        s.borderColor = {0.25f, 0.5f, 0.75f, 1};
        s.lodMode = i % 3 ? LodMode::Llvmpipe : LodMode::Exact;
        const Vec2 uv{coord(rng), coord(rng)}, dx{deriv(rng), deriv(rng)}, dy{deriv(rng), deriv(rng)};
        const SampleExplanation e = explainSample(tex, s, uv, dx, dy);
        EXPECT_EQ(e.color, sample(tex, s, uv, dx, dy));
        EXPECT_EQ(e.lambdaBase, lodFromDerivatives(tex, dx, dy, s.lodMode));
        for (const auto& L : e.levels) EXPECT_EQ(L.color, sampleLevel(tex, s, uv, L.level, L.linear));
        expectNear(recombine(e), e.color, 2e-6f, "sample");
        minified += !e.magnified;
        blended += e.levels.size() == 2;
        // The same through sampleLod with a given lambda.
        const float lambda = deriv(rng) * 4;
        const SampleExplanation g = explainSampleLod(tex, s, uv, lambda);
        EXPECT_EQ(g.color, sampleLod(tex, s, uv, lambda));
        expectNear(recombine(g), g.color, 2e-6f, "sampleLod");
    }
    EXPECT_GT(minified, 300);  // both branches were exercised
    EXPECT_GT(blended, 100);
}

TEST(TextureExplain, WrapCoordinateByHandAndAsWrapIndexSeesIt) {
    EXPECT_NEAR(wrapCoordinate(Wrap::Repeat, 1.3f), 0.3f, 1e-6f);
    EXPECT_NEAR(wrapCoordinate(Wrap::Repeat, -0.2f), 0.8f, 1e-6f);
    EXPECT_NEAR(wrapCoordinate(Wrap::MirroredRepeat, 1.3f), 0.7f, 1e-6f);
    EXPECT_NEAR(wrapCoordinate(Wrap::MirroredRepeat, 2.3f), 0.3f, 1e-6f);
    EXPECT_NEAR(wrapCoordinate(Wrap::MirroredRepeat, -0.2f), 0.2f, 1e-6f);
    EXPECT_EQ(wrapCoordinate(Wrap::ClampToEdge, 1.3f), 1.0f);
    EXPECT_EQ(wrapCoordinate(Wrap::ClampToBorder, -0.5f), 0.0f);
    // Nearest texels: the texel holding the wrapped coordinate is the wrapped texel index
    // (away from texel edges, where either side is a fair answer).
    for (Wrap w : {Wrap::Repeat, Wrap::MirroredRepeat, Wrap::ClampToEdge})
        for (int size : {1, 3, 4, 7})
            for (float s = -3.05f; s < 3.0f; s += 0.1f) {
                const float u = s * float(size);
                if (std::abs(u - std::round(u)) < 1e-3f) continue;
                const int expected = wrapIndex(w, int(std::floor(u)), size);
                const int got = std::min(size - 1, int(std::floor(wrapCoordinate(w, s) * float(size))));
                EXPECT_EQ(got, expected) << "size " << size << " s " << s;
            }
}

TEST(ExplainTexture, RepeatAndMirrorOfTheCoordinates) {
    const auto r = runCli({"explain", "texture", "--uv", "1.3,-0.2", "--size", "4x4", "--wrap", "repeat", "--filter", "linear"});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("s = 1.3 -> repeat: s - floor(s) = 0.3\n"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("t = -0.2 -> repeat: t - floor(t) = 0.8\n"), std::string::npos) << r.out;
    // u = 5.2: floor(4.7) = 4 -> texels 0 and 1, a = 0.7; v = -0.8: floor(-1.3) = -2 -> 2 and 3, b = 0.7.
    EXPECT_NE(r.out.find("texel (0, 2)  weight (1-a)(1-b) = 0.09"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("texel (1, 3)  weight ab         = 0.49"), std::string::npos) << r.out;
    const auto m = runCli({"explain", "texture", "--uv", "1.3,0.5", "--wrap", "mirror", "--filter", "nearest"});
    ASSERT_EQ(m.status, 0) << m.err;
    EXPECT_NE(m.out.find("s = 1.3 -> mirror: frac(s) on even periods, 1 - frac(s) on odd ones = 0.7\n"), std::string::npos)
        << m.out;
    // u = 5.2 -> texel 5 mirrored in a 4-wide texture is texel 2 (= floor(0.7 * 4)).
    EXPECT_NE(m.out.find("nearest: floor(u) = 5, wrap(5) = 2 (mirror)"), std::string::npos) << m.out;
    const auto j = runJson({"--uv", "1.3,0.5", "--wrap", "mirror", "--filter", "nearest"});
    EXPECT_NEAR(j["wrap"]["s"]["wrapped"].get<double>(), 0.7, 1e-6);
    EXPECT_EQ(j["levels"][0]["texels"][0]["i"], 2);
}

TEST(ExplainTexture, BilinearAtATexelCentreIsThatTexel) {
    // (0.375, 0.625) on 4x4 is the centre of texel (1, 2): weight 1 on it, and the gradient's
    // texel (1, 2) is (85, 170, 0, 255).
    const auto j = runJson({"--uv", "0.375,0.625"});
    const auto& L = j["levels"][0];
    EXPECT_EQ(L["texels"][0]["i"], 1);
    EXPECT_EQ(L["texels"][0]["j"], 2);
    EXPECT_EQ(L["texels"][0]["weight"].get<double>(), 1.0);
    for (int k = 1; k < 4; ++k) EXPECT_EQ(L["texels"][k]["weight"].get<double>(), 0.0);
    expectNear(jsonVec4(j["color"]), {85 / 255.0f, 170 / 255.0f, 0, 1}, 1e-6f, "texel centre");
    EXPECT_TRUE(j["lod"]["magnified"].get<bool>());
    const auto r = runCli({"explain", "texture", "--uv", "0.375,0.625"});
    EXPECT_NE(r.out.find("prism::sample gives (0.333333, 0.666667, 0, 1) [85 170 0 255]"), std::string::npos) << r.out;
}

TEST(ExplainTexture, MatchesTheLibraryOnAnImageFile) {
    // A random 8x8 PNG, trilinear with derivatives: the printed lambda, levels and colour are
    // those of the library on the same file.
    const std::string dir = prism::test::scratchDir("explain_texture_file");
    Image8 img{8, 8, std::vector<Rgba8>(64)};
    std::mt19937 rng(3);
    for (auto& p : img.pixels) p = Rgba8(rng()) | 0xff000000u;
    const std::string file = dir + "/noise.png";
    writeImage(file, img);
    const Texture tex = Texture::load(file);
    Sampler s;
    s.minFilter = Filter::LinearMipmapLinear;
    s.wrapS = Wrap::ClampToEdge;
    const Vec2 uv{0.41f, 0.77f}, dx{0.3f, 0.05f}, dy{-0.02f, 0.2f};
    const auto j = runJson({"--texture", file, "--uv", "0.41,0.77", "--filter", "trilinear", "--wrap-s", "clamp", "--duv",
                            "0.3,0.05,-0.02,0.2"});
    const float lambda = lodFromDerivatives(tex, dx, dy);
    EXPECT_FLOAT_EQ(j["lod"]["lambda"].get<float>(), lambda);
    ASSERT_EQ(j["levels"].size(), 2u);
    EXPECT_EQ(j["levels"][0]["level"], int(std::floor(lambda)));
    EXPECT_FLOAT_EQ(j["lod"]["level_blend"].get<float>(), lambda - std::floor(lambda));
    EXPECT_EQ(jsonVec4(j["color"]), sample(tex, s, uv, dx, dy));
    // By hand: rho^2 = max((0.3*8)^2 + (0.05*8)^2, (0.02*8)^2 + (0.2*8)^2) = 5.76 + 0.16 = 5.92.
    EXPECT_NEAR(j["lod"]["rho2"].get<double>(), 5.92, 1e-5);
    EXPECT_EQ(j["texture"]["levels"], 4);
}

TEST(ExplainTexture, TrilinearBlendsTwoLevelsByFracLambda) {
    // A 16x16 checkerboard of 4x4 cells: lambda 1.5 -> levels 1 (8x8) and 2 (4x4), half each.
    const auto j = runJson({"--uv", "0.5,0.5", "--checker", "4", "--size", "16x16", "--filter", "trilinear", "--lod", "1.5"});
    ASSERT_EQ(j["levels"].size(), 2u);
    EXPECT_EQ(j["levels"][0]["level"], 1);
    EXPECT_EQ(j["levels"][0]["width"], 8);
    EXPECT_EQ(j["levels"][1]["level"], 2);
    EXPECT_EQ(j["lod"]["level_blend"].get<double>(), 0.5);
    const Texture tex = checkerTexture(16, 16, 4, 4);
    Sampler s;
    s.minFilter = Filter::LinearMipmapLinear;
    EXPECT_EQ(jsonVec4(j["color"]), sampleLod(tex, s, {0.5f, 0.5f}, 1.5f));
    // nearest-mipmap-nearest at lambda 1.5: d = ceil(1.5 + 1/2) - 1 = 1.
    const auto n = runJson({"--uv", "0.5,0.5", "--size", "16x16", "--filter", "nearest-mipmap-nearest", "--lod", "1.5"});
    ASSERT_EQ(n["levels"].size(), 1u);
    EXPECT_EQ(n["levels"][0]["level"], 1);
    // A border texel takes the border colour.
    const auto b = runJson({"--uv", "-0.1,0.5", "--wrap", "border", "--border", "1,0,1,1", "--filter", "nearest"});
    EXPECT_TRUE(b["levels"][0]["texels"][0]["border"].get<bool>());
    EXPECT_EQ(jsonVec4(b["color"]), (Vec4{1, 0, 1, 1}));
}

TEST(ExplainTexture, SphericalAndCylindricalMapping) {
    // +z faces the default camera: s = 1/2; the equator: t = 1/2.
    auto j = runJson({"--map", "sphere", "--point", "0,0,1"});
    EXPECT_FLOAT_EQ(j["uv"][0].get<float>(), 0.5f);
    EXPECT_FLOAT_EQ(j["uv"][1].get<float>(), 0.5f);
    // +x: theta = 3 pi / 2 from the seam at -z (counter-clockwise seen from +y): s = 3/4.
    j = runJson({"--map", "sphere", "--point", "1,0,0"});
    EXPECT_NEAR(j["uv"][0].get<double>(), 0.75, 1e-6);
    EXPECT_EQ(j["uv"][0].get<float>(), sphericalUV({1, 0, 0}).x);
    // The north pole: on the axis, t = 1.
    j = runJson({"--map", "sphere", "--point", "0,2,0"});
    EXPECT_TRUE(j["on_axis"].get<bool>());
    EXPECT_FLOAT_EQ(j["uv"][1].get<float>(), 1.0f);
    // A frame of its own: the library's answer.
    j = runJson({"--map", "sphere", "--point", "0.3,-0.4,2", "--center", "0,0,1", "--axis", "0,0,1", "--seam", "1,0,0"});
    const Vec2 lib = sphericalUV({0.3f, -0.4f, 2}, UvFrame{{0, 0, 1}, {0, 0, 1}, {1, 0, 0}});
    EXPECT_EQ(j["uv"][0].get<float>(), lib.x);
    EXPECT_EQ(j["uv"][1].get<float>(), lib.y);
    // A triangle across the seam: its corners just past s = 0 move to s + 1.
    j = runJson({"--map", "sphere", "--point", "0,0,-1", "--triangle", "-0.1,0,-1;0.1,0,-1;0,0.5,-0.8"});
    const auto& tri = j["triangle"];
    EXPECT_LT(tri[0]["raw_uv"][0].get<double>(), 0.1);
    EXPECT_GT(tri[1]["raw_uv"][0].get<double>(), 0.9);
    EXPECT_NEAR(tri[0]["uv"][0].get<double>(), tri[0]["raw_uv"][0].get<double>() + 1, 1e-6);
    EXPECT_EQ(tri[1]["uv"][0].get<double>(), tri[1]["raw_uv"][0].get<double>());
    // A pole corner takes the mean s of the others.
    j = runJson({"--map", "sphere", "--point", "0,1,0", "--triangle", "0,1,0;0.5,0.5,0.5;0.5,0.5,-0.5"});
    EXPECT_NEAR(j["triangle"][0]["uv"][0].get<double>(),
                (j["triangle"][1]["uv"][0].get<double>() + j["triangle"][2]["uv"][0].get<double>()) / 2, 1e-6);
    // Cylinder: height 0.5 of 2 -> t = 1/4.
    j = runJson({"--map", "cylinder", "--point", "0,0.5,1", "--height", "2"});
    EXPECT_FLOAT_EQ(j["uv"][0].get<float>(), 0.5f);
    EXPECT_FLOAT_EQ(j["uv"][1].get<float>(), 0.25f);
    const auto r = runCli({"explain", "texture", "--map", "sphere", "--point", "1,0,0"});
    EXPECT_NE(r.out.find("prism::sphericalUV gives (s, t) = (0.75, 0.5)"), std::string::npos) << r.out;
}

TEST(ExplainTexture, BadArgumentsAreClearErrors) {
    auto fails = [](std::vector<std::string> args, int status, const std::string& message) {
        args.insert(args.begin(), {"explain", "texture"});
        const auto r = runCli(args);
        EXPECT_EQ(r.status, status) << r.out;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
    };
    fails({}, 2, "--uv S,T is required");
    fails({"--uv", "0.5"}, 2, "expected 2 comma-separated numbers");
    fails({"--uv", "0.5,0.5", "--wrap", "wrap"}, 2, "'wrap' is not a wrap mode");
    fails({"--uv", "0.5,0.5", "--filter", "cubic"}, 2, "'cubic' is not a filter");
    fails({"--uv", "0.5,0.5", "--size", "0x4"}, 2, "each side must be an integer");
    fails({"--uv", "0.5,0.5", "--size", "4"}, 2, "expected WxH");
    fails({"--uv", "0.5,0.5", "--lod", "1", "--duv", "0,0,0,0"}, 2, "not both");
    fails({"--uv", "0.5,0.5", "--texture", "/nonexistent/t.png"}, 1, "/nonexistent/t.png");
    fails({"--map", "sphere"}, 2, "--map needs --point");
    fails({"--map", "cone", "--point", "0,0,1"}, 2, "'cone' is not a mapping");
    fails({"--map", "sphere", "--point", "0,0,1", "--axis", "0,0,0"}, 1, "the axis has zero length");
    fails({"--map", "sphere", "--point", "0,0,1", "--triangle", "0,0,0;1,1,1"}, 2, "expected three points");
    fails({"--point", "0,0,1"}, 2, "need --map");
    fails({"--uv", "0.5,0.5", "--frobnicate"}, 2, "unknown option '--frobnicate'");
}
