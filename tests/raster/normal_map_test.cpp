// Normal and bump maps in both renderers (shading/surface_maps.h), against analytic answers:
// a plane bumped by a known height field (the shading normal, read from the normal AOV, is the
// height field's analytic normal at every pixel), a normal map of one constant tilt (the lit
// colour is the analytic one), and the rasterizer's Phong against the ray caster on a
// normal-mapped sphere.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "prism/geometry/primitives.h"
#include "prism/geometry/tangents.h"
#include "prism/image/compare.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/texturing.h"
#include "prism/util/parallel.h"

namespace prism {
namespace {

constexpr int kSize = 64;  ///< the image: 64 x 64 pixels over the quad [-1, 1]^2

/// The quad [-1, 1]^2 at z = 0 facing +z, uv = ((x + 1) / 2, (y + 1) / 2), seen from +z by an
/// orthographic camera that frames it exactly, lit by one directional light from `toLight`.
Scene quadScene(const Material& material, Vec3 toLight = {0, 0, 1}) {
    Scene s;
    s.camera.eye = {0, 0, 5};
    s.camera.orthoHalfHeight = 1;
    s.camera.near = 1;
    s.camera.far = 10;
    Mesh m;
    m.positions = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
    m.normals.assign(4, {0, 0, 1});
    m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    m.indices = {0, 1, 2, 0, 2, 3};
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(std::move(m));
    s.meshes.push_back(inst);
    s.materials = {material};
    Light l;
    l.position = Vec4(normalize(toLight), 0);
    s.lights = {l};
    s.lightModel.ambient = {0, 0, 0};
    return s;
}

RenderSettings settings(bool normals) {
    RenderSettings rs;
    rs.width = rs.height = kSize;
    rs.wantNormal = normals;
    return rs;
}

Framebuffer render(const Scene& s, const RenderSettings& rs, bool raycast) {
    ThreadPool pool(2);
    return raycast ? renderRaycast(s, rs, pool) : renderRaster(s, rs, pool);
}

/// tri(i) = min(i, 127 - i): a roof over 128 texels, rising 1 per texel to 63, falling after 64.
int roof(int i) { return std::min(i, 127 - i); }

/// A 128 x 128 height map h(i, j) = (roof(i) + roof(j)) / 255 (exact in 8 bits): a pyramid of
/// four planes, bilinear filtering reconstructs it exactly between texel centres.
TextureMap pyramidHeights() {
    std::vector<Rgba8> texels;
    for (int j = 0; j < 128; ++j)
        for (int i = 0; i < 128; ++i) {
            const auto h = std::uint8_t(roof(i) + roof(j));
            texels.push_back(packRgba8(h, h, h));
        }
    TextureMap map;
    map.texture = std::make_shared<const Texture>(Texture::fromTexels(128, 128, texels));
    map.sampler.wrapS = map.sampler.wrapT = Wrap::ClampToEdge;
    return map;
}

// The plane displaced by z = k h(s, t), h the pyramid: with x = 2 s - 1, dz/dx = k (dh/ds) / 2
// and dh/ds = +-128 / 255 on each face, so the analytic normal is normalize(-dz/dx, -dz/dy, 1).
// Pixel px's centre is at texel coordinate 2 px + 0.5; central differences one texel apart
// stay on one face of the pyramid for px in [1, 30] and [33, 62] (the ridges excluded), where
// the normal AOV of both renderers must be the analytic normal within 1e-3.
TEST(NormalMaps, BumpedPlaneHasTheHeightFieldsNormal) {
    const float k = 0.5f;
    for (const bool raycast : {false, true})
        for (const bool meshTangents : {true, false}) {
            Material mat;
            mat.bumpTexture = 0;
            mat.bumpScale = k;
            Scene s = quadScene(mat);
            s.textures = {pyramidHeights()};
            if (meshTangents) prepareTangents(s);
            ASSERT_EQ(s.meshes[0].mesh->tangents.size(), meshTangents ? 4u : 0u);
            const Framebuffer fb = render(s, settings(true), raycast);
            int checked = 0;
            double worst = 0;
            for (int py = 0; py < kSize; ++py)
                for (int px = 0; px < kSize; ++px) {
                    auto face = [](int p) { return p >= 1 && p <= 30 ? 1 : p >= 33 && p <= 62 ? -1 : 0; };
                    const int fx = face(px), fy = face(py);
                    if (!fx || !fy) continue;
                    const double slope = k * (128.0 / 255.0) / 2.0;
                    const Vec3d want = normalize(Vec3d(-slope * fx, -slope * fy, 1));
                    const Vec3 got = fb.normal[fb.index(px, py)];
                    worst = std::max(worst, length(Vec3d(got) - want));
                    ++checked;
                }
            EXPECT_EQ(checked, 60 * 60);
            std::printf("bumped plane, %s%s: largest normal error %.3g\n", raycast ? "ray caster" : "rasterizer",
                        meshTangents ? "" : " (per-triangle tangents)", worst);
            EXPECT_LT(worst, 1e-3) << (raycast ? "ray caster" : "rasterizer") << (meshTangents ? "" : ", per-triangle tangents");
        }
}

/// A 4 x 4 normal map of one texel value.
TextureMap constantNormalMap(Rgba8 texel) {
    TextureMap map;
    map.texture = std::make_shared<const Texture>(Texture::fromTexels(4, 4, std::vector<Rgba8>(16, texel)));
    return map;
}

// A normal map of one tilt: the texel (200, 128, 230) is the tangent-space normal
// (2 c / 255 - 1) = (0.5686, 0.0039, 0.8039), xy times normal_scale, normalized; on the quad T =
// +x, B = +y, N = +z, so it is the world normal. With the light from normalize(1, 0, 1) and a
// diffuse 0.8 (no ambient, no specular) the colour is 0.8 max(n . l, 0) at every pixel (the
// tilt's sign matters: towards the light here). Both renderers, and with the rasterizer set to
// Gouraud and flat too (a normal map promotes the draw to per-pixel lighting).
TEST(NormalMaps, ConstantTiltGivesTheAnalyticColour) {
    for (const float scale : {1.0f, 0.5f, -1.0f}) {
        const Vec3d t(2 * 200 / 255.0 - 1, 2 * 128 / 255.0 - 1, 2 * 230 / 255.0 - 1);
        const Vec3d n = normalize(Vec3d(t.x * scale, t.y * scale, t.z));
        const Vec3d l = normalize(Vec3d(1, 0, 1));
        const int want = int(std::lround(255 * 0.8 * std::max(0.0, dot(n, l))));
        Material mat;
        mat.diffuse = {0.8f, 0.8f, 0.8f};
        mat.ambient = {0, 0, 0};
        mat.normalTexture = 0;
        mat.normalScale = scale;
        for (const bool raycast : {false, true})
            for (const ShadeMode mode : {ShadeMode::Phong, ShadeMode::Gouraud, ShadeMode::Flat}) {
                if (raycast && mode != ShadeMode::Phong) continue;
                Scene s = quadScene(mat, {1, 0, 1});
                s.textures = {constantNormalMap(packRgba8(200, 128, 230))};
                prepareTangents(s);
                RenderSettings rs = settings(false);
                rs.shade = mode;
                const Framebuffer fb = render(s, rs, raycast);
                int bad = 0;
                for (const Rgba8 c : fb.color)
                    for (int ch = 0; ch < 3; ++ch) bad += std::abs(channel(c, ch) - want) > 1;
                EXPECT_EQ(bad, 0) << "scale " << scale << (raycast ? " ray caster" : " rasterizer") << " mode " << int(mode)
                                  << ": want " << want << ", pixel (32, 32) " << channel(fb.pixel(32, 32), 0);
            }
    }
    // The unperturbed plane for contrast: 0.8 cos 45 degrees.
    const Framebuffer plain = render(quadScene(Material{}, {1, 0, 1}), settings(false), false);
    EXPECT_EQ(channel(plain.pixel(32, 32), 0), int(std::lround(255 * 0.8 * std::sqrt(0.5))));
}

/// A normal map of a grid of round bumps (each cell a spherical cap's normals), n x n texels.
TextureMap bumpsNormalMap(int n, int cells) {
    std::vector<Rgba8> texels;
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const double cell = double(n) / cells;
            const double u = std::fmod(i + 0.5, cell) / cell * 2 - 1, v = std::fmod(j + 0.5, cell) / cell * 2 - 1;
            const double r2 = u * u + v * v;
            Vec3d nt(0, 0, 1);
            if (r2 < 0.8) nt = normalize(Vec3d(u, v, std::sqrt(1.2 - r2)));
            auto enc = [](double c) { return std::uint8_t(std::lround((c * 0.5 + 0.5) * 255)); };
            texels.push_back(packRgba8(enc(nt.x), enc(nt.y), enc(nt.z)));
        }
    TextureMap map;
    map.texture = std::make_shared<const Texture>(Texture::fromTexels(n, n, texels));
    return map;
}

// The rasterizer (Phong) and the ray caster on one normal-mapped scene: a tessellated sphere
// mesh (MikkTSpace tangents) with a grid of bumps, lit by a point light with a highlight. They
// differ only where their surfaces differ (the ray caster intersects the same triangles, but
// interpolates in its own way, and its texture derivatives come from ray differentials), so
// the images agree to PSNR >= 50 dB (62 measured) and their normal AOVs within 0.05 on 99 % of the pixels
// both cover.
TEST(NormalMaps, RasterizerAndRayCasterAgree) {
    Scene s;
    s.camera.eye = {0, 0.5f, 3};
    s.camera.near = 0.5f;
    s.camera.far = 10;
    Mesh sphere = uvSphere(1.0f, 64, 32);
    computeTangents(sphere);
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(std::move(sphere));
    s.meshes.push_back(inst);
    Material mat;
    mat.diffuse = {0.7f, 0.5f, 0.3f};
    mat.specular = {0.5f, 0.5f, 0.5f};
    mat.shininess = 40;
    mat.normalTexture = 0;
    s.materials = {mat};
    s.textures = {bumpsNormalMap(256, 16)};
    Light l;
    l.position = {2, 3, 4, 1};
    s.lights = {l};
    RenderSettings rs = settings(true);
    rs.width = rs.height = 160;
    rs.shade = ShadeMode::Phong;
    const Framebuffer a = render(s, rs, false), b = render(s, rs, true);
    const ImageDifference d = compareImages(toImage(a), toImage(b));
    EXPECT_GE(d.psnr, 50.0);
    std::printf("normal-mapped sphere, rasterizer vs ray caster: PSNR %.2f dB\n", d.psnr);
    int both = 0, close = 0;
    for (std::size_t i = 0; i < a.normal.size(); ++i) {
        if (a.normal[i] == Vec3(0, 0, 0) || b.normal[i] == Vec3(0, 0, 0)) continue;
        ++both;
        close += length(a.normal[i] - b.normal[i]) < 0.05f;
    }
    EXPECT_GT(both, 8000);
    EXPECT_GE(close, both * 99 / 100) << close << " of " << both;
    std::printf("normal AOVs within 0.05: %d of %d pixels covered by both\n", close, both);
    // And the map does something: against the same sphere without it, the normals differ a lot.
    s.materials[0].normalTexture = -1;
    const Framebuffer c = render(s, rs, false);
    int changed = 0;
    for (std::size_t i = 0; i < a.normal.size(); ++i) changed += length(a.normal[i] - c.normal[i]) > 0.1f;
    EXPECT_GT(changed, both / 4);
    std::printf("normals changed by the map (> 0.1): %d of %d\n", changed, both);
}

}  // namespace
}  // namespace prism
