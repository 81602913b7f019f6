// src/api/prism.cpp -- the one-header facade (include/prism/prism.h) over the scene model and
// the two renderers. Nothing here renders or parses by itself; it fills in the scene types and
// calls renderRaster / renderRaycast / loadSceneFile / loadMesh.
#include "prism/prism.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/shading/texture.h"
#include "prism/util/parallel.h"

#include <optional>
#include <utility>

#ifndef PRISM_VERSION_STRING
#define PRISM_VERSION_STRING "0.0.0"
#endif

namespace prism {

const char* version() { return PRISM_VERSION_STRING; }

// ---- scenes ------------------------------------------------------------------------------------

SceneFile loadScene(const std::string& path) {
    if (path.empty()) throw Error("loadScene: no file name (SceneRequest{} with no input is the demo scene)");
    SceneRequest request;
    request.input = path;
    return loadScene(request);
}

int addMaterial(Scene& scene, const Material& material) {
    scene.materials.push_back(material);
    return int(scene.materials.size()) - 1;
}

int addTexture(Scene& scene, const std::string& imagePath) {
    TextureMap map;
    map.texture = std::make_shared<const Texture>(Texture::load(imagePath));
    scene.textures.push_back(map);
    return int(scene.textures.size()) - 1;
}

MeshInstance& addMesh(Scene& scene, std::shared_ptr<const Mesh> mesh, const Mat4& model, int material) {
    if (!mesh) throw Error("addMesh: the mesh is null");
    MeshInstance inst;
    inst.mesh = std::move(mesh);
    inst.model = model;
    inst.material = material;
    scene.meshes.push_back(std::move(inst));
    return scene.meshes.back();
}

MeshInstance& addMesh(Scene& scene, Mesh mesh, const Mat4& model, int material) {
    return addMesh(scene, std::make_shared<const Mesh>(std::move(mesh)), model, material);
}

Sphere& addSphere(Scene& scene, const Vec3& center, float radius, int material) {
    if (!(radius > 0) || !std::isfinite(radius)) throw Error("addSphere: the radius must be > 0");
    Sphere s;
    s.center = center;
    s.radius = radius;
    s.material = material;
    scene.spheres.push_back(s);
    return scene.spheres.back();
}

Light pointLight(const Vec3& position, const Vec3& color, const Vec3& attenuation) {
    if (attenuation.x < 0 || attenuation.y < 0 || attenuation.z < 0 ||
        (attenuation.x == 0 && attenuation.y == 0 && attenuation.z == 0))
        throw Error("pointLight: attenuation (kc, kl, kq) must be >= 0 and not all 0");
    Light l;
    l.position = {position, 1};
    l.diffuse = l.specular = color;
    l.constantAttenuation = attenuation.x;
    l.linearAttenuation = attenuation.y;
    l.quadraticAttenuation = attenuation.z;
    return l;
}

Light directionalLight(const Vec3& direction, const Vec3& color) {
    if (!(length(direction) > 0)) throw Error("directionalLight: the direction must be non-zero");
    Light l;
    l.position = {-direction, 0};
    l.diffuse = l.specular = color;
    return l;
}

Light spotLight(const Vec3& position, const Vec3& direction, float cutoffDegrees, float exponent, const Vec3& color) {
    if (!(length(direction) > 0)) throw Error("spotLight: the direction must be non-zero");
    if (!(cutoffDegrees >= 0 && cutoffDegrees <= 90)) throw Error("spotLight: the cutoff must be in [0, 90] degrees");
    if (!(exponent >= 0 && exponent <= 128)) throw Error("spotLight: the exponent must be in [0, 128]");
    Light l = pointLight(position, color);
    l.spotDirection = direction;
    l.spotCutoff = cutoffDegrees;
    l.spotExponent = exponent;
    return l;
}

Aabb bounds(const Scene& scene) { return sceneBounds(scene); }

void frameCamera(Scene& scene, const Vec3& direction) {
    if (!(length(direction) > 0)) throw Error("frameCamera: the direction must be non-zero");
    frameBox(scene.camera, sceneBounds(scene), direction);
}

// ---- images ------------------------------------------------------------------------------------

Image::Image(Framebuffer framebuffer) : fb_(std::move(framebuffer)) {}

const std::uint8_t* Image::rgba() const {
    if (rgbaStale_) {
        // Rgba8 is R | G << 8 | B << 16 | A << 24: on a little-endian machine its bytes are
        // R, G, B, A already; each row is copied to its flipped place.
        rgba_.resize(std::size_t(fb_.width) * std::size_t(fb_.height) * 4);
        for (int y = 0; y < fb_.height; ++y) {
            const Rgba8* row = &fb_.color[fb_.index(0, fb_.height - 1 - y)];
            std::uint8_t* out = &rgba_[std::size_t(y) * rowBytes()];
            for (int x = 0; x < fb_.width; ++x)
                for (int c = 0; c < 4; ++c) out[std::size_t(x) * 4 + std::size_t(c)] = channel(row[x], c);
        }
        rgbaStale_ = false;
    }
    return rgba_.data();
}

std::size_t Image::fbIndex(int x, int y) const {
    if (x < 0 || y < 0 || x >= fb_.width || y >= fb_.height)
        throw std::out_of_range("prism::Image: pixel (" + std::to_string(x) + ", " + std::to_string(y) +
                                ") is outside the " + std::to_string(fb_.width) + " x " + std::to_string(fb_.height) +
                                " image");
    return fb_.index(x, fb_.height - 1 - y);
}

Image::Pixel Image::pixel(int x, int y) const {
    const Rgba8 c = fb_.color[fbIndex(x, y)];
    return {channel(c, 0), channel(c, 1), channel(c, 2), channel(c, 3)};
}

float Image::depth(int x, int y) const { return fb_.depth[fbIndex(x, y)]; }

float Image::distance(int x, int y) const {
    const std::size_t i = fbIndex(x, y);
    if (fb_.distance.empty())
        throw std::out_of_range("prism::Image: no distance AOV (set RenderSettings::wantDistance)");
    return fb_.distance[i];
}

Vec3 Image::normal(int x, int y) const {
    const std::size_t i = fbIndex(x, y);
    if (fb_.normal.empty()) throw std::out_of_range("prism::Image: no normal AOV (set RenderSettings::wantNormal)");
    return fb_.normal[i];
}

Vec2 Image::uv(int x, int y) const {
    const std::size_t i = fbIndex(x, y);
    if (fb_.uv.empty()) throw std::out_of_range("prism::Image: no uv AOV (set RenderSettings::wantUv)");
    return fb_.uv[i];
}

std::int32_t Image::triangleId(int x, int y) const {
    const std::size_t i = fbIndex(x, y);
    if (fb_.triangleId.empty())
        throw std::out_of_range("prism::Image: no triangle id AOV (set RenderSettings::wantTriangleId)");
    return fb_.triangleId[i];
}

void Image::save(const std::string& path) const {
    if (empty()) throw Error(path + ": the image is empty");
    writeImage(path, toImage(fb_));
}

void Image::saveDepth(const std::string& path) const {
    if (empty()) throw Error(path + ": the image is empty");
    writePfm(path, fb_.width, fb_.height, fb_.depth);
}

void Image::saveDistance(const std::string& path) const {
    if (fb_.distance.empty()) throw Error(path + ": no distance AOV was rendered (set RenderSettings::wantDistance)");
    writePfm(path, fb_.width, fb_.height, fb_.distance);
}

void Image::saveNormal(const std::string& path) const { writeNormalAov(path, fb_); }
void Image::saveUv(const std::string& path) const { writeUvAov(path, fb_); }
void Image::saveTriangleId(const std::string& path) const { writeTriangleIdAov(path, fb_); }

// ---- rendering ---------------------------------------------------------------------------------

/// What a Renderer keeps between frames: the rasterizer's storage and the ray caster's BVH with
/// the geometry it was built from (the scene's address and its mesh instances: meshes and model
/// matrices; the spheres and planes are read at render time).
struct Renderer::FrameState {
    raster::FrameStorage raster;
    std::optional<SceneAccel> accel;
    const Scene* accelScene = nullptr;
    /// Held, so that a mesh replaced in the scene cannot be freed and another made at its address.
    std::vector<std::pair<std::shared_ptr<const Mesh>, Mat4>> accelMeshes;

    const SceneAccel& accelFor(const Scene& scene, ThreadPool& pool, const BvhBuildOptions& options) {
        bool same = accel && accelScene == &scene && accelMeshes.size() == scene.meshes.size() &&
                    accel->bvh().simdPath() == resolveSimdPath(options.simd);
        for (std::size_t i = 0; same && i < scene.meshes.size(); ++i)
            same = accelMeshes[i].first == scene.meshes[i].mesh && accelMeshes[i].second == scene.meshes[i].model;
        if (!same) {
            accel.reset();
            accelMeshes.clear();
            accel.emplace(scene, pool, options);
            accelScene = &scene;
            for (const MeshInstance& m : scene.meshes) accelMeshes.emplace_back(m.mesh, m.model);
        }
        return *accel;
    }
};

Renderer::Renderer(const RendererOptions& options) {
    if (options.threads < 0) throw Error("Renderer: threads must be >= 0 (0: one per hardware thread)");
    pool_ = std::make_unique<ThreadPool>(options.threads);
    state_ = std::make_unique<FrameState>();
}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

void Renderer::releaseFrameStorage() { state_ = std::make_unique<FrameState>(); }

int Renderer::threads() const { return pool_ ? pool_->size() : 0; }

ThreadPool& Renderer::pool() {
    if (!pool_) throw std::logic_error("prism::Renderer: used after being moved from");
    return *pool_;
}

void Renderer::render(const Scene& scene, const RenderSettings& settings, RendererKind kind, Image& out) {
    ThreadPool& p = pool();
    // Validate the camera first, so a bad one is an Error before any work.
    (void)scene.camera.view();
    (void)scene.camera.projection(float(settings.width) / float(std::max(settings.height, 1)));
    out.rgbaStale_ = true;
    if (kind == RendererKind::Raycast) renderRaycastInto(state_->accelFor(scene, p, bvhOptionsFor(settings)), settings, p, out.fb_);
    else raster::renderRasterInto(scene, settings, p, out.fb_, &state_->raster);
}

void Renderer::render(const SceneFile& file, Image& out) { render(file.scene, file.settings, file.renderer, out); }

Image Renderer::render(const Scene& scene, const RenderSettings& settings, RendererKind kind) {
    Image image;
    render(scene, settings, kind, image);
    return image;
}

Image Renderer::render(const SceneFile& file) { return render(file.scene, file.settings, file.renderer); }

}  // namespace prism
