// prism::blinnPhong against OSMesa's per-vertex fixed-function lighting, independent of
// prism's rasterizer: GL lights vertices, prism's shared illumination function lights the same
// points, and the colours must agree to 8-bit rounding.
//
// Two set-ups:
//  - Many small flat-shaded triangles, each lit once by GL at its provoking (last) vertex with
//    that vertex's own normal: one exact GL lighting result per triangle, thousands per scene,
//    under random materials and random point, directional and spot lights with attenuation,
//    front and back faces with two-sided lighting.
//  - One large Gouraud triangle, whose pixels are GL's interpolation of its three lit vertex
//    colours; the test interpolates blinnPhong's three colours the same way (perspective-
//    correct, at pixel centres) and compares every interior pixel and the pixels at the vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "prism/shading/illumination.h"
#include "reference/reference_scenes.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

namespace {

int channelDistance(Rgba8 a, Rgba8 b) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(channel(a, c)) - int(channel(b, c))));
    return d;
}

struct Rng {
    std::mt19937 gen;
    explicit Rng(unsigned seed) : gen(seed) {}
    float uniform(float a, float b) { return std::uniform_real_distribution<float>(a, b)(gen); }
    Vec3 color(float a, float b) { return {uniform(a, b), uniform(a, b), uniform(a, b)}; }
    Vec3 unit() {
        for (;;) {
            const Vec3 v(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1));
            const float l = length(v);
            if (l > 0.1f && l <= 1) return v / l;
        }
    }
};

Material randomMaterial(Rng& r) {
    Material m;
    m.ambient = r.color(0, 0.5f);
    m.diffuse = r.color(0, 0.8f);
    m.specular = r.color(0, 0.8f);
    m.emission = r.color(0, 0.1f);
    m.shininess = r.uniform(0, 1) < 0.1f ? 0.0f : r.uniform(1, 128);
    return m;
}

/// World units are pixels: the image spans [0, size]^2 in x and y, the surface lies near z = 0.
Light randomLight(Rng& r, float size) {
    Light l;
    const float kind = r.uniform(0, 3);
    if (kind < 1) {
        l.position = {r.unit() * 3.0f, 0};
        l.position.z = std::abs(l.position.z) + 0.5f;  // mostly from the viewer's side
    } else {
        l.position = {r.uniform(-0.2f, 1.2f) * size, r.uniform(-0.2f, 1.2f) * size, r.uniform(20, 2 * size), 1};
        l.constantAttenuation = r.uniform(0.5f, 1.5f);
        l.linearAttenuation = r.uniform(0, 2.0f / size);
        l.quadraticAttenuation = r.uniform(0, 2.0f / (size * size));
        if (kind >= 2) {
            // A spot light pointing roughly at the middle of the image.
            const Vec3 middle(size / 2 + r.uniform(-0.2f, 0.2f) * size, size / 2 + r.uniform(-0.2f, 0.2f) * size, 0);
            l.spotDirection = middle - l.position.xyz();
            l.spotCutoff = r.uniform(10, 90);
            l.spotExponent = r.uniform(0, 64);
        }
    }
    l.ambient = r.color(0, 0.2f);
    l.diffuse = r.color(0.2f, 0.8f);
    l.specular = r.uniform(0, 1) < 0.5f ? l.diffuse : r.color(0.2f, 0.8f);
    return l;
}

/// True when a lighting result at (p, n) sits on one of GL's discontinuities, where a rounding
/// difference in the inputs flips a whole term: n.l = 0 (the specular switch) and the spot cone's
/// edge. Such samples say nothing about the formula and are skipped.
///
/// Also skipped: shininess 0 where n.h <= 0 < n.l under an attenuated or spot light. prism
/// follows the spec, (max(n.h, 0))^0 = 1; Mesa's general path (which the reference forces for
/// shininess 0, see OsmesaOptions::shininessZeroWorkaround) computes pow(0, tiny) = 0 there.
bool nearDiscontinuity(const Vec3& p, const Vec3& n, const Scene& s, const Material& m) {
    const Vec3 v = normalize(s.camera.eye - p);
    for (const Light& L : s.lights) {
        const Vec3 l = directionToLight(L, p);
        if (std::abs(dot(n, l)) < 2e-3f) return true;
        if (m.shininess == 0 && dot(n, l) > 0 && dot(n, normalize(l + v)) <= 2e-3f) return true;
        if (L.spotCutoff != 180.0f) {
            const float c = dot(-l, normalize(L.spotDirection));
            if (std::abs(c - std::cos(radians(L.spotCutoff))) < 2e-3f) return true;
        }
    }
    return false;
}

struct Tally {
    int samples = 0, skipped = 0, maxDiff = 0;
    int histogram[4] = {0, 0, 0, 0};  // 0, 1, 2, >= 3 steps
    void add(int d) {
        ++samples;
        maxDiff = std::max(maxDiff, d);
        ++histogram[std::min(d, 3)];
    }
};

}  // namespace

TEST(Lighting, BlinnPhongMatchesGlVertexLightingOnRandomScenes) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    constexpr int kCell = 16, kCells = 16, kSize = kCell * kCells, kScenes = 8;
    OsmesaOptions options;
    options.flatFaceNormals = false;  // light with the provoking vertex's own normal
    OsmesaRenderer gl(options);
    RenderSettings rs;
    rs.width = rs.height = kSize;
    rs.shade = ShadeMode::Flat;
    rs.cull = CullMode::None;
    Tally tally;
    for (int sceneIndex = 0; sceneIndex < kScenes; ++sceneIndex) {
        Rng r(1234u + unsigned(sceneIndex));
        Scene s;
        s.camera.eye = {kSize / 2.0f, kSize / 2.0f, 300};
        s.camera.target = {kSize / 2.0f, kSize / 2.0f, 0};
        s.camera.orthoHalfHeight = kSize / 2.0f;
        s.camera.near = 100;
        s.camera.far = 500;
        s.lightModel.ambient = r.color(0, 0.3f);
        s.lightModel.twoSided = sceneIndex % 2 == 1;
        const int lightCount = 1 + sceneIndex % 4 * 2;  // 1, 3, 5, 7 lights
        for (int i = 0; i < lightCount; ++i) s.lights.push_back(randomLight(r, float(kSize)));
        s.materials.clear();
        struct Expect {
            int x, y;
            Vec3 p, n;
            int material;
        };
        std::vector<Expect> expects;
        for (int cy = 0; cy < kCells; ++cy)
            for (int cx = 0; cx < kCells; ++cx) {
                const float x0 = float(cx * kCell), y0 = float(cy * kCell), z = r.uniform(-30, 30);
                const bool back = r.uniform(0, 1) < 0.3f;
                Mesh tri;
                const Vec3 a(x0 + 1, y0 + 1, z), b(x0 + kCell - 1, y0 + 1, z), c(x0 + 1, y0 + kCell - 1, z);
                // Front faces wind counter-clockwise on screen; the provoking vertex c comes last.
                tri.positions = back ? std::vector<Vec3>{b, a, c} : std::vector<Vec3>{a, b, c};
                const Vec3 n = r.unit();
                tri.normals = {r.unit(), r.unit(), n};
                tri.indices = {0, 1, 2};
                s.materials.push_back(randomMaterial(r));
                s.meshes.push_back({std::make_shared<const Mesh>(tri), Mat4{}, int(s.materials.size()) - 1, {}});
                // GL lights a back face with the reversed normal when two-sided lighting is on.
                const Vec3 litNormal = back && s.lightModel.twoSided ? -n : n;
                expects.push_back({cx * kCell + 4, cy * kCell + 4, c, litNormal, int(s.materials.size()) - 1});
            }
        const Framebuffer fb = gl.render(s, rs);
        for (const Expect& e : expects) {
            if (nearDiscontinuity(e.p, e.n, s, s.materials[std::size_t(e.material)])) {
                ++tally.skipped;
                continue;
            }
            const Vec3 want = blinnPhong(e.p, e.n, s.camera.eye, SurfaceColors::of(s.materials[std::size_t(e.material)]),
                                         s.lights, s.lightModel);
            const Rgba8 got = fb.pixel(e.x, e.y);
            const int d = channelDistance(got, toRgba8(want));
            tally.add(d);
            if (d > 1)
                ADD_FAILURE() << "scene " << sceneIndex << " cell (" << e.x / kCell << "," << e.y / kCell << "): GL "
                              << int(channel(got, 0)) << "," << int(channel(got, 1)) << "," << int(channel(got, 2))
                              << " blinnPhong " << want.x * 255 << "," << want.y * 255 << "," << want.z * 255;
        }
    }
    std::printf("[ reference ] blinnPhong vs GL vertex lighting: %d samples (%d skipped at discontinuities), "
                "max diff %d, |diff| = 0: %d, 1: %d, 2: %d, >=3: %d\n",
                tally.samples, tally.skipped, tally.maxDiff, tally.histogram[0], tally.histogram[1], tally.histogram[2],
                tally.histogram[3]);
    RecordProperty("samples", tally.samples);
    RecordProperty("max_channel_diff", tally.maxDiff);
    EXPECT_GT(tally.samples, kScenes * kCells * kCells * 9 / 10);
    // Measured: every sample agrees exactly (llvmpipe, Mesa 22.3); allow one 8-bit step.
    EXPECT_LE(tally.maxDiff, 1);
}

namespace {

/// Renders one large Gouraud triangle and compares every pixel whose centre is well inside it
/// with blinnPhong's vertex colours interpolated perspective-correctly at that centre.
void compareGouraudTriangle(bool orthographic) {
    const int w = 160, h = 120;
    Scene s;
    s.camera.eye = {0.3f, 0.2f, 6};
    s.camera.target = {0, 0, 0};
    s.camera.fovy = 50;
    s.camera.near = 1;
    s.camera.far = 20;
    if (orthographic) s.camera.orthoHalfHeight = 2.5f;
    Mesh tri;
    tri.positions = {{-2.8f, -1.9f, -1.5f}, {2.6f, -1.6f, 0.8f}, {-0.4f, 2.1f, 0.2f}};
    tri.normals = {normalize(Vec3(-0.6f, -0.3f, 1)), normalize(Vec3(0.7f, -0.2f, 1)), normalize(Vec3(0.1f, 0.8f, 1))};
    tri.indices = {0, 1, 2};
    s.materials[0].ambient = {0.2f, 0.1f, 0.1f};
    s.materials[0].diffuse = {0.7f, 0.5f, 0.3f};
    s.materials[0].specular = {0.6f, 0.6f, 0.6f};
    s.materials[0].shininess = 12;
    s.meshes.push_back({std::make_shared<const Mesh>(tri), Mat4{}, 0, {}});
    s.lights = {pointLight({3, 2, 4}, {0.9f, 0.9f, 0.8f}, 1, 0.05f, 0.01f), directionalLight({-1, 0.5f, 1}, {0.3f, 0.3f, 0.4f})};
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    const Framebuffer fb = renderOsmesa(s, rs);

    Vec3 color[3];
    Vec2 screen[3];
    float clipW[3];
    const Mat4 vp = viewport(float(w), float(h)) * s.camera.projection(float(w) / float(h)) * s.camera.view();
    for (int i = 0; i < 3; ++i) {
        color[i] = blinnPhong(tri.positions[i], tri.normals[i], s.camera.eye, SurfaceColors::of(s.materials[0]),
                              s.lights, s.lightModel);
        const Vec4 clip = vp * Vec4(tri.positions[i], 1);
        clipW[i] = clip.w;
        screen[i] = {clip.x / clip.w, clip.y / clip.w};
    }
    const float area = cross(screen[1] - screen[0], screen[2] - screen[0]);
    ASSERT_GT(area, 0);
    int compared = 0, maxDiff = 0, atVertex[3] = {-1, -1, -1};
    float nearest[3] = {0, 0, 0};  // the largest barycentric seen per vertex
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const Vec2 p(x + 0.5f, y + 0.5f);
            const float l0 = cross(screen[2] - screen[1], p - screen[1]) / area;
            const float l1 = cross(screen[0] - screen[2], p - screen[2]) / area;
            const float l2 = 1 - l0 - l1;
            const float margin = 0.01f;
            if (l0 < margin || l1 < margin || l2 < margin) continue;
            // Perspective-correct weights: screen barycentrics divided by clip w, renormalized.
            const float q0 = l0 / clipW[0], q1 = l1 / clipW[1], q2 = l2 / clipW[2], qs = q0 + q1 + q2;
            const Vec3 want = (color[0] * q0 + color[1] * q1 + color[2] * q2) / qs;
            const int d = channelDistance(fb.pixel(x, y), toRgba8(want));
            maxDiff = std::max(maxDiff, d);
            ++compared;
            // The compared pixel nearest each vertex.
            const float l[3] = {l0, l1, l2};
            for (int i = 0; i < 3; ++i)
                if (l[i] > nearest[i]) {
                    nearest[i] = l[i];
                    atVertex[i] = d;
                }
        }
    std::printf("[ reference ] Gouraud triangle (%s): %d pixels, max diff %d; at the vertices %d %d %d\n",
                orthographic ? "orthographic" : "perspective", compared, maxDiff, atVertex[0], atVertex[1],
                atVertex[2]);
    EXPECT_GT(compared, w * h / 5);
    EXPECT_LE(maxDiff, 1);
    for (int i = 0; i < 3; ++i) EXPECT_GE(atVertex[i], 0) << "no pixel near vertex " << i;
}

}  // namespace

TEST(Lighting, GouraudTriangleInterpolatesBlinnPhongVertexColorsOrthographic) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    compareGouraudTriangle(true);
}

TEST(Lighting, GouraudTriangleInterpolatesBlinnPhongVertexColorsPerspective) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    compareGouraudTriangle(false);
}
