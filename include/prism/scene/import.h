// prism/scene/import.h -- mesh files in: Wavefront OBJ (+MTL), PLY, STL, glTF 2.0.
//
// Every importer flattens the file into ONE Mesh: all objects/groups/primitives go into the same
// vertex and index arrays, polygons are triangulated (fans for PLY and STL, tinyobjloader's
// triangulation for OBJ), and a file's materials land in Mesh::materials with one id per
// triangle in Mesh::materialIds (glTF nodes are pre-transformed into world space). One Mesh is
// what both renderers draw; a caller that needs separate objects can split by materialId.
//
// Conventions: positions as in the file (no unit or axis change; glTF's +Y up matches ours);
// texture coordinates with t = 0 at the bottom of the image (OBJ, PLY as stored; glTF flipped:
// t = 1 - t); colours in [0, 1].
//
// Errors: every failure throws prism::Error whose message names the file, the place ("file:12:"
// for a line of a text format, "file: byte 1234:" for binary data) and the problem. Counts in
// headers are checked against the file's size before anything is allocated.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "prism/geometry/mesh.h"
#include "prism/geometry/normals.h"
#include "prism/image/image_io.h"

namespace prism {

/// What a glTF file says besides its meshes: its cameras and KHR_lights_punctual lights, in
/// world space (each with the world matrix of the node that holds it).
struct ImportedCamera {
    Mat4 world;                 ///< the camera looks down its local -z, +y up
    bool orthographic = false;
    float yfovDegrees = 45;     ///< perspective
    float yHalfHeight = 1;      ///< orthographic: ymag
    float znear = 0.1f, zfar = 0;  ///< zfar 0: not given (glTF's infinite projection)
};
struct ImportedLight {
    Mat4 world;                 ///< the light shines down its local -z
    std::string type;           ///< "directional", "point" or "spot"
    Vec3 color{1, 1, 1};
    float intensity = 1;
    float range = 0;            ///< 0: unlimited
    float innerConeDegrees = 0, outerConeDegrees = 45;
};
struct ImportedScene {
    std::vector<ImportedCamera> cameras;
    std::vector<ImportedLight> lights;
};

struct ImportOptions {
    /// Compute vertex normals (computeVertexNormals) when the file has none.
    bool computeMissingNormals = true;
    NormalWeighting weighting = NormalWeighting::Area;
    /// Limits, so a hostile file gives an error instead of exhausting memory.
    /// 4 GiB (on a 32-bit target, e.g. the WebAssembly build of web/: the largest size_t).
    std::size_t maxFileBytes = sizeof(std::size_t) > 4 ? std::size_t(std::uint64_t(4) << 30) : ~std::size_t(0);
    std::size_t maxTriangles = 100'000'000;
    /// References inside the file (an OBJ's mtllib and map_Kd, a glTF's buffer and image URIs)
    /// must stay inside the file's folder unless this is set (resolveReference,
    /// prism/util/input_file.h; `prism render --allow-outside-paths`).
    bool allowOutsidePaths = false;
    /// Embedded images (glTF data: URIs and bufferViews) are decoded by the importer: each is
    /// charged to this budget from its header first (none given: a budget of
    /// kDefaultMaxTextureBytes for this file alone), and refused over maxTextureSize per side.
    TextureBudget* textureBudget = nullptr;
    int maxTextureSize = kDefaultMaxImageSize;
    /// If set, receives one line per recoverable oddity (skipped degenerate faces, missing MTL,
    /// unknown material, ...), each prefixed with the file name.
    std::vector<std::string>* warnings = nullptr;
    /// If set, receives the path of every file the import reads (the mesh file, an OBJ's MTL, a
    /// glTF's external buffers and images), so a caller can refuse an output that would replace
    /// one of them (checkOutputsAgainstInputs, prism/api/request.h).
    std::vector<std::string>* readFiles = nullptr;
    /// If set, a glTF import fills in the file's cameras and lights.
    ImportedScene* scene = nullptr;
};

/// Loads a mesh file, choosing the format by extension (.obj, .ply, .stl, .gltf, .glb; case
/// does not matter). Throws prism::Error for an unknown extension or any problem in the file.
Mesh loadMesh(const std::string& path, const ImportOptions& options = {});

/// OBJ (prism's reader; its triangulation is tinyobjloader's), with its MTL: Ka, Kd, Ks, Ke, Ns and map_Kd (resolved relative to the
/// OBJ's folder) into Mesh::materials / textureFiles; vt into uvs; "v x y z r g b" colours.
/// Triangles whose usemtl names no known material get a default material appended at the end.
Mesh loadObj(const std::string& path, const ImportOptions& options = {});

/// PLY, ASCII or binary (little or big endian): vertex x y z, nx ny nz, u v / s t /
/// texture_u texture_v, red green blue (integer types scaled to [0, 1], floats as they are);
/// faces as a list "vertex_indices" or "vertex_index" of any integer types. Other elements and
/// properties are skipped. A file without faces gives a mesh with vertices and no triangles.
Mesh loadPly(const std::string& path, const ImportOptions& options = {});

/// STL, binary (recognised by its size, 84 + 50 n bytes, whatever its first bytes say) or ASCII.
/// STL stores every triangle on its own; the importer welds vertices at exactly the same
/// position, so the result is an indexed mesh whose smooth normals can be computed. The facets'
/// stored normals are ignored (the winding defines the front, as the format says).
Mesh loadStl(const std::string& path, const ImportOptions& options = {});

/// glTF 2.0 (.gltf with its buffers, or .glb) via tinygltf: the default scene's node hierarchy
/// flattened with each node's world transform (normals with its inverse transpose, winding kept
/// for mirrored nodes); triangle primitives (TRIANGLES, STRIP, FAN) with or without indices;
/// NORMAL, COLOR_0 and the TEXCOORD_n set the material's base colour texture names (TEXCOORD_0
/// otherwise), with its KHR_texture_transform applied, t flipped; one Material per glTF material,
/// mapped as diffuse = baseColorFactor.rgb, ambient = 0.2 * diffuse... (docs/SCENE-FORMAT.md,
/// "glTF files"). The base colour texture goes to textureFiles (an external image's file) and
/// textureInfo (its sampler's wrap and filter modes; an embedded image -- data: URI or GLB
/// bufferView -- decoded, with readImage's limits). Bad images and samplers are errors naming the
/// JSON path ("images[0].uri: ..."); material parts prism does not map are warnings.
Mesh loadGltf(const std::string& path, const ImportOptions& options = {});

}  // namespace prism
