// Textured rendering against OpenGL (OSMesa, fixed function with GL_TEXTURE_2D): a quad seen at
// a steep angle with texture coordinates far outside [0, 1], under every wrap mode and the three
// filters the issue names, the texture environments, and a textured sphere. prism's raster
// samples per fragment with (s, t) derivatives from 2x2 quads and applies the texture to the lit
// colour, as GL does; both renderers get the same texture levels (texture_gl.h uploads prism's
// own mip chain). Every comparison prints a "[ reference ]" line (docs/CORRECTNESS.md collects
// them) and writes <build>/test-output/tex_<case>.png.
//
// Also here: the rasterizer against the ray caster on a textured scene (Phong in both), a looser
// bound because the ray caster's level of detail comes from ray differentials per pixel, not
// from 2x2 quads.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "prism/geometry/primitives.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

namespace {

constexpr int kW = 320, kH = 240;

/// A 4 x 14 quad on y = 0 running away from the camera, (s, t) from (-2.3, -1.7) at the near
/// left corner to (3.1, 7.4) at the far right one.
std::shared_ptr<Mesh> steepQuad() {
    auto m = std::make_shared<Mesh>();
    m->positions = {{-2, 0, 2}, {2, 0, 2}, {2, 0, -12}, {-2, 0, -12}};
    m->normals.assign(4, Vec3(0, 1, 0));
    m->uvs = {{-2.3f, -1.7f}, {3.1f, -1.7f}, {3.1f, 7.4f}, {-2.3f, 7.4f}};
    m->indices = {0, 1, 2, 0, 2, 3};
    return m;
}

/// Lit, slightly shiny white material with texture 0; one directional light and ambient.
Scene litScene() {
    Scene s;
    Material mat;
    mat.ambient = {0.3f, 0.3f, 0.3f};
    mat.diffuse = {0.85f, 0.85f, 0.85f};
    mat.specular = {0.3f, 0.3f, 0.3f};
    mat.shininess = 20;
    mat.texture = 0;
    s.materials = {mat};
    Light l;
    l.position = {normalize(Vec3(0.3f, 1.0f, 0.6f)), 0};
    s.lights = {l};
    s.background = {0.05f, 0.05f, 0.08f};
    return s;
}

Scene quadScene(const Sampler& sampler, TexEnv env = TexEnv::Modulate) {
    Scene s = litScene();
    s.camera.eye = {0, 0.9f, 3.2f};
    s.camera.target = {0, 0, -3};
    s.camera.fovy = 50;
    s.camera.near = 0.1f;
    s.camera.far = 40;
    TextureMap map;
    map.texture = std::make_shared<const Texture>(uvTestTexture(64, 4));
    map.sampler = sampler;
    map.env = env;
    map.envColor = {0.9f, 0.4f, 0.1f};
    s.textures = {map};
    MeshInstance inst;
    inst.mesh = steepQuad();
    s.meshes = {inst};
    return s;
}

Scene sphereScene(ShadeMode) {
    Scene s = litScene();
    s.camera.eye = {0.4f, 0.9f, 3.4f};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 40;
    TextureMap map;
    map.texture = std::make_shared<const Texture>(uvTestTexture(256, 8));
    s.textures = {map};  // default sampler: repeat, trilinear
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(uvSphere(1.0f, 64, 32));
    s.meshes = {inst};
    return s;
}

RenderSettings settings(ShadeMode shade = ShadeMode::Gouraud) {
    RenderSettings r;
    r.width = kW;
    r.height = kH;
    r.shade = shade;
    r.threads = 2;
    return r;
}

const char* wrapName(Wrap w) {
    switch (w) {
        case Wrap::Repeat: return "repeat";
        case Wrap::ClampToEdge: return "clamp";
        case Wrap::MirroredRepeat: return "mirror";
        case Wrap::ClampToBorder: return "border";
    }
    return "?";
}

/// Renders with both, compares, prints and saves; returns the figures.
ImageDiff againstGL(const std::string& name, const Scene& scene, const RenderSettings& rs) {
    ThreadPool pool(rs.threads);
    const Framebuffer p = renderRaster(scene, rs, pool);
    const Framebuffer g = renderOsmesa(scene, rs);
    const ImageDiff d = compare(p, g, toRgba8(scene.background), 1e-4);
    writeComparison("tex_" + name, p, g, toRgba8(scene.background));
    std::printf("[ reference ] tex_%-28s %s\n", name.c_str(), d.summary().c_str());
    return d;
}

struct FilterCase {
    const char* name;
    Filter mag, min;
};
constexpr FilterCase kFilters[] = {
    {"nearest", Filter::Nearest, Filter::Nearest},
    {"linear", Filter::Linear, Filter::Linear},
    {"trilinear", Filter::Linear, Filter::LinearMipmapLinear},
};

}  // namespace

TEST(TextureDifferential, SteepQuadEveryWrapAndFilter) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    for (Wrap w : {Wrap::Repeat, Wrap::ClampToEdge, Wrap::MirroredRepeat, Wrap::ClampToBorder})
        for (const FilterCase& f : kFilters) {
            Sampler s;
            s.wrapS = s.wrapT = w;
            s.magFilter = f.mag;
            s.minFilter = f.min;
            s.borderColor = {0.2f, 0.9f, 0.4f, 1.0f};
            const Scene scene = quadScene(s);
            const ImageDiff d = againstGL(std::string("quad_") + wrapName(w) + "_" + f.name, scene, settings());
            EXPECT_GE(d.psnr, 35.0) << wrapName(w) << " " << f.name << ": " << d.summary();
            EXPECT_LE(d.coverageMismatches, d.pixels() / 1000) << d.summary();
        }
}

TEST(TextureDifferential, MixedWrapPerAxis) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    Sampler s;
    s.wrapS = Wrap::MirroredRepeat;
    s.wrapT = Wrap::ClampToBorder;
    s.borderColor = {0.9f, 0.1f, 0.6f, 1.0f};
    const ImageDiff d = againstGL("quad_mirror_s_border_t", quadScene(s), settings());
    EXPECT_GE(d.psnr, 35.0) << d.summary();
}

TEST(TextureDifferential, TextureEnvironments) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    const std::pair<const char*, TexEnv> envs[] = {
        {"replace", TexEnv::Replace}, {"decal", TexEnv::Decal}, {"blend", TexEnv::Blend}, {"add", TexEnv::Add}};
    for (const auto& [name, env] : envs) {
        Sampler s;  // repeat, trilinear
        const ImageDiff d = againstGL(std::string("quad_env_") + name, quadScene(s, env), settings());
        EXPECT_GE(d.psnr, 35.0) << name << ": " << d.summary();
    }
}

TEST(TextureDifferential, TexturedSphere) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    const ImageDiff d = againstGL("sphere_trilinear", sphereScene(ShadeMode::Gouraud), settings());
    EXPECT_GE(d.psnr, 35.0) << d.summary();
    EXPECT_LE(d.coverageMismatches, d.pixels() / 1000) << d.summary();
}

TEST(TextureDifferential, TexturedQuadMultisampled) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    // One texture sample per pixel at its centre in both (GL without sample shading).
    RenderSettings rs = settings();
    rs.samples = 4;
    Sampler s;
    ThreadPool pool(rs.threads);
    const Scene scene = quadScene(s);
    const Framebuffer p = renderRaster(scene, rs, pool);
    const Framebuffer g = renderOsmesa(scene, rs);
    const double db = psnr(p, g);
    writeComparison("tex_quad_msaa4", p, g, toRgba8(scene.background));
    std::printf("[ reference ] tex_quad_msaa4 (colour only)     PSNR %.1f dB\n", db);
    EXPECT_GE(db, 35.0);
}
// The two renderers of prism on the same textured scene, Phong in both (the ray caster shades
// per hit). The raster's LOD comes from 2x2 quad differences, the ray caster's from the
// neighbouring pixels' rays meeting the hit's tangent plane: the same derivatives up to where
// they are taken (the quad's corner vs the pixel itself), so trilinear weights differ a little
// where the LOD changes fast, and by the raster's float barycentrics against the ray caster's
// watertight hit. Bound: 40 dB (measured 55 dB on the quad, 65 dB on the sphere mesh); the
// OpenGL bound of 35 dB is for a different renderer and stays as it is.
TEST(TextureDifferential, RasterAgreesWithRayCaster) {
    for (const char* which : {"quad", "sphere"}) {
        Sampler s;
        const Scene scene = std::string(which) == "quad" ? quadScene(s) : sphereScene(ShadeMode::Phong);
        const RenderSettings rs = settings(ShadeMode::Phong);
        ThreadPool pool(rs.threads);
        const Framebuffer r = renderRaster(scene, rs, pool);
        const Framebuffer c = renderRaycast(scene, rs, pool);
        const ImageDiff d = compare(r, c, toRgba8(scene.background), 1e-3);
        writeComparison(std::string("tex_raster_vs_raycast_") + which, r, c, toRgba8(scene.background));
        std::printf("[ reference ] tex_raster_vs_raycast_%-8s %s\n", which, d.summary().c_str());
        EXPECT_GE(d.psnr, 40.0) << which << ": " << d.summary();
    }
}

