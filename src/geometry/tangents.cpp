// Per-vertex tangent frames from texture coordinates, MikkTSpace's way (see tangents.h).
#include "prism/geometry/tangents.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "prism/util/error.h"

namespace prism {

TriangleTangent triangleTangent(const Vec3& p0, const Vec3& p1, const Vec3& p2, Vec2 uv0, Vec2 uv1, Vec2 uv2) {
    TriangleTangent r;
    const Vec3 d1 = p1 - p0, d2 = p2 - p0;
    const Vec2 t1 = uv1 - uv0, t2 = uv2 - uv0;
    // Twice the signed uv area: its sign is the orientation of the uv map (mikktspace.c's
    // fSignedAreaSTx2, ORIENT_PRESERVING when > 0).
    const float area = t1.x * t2.y - t1.y * t2.x;
    if (!(std::abs(area) > 0.0f) || !std::isfinite(area)) return r;
    // vOs = t2.y d1 - t1.y d2 = area dP/ds, vOt = -t2.x d1 + t1.x d2 = area dP/dt.
    const Vec3 os = d1 * t2.y - d2 * t1.y, ot = d2 * t1.x - d1 * t2.x;
    r.dpds = os / area;
    r.dpdt = ot / area;
    const float ls = length(os), lt = length(ot);
    if (!(ls > 0.0f) || !std::isfinite(ls)) return r;
    r.orientation = area > 0.0f ? 1.0f : -1.0f;
    r.tangent = os * (r.orientation / ls);
    if (lt > 0.0f && std::isfinite(lt)) r.bitangent = ot * (r.orientation / lt);
    return r;
}

Vec3 orthogonalTo(const Vec3& n) {
    // Duff et al. 2017, "Building an Orthonormal Basis, Revisited": the first basis vector.
    const float sign = std::copysign(1.0f, n.z);
    const float a = -1.0f / (sign + n.z);
    const float b = n.x * n.y * a;
    return {1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x};
}

namespace {

/// v minus its component along the unit n, normalized (zero stays zero).
Vec3 projectedUnit(const Vec3& v, const Vec3& n) {
    const Vec3 p = v - n * dot(n, v);
    const float l = length(p);
    return l > 0.0f && std::isfinite(l) ? p / l : Vec3(0, 0, 0);
}

/// The unit vertex normal, (0, 0, 1) for a zero or non-finite one.
Vec3 unitNormal(const Vec3& n) {
    const float l = length(n);
    return l > 0.0f && std::isfinite(l) ? n / l : Vec3(0, 0, 1);
}

}  // namespace

void computeTangents(Mesh& mesh) {
    const std::size_t nv = mesh.positions.size(), nt = mesh.triangleCount();
    if (mesh.uvs.size() != nv) throw Error("tangents need texture coordinates: the mesh has " + std::to_string(mesh.uvs.size()) +
                                           " for " + std::to_string(nv) + " vertices");
    if (mesh.normals.size() != nv)
        throw Error("tangents need vertex normals: the mesh has " + std::to_string(mesh.normals.size()) + " for " +
                    std::to_string(nv) + " vertices");
    for (std::uint32_t i : mesh.indices)
        if (i >= nv) throw Error("mesh index " + std::to_string(i) + " out of range (" + std::to_string(nv) + " vertices)");
    std::vector<TriangleTangent> faces(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        const std::uint32_t* c = &mesh.indices[3 * t];
        faces[t] = triangleTangent(mesh.positions[c[0]], mesh.positions[c[1]], mesh.positions[c[2]], mesh.uvs[c[0]],
                                   mesh.uvs[c[1]], mesh.uvs[c[2]]);
    }
    // The angle of triangle t at its corner k, between its edges projected onto the tangent
    // plane of that vertex's normal (EvalTspace's fAngle).
    auto cornerAngle = [&](std::size_t t, int k, const Vec3& n) {
        const std::uint32_t* c = &mesh.indices[3 * t];
        const Vec3& p = mesh.positions[c[k]];
        const Vec3 a = projectedUnit(mesh.positions[c[(k + 2) % 3]] - p, n);
        const Vec3 b = projectedUnit(mesh.positions[c[(k + 1) % 3]] - p, n);
        return std::acos(std::clamp(dot(a, b), -1.0f, 1.0f));
    };
    // Per vertex: the total angle of its triangles of each orientation (index 0: +1, 1: -1).
    std::vector<float> weight(2 * nv, 0.0f);
    for (std::size_t t = 0; t < nt; ++t) {
        if (faces[t].orientation == 0.0f) continue;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.indices[3 * t + std::size_t(k)];
            weight[2 * v + (faces[t].orientation > 0 ? 0 : 1)] += cornerAngle(t, k, unitNormal(mesh.normals[v]));
        }
    }
    // Vertices used by both orientations: the smaller side's corners move to a copy.
    std::vector<std::uint32_t> copyOf(nv, 0);  // 0: none; else the copy's index + 1
    for (std::size_t t = 0; t < nt; ++t) {
        if (faces[t].orientation == 0.0f) continue;
        for (int k = 0; k < 3; ++k) {
            std::uint32_t& v = mesh.indices[3 * t + std::size_t(k)];
            if (v >= nv) continue;  // already a copy
            const float pos = weight[2 * v], neg = weight[2 * v + 1];
            if (pos <= 0.0f || neg <= 0.0f) continue;
            const bool minority = faces[t].orientation > 0 ? pos < neg : !(pos < neg);
            if (!minority) continue;
            if (!copyOf[v]) {
                copyOf[v] = std::uint32_t(mesh.positions.size()) + 1;
                mesh.positions.push_back(mesh.positions[v]);
                mesh.normals.push_back(mesh.normals[v]);
                mesh.uvs.push_back(mesh.uvs[v]);
                if (!mesh.colors.empty()) mesh.colors.push_back(mesh.colors[v]);
            }
            v = copyOf[v] - 1;
        }
    }
    // The angle-weighted sums of the projected unit tangents.
    const std::size_t n = mesh.positions.size();
    std::vector<Vec3> sum(n, Vec3(0, 0, 0));
    std::vector<float> orientation(n, 0.0f);
    for (std::size_t t = 0; t < nt; ++t) {
        if (faces[t].orientation == 0.0f) continue;
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.indices[3 * t + std::size_t(k)];
            const Vec3 nrm = unitNormal(mesh.normals[v]);
            sum[v] += projectedUnit(faces[t].tangent, nrm) * cornerAngle(t, k, nrm);
            if (orientation[v] == 0.0f) orientation[v] = faces[t].orientation;
        }
    }
    mesh.tangents.resize(n);
    for (std::size_t v = 0; v < n; ++v) {
        const float l = length(sum[v]);
        Vec3 tangent = l > 0.0f && std::isfinite(l) ? sum[v] / l : Vec3(0, 0, 0);
        if (tangent == Vec3(0, 0, 0)) tangent = orthogonalTo(unitNormal(mesh.normals[v]));
        mesh.tangents[v] = Vec4(tangent, orientation[v] < 0.0f ? -1.0f : 1.0f);
    }
}

}  // namespace prism
