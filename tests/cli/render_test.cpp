// `prism render`: every flag of the rasterization issue's list has a test of its effect, with
// the expected pixel computed by hand where the flag is numeric, and every kind of bad command
// line has a test of its exit status and message.
//
// Most tests draw a quad in the plane z = 0 (normal +z) seen from the eye (0, 0, 5) through an
// orthographic window of half height 1 and 65 x 65 pixels, so pixel (i, j) (window coordinates,
// j up) shows the world point x = ((i + 0.5) / 65 * 2 - 1), y likewise, z = 0; pixel 32 is the
// centre. The material and lights are set by flags so each expected colour is one formula.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "support/cli_run.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::CliResult;
using prism::test::runCli;

namespace {

constexpr int kSize = 65;  ///< odd, so pixel 32's centre is the window's centre
constexpr int kMid = 32;

std::string testDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return prism::test::scratchDir(std::string("render-") + info->test_suite_name() + "-" + info->name());
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

/// A square of half size h in the plane z = z0, wound counter-clockwise seen from +z, normal +z.
std::string quadObj(double h, double cx = 0, double cy = 0, double z0 = 0) {
    std::ostringstream s;
    s << "v " << cx - h << ' ' << cy - h << ' ' << z0 << "\nv " << cx + h << ' ' << cy - h << ' ' << z0 << "\nv "
      << cx + h << ' ' << cy + h << ' ' << z0 << "\nv " << cx - h << ' ' << cy + h << ' ' << z0
      << "\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n";
    return s.str();
}

/// A scene file with unit-less spheres (centre x, y, z, radius each) and nothing else.
std::string spheresScene(const std::vector<std::array<double, 4>>& spheres) {
    std::ostringstream s;
    s << R"({"objects": [)";
    for (std::size_t k = 0; k < spheres.size(); ++k) {
        const auto& sp = spheres[k];
        s << (k ? "," : "") << R"({"type": "sphere", "center": [)" << sp[0] << ',' << sp[1] << ',' << sp[2]
          << R"(], "radius": )" << sp[3] << "}";
    }
    s << "]}";
    return s.str();
}

struct Rgb {
    int r = -1, g = -1, b = -1;
    bool operator==(const Rgb&) const = default;
};
std::ostream& operator<<(std::ostream& o, const Rgb& c) { return o << '(' << c.r << ", " << c.g << ", " << c.b << ')'; }

/// Pixel (i, j) of an image file, j in window coordinates (0 = bottom row).
Rgb at(const Image8& img, int i, int j) {
    const Rgba8 p = img.pixels[std::size_t(img.height - 1 - j) * std::size_t(img.width) + std::size_t(i)];
    return {channel(p, 0), channel(p, 1), channel(p, 2)};
}
bool isBlack(const Rgb& c) { return c.r == 0 && c.g == 0 && c.b == 0; }
int to8(double v) { return int(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }
/// World x (or y) of pixel column i in the standard orthographic view of half height `half`.
double worldAt(int i, double half = 1.0, int size = kSize) { return ((i + 0.5) / size * 2 - 1) * half; }

/// Runs `prism render ARGS -o OUT --quiet`; expects success and returns the image.
Image8 render(std::vector<std::string> args, const std::string& out) {
    args.insert(args.begin(), "render");
    args.insert(args.end(), {"-o", out, "--quiet"});
    const CliResult r = runCli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out, "");
    if (r.status != 0) return {};
    return readImage(out);
}

/// The orthographic view of the quad described at the top, without lights or material.
std::vector<std::string> orthoView() {
    return {"--width", "65", "--height", "65", "--eye", "0,0,5", "--target", "0,0,0", "--near", "1", "--far", "10",
            "--ortho", "1"};
}
/// orthoView plus a white, purely diffuse material, no ambient light, per-pixel shading.
std::vector<std::string> litView() {
    auto a = orthoView();
    a.insert(a.end(), {"--ambient", "0,0,0", "--mat-ambient", "0,0,0", "--mat-diffuse", "1,1,1", "--shade", "phong"});
    return a;
}
std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
/// A material that only emits `rgb`: its pixels are exactly that colour, whatever the lights.
std::vector<std::string> emissive(const std::string& rgb) {
    return {"--mat-emission", rgb, "--mat-ambient", "0,0,0", "--mat-diffuse", "0,0,0"};
}

struct Coverage {
    int count = 0;
    double cx = 0, cy = 0;  ///< centroid, window coordinates
};
Coverage coverage(const Image8& img) {
    Coverage c;
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            if (!isBlack(at(img, i, j))) {
                ++c.count;
                c.cx += i + 0.5;
                c.cy += j + 0.5;
            }
    if (c.count) {
        c.cx /= c.count;
        c.cy /= c.count;
    }
    return c;
}
/// How many pixels of row j, in columns [i0, i1), are not black.
int rowCoverage(const Image8& img, int j, int i0, int i1) {
    int n = 0;
    for (int i = i0; i < i1; ++i) n += !isBlack(at(img, i, j));
    return n;
}

class Render : public ::testing::Test {
protected:
    void SetUp() override {
        dir = testDir();
        quad = dir + "/quad.obj";
        writeText(quad, quadObj(2));
        out = dir + "/out.png";
    }
    std::string dir, quad, out;
};

}  // namespace

// ---- camera ------------------------------------------------------------------------------------

TEST_F(Render, WidthAndHeightSetTheImageSize) {
    const Image8 img = render({quad, "--width", "37", "--height", "21"}, out);
    EXPECT_EQ(img.width, 37);
    EXPECT_EQ(img.height, 21);
}

TEST_F(Render, BackgroundColoursAnEmptyCornerExactly) {
    writeText(quad, quadObj(0.5));
    const Image8 img = render(orthoView() + std::vector<std::string>{quad, "--background", "0.2,0.4,0.6"}, out);
    ASSERT_EQ(img.width, kSize);
    EXPECT_EQ(at(img, 0, 0), (Rgb{51, 102, 153}));
    EXPECT_EQ(at(img, kSize - 1, kSize - 1), (Rgb{51, 102, 153}));
    EXPECT_NE(at(img, kMid, kMid), (Rgb{51, 102, 153}));  // the quad is drawn over it
    const Image8 plain = render(orthoView() + std::vector<std::string>{quad}, out);
    EXPECT_EQ(at(plain, 0, 0), (Rgb{0, 0, 0}));  // the default background is black
}

TEST_F(Render, EyeTargetAndUpPlaceTheCamera) {
    const std::string scene = dir + "/sphere.json";
    writeText(scene, spheresScene({{0, 2, 0, 0.5}}));
    const std::vector<std::string> base = {scene, "--width", "65", "--height", "65", "--mat-emission", "1,1,1"};
    // Looking at the origin from +z with y up: the sphere at y = 2 is above the centre.
    Coverage c = coverage(render(base + std::vector<std::string>{"--eye", "0,0,10", "--target", "0,0,0"}, out));
    ASSERT_GT(c.count, 20);
    EXPECT_NEAR(c.cx, 32.5, 0.5);
    EXPECT_GT(c.cy, 40);
    // Looking at the sphere: it is in the centre.
    c = coverage(render(base + std::vector<std::string>{"--eye", "0,0,10", "--target", "0,2,0"}, out));
    EXPECT_NEAR(c.cx, 32.5, 0.5);
    EXPECT_NEAR(c.cy, 32.5, 0.5);
    // The eye moved to +x, still looking at the sphere's height straight ahead: it moves left.
    c = coverage(render(base + std::vector<std::string>{"--eye", "3,2,10", "--target", "3,2,0"}, out));
    EXPECT_LT(c.cx, 20);
    EXPECT_NEAR(c.cy, 32.5, 0.5);
    // up = +x: u = normalize(up x w) = -y, so world +y is screen left.
    c = coverage(render(base + std::vector<std::string>{"--eye", "0,0,10", "--target", "0,0,0", "--up", "1,0,0"}, out));
    EXPECT_LT(c.cx, 25);
    EXPECT_NEAR(c.cy, 32.5, 0.5);
}

TEST_F(Render, FovySetsTheProjectedSizeAsTheFormulaSays) {
    // A unit sphere 10 units away: its silhouette's half angle is asin(1/10), so its radius on the
    // screen is tan(asin(0.1)) / tan(fovy / 2) * height / 2 pixels.
    const std::string scene = dir + "/sphere.json";
    writeText(scene, spheresScene({{0, 0, 0, 1}}));
    for (double fovy : {20.0, 40.0}) {
        const Image8 img = render({scene, "--width", "65", "--height", "65", "--eye", "0,0,10", "--fovy",
                                   std::to_string(int(fovy)), "--mat-emission", "1,1,1"},
                                  out);
        const double radius = std::tan(std::asin(0.1)) / std::tan(fovy * M_PI / 360) * 32.5;
        const double area = M_PI * radius * radius;
        EXPECT_NEAR(coverage(img).count, area, 0.06 * area) << "fovy " << fovy;
    }
}

TEST_F(Render, NearAndFarClip) {
    // A unit sphere 5 units in front of the eye: its nearest point is 4 away (the centre pixel),
    // the point seen 12 pixels right of the centre is 4.29 away (fovy 45, 65 pixels).
    const std::string scene = dir + "/sphere.json";
    writeText(scene, spheresScene({{0, 0, 0, 1}}));
    const std::vector<std::string> base = {scene, "--width", "65", "--height", "65", "--eye", "0,0,5",
                                           "--mat-emission", "1,1,1"};
    const double tanTheta = 12.0 / 32.5 * std::tan(M_PI / 8);
    const double cosTheta = 1 / std::sqrt(1 + tanTheta * tanTheta), sinTheta = tanTheta * cosTheta;
    const double t12 = 5 * cosTheta - std::sqrt(1 - 25 * sinTheta * sinTheta);
    ASSERT_GT(t12, 4.25);
    ASSERT_LT(t12, 4.33);
    Image8 img = render(base, out);
    EXPECT_FALSE(isBlack(at(img, kMid, kMid)));
    EXPECT_FALSE(isBlack(at(img, kMid + 12, kMid)));
    // near 4.2 cuts the cap in front (the back half faces away and is culled); the rim stays.
    img = render(base + std::vector<std::string>{"--near", "4.2"}, out);
    EXPECT_TRUE(isBlack(at(img, kMid, kMid)));
    EXPECT_FALSE(isBlack(at(img, kMid + 12, kMid)));
    // far 4.2 keeps only that cap.
    img = render(base + std::vector<std::string>{"--far", "4.2"}, out);
    EXPECT_FALSE(isBlack(at(img, kMid, kMid)));
    EXPECT_TRUE(isBlack(at(img, kMid + 12, kMid)));
}

TEST_F(Render, OrthoGivesParallelProjection) {
    // Two equal spheres, one 6 units further away. In perspective the far one is smaller; in an
    // orthographic view both are 1 / (2 * 1.5) * 65 = 21.7 pixels wide.
    const std::string scene = dir + "/two.json";
    writeText(scene, spheresScene({{-1.5, 0, 0, 0.5}, {1.5, 0, -6, 0.5}}));
    const std::vector<std::string> base = {scene, "--width", "129", "--height", "65", "--eye", "0,0,10",
                                           "--near", "1", "--far", "30", "--mat-emission", "1,1,1"};
    Image8 img = render(base + std::vector<std::string>{"--ortho", "1.5"}, out);
    ASSERT_EQ(img.width, 129);
    const int nearWidth = rowCoverage(img, kMid, 0, 64), farWidth = rowCoverage(img, kMid, 65, 129);
    EXPECT_NEAR(nearWidth, 65.0 / 3, 1.5);
    EXPECT_EQ(nearWidth, farWidth);
    EXPECT_EQ(coverage(img).cx, 64.5);  // the two spheres mirror each other
    img = render(base + std::vector<std::string>{"--fovy", "30"}, out);
    EXPECT_LT(rowCoverage(img, kMid, 65, 129), 0.8 * rowCoverage(img, kMid, 0, 64));
}

TEST_F(Render, FitCentresAndScalesTheModel) {
    // A square of side 4 far off-centre at (100, -50, 7): --fit makes it the square [-1, 1]^2 at
    // z = 0, which fills |x| < 1 of an orthographic view of half height 2.
    writeText(quad, quadObj(2, 100, -50, 7));
    std::vector<std::string> view = {quad, "--width", "65", "--height", "65", "--eye", "0,0,5", "--target", "0,0,0",
                                     "--near", "1", "--far", "10", "--ortho", "2", "--mat-emission", "1,1,1"};
    EXPECT_EQ(coverage(render(view, out)).count, 0);  // without --fit it is out of view
    const Image8 img = render(view + std::vector<std::string>{"--fit"}, out);
    for (int i = 0; i < kSize; ++i) {
        const bool inside = std::abs(worldAt(i, 2)) < 1;
        EXPECT_EQ(!isBlack(at(img, i, kMid)), inside) << "column " << i;
        EXPECT_EQ(!isBlack(at(img, kMid, i)), inside) << "row " << i;
    }
}

// ---- lights ------------------------------------------------------------------------------------

TEST_F(Render, DirectionalLightFollowsLambert) {
    // Light from (0, 1, 1): n.l = 1 / sqrt(2) everywhere on the quad.
    Image8 img = render(litView() + std::vector<std::string>{quad, "--light", "0,1,1,0"}, out);
    const int v = to8(1 / std::sqrt(2.0));
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{v, v, v}));
    EXPECT_EQ(at(img, 5, 60), (Rgb{v, v, v}));
    // From behind the quad: no diffuse light at all.
    img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,-1,0"}, out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{0, 0, 0}));
}

TEST_F(Render, PositionalLightAndAttenuationAsTheFormulaSays) {
    // A light at (0, 0, 2). At pixel (i, 32) the point is (x, 0, 0): d = sqrt(x^2 + 4),
    // n.l = 2 / d, attenuation 1 / (kc + kl d + kq d^2).
    const int column = 50;
    const double x = worldAt(column), d = std::sqrt(x * x + 4);
    Image8 img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,2,1"}, out);
    EXPECT_EQ(at(img, kMid, kMid).r, 255);
    EXPECT_NEAR(at(img, column, kMid).r, to8(2 / d), 1);
    img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,2,1", "--atten", "1,0.5,0.25"}, out);
    EXPECT_NEAR(at(img, kMid, kMid).r, to8(1.0 / 3.0), 1);  // d = 2: 1 / (1 + 1 + 1)
    const double att = 1 / (1 + 0.5 * d + 0.25 * d * d);
    EXPECT_NEAR(at(img, column, kMid).r, to8(att * 2 / d), 1);
    EXPECT_LT(at(img, column, kMid).r, at(img, kMid, kMid).r);  // darker with distance
    // Attenuation does not apply to a directional light.
    img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,1,0", "--atten", "4,0,0"}, out);
    EXPECT_EQ(at(img, kMid, kMid).r, 255);
}

TEST_F(Render, LightColourSpecularAndAmbient) {
    Image8 img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,1,0", "--light-color", "1,0.5,0.25"},
                        out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{255, to8(0.5), to8(0.25)}));
    // Specular only (black diffuse): at the centre l = v = h = n, so c = ks * Ls.
    const std::vector<std::string> shiny = {"--mat-diffuse", "0,0,0", "--mat-specular", "1,1,1", "--shininess", "50"};
    img = render(litView() + shiny +
                     std::vector<std::string>{quad, "--light", "0,0,1,0", "--light-color", "1,1,1", "--light-specular",
                                              "0,1,0"},
                 out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{0, 255, 0}));
    // The light's ambient part, times the material's ambient.
    img = render(litView() + std::vector<std::string>{quad, "--mat-ambient", "1,1,1", "--light", "0,0,1,0",
                                                      "--light-color", "0,0,0", "--light-ambient", "0.4,0.2,0"},
                 out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{to8(0.4), to8(0.2), 0}));
    // Two lights add up.
    img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,1,0", "--light-color", "0.25,0,0",
                                                      "--light", "0,0,1,0", "--light-color", "0.25,0.5,0"},
                 out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{to8(0.5), to8(0.5), 0}));
}

TEST_F(Render, GlobalAmbientAndEmission) {
    const std::vector<std::string> dark = {quad, "--light", "0,0,1,0", "--light-color", "0,0,0"};
    Image8 img = render(litView() + dark + std::vector<std::string>{"--mat-ambient", "1,0.5,1", "--ambient", "0.4,0.4,0"}, out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{to8(0.4), to8(0.2), 0}));
    img = render(litView() + dark + std::vector<std::string>{"--mat-emission", "0.2,0.4,0.6"}, out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{51, 102, 153}));
    EXPECT_EQ(at(img, 3, 61), (Rgb{51, 102, 153}));
}

TEST_F(Render, MaterialDiffuseAndShininess) {
    Image8 img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,1,0", "--mat-diffuse", "0.2,0.4,0.6"}, out);
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{51, 102, 153}));
    // Specular off the centre, local viewer: v = normalize(eye - p), h = normalize(l + v),
    // c = (n.h)^shininess.
    const int column = 60;
    const double x = worldAt(column);
    const double vl = std::sqrt(x * x + 25), vx = -x / vl, vz = 5 / vl;
    const double hz = (1 + vz) / std::sqrt(vx * vx + (1 + vz) * (1 + vz));
    for (const char* s : {"10", "100"}) {
        img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,1,0", "--mat-diffuse", "0,0,0",
                                                          "--mat-specular", "1,1,1", "--shininess", s},
                     out);
        EXPECT_NEAR(at(img, column, kMid).r, to8(std::pow(hz, std::atof(s))), 1) << "shininess " << s;
    }
}

TEST_F(Render, SpotLightCone) {
    // A spot at (0, 0, 2) pointing down -z with a 10 degree cutoff lights the centre, but not
    // the point at x = 0.8 (atan(0.8 / 2) = 21.8 degrees off the axis).
    const Image8 img = render(litView() + std::vector<std::string>{quad, "--light", "0,0,2,1", "--spot", "0,0,-1,10,0"}, out);
    EXPECT_EQ(at(img, kMid, kMid).r, 255);
    int column = 0;
    while (worldAt(column) < 0.8) ++column;
    EXPECT_EQ(at(img, column, kMid).r, 0);
}

TEST_F(Render, TwoSidedLightsTheBackFace) {
    // Seen from behind with no culling, the quad's back faces the light at -z only when two-sided.
    const std::vector<std::string> back = {quad,    "--width", "65",     "--height", "65", "--eye", "0,0,-5",
                                           "--cull", "none",   "--ortho", "1",       "--ambient", "0,0,0",
                                           "--mat-ambient", "0,0,0", "--mat-diffuse", "1,1,1", "--light", "0,0,-1,0"};
    EXPECT_EQ(at(render(back, out), kMid, kMid).r, 0);
    EXPECT_EQ(at(render(back + std::vector<std::string>{"--two-sided"}, out), kMid, kMid).r, 255);
}

// ---- drawing -----------------------------------------------------------------------------------

TEST_F(Render, CullBackFrontNone) {
    // The quad winds counter-clockwise seen from +z: a front face from there, a back face from -z.
    for (const char* eye : {"0,0,5", "0,0,-5"}) {
        const bool fromFront = std::string(eye) == "0,0,5";
        auto view = std::vector<std::string>{quad, "--width", "65", "--height", "65", "--eye", eye, "--ortho", "1",
                                             "--mat-emission", "1,0,0"};
        EXPECT_EQ(isBlack(at(render(view + std::vector<std::string>{"--cull", "back"}, out), kMid, kMid)), !fromFront) << eye;
        EXPECT_EQ(isBlack(at(render(view + std::vector<std::string>{"--cull", "front"}, out), kMid, kMid)), fromFront) << eye;
        EXPECT_FALSE(isBlack(at(render(view + std::vector<std::string>{"--cull", "none"}, out), kMid, kMid))) << eye;
        EXPECT_EQ(isBlack(at(render(view, out), kMid, kMid)), !fromFront) << "default is back, " << eye;
    }
}

TEST_F(Render, WireDrawsTheEdgesOnly) {
    writeText(quad, quadObj(0.5));
    const auto view = orthoView() + emissive("1,0,0") + std::vector<std::string>{quad};
    const Image8 filled = render(view, out), wire = render(view + std::vector<std::string>{"--wire"}, out);
    // An interior point away from the diagonal: filled, but not on any edge.
    EXPECT_EQ(at(filled, 40, 24), (Rgb{255, 0, 0}));
    EXPECT_TRUE(isBlack(at(wire, 40, 24)));
    // The right edge x = 0.5 is at column 48 of the middle row, the diagonal at the centre.
    EXPECT_GT(rowCoverage(wire, kMid + 5, 46, 51), 0);
    EXPECT_FALSE(isBlack(at(wire, kMid, kMid)));
    const int filledCount = coverage(filled).count, wireCount = coverage(wire).count;
    EXPECT_GT(wireCount, 3 * 30);             // four sides and the diagonal, ~32 pixels each
    EXPECT_LT(wireCount, filledCount / 4);
}

TEST_F(Render, ShadeFlatGouraudPhongDiffer) {
    const std::string scene = dir + "/sphere.json";
    writeText(scene, spheresScene({{0, 0, 0, 1}}));
    const std::vector<std::string> base = {scene, "--width", "65", "--height", "65", "--eye", "0,0,4", "--light",
                                           "1,1,2,1", "--mat-specular", "1,1,1", "--shininess", "30"};
    std::vector<Image8> img;
    std::vector<std::set<Rgba8>> colours;
    for (const char* mode : {"flat", "gouraud", "phong"}) {
        img.push_back(render(base + std::vector<std::string>{"--shade", mode}, out));
        colours.emplace_back(img.back().pixels.begin(), img.back().pixels.end());
    }
    ASSERT_EQ(img.size(), 3u);
    for (int a = 0; a < 3; ++a)
        for (int b = a + 1; b < 3; ++b) {
            int differ = 0;
            for (std::size_t k = 0; k < img[std::size_t(a)].pixels.size(); ++k)
                differ += img[std::size_t(a)].pixels[k] != img[std::size_t(b)].pixels[k];
            EXPECT_GT(differ, 100) << a << " vs " << b;
        }
    // Flat: one colour per face; Gouraud and Phong vary inside each face.
    EXPECT_LT(colours[0].size(), colours[1].size());
    EXPECT_LT(colours[0].size(), colours[2].size());
}

TEST_F(Render, SamplesFourGivesFractionalEdgePixels) {
    // A square whose right edge x = 0.5 lies a quarter into column 48.
    writeText(quad, quadObj(0.5));
    const auto view = orthoView() + std::vector<std::string>{quad, "--mat-emission", "1,1,1"};
    auto fractional = [](const Image8& img) {
        int n = 0;
        for (Rgba8 p : img.pixels) n += channel(p, 0) != 0 && channel(p, 0) != 255;
        return n;
    };
    EXPECT_EQ(fractional(render(view, out)), 0);
    const Image8 ms = render(view + std::vector<std::string>{"--samples", "4"}, out);
    EXPECT_GT(fractional(ms), 4 * 20);
    const Rgb edge = at(ms, 48, kMid);
    EXPECT_GT(edge.r, 0);
    EXPECT_LT(edge.r, 255);
    EXPECT_EQ(at(ms, kMid, kMid).r, 255);
}

TEST_F(Render, ThreadsDoNotChangeTheBytes) {
    const std::string a = dir + "/a.png", b = dir + "/b.png";
    const Image8 one = render({"--width", "96", "--height", "64", "--threads", "1"}, a);
    const Image8 three = render({"--width", "96", "--height", "64", "--threads", "3"}, b);
    ASSERT_EQ(one.pixels.size(), three.pixels.size());
    EXPECT_TRUE(one.pixels == three.pixels);
    EXPECT_GT(coverage(one).count, 1000);  // the demo drew something
}

TEST_F(Render, RaycastRendererShadesAsTheRasterizer) {
    const auto view = litView() + std::vector<std::string>{quad, "--light", "0,1,1,0"};
    const Image8 ray = render(view + std::vector<std::string>{"--renderer", "raycast"}, out);
    const int v = to8(1 / std::sqrt(2.0));
    EXPECT_EQ(at(ray, kMid, kMid), (Rgb{v, v, v}));
}

// ---- output ------------------------------------------------------------------------------------

TEST_F(Render, PpmOutputByExtension) {
    const std::string ppm = dir + "/out.ppm";
    const Image8 img = render(orthoView() + emissive("0,1,0") + std::vector<std::string>{quad}, ppm);
    EXPECT_EQ(prism::test::runCli({"diff", ppm, ppm}).status, 0);
    EXPECT_EQ(test::readBytes(ppm).substr(0, 3), "P6\n");
    EXPECT_EQ(at(img, kMid, kMid), (Rgb{0, 255, 0}));
}

TEST_F(Render, DepthOutHoldsWindowDepth) {
    // Perspective from (0, 0, 5), near 1, far 10: the quad at view depth 5 has
    // z_ndc = (f + n) / (f - n) - 2 f n / ((f - n) 5) = 7/9, window depth (7/9 + 1) / 2 = 8/9.
    // The quad's half size 2 is less than 5 tan(22.5 deg) = 2.07, so the corners are empty.
    const std::string depth = dir + "/depth.pfm", dist = dir + "/dist.pfm";
    render({quad, "--width", "65", "--height", "65", "--eye", "0,0,5", "--near", "1", "--far", "10", "--depth-out",
            depth, "--distance-out", dist},
           out);
    int w = 0, h = 0;
    const std::vector<float> z = readPfm(depth, w, h);
    ASSERT_EQ(w, kSize);
    ASSERT_EQ(h, kSize);
    EXPECT_NEAR(z[std::size_t(kMid * w + kMid)], 8.0 / 9.0, 1e-6);
    EXPECT_NEAR(z[std::size_t(kMid * w + 50)], 8.0 / 9.0, 1e-6);  // a plane facing the eye: constant
    EXPECT_EQ(z[0], 1.0f);
    EXPECT_EQ(z.back(), 1.0f);
    // Distance from the eye: 5 at the centre; at pixel (i, 32) the point is
    // (x_ndc tan(22.5 deg) 5, 0, 0), so sqrt(25 + x^2).
    const std::vector<float> e = readPfm(dist, w, h);
    ASSERT_EQ(e.size(), z.size());
    EXPECT_NEAR(e[std::size_t(kMid * w + kMid)], 5.0, 1e-4);
    const double x = worldAt(50) * std::tan(M_PI / 8) * 5;
    EXPECT_NEAR(e[std::size_t(kMid * w + 50)], std::sqrt(25 + x * x), 1e-4);
    EXPECT_TRUE(std::isinf(e[0]) && e[0] > 0);
    // The PFM stores rows bottom to top: a quad only in the lower half shows in the first rows.
    writeText(quad, quadObj(0.5, 0, -1.2));
    render({quad, "--width", "65", "--height", "65", "--eye", "0,0,5", "--target", "0,0,0", "--near", "1", "--far",
            "10", "--depth-out", depth},
           out);
    const std::vector<float> low = readPfm(depth, w, h);
    EXPECT_LT(low[std::size_t(10 * w + kMid)], 1.0f);
    EXPECT_EQ(low[std::size_t(54 * w + kMid)], 1.0f);
}

TEST_F(Render, DistanceOutIsFromTheEyePlaneWhenOrthographic) {
    const std::string dist = dir + "/dist.pfm";
    render(orthoView() + std::vector<std::string>{quad, "--distance-out", dist}, out);
    int w = 0, h = 0;
    const std::vector<float> e = readPfm(dist, w, h);
    ASSERT_EQ(e.size(), std::size_t(kSize * kSize));
    EXPECT_NEAR(e[std::size_t(kMid * w + kMid)], 5.0, 1e-4);
    EXPECT_NEAR(e[std::size_t(3 * w + 60)], 5.0, 1e-4);
}

/// The second line of --stats: where the process's time went, each stage's milliseconds, and the
/// SIMD path that ran.
const std::regex kStagesLine(R"(load_ms=([0-9.]+) prepare_ms=([0-9.]+) render_ms=([0-9.]+) encode_ms=([0-9.]+) )"
                             R"(write_ms=([0-9.]+) outputs_ms=([0-9.]+) simd=(scalar|avx2|avx512)\n$)");

TEST_F(Render, FramesAndStatsPrintTheFrameTimesThenTheStages) {
    const CliResult r = runCli({"render", quad, "--width", "40", "--height", "30", "--frames", "3", "--stats", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    std::smatch m;
    const std::regex line(R"(^triangles=(\d+) pixels=(\d+) frame_ms_median=([0-9.]+) frame_ms_min=([0-9.]+)\n)");
    ASSERT_TRUE(std::regex_search(r.out, m, line)) << r.out;
    EXPECT_EQ(m[1], "2");
    EXPECT_EQ(m[2], "1200");
    EXPECT_LE(std::stod(m[4]), std::stod(m[3]));
    const std::string second = m.suffix();
    ASSERT_TRUE(std::regex_match(second, m, kStagesLine)) << r.out;
    EXPECT_GT(std::stod(m[1]), 0.0);  // the OBJ was parsed
    EXPECT_GT(std::stod(m[3]), 0.0);  // a frame was rendered
    EXPECT_GT(std::stod(m[4]), 0.0);  // and encoded
    EXPECT_LT(std::stod(m[6]), 5.0);  // no other output asked for: next to nothing
    EXPECT_TRUE(std::filesystem::exists(out));
}

TEST_F(Render, StatsCountTheTrianglesDrawn) {
    // The rasterizer draws a sphere of 8 slices and 4 stacks as 2 * 8 * (4 - 1) = 48 triangles,
    // plus the quad's 2; the ray caster intersects the sphere itself and counts the quad only.
    const std::string scene = dir + "/scene.json";
    writeText(scene, R"({"objects": [{"type": "sphere", "radius": 1, "slices": 8, "stacks": 4},
                                     {"type": "mesh", "file": "quad.obj"}]})");
    CliResult r = runCli({"render", scene, "--width", "16", "--height", "16", "--stats", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1), "triangles=50 pixels=256\n");
    EXPECT_TRUE(std::regex_match(r.out.substr(r.out.find('\n') + 1), kStagesLine)) << r.out;
    r = runCli({"render", scene, "--width", "16", "--height", "16", "--stats", "--renderer", "raycast", "-o", out});
    EXPECT_EQ(r.out.substr(0, r.out.find('\n') + 1), "triangles=2 pixels=256\n");
}

TEST_F(Render, PngLevelChangesTheBytesNotThePixels) {
    // Every level decodes (stb here, libspng in tests/image) to the pixels of the default level;
    // level 0 stores the rows (bigger than the raw RGB), a high level is smaller than level 1.
    const std::string model = std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply";
    if (!std::filesystem::exists(model)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const std::vector<std::string> common{"render", model, "--width", "64", "--height", "48", "-q"};
    auto render = [&](const std::vector<std::string>& extra, const std::string& file) {
        std::vector<std::string> a = common;
        a.insert(a.end(), extra.begin(), extra.end());
        a.insert(a.end(), {"-o", file});
        return runCli(a);
    };
    ASSERT_EQ(render({}, dir + "/default.png").status, 0);
    const Image8 reference = readImage(dir + "/default.png");
    std::map<int, std::uintmax_t> size;
    for (int level : {0, 1, 9, 12}) {
        const std::string file = dir + "/level" + std::to_string(level) + ".png";
        const CliResult r = render({"--png-level", std::to_string(level)}, file);
        ASSERT_EQ(r.status, 0) << r.err;
        EXPECT_EQ(readImage(file).pixels, reference.pixels) << level;
        size[level] = std::filesystem::file_size(file);
    }
    EXPECT_GT(size[0], std::uintmax_t(64 * 48 * 3));
    EXPECT_LT(size[12], size[1]);
    for (const char* bad : {"13", "-1", "fast"}) {
        const CliResult r = render({"--png-level", bad}, dir + "/bad.png");
        EXPECT_EQ(r.status, 2) << bad;
        EXPECT_NE(r.err.find("--png-level"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(dir + "/bad.png"));
    }
}

TEST_F(Render, RealModelFromAssimp) {
    const std::string model = std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply";
    if (!std::filesystem::exists(model)) GTEST_SKIP() << "assimp-testmodels is not installed";
    // Wuson stands on y = 0 and is longest along z: seen from the side.
    const CliResult r = runCli({"render", model, "--fit", "--eye", "4,0.5,0", "--width", "96", "--height", "72",
                                "--stats", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.out.find("triangles=" + std::to_string(loadMesh(model).triangleCount()) + " "), std::string::npos)
        << r.out;
    const Coverage c = coverage(readImage(out));
    EXPECT_GT(c.count, 96 * 72 / 20);
    EXPECT_NEAR(c.cx, 48, 8);  // --fit centred it
    EXPECT_NEAR(c.cy, 36, 8);
    // Without a camera the model is framed (here end-on, from +z): also drawn, also centred.
    const Coverage framed = coverage(render({model, "--width", "96", "--height", "72"}, out));
    EXPECT_GT(framed.count, 96 * 72 / 40);
    EXPECT_NEAR(framed.cx, 48, 8);
}

TEST_F(Render, DemoIsTheDefaultInput) {
    const CliResult r = runCli({"render", "--width", "64", "--height", "48", "-o", out});
    ASSERT_EQ(r.status, 0) << r.err;
    EXPECT_NE(r.err.find("wrote " + out + " (64 x 48)"), std::string::npos) << r.err;
    EXPECT_GT(coverage(readImage(out)).count, 500);
    EXPECT_EQ(runCli({"render", "--width", "64", "--height", "48", "-o", out, "--quiet"}).err, "");
}

// ---- errors ------------------------------------------------------------------------------------

namespace {
/// Expects `prism render ARGS` to fail with `status` and a message containing `text`.
void expectFailure(const std::vector<std::string>& args, int status, const std::string& text) {
    std::vector<std::string> full = {"render"};
    full.insert(full.end(), args.begin(), args.end());
    const CliResult r = runCli(full);
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    EXPECT_EQ(r.status, status) << joined << "\n" << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << joined << "\nstderr: " << r.err;
    EXPECT_EQ(r.err.rfind("prism render: ", 0), 0u) << r.err;
    EXPECT_EQ(r.out, "") << joined;
}
}  // namespace

TEST_F(Render, UnknownFlagIsAUsageError) {
    expectFailure({"--bogus"}, 2, "unknown option '--bogus'");
    expectFailure({"--bogus"}, 2, "prism render --help");
    expectFailure({quad, "-x"}, 2, "unknown option '-x'");
    expectFailure({quad, quad + "2"}, 2, "more than one input file");
}

TEST_F(Render, BadValuesAreUsageErrors) {
    expectFailure({"--width", "0"}, 2, "--width: 0 is out of range [1, 16384]");
    expectFailure({"--height", "abc"}, 2, "--height: 'abc' is not an integer");
    expectFailure({"--width"}, 2, "--width needs a value");
    expectFailure({"--eye", "1,2"}, 2, "--eye: expected 3 comma-separated numbers");
    expectFailure({"--target", "1,x,2"}, 2, "--target: 'x' is not a finite number");
    expectFailure({"--up", "1,nan,0"}, 2, "is not a finite number");
    expectFailure({"--fovy", "wide"}, 2, "--fovy: 'wide' is not a finite number");
    expectFailure({"--ortho", "-1"}, 2, "--ortho: HALF_HEIGHT must be > 0");
    expectFailure({"--light", "1,1,1,2"}, 2, "--light: w must be 0 (directional) or 1 (positional)");
    expectFailure({"--light", "0,0,0,0"}, 2, "non-zero direction");
    expectFailure({"--light", "0,0,1,1", "--atten", "0,0,0"}, 2, "--atten: kc, kl, kq must be >= 0 and not all 0");
    expectFailure({"--light", "0,0,1,1", "--spot", "0,0,-1,120,0"}, 2, "--spot: the cutoff must be in [0, 90]");
    expectFailure({"--background", "-1,0,0"}, 2, "--background: colour components must be >= 0");
    expectFailure({"--mat-diffuse", "1,1"}, 2, "--mat-diffuse: expected 3");
    expectFailure({"--shininess", "200"}, 2, "--shininess: must be in [0, 128]");
    expectFailure({"--shade", "toon"}, 2, "--shade: 'toon' is not one of flat, gouraud, phong");
    expectFailure({"--cull", "sideways"}, 2, "--cull: 'sideways' is not one of back, front, none");
    expectFailure({"--renderer", "gpu"}, 2, "--renderer: 'gpu' is not one of raster, raycast");
    expectFailure({"--samples", "0"}, 2, "--samples: 0 is out of range");
    expectFailure({"--threads", "-2"}, 2, "--threads: -2 is out of range");
    expectFailure({"--frames", "0"}, 2, "--frames: 0 is out of range");
    expectFailure({"--fit=yes"}, 2, "--fit does not take a value");
}

TEST_F(Render, BadCameraIsAnError) {
    // Degenerate set-ups are refused before any work, not drawn as NaN.
    expectFailure({quad, "--eye", "0,0,5", "--target", "0,0,5"}, 1, "");
    expectFailure({quad, "--eye", "0,5,0", "--target", "0,0,0", "--up", "0,1,0"}, 1, "");
    expectFailure({quad, "--near", "0"}, 1, "");
    expectFailure({quad, "--near", "5", "--far", "2"}, 1, "must be closer than the far plane");
    expectFailure({quad, "--near", "2", "--far", "2"}, 1, "must be closer than the far plane");
    expectFailure({quad, "--fovy", "0"}, 1, "");
    expectFailure({quad, "--fovy", "180"}, 1, "");
}

TEST_F(Render, LightFlagsNeedALightBefore) {
    for (const char* flag : {"--light-color", "--light-specular", "--light-ambient", "--atten"})
        expectFailure({flag, "1,1,1"}, 2, std::string(flag) + " applies to the --light before it; give a --light first");
    expectFailure({"--spot", "0,0,-1,30,0"}, 2, "applies to the --light before it");
}

TEST_F(Render, RefusesToOverwriteItsInput) {
    const std::string before = test::readBytes(quad);
    expectFailure({quad, "-o", quad}, 2, "refusing to overwrite");
    expectFailure({quad, "--depth-out", quad}, 2, "refusing to overwrite");
    expectFailure({quad, "--distance-out", dir + "/../" + std::filesystem::path(dir).filename().string() + "/quad.obj"},
                  2, "is the input file");
    EXPECT_EQ(test::readBytes(quad), before);
}

TEST_F(Render, UnknownExtensions) {
    const std::string xyz = dir + "/model.xyz";
    writeText(xyz, "hello");
    expectFailure({xyz, "-o", out}, 1, "model.xyz");
    expectFailure({xyz, "-o", out}, 1, "expected .obj, .ply, .stl, .gltf or .glb");
    // Output formats are checked before rendering, and nothing is written.
    expectFailure({quad, "-o", dir + "/out.bmp"}, 2, "must end in .png or .ppm");
    EXPECT_FALSE(std::filesystem::exists(dir + "/out.bmp"));
    expectFailure({quad, "-o", out, "--depth-out", dir + "/depth.jpg"}, 2, "must end in .pfm or .png");
    expectFailure({quad, "-o", out, "--distance-out", dir + "/dist"}, 2, ".pfm");
    EXPECT_FALSE(std::filesystem::exists(out)) << "a bad --depth-out must fail before the image is written";
    expectFailure({dir + "/missing.obj"}, 1, "missing.obj");
    expectFailure({quad, "-o", dir + "/no/such/folder/out.png"}, 1, "does not exist");
}

TEST_F(Render, HelpListsEveryFlag) {
    const CliResult r = runCli({"render", "--help"});
    EXPECT_EQ(r.status, 0);
    for (const char* flag :
         {"--width", "--height", "--eye", "--target", "--up", "--fovy", "--near", "--far", "--ortho", "--fit", "--light",
          "--light-color", "--light-specular", "--light-ambient", "--atten", "--ambient", "--mat-ambient", "--mat-diffuse",
          "--mat-specular", "--mat-emission", "--shininess", "--shade", "--cull", "--wire", "--background", "--samples",
          "--threads", "--depth-out", "--distance-out", "--frames", "--stats"})
        EXPECT_NE(r.out.find(std::string(flag) + " "), std::string::npos) << flag;
    EXPECT_NE(r.out.find("examples:"), std::string::npos);
}
