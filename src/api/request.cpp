// src/api/request.cpp -- loadScene(SceneRequest) and the output files of a render
// (prism/api/request.h): what `prism render` and the other shells do around a renderer.
#include "prism/api/request.h"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>

#include "prism/distributed/share.h"
#include "prism/geometry/normals.h"
#include "prism/image/image_io.h"
#include "prism/image/viewable.h"
#include "prism/raster/views.h"
#include "prism/scene/demo.h"
#include "prism/scene/framing.h"
#include "prism/scene/import_range.h"
#include "prism/scene/import.h"
#include "prism/scene/primitive_ids.h"
#include "prism/shading/texture.h"
#include "prism/util/error.h"
#include "prism/util/path.h"
#include "prism/util/temp_files.h"

namespace prism {

namespace {

/// The texture request: generated coordinates, the one texture on every material (else the
/// meshes' own textures), then the sampler and environment on every texture.
void applyTextures(const TextureRequest& t, const SceneLimits& limits, Scene& scene, std::vector<std::string>& warnings,
                   TextureBudget& budget) {
    if (t.uv) applyUvMapping(scene, *t.uv);
    const std::optional<ColorSpace> space = t.space;
    if (t.texture) {
        TextureSource src;
        if (isProceduralTextureName(*t.texture)) src.procedural = *t.texture;
        else src.file = *t.texture;
        src.space = space.value_or(ColorSpace::Linear);
        src.maxSize = limits.maxTextureSize;
        src.budget = &budget;
        TextureMap map;
        map.texture = std::make_shared<const Texture>(makeTexture(src));
        textureEveryMaterial(scene, map);
    } else {
        loadMeshTextures(scene, Sampler{}, TexEnv::Modulate, space, &warnings, limits.maxTextureSize, &budget);
    }
    for (TextureMap& map : scene.textures) {
        Sampler& s = map.sampler;
        if (t.wrapS) s.wrapS = *t.wrapS;
        if (t.wrapT) s.wrapT = *t.wrapT;
        if (t.border) s.borderColor = *t.border;
        if (t.magFilter) s.magFilter = *t.magFilter;
        if (t.minFilter) s.minFilter = *t.minFilter;
        if (t.anisotropy) s.maxAnisotropy = *t.anisotropy;
        if (t.texEnv) map.env = *t.texEnv;
    }
}

/// The request's material in place of every material, the meshes' own included.
void replaceMaterials(Scene& scene, const Material& material) {
    scene.materials = {material};
    for (auto& sp : scene.spheres) sp.material = 0;
    for (auto& pl : scene.planes) pl.material = 0;
    for (auto& inst : scene.meshes) {
        inst.material = 0;
        if (!inst.mesh->materials.empty()) {
            auto plain = std::make_shared<Mesh>(*inst.mesh);
            plain->materials.clear();
            plain->materialIds.clear();
            plain->textureFiles.clear();
            inst.mesh = plain;
        }
    }
}

/// Moves the meshes' and spheres' bounding box to the origin, its largest extent scaled to 2.
void fitScene(Scene& scene) {
    const Mat4 fit = fitTransform(meshAndSphereBounds(scene));
    for (auto& inst : scene.meshes) inst.model = fit * inst.model;
    const float s = fit(0, 0);
    for (auto& sp : scene.spheres) {
        sp.center = transformPoint(fit, sp.center);
        sp.radius *= s;
    }
}

/// The share of `file`'s scene that process share.rank of share.processes draws (sort-last):
/// the meshes left unread (SceneFile::rangeMeshes) read by ranges for their part of it, the
/// others cut (distributed::shareScene). The analytic objects and lines stay in every share's
/// scene; SceneFile::share says whose they are.
void cutToShare(SceneFile& file, const SceneRequest::ShareOf& share, const SceneLimits& limits) {
    Scene& scene = file.scene;
    std::vector<std::size_t> counts = distributed::meshTriangleCounts(scene);
    std::vector<const SceneFile::RangeMesh*> unread(scene.meshes.size(), nullptr);
    for (const SceneFile::RangeMesh& m : file.rangeMeshes) {
        counts[m.instance] = m.triangles;
        unread[m.instance] = &m;
    }
    const distributed::Share mine =
        distributed::splitShares(counts, share.processes, distributed::kMinSplitTriangles)[std::size_t(share.rank)];
    distributed::Share kept = mine;
    kept.analytic = true;
    bool ranges = false;
    scene = distributed::shareScene(scene, kept, counts, [&](std::size_t i, std::size_t b, std::size_t e, MeshInstance& part) {
        const SceneFile::RangeMesh& m = *unread[i];
        ImportOptions opt;
        opt.maxTriangles = limits.maxTriangles;
        opt.allowOutsidePaths = limits.allowOutsidePaths;
        opt.weighting = m.weighting;
        opt.warnings = &file.warnings;
        MeshFileRange r = loadMeshRange(m.path, b, e, opt);
        if (m.fit) part.model = part.model * fitTransform(r.fileBounds);  // as the scene file fits a whole mesh
        part.mesh = std::make_shared<const Mesh>(std::move(r.mesh));
        ranges = true;
    });
    file.rangeMeshes.clear();
    file.share = SceneFile::ShareLoaded{ranges, mine.analytic};
}

/// Width x height x samples against the limit, before any framebuffer is allocated.
void checkPixels(const RenderSettings& s, std::size_t maxPixels) {
    const std::size_t n = std::size_t(s.width) * std::size_t(s.height) * std::size_t(std::max(s.samples, 1));
    if (n > maxPixels)
        throw Error(std::to_string(s.width) + " x " + std::to_string(s.height) + " pixels x " +
                    std::to_string(s.samples) + " samples = " + std::to_string(n) + " is over the limit of " +
                    std::to_string(maxPixels) + " (--max-pixels raises it)");
}

}  // namespace

SceneFile loadScene(const SceneRequest& rq, LoadTimes* times) {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    auto read = start;  // when the file has been parsed
    SceneFile file;
    ImportedScene imported;  // a glTF file's cameras and lights
    TextureBudget textures;  // every texture of the render: the scene file's, the mesh's, the request's
    textures.maxBytes = rq.limits.maxTextureBytes;
    std::optional<Aabb> wholeBounds;  // of the whole mesh file, when only a range of it is read
    const bool meshInput = !rq.input.empty() && !isSceneFile(rq.input);
    if (rq.triangles && !meshInput) throw UsageError("only a mesh file is read by triangle ranges");
    if (rq.triangles && rq.share) throw UsageError("give a share or a triangle range, not both");
    if (rq.share && !(rq.share->processes >= 1 && rq.share->rank >= 0 && rq.share->rank < rq.share->processes))
        throw UsageError("a share's rank must lie in 0 .. processes - 1");
    // The triangles of a mesh file input to read: the request's, or its share's where the file
    // can be read by ranges.
    std::optional<SceneRequest::TriangleRange> range = rq.triangles;
    if (rq.share && meshInput)
        if (const std::optional<std::size_t> n = rangeReadableTriangles(rq.input)) {
            const std::vector<std::size_t> counts{*n};
            const distributed::Share mine =
                distributed::splitShares(counts, rq.share->processes, distributed::kMinSplitTriangles)[std::size_t(rq.share->rank)];
            range = SceneRequest::TriangleRange{mine.begin, mine.end};
        }
    if (rq.input.empty()) file = demoSceneFile();
    else if (!meshInput) {
        SceneLimits limits = rq.limits;
        // A share's mesh files are read when the share is known, below; --fit and generated
        // texture coordinates need whole meshes.
        limits.rangeMeshes = rq.share && !rq.fit && !rq.textures.uv;
        file = loadSceneFile(rq.input, limits);
    }
    else {
        ImportOptions importOptions;
        importOptions.scene = &imported;
        importOptions.maxTriangles = rq.limits.maxTriangles;
        importOptions.warnings = &file.warnings;
        importOptions.readFiles = &file.inputFiles;
        importOptions.allowOutsidePaths = rq.limits.allowOutsidePaths;
        importOptions.textureBudget = &textures;
        importOptions.maxTextureSize = rq.limits.maxTextureSize;
        MeshInstance inst;
        std::shared_ptr<Mesh> mesh;
        if (range) {
            MeshFileRange part = loadMeshRange(rq.input, range->begin, range->end, importOptions);
            wholeBounds = part.fileBounds;
            inst.firstId = std::int64_t(range->begin);
            mesh = std::make_shared<Mesh>(std::move(part.mesh));
        } else {
            mesh = std::make_shared<Mesh>(loadMesh(rq.input, importOptions));
        }
        read = Clock::now();
        if (mesh->normals.empty()) computeVertexNormals(*mesh);
        inst.mesh = std::move(mesh);
        inst.fromFile = true;
        file.scene.meshes.push_back(std::move(inst));
    }
    if (!meshInput) read = Clock::now();
    Scene& scene = file.scene;
    if (rq.fit && wholeBounds) {
        // The whole file's bounds, fitted as fitScene fits the scene's (a scale and a translation
        // move each bound to the transformed bound).
        const Mat4 fit = fitTransform(*wholeBounds);
        for (auto& inst : scene.meshes) inst.model = fit * inst.model;
        Aabb moved;
        for (int k = 0; k < 8; ++k)
            moved.extend(transformPoint(fit, Vec3(k & 1 ? wholeBounds->hi.x : wholeBounds->lo.x,
                                                  k & 2 ? wholeBounds->hi.y : wholeBounds->lo.y,
                                                  k & 4 ? wholeBounds->hi.z : wholeBounds->lo.z)));
        wholeBounds = moved;
    } else if (rq.fit) {
        fitScene(scene);
    }
    Camera& cam = scene.camera;
    if (meshInput) {
        // A mesh file has no camera: frame its bounding box, unless the request places the camera.
        const Aabb box = wholeBounds ? *wholeBounds : meshAndSphereBounds(scene);
        if (rq.fovy) cam.fovy = *rq.fovy;
        frameBox(cam, box, {0, 0, 1}, rq.eye);
        if (rq.target) cam.target = *rq.target;
        if (!imported.cameras.empty() && !rq.eye && !rq.target)
            applyImportedCamera(cam, imported.cameras.front(), box, rq.nearPlane);
    }
    if (rq.gaze && rq.target) throw UsageError("give --target or --gaze, not both");
    // The request's camera changes, on the scene's camera and on each of a camera list's.
    auto adjust = [&](Camera& c) {
        if (!meshInput) {
            if (rq.eye) c.eye = *rq.eye;
            if (rq.target) c.target = *rq.target;
        }
        if (rq.nearPlane) c.near = *rq.nearPlane;
        if (rq.farPlane) c.far = *rq.farPlane;
        if (rq.gaze) c.target = c.eye + *rq.gaze;
        if (rq.up) c.up = *rq.up;
        if (rq.fovy) c.fovy = *rq.fovy;
        if (rq.ortho) c.orthoHalfHeight = *rq.ortho;
    };
    adjust(cam);
    for (Camera& c : file.cameras) adjust(c);
    if (!rq.lights.empty()) scene.lights = rq.lights;
    else if (!imported.lights.empty()) scene.lights = importedLights(imported.lights);
    else if (scene.lights.empty() && !file.hasLights) scene.lights.push_back(defaultLight(cam));
    if (rq.ambient) scene.lightModel.ambient = *rq.ambient;
    if (rq.twoSided) scene.lightModel.twoSided = true;
    if (rq.background) scene.background = *rq.background;
    if (rq.fog) scene.fog.mode = *rq.fog;
    if (rq.fogColor) scene.fog.color = *rq.fogColor;
    if (rq.fogStart) scene.fog.start = *rq.fogStart;
    if (rq.fogEnd) scene.fog.end = *rq.fogEnd;
    if (rq.fogDensity) scene.fog.density = *rq.fogDensity;
    try {
        checkFog(scene.fog);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
    if (rq.material) replaceMaterials(scene, *rq.material);
    textures.used += file.textureBytes;  // one budget for the scene file's textures and the request's
    applyTextures(rq.textures, rq.limits, scene, file.warnings, textures);
    // The texture images read: the request's, and the meshes' own (map_Kd, glTF images).
    if (rq.textures.texture && !isProceduralTextureName(*rq.textures.texture)) file.inputFiles.push_back(*rq.textures.texture);
    for (const MeshInstance& inst : scene.meshes)
        if (inst.mesh)
            for (const std::string& t : inst.mesh->textureFiles)
                if (!t.empty()) file.inputFiles.push_back(t);
    // Settings: the file's, then those the request sets.
    RenderSettings& s = file.settings;
    if (rq.width) s.width = *rq.width;
    if (rq.height) s.height = *rq.height;
    if (!rq.width && !rq.height && !file.hasResolution && meshInput) {
        s.width = 800;
        s.height = 600;
    }
    if (rq.shade) s.shade = *rq.shade;
    if (rq.cull) s.cull = *rq.cull;
    if (rq.wireframe) s.wireframe = true;
    if (rq.samples) s.samples = *rq.samples;
    if (rq.shadows) s.shadows = true;
    if (rq.shadowFilter) s.shadowMap.filter = *rq.shadowFilter;
    if (rq.shadowPcfSize) s.shadowMap.pcfSize = *rq.shadowPcfSize;
    if (rq.shadowResolution) s.shadowMap.resolution = *rq.shadowResolution;
    if (rq.shadowBias) s.shadowMap.bias = *rq.shadowBias;
    if (rq.shadowSlopeBias) s.shadowMap.slopeBias = *rq.shadowSlopeBias;
    checkShadowMapSettings(s.shadowMap);
    if (rq.bounces) s.bounces = *rq.bounces;
    if (rq.transparency) s.transparency = *rq.transparency;
    if (rq.renderer) file.renderer = *rq.renderer;
    s.threads = rq.threads;
    // Validate the cameras now, so a bad one is reported before any work.
    auto check = [&](const Camera& c, const std::string& which) {
        try {
            if (!(c.near < c.far))
                throw Error("the near plane (" + std::to_string(c.near) + ") must be closer than the far plane (" +
                            std::to_string(c.far) + ")");
            (void)c.view();
            (void)c.projection(float(s.width) / float(s.height));
        } catch (const Error& e) {
            if (which.empty()) throw;
            throw Error(which + ": " + e.what());
        }
    };
    check(cam, "");
    for (std::size_t i = 0; i < file.cameras.size(); ++i)
        check(file.cameras[i], rq.input + ": /cameras/" + std::to_string(i));
    checkPixels(s, rq.maxPixels);
    if (rq.share) {
        if (meshInput && range) file.share = SceneFile::ShareLoaded{true, true};  // read as its share
        else cutToShare(file, *rq.share, rq.limits);
    }
    if (s.bounces > rq.limits.maxDepth)
        throw Error("the scene asks for " + std::to_string(s.bounces) + " bounces, over --max-depth " +
                    std::to_string(rq.limits.maxDepth));
    if (times) {
        times->readMs = std::chrono::duration<double, std::milli>(read - start).count();
        times->prepareMs = std::chrono::duration<double, std::milli>(Clock::now() - read).count();
    }
    return file;
}

// ---- outputs -----------------------------------------------------------------------------------

namespace {

struct NamedOutput {
    const char* flag;  ///< the CLI's name for it, for messages
    std::string path;
    std::vector<const char*> extensions;
};

std::vector<NamedOutput> namedOutputs(const OutputFiles& o) {
    std::vector<NamedOutput> outs{{"--output", o.color, {".png", ".ppm"}}};
    if (o.depth) outs.push_back({"--depth-out", *o.depth, {".pfm", ".png"}});
    if (o.distance) outs.push_back({"--distance-out", *o.distance, {".pfm", ".png"}});
    if (o.normal) outs.push_back({"--normal-out", *o.normal, {".pfm", ".png"}});
    if (o.uv) outs.push_back({"--uv-out", *o.uv, {".pfm", ".png"}});
    if (o.id) outs.push_back({"--id-out", *o.id, {".pfm", ".png"}});
    if (o.overdraw) outs.push_back({"--overdraw-out", *o.overdraw, {".png"}});
    if (o.clip) outs.push_back({"--clip-out", *o.clip, {".png"}});
    if (o.clipped) outs.push_back({"--clipped-out", *o.clipped, {".png"}});
    return outs;
}

}  // namespace

void checkOutputFiles(const OutputFiles& outputs, const std::string& input) {
    namespace fs = std::filesystem;
    if (outputs.pngLevel < 0 || outputs.pngLevel > kMaxPngLevel)
        throw UsageError("--png-level: " + std::to_string(outputs.pngLevel) + " is outside 0.." + std::to_string(kMaxPngLevel));
    const std::vector<NamedOutput> outs = namedOutputs(outputs);
    std::error_code ec;
    if (!input.empty())
        for (const NamedOutput& out : outs)
            if (fs::exists(out.path, ec) && fs::equivalent(input, out.path, ec))
                throw UsageError("the output '" + out.path + "' is the input file; refusing to overwrite it");
    for (const NamedOutput& out : outs) {
        const std::string ext = lowerExtension(out.path);
        bool ok = false;
        std::string names;
        for (const char* e : out.extensions) {
            ok = ok || ext == e;
            names += std::string(names.empty() ? "" : " or ") + e;
        }
        if (!ok) throw UsageError(std::string(out.flag) + ": '" + out.path + "' must end in " + names);
        const auto dir = fs::path(out.path).parent_path();
        if (!dir.empty() && !fs::is_directory(dir, ec))
            throw Error(out.path + ": the folder '" + dir.string() + "' does not exist");
        if (fs::exists(out.path, ec) && !fs::is_regular_file(out.path, ec))
            throw Error(out.path + ": exists and is not a regular file; prism replaces only regular files");
    }
    // Two outputs naming the same file would overwrite each other.
    for (std::size_t i = 0; i < outs.size(); ++i)
        for (std::size_t j = i + 1; j < outs.size(); ++j)
            if (fs::path(outs[i].path).lexically_normal() == fs::path(outs[j].path).lexically_normal())
                throw UsageError(std::string(outs[i].flag) + " and " + outs[j].flag + " both write '" + outs[i].path + "'");
}

void checkOutputsAgainstInputs(const OutputFiles& outputs, const std::vector<std::string>& inputs, int frames) {
    // A file is its device and inode: a hard link, a symbolic link or another spelling of a path
    // names the same file. Outputs that do not exist yet cannot be any input.
    struct Id {
        dev_t dev;
        ino_t ino;
        bool operator==(const Id&) const = default;
    };
    auto idOf = [](const std::string& path) -> std::optional<Id> {
        struct stat st {};
        if (::stat(path.c_str(), &st) != 0) return std::nullopt;
        return Id{st.st_dev, st.st_ino};
    };
    std::vector<std::pair<Id, std::string>> read;
    for (const std::string& in : inputs)
        if (const auto id = idOf(in)) read.emplace_back(*id, in);
    const std::vector<NamedOutput> outs = namedOutputs(outputs);
    std::vector<std::pair<Id, std::string>> written;  // (the outputs that exist already)
    for (int frame = frames > 0 ? 0 : -1; frame < std::max(frames, 0); ++frame)
        for (const NamedOutput& out : outs) {
            const std::string path = frame < 0 ? out.path : numberedPath(out.path, frame);
            const auto id = idOf(path);
            if (!id) continue;
            for (const auto& [inId, in] : read)
                if (*id == inId)
                    throw UsageError(std::string(out.flag) + ": '" + path + "' is '" + in +
                                     "', a file this render reads; refusing to overwrite it");
            for (const auto& [outId, other] : written)
                if (*id == outId)
                    throw UsageError(std::string(out.flag) + ": '" + path + "' is the same file as the output '" + other +
                                     "'; they would overwrite each other");
            written.emplace_back(*id, path);
        }
}

void requestOutputs(const OutputFiles& outputs, const Scene& scene, RenderSettings& settings) {
    settings.wantDistance = outputs.distance.has_value();
    settings.wantNormal = outputs.normal.has_value();
    settings.wantUv = outputs.uv.has_value();
    settings.wantTriangleId = outputs.id.has_value();
    if (outputs.id && lowerExtension(*outputs.id) == ".pfm") {
        // Refused before rendering: a float holds every id below 2^24 only.
        const std::int64_t ids = primitiveIds(scene).count;
        if (ids > Framebuffer::kAovMaxExactId)
            throw Error(*outputs.id + ": the scene has " + std::to_string(ids) + " primitives, over the 2^24 = " +
                        "16777216 ids a PFM's floats hold exactly; write --id-out as .png");
    }
}

std::vector<std::string> outputPaths(const OutputFiles& outputs, int frame) {
    std::vector<std::string> paths;
    for (const NamedOutput& out : namedOutputs(outputs)) paths.push_back(frame < 0 ? out.path : numberedPath(out.path, frame));
    return paths;
}

namespace {

/// Every output of writeOutputs but the colour file.
template <typename Name>
void writeOtherOutputs(const Framebuffer& fb, const OutputFiles& o, const OutputContext& ctx, const Name& name) {
    auto isPfm = [](const std::string& path) { return lowerExtension(path) == ".pfm"; };
    const int level = o.pngLevel;
    if (o.depth) {
        if (isPfm(*o.depth)) writePfm(name(*o.depth), fb.width, fb.height, fb.depth);
        else {
            const Camera& cam = ctx.scene->camera;
            writeImage(name(*o.depth), viewableDepth(fb, cam.near, cam.far, cam.orthographic()), level);
        }
    }
    if (o.distance) {
        if (isPfm(*o.distance)) writePfm(name(*o.distance), fb.width, fb.height, fb.distance);
        else writeImage(name(*o.distance), viewableDistance(fb), level);
    }
    if (o.overdraw)
        writeImage(name(*o.overdraw), heatMap(overdrawCounts(*ctx.scene, *ctx.settings, *ctx.pool), fb.width, fb.height), level);
    if (o.clip) writeImage(name(*o.clip), clipSpacePicture(*ctx.scene, *ctx.settings, false), level);
    if (o.clipped) writeImage(name(*o.clipped), clipSpacePicture(*ctx.scene, *ctx.settings, true), level);
    if (o.normal) writeNormalAov(name(*o.normal), fb, level);
    if (o.uv) writeUvAov(name(*o.uv), fb, level);
    if (o.id) writeTriangleIdAov(name(*o.id), fb, level);
}

}  // namespace

void writeOutputs(const Framebuffer& fb, const OutputFiles& o, const OutputContext& ctx, int frame) {
    auto isPfm = [](const std::string& path) { return lowerExtension(path) == ".pfm"; };
    if (o.depth && !isPfm(*o.depth) && !ctx.scene) throw Error("writeOutputs: the viewable depth needs the scene's camera");
    if ((o.overdraw || o.clip || o.clipped) && !(ctx.scene && ctx.settings && ctx.pool))
        throw Error("writeOutputs: the pipeline pictures need the scene, settings and pool");
    // All or none: every file is written beside its target first (StagedFiles), and the targets
    // are replaced only when every one has been written (a full disk at the depth file leaves the
    // colour file as it was). The writers name the file they write, the temporary one: errors
    // name the target instead.
    StagedFiles files;
    auto name = [&](const std::string& path) { return files.stage(frame < 0 ? path : numberedPath(path, frame)); };
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::milli>(b - a).count(); };
    try {
        const auto t0 = Clock::now();
        // The colour file: encoded from the framebuffer in place, or from a copy for the sRGB curve.
        const std::string colorPath = frame < 0 ? o.color : numberedPath(o.color, frame);
        std::string bytes;
        if (o.srgb) {
            Image8 img = toImage(fb);
            encodeSrgb(img);
            bytes = encodeImage(colorPath, view(img), o.pngLevel, ctx.pool);
        } else {
            bytes = encodeImage(colorPath, colorView(fb), o.pngLevel, ctx.pool);
        }
        const auto t1 = Clock::now();
        writeFileAtomic(name(o.color), bytes);
        const auto t2 = Clock::now();
        writeOtherOutputs(fb, o, ctx, name);
        const auto t3 = Clock::now();
        files.commit();
        if (ctx.times) {
            ctx.times->encodeMs += ms(t0, t1);
            ctx.times->writeMs += ms(t1, t2) + ms(t3, Clock::now());
            ctx.times->otherOutputsMs += ms(t2, t3);
        }
    } catch (const Error& e) {
        throw Error(files.namingTargets(e.what()));
    }
}

}  // namespace prism
