// Tests of the OpenGL reference itself, against hand-computed expectations: before prism is
// held to OSMesa, OSMesa as driven by osmesa_reference.cpp is held to the formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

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

RenderSettings settings(int w, int h) {
    RenderSettings s;
    s.width = w;
    s.height = h;
    return s;
}

/// A plane filling the view (orthographic), seen head-on by a directional light from the eye.
Scene fullScreenQuad(const Material& mat, const Vec3& lightColor) {
    Scene s = sceneWith(makeGrid(4, 2));
    s.camera.orthoHalfHeight = 1;
    s.materials = {mat};
    s.lights = {directionalLight({0, 0, 1}, lightColor)};
    return s;
}

}  // namespace

TEST(OsmesaSelf, ReportsRenderer) {
    REQUIRE_OSMESA();
    const std::string r = osmesaRendererString();
    std::printf("[ reference ] OSMesa renderer: %s\n", r.c_str());
    RecordProperty("osmesa_renderer", r);
    EXPECT_NE(r.find("Mesa"), std::string::npos);
}

TEST(OsmesaSelf, ClearsToBackgroundAndFarDepth) {
    REQUIRE_OSMESA();
    Scene s;
    s.background = {0.2f, 0.4f, 0.6f};
    const Framebuffer fb = renderOsmesa(s, settings(33, 17));
    ASSERT_EQ(fb.width, 33);
    ASSERT_EQ(fb.height, 17);
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        ASSERT_EQ(fb.color[i] & 0xffffffu, toRgba8(s.background) & 0xffffffu);
        ASSERT_EQ(fb.depth[i], 1.0f);
    }
}

// n.l = 1 everywhere: c = ke + ka Ia + ka La + kd Ld, with the specular term at n.h = 1.
TEST(OsmesaSelf, DirectionalLightOnHeadOnPlaneGivesTheFormula) {
    REQUIRE_OSMESA();
    Material m;
    m.ambient = {0.1f, 0.2f, 0.3f};
    m.diffuse = {0.5f, 0.25f, 0.125f};
    m.emission = {0.05f, 0.0f, 0.1f};
    const Vec3 ld(0.9f, 0.8f, 0.7f);
    Scene s = fullScreenQuad(m, ld);
    s.lightModel.ambient = {0.3f, 0.3f, 0.3f};
    const Framebuffer fb = renderOsmesa(s, settings(64, 48));
    const Vec3 expected = m.emission + m.ambient * s.lightModel.ambient + m.diffuse * ld;
    for (Rgba8 p : fb.color) ASSERT_LE(maxChannelDistance(p, toRgba8(expected)), 1);
}

// A local viewer: the specular highlight of a head-on directional light peaks where the view
// direction is the plane normal, at the centre of the view, and falls off towards the corners.
TEST(OsmesaSelf, LocalViewerSpecularPeaksAtTheCentre) {
    REQUIRE_OSMESA();
    Material m;
    m.ambient = {0, 0, 0};
    m.diffuse = {0, 0, 0};
    m.specular = {1, 1, 1};
    m.shininess = 64;
    Scene s = fullScreenQuad(m, {1, 1, 1});
    s.camera.orthoHalfHeight = 0;  // perspective, so the view direction varies over the plane
    s.camera.fovy = 90;
    s.lightModel.ambient = {0, 0, 0};
    const int w = 64, h = 64;
    const Framebuffer fb = renderOsmesa(s, settings(w, h));
    const Rgba8 centre = fb.pixel(w / 2, h / 2), corner = fb.pixel(0, 0);
    EXPECT_GE(channel(centre, 0), 250);
    EXPECT_LT(channel(corner, 0), channel(centre, 0));
    // The corner pixel against the formula at the point the pixel centre sees.
    const float t = std::tan(radians(45.0f));
    const Vec3 p(5 * t * (0.5f / w * 2 - 1), 5 * t * (0.5f / h * 2 - 1), 0);  // z = 0 plane, eye at z = 5
    const Vec3 c = blinnPhong(p, {0, 0, 1}, s.camera.eye, SurfaceColors::of(m), s.lights, s.lightModel);
    EXPECT_LE(maxChannelDistance(corner, toRgba8(c)), 2) << "expected " << c.x * 255;
}

// Window depth of a plane at eye distance d: z_ndc = (f + n) / (f - n) - 2 f n / ((f - n) d).
TEST(OsmesaSelf, PerspectiveDepthOfAPlaneIsTheFormula) {
    REQUIRE_OSMESA();
    Scene s = sceneWith(makeGrid(10, 1), translate(Vec3(0, 0, -2)));  // eye at z = 5: d = 7
    s.camera.near = 1.5f;
    s.camera.far = 30;
    const Framebuffer fb = renderOsmesa(s, settings(40, 30));
    const double n = 1.5, f = 30, d = 7;
    const double ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * d);
    const double expected = (ndc + 1) / 2;
    for (float z : fb.depth) ASSERT_NEAR(z, expected, 2e-7);
}

TEST(OsmesaSelf, OrthographicDepthIsLinear) {
    REQUIRE_OSMESA();
    Scene s = sceneWith(makeGrid(10, 1), translate(Vec3(0, 0, 1)));  // eye distance 4
    s.camera.orthoHalfHeight = 2;
    s.camera.near = 2;
    s.camera.far = 12;
    const Framebuffer fb = renderOsmesa(s, settings(40, 30));
    const double expected = (4.0 - 2.0) / (12.0 - 2.0);
    for (float z : fb.depth) ASSERT_NEAR(z, expected, 2e-7);
}

// A triangle covers exactly the pixels whose centres are inside it (edges kept off centres).
TEST(OsmesaSelf, CoverageIsThePixelCentreTest) {
    REQUIRE_OSMESA();
    const int w = 64, h = 48;
    // Orthographic with one unit = one pixel: x in [0, w], y in [0, h].
    Mesh tri;
    tri.positions = {{3.3f, 2.2f, 0}, {60.1f, 9.7f, 0}, {21.4f, 44.9f, 0}};
    tri.normals.assign(3, Vec3(0, 0, 1));
    tri.indices = {0, 1, 2};
    Scene s = sceneWith(tri);
    s.camera.eye = {w / 2.0f, h / 2.0f, 5};
    s.camera.target = {w / 2.0f, h / 2.0f, 0};
    s.camera.orthoHalfHeight = h / 2.0f;
    const Framebuffer fb = renderOsmesa(s, settings(w, h));
    const Vec2 a(3.3f, 2.2f), b(60.1f, 9.7f), c(21.4f, 44.9f);
    int mismatches = 0, inside = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec2 p(x + 0.5f, y + 0.5f);
            const bool in = cross(b - a, p - a) > 0 && cross(c - b, p - b) > 0 && cross(a - c, p - c) > 0;
            inside += in;
            mismatches += in != (fb.depth[fb.index(x, y)] < 1.0f);
        }
    EXPECT_GT(inside, 500);
    EXPECT_EQ(mismatches, 0);
}

TEST(OsmesaSelf, CullingFollowsTheWinding) {
    REQUIRE_OSMESA();
    Mesh tri;  // clockwise as seen from the camera: a back face
    tri.positions = {{-1, -1, 0}, {-1, 1, 0}, {1, -1, 0}};
    tri.normals.assign(3, Vec3(0, 0, 1));
    tri.indices = {0, 1, 2};
    const Scene s = sceneWith(tri);
    const auto coveredPixels = [&](CullMode mode) {
        RenderSettings rs = settings(32, 32);
        rs.cull = mode;
        const Framebuffer fb = renderOsmesa(s, rs);
        int n = 0;
        for (float z : fb.depth) n += z < 1.0f;
        return n;
    };
    EXPECT_EQ(coveredPixels(CullMode::Back), 0);
    EXPECT_GT(coveredPixels(CullMode::Front), 0);
    EXPECT_EQ(coveredPixels(CullMode::Front), coveredPixels(CullMode::None));
}

// GL_COLOR_MATERIAL(AMBIENT_AND_DIFFUSE): the vertex colour replaces ka and kd.
TEST(OsmesaSelf, VertexColorsReplaceAmbientAndDiffuse) {
    REQUIRE_OSMESA();
    Mesh quad = makeGrid(4, 1);
    quad.colors.assign(quad.positions.size(), Vec3(0.25f, 0.5f, 1.0f));
    Scene s = sceneWith(quad);
    s.camera.orthoHalfHeight = 1;
    s.lights = {directionalLight({0, 0, 1}, {0.5f, 0.5f, 0.5f})};
    s.lightModel.ambient = {0.2f, 0.2f, 0.2f};
    const Framebuffer fb = renderOsmesa(s, settings(16, 16));
    const Vec3 expected = Vec3(0.25f, 0.5f, 1.0f) * 0.2f + Vec3(0.25f, 0.5f, 1.0f) * 0.5f;
    for (Rgba8 p : fb.color) ASSERT_LE(maxChannelDistance(p, toRgba8(expected)), 1);
}

// Flat shading: one colour per triangle, lit with the face normal at the last vertex.
TEST(OsmesaSelf, FlatShadingIsOneColourPerTriangle) {
    REQUIRE_OSMESA();
    Mesh tri;
    tri.positions = {{-2, -2, 0}, {2, -2, 0}, {0, 2, 0}};
    tri.normals = {normalize(Vec3(-1, 0, 1)), normalize(Vec3(1, 0, 1)), normalize(Vec3(0, 1, 1))};
    tri.indices = {0, 1, 2};
    Scene s = sceneWith(tri);
    s.lights = {pointLight({1, 1, 3}, {1, 1, 1})};
    RenderSettings rs = settings(48, 48);
    rs.shade = ShadeMode::Flat;
    const Framebuffer fb = renderOsmesa(s, rs);
    const Vec3 lit = blinnPhong(tri.positions[2], {0, 0, 1}, s.camera.eye, SurfaceColors::of(s.materials[0]),
                                s.lights, s.lightModel);
    int n = 0;
    for (std::size_t i = 0; i < fb.color.size(); ++i) {
        if (fb.depth[i] == 1.0f) continue;
        ++n;
        ASSERT_LE(maxChannelDistance(fb.color[i], toRgba8(lit)), 1);
    }
    EXPECT_GT(n, 100);
}

TEST(OsmesaSelf, MultisamplingBlendsEdges) {
    REQUIRE_OSMESA();
    Mesh tri;
    tri.positions = {{-2, -2, 0}, {2, -1.3f, 0}, {0.3f, 2, 0}};
    tri.normals.assign(3, Vec3(0, 0, 1));
    tri.indices = {0, 1, 2};
    Scene s = sceneWith(tri);
    s.materials[0].emission = {1, 1, 1};
    RenderSettings rs = settings(32, 32);
    const auto partial = [&](int samples) {
        rs.samples = samples;
        const Framebuffer fb = renderOsmesa(s, rs);
        int n = 0;
        for (Rgba8 p : fb.color) n += channel(p, 0) != 0 && channel(p, 0) != 255;
        return n;
    };
    EXPECT_EQ(partial(1), 0);
    EXPECT_GT(partial(4), 20);
}

TEST(OsmesaSelf, RefusesPhongAndTooManyLights) {
    REQUIRE_OSMESA();
    Scene s = sceneWith(makeCube(1));
    RenderSettings rs = settings(8, 8);
    rs.shade = ShadeMode::Phong;
    EXPECT_THROW(renderOsmesa(s, rs), Error);
    rs.shade = ShadeMode::Gouraud;
    s.lights.assign(9, Light{});
    EXPECT_THROW(renderOsmesa(s, rs), Error);
}

TEST(OsmesaSelf, RendererIsReusableAcrossScenesAndSizes) {
    REQUIRE_OSMESA();
    OsmesaRenderer r;
    Scene s = sceneWith(makeSphere(1, 16, 8));
    s.lights = {directionalLight({0, 0, 1})};
    const Framebuffer a = r.render(s, settings(40, 30));
    const Framebuffer b = r.render(s, settings(20, 10));
    const Framebuffer c = r.render(s, settings(40, 30));
    EXPECT_EQ(b.width, 20);
    EXPECT_EQ(a.color, c.color);
    EXPECT_EQ(a.depth, c.depth);
    EXPECT_EQ(r.triangleCount(), 16u * 8u * 2u - 32u);
}

// Mesa 22.3 evaluates shininess 0 under an attenuated light as (n.l)^(n.l), not the spec's 1;
// the reference's workaround (a tiny positive shininess) restores the spec's value.
TEST(OsmesaSelf, ShininessZeroWorkaroundRestoresTheSpec) {
    REQUIRE_OSMESA();
    Material m;
    m.ambient = m.diffuse = {0, 0, 0};
    m.specular = {1, 1, 1};
    m.shininess = 0;
    Scene s = fullScreenQuad(m, {1, 1, 1});
    s.lightModel.ambient = {0, 0, 0};
    // Grazing light, n.l = 0.1, with a negligible but non-default attenuation.
    s.lights = {pointLight(Vec3(0, 0, 0) + Vec3(std::sqrt(1 - 0.01f), 0, 0.1f) * 1000.0f, {1, 1, 1}, 1, 1e-9f)};
    OsmesaOptions raw;
    raw.shininessZeroWorkaround = false;
    const Framebuffer mesa = renderOsmesa(s, settings(8, 8), raw);
    const Framebuffer spec = renderOsmesa(s, settings(8, 8));
    const Vec3 want = blinnPhong({0, 0, 0}, {0, 0, 1}, s.camera.eye, SurfaceColors::of(m), s.lights, s.lightModel);
    EXPECT_LE(maxChannelDistance(spec.pixel(4, 4), toRgba8(want)), 1);
    EXPECT_NEAR(channel(mesa.pixel(4, 4), 0), 255.0 * std::pow(0.1, 0.1), 3.0) << "Mesa's (n.l)^(n.l) is gone?";
}
