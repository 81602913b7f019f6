// Textures on a scene: sources, parameter names, generated coordinates, mesh textures (see
// texturing.h).
#include "prism/scene/texturing.h"

#include <filesystem>
#include <map>
#include <set>
#include <tuple>
#include <utility>

#include "prism/geometry/primitives.h"
#include "prism/geometry/tangents.h"
#include "prism/shading/texcoords.h"
#include "prism/util/error.h"

namespace prism {

namespace {

template <typename E>
struct Named {
    const char* name;
    E value;
};

template <typename E, std::size_t N>
std::optional<E> lookup(const Named<E> (&table)[N], std::string_view name) {
    for (const auto& e : table)
        if (name == e.name) return e.value;
    return std::nullopt;
}

constexpr Named<Wrap> kWraps[] = {
    {"repeat", Wrap::Repeat}, {"clamp", Wrap::ClampToEdge}, {"mirror", Wrap::MirroredRepeat}, {"border", Wrap::ClampToBorder}};
constexpr Named<Filter> kFilters[] = {
    {"nearest", Filter::Nearest},
    {"linear", Filter::Linear},
    {"nearest_mipmap_nearest", Filter::NearestMipmapNearest},
    {"linear_mipmap_nearest", Filter::LinearMipmapNearest},
    {"nearest_mipmap_linear", Filter::NearestMipmapLinear},
    {"linear_mipmap_linear", Filter::LinearMipmapLinear},
    {"mipmap", Filter::LinearMipmapLinear},
};
constexpr Named<TexEnv> kEnvs[] = {
    {"modulate", TexEnv::Modulate}, {"replace", TexEnv::Replace}, {"decal", TexEnv::Decal},
    {"blend", TexEnv::Blend},       {"add", TexEnv::Add}};
constexpr Named<UvMapping> kMappings[] = {
    {"mesh", UvMapping::Mesh}, {"sphere", UvMapping::Sphere}, {"cylinder", UvMapping::Cylinder},
    {"sphere-course", UvMapping::SphereCourse}};

/// A private copy of an instance's mesh, made once per shared mesh (`copies` remembers them).
Mesh& ownMesh(MeshInstance& inst, std::map<const Mesh*, std::shared_ptr<Mesh>>& copies) {
    auto it = copies.find(inst.mesh.get());
    if (it == copies.end()) it = copies.emplace(inst.mesh.get(), std::make_shared<Mesh>(*inst.mesh)).first;
    inst.mesh = it->second;
    return *it->second;
}

}  // namespace

bool isProceduralTextureName(std::string_view name) { return name == "checker" || name == "grid" || name == "uvtest"; }

Texture makeTexture(const TextureSource& src) {
    if (!src.file.empty()) {
        std::error_code ec;
        if (!std::filesystem::exists(src.file, ec)) throw Error(src.file + ": no such texture file");
        Texture t = Texture::load(src.file, src.space, src.maxSize, src.budget);  // names the file on any failure
        if (t.width() <= 0 || t.height() <= 0) throw Error(src.file + ": the texture image has zero size");
        return t;
    }
    if (src.size < 1 || src.size > 8192)
        throw Error("procedural texture '" + src.procedural + "': size " + std::to_string(src.size) +
                    " is outside 1..8192");
    if (src.cells < 1 || src.cells > src.size)
        throw Error("procedural texture '" + src.procedural + "': cells " + std::to_string(src.cells) +
                    " is outside 1.." + std::to_string(src.size));
    if (src.budget) src.budget->charge("procedural texture '" + src.procedural + "'", src.size, src.size);
    if (src.procedural == "checker")
        return checkerTexture(src.size, src.size, src.cells, src.cells, src.color0.value_or(Vec4{1, 1, 1, 1}),
                              src.color1.value_or(Vec4{0, 0, 0, 1}));
    if (src.procedural == "grid") {
        Texture t = gridTexture(src.size, src.size, src.cells, src.cells, std::max(1, src.size / (src.cells * 16)),
                                src.color0.value_or(Vec4{1, 1, 1, 1}), src.color1.value_or(Vec4{0.1f, 0.1f, 0.1f, 1}));
        return t;
    }
    if (src.procedural == "uvtest") return uvTestTexture(src.size, src.cells);
    throw Error("'" + src.procedural + "' is not a procedural texture (checker, grid, uvtest)");
}

std::optional<Wrap> wrapFromName(std::string_view name) { return lookup(kWraps, name); }
std::optional<Filter> filterFromName(std::string_view name) { return lookup(kFilters, name); }
std::optional<TexEnv> texEnvFromName(std::string_view name) { return lookup(kEnvs, name); }
std::optional<UvMapping> uvMappingFromName(std::string_view name) { return lookup(kMappings, name); }

bool applyFilterPreset(std::string_view name, Sampler& s) {
    if (name == "nearest") s.magFilter = s.minFilter = Filter::Nearest;
    else if (name == "linear") s.magFilter = s.minFilter = Filter::Linear;
    else if (name == "mipmap") {
        s.magFilter = Filter::Linear;
        s.minFilter = Filter::LinearMipmapLinear;
    } else {
        return false;
    }
    return true;
}

const char* wrapNames() { return "repeat, clamp, mirror, border"; }
const char* filterNames() {
    return "nearest, linear, nearest_mipmap_nearest, linear_mipmap_nearest, nearest_mipmap_linear, "
           "linear_mipmap_linear (mipmap)";
}
const char* filterPresetNames() { return "nearest, linear, mipmap"; }
const char* texEnvNames() { return "modulate, replace, decal, blend, add"; }

void applyUvMapping(Mesh& mesh, UvMapping mapping) {
    if (mapping == UvMapping::Mesh || mesh.positions.empty()) return;
    const Aabb box = mesh.bounds();
    UvFrame frame;
    frame.center = box.center();
    if (mapping == UvMapping::Sphere) {
        generateSphericalUVs(mesh, frame);
    } else if (mapping == UvMapping::SphereCourse) {
        generateSphericalUVs(mesh, courseSphereFrame(frame.center));
    } else {
        frame.center.y = box.lo.y;
        generateCylindricalUVs(mesh, frame, 0.0f);  // t spans the mesh's height
    }
}

void applyUvMapping(Scene& scene, UvMapping mapping) {
    if (mapping == UvMapping::Mesh) return;
    std::map<const Mesh*, std::shared_ptr<Mesh>> copies;
    for (MeshInstance& inst : scene.meshes) {
        if (!inst.mesh) continue;
        const bool fresh = !copies.count(inst.mesh.get());
        Mesh& m = ownMesh(inst, copies);
        if (fresh) applyUvMapping(m, mapping);
    }
    // Analytic spheres carry prism's spherical mapping (the ray caster's sphericalUV); any other
    // mapping turns them into meshes that carry it.
    if (mapping == UvMapping::Sphere) return;
    for (const Sphere& s : scene.spheres) {
        MeshInstance inst;
        Mesh m = uvSphere(1.0f, s.slices, s.stacks);
        applyUvMapping(m, mapping);
        inst.mesh = std::make_shared<Mesh>(std::move(m));
        inst.model = translate(s.center) * scale(Vec3(s.radius));
        inst.material = s.material;
        inst.shade = s.shade;
        scene.meshes.push_back(std::move(inst));
    }
    scene.spheres.clear();
}

void loadMeshTextures(Scene& scene, const Sampler& sampler, TexEnv env, std::optional<ColorSpace> spaceOverride,
                      std::vector<std::string>* warnings, int maxTextureSize, TextureBudget* budget) {
    std::set<std::string> missing;
    // One Texture per image (a file, or an embedded image by address), one TextureMap per image
    // and sampler: a file mapped with two glTF samplers shares its mip chain.
    std::map<std::pair<std::string, ColorSpace>, std::shared_ptr<const Texture>> images;
    std::map<std::pair<const Image8*, ColorSpace>, std::shared_ptr<const Texture>> embedded;
    struct MapKey {
        const Texture* texture;
        Wrap s, t;
        Filter mag, min;
        bool operator<(const MapKey& o) const {
            return std::tie(texture, s, t, mag, min) < std::tie(o.texture, o.s, o.t, o.mag, o.min);
        }
    };
    std::map<MapKey, int> maps;
    // The scene texture of one image of a mesh file, or -1 when its file does not exist.
    auto textureOf = [&](const std::string& file, const MeshTexture& info, ColorSpace space) -> int {
        std::shared_ptr<const Texture> texture;
        if (info.image) {
            if (info.image->width > maxTextureSize || info.image->height > maxTextureSize)
                throw Error(file + ": the image is " + std::to_string(info.image->width) + " x " +
                            std::to_string(info.image->height) + " pixels, over the limit of " +
                            std::to_string(maxTextureSize) +
                            " per side (the texture size limit; prism render --max-texture-size raises it)");
            auto it = embedded.find({info.image.get(), space});
            if (it == embedded.end()) {
                Texture t = Texture::fromImage(*info.image, space);
                t.name = file;
                it = embedded.emplace(std::pair{info.image.get(), space}, std::make_shared<const Texture>(std::move(t))).first;
            }
            texture = it->second;
        } else {
            std::error_code ec;
            if (!std::filesystem::exists(file, ec)) {
                if (missing.insert(file).second && warnings)
                    warnings->push_back(file + ": texture file not found; its material is drawn without it");
                return -1;
            }
            auto it = images.find({file, space});
            if (it == images.end()) {
                TextureSource src;
                src.file = file;
                src.space = space;
                src.maxSize = maxTextureSize;
                src.budget = budget;
                it = images.emplace(std::pair{file, space}, std::make_shared<const Texture>(makeTexture(src))).first;
            }
            texture = it->second;
        }
        const Sampler s = info.applyTo(sampler);
        const MapKey key{texture.get(), s.wrapS, s.wrapT, s.magFilter, s.minFilter};
        auto it = maps.find(key);
        if (it == maps.end()) {
            TextureMap map;
            map.texture = texture;
            map.sampler = s;
            map.env = env;
            scene.textures.push_back(std::move(map));
            it = maps.emplace(key, int(scene.textures.size()) - 1).first;
        }
        return it->second;
    };
    // A colour image (base colour, emission): the override, else the file's space, else linear.
    auto colorSpaceOf = [&](const MeshTexture& info, ColorSpace fallback) {
        return spaceOverride.value_or(info.space.value_or(fallback));
    };
    std::map<const Mesh*, std::shared_ptr<Mesh>> copies;
    for (MeshInstance& inst : scene.meshes) {
        if (!inst.mesh || (inst.mesh->textureFiles.empty() && inst.mesh->materialMaps.empty())) continue;
        bool wants = false;
        for (std::size_t k = 0; k < inst.mesh->materials.size(); ++k) {
            const Material& mat = inst.mesh->materials[k];
            if (k < inst.mesh->textureFiles.size()) wants |= !inst.mesh->textureFiles[k].empty() && mat.texture < 0;
            if (k < inst.mesh->materialMaps.size()) {
                const MeshMaterialMaps& mm = inst.mesh->materialMaps[k];
                wants |= (!mm.normal.empty() && mat.normalTexture < 0) || (!mm.bump.empty() && mat.bumpTexture < 0) ||
                         (!mm.emissive.empty() && mat.emissiveTexture < 0) ||
                         (!mm.occlusion.empty() && mat.occlusionTexture < 0);
            }
        }
        if (!wants) continue;
        Mesh& m = ownMesh(inst, copies);
        for (std::size_t k = 0; k < m.materials.size(); ++k) {
            Material& mat = m.materials[k];
            const MeshTexture info = k < m.textureInfo.size() ? m.textureInfo[k] : MeshTexture{};
            if (k < m.textureFiles.size() && !m.textureFiles[k].empty() && mat.texture < 0)
                mat.texture = textureOf(m.textureFiles[k], info, colorSpaceOf(info, ColorSpace::Linear));
            if (k >= m.materialMaps.size()) continue;
            const MeshMaterialMaps& mm = m.materialMaps[k];
            // Normals, heights and occlusion are data, never sRGB-encoded (glTF 2.0, 3.9.3-3.9.5).
            if (!mm.normal.empty() && mat.normalTexture < 0)
                mat.normalTexture = textureOf(mm.normal.file, mm.normal.info, ColorSpace::Linear);
            if (!mm.bump.empty() && mat.bumpTexture < 0)
                mat.bumpTexture = textureOf(mm.bump.file, mm.bump.info, ColorSpace::Linear);
            if (!mm.occlusion.empty() && mat.occlusionTexture < 0)
                mat.occlusionTexture = textureOf(mm.occlusion.file, mm.occlusion.info, ColorSpace::Linear);
            if (!mm.emissive.empty() && mat.emissiveTexture < 0)
                mat.emissiveTexture = textureOf(mm.emissive.file, mm.emissive.info, colorSpaceOf(mm.emissive.info, ColorSpace::Linear));
        }
    }
    prepareTangents(scene);
}

void prepareTangents(Scene& scene) {
    std::map<const Mesh*, std::shared_ptr<Mesh>> copies;
    for (MeshInstance& inst : scene.meshes) {
        if (!inst.mesh || !inst.mesh->tangents.empty() || inst.mesh->uvs.empty() || inst.mesh->normals.empty()) continue;
        bool wants = false;
        if (inst.mesh->materials.empty())
            wants = inst.material >= 0 && std::size_t(inst.material) < scene.materials.size() &&
                    scene.materials[std::size_t(inst.material)].perturbsNormal();
        for (const Material& m : inst.mesh->materials) wants |= m.perturbsNormal();
        if (!wants) continue;
        const bool fresh = !copies.count(inst.mesh.get());
        Mesh& m = ownMesh(inst, copies);
        if (fresh) computeTangents(m);
    }
}

void textureEveryMaterial(Scene& scene, const TextureMap& map) {
    scene.textures.push_back(map);
    const int index = int(scene.textures.size()) - 1;
    for (Material& m : scene.materials) m.texture = index;
    std::map<const Mesh*, std::shared_ptr<Mesh>> copies;
    for (MeshInstance& inst : scene.meshes) {
        if (!inst.mesh || inst.mesh->materials.empty()) continue;
        const bool fresh = !copies.count(inst.mesh.get());
        Mesh& m = ownMesh(inst, copies);
        if (fresh)
            for (Material& mm : m.materials) mm.texture = index;
    }
}

}  // namespace prism
