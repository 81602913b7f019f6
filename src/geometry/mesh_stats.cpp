// src/geometry/mesh_stats.cpp -- counts and problems of a mesh, for `prism info`.
#include "prism/geometry/mesh_stats.h"

#include <cmath>
#include <unordered_map>

#include "geometry/normals_weld.h"

namespace prism {

bool MeshStats::clean() const {
    return indexCountNotMultipleOf3 == 0 && outOfRangeIndices == 0 && badArraySizes == 0 && badMaterialIds == 0 &&
           nonFinitePositions == 0 && degenerateTriangles == 0 && zeroLengthNormals == 0 &&
           unreferencedVertices == 0 && duplicatePositions == 0 && nonManifoldEdges == 0;
}

MeshStats stats(const Mesh& mesh) {
    MeshStats s;
    const std::size_t n = mesh.positions.size();
    s.vertices = n;
    s.triangles = mesh.indices.size() / 3;
    s.materials = mesh.materials.size();
    s.bounds = mesh.bounds();
    s.hasNormals = !mesh.normals.empty();
    s.hasUvs = !mesh.uvs.empty();
    s.hasColors = !mesh.colors.empty();
    s.indexCountNotMultipleOf3 = mesh.indices.size() % 3;
    for (std::size_t size : {mesh.normals.size(), mesh.uvs.size(), mesh.colors.size()})
        if (size != 0 && size != n) ++s.badArraySizes;
    if (!mesh.materialIds.empty() && mesh.materialIds.size() != s.triangles) ++s.badArraySizes;
    for (std::int32_t id : mesh.materialIds)
        if (id < 0 || (static_cast<std::size_t>(id) >= mesh.materials.size() && id != 0)) ++s.badMaterialIds;
    for (const Vec3& p : mesh.positions)
        if (!isFinite(p)) ++s.nonFinitePositions;
    for (const Vec3& v : mesh.normals) {
        const float len = length(v);
        if (!(len >= 1e-6f) || !std::isfinite(len)) ++s.zeroLengthNormals;
    }

    // Weld by exact position: duplicates, and the topology below.
    std::vector<std::uint32_t> weldId(n);
    {
        weld::PositionMap map;
        map.reserve(n);
        for (std::size_t i = 0; i < n; ++i)
            weldId[i] = map.try_emplace(weld::PositionKey(mesh.positions[i]), std::uint32_t(map.size())).first;
        s.duplicatePositions = n - map.size();
    }

    std::vector<bool> used(n, false);
    std::unordered_map<std::uint64_t, std::uint32_t> edgeUse;
    for (std::size_t t = 0; t < s.triangles; ++t) {
        const std::uint32_t* ids = &mesh.indices[3 * t];
        bool inRange = true;
        for (int k = 0; k < 3; ++k) {
            if (ids[k] >= n) {
                ++s.outOfRangeIndices;
                inRange = false;
            } else {
                used[ids[k]] = true;
            }
        }
        if (!inRange) continue;
        const Vec3d a(mesh.positions[ids[0]]), b(mesh.positions[ids[1]]), c(mesh.positions[ids[2]]);
        const double area2 = length(cross(b - a, c - a));
        const std::uint32_t w[3] = {weldId[ids[0]], weldId[ids[1]], weldId[ids[2]]};
        if (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2] || !(area2 > 0)) {
            ++s.degenerateTriangles;
            continue;
        }
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t lo = std::min(w[k], w[(k + 1) % 3]), hi = std::max(w[k], w[(k + 1) % 3]);
            ++edgeUse[(std::uint64_t(lo) << 32) | hi];
        }
    }
    for (bool u : used)
        if (!u) ++s.unreferencedVertices;
    for (const auto& [edge, count] : edgeUse) {
        if (count == 1) ++s.boundaryEdges;
        else if (count > 2) ++s.nonManifoldEdges;
    }
    return s;
}

}  // namespace prism
