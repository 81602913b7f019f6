// Per-material sidedness (Material::doubleSided, glTF's doubleSided): a double-sided material is
// never culled and its back side is lit with the flipped normal; a one-sided one is culled by
// RenderSettings::cull and lit with its front normal. Checked on two quads seen from behind,
// with the exact colour each must get, in one mesh of one material (the draw-wide path) and in
// one mesh of two materials (culling per triangle), in every shading mode and both renderers.
#include <gtest/gtest.h>

#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "support/raster_reference.h"

namespace prism {
namespace {

/// Two unit quads side by side (left: x in [-2.2, -0.2], right: x in [0.2, 2.2]) in the plane
/// z = 0, wound so that their front faces -z, seen from the camera at +z: both show their back.
/// A directional light from +z (diffuse 1), no ambient light, material diffuse 0.8 and no
/// specular: a lit back side is 0.8 (204), an unlit one black, a culled one the background.
Scene backsideQuads(bool leftDouble, bool rightDouble, bool oneMaterial) {
    Scene s;
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 60;
    s.lightModel.ambient = {0, 0, 0};
    Light l;
    l.position = {0, 0, 1, 0};
    l.specular = {0, 0, 0};
    s.lights = {l};
    s.background = {0, 0, 1};
    std::vector<Vec3> p;
    for (float x0 : {-2.2f, 0.2f}) {
        const float x1 = x0 + 2;
        // Clockwise seen from +z: the front faces -z.
        for (Vec3 v : {Vec3{x0, -1, 0}, Vec3{x1, 1, 0}, Vec3{x1, -1, 0}, Vec3{x0, -1, 0}, Vec3{x0, 1, 0}, Vec3{x1, 1, 0}})
            p.push_back(v);
    }
    auto m = test::meshOfTriangles(p);
    m->normals.assign(p.size(), {0, 0, -1});
    Material mat;
    mat.ambient = {0, 0, 0};
    mat.diffuse = {0.8f, 0.8f, 0.8f};
    mat.specular = {0, 0, 0};
    Material left = mat, right = mat;
    left.doubleSided = leftDouble;
    right.doubleSided = rightDouble;
    if (oneMaterial) {
        m->materials = {left};
    } else {
        m->materials = {left, right};
        m->materialIds = {0, 0, 1, 1};
    }
    s.meshes.push_back(test::instanceOf(m));
    return s;
}

enum class Seen { Lit, Unlit, Culled };

void expectQuads(const Framebuffer& fb, Seen left, Seen right, const std::string& what) {
    auto want = [](Seen s) {
        return s == Seen::Lit ? packRgba8(204, 204, 204) : s == Seen::Unlit ? packRgba8(0, 0, 0) : packRgba8(0, 0, 255);
    };
    const int y = fb.height / 2;
    // Quad centres at x = -1.2 and 1.2: well inside each quad's image.
    const int xl = fb.width / 2 - fb.width / 6, xr = fb.width / 2 + fb.width / 6;
    EXPECT_EQ(fb.color[fb.index(xl, y)] | 0xff000000u, want(left)) << what << " (left)";
    EXPECT_EQ(fb.color[fb.index(xr, y)] | 0xff000000u, want(right)) << what << " (right)";
}

TEST(DoubleSided, CulledOrLitPerMaterial) {
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = 96;
    rs.height = 48;
    for (ShadeMode shade : {ShadeMode::Flat, ShadeMode::Gouraud, ShadeMode::Phong}) {
        rs.shade = shade;
        const std::string mode = " shade " + std::to_string(int(shade));
        // One material for the whole mesh: the draw's culling and lighting.
        expectQuads(renderRaster(backsideQuads(true, true, true), rs, pool), Seen::Lit, Seen::Lit, "double" + mode);
        expectQuads(renderRaster(backsideQuads(false, false, true), rs, pool), Seen::Culled, Seen::Culled, "single" + mode);
        // Two materials: culled per triangle.
        expectQuads(renderRaster(backsideQuads(true, false, false), rs, pool), Seen::Lit, Seen::Culled, "mixed" + mode);
        expectQuads(renderRaster(backsideQuads(false, true, false), rs, pool), Seen::Culled, Seen::Lit, "mixed'" + mode);
        // Culling off: the one-sided quad shows its back lit by its front normal (black).
        RenderSettings none = rs;
        none.cull = CullMode::None;
        expectQuads(renderRaster(backsideQuads(true, false, false), none, pool), Seen::Lit, Seen::Unlit, "cull none" + mode);
        // The ray caster culls nothing; it lights as the rasterizer does.
        expectQuads(renderRaycast(backsideQuads(true, false, false), rs, pool), Seen::Lit, Seen::Unlit, "raycast" + mode);
    }
}

// The SIMD assembly pre-pass (culling 4 triangles at a time) is skipped for mixed sidedness; the
// uniform cases keep it and give the scalar path's bytes.
TEST(DoubleSided, SameBytesWithAndWithoutSimd) {
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = 96;
    rs.height = 48;
    for (bool oneMaterial : {true, false}) {
        const Scene s = backsideQuads(true, false, oneMaterial);
        rs.simd = true;
        const Framebuffer a = renderRaster(s, rs, pool);
        rs.simd = false;
        const Framebuffer b = renderRaster(s, rs, pool);
        EXPECT_EQ(a.color, b.color);
    }
}

}  // namespace
}  // namespace prism
