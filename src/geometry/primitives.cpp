// src/geometry/primitives.cpp -- sphere, cylinder, cone, plane, cube, torus.
//
// Round shapes share one angle convention (see primitives.h): the direction at angle theta
// around +y is (-sin theta, 0, -cos theta), so theta = 0 faces -z and theta = pi faces +z, and
// theta increases to the right seen from the front. Rows of vertices are laid out from the
// top (or start) of the parameter range; quads are split into two CCW triangles.
#include "prism/geometry/primitives.h"

#include <algorithm>
#include <cmath>

#include "prism/util/error.h"

namespace prism {
namespace {

constexpr float kTwoPi = float(2 * kPi);

Vec3 around(float theta) { return {-std::sin(theta), 0.0f, -std::cos(theta)}; }

/// The direction of step i of n around the axis, exactly the same for i = n as for i = 0, so
/// duplicated seam vertices sit at bitwise the same position (and weld).
Vec3 aroundStep(int i, int n) { return around(kTwoPi * float(i % n) / float(n)); }

void addVertex(Mesh& m, const Vec3& p, const Vec3& n, const Vec2& uv) {
    m.positions.push_back(p);
    m.normals.push_back(n);
    m.uvs.push_back(uv);
}

void addTriangle(Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    m.indices.push_back(a);
    m.indices.push_back(b);
    m.indices.push_back(c);
}

/// Two CCW triangles for a quad whose corners, seen from the front, are
/// top-left (tl), top-right (tr), bottom-left (bl), bottom-right (br).
void addQuad(Mesh& m, std::uint32_t tl, std::uint32_t tr, std::uint32_t bl, std::uint32_t br) {
    addTriangle(m, bl, br, tr);
    addTriangle(m, bl, tr, tl);
}

void requireAtLeast(int value, int min, const char* what) {
    if (value < min) throw Error(std::string(what) + " must be at least " + std::to_string(min) + ", got " + std::to_string(value));
}

void requirePositive(float value, const char* what) {
    if (!(value > 0) || !std::isfinite(value)) throw Error(std::string(what) + " must be positive and finite");
}

/// A flat disc at height y facing +y (up) or -y, fanned from its centre, planar-mapped.
void addCap(Mesh& m, float radius, float y, int slices, bool up) {
    const Vec3 n{0, up ? 1.0f : -1.0f, 0};
    const auto centre = std::uint32_t(m.positions.size());
    addVertex(m, {0, y, 0}, n, {0.5f, 0.5f});
    for (int i = 0; i < slices; ++i) {
        const Vec3 d = aroundStep(i, slices);
        // Top: seen from above with -z up the screen, t increases towards -z; bottom: seen from
        // below with +z up the screen, t increases towards +z. Both keep s increasing with +x.
        const float t = up ? 0.5f - 0.5f * d.z : 0.5f + 0.5f * d.z;
        addVertex(m, {radius * d.x, y, radius * d.z}, n, {0.5f + 0.5f * d.x, t});
    }
    for (int i = 0; i < slices; ++i) {
        const auto a = centre + 1 + std::uint32_t(i);
        const auto b = centre + 1 + std::uint32_t((i + 1) % slices);
        // theta increases counter-clockwise seen from above (-z is up, -x left on the screen).
        if (up) addTriangle(m, centre, a, b);
        else addTriangle(m, centre, b, a);
    }
}

}  // namespace

Mesh uvSphere(float radius, int slices, int stacks) {
    requirePositive(radius, "sphere radius");
    requireAtLeast(slices, 3, "sphere slices");
    requireAtLeast(stacks, 2, "sphere stacks");
    Mesh m;
    const auto S = std::uint32_t(slices);
    // Top pole: one vertex per slice, s at the slice's middle.
    for (int i = 0; i < slices; ++i) addVertex(m, {0, radius, 0}, {0, 1, 0}, {(float(i) + 0.5f) / float(slices), 1});
    // Rings j = 1 .. stacks-1, each with slices + 1 vertices (the seam duplicated, s = 0 and 1).
    const auto ringStart = std::uint32_t(m.positions.size());
    for (int j = 1; j < stacks; ++j) {
        const float phi = float(kPi) * float(j) / float(stacks);
        const float sp = std::sin(phi), cp = std::cos(phi);
        for (int i = 0; i <= slices; ++i) {
            const Vec3 d = aroundStep(i, slices);
            const Vec3 n{sp * d.x, cp, sp * d.z};
            addVertex(m, n * radius, n, {float(i) / float(slices), 1.0f - float(j) / float(stacks)});
        }
    }
    const auto bottomStart = std::uint32_t(m.positions.size());
    for (int i = 0; i < slices; ++i) addVertex(m, {0, -radius, 0}, {0, -1, 0}, {(float(i) + 0.5f) / float(slices), 0});

    auto ring = [&](int j, int i) { return ringStart + std::uint32_t(j - 1) * (S + 1) + std::uint32_t(i); };
    for (int i = 0; i < slices; ++i) addTriangle(m, std::uint32_t(i), ring(1, i), ring(1, i + 1));
    for (int j = 1; j + 1 < stacks; ++j)
        for (int i = 0; i < slices; ++i) addQuad(m, ring(j, i), ring(j, i + 1), ring(j + 1, i), ring(j + 1, i + 1));
    for (int i = 0; i < slices; ++i)
        addTriangle(m, ring(stacks - 1, i), bottomStart + std::uint32_t(i), ring(stacks - 1, i + 1));
    return m;
}

Mesh cylinder(float radius, float height, int slices, bool caps) {
    requirePositive(radius, "cylinder radius");
    requirePositive(height, "cylinder height");
    requireAtLeast(slices, 3, "cylinder slices");
    Mesh m;
    for (int row = 0; row < 2; ++row) {  // row 0: top (y = height), row 1: bottom (y = 0)
        const float y = row == 0 ? height : 0.0f;
        for (int i = 0; i <= slices; ++i) {
            const Vec3 d = aroundStep(i, slices);
            addVertex(m, {radius * d.x, y, radius * d.z}, d, {float(i) / float(slices), y / height});
        }
    }
    const auto S1 = std::uint32_t(slices + 1);
    for (int i = 0; i < slices; ++i) {
        const auto a = std::uint32_t(i);
        addQuad(m, a, a + 1, S1 + a, S1 + a + 1);
    }
    if (caps) {
        addCap(m, radius, height, slices, true);
        addCap(m, radius, 0.0f, slices, false);
    }
    return m;
}

Mesh cone(float radius, float height, int slices, bool cap) {
    requirePositive(radius, "cone radius");
    requirePositive(height, "cone height");
    requireAtLeast(slices, 3, "cone slices");
    Mesh m;
    // The side's outward normal at angle theta: perpendicular to the slant (r, -h) in the
    // (radial, y) plane, i.e. proportional to height * radial + radius * y.
    const float len = std::sqrt(height * height + radius * radius);
    const float nr = height / len, ny = radius / len;
    auto sideNormal = [&](const Vec3& d) { return Vec3{nr * d.x, ny, nr * d.z}; };
    // Apex: one vertex per slice, with the normal and s of the slice's middle.
    for (int i = 0; i < slices; ++i) {
        const float mid = (float(i) + 0.5f) / float(slices);
        addVertex(m, {0, height, 0}, sideNormal(around(kTwoPi * mid)), {mid, 1});
    }
    const auto base = std::uint32_t(m.positions.size());
    for (int i = 0; i <= slices; ++i) {
        const Vec3 d = aroundStep(i, slices);
        addVertex(m, {radius * d.x, 0, radius * d.z}, sideNormal(d), {float(i) / float(slices), 0});
    }
    for (int i = 0; i < slices; ++i) addTriangle(m, std::uint32_t(i), base + std::uint32_t(i), base + std::uint32_t(i) + 1);
    if (cap) addCap(m, radius, 0.0f, slices, false);
    return m;
}

Mesh plane(float halfSize, float repeat, int divisions) {
    requirePositive(halfSize, "plane half size");
    requireAtLeast(divisions, 1, "plane divisions");
    if (!std::isfinite(repeat)) throw Error("plane texture repeat must be finite");
    Mesh m;
    const int D = divisions;
    // Row j = 0 is the far edge (z = -halfSize, t = repeat): the "top" seen from above.
    for (int j = 0; j <= D; ++j)
        for (int i = 0; i <= D; ++i) {
            const float u = float(i) / float(D), v = float(j) / float(D);
            addVertex(m, {halfSize * (2 * u - 1), 0, halfSize * (2 * v - 1)}, {0, 1, 0}, {repeat * u, repeat * (1 - v)});
        }
    const auto W = std::uint32_t(D + 1);
    for (int j = 0; j < D; ++j)
        for (int i = 0; i < D; ++i) {
            const auto tl = std::uint32_t(j) * W + std::uint32_t(i);
            addQuad(m, tl, tl + 1, tl + W, tl + W + 1);
        }
    return m;
}

Mesh cube(float halfSize) {
    requirePositive(halfSize, "cube half size");
    Mesh m;
    // Each face: its normal n and the directions u (s grows) and v (t grows), u x v = n.
    struct Face { Vec3 n, u, v; };
    const Face faces[6] = {
        {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
        {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
        {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},   {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}},
    };
    for (const Face& f : faces) {
        const auto b = std::uint32_t(m.positions.size());
        const Vec3 c = f.n * halfSize;
        addVertex(m, c + (-f.u - f.v) * halfSize, f.n, {0, 0});
        addVertex(m, c + (f.u - f.v) * halfSize, f.n, {1, 0});
        addVertex(m, c + (f.u + f.v) * halfSize, f.n, {1, 1});
        addVertex(m, c + (-f.u + f.v) * halfSize, f.n, {0, 1});
        addTriangle(m, b, b + 1, b + 2);
        addTriangle(m, b, b + 2, b + 3);
    }
    return m;
}

Mesh torus(float majorRadius, float minorRadius, int slices, int rings) {
    requirePositive(majorRadius, "torus major radius");
    requirePositive(minorRadius, "torus minor radius");
    requireAtLeast(slices, 3, "torus slices");
    requireAtLeast(rings, 3, "torus rings");
    Mesh m;
    for (int j = 0; j <= rings; ++j) {
        const float psi = kTwoPi * float(j % rings) / float(rings);
        const float cp = std::cos(psi), sp = std::sin(psi);
        for (int i = 0; i <= slices; ++i) {
            const Vec3 d = aroundStep(i, slices);
            const Vec3 n = d * cp + Vec3{0, sp, 0};
            addVertex(m, d * majorRadius + n * minorRadius, n, {float(i) / float(slices), float(j) / float(rings)});
        }
    }
    const auto W = std::uint32_t(slices + 1);
    // Row j + 1 lies "above" row j on the outside (psi grows upwards there).
    for (int j = 0; j < rings; ++j)
        for (int i = 0; i < slices; ++i) {
            const auto bl = std::uint32_t(j) * W + std::uint32_t(i);
            addQuad(m, bl + W, bl + W + 1, bl, bl + 1);
        }
    return m;
}

}  // namespace prism
