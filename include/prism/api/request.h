// prism/api/request.h -- one render as every shell over the library asks for it: what to read,
// what to change on top of it, and which files to write.
//
// `prism render` turns its flags into a SceneRequest and an OutputFiles, then calls
// loadScene(request), checkOutputFiles, Renderer::render and writeOutputs; the Python package,
// the web page and the MPI driver call the same functions, so a scene, a framed camera, a default
// light or an output file is made in one place only (docs/ARCHITECTURE.md, "One path").
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "prism/scene/scene.h"
#include "prism/scene/scene_file.h"
#include "prism/scene/texturing.h"
#include "prism/util/parallel.h"

namespace prism {

/// Texture changes applied to the whole scene (`prism render --texture ...`); unset fields keep
/// what the scene has.
struct TextureRequest {
    /// An image file or a procedural pattern ("checker", "grid", "uvtest") on every material;
    /// unset: the meshes' own textures (map_Kd, glTF base colour) are loaded.
    std::optional<std::string> texture;
    std::optional<UvMapping> uv;  ///< generated texture coordinates on every mesh
    std::optional<Wrap> wrapS, wrapT;
    std::optional<Vec4> border;
    std::optional<Filter> magFilter, minFilter;
    std::optional<float> anisotropy;
    std::optional<TexEnv> texEnv;
    /// Decode image files as sRGB or as linear values (`--srgb-texture`, `--linear-texture`);
    /// unset: linear (OpenGL's GL_RGBA8), except the images a mesh file declares sRGB (glTF's
    /// base colour textures, MeshTexture::space).
    std::optional<ColorSpace> space;
};

/// What to render: an input and what to change on top of it. Unset fields keep what the input
/// says (a scene file's camera, lights, materials and settings) or its defaults (a mesh file:
/// framed camera, default light, 800 x 600).
struct SceneRequest {
    std::string input;  ///< a scene file (.json) or a mesh file; "" = the built-in demo scene
    SceneLimits limits;
    /// Width x height x samples at most this (`--max-pixels`), checked before any buffer exists.
    std::size_t maxPixels = std::size_t(1) << 26;

    /// Only triangles [begin, end) of a mesh file input (sort-last rendering: one process's
    /// share), read by ranges (loadMeshRange; rangeReadableTriangles must accept the file): the
    /// scene holds that part of the mesh, its triangle ids global (MeshInstance::firstId), and the
    /// camera, --fit and the default light are those of the whole file.
    struct TriangleRange {
        std::size_t begin = 0, end = 0;
    };
    std::optional<TriangleRange> triangles;
    /// Sort-last rendering (docs/DISTRIBUTED.md): process `rank` of `processes` loads only its
    /// share of the scene's drawing order (distributed::splitShares). Mesh files that can be read
    /// by ranges (rangeReadableTriangles), given as the input or named by a scene file's mesh
    /// objects, are read only for the share's triangles; other meshes are read whole and cut.
    /// Not with `triangles`; with `fit` a scene file's meshes are read whole (the fit needs every
    /// bound). SceneFile::share says what was read.
    struct ShareOf {
        int rank = 0, processes = 1;
    };
    std::optional<ShareOf> share;

    bool fit = false;  ///< move the bounds' centre to the origin and scale the largest extent to 2
    // The camera. A mesh file is framed with fovy and eye (if given); target, near and far then
    // replace the framed ones.
    std::optional<Vec3> eye, target, up;
    std::optional<Vec3> gaze;  ///< the viewing direction instead of a target: target = eye + gaze
    std::optional<float> fovy, nearPlane, farPlane;
    std::optional<float> ortho;  ///< orthographic, this half height
    // Lights and light model.
    std::vector<Light> lights;  ///< non-empty: they replace the scene's (and a glTF file's) lights
    std::optional<Vec3> ambient;
    bool twoSided = false;
    std::optional<Vec3> background;
    /// glFog's state over the input's (`--fog`, `--fog-color`, `--fog-start`, `--fog-end`,
    /// `--fog-density`); each unset field keeps the scene's (OpenGL's defaults for a mesh file).
    std::optional<FogMode> fog;
    std::optional<Vec3> fogColor;
    std::optional<float> fogStart, fogEnd, fogDensity;
    std::optional<Material> material;  ///< replaces every material, the files' own included
    TextureRequest textures;
    // Render settings.
    std::optional<int> width, height, samples, bounces;
    std::optional<ShadeMode> shade;
    std::optional<CullMode> cull;
    bool wireframe = false, shadows = false;
    std::optional<TransparencyMode> transparency;  ///< `--transparency`
    /// The rasterizer's shadow maps over the input's (`--shadow-filter none|pcf N`,
    /// `--shadow-resolution N`, `--shadow-bias B`, `--shadow-slope-bias S`; shading/shadow.h).
    std::optional<ShadowFilter> shadowFilter;
    std::optional<int> shadowPcfSize, shadowResolution;
    std::optional<float> shadowBias, shadowSlopeBias;
    std::optional<RendererKind> renderer;
    int threads = 0;  ///< RenderSettings::threads
};

/// Reads and prepares what `request` asks for, as `prism render` does: the demo, a scene file or
/// a mesh file (vertex normals computed where it has none; a glTF file's first camera and its
/// KHR_lights_punctual lights), then --fit, the camera (a mesh file framed with frameBox), the
/// lights (the default light when there are none), materials, textures and settings. Importer
/// warnings go to SceneFile::warnings. Validates the camera, the pixel count and the bounces
/// against the limits. Throws prism::Error naming the file and the problem.
/// `times`, when set, gets the milliseconds spent reading the input (parsing the file) and
/// preparing it (vertex normals, framing, lights, textures, settings) (`prism render --stats`).
struct LoadTimes {
    double readMs = 0, prepareMs = 0;
};
SceneFile loadScene(const SceneRequest& request, LoadTimes* times = nullptr);

/// The files one render writes. Unset AOV files are not written (nor rendered).
struct OutputFiles {
    std::string color = "prism.png";  ///< .png or .ppm
    std::optional<std::string> depth;     ///< .pfm: window depth in [0, 1], 1 where nothing is drawn; .png viewable
    std::optional<std::string> distance;  ///< .pfm: eye distance, +inf where nothing is drawn; .png viewable
    std::optional<std::string> normal;    ///< .pfm or .png (writeNormalAov)
    std::optional<std::string> uv;        ///< .pfm or .png (writeUvAov)
    std::optional<std::string> id;        ///< .pfm or .png (writeTriangleIdAov)
    /// The rasterizer's pipeline pictures (prism/raster/views.h), .png: fragments per pixel, the
    /// clip-space picture before and after clipping.
    std::optional<std::string> overdraw, clip, clipped;
    bool srgb = false;  ///< encode the colour file with the sRGB curve (`--gamma`)
    /// The compression level of every PNG file, 0 (stored) to kMaxPngLevel (`--png-level`): the
    /// pixels are the same at every level, only the size and the time to write them differ.
    int pngLevel = kDefaultPngLevel;
};

/// Refuses, before any work, outputs that could not be written or would do harm: a wrong
/// extension, two outputs naming one file, or an output that is the input file
/// (prism::UsageError); a folder that does not exist or a path that is not a regular file
/// (prism::Error).
void checkOutputFiles(const OutputFiles& outputs, const std::string& input = "");

/// Refuses (prism::UsageError), once the scene is loaded and before anything is rendered, an
/// output that is one of the files the render reads (`inputs`: SceneFile::inputFiles, the scene
/// and mesh files, includes, MTL files, glTF buffers, texture images) or the same file as another
/// output, comparing device and inode: a hard link, a symbolic link or another spelling of a path
/// is the same file. `frames` > 0: the numbered outputs of that many frames (outputPaths).
void checkOutputsAgainstInputs(const OutputFiles& outputs, const std::vector<std::string>& inputs, int frames = 0);

/// Turns on the AOV planes the outputs need, and refuses an id PFM for a scene with more
/// primitives than a float holds exactly (before rendering).
void requestOutputs(const OutputFiles& outputs, const Scene& scene, RenderSettings& settings);

/// The outputs' file names for `frame` (an orbit's frame, numbered from 0: "out_0007.png"), or
/// as they are for frame -1; colour first, then depth, distance, normal, uv, id (those set).
std::vector<std::string> outputPaths(const OutputFiles& outputs, int frame = -1);

/// Where writeOutputs' time goes, in milliseconds: encoding the colour file (PNG or PPM bytes,
/// the sRGB curve included), writing it, and everything for the other outputs (AOVs, viewable
/// buffers, pipeline pictures: encoding and writing).
struct OutputTimes {
    double encodeMs = 0, writeMs = 0, otherOutputsMs = 0;
};

/// What the viewable depth and the pipeline pictures are drawn from: the viewable depth needs the
/// scene (its camera's near and far), the pipeline pictures the scene, settings and a thread
/// pool; may be left empty when `outputs` asks for none of them.
struct OutputContext {
    const Scene* scene = nullptr;
    const RenderSettings* settings = nullptr;
    ThreadPool* pool = nullptr;
    /// When set, writeOutputs adds the time it spends to it (`prism render --stats`).
    OutputTimes* times = nullptr;
};

/// Encodes and writes every output of one rendered frame (the colour file and each AOV file set
/// in `outputs`), all or none: each is written to a temporary file beside its target, and the
/// targets are replaced only once every file is written (StagedFiles, prism/util/temp_files.h).
/// `frame` >= 0 numbers the names as outputPaths does. Throws prism::Error naming the file that
/// could not be encoded or written; no target has changed then.
void writeOutputs(const Framebuffer& frame, const OutputFiles& outputs, const OutputContext& context = {},
                  int frameNumber = -1);

}  // namespace prism
