#include "support/raycast_models.h"

#include <cmath>

namespace prism::test {

Mesh closedCube() {
    Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f});
    // Each face as a quad a, b, c, d counter-clockwise from outside.
    const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads)
        for (std::uint32_t t : {q[0], q[1], q[2], q[0], q[2], q[3]}) m.indices.push_back(t);
    return m;
}

Mesh closedSphere(int slices, int stacks, float bump) {
    Mesh m;
    auto radius = [&](double theta, double phi) { return 1.0 + bump * std::sin(7.0 * theta) * std::sin(5.0 * phi); };
    m.positions.push_back({0, 1, 0});  // north pole
    for (int j = 1; j < stacks; ++j) {
        const double phi = kPi * j / stacks;
        for (int i = 0; i < slices; ++i) {
            const double theta = 2.0 * kPi * i / slices;
            const double r = radius(theta, phi);
            m.positions.push_back({float(r * std::sin(phi) * std::cos(theta)), float(r * std::cos(phi)),
                                   float(-r * std::sin(phi) * std::sin(theta))});
        }
    }
    m.positions.push_back({0, -1, 0});  // south pole
    const auto ring = [&](int j, int i) { return std::uint32_t(1 + (j - 1) * slices + (i % slices)); };
    const auto south = std::uint32_t(m.positions.size() - 1);
    for (int i = 0; i < slices; ++i) {
        for (std::uint32_t t : {0u, ring(1, i), ring(1, i + 1)}) m.indices.push_back(t);
        for (int j = 1; j + 1 < stacks; ++j)
            for (std::uint32_t t : {ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)})
                m.indices.push_back(t);
        for (std::uint32_t t : {ring(stacks - 1, i), south, ring(stacks - 1, i + 1)}) m.indices.push_back(t);
    }
    return m;
}

std::vector<Vec3> corners(const Mesh& mesh) {
    std::vector<Vec3> c;
    c.reserve(mesh.indices.size());
    for (std::uint32_t i : mesh.indices) c.push_back(mesh.positions[i]);
    return c;
}

}  // namespace prism::test
