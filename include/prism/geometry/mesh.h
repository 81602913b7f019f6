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

/// One of a material's maps beyond its base texture, as a mesh file names it: the image file
/// (resolved; an embedded image is "file#images[i]" with its pixels in info.image) and its
/// parameters; `file` empty when the material has no such map.
struct MeshMap {
    std::string file;
    MeshTexture info;
    bool empty() const { return file.empty(); }
};
/// A material's normal, bump, emissive and occlusion maps (glTF normalTexture, emissiveTexture,
/// occlusionTexture; MTL norm, bump / map_bump). Their factors are the Material's
/// (normalScale, bumpScale, emission, occlusionStrength).
struct MeshMaterialMaps {
    MeshMap normal, bump, emissive, occlusion;
    bool any() const { return !normal.empty() || !bump.empty() || !emissive.empty() || !occlusion.empty(); }
};

/// Triangles as indices into per-vertex arrays. `normals`, `tangents`, `uvs` and `colors` are either empty
/// or as long as `positions`. Triangles wind counter-clockwise when seen from the front, as in
/// OpenGL. Texture coordinates have t = 0 at the bottom row of the image (OpenGL, OBJ).
struct Mesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    /// Per-vertex tangent frames for normal and bump maps (prism/geometry/tangents.h): xyz the
    /// unit tangent along +s, w = +1 or -1 the handedness (bitangent = w cross(normal, xyz)).
    /// Empty or as long as `positions`; empty: the renderers use each triangle's own tangent.
    std::vector<Vec4> tangents;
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
    /// Per material, or empty: the maps beyond the base texture (loaded by loadMeshTextures).
    std::vector<MeshMaterialMaps> materialMaps;

    std::size_t triangleCount() const { return indices.size() / 3; }
    Aabb bounds() const;
};

/// Triangles [begin, end) of `mesh` as a mesh of their own: the vertices they use (in the
/// order of `mesh`, every attribute), their indices renumbered, their material ids, and the
/// mesh's materials and textures. Each triangle draws as it did in `mesh` (a share of a
/// distributed render). Throws prism::Error for a range outside the mesh.
Mesh triangleRange(const Mesh& mesh, std::size_t begin, std::size_t end);

}  // namespace prism
