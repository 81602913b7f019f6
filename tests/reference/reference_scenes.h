// tests/reference/reference_scenes.h -- meshes and scenes the OpenGL differential tests draw.
// Simple meshes are built here by hand, with exact normals, so a failure points at the
// renderers and not at a tessellator; real models come through prism::loadMesh.
#pragma once

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "prism/scene/scene.h"
#include "prism/util/error.h"

namespace prism::test {

/// A UV sphere of radius r about the origin: `slices` around +Y, `stacks` from pole to pole,
/// with exact unit normals, counter-clockwise from outside.
inline Mesh makeSphere(float r, int slices, int stacks) {
    Mesh m;
    for (int i = 0; i <= stacks; ++i) {
        const double phi = kPi * double(i) / stacks;  // 0 at +Y
        for (int j = 0; j <= slices; ++j) {
            const double theta = 2 * kPi * double(j) / slices;
            const Vec3 n(float(std::sin(phi) * std::sin(theta)), float(std::cos(phi)),
                         float(std::sin(phi) * std::cos(theta)));
            m.positions.push_back(n * r);
            m.normals.push_back(n);
        }
    }
    const auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
            if (i != stacks - 1) m.indices.insert(m.indices.end(), {b, c, d});
        }
    return m;
}

/// The cube [-h, h]^3 with 24 vertices, each face with its own outward normal.
inline Mesh makeCube(float h) {
    Mesh m;
    const Vec3 axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int a = 0; a < 3; ++a)
        for (int sign = -1; sign <= 1; sign += 2) {
            const Vec3 n = axes[a] * float(sign);
            const Vec3 u = axes[(a + 1) % 3], v = axes[(a + 2) % 3];
            // u x v = n for sign +1; swap for -1 so every face winds counter-clockwise outside.
            const Vec3 uu = sign > 0 ? u : v, vv = sign > 0 ? v : u;
            const std::uint32_t base = std::uint32_t(m.positions.size());
            const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
            for (const auto& c : corners) {
                m.positions.push_back((n + uu * c[0] + vv * c[1]) * h);
                m.normals.push_back(n);
            }
            m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
        }
    return m;
}

/// A square in the z = 0 plane, [-h, h]^2, facing +Z, split into n x n cells (2 triangles each).
inline Mesh makeGrid(float h, int n) {
    Mesh m;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            m.positions.push_back({-h + 2 * h * float(j) / float(n), -h + 2 * h * float(i) / float(n), 0});
            m.normals.push_back({0, 0, 1});
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const std::uint32_t a = std::uint32_t(i * (n + 1) + j), b = a + 1, c = a + std::uint32_t(n) + 2,
                                d = a + std::uint32_t(n) + 1;
            m.indices.insert(m.indices.end(), {a, b, c, a, c, d});
        }
    return m;
}

/// A scene with one mesh instance, the default material and no lights; the camera at +Z.
inline Scene sceneWith(Mesh mesh, const Mat4& model = Mat4{}) {
    Scene s;
    s.meshes.push_back({std::make_shared<const Mesh>(std::move(mesh)), model, 0, {}});
    s.camera.eye = {0, 0, 5};
    s.camera.target = {0, 0, 0};
    s.camera.near = 1;
    s.camera.far = 20;
    return s;
}

inline Light directionalLight(const Vec3& towardsLight, const Vec3& color = Vec3(1, 1, 1)) {
    Light l;
    l.position = {towardsLight, 0};
    l.diffuse = color;
    l.specular = color;
    return l;
}

inline Light pointLight(const Vec3& p, const Vec3& color, float kc = 1, float kl = 0, float kq = 0) {
    Light l;
    l.position = {p, 1};
    l.diffuse = color;
    l.specular = color;
    l.constantAttenuation = kc;
    l.linearAttenuation = kl;
    l.quadraticAttenuation = kq;
    return l;
}

}  // namespace prism::test
