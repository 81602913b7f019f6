// prism/scene/scene_file.h -- the JSON scene format (docs/SCENE-FORMAT.md).
//
// A scene file describes the camera, lights, materials, objects (mesh files, built-in
// primitives, analytic spheres and planes) in a transform hierarchy, and render settings. Every
// error names the file, the JSON path (e.g. /objects/2/material) or line and column, and what
// was expected; unknown keys are errors with a did-you-mean. Relative asset paths resolve against
// the scene file's folder.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "prism/geometry/normals.h"
#include "prism/image/image_io.h"
#include "prism/scene/scene.h"

namespace prism {

enum class RendererKind { Raster, Raycast };

/// What a scene file holds: the scene and the render settings it asks for. Settings the file
/// leaves out keep RenderSettings' defaults; the CLI's flags override them.
struct SceneFile {
    Scene scene;
    RenderSettings settings;
    RendererKind renderer = RendererKind::Raster;
    /// The file's "cameras" list (docs/SCENE-FORMAT.md): when not empty, one frame per camera,
    /// in order, as `prism render --orbit N` makes N frames (numbered outputs); `scene.camera`
    /// is then the "camera" entry the list's cameras start from.
    std::vector<Camera> cameras;
    /// Which settings the file set explicitly (so the CLI knows what it may default).
    bool hasCamera = false, hasLights = false, hasResolution = false;
    /// Every file the load read: the scene file, its includes, mesh files (and their MTL files,
    /// glTF buffers and images) and texture images, so no output replaces one of them
    /// (checkOutputsAgainstInputs, prism/api/request.h).
    std::vector<std::string> inputFiles;
    /// Problems that did not stop the load (e.g. a mesh's missing texture file).
    std::vector<std::string> warnings;
    /// The texture memory the scene's textures took (TextureBudget::used), so a caller adding
    /// more textures can go on counting against the same limit.
    std::uint64_t textureBytes = 0;
    /// The mesh objects left unread (SceneLimits::rangeMeshes): files loadMeshRange reads by
    /// ranges (prism/scene/import_range.h). The instance scene.meshes[instance] holds an empty
    /// mesh in their place, with the object's placement, material and shading; loadScene reads
    /// the part of the file in a process's share (SceneRequest::share) into it.
    struct RangeMesh {
        std::size_t instance = 0;
        std::string path;
        std::size_t triangles = 0;  ///< the file's, counted against SceneLimits::maxTriangles
        NormalWeighting weighting = NormalWeighting::Area;
        bool fit = false;  ///< the object's "fit": true, applied from the whole file's bounds
    };
    std::vector<RangeMesh> rangeMeshes;
    /// Set by loadScene for one process's share of a sort-last render (SceneRequest::share):
    /// the scene holds only the share's triangles; `ranges` says whether any mesh file was read
    /// by ranges; `analytic` whether the share draws the analytic objects and lines, which the
    /// scene still holds in every share (what is drawn over the composite is decided from them).
    struct ShareLoaded {
        bool ranges = false;
        bool analytic = false;
    };
    std::optional<ShareLoaded> share;
};

/// Limits, so a hostile scene gives an error instead of exhausting memory or the stack
/// (docs/RELIABILITY.md; `prism render --max-triangles / --max-depth` set them).
struct SceneLimits {
    /// Triangles in all objects together (mesh files, and primitives as tessellated), checked
    /// before each object is built.
    std::size_t maxTriangles = 20'000'000;
    /// Nesting of groups and includes (each counts one level). At most kMaxSceneDepth.
    int maxDepth = 64;
    /// Width and height of every texture image, each at most this (read from the image's header
    /// before it is decoded). At most kMaxTextureSize.
    int maxTextureSize = kDefaultMaxImageSize;
    /// The size of a scene file and of each included one (read with readInputFile, so a FIFO or
    /// a device is refused, never read without end).
    std::uint64_t maxFileBytes = std::uint64_t(64) << 20;  // 64 MiB
    /// Files named by the scene (meshes, textures, includes) and by its mesh files (mtllib,
    /// map_Kd, glTF buffers and images) must lie inside the folder of the file that names them
    /// (resolveReference, prism/util/input_file.h) unless this is set (`prism render
    /// --allow-outside-paths`) or the scene file says "allow_outside_paths": true.
    bool allowOutsidePaths = false;
    /// Texture memory of the whole scene (every image decoded, with its mip chain; procedural
    /// patterns too), counted from each image's header before it is decoded (TextureBudget).
    std::uint64_t maxTextureBytes = kDefaultMaxTextureBytes;
    /// Leave the mesh objects whose file can be read by ranges unread (SceneFile::rangeMeshes),
    /// so that a process of a sort-last render reads only its share of them. Not for objects
    /// with a "uv" mapping (computed over the whole mesh): they are read whole.
    bool rangeMeshes = false;
};
/// The highest maxTextureSize accepted (`prism render --max-texture-size`): 65536^2 RGBA8
/// texels would be 16 GiB before the mip chain.
inline constexpr int kMaxTextureSize = 65536;
/// The most cameras a scene file's "cameras" list may hold (frames are numbered with 4 digits
/// and up).
inline constexpr std::size_t kMaxSceneCameras = 100000;
/// The highest maxDepth accepted: each level costs stack in the recursive reader.
inline constexpr int kMaxSceneDepth = 1000;

/// Whether `path` names a scene file (.json, any case) rather than a mesh file: the one rule by
/// which `prism render`, `prism info` and prism::loadScene choose the reader.
bool isSceneFile(const std::string& path);

/// Parses JSON text. `path` names the file in messages and is where relative asset paths
/// resolve from. Throws prism::Error.
SceneFile parseSceneFile(const std::string& text, const std::string& path, const SceneLimits& limits = {});
/// Reads and parses a scene file.
SceneFile loadSceneFile(const std::string& path, const SceneLimits& limits = {});

}  // namespace prism
