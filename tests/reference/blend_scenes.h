// tests/reference/blend_scenes.h -- scenes with translucent surfaces (prism/shading/blend.h):
// an opaque backdrop and sphere behind overlapping panes of several opacities, one textured
// with an alpha pattern, and a cut-out (alphaMode MASK) pane.
#pragma once

#include <memory>
#include <vector>

#include "reference/reference_scenes.h"

namespace prism::test {

/// A pane of half size h in the xy plane facing +z, n x n cells, with texture coordinates [0, 1]^2.
inline Mesh makePane(float h, int n = 4) {
    Mesh m = makeGrid(h, n);
    for (const Vec3& p : m.positions) m.uvs.push_back({(p.x + h) / (2 * h), (p.y + h) / (2 * h)});
    return m;
}

/// An 8 x 8 texel checker whose alpha alternates 1 and `lowAlpha` (cell (0, 0) opaque), colours
/// `a` and `b`; nearest filtering, no mipmaps, so every pixel's alpha is one texel's.
inline TextureMap alphaChecker(float lowAlpha, Vec3 a = {1, 0.85f, 0.3f}, Vec3 b = {0.3f, 0.6f, 1}) {
    TextureMap map;
    map.texture = std::make_shared<const Texture>(checkerTexture(8, 8, 8, 8, Vec4(a, 1), Vec4(b, lowAlpha)));
    map.sampler.magFilter = map.sampler.minFilter = Filter::Nearest;
    return map;
}

inline Material translucent(const Vec3& diffuse, float opacity, int texture = -1) {
    Material m;
    m.ambient = diffuse * 0.3f;
    m.diffuse = diffuse;
    m.specular = {0.5f, 0.5f, 0.5f};
    m.shininess = 24;
    m.opacity = opacity;
    m.alphaMode = AlphaMode::Blend;
    m.texture = texture;
    return m;
}

/// The panes of blendScene, in scene order after the backdrop and the sphere: their z (all
/// parallel to the image plane, so they never intersect) and materials 2.. in that order.
inline std::vector<float> blendPaneDepths() { return {0.2f, -0.9f, 1.1f, 0.6f}; }

/// Opaque backdrop (material 0) and sphere (1) behind four panes, not in back-to-front order:
/// red 0.5, green 0.35, blue 0.6 and a textured one (alpha 1 and 0.25 checker times 0.8).
inline Scene blendScene() {
    Scene s;
    s.camera.eye = {0.4f, 0.5f, 6};
    s.camera.target = {0, 0, 0};
    s.camera.near = 1;
    s.camera.far = 30;
    Material back;
    back.ambient = {0.1f, 0.1f, 0.1f};
    back.diffuse = {0.7f, 0.7f, 0.65f};
    Material ball;
    ball.ambient = {0.2f, 0.1f, 0.05f};
    ball.diffuse = {0.9f, 0.5f, 0.2f};
    ball.specular = {0.6f, 0.6f, 0.6f};
    ball.shininess = 40;
    s.textures.push_back(alphaChecker(0.25f));
    s.materials = {back, ball, translucent({0.9f, 0.2f, 0.2f}, 0.5f), translucent({0.2f, 0.85f, 0.3f}, 0.35f),
                   translucent({0.25f, 0.35f, 0.95f}, 0.6f), translucent({1, 1, 1}, 0.8f, 0)};
    s.meshes.push_back({std::make_shared<const Mesh>(makeGrid(4, 8)), translate(Vec3(0, 0, -3)), 0, {}});
    s.meshes.push_back({std::make_shared<const Mesh>(makeSphere(1.0f, 48, 24)), translate(Vec3(0.3f, -0.2f, -1.8f)), 1, {}});
    const auto pane = std::make_shared<const Mesh>(makePane(0.9f));
    const std::vector<float> z = blendPaneDepths();
    const Vec2 xy[4] = {{-0.6f, 0.3f}, {0.2f, -0.4f}, {0.5f, 0.5f}, {-0.2f, -0.5f}};
    for (int k = 0; k < 4; ++k)
        s.meshes.push_back({pane, translate(Vec3(xy[k].x, xy[k].y, z[std::size_t(k)])), 2 + k, {}});
    s.lights = {directionalLight({-0.5f, 0.8f, 1}, {0.8f, 0.8f, 0.8f}), pointLight({2, 2, 4}, {0.5f, 0.5f, 0.45f})};
    s.background = {0.05f, 0.05f, 0.1f};
    return s;
}

/// blendScene with its panes put in back-to-front order (the order TransparencyMode::Sorted
/// draws them in), for a renderer that draws in scene order.
inline Scene blendSceneSorted() {
    Scene s = blendScene();
    std::vector<MeshInstance> panes(s.meshes.begin() + 2, s.meshes.end());
    std::stable_sort(panes.begin(), panes.end(),
                     [](const MeshInstance& a, const MeshInstance& b) { return a.model(2, 3) < b.model(2, 3); });
    s.meshes.resize(2);
    s.meshes.insert(s.meshes.end(), panes.begin(), panes.end());
    return s;
}

/// A cut-out pane (alphaMode MASK, cutoff 0.5) textured with the alpha checker (alpha 1 and
/// 0.2) in front of the backdrop, tilted so the cells are seen in perspective.
inline Scene maskScene() {
    Scene s = blendScene();
    s.meshes.resize(2);
    Material cut = translucent({1, 1, 1}, 1.0f, 0);
    cut.alphaMode = AlphaMode::Mask;
    cut.alphaCutoff = 0.5f;
    s.textures = {alphaChecker(0.2f)};
    s.materials.push_back(cut);
    s.meshes.push_back({std::make_shared<const Mesh>(makePane(1.6f)), translate(Vec3(0, 0, 0.5f)) * rotateY(25.0f),
                        int(s.materials.size()) - 1, {}});
    return s;
}

}  // namespace prism::test
