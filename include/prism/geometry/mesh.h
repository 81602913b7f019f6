// prism/geometry/mesh.h -- the indexed triangle mesh both renderers draw.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prism/math/ray.h"
#include "prism/shading/light.h"
#include "prism/shading/texture.h"

namespace prism {

/// What a mesh file says about one material's texture besides its file name (glTF's samplers and
/// embedded images). Unset sampler fields leave the caller's choice (loadMeshTextures' sampler).
struct MeshTexture {
    std::optional<Wrap> wrapS, wrapT;
    std::optional<Filter> magFilter, minFilter;
    /// An image stored inside the mesh file (a glTF data: URI or bufferView), decoded; null
    /// when the texture is the file textureFiles[k] names.
    std::shared_ptr<const Image8> image;
    /// The colour space the file gives the image (glTF: a base colour texture is sRGB); unset
    /// (OBJ) leaves the caller's choice, OpenGL's linear by default (loadMeshTextures).
    std::optional<ColorSpace> space;

    /// `base` with the fields this texture sets.
    Sampler applyTo(Sampler base) const {
        if (wrapS) base.wrapS = *wrapS;
        if (wrapT) base.wrapT = *wrapT;
        if (magFilter) base.magFilter = *magFilter;
        if (minFilter) base.minFilter = *minFilter;
        return base;
    }
};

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
    /// Per material: the texture's image file, resolved (OBJ map_Kd, a glTF image's uri), or "".
    /// An image embedded in the file is named "file#images[i]" (for messages and `prism info`)
    /// and its pixels are in textureInfo[k].image.
    std::vector<std::string> textureFiles;
    /// Per material (glTF) or empty (OBJ): the sampler parameters and embedded images.
    std::vector<MeshTexture> textureInfo;

    std::size_t triangleCount() const { return indices.size() / 3; }
    Aabb bounds() const;
};

/// Triangles [begin, end) of `mesh` as a mesh of their own: the vertices they use (in the
/// order of `mesh`, every attribute), their indices renumbered, their material ids, and the
/// mesh's materials and textures. Each triangle draws as it did in `mesh` (a share of a
/// distributed render). Throws prism::Error for a range outside the mesh.
Mesh triangleRange(const Mesh& mesh, std::size_t begin, std::size_t end);

}  // namespace prism
