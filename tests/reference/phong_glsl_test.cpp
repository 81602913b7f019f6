// prism's per-pixel Phong against an independent per-pixel reference: OSMesa running a GLSL
// Blinn-Phong program (OsmesaOptions::glslPhong, tests/support/osmesa_reference.h) over the
// fixed-function light and material state. First the reference itself is held to the formula
// (prism::blinnPhong at the point each pixel centre sees), then prism's raster Phong is held to
// the reference on a lit sphere (attenuated point light, spot light, directional light,
// highlights) and on a textured, mipmapped, repeating quad seen at an angle, with fixed-function
// Gouraud and with the GLSL Phong. Every comparison prints a "[ reference ]" line and writes
// <build>/test-output/phong_glsl_<case>.png.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "prism/raster/renderer.h"
#include "prism/shading/illumination.h"
#include "reference/reference_scenes.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

namespace {

#define REQUIRE_OSMESA()                                                  \
    do {                                                                  \
        if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available"; \
    } while (0)

OsmesaOptions glslPhong() {
    OsmesaOptions o;
    o.glslPhong = true;
    return o;
}

RenderSettings settings(int w, int h, ShadeMode shade) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    s.shade = shade;
    s.threads = 2;
    return s;
}

Material shiny(const Vec3& diffuse, float shininess) {
    Material m;
    m.ambient = diffuse * 0.3f;
    m.diffuse = diffuse;
    m.specular = {0.8f, 0.8f, 0.8f};
    m.shininess = shininess;
    return m;
}

/// A unit sphere of 48 x 24 cells lit by an attenuated point light, a spot light (exponent 8,
/// 25 degree cone, its edge crossing the sphere) and a dim directional light; the highlights
/// fall inside triangles, where per-vertex lighting would miss them.
Scene litSphere() {
    Scene s = sceneWith(makeSphere(1, 48, 24));
    s.camera.eye = {0.3f, 0.4f, 3.2f};
    s.camera.fovy = 40;
    s.materials = {shiny({0.7f, 0.45f, 0.25f}, 40)};
    s.lightModel.ambient = {0.1f, 0.1f, 0.12f};
    Light spot = pointLight({-1.5f, 1.8f, 2.0f}, {0.6f, 0.7f, 1.0f}, 1, 0.05f, 0.02f);
    spot.spotDirection = normalize(Vec3(0.2f, 0.1f, 0) - spot.position.xyz());
    spot.spotCutoff = 25;
    spot.spotExponent = 8;
    s.lights = {pointLight({1.6f, 1.2f, 1.8f}, {1, 0.95f, 0.9f}, 1, 0.1f, 0.05f), spot,
                directionalLight(normalize(Vec3(-0.3f, -1, 0.4f)), {0.2f, 0.2f, 0.2f})};
    s.background = {0.05f, 0.05f, 0.05f};
    return s;
}

/// A texture whose mip levels all differ: a 16 x 16 checker of two colours with a per-texel
/// hash on top (so a wrong level or weight shows), opaque.
std::shared_ptr<const Texture> noisyChecker(int size) {
    std::vector<Rgba8> t(std::size_t(size) * std::size_t(size));
    const int cell = size / 16;
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u;
            h = (h ^ (h >> 13)) * 0x5bd1e995u;
            const int noise = int((h >> 24) & 0x3f);
            const bool odd = ((i / cell) + (j / cell)) % 2 != 0;
            const int r = (odd ? 200 : 40) + noise / 2, g = (odd ? 180 : 90) + noise / 3, b = (odd ? 60 : 160) + noise / 4;
            t[std::size_t(j) * std::size_t(size) + std::size_t(i)] = Rgba8(r | g << 8 | b << 16 | 255u << 24);
        }
    return std::make_shared<const Texture>(Texture::fromTexels(size, size, std::move(t)));
}

/// A 4 x 6 quad on y = 0 seen from above at an angle, uv repeating 3 x 4.5 times over a 256^2
/// mipmapped texture (GL_REPEAT, trilinear, GL_MODULATE): the level of detail runs from
/// magnification in front to level 3 or so at the back. A point light above it makes a
/// highlight inside the two triangles.
Scene texturedQuad() {
    auto mesh = std::make_shared<Mesh>();
    mesh->positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -4}, {-2, 0, -4}};
    mesh->normals.assign(4, Vec3(0, 1, 0));
    mesh->uvs = {{0, 0}, {3, 0}, {3, 4.5f}, {0, 4.5f}};
    mesh->indices = {0, 1, 2, 0, 2, 3};
    Scene s;
    s.meshes.push_back({mesh, Mat4{}, 0, {}});
    s.camera.eye = {0, 1.6f, 3.0f};
    s.camera.target = {0, 0, -1};
    s.camera.fovy = 55;
    s.camera.near = 0.1f;
    s.camera.far = 30;
    Material m = shiny({0.9f, 0.9f, 0.9f}, 24);
    m.texture = 0;
    s.materials = {m};
    TextureMap map;
    map.texture = noisyChecker(256);
    s.textures = {map};  // default sampler: repeat, trilinear; modulate
    s.lights = {pointLight({0.5f, 1.2f, 0.2f}, {1, 1, 1}, 1, 0.2f, 0.1f)};
    s.background = {0.05f, 0.05f, 0.08f};
    return s;
}

/// The largest R, G or B difference over interior pixels: covered in both images, as are their
/// four neighbours (silhouette pixels, where a one-pixel coverage difference puts surface against
/// background, are counted by ImageDiff::coverageMismatches instead).
int maxInteriorDiff(const Framebuffer& a, const Framebuffer& b, Rgba8 background) {
    int worst = 0;
    const auto both = [&](int x, int y) { return covered(a, x, y, background) && covered(b, x, y, background); };
    for (int y = 1; y + 1 < a.height; ++y)
        for (int x = 1; x + 1 < a.width; ++x)
            if (both(x, y) && both(x - 1, y) && both(x + 1, y) && both(x, y - 1) && both(x, y + 1))
                worst = std::max(worst, maxChannelDistance(a.pixel(x, y), b.pixel(x, y)));
    return worst;
}

struct GlslDiff {
    ImageDiff all;
    int interiorMax = 0;
};

GlslDiff againstGlsl(const std::string& name, const Scene& scene, const RenderSettings& rs) {
    ThreadPool pool(rs.threads);
    const Framebuffer p = renderRaster(scene, rs, pool);
    const Framebuffer g = renderOsmesa(scene, rs, glslPhong());
    const Rgba8 bg = toRgba8(scene.background);
    const GlslDiff d{compare(p, g, bg, 1e-4), maxInteriorDiff(p, g, bg)};
    writeComparison("phong_glsl_" + name, p, g, bg);
    std::printf("[ reference ] phong_glsl_%-22s %s interiorMax=%d\n", name.c_str(), d.all.summary().c_str(),
                d.interiorMax);
    return d;
}

}  // namespace

// The reference first: on a head-on plane (orthographic, so each pixel centre sees a known
// point) with an attenuated point light close to it, every pixel of the GLSL program is
// prism::blinnPhong at that point within 1 level (llvmpipe's float pow, normalize and divide
// against C's round differently in the last bits; measured: max 0 on llvmpipe 15 / Mesa 22.3,
// so the bound is one rounding step). The highlight sits in the middle of two large triangles, where GL's fixed-function
// Gouraud is off by far more: the check that the program really lights per pixel.
TEST(GlslPhong, ReferenceIsTheFormulaAtEveryPixel) {
    REQUIRE_OSMESA();
    Scene s = sceneWith(makeGrid(4, 1));
    s.camera.orthoHalfHeight = 1;
    s.materials = {shiny({0.5f, 0.6f, 0.7f}, 30)};
    s.lightModel.ambient = {0.1f, 0.1f, 0.1f};
    s.lights = {pointLight({0.2f, -0.1f, 0.6f}, {1, 1, 1}, 0.5f, 0.3f, 0.8f)};
    const int w = 80, h = 60;
    const Framebuffer glsl = renderOsmesa(s, settings(w, h, ShadeMode::Phong), glslPhong());
    const Framebuffer gouraud = renderOsmesa(s, settings(w, h, ShadeMode::Gouraud));
    const float aspect = float(w) / float(h);
    int worst = 0, worstGouraud = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec3 p((2 * (float(x) + 0.5f) / float(w) - 1) * aspect, 2 * (float(y) + 0.5f) / float(h) - 1, 0);
            const Vec3 c = blinnPhong(p, {0, 0, 1}, s.camera.eye, SurfaceColors::of(s.materials[0]), s.lights,
                                      s.lightModel);
            worst = std::max(worst, maxChannelDistance(glsl.pixel(x, y), toRgba8(c)));
            worstGouraud = std::max(worstGouraud, maxChannelDistance(gouraud.pixel(x, y), toRgba8(c)));
        }
    std::printf("[ reference ] GLSL Phong vs blinnPhong per pixel: max %d levels (fixed-function Gouraud: %d)\n",
                worst, worstGouraud);
    EXPECT_LE(worst, 1);
    EXPECT_GE(worstGouraud, 40) << "the scene no longer tells per-pixel from per-vertex lighting";
}

// The reference refuses Phong unless asked (fixed-function GL has no twin), and with two-sided
// lighting lights back faces with the flipped normal: a quad seen from behind is lit by a light
// behind it only when two-sided.
TEST(GlslPhong, TwoSidedLightsBackFacesWithTheFlippedNormal) {
    REQUIRE_OSMESA();
    Scene s = sceneWith(makeGrid(4, 1), rotateY(180.0f));  // its normal now points to -z
    s.camera.orthoHalfHeight = 1;
    s.materials = {shiny({0.5f, 0.6f, 0.7f}, 30)};
    s.lightModel.ambient = {0, 0, 0};
    s.lights = {directionalLight({0, 0, 1})};
    RenderSettings rs = settings(16, 16, ShadeMode::Phong);
    rs.cull = CullMode::None;
    EXPECT_THROW(renderOsmesa(s, rs), Error);
    const Framebuffer oneSided = renderOsmesa(s, rs, glslPhong());
    s.lightModel.twoSided = true;
    const Framebuffer twoSided = renderOsmesa(s, rs, glslPhong());
    const Vec3 lit = blinnPhong({0, 0, 0}, {0, 0, 1}, s.camera.eye, SurfaceColors::of(s.materials[0]), s.lights,
                                s.lightModel);
    EXPECT_LE(maxChannelDistance(twoSided.pixel(8, 8), toRgba8(lit)), 1);
    EXPECT_EQ(channel(oneSided.pixel(8, 8), 0), 0);  // n.l < 0 and no ambient: black
    ThreadPool pool(2);
    EXPECT_LE(maxChannelDistance(renderRaster(s, rs, pool).pixel(8, 8), twoSided.pixel(8, 8)), 1);
}

// prism's Phong against the GLSL program. Both evaluate the same formula per pixel from
// perspective-correct interpolated positions and renormalized normals; they differ by (a) the
// space (prism world, GL eye: the same up to rounding), (b) llvmpipe's float pow, normalize and
// reciprocal (its pow is exp2(y log2 x) with polynomial approximations, a few ulps to 1e-4
// relative, most visible in steep highlights), (c) the interpolation: llvmpipe interpolates
// attributes from the plane equations at the pixel centre, prism from its own edge-function
// barycentrics, and (d) edge pixels (coverage rules agree; the silhouette colour follows the
// normal). Measured on this scene: PSNR 81.1 dB, max 1 level on 117 of 35855 covered pixels,
// 0 coverage mismatches. Bound: 70 dB and 3 levels (one rounding step either way, with room for
// a steeper highlight); a light or attenuation term off by a few percent gives 40-50 dB.
TEST(GlslPhong, PrismPhongMatchesOnALitSphere) {
    REQUIRE_OSMESA();
    const GlslDiff g = againstGlsl("sphere", litSphere(), settings(320, 240, ShadeMode::Phong));
    const ImageDiff& d = g.all;
    EXPECT_GE(d.psnr, 70.0) << d.summary();
    EXPECT_LE(d.maxChannelDiff, 3) << d.summary();
    EXPECT_LE(d.coverageMismatches, d.pixels() / 1000) << d.summary();
}

// The textured, mipmapped quad, Gouraud (fixed function) and Phong (GLSL), texture after
// lighting in both. On top of the lighting differences above, the trilinear samples differ where
// the level of detail falls near a level boundary or a weight rounds differently: prism follows
// llvmpipe's lambda (LodMode::Llvmpipe) from 2x2 quad differences, llvmpipe filters in 8-bit
// fixed point with its own weight rounding. The noisy checker makes a wrong level or a shifted
// texel show (tens of levels). Measured: Gouraud PSNR 62.7 dB, interior max 1; Phong PSNR
// 58.1 dB, interior max 2; both with 2 silhouette pixels covered by one renderer only (where the
// whole-image max reaches 17 / 41: surface against background). Bound: 52 dB, interior max 4,
// coverage mismatches under 0.1% of the pixels.
TEST(GlslPhong, TexturedMipmappedQuadMatchesGouraudAndPhong) {
    REQUIRE_OSMESA();
    const Scene s = texturedQuad();
    for (ShadeMode shade : {ShadeMode::Gouraud, ShadeMode::Phong}) {
        const char* name = shade == ShadeMode::Phong ? "tex_quad_phong" : "tex_quad_gouraud";
        const GlslDiff g = againstGlsl(name, s, settings(320, 240, shade));
        const ImageDiff& d = g.all;
        EXPECT_GE(d.psnr, 52.0) << name << ": " << d.summary();
        EXPECT_LE(g.interiorMax, 4) << name << ": " << d.summary();
        EXPECT_LE(d.coverageMismatches, d.pixels() / 1000) << name << ": " << d.summary();
    }
}
