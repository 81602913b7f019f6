// prism/geometry/mesh.h -- the indexed triangle mesh both renderers draw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "prism/math/ray.h"
#include "prism/shading/light.h"

namespace prism {

/// Triangles as indices into per-vertex arrays. `normals`, `uvs` and `colors` are either empty
/// or as long as `positions`. Triangles wind counter-clockwise when seen from the front, as in
/// OpenGL. Texture coordinates have t = 0 at the bottom row of the image (OpenGL, OBJ).
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<Vec2> uvs;
    std::vector<Vec3> colors;
    std::vector<std::uint32_t> indices;      ///< 3 per triangle
    std::vector<std::int32_t> materialIds;   ///< per triangle, into `materials`; empty = all 0
    std::vector<Material> materials;         ///< materials the file defined (OBJ's MTL), may be empty
    std::vector<std::string> textureFiles;   ///< per material: the map_Kd file, resolved, or ""

    std::size_t triangleCount() const { return indices.size() / 3; }
    Aabb bounds() const;
};

}  // namespace prism
