// prism/prism.h -- the prism library in one header.
//
// Include this, link prism::prism (CMake: find_package(prism); pkg-config: prism), and a C++
// program can do what `prism render` does: build a scene in code or load one, render it with
// the rasterizer or the ray caster, and get the pixels in memory or in a file.
//
//     #include <prism/prism.h>
//
//     prism::Scene scene;                                   // camera at (0, 0, 5) looking at the origin
//     int red = prism::addMaterial(scene, {.diffuse = {0.8f, 0.1f, 0.1f}});
//     prism::addMesh(scene, prism::uvSphere(1), prism::Mat4{}, red);
//     scene.lights.push_back(prism::pointLight({3, 4, 5}));
//     prism::Renderer renderer({.threads = 2});
//     prism::Image image = renderer.render(scene, {.width = 320, .height = 240});
//     image.save("sphere.png");
//     prism::Image::Pixel p = image.pixel(160, 120);        // row 0 is the top
//
//     prism::Image bunny = renderer.render(prism::loadScene("bunny.ply"));  // as `prism render bunny.ply`
//
// This header is a thin facade: the scene model is the one the renderers use
// (prism/scene/scene.h: Scene, Camera, Light, Material, MeshInstance, Sphere, Plane, Polyline,
// RenderSettings), meshes are prism::Mesh (prism/geometry/mesh.h), and the functions below only
// save the boilerplate of filling them in, running a renderer and turning its Framebuffer into
// an image. Everything the headers it includes declare is usable too.
//
// Conventions are OpenGL's: right-handed world, the camera looks down its -z, +y up, angles in
// degrees, colours linear RGB in [0, 1], counter-clockwise triangles are front faces.
//
// Errors: every function that reads a file or takes user input throws prism::Error (a
// std::runtime_error) whose message names the file, the place and the problem: a missing or
// malformed mesh or scene file, an unknown extension, a degenerate camera (up parallel to the
// gaze, near <= 0), an unsupported setting (size, sample count), a material index out of range.
// Nothing is printed; nothing is global: two Renderers may run at once in different threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "prism/api/request.h"
#include "prism/geometry/mesh.h"
#include "prism/geometry/mesh_stats.h"
#include "prism/geometry/normals.h"
#include "prism/geometry/primitives.h"
#include "prism/geometry/teapot.h"
#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "prism/math/transform.h"
#include "prism/math/vec.h"
#include "prism/scene/import.h"
#include "prism/scene/framing.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/scene.h"
#include "prism/scene/scene_file.h"
#include "prism/shading/light.h"
#include "prism/util/error.h"
#include "prism/util/path.h"

namespace prism {

class ThreadPool;

/// The library's version, "major.minor.patch" (the CMake project version).
const char* version();

// ---- scenes ------------------------------------------------------------------------------------

/// Reads what `prism render INPUT` reads: loadScene(SceneRequest{.input = path})
/// (prism/api/request.h). A scene file (.json, docs/SCENE-FORMAT.md) gives its scene, the render
/// settings it asks for and its renderer; relative paths in it resolve against its folder. A
/// mesh file (.obj, .ply, .stl, .gltf, .glb) gives a scene holding that mesh with the default
/// material (or the file's own), the camera framed on it (frameBox; a glTF file's own camera
/// and lights when it has them), one directional light from over the viewer's right shoulder
/// (defaultLight) and 800 x 600 pixels, as `prism render MESH` draws it. Throws prism::Error
/// for a missing file, an unknown extension or any problem in the file.
SceneFile loadScene(const std::string& path);

// loadMesh(path, options) (prism/scene/import.h) reads .obj (+.mtl), .ply, .stl, .gltf and .glb
// into one Mesh, computing vertex normals where the file has none.

/// Appends a material to scene.materials and returns its index (for MeshInstance::material,
/// Sphere::material...). Scene starts with one default material, index 0.
int addMaterial(Scene& scene, const Material& material);

/// Reads an image file (PNG, JPEG...) into scene.textures and returns its index, for
/// Material::texture. The texture is sampled with trilinear mipmapping and repeat wrapping.
/// Throws prism::Error if the file cannot be read.
int addTexture(Scene& scene, const std::string& imagePath);

/// Places a mesh in the scene with a model matrix (default: identity) and a material index
/// (used where the mesh has no materials of its own). Returns the new instance, which stays
/// valid until the next addMesh. A mesh placed several times is shared, not copied.
MeshInstance& addMesh(Scene& scene, std::shared_ptr<const Mesh> mesh, const Mat4& model = {}, int material = 0);
MeshInstance& addMesh(Scene& scene, Mesh mesh, const Mat4& model = {}, int material = 0);

/// An analytic sphere: exact for the ray caster, tessellated by the rasterizer.
Sphere& addSphere(Scene& scene, const Vec3& center, float radius, int material = 0);

/// A positional light at `position`, as glLightfv(GL_POSITION, {x, y, z, 1}): `color` is its
/// diffuse and specular colour, `attenuation` = (kc, kl, kq) gives 1 / (kc + kl d + kq d^2).
Light pointLight(const Vec3& position, const Vec3& color = {1, 1, 1}, const Vec3& attenuation = {1, 0, 0});
/// A directional light whose rays travel along `direction` (as the scene file's "direction";
/// OpenGL's position is then (-direction, 0)). Throws prism::Error for a zero direction.
Light directionalLight(const Vec3& direction, const Vec3& color = {1, 1, 1});
/// A spot light at `position` shining along `direction`, with a cutoff half-angle in degrees
/// in [0, 90] and an exponent in [0, 128] (GL_SPOT_CUTOFF, GL_SPOT_EXPONENT). Throws prism::Error.
Light spotLight(const Vec3& position, const Vec3& direction, float cutoffDegrees, float exponent = 0,
                const Vec3& color = {1, 1, 1});

/// The world-space bounding box of everything in the scene (sceneBounds: mesh instances through
/// their model matrices, spheres, finite planes). Empty for an empty scene.
Aabb bounds(const Scene& scene);

/// Points scene.camera at the scene's bounding box (frameBox, prism/scene/framing.h): the eye on
/// the box centre's +z side (or along `direction` from it), far enough back that the box's
/// bounding sphere fits the vertical field of view, near and far planes around the box.
/// `prism render MESH` frames a mesh so.
void frameCamera(Scene& scene, const Vec3& direction = {0, 0, 1});

// ---- images ------------------------------------------------------------------------------------

/// A rendered picture in memory: 8-bit RGBA pixels with row 0 at the top (as image files and
/// most windowing APIs), the depth buffer and, if asked for, the distance, normal, uv and
/// triangle id AOVs, in the same order.
class Image {
public:
    struct Pixel {
        std::uint8_t r = 0, g = 0, b = 0, a = 0;
        bool operator==(const Pixel&) const = default;
    };

    Image() = default;
    /// Takes a renderer's Framebuffer (rows bottom to top, as OpenGL's window) and flips it.
    explicit Image(Framebuffer framebuffer);

    int width() const { return fb_.width; }
    int height() const { return fb_.height; }
    bool empty() const { return fb_.width == 0 || fb_.height == 0; }

    /// Pixel (x, y), x to the right, y = 0 the top row. Throws std::out_of_range outside.
    Pixel pixel(int x, int y) const;
    /// width() * height() * 4 bytes R, G, B, A, row 0 (the top) first, no padding. Made from
    /// the framebuffer on the first call after a render (kept until the next render into this
    /// Image), so an Image that is only saved never holds a flipped copy. The first call must
    /// not race with another (as for any non-const use).
    const std::uint8_t* rgba() const;
    std::size_t rowBytes() const { return std::size_t(fb_.width) * 4; }

    /// Window depth at (x, y) (y = 0 the top row) in [0, 1] as OpenGL's depth buffer: 1 where
    /// nothing was drawn. Throws std::out_of_range outside.
    float depth(int x, int y) const;
    /// Whether the distance AOV was rendered (RenderSettings::wantDistance).
    bool hasDistance() const { return !fb_.distance.empty(); }
    /// Distance from the eye to the visible point (orthographic: from the pixel's point on the
    /// eye plane); +inf where nothing was drawn. Throws std::out_of_range outside, or without
    /// the distance AOV.
    float distance(int x, int y) const;
    /// Whether the normal, uv and triangle id AOVs were rendered (RenderSettings::wantNormal,
    /// wantUv, wantTriangleId). What each holds: prism/image/framebuffer.h.
    bool hasNormal() const { return !fb_.normal.empty(); }
    bool hasUv() const { return !fb_.uv.empty(); }
    bool hasTriangleId() const { return !fb_.triangleId.empty(); }
    /// The visible point's shading normal, world space, unit; (0, 0, 0) where nothing was drawn.
    /// Throws std::out_of_range outside, or without the normal AOV.
    Vec3 normal(int x, int y) const;
    /// Its texture coordinates (perspective-correct); NaN where there are none.
    /// Throws std::out_of_range outside, or without the uv AOV.
    Vec2 uv(int x, int y) const;
    /// The visible primitive's id (prism/scene/primitive_ids.h): -1 nothing, -2 a line.
    /// Throws std::out_of_range outside, or without the triangle id AOV.
    std::int32_t triangleId(int x, int y) const;

    /// Writes the colour as PNG or PPM, chosen by the extension, atomically. Throws prism::Error.
    void save(const std::string& path) const;
    /// Writes the depth buffer as a one-channel PFM (rows bottom to top, as the format says).
    void saveDepth(const std::string& path) const;
    /// Writes the distance AOV as PFM. Throws prism::Error if it was not rendered.
    void saveDistance(const std::string& path) const;
    /// Write the normal, uv and triangle id AOVs as .pfm (the values) or .png (for viewing), as
    /// writeNormalAov, writeUvAov and writeTriangleIdAov (image_io.h) describe. Throw
    /// prism::Error if the AOV was not rendered or the extension is neither.
    void saveNormal(const std::string& path) const;
    void saveUv(const std::string& path) const;
    void saveTriangleId(const std::string& path) const;

    /// The renderer's own output, rows bottom to top (OpenGL's order).
    const Framebuffer& framebuffer() const { return fb_; }

private:
    friend class Renderer;
    std::size_t fbIndex(int x, int y) const;  ///< (x, y top-down) -> Framebuffer index; range-checked

    Framebuffer fb_;
    mutable std::vector<std::uint8_t> rgba_;
    mutable bool rgbaStale_ = true;  ///< rgba_ is not yet made from fb_
};

// ---- rendering ---------------------------------------------------------------------------------

struct RendererOptions {
    int threads = 0;  ///< worker threads; 0: one per hardware thread
};

/// Renders scenes with a pool of worker threads created once and reused for every picture.
/// The pixels do not depend on the number of threads. One Renderer renders one picture at a
/// time; use one Renderer per thread to render several at once.
///
/// Repeated frames: render(..., Image& out) renders into `out`, reusing its framebuffer, depth
/// and AOV planes, and the Renderer keeps its own per-frame storage (vertex buffers, set-up
/// batches, tile scratch) and, for the ray caster, the scene's BVH while the scene's geometry
/// (mesh instances, model matrices, spheres, planes) is unchanged. A loop rendering the same
/// size into one Image allocates nothing after its first frame.
class Renderer {
public:
    explicit Renderer(const RendererOptions& options = {});
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;
    Renderer(Renderer&&) noexcept;
    Renderer& operator=(Renderer&&) noexcept;

    /// Renders `scene` with the rasterizer (RendererKind::Raster: OpenGL's fixed-function
    /// pipeline) or the ray caster (RendererKind::Raycast: settings.shadows, settings.bounces).
    /// settings.threads is ignored: the Renderer's threads are used. Throws prism::Error.
    Image render(const Scene& scene, const RenderSettings& settings = {}, RendererKind kind = RendererKind::Raster);
    /// Renders a loaded scene file with the settings and renderer it asks for.
    Image render(const SceneFile& file);
    /// The same into `out` (what the other overloads return), reusing its storage: same bytes.
    /// On an exception `out` holds no valid picture.
    void render(const Scene& scene, const RenderSettings& settings, RendererKind kind, Image& out);
    void render(const SceneFile& file, Image& out);

    /// Frees what the Renderer keeps for the next frame (vertex buffers, set-up batches, tile
    /// scratch, the ray caster's BVH); the next render builds it again, with the same bytes. For
    /// a process that renders one picture and then encodes it, so that the encoder's buffers do
    /// not sit on top of storage no frame will use.
    void releaseFrameStorage();

    int threads() const;
    /// The thread pool, for calling renderRaster / renderRaycast directly.
    ThreadPool& pool();

private:
    struct FrameState;
    std::unique_ptr<ThreadPool> pool_;
    std::unique_ptr<FrameState> state_;
};

}  // namespace prism
