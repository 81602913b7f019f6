// explainShadow's numbers against an independent computation: a floor and a square occluder one
// unit above it, both horizontal, under a tilted directional light. For a grid of pixels the
// test recomputes, with its own ray casting and the map frame the explanation reports: the
// visible point (the camera ray meets the floor or the occluder), its light-space depth and map
// coordinates, the depth stored at the texel read (the ray from the texel centre along the
// light meets the nearer plane), the slope (both planes tilt the same way against the light,
// so every texel's slope is the analytic depth change per texel), the bias, and the verdict
// (the ray from the point to the light meets the occluder), away from the shadow's edge.
// Then `prism explain shadow` agrees with the library, and its bad input is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "prism/explain/shadow.h"
#include "prism/util/parallel.h"
#include "support/cli_run.h"

using namespace prism;

namespace shadow_explain_test {
namespace {

constexpr int kW = 120, kH = 90;
constexpr double kFloorHalf = 2.0, kOccHalf = 0.5, kOccY = 1.0;

std::shared_ptr<Mesh> square(double half, double y) {
    auto m = std::make_shared<Mesh>();
    const float h = float(half), fy = float(y);
    m->positions = {{-h, fy, h}, {h, fy, h}, {h, fy, -h}, {-h, fy, -h}};
    m->normals.assign(4, Vec3(0, 1, 0));
    m->indices = {0, 1, 2, 0, 2, 3};
    return m;
}

Scene testScene() {
    Scene s;
    s.camera.eye = {0.3f, 6, 2.5f};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 50;
    s.camera.near = 0.5f;
    s.camera.far = 30;
    Material m;
    s.materials = {m};
    for (auto [half, y] : {std::pair{kFloorHalf, 0.0}, std::pair{kOccHalf, kOccY}}) {
        MeshInstance inst;
        inst.mesh = square(half, y);
        s.meshes.push_back(inst);
    }
    Light l;
    l.position = {1.2f, 1, 0.1f, 0};
    s.lights = {l};
    return s;
}

const Vec3d kToLight = normalize(Vec3d(1.2, 1, 0.1));

/// The nearest of the two squares along a ray (t > 1e-9), or +inf.
double nearestSquare(const Vec3d& o, const Vec3d& d, double* hitY = nullptr) {
    double best = INFINITY;
    for (auto [half, y] : {std::pair{kFloorHalf, 0.0}, std::pair{kOccHalf, kOccY}}) {
        if (d.y == 0) continue;
        const double t = (y - o.y) / d.y;
        const Vec3d p = o + d * t;
        if (t > 1e-9 && std::abs(p.x) <= half && std::abs(p.z) <= half && t < best) {
            best = t;
            if (hitY) *hitY = y;
        }
    }
    return best;
}

/// How far (in x or z) the point where the ray from p to the light crosses y = kOccY lies from
/// the occluder's edge: > 0 inside, < 0 outside.
double occluderMargin(const Vec3d& p) {
    if (p.y >= kOccY) return -1;
    const Vec3d c = p + kToLight * ((kOccY - p.y) / kToLight.y);
    return kOccHalf - std::max(std::abs(c.x), std::abs(c.z));
}

Vec3d jv(const nlohmann::json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

TEST(ExplainShadow, NumbersMatchAnIndependentComputation) {
    const Scene s = testScene();
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.shadowMap.resolution = 256;
    rs.shadowMap.bias = 0.01f;
    rs.shadowMap.slopeBias = 1.5f;
    ThreadPool pool(2);
    int checked = 0, shadowed = 0, lit = 0;
    const Camera& cam = s.camera;
    const Vec3d eye = Vec3d(cam.eye);
    const Vec3d w = normalize(eye - Vec3d(cam.target)), u = normalize(cross(Vec3d(cam.up), w)), v = cross(w, u);
    for (int y = 2; y < kH; y += 5)
        for (int x = 3; x < kW; x += 7) {
            const ShadowExplanation e = explainShadow(s, rs, x, y, 0, pool);
            SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
            // The pixel centre's camera ray (row 0 at the top).
            const double th = std::tan(radians(double(cam.fovy)) / 2), aspect = double(kW) / kH;
            const double xn = (x + 0.5) / kW * 2 - 1, yn = 1 - (y + 0.5) / kH * 2;
            const Vec3d dir = normalize(u * (xn * th * aspect) + v * (yn * th) - w);
            double hitY = -1;
            const double t = nearestSquare(eye, dir, &hitY);
            const nlohmann::json j = nlohmann::json::parse(e.json);
            ASSERT_EQ(e.hasPoint, std::isfinite(t));
            if (!e.hasPoint) {
                EXPECT_TRUE(j["point"].is_null());
                continue;
            }
            const Vec3d p = eye + dir * t;
            const Vec3d got = jv(j["point"]);
            EXPECT_NEAR(got.x, p.x, 2e-3);
            EXPECT_NEAR(got.y, p.y, 2e-3);
            EXPECT_NEAR(got.z, p.z, 2e-3);
            const nlohmann::json& L = j["lights"][0];
            EXPECT_EQ(L["map"], "directional");
            const Vec3d o = jv(L["frame"]["origin"]), ax = jv(L["frame"]["axis_x"]), ay = jv(L["frame"]["axis_y"]),
                        fw = jv(L["frame"]["forward"]);
            EXPECT_NEAR(dot(fw, kToLight), -1.0, 1e-9);  // the map looks along the light
            const double sx = L["scale"][0].get<double>(), sy = L["scale"][1].get<double>();
            const int res = L["resolution"].get<int>();
            // Light-space depth and map coordinates of the reported point.
            const double d = dot(got - o, fw);
            EXPECT_NEAR(L["depth"].get<double>(), d, 1e-9);
            EXPECT_NEAR(L["uv"][0].get<double>(), (dot(got - o, ax) * sx + 1) / 2 * res, 1e-6);
            EXPECT_NEAR(L["uv"][1].get<double>(), (dot(got - o, ay) * sy + 1) / 2 * res, 1e-6);
            const nlohmann::json& tap = L["taps"][0];
            const int tx = tap["texel"][0].get<int>(), ty = tap["texel"][1].get<int>();
            EXPECT_EQ(tx, int(std::floor(L["uv"][0].get<double>())));
            EXPECT_EQ(ty, int(std::floor(L["uv"][1].get<double>())));
            // The stored depth: the ray from the texel centre along the light direction.
            auto texelPoint = [&](double i, double jj) {
                return o + ax * (((i + 0.5) / res * 2 - 1) / sx) + ay * (((jj + 0.5) / res * 2 - 1) / sy);
            };
            const Vec3d c = texelPoint(tx, ty);
            const double back = 100;  // start well before every surface
            const double zt = nearestSquare(c - fw * back, fw) - back;
            // Texel centres near an edge of a square may hit the other surface: skip those.
            const Vec3d onOcc = c + fw * ((kOccY - c.y) / fw.y);
            const bool nearEdge = std::abs(kOccHalf - std::max(std::abs(onOcc.x), std::abs(onOcc.z))) < 0.05;
            // The slope: both planes are y = const, so the depth changes by dd = -(step . n) / (fw . n)
            // per texel step (n = (0, 1, 0)).
            const double du = std::abs(ax.y / fw.y) * 2 / (sx * res), dv = std::abs(ay.y / fw.y) * 2 / (sy * res);
            const double m = std::max(du, dv);
            EXPECT_NEAR(tap["slope"].get<double>(), m, 1e-5 * std::max(1.0, m));
            EXPECT_NEAR(tap["bias"].get<double>(), 0.01 + 1.5 * tap["slope"].get<double>(), 1e-9);
            if (nearEdge) continue;
            EXPECT_NEAR(tap["stored"].get<double>(), zt, 1e-4);
            // The verdict, where the point's shadow ray is clearly inside or outside the occluder.
            const double margin = hitY == 0.0 ? occluderMargin(got) : -1.0;  // the occluder's top is lit
            if (std::abs(margin) < 0.03) continue;
            const bool inShadow = margin > 0;
            EXPECT_EQ(tap["shadowed"].get<bool>(), inShadow);
            EXPECT_EQ(L["visibility"].get<double>(), inShadow ? 0.0 : 1.0);
            // Under the occluder the depths differ by the height over the light's slant.
            if (inShadow) {
                // (z is the occluder's depth at the texel centre, up to a slope away from p's ray)
                EXPECT_NEAR(d - tap["stored"].get<double>(), (kOccY - got.y) / kToLight.y, m + 1e-4);
            }
            ++checked;
            shadowed += inShadow;
            lit += !inShadow;
        }
    EXPECT_GT(checked, 60);
    EXPECT_GE(shadowed, 4);
    EXPECT_GT(lit, 30);
}

TEST(ExplainShadow, PcfTapsAndVisibility) {
    const Scene s = testScene();
    RenderSettings rs;
    rs.width = kW;
    rs.height = kH;
    rs.shadowMap.resolution = 64;
    rs.shadowMap.filter = ShadowFilter::Pcf;
    rs.shadowMap.pcfSize = 4;
    ThreadPool pool(1);
    int intermediate = 0;
    for (int x = 0; x < kW; x += 2) {
        const ShadowExplanation e = explainShadow(s, rs, x, kH / 2, -1, pool);
        if (!e.hasPoint) continue;
        ASSERT_EQ(e.lookups.size(), 1u);
        const raster::ShadowLookup& l = e.lookups[0];
        ASSERT_EQ(l.taps.size(), 16u);
        int litTaps = 0;
        for (const raster::ShadowTap& t : l.taps) {
            litTaps += !t.shadowed;
            EXPECT_NEAR(std::abs(t.ox), std::round(std::abs(t.ox) - 0.5) + 0.5, 1e-12);  // +-0.5, +-1.5
            EXPECT_NEAR(t.bias, 0.002 + 1.5 * double(t.slope) * (1 + std::abs(t.ox) + std::abs(t.oy)), 1e-9);
        }
        EXPECT_EQ(l.visibility, float(litTaps) / 16);
        intermediate += l.visibility > 0 && l.visibility < 1;
    }
    EXPECT_GT(intermediate, 0);
}

TEST(ExplainShadow, Cli) {
    const std::string scene = std::string(PRISM_SOURCE_DIR) + "/scenes/shadows.json";
    const test::CliResult r = test::runCli({"explain", "shadow", scene, "--at", "470,365", "--width", "800",
                                            "--height", "500", "--light", "0", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_EQ(j["lights"].size(), 1u);
    EXPECT_EQ(j["lights"][0]["map"], "spot");
    EXPECT_EQ(j["lights"][0]["taps"].size(), 9u);  // the scene's PCF 3 x 3
    EXPECT_EQ(j["lights"][0]["visibility"].get<double>(), 0.0);  // in the torus's shadow
    const test::CliResult text = test::runCli({"explain", "shadow", scene, "--at", "470,365", "--shadow-filter", "none"});
    ASSERT_EQ(text.status, 0) << text.err;
    EXPECT_NE(text.out.find("in shadow"), std::string::npos);
    EXPECT_NE(text.out.find("stored depth z ="), std::string::npos);
    EXPECT_EQ(test::runCli({"explain", "shadow", scene}).status, 2);                         // no --at
    EXPECT_NE(test::runCli({"explain", "shadow", scene, "--at", "9000,1"}).status, 0);       // outside
    EXPECT_NE(test::runCli({"explain", "shadow", scene, "--at", "1,1", "--light", "7"}).status, 0);
    EXPECT_EQ(test::runCli({"explain", "shadow", scene, "--at", "1,1", "--renderer", "raycast"}).status, 2);
    EXPECT_NE(test::runCli({"explain", "shadow", scene, "--at", "1,1", "--shadow-bias", "-1"}).status, 0);
}

}  // namespace
}  // namespace shadow_explain_test
