// Generated texture coordinates: spherical and cylindrical projections with seam and pole
// handling (see texcoords.h for the conventions).
#include "prism/shading/texcoords.h"

#include <algorithm>
#include <cmath>

#include "prism/util/error.h"

namespace prism {

namespace {

struct Basis {
    Vec3 a, r, b;  // axis, seam direction (s = 0), and a x r (s = 1/4)
};

Basis basisOf(const UvFrame& f) {
    const float al = length(f.axis);
    if (!(al > 0.0f)) throw Error("texture projection: the axis has zero length");
    const Vec3 a = f.axis / al;
    const Vec3 r0 = f.seam - a * dot(f.seam, a);
    const float rl = length(r0);
    if (!(rl > 1e-6f * std::max(1.0f, length(f.seam))))
        throw Error("texture projection: the seam direction is parallel to the axis");
    const Vec3 r = r0 / rl;
    return {a, r, f.clockwise ? cross(r, a) : cross(a, r)};
}

float thetaS(const Vec3& d, const Basis& B) {
    constexpr float kTwoPi = float(2.0 * kPi);
    float theta = std::atan2(dot(d, B.b), dot(d, B.r));
    if (theta < 0.0f) theta += kTwoPi;
    const float s = theta / kTwoPi;
    return s >= 1.0f ? 0.0f : s;
}

float perpendicularDistance(const Vec3& d, const Basis& B) { return length(d - B.a * dot(d, B.a)); }

/// The shared seam/pole pass: `uvOf(vertex)` gives the raw (s, t) of an original vertex,
/// `onAxis[v]` says theta is undefined there.
template <typename UvOf>
void assignWithSeams(Mesh& mesh, const std::vector<char>& onAxis, UvOf uvOf) {
    const std::size_t n = mesh.positions.size();
    const bool hasNormals = mesh.normals.size() == n, hasColors = mesh.colors.size() == n;
    mesh.uvs.resize(n);
    for (std::size_t v = 0; v < n; ++v) mesh.uvs[v] = uvOf(v);
    std::vector<std::int64_t> shifted(n, -1);  // the duplicate with s + 1, once made

    auto duplicate = [&](std::uint32_t v, Vec2 uv) {
        mesh.positions.push_back(mesh.positions[v]);
        if (hasNormals) mesh.normals.push_back(mesh.normals[v]);
        if (hasColors) mesh.colors.push_back(mesh.colors[v]);
        mesh.uvs.push_back(uv);
        return std::uint32_t(mesh.positions.size() - 1);
    };

    for (std::size_t tri = 0; tri + 2 < mesh.indices.size(); tri += 3) {
        std::uint32_t* idx = &mesh.indices[tri];
        float s[3];
        bool pole[3];
        float lo = 2.0f, hi = -1.0f;
        int regular = 0;
        for (int c = 0; c < 3; ++c) {
            s[c] = mesh.uvs[idx[c]].x;
            pole[c] = onAxis[idx[c]] != 0;
            if (!pole[c]) {
                lo = std::min(lo, s[c]);
                hi = std::max(hi, s[c]);
                ++regular;
            }
        }
        // Seam: corners more than 1/2 below the highest one move up by 1.
        const bool straddles = regular > 1 && hi - lo > 0.5f;
        float sum = 0.0f;
        for (int c = 0; c < 3; ++c) {
            if (pole[c]) continue;
            if (straddles && s[c] < hi - 0.5f) {
                s[c] += 1.0f;
                const std::uint32_t v = idx[c];
                if (shifted[v] < 0) shifted[v] = duplicate(v, {s[c], mesh.uvs[v].y});
                idx[c] = std::uint32_t(shifted[v]);
            }
            sum += s[c];
        }
        // Poles: the mean s of the regular corners, on a vertex of this triangle's own.
        const float poleS = regular > 0 ? sum / float(regular) : 0.5f;
        for (int c = 0; c < 3; ++c)
            if (pole[c]) idx[c] = duplicate(idx[c], {poleS, mesh.uvs[idx[c]].y});
    }
}

/// Marks vertices whose distance from the axis is negligible against the mesh's largest.
std::vector<char> onAxisFlags(const Mesh& mesh, const Basis& B, const Vec3& center) {
    float maxDist = 0.0f;
    std::vector<float> dist(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        dist[v] = perpendicularDistance(mesh.positions[v] - center, B);
        maxDist = std::max(maxDist, dist[v]);
    }
    std::vector<char> flags(mesh.positions.size());
    for (std::size_t v = 0; v < dist.size(); ++v) flags[v] = dist[v] <= 1e-5f * maxDist;
    return flags;
}

}  // namespace

Vec2 sphericalUV(const Vec3& p, const UvFrame& frame) {
    const Basis B = basisOf(frame);
    const Vec3 d = p - frame.center;
    const float len = length(d);
    if (!(len > 0.0f)) return {0.5f, 0.5f};
    const float phi = std::acos(std::clamp(dot(d, B.a) / len, -1.0f, 1.0f));
    return {thetaS(d, B), 1.0f - phi / float(kPi)};
}

Vec2 cylindricalUV(const Vec3& p, const UvFrame& frame, float height) {
    const Basis B = basisOf(frame);
    const Vec3 d = p - frame.center;
    return {thetaS(d, B), height > 0.0f ? dot(d, B.a) / height : dot(d, B.a)};
}

void generateSphericalUVs(Mesh& mesh, const UvFrame& frame) {
    const Basis B = basisOf(frame);
    const std::vector<char> onAxis = onAxisFlags(mesh, B, frame.center);
    const std::vector<Vec3> pos = mesh.positions;  // (the pass appends to mesh.positions)
    assignWithSeams(mesh, onAxis, [&](std::size_t v) { return sphericalUV(pos[v], frame); });
}

void generateCylindricalUVs(Mesh& mesh, const UvFrame& frame, float height) {
    const Basis B = basisOf(frame);
    const std::vector<char> onAxis = onAxisFlags(mesh, B, frame.center);
    const std::vector<Vec3> pos = mesh.positions;
    float y0 = 0.0f, h = height;
    if (!(height > 0.0f)) {
        float lo = INFINITY, hi = -INFINITY;
        for (const Vec3& p : pos) {
            const float y = dot(p - frame.center, B.a);
            lo = std::min(lo, y);
            hi = std::max(hi, y);
        }
        y0 = pos.empty() ? 0.0f : lo;
        h = (pos.empty() || !(hi > lo)) ? 1.0f : hi - lo;
    }
    assignWithSeams(mesh, onAxis, [&](std::size_t v) {
        const Vec3 d = pos[v] - frame.center;
        return Vec2{thetaS(d, B), (dot(d, B.a) - y0) / h};
    });
}

}  // namespace prism
