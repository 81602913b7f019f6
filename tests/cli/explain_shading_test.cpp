// prism explain shade --triangle: flat vs Gouraud vs Phong at a barycentric point, against
// blinnPhong called the three ways and a hand-computed case.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>

#include "prism/geometry/normals.h"
#include "prism/shading/illumination.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {

/// The three numbers after `label` ... "= (" in the output.
Vec3 printed(const std::string& out, const std::string& label) {
    const auto at = out.find(label);
    EXPECT_NE(at, std::string::npos) << label << " in\n" << out;
    if (at == std::string::npos) return {NAN, NAN, NAN};
    static const std::regex re(R"(\(([-0-9.e+]+), ([-0-9.e+]+), ([-0-9.e+]+)\))");
    std::smatch m;
    const std::string rest = out.substr(at + label.size());
    EXPECT_TRUE(std::regex_search(rest, m, re)) << rest;
    return {std::stof(m[1]), std::stof(m[2]), std::stof(m[3])};
}

void expectNear(const Vec3& a, const Vec3& b, const std::string& what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 2e-6f * std::max(1.0f, std::abs(b[c]))) << what << " channel " << c;
}

}  // namespace

TEST(ExplainShadingModes, FlatGouraudPhongAgainstBlinnPhong) {
    const auto r = runCli({"explain", "shade", "--triangle", "-1,-1,0;1,-1,0;0,1,0", "--normals",
                           "-0.5,-0.5,1;0.5,-0.5,1;0,0.5,1", "--bary", "0.3,0.3,0.4", "--light", "0,0,3,1",
                           "--light-color", "0.6,0.6,0.6", "--mat-diffuse", "0.5,0.5,0.5", "--mat-specular", "1,1,1",
                           "--shininess", "50"});
    ASSERT_EQ(r.status, 0) << r.err;
    const Vec3 v[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    const Vec3 n[3] = {normalize(Vec3(-0.5f, -0.5f, 1)), normalize(Vec3(0.5f, -0.5f, 1)), normalize(Vec3(0, 0.5f, 1))};
    const float l[3] = {0.3f, 0.3f, 0.4f};
    Light light;
    light.position = {0, 0, 3, 1};
    light.diffuse = light.specular = {0.6f, 0.6f, 0.6f};
    Material m;
    m.diffuse = {0.5f, 0.5f, 0.5f};
    m.specular = {1, 1, 1};
    m.shininess = 50;
    const SurfaceColors sc = SurfaceColors::of(m);
    const std::vector<Light> lights = {light};
    const LightModel model;
    const Vec3 eye(0, 0, 5);
    const Vec3 flat = blinnPhong((v[0] + v[1] + v[2]) / 3.0f, faceNormal(v[0], v[1], v[2]), eye, sc, lights, model);
    Vec3 gouraud{0, 0, 0};
    for (int k = 0; k < 3; ++k) gouraud += blinnPhong(v[k], n[k], eye, sc, lights, model) * l[k];
    const Vec3 p = v[0] * l[0] + v[1] * l[1] + v[2] * l[2];
    const Vec3 phong = blinnPhong(p, normalize(n[0] * l[0] + n[1] * l[1] + n[2] * l[2]), eye, sc, lights, model);
    expectNear(printed(r.out, "colour (every pixel of the face)"), flat, "flat");
    expectNear(printed(r.out, "  colour = 0.3 c0 + 0.3 c1 + 0.4 c2"), gouraud, "gouraud");
    expectNear(printed(r.out, "colour = blinnPhong(p, n)"), phong, "phong");
    // The highlight sits near the point and between the vertices: Phong sees it, Gouraud not.
    EXPECT_GT(phong.x - gouraud.x, 0.3f);
    EXPECT_NE(r.out.find("Gouraud - Phong " + std::to_string(std::lround(255 * std::abs(gouraud.x - phong.x)))), std::string::npos)
        << r.out;
}

TEST(ExplainShadingModes, AllEqualWithoutSpecularUnderADirectionalLight) {
    // Face normals everywhere, a directional light, no specular: every term is constant over the
    // face, so the three modes agree: ka Ia + kd Ld (n . l) = 0.2 * 0.2 + 0.8 * 1 / sqrt(3).
    const auto r = runCli({"explain", "shade", "--triangle", "0,0,0;2,0,0;0,2,0", "--bary", "0.2,0.5,0.3"});
    ASSERT_EQ(r.status, 0) << r.err;
    const float expected = 0.04f + 0.8f / std::sqrt(3.0f);
    for (const char* label : {"colour (every pixel of the face)", "  colour = 0.2 c0", "colour = blinnPhong(p, n)"})
        expectNear(printed(r.out, label), Vec3(expected), label);
    const auto g = runCli({"explain", "shade", "--triangle", "0,0,0;2,0,0;0,2,0", "--mode", "gouraud"});
    ASSERT_EQ(g.status, 0) << g.err;
    EXPECT_EQ(g.out.find("flat:"), std::string::npos);
    EXPECT_NE(g.out.find("Gouraud:"), std::string::npos);
}

TEST(ExplainShadingModes, BadArgumentsAreClearErrors) {
    auto fails = [](std::vector<std::string> args, const std::string& message) {
        args.insert(args.begin(), {"explain", "shade"});
        const auto r = runCli(args);
        EXPECT_EQ(r.status, 2) << r.out;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    };
    fails({"--triangle", "0,0,0;1,0,0"}, "expected three points");
    fails({"--triangle", "0,0,0;1,0,0;2,0,0"}, "zero area");
    fails({"--triangle", "0,0,0;1,0,0;0,1,0", "--bary", "0.5,0.5,0.5"}, "must sum to 1");
    fails({"--triangle", "0,0,0;1,0,0;0,1,0", "--mode", "toon"}, "'toon' is not a shading mode");
    fails({"--triangle", "0,0,0;1,0,0;0,1,0", "--point", "0,0,0"}, "replaces --point");
    fails({"--point", "0,0,0", "--normal", "0,0,1", "--bary", "1,0,0"}, "need --triangle");
    fails({"--triangle", "0,0,0;1,0,0;0,1,0", "--normals", "0,0,1;0,0,0;0,0,1"}, "a normal is zero");
}
