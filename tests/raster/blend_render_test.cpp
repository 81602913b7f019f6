// Alpha in the rasterizer (prism/shading/blend.h), against answers computed here: the alpha
// test keeps exactly the texels whose alpha passes; weighted blended OIT equals McGuire and
// Bavoil's formula evaluated in double on a few layers; sorted blending does not depend on the
// scene order, unsorted blending does; and the bytes do not depend on threads, the SIMD path
// or the batch size. The ray caster's transmission rays give the sorted raster blend.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "reference/blend_scenes.h"

namespace prism {
namespace {

using test::alphaChecker;
using test::makePane;

/// An orthographic camera looking down -z whose view is exactly a pane of half size h at
/// z = -2: pixel (x, y) of a W x W image sees (u, v) = ((x + 0.5) / W, (y + 0.5) / W).
Scene paneView(float h, const Material& m, const TextureMap& map) {
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.near = 0.5f;
    s.camera.far = 10;
    s.camera.orthoHalfHeight = h;
    s.background = {0, 0, 0};
    s.textures = {map};
    s.materials = {m};
    s.meshes.push_back({std::make_shared<const Mesh>(makePane(h, 2)), translate(Vec3(0, 0, -2)), 0, {}});
    return s;
}

Material emissive(const Vec3& c) {
    Material m;
    m.ambient = m.diffuse = m.specular = {0, 0, 0};
    m.emission = c;
    return m;
}

TEST(AlphaMask, KeepsExactlyTheTexelsThatPassTheCutoff) {
    // 8 x 8 texels over 64 x 64 pixels: texel (i, j) = (x / 8, y / 8); alpha 1 where i + j is
    // even, `low` elsewhere; the kept pixels take the texel's colour (MODULATE with white).
    struct Case {
        float low, opacity, cutoff;
        bool keepLow, keepHigh;
    };
    const Case cases[] = {{0.2f, 1, 0.5f, false, true},  {0.6f, 1, 0.5f, true, true},  {0.6f, 1, 0.7f, false, true},
                          {0.6f, 0.5f, 0.5f, false, true}, {0.2f, 0.4f, 0.5f, false, false}};
    for (const Case& c : cases)
        for (int samples : {1, 4}) {
            Material m = emissive({1, 1, 1});
            m.texture = 0;
            m.opacity = c.opacity;
            m.alphaMode = AlphaMode::Mask;
            m.alphaCutoff = c.cutoff;
            const Scene s = paneView(1, m, alphaChecker(c.low, {1, 0.5f, 0.25f}, {0.25f, 0.5f, 1}));
            RenderSettings rs;
            rs.width = rs.height = 64;
            rs.samples = samples;
            ThreadPool pool(2);
            const Framebuffer fb = renderRaster(s, rs, pool);
            int wrong = 0;
            for (int y = 0; y < 64; ++y)
                for (int x = 0; x < 64; ++x) {
                    const bool high = ((x / 8) + (y / 8)) % 2 == 0;
                    const bool kept = high ? c.keepHigh : c.keepLow;
                    const Rgba8 want = !kept ? packRgba8(0, 0, 0) : high ? packRgba8(255, 128, 64) : packRgba8(64, 128, 255);
                    const std::size_t i = fb.index(x, y);
                    // Kept fragments write depth (the pane's), dropped ones do not.
                    if (fb.color[i] != want || (fb.depth[i] < 1.0f) != kept) ++wrong;
                }
            EXPECT_EQ(wrong, 0) << "low " << c.low << " opacity " << c.opacity << " cutoff " << c.cutoff
                                << " samples " << samples;
        }
}

/// Three full-view emission-only panes at eye depths 2, 3.5 and 6 (orthographic, so every pixel
/// sees each at its own depth), drawn in the order given, over the background.
Scene layers(const std::vector<int>& order, float a0 = 0.5f, float a1 = 0.4f, float a2 = 0.7f) {
    Scene s;
    s.camera.eye = {0, 0, 0};
    s.camera.target = {0, 0, -1};
    s.camera.near = 0.5f;
    s.camera.far = 20;
    s.camera.orthoHalfHeight = 1;
    s.background = {0.1f, 0.2f, 0.3f};
    const float depth[3] = {2, 3.5f, 6};
    const float alpha[3] = {a0, a1, a2};
    const Vec3 colour[3] = {{0.9f, 0.1f, 0.1f}, {0.1f, 0.8f, 0.2f}, {0.2f, 0.3f, 1.0f}};
    for (int k : order) {
        Material m = emissive(colour[k]);
        m.opacity = alpha[k];
        m.alphaMode = AlphaMode::Blend;
        s.materials.push_back(m);
        s.meshes.push_back({std::make_shared<const Mesh>(makePane(1.5f, 2)), translate(Vec3(0, 0, -depth[k])),
                            int(s.materials.size()) - 1, {}});
    }
    return s;
}

/// McGuire and Bavoil's equation (7) and composite, in double, for the layers' emission
/// colours, alphas and eye depths.
Vec3d weightedBlended(const Scene& s) {
    double accum[4] = {0, 0, 0, 0}, reveal = 1;
    for (const MeshInstance& inst : s.meshes) {
        const Material& m = s.materials[std::size_t(inst.material)];
        const double z = -double(inst.model(2, 3)), a = m.opacity;
        const double w = a * std::clamp(10.0 / (1e-5 + std::pow(z / 5, 2) + std::pow(z / 200, 6)), 1e-2, 3e3);
        for (int c = 0; c < 3; ++c) accum[c] += double(m.emission[c]) * w;
        accum[3] += w;
        reveal *= 1 - a;
    }
    Vec3d out;
    for (int c = 0; c < 3; ++c) {
        const double bg = std::round(double(s.background[c]) * 255) / 255;  // the stored 8-bit background
        out[c] = accum[c] / accum[3] * (1 - reveal) + bg * reveal;
    }
    return out;
}

int maxChannelDiff(const Framebuffer& fb, const Vec3d& want) {
    int worst = 0;
    for (const Rgba8 p : fb.color)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::abs(int(channel(p, c)) - int(std::lround(std::clamp(want[c], 0.0, 1.0) * 255))));
    return worst;
}

TEST(WeightedBlendedOit, EqualsTheAnalyticFormulaInAnyOrder) {
    RenderSettings rs;
    rs.width = rs.height = 16;
    rs.transparency = TransparencyMode::Oit;
    ThreadPool pool(2);
    std::vector<Rgba8> first;
    for (const std::vector<int>& order : {std::vector<int>{0, 1, 2}, {2, 0, 1}, {1, 2, 0}, {2, 1, 0}}) {
        const Scene s = layers(order);
        const Framebuffer fb = renderRaster(s, rs, pool);
        // The formula in double, rounded once: the renderer's float sums and final rounding are
        // within one step of it.
        EXPECT_LE(maxChannelDiff(fb, weightedBlended(s)), 1) << order[0] << order[1] << order[2];
        if (first.empty()) first = fb.color;
        else EXPECT_LE(maxChannelDiff(fb, weightedBlended(layers({0, 1, 2}))), 1);
    }
    // Multisampled: every sample composited, the same picture inside.
    rs.samples = 4;
    EXPECT_LE(maxChannelDiff(renderRaster(layers({1, 0, 2}), rs, pool), weightedBlended(layers({0, 1, 2}))), 1);
    // One layer: OIT is the blend itself, a Cs + (1 - a) Cd.
    Scene one = layers({1});
    rs.samples = 1;
    RenderSettings sorted = rs;
    sorted.transparency = TransparencyMode::Sorted;
    EXPECT_LE(maxChannelDiff(renderRaster(one, rs, pool), weightedBlended(one)), 1);
    const Framebuffer a = renderRaster(one, rs, pool), b = renderRaster(one, sorted, pool);
    for (std::size_t i = 0; i < a.color.size(); ++i)
        for (int c = 0; c < 3; ++c) EXPECT_LE(std::abs(int(channel(a.color[i], c)) - int(channel(b.color[i], c))), 1);
}

/// Back-to-front blending of the layers, in double: C = a Cs + (1 - a) C, rounded to 8 bits
/// after each layer as a blend into an 8-bit framebuffer is.
Vec3d sortedBlend(const Scene& s, const std::vector<int>& backToFront) {
    Vec3d c;
    for (int k = 0; k < 3; ++k) c[k] = std::round(double(s.background[k]) * 255) / 255;
    for (int i : backToFront) {
        const Material& m = s.materials[std::size_t(s.meshes[std::size_t(i)].material)];
        for (int k = 0; k < 3; ++k) c[k] = std::round((m.opacity * m.emission[k] + (1 - m.opacity) * c[k]) * 255) / 255;
    }
    return c;
}

TEST(SortedBlending, IsTheBackToFrontBlendWhateverTheSceneOrder) {
    RenderSettings rs;
    rs.width = rs.height = 16;
    ThreadPool pool(2);
    const Scene inOrder = layers({0, 1, 2});  // front to back in scene order
    const Framebuffer ref = renderRaster(inOrder, rs, pool);
    EXPECT_LE(maxChannelDiff(ref, sortedBlend(inOrder, {2, 1, 0})), 1);
    for (const std::vector<int>& order : {std::vector<int>{2, 0, 1}, {1, 2, 0}, {2, 1, 0}})
        EXPECT_EQ(renderRaster(layers(order), rs, pool).color, ref.color);
    // Unsorted: scene order, so front to back is wrong (the front layer is covered by the others).
    rs.transparency = TransparencyMode::Unsorted;
    const Framebuffer unsorted = renderRaster(inOrder, rs, pool);
    EXPECT_LE(maxChannelDiff(unsorted, sortedBlend(inOrder, {0, 1, 2})), 1);
    EXPECT_GT(maxChannelDiff(unsorted, sortedBlend(inOrder, {2, 1, 0})), 20);
    EXPECT_EQ(renderRaster(layers({2, 1, 0}), rs, pool).color, ref.color);
}

TEST(BlendDeterminism, SameBytesAtAnyThreadCountSimdPathAndBatchSize) {
    Scene s = test::blendScene();
    s.fog.mode = FogMode::Exp;
    s.fog.density = 0.1f;
    for (TransparencyMode mode : {TransparencyMode::Sorted, TransparencyMode::Unsorted, TransparencyMode::Oit})
        for (int samples : {1, 4}) {
            RenderSettings rs;
            rs.width = 160;
            rs.height = 120;
            rs.samples = samples;
            rs.transparency = mode;
            rs.wantTriangleId = true;
            ThreadPool one(1), three(3);
            const Framebuffer a = renderRaster(s, rs, one);
            const Framebuffer b = renderRaster(s, rs, three);
            EXPECT_EQ(a.color, b.color) << transparencyModeName(mode) << samples;
            EXPECT_EQ(a.depth, b.depth);
            EXPECT_EQ(a.triangleId, b.triangleId);
            RenderSettings scalar = rs;
            scalar.simd = false;
            EXPECT_EQ(renderRaster(s, scalar, three).color, a.color) << transparencyModeName(mode) << samples;
            // Tiny batches: the opaque phase and the blend phase each in many batches.
            raster::RasterDebug debug;
            debug.batchPrimitives = 64;
            EXPECT_EQ(raster::renderRasterDetailed(s, rs, three, debug).framebuffer.color, a.color)
                << transparencyModeName(mode) << samples;
        }
}

TEST(BlendDepth, BlendedSurfacesNeitherWriteDepthNorAovs) {
    const Scene s = layers({0, 1, 2});
    RenderSettings rs;
    rs.width = rs.height = 8;
    rs.wantTriangleId = true;
    ThreadPool pool(1);
    const Framebuffer fb = renderRaster(s, rs, pool);
    for (std::size_t i = 0; i < fb.depth.size(); ++i) {
        EXPECT_EQ(fb.depth[i], 1.0f);
        EXPECT_EQ(fb.triangleId[i], Framebuffer::kAovNoPrimitive);
    }
}

TEST(BlendPhases, AMeshWithBothKindsDrawsItsOpaqueTrianglesFirst) {
    // One mesh: a blended pane (material 0) in front, listed first, and an opaque one (material
    // 1) behind. Drawn in index order the opaque pane would cover the blend (no depth written by
    // it); the mesh is drawn in two phases, so it is the picture of two separate objects.
    Mesh front = makePane(0.6f, 2), back = makePane(0.9f, 2);
    Mesh both;
    for (const Mesh* m : {&front, &back}) {
        const auto base = std::uint32_t(both.positions.size());
        const float z = m == &front ? -2.0f : -4.0f;
        for (std::size_t i = 0; i < m->positions.size(); ++i) {
            both.positions.push_back(m->positions[i] + Vec3(0, 0, z));
            both.normals.push_back(m->normals[i]);
        }
        for (std::uint32_t i : m->indices) both.indices.push_back(base + i);
        both.materialIds.insert(both.materialIds.end(), m->triangleCount(), m == &front ? 0 : 1);
    }
    Material glass = emissive({0.9f, 0.2f, 0.1f});
    glass.opacity = 0.5f;
    glass.alphaMode = AlphaMode::Blend;
    both.materials = {glass, emissive({0.1f, 0.3f, 0.9f})};
    Scene mixed = layers({});
    mixed.meshes.push_back({std::make_shared<const Mesh>(both), Mat4{}, 0, {}});
    Scene separate = layers({});
    separate.materials = {glass, emissive({0.1f, 0.3f, 0.9f})};
    separate.meshes.push_back({std::make_shared<const Mesh>(makePane(0.9f, 2)), translate(Vec3(0, 0, -4)), 1, {}});
    separate.meshes.push_back({std::make_shared<const Mesh>(makePane(0.6f, 2)), translate(Vec3(0, 0, -2)), 0, {}});
    RenderSettings rs;
    rs.width = rs.height = 32;
    ThreadPool pool(2);
    const raster::RasterResult r = raster::renderRasterDetailed(mixed, rs, pool);
    EXPECT_EQ(r.framebuffer.color, renderRaster(separate, rs, pool).color);
    EXPECT_EQ(r.stats.trianglesIn, both.triangleCount());  // counted once, not once per phase
    const Rgba8 centre = r.framebuffer.color[r.framebuffer.index(16, 16)];
    EXPECT_EQ(centre, blendOver(toRgba8(Vec3(0.1f, 0.3f, 0.9f)), Vec3(0.9f, 0.2f, 0.1f), 0.5f));
}

/// Pixels within one pixel of the outline of any of the scene's panes (meshes 2..) or of the
/// boundary between two texels of the 8 x 8 texture (nearest filtering: a texel boundary is an
/// edge in the picture too): each pane drawn alone and opaque, its coverage and texel compared
/// with the 4 neighbours'.
std::vector<char> paneEdges(const Scene& s, const RenderSettings& rs) {
    std::vector<char> edge(std::size_t(rs.width) * std::size_t(rs.height), 0);
    ThreadPool pool(2);
    for (std::size_t k = 2; k < s.meshes.size(); ++k) {
        Scene one = s;
        one.meshes = {s.meshes[k]};
        for (Material& m : one.materials) m.alphaMode = AlphaMode::Opaque;
        RenderSettings r = rs;
        r.wantTriangleId = r.wantUv = true;
        const Framebuffer fb = renderRaster(one, r, pool);
        auto cell = [&](int x, int y) {  // -1: not covered; else the texel
            x = std::clamp(x, 0, rs.width - 1);
            y = std::clamp(y, 0, rs.height - 1);
            const std::size_t i = fb.index(x, y);
            if (fb.triangleId[i] == Framebuffer::kAovNoPrimitive) return -1;
            return int(std::floor(fb.uv[i].x * 8)) + 8 * int(std::floor(fb.uv[i].y * 8));
        };
        for (int y = 0; y < rs.height; ++y)
            for (int x = 0; x < rs.width; ++x) {
                const int c = cell(x, y);
                if (cell(x - 1, y) != c || cell(x + 1, y) != c || cell(x, y - 1) != c || cell(x, y + 1) != c)
                    edge[fb.index(x, y)] = 1;
            }
    }
    return edge;
}

TEST(RaycastTransmission, EqualsTheSortedRasterBlend) {
    // The opaque backdrop behind four parallel panes (no two meet), one with texture alpha; no
    // sphere (its tessellation is not the ray caster's exact sphere). Phong: per-pixel lighting
    // in both. The rasterizer rounds to 8 bits after each of the up to 5 layers, the ray caster
    // once: 2 steps of 255 at most, away from the panes' outlines and texel boundaries (where
    // the two sample the edges differently).
    Scene s = test::blendScene();
    s.meshes.erase(s.meshes.begin() + 1);  // the sphere
    s.meshes.insert(s.meshes.begin() + 1, s.meshes[0]);  // keep panes at index 2..: a duplicate backdrop
    s.meshes[1].model = translate(Vec3(0, 0, -3.5f));  // ... hidden behind the first
    RenderSettings rs;
    rs.width = 200;
    rs.height = 150;
    rs.shade = ShadeMode::Phong;
    for (int fogOn = 0; fogOn < 2; ++fogOn) {
        if (fogOn) {
            s.fog.mode = FogMode::Linear;
            s.fog.start = 3;
            s.fog.end = 12;
            s.fog.color = {0.4f, 0.4f, 0.45f};
        }
        ThreadPool pool(2);
        const Framebuffer raster = renderRaster(s, rs, pool);
        const Framebuffer ray = renderRaycast(s, rs, pool);
        const std::vector<char> edge = paneEdges(s, rs);
        int worst = 0, compared = 0;
        for (std::size_t i = 0; i < raster.color.size(); ++i) {
            if (edge[i]) continue;
            ++compared;
            int d = 0;
            for (int c = 0; c < 3; ++c)
                d = std::max(d, std::abs(int(channel(raster.color[i], c)) - int(channel(ray.color[i], c))));
            worst = std::max(worst, d);
        }
        std::printf("[ blend ] raycast vs sorted raster%s: max channel difference %d over %d pixels (%zu edge pixels left out)\n",
                    fogOn ? " (fog)" : "", worst, compared, raster.color.size() - std::size_t(compared));
        EXPECT_LE(worst, 2);  // measured: 1
        EXPECT_GT(compared, int(raster.color.size() * 3 / 4));
    }
}

}  // namespace
}  // namespace prism
