#include "prism/geometry/mesh.h"

#include <limits>
#include <string>

#include "prism/util/error.h"

namespace prism {

Aabb Mesh::bounds() const {
    Aabb b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
}

}  // namespace prism

namespace prism {

Mesh triangleRange(const Mesh& mesh, std::size_t begin, std::size_t end) {
    if (begin > end || end > mesh.triangleCount())
        throw Error("triangles [" + std::to_string(begin) + ", " + std::to_string(end) + ") are outside the mesh's " +
                    std::to_string(mesh.triangleCount()));
    Mesh out;
    out.materials = mesh.materials;
    out.textureFiles = mesh.textureFiles;
    out.textureInfo = mesh.textureInfo;
    out.materialMaps = mesh.materialMaps;
    // The vertices used, in their order in `mesh`.
    constexpr std::uint32_t kUnused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> renumber(mesh.positions.size(), kUnused);
    for (std::size_t k = 3 * begin; k < 3 * end; ++k) renumber[mesh.indices[k]] = 0;
    std::uint32_t next = 0;
    for (std::size_t v = 0; v < renumber.size(); ++v) {
        if (renumber[v] == kUnused) continue;
        renumber[v] = next++;
        out.positions.push_back(mesh.positions[v]);
        if (!mesh.normals.empty()) out.normals.push_back(mesh.normals[v]);
        if (!mesh.uvs.empty()) out.uvs.push_back(mesh.uvs[v]);
        if (!mesh.colors.empty()) out.colors.push_back(mesh.colors[v]);
        if (!mesh.tangents.empty()) out.tangents.push_back(mesh.tangents[v]);
    }
    out.indices.reserve(3 * (end - begin));
    for (std::size_t k = 3 * begin; k < 3 * end; ++k) out.indices.push_back(renumber[mesh.indices[k]]);
    if (!mesh.materialIds.empty())
        out.materialIds.assign(mesh.materialIds.begin() + std::ptrdiff_t(begin), mesh.materialIds.begin() + std::ptrdiff_t(end));
    return out;
}

}  // namespace prism
