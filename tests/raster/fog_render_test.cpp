// Fog in both renderers against the analytic answer: an emission-only plane tilted away from the
// camera, so every pixel has its own eye-plane depth c = |z_eye| (found here by intersecting the
// pixel centre's ray with the plane, this file's own pinhole and orthographic maths), and
// its colour must be f(c) C + (1 - f(c)) C_fog with OpenGL's f. The rasterizer fogs its stored
// 8-bit colour, the ray caster its float colour; both within one step of 255 of the formula.
// The background is not fogged (OpenGL fogs fragments, not the clear colour).
#include <gtest/gtest.h>

#include <cmath>

#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/shading/fog.h"

namespace prism {
namespace {

const Vec3d kCentre{0, 0, -10};
const Vec3d kNormal = normalize(Vec3d{0, 0.5, 1});
const Vec3d kU{1, 0, 0};
const Vec3d kV = normalize(cross(kNormal, kU));
constexpr double kHalfU = 4, kHalfV = 20;
const Vec3 kEmission{0.8f, 0.4f, 0.2f};  // 204, 102, 51: exact in 8 bits

Scene fogScene(const Fog& fog, bool ortho) {
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.fovy = 60;
    s.camera.near = 0.5f;
    s.camera.far = 50;
    if (ortho) s.camera.orthoHalfHeight = 5;
    s.background = {0.1f, 0.2f, 0.3f};
    s.fog = fog;
    auto mesh = std::make_shared<Mesh>();
    for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}})
        mesh->positions.push_back(Vec3(kCentre + kU * (a * kHalfU) + kV * (b * kHalfV)));
    mesh->normals.assign(4, Vec3(kNormal));
    mesh->indices = {0, 1, 2, 0, 2, 3};
    Material m;
    m.ambient = m.diffuse = m.specular = {0, 0, 0};
    m.emission = kEmission;
    s.materials = {m};
    MeshInstance inst;
    inst.mesh = mesh;
    s.meshes.push_back(inst);
    return s;
}

/// The plane point seen through pixel (x, y)'s centre, if inside the quad away from its edges.
bool planePoint(const Scene& s, int W, int H, int x, int y, Vec3d& p) {
    const double aspect = double(W) / H, xn = (x + 0.5) / W * 2 - 1, yn = (y + 0.5) / H * 2 - 1;
    Vec3d o{0, 0, 0}, d;
    if (s.camera.orthographic()) {
        o = Vec3d{xn * 5 * aspect, yn * 5, 0};
        d = Vec3d{0, 0, -1};
    } else {
        const double t = std::tan(radians(30.0));
        d = Vec3d{xn * t * aspect, yn * t, -1};
    }
    const double t = dot(kNormal, kCentre - o) / dot(kNormal, d);
    p = o + d * t;
    const double u = dot(p - kCentre, kU), v = dot(p - kCentre, kV);
    return std::abs(u) < kHalfU - 0.2 && std::abs(v) < kHalfV - 0.2;
}

/// Whether pixel (x, y) shows the background for certain (well outside the quad in u).
bool surelyBackground(const Scene& s, int W, int H, int x, int y) {
    Vec3d p;
    (void)planePoint(s, W, H, x, y, p);
    return std::abs(dot(p - kCentre, kU)) > kHalfU + 0.3;
}

/// Compares every pixel with the formula; `eightBit`: fog applied to the 8-bit colour.
void expectFogged(const Framebuffer& fb, const Scene& s, bool eightBit, int tolerance, const std::string& what) {
    const Fog& fog = s.fog;
    int checked = 0, bad = 0, background = 0;
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) {
            const Rgba8 got = fb.color[fb.index(x, y)];
            Vec3d p;
            if (!planePoint(s, fb.width, fb.height, x, y, p)) {
                if (surelyBackground(s, fb.width, fb.height, x, y)) {
                    ++background;
                    if ((got | 0xff000000u) != (toRgba8(s.background) | 0xff000000u) && bad++ < 5)
                        ADD_FAILURE() << what << ": background pixel (" << x << ", " << y << ") was fogged";
                }
                continue;
            }
            const double c = -p.z;  // |z_eye|: the camera looks down -z from the origin
            double f = 1;
            if (fog.mode == FogMode::Linear) f = (fog.end - c) / (fog.end - fog.start);
            if (fog.mode == FogMode::Exp) f = std::exp(-fog.density * c);
            if (fog.mode == FogMode::Exp2) f = std::exp(-(fog.density * c) * (fog.density * c));
            f = std::clamp(f, 0.0, 1.0);
            ++checked;
            for (int k = 0; k < 3; ++k) {
                const double e = k == 0 ? kEmission.x : k == 1 ? kEmission.y : kEmission.z;
                const double in = eightBit ? std::round(e * 255) / 255 : e;
                const double fc = k == 0 ? fog.color.x : k == 1 ? fog.color.y : fog.color.z;
                const double want = (f * in + (1 - f) * fc) * 255;
                if (std::abs(channel(got, k) - want) > tolerance + 0.5 && bad++ < 5)
                    ADD_FAILURE() << what << ": pixel (" << x << ", " << y << ") channel " << k << " is "
                                  << int(channel(got, k)) << ", want " << want << " (c = " << c << ", f = " << f << ")";
            }
        }
    EXPECT_EQ(bad, 0) << what;
    EXPECT_GT(checked, fb.width * fb.height / 3) << what;
    EXPECT_GT(background, 0) << what;
}

std::vector<Fog> fogs() {
    Fog linear;
    linear.mode = FogMode::Linear;
    linear.start = 5;
    linear.end = 15;
    linear.color = {0.9f, 0.9f, 1.0f};
    Fog exp = linear;
    exp.mode = FogMode::Exp;
    exp.density = 0.12f;
    Fog exp2 = exp;
    exp2.mode = FogMode::Exp2;
    exp2.density = 0.09f;
    return {linear, exp, exp2};
}

TEST(FogRender, RasterMatchesTheFormulaPerPixel) {
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = 80;
    rs.height = 60;
    for (const Fog& fog : fogs())
        for (bool ortho : {false, true})
            for (ShadeMode shade : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
                const Scene s = fogScene(fog, ortho);
                rs.shade = shade;
                const std::string what = std::string(fogModeName(fog.mode)) + (ortho ? " ortho" : " perspective") +
                                         " shade " + std::to_string(int(shade));
                rs.samples = 1;
                expectFogged(renderRaster(s, rs, pool), s, true, 1, what);
                // Fogged per sample before the resolve: the mean of 4 samples' factors.
                rs.samples = 4;
                expectFogged(renderRaster(s, rs, pool), s, true, 2, what + " 4 samples");
            }
}

TEST(FogRender, RaycastMatchesTheFormulaPerPixel) {
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = 80;
    rs.height = 60;
    for (const Fog& fog : fogs())
        for (bool ortho : {false, true}) {
            const Scene s = fogScene(fog, ortho);
            expectFogged(renderRaycast(s, rs, pool), s, false, 1,
                         std::string("raycast ") + fogModeName(fog.mode) + (ortho ? " ortho" : " perspective"));
        }
}

// The same bytes at any thread count and with or without the SIMD kernels; fog off leaves the
// image as it was.
TEST(FogRender, DeterministicAndOffIsUnchanged) {
    ThreadPool one(1), two(2);
    RenderSettings rs;
    rs.width = 80;
    rs.height = 60;
    const Scene s = fogScene(fogs()[2], false);
    const Framebuffer a = renderRaster(s, rs, one);
    const Framebuffer b = renderRaster(s, rs, two);
    RenderSettings scalar = rs;
    scalar.simd = false;
    const Framebuffer c = renderRaster(s, scalar, two);
    EXPECT_EQ(a.color, b.color);
    EXPECT_EQ(a.color, c.color);
    EXPECT_EQ(renderRaycast(s, rs, one).color, renderRaycast(s, rs, two).color);
    Scene clear = s;
    clear.fog.mode = FogMode::Off;
    const Framebuffer off = renderRaster(clear, rs, two);
    for (std::size_t i = 0; i < off.color.size(); ++i)
        if (off.depth[i] < 1) {
            ASSERT_EQ(off.color[i] | 0xff000000u, packRgba8(204, 102, 51)) << i;
        }
}

}  // namespace
}  // namespace prism
