// src/scene/import_gltf.cpp -- glTF 2.0 (.gltf + buffers, or .glb) through tinygltf.
//
// tinygltf parses the JSON and loads the buffers; it does not check that accessors stay inside
// their buffers, that indices stay inside the vertex arrays, or that the node graph is a tree.
// All of that is checked here before a byte is read, so a hostile file is an error, never an
// out-of-bounds read. Error places are JSON paths ("meshes[0].primitives[1].indices").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "scene/gltf_schema.h"
#include "prism/util/path.h"
#include "scene/import_common.h"

#ifdef PRISM_HAVE_TINYGLTF
#include <tiny_gltf.h>

#include "prism/image/image_io.h"
#include "prism/math/transform.h"
#include "prism/util/input_file.h"
#endif

namespace prism {

#ifndef PRISM_HAVE_TINYGLTF

Mesh loadGltf(const std::string& path, const ImportOptions& options) {
    (void)import_detail::readWholeFile(path, options);
    import_detail::fail(path, "glTF import is not available: prism was built without tinygltf");
}

#else

namespace {

using namespace import_detail;

/// tinygltf's image callback: keeps the bytes of embedded images (data: URIs, bufferViews) for
/// decoding once the whole file is known (only images a material uses are decoded, with
/// prism's checks and messages); external image files are left to the texture stage, which
/// reads them if a material uses them.
bool keepEmbeddedBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                       const unsigned char* bytes, int size, void*) {
    if (image->uri.empty() && bytes && size > 0) image->image.assign(bytes, bytes + size);
    return true;
}

/// The GLB container's header and chunk lengths, checked against the file's size (tinygltf says
/// only "Invalid glTF binary." for a truncated file): errors name the byte offset.
void checkGlbContainer(const std::string& path, std::string_view bytes) {
    auto u32 = [&](std::size_t at) {
        std::uint32_t v = 0;
        std::memcpy(&v, bytes.data() + at, 4);  // little endian, as every host prism runs on
        return v;
    };
    const std::size_t size = bytes.size();
    if (size < 12)
        failAtByte(path, size, "truncated: a GLB file starts with a 12-byte header, the file has " + std::to_string(size) + " bytes");
    if (bytes.compare(0, 4, "glTF") != 0) failAtByte(path, 0, "not a GLB file: it does not start with 'glTF'");
    if (u32(4) != 2) failAtByte(path, 4, "GLB version " + std::to_string(u32(4)) + "; prism reads version 2");
    if (u32(8) != size)
        failAtByte(path, 8, "the GLB header gives a length of " + std::to_string(u32(8)) + " bytes, the file has " +
                                std::to_string(size) + (u32(8) > size ? " (truncated)" : ""));
    std::size_t at = 12;
    for (int chunk = 0; at < size; ++chunk) {
        const char* name = chunk == 0 ? "JSON" : "BIN";
        if (size - at < 8)
            failAtByte(path, at, std::string("truncated: the ") + name + " chunk's 8-byte header has only " +
                                     std::to_string(size - at) + " bytes");
        const std::uint32_t length = u32(at);
        if (chunk == 0 && bytes.compare(at + 4, 4, "JSON") != 0)
            failAtByte(path, at + 4, "the first chunk of a GLB file must be its JSON");
        if (length > size - at - 8)
            failAtByte(path, at + 8, std::string("the ") + name + " chunk of " + std::to_string(length) +
                                         " bytes runs past the end of the file (" + std::to_string(size - at - 8) +
                                         " bytes left)");
        at += 8 + std::size_t(length);
    }
    if (at == 12) failAtByte(path, 12, "truncated: a GLB file needs a JSON chunk after its header");
}

/// The files a glTF names outside itself, resolved by prism before tinygltf runs, and the file
/// system callbacks tinygltf gets instead of its own: it may open only these (no search of the
/// current folder, no "~" expansion), reads buffers through readInputFile, and never reads an
/// external image (the texture stage does that, if a material uses it).
struct ExternalFiles {
    struct File {
        std::string where, resolved;
        bool image = false;
    };
    std::map<std::string, File> byTinygltfPath;  ///< keyed by the path tinygltf asks for
    std::uint64_t maxBytes = 0;
    std::string error;  ///< the first failure inside a callback (tinygltf only passes a bool on)

    static bool exists(const std::string& p, void* self) {
        return static_cast<ExternalFiles*>(self)->byTinygltfPath.count(p) != 0;
    }
    static std::string expand(const std::string& p, void*) { return p; }
    static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& p, void* self) {
        auto& x = *static_cast<ExternalFiles*>(self);
        const auto it = x.byTinygltfPath.find(p);
        if (it == x.byTinygltfPath.end()) return false;
        if (it->second.image) {
            out->assign(1, 0);  // a placeholder: keepEmbeddedBytes ignores external images
            return true;
        }
        try {
            const std::string bytes = readInputFile(it->second.resolved, x.maxBytes, "ImportOptions::maxFileBytes");
            out->assign(bytes.begin(), bytes.end());
            if (bytes.empty() && x.error.empty()) x.error = it->second.where + ": " + it->second.resolved + ": the file is empty";
            return true;
        } catch (const Error& e) {
            if (x.error.empty()) x.error = it->second.where + ": " + e.what();
            if (err) *err = e.what();
            return false;
        }
    }
    static bool write(std::string*, const std::string&, const std::vector<unsigned char>&, void*) { return false; }
};

/// A checked view of one accessor: element i's bytes start at base + i * stride.
struct View {
    const unsigned char* base = nullptr;
    std::size_t stride = 0, count = 0;
    int componentType = 0, components = 0;
    bool normalized = false;
};

class Reader {
public:
    Reader(const std::string& path, const tinygltf::Model& model) : path_(path), model_(model) {}

    [[noreturn]] void failAt(const std::string& where, const std::string& what) const {
        fail(path_, where + ": " + what);
    }

    /// Checks accessor `index` (used at JSON path `where`) and returns a view of it.
    View accessor(int index, const std::string& where) const {
        if (index < 0 || std::size_t(index) >= model_.accessors.size())
            failAt(where, "accessor " + std::to_string(index) + " does not exist (" +
                              std::to_string(model_.accessors.size()) + " accessors)");
        const tinygltf::Accessor& a = model_.accessors[std::size_t(index)];
        const std::string at = "accessors[" + std::to_string(index) + "]";
        if (a.sparse.isSparse) failAt(at, "sparse accessors are not supported");
        if (a.bufferView < 0 || std::size_t(a.bufferView) >= model_.bufferViews.size())
            failAt(at, "bufferView " + std::to_string(a.bufferView) + " does not exist");
        const tinygltf::BufferView& bv = model_.bufferViews[std::size_t(a.bufferView)];
        if (bv.buffer < 0 || std::size_t(bv.buffer) >= model_.buffers.size())
            failAt("bufferViews[" + std::to_string(a.bufferView) + "]", "buffer " + std::to_string(bv.buffer) + " does not exist");
        const std::vector<unsigned char>& data = model_.buffers[std::size_t(bv.buffer)].data;
        const int csize = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
        const int ncomp = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
        if (csize <= 0 || ncomp <= 0) failAt(at, "unknown componentType or type");
        const std::size_t elem = std::size_t(csize) * std::size_t(ncomp);
        const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
        if (stride < elem) failAt(at, "byteStride " + std::to_string(stride) + " is smaller than an element");
        if (bv.byteOffset > data.size() || bv.byteLength > data.size() - bv.byteOffset)
            failAt("bufferViews[" + std::to_string(a.bufferView) + "]",
                   "byteOffset + byteLength = " + std::to_string(bv.byteOffset + bv.byteLength) +
                       " runs past the end of its buffer (" + std::to_string(data.size()) + " bytes)");
        if (a.count == 0) failAt(at, "count is 0");
        // The last element must end inside the view: offset + stride * (count - 1) + elem.
        if (a.byteOffset > bv.byteLength || (a.count - 1) > (bv.byteLength - a.byteOffset) / stride ||
            a.byteOffset + stride * (a.count - 1) + elem > bv.byteLength)
            failAt(at, std::to_string(a.count) + " elements of " + std::to_string(elem) + " bytes (stride " +
                           std::to_string(stride) + ") at offset " + std::to_string(a.byteOffset) +
                           " do not fit in the buffer view's " + std::to_string(bv.byteLength) + " bytes");
        View v;
        v.base = data.data() + bv.byteOffset + a.byteOffset;
        v.stride = stride;
        v.count = a.count;
        v.componentType = a.componentType;
        v.components = ncomp;
        v.normalized = a.normalized;
        return v;
    }

    /// Component k of element i as a float (normalised integers scaled to [0, 1] or [-1, 1]).
    static float component(const View& v, std::size_t i, int k) {
        const unsigned char* p = v.base + i * v.stride;
        switch (v.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p + 4 * k, 4); return f; }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { const float f = p[k]; return v.normalized ? f / 255.0f : f; }
            case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t b; std::memcpy(&b, p + k, 1); return v.normalized ? std::max(b / 127.0f, -1.0f) : float(b); }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p + 2 * k, 2); return v.normalized ? s / 65535.0f : float(s); }
            case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, p + 2 * k, 2); return v.normalized ? std::max(s / 32767.0f, -1.0f) : float(s); }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p + 4 * k, 4); return float(u); }
            default: return 0;
        }
    }

    static std::uint32_t index(const View& v, std::size_t i) {
        const unsigned char* p = v.base + i * v.stride;
        switch (v.componentType) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p, 2); return s; }
            default: { std::uint32_t u; std::memcpy(&u, p, 4); return u; }
        }
    }

private:
    const std::string& path_;
    const tinygltf::Model& model_;
};

Mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m(r, c) = float(n.matrix[std::size_t(c * 4 + r)]);
        return m;
    }
    Mat4 t, r, s;
    if (n.translation.size() == 3) t = translate(Vec3{float(n.translation[0]), float(n.translation[1]), float(n.translation[2])});
    if (n.rotation.size() == 4) {
        // Unit quaternion (x, y, z, w) to a rotation matrix.
        const double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
        r = Mat4::rows({float(1 - 2 * (y * y + z * z)), float(2 * (x * y - z * w)), float(2 * (x * z + y * w)), 0},
                       {float(2 * (x * y + z * w)), float(1 - 2 * (x * x + z * z)), float(2 * (y * z - x * w)), 0},
                       {float(2 * (x * z - y * w)), float(2 * (y * z + x * w)), float(1 - 2 * (x * x + y * y)), 0},
                       {0, 0, 0, 1});
    }
    if (n.scale.size() == 3) s = scale(Vec3{float(n.scale[0]), float(n.scale[1]), float(n.scale[2])});
    return t * r * s;  // T * R * S, as the spec says
}

Material toMaterial(const tinygltf::Material& g) {
    Material m;
    const auto& pbr = g.pbrMetallicRoughness;
    const Vec3 base = pbr.baseColorFactor.size() >= 3
                          ? Vec3{float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2])}
                          : Vec3{1, 1, 1};
    const float metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
    const float roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
    m.diffuse = clamp01(base);
    m.ambient = m.diffuse * 0.2f;                                          // OpenGL's 0.2 : 0.8 ratio
    m.specular = lerp(Vec3{0.04f, 0.04f, 0.04f}, m.diffuse, metallic);     // dielectric F0, or metal tint
    m.shininess = 128.0f * (1 - roughness) * (1 - roughness);
    if (g.emissiveFactor.size() == 3)
        m.emission = clamp01(Vec3{float(g.emissiveFactor[0]), float(g.emissiveFactor[1]), float(g.emissiveFactor[2])});
    m.doubleSided = g.doubleSided;
    // Alpha: baseColorFactor's, times the base colour texture's (MODULATE); alphaMode says what
    // it does (OPAQUE, the default, ignores it; shading/blend.h).
    if (pbr.baseColorFactor.size() == 4) m.opacity = std::clamp(float(pbr.baseColorFactor[3]), 0.0f, 1.0f);
    if (g.alphaMode == "MASK") m.alphaMode = AlphaMode::Mask;
    else if (g.alphaMode == "BLEND") m.alphaMode = AlphaMode::Blend;
    m.alphaCutoff = float(g.alphaCutoff);
    return m;
}

std::string indexed(const char* array, int i) { return std::string(array) + "[" + std::to_string(i) + "]"; }

/// glTF's sampler enums (the OpenGL values) as prism's sampler parameters.
Wrap wrapOf(int gl, const Reader& rd, const std::string& where) {
    switch (gl) {
        case TINYGLTF_TEXTURE_WRAP_REPEAT: return Wrap::Repeat;
        case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return Wrap::ClampToEdge;
        case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return Wrap::MirroredRepeat;
        default:
            rd.failAt(where, std::to_string(gl) + " is not a wrap mode (10497 REPEAT, 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT)");
    }
}
Filter filterOf(int gl, bool magnification, const Reader& rd, const std::string& where) {
    switch (gl) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST: return Filter::Nearest;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: return Filter::Linear;
        default: break;
    }
    if (!magnification) switch (gl) {
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: return Filter::NearestMipmapNearest;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: return Filter::LinearMipmapNearest;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: return Filter::NearestMipmapLinear;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR: return Filter::LinearMipmapLinear;
            default: break;
        }
    rd.failAt(where, std::to_string(gl) + (magnification ? " is not a magnification filter (9728 NEAREST, 9729 LINEAR)"
                                                         : " is not a minification filter (9728 NEAREST, 9729 LINEAR, "
                                                           "9984..9987 NEAREST/LINEAR_MIPMAP_NEAREST/LINEAR)"));
}

/// How a material's base colour texture reads the mesh: which TEXCOORD_n set, and the
/// KHR_texture_transform affine map (u, v) -> (a u + b v + c, d u + e v + f) in glTF's
/// coordinates (t = 0 at the top), applied before t is flipped.
struct UvRule {
    bool textured = false;
    int set = 0;
    float a = 1, b = 0, c = 0, d = 0, e = 1, f = 0;
    Vec2 apply(Vec2 uv) const { return {a * uv.x + b * uv.y + c, d * uv.x + e * uv.y + f}; }
};

/// Resolves each material's base colour texture: its image (an external file, or an embedded
/// image decoded here), its sampler, its texture coordinate set and transform.
class MaterialTextures {
public:
    MaterialTextures(const std::string& path, const tinygltf::Model& model, const std::vector<GltfImageSource>& sources,
                     const Reader& rd, const ImportOptions& options)
        : path_(path), model_(model), sources_(sources), rd_(rd), options_(options),
          decoded_(model.images.size()) {}

    /// Fills textureFiles[k], textureInfo[k], the other maps of material `k` (normal, emissive,
    /// occlusion) and its UV rule: the texture coordinate set and transform of its base colour
    /// texture, else of its first other map (prism reads one set per material; a map that names
    /// another set or transform is warned about and read with this one).
    UvRule resolve(int k, std::string& file, MeshTexture& info, MeshMaterialMaps& maps) {
        const tinygltf::Material& g = model_.materials[std::size_t(k)];
        const std::string mat = indexed("materials", k);
        warnIgnored(g, mat);
        UvRule rule;
        std::string ruleFrom;
        // One texture reference: its image and sampler into (file, info); the first one sets the rule.
        auto one = [&](int index, int texCoord, const tinygltf::ExtensionMap& exts, const std::string& at,
                       std::string& outFile, MeshTexture& outInfo, ColorSpace space) {
            if (index < 0 || !image(index, at, mat, outFile, outInfo)) return;
            outInfo.space = space;
            UvRule r;
            r.textured = true;
            r.set = texCoord;
            const auto ext = exts.find("KHR_texture_transform");
            if (ext != exts.end()) transform(ext->second, at + ".extensions.KHR_texture_transform", r);
            if (!rule.textured) {
                rule = r;
                ruleFrom = at;
            } else if (r.set != rule.set || r.a != rule.a || r.b != rule.b || r.c != rule.c || r.d != rule.d ||
                       r.e != rule.e || r.f != rule.f) {
                warn(options_, path_, at + ": reads TEXCOORD_" + std::to_string(r.set) + (ext != exts.end() ? " with its own transform" : "") +
                                          "; prism reads every map of a material with the coordinates of " + ruleFrom);
            }
        };
        const tinygltf::TextureInfo& base = g.pbrMetallicRoughness.baseColorTexture;
        // glTF 2.0, 3.9.2: "The texture contains RGB components encoded with the sRGB transfer
        // function" (prism render --linear-texture overrides it); so are emissive textures
        // (3.9.5); normal and occlusion textures are linear data.
        one(base.index, base.texCoord, base.extensions, mat + ".pbrMetallicRoughness.baseColorTexture", file, info,
            ColorSpace::Srgb);
        one(g.normalTexture.index, g.normalTexture.texCoord, g.normalTexture.extensions, mat + ".normalTexture",
            maps.normal.file, maps.normal.info, ColorSpace::Linear);
        one(g.emissiveTexture.index, g.emissiveTexture.texCoord, g.emissiveTexture.extensions, mat + ".emissiveTexture",
            maps.emissive.file, maps.emissive.info, ColorSpace::Srgb);
        one(g.occlusionTexture.index, g.occlusionTexture.texCoord, g.occlusionTexture.extensions,
            mat + ".occlusionTexture", maps.occlusion.file, maps.occlusion.info, ColorSpace::Linear);
        return rule;
    }

    /// The image and sampler of texture `index` (referenced at `at`) into (file, info); false
    /// (with a warning) when the texture has no image prism reads.
    bool image(int index, const std::string& at, const std::string& mat, std::string& file, MeshTexture& info) {
        if (std::size_t(index) >= model_.textures.size())
            rd_.failAt(at + ".index", "texture " + std::to_string(index) + " does not exist (" +
                                          std::to_string(model_.textures.size()) + " textures)");
        const tinygltf::Texture& tex = model_.textures[std::size_t(index)];
        const std::string tat = indexed("textures", index);
        if (tex.source < 0) {
            std::string exts;
            for (const auto& [name, value] : tex.extensions) exts += (exts.empty() ? " (" : ", ") + name;
            warn(options_, path_, tat + ": no image in a format prism reads" + (exts.empty() ? "" : exts + " not supported)") +
                                      "; " + mat + " is drawn without it");
            return false;
        }
        if (std::size_t(tex.source) >= model_.images.size())
            rd_.failAt(tat + ".source", "image " + std::to_string(tex.source) + " does not exist (" +
                                            std::to_string(model_.images.size()) + " images)");
        // The sampler: glTF's values, or for none glTF's default (repeat; filters left to prism).
        info.wrapS = info.wrapT = Wrap::Repeat;
        if (tex.sampler >= 0) {
            if (std::size_t(tex.sampler) >= model_.samplers.size())
                rd_.failAt(tat + ".sampler", "sampler " + std::to_string(tex.sampler) + " does not exist (" +
                                                 std::to_string(model_.samplers.size()) + " samplers)");
            const tinygltf::Sampler& s = model_.samplers[std::size_t(tex.sampler)];
            const std::string sat = indexed("samplers", tex.sampler);
            info.wrapS = wrapOf(s.wrapS, rd_, sat + ".wrapS");
            info.wrapT = wrapOf(s.wrapT, rd_, sat + ".wrapT");
            if (s.magFilter >= 0) info.magFilter = filterOf(s.magFilter, true, rd_, sat + ".magFilter");
            if (s.minFilter >= 0) info.minFilter = filterOf(s.minFilter, false, rd_, sat + ".minFilter");
        }
        const tinygltf::Image& img = model_.images[std::size_t(tex.source)];
        const GltfImageSource src = std::size_t(tex.source) < sources_.size() ? sources_[std::size_t(tex.source)] : GltfImageSource{};
        const std::string iat = indexed("images", tex.source);
        if (src.embedded || img.uri.empty()) {
            info.image = embeddedImage(tex.source, src);
            file = path_ + "#" + iat;
        } else {
            file = resolveReference(path_, uriDecode(img.uri, path_, iat + ".uri"), options_.allowOutsidePaths, iat + ".uri");
        }
        return true;
    }

private:
    /// Decodes embedded image `i` once, with the limits and checks of image files.
    std::shared_ptr<const Image8> embeddedImage(int i, const GltfImageSource& src) {
        auto& slot = decoded_[std::size_t(i)];
        if (slot) return slot;
        const std::string iat = indexed("images", i);
        const std::string& mime = src.mimeType.empty() ? model_.images[std::size_t(i)].mimeType : src.mimeType;
        if (!mime.empty() && mime != "image/png" && mime != "image/jpeg" && mime != "application/octet-stream")
            rd_.failAt(iat, "images of type '" + mime + "' are not supported (image/png, image/jpeg)");
        const std::vector<unsigned char>& bytes = model_.images[std::size_t(i)].image;
        if (bytes.empty()) rd_.failAt(iat, "the embedded image holds no bytes");
        const std::string_view view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
        slot = std::make_shared<const Image8>(decodeImage(view, path_ + ": " + iat, options_.maxTextureSize,
                                                          options_.textureBudget ? options_.textureBudget : &ownBudget_));
        return slot;
    }

    /// KHR_texture_transform: uv' = T(offset) * R(rotation) * S(scale) * uv, and a texCoord override.
    void transform(const tinygltf::Value& v, const std::string& at, UvRule& rule) const {
        auto pair = [&](const char* key, Vec2 fallback) {
            if (!v.Has(key)) return fallback;
            const tinygltf::Value& a = v.Get(key);
            if (!a.IsArray() || a.ArrayLen() != 2 || !a.Get(0).IsNumber() || !a.Get(1).IsNumber())
                rd_.failAt(at + "." + key, "expected an array of 2 numbers");
            const Vec2 p{float(a.Get(0).GetNumberAsDouble()), float(a.Get(1).GetNumberAsDouble())};
            if (!std::isfinite(p.x) || !std::isfinite(p.y)) rd_.failAt(at + "." + key, "expected finite numbers");
            return p;
        };
        const Vec2 offset = pair("offset", {0, 0}), scl = pair("scale", {1, 1});
        float rotation = 0;
        if (v.Has("rotation")) {
            rotation = float(v.Get("rotation").GetNumberAsDouble());
            if (!std::isfinite(rotation)) rd_.failAt(at + ".rotation", "expected a finite number");
        }
        if (v.Has("texCoord")) rule.set = v.Get("texCoord").GetNumberAsInt();
        const float cr = std::cos(rotation), sr = std::sin(rotation);
        // The extension's matrices: R = [cos sin; -sin cos], so u' = cos sx u + sin sy v + ox.
        rule.a = cr * scl.x;
        rule.b = sr * scl.y;
        rule.c = offset.x;
        rule.d = -sr * scl.x;
        rule.e = cr * scl.y;
        rule.f = offset.y;
    }

    /// What of a material prism's Blinn-Phong mapping does not use, said once per material.
    void warnIgnored(const tinygltf::Material& g, const std::string& mat) const {
        std::string list;
        auto add = [&](const std::string& what) { list += (list.empty() ? "" : ", ") + what; };
        if (g.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0) add("metallicRoughnessTexture");
        for (const auto& [name, value] : g.extensions) add(name);
        for (const auto& [name, value] : g.pbrMetallicRoughness.baseColorTexture.extensions)
            if (name != "KHR_texture_transform") add("baseColorTexture." + name);
        if (list.empty()) return;
        const std::string name = g.name.empty() ? "" : " ('" + g.name + "')";
        warn(options_, path_, mat + name + ": " + list + " ignored (prism maps only baseColorFactor x baseColorTexture, " +
                                  "metallicFactor, roughnessFactor, normalTexture, emissiveFactor x emissiveTexture, "
                                  "occlusionTexture, alphaMode, alphaCutoff and doubleSided)");
    }

    const std::string& path_;
    const tinygltf::Model& model_;
    const std::vector<GltfImageSource>& sources_;
    const Reader& rd_;
    const ImportOptions& options_;
    std::vector<std::shared_ptr<const Image8>> decoded_;
    TextureBudget ownBudget_;  ///< when the options give none: this file's embedded images alone
};

/// The camera and the KHR_lights_punctual light a node holds, if any, placed by its world matrix.
void collectCameraAndLight(const tinygltf::Model& model, const tinygltf::Node& node, const Mat4& world,
                           const std::string& where, const Reader& rd, ImportedScene& out) {
    if (node.camera >= 0) {
        if (std::size_t(node.camera) >= model.cameras.size())
            rd.failAt(where, "camera " + std::to_string(node.camera) + " does not exist");
        const tinygltf::Camera& c = model.cameras[std::size_t(node.camera)];
        ImportedCamera cam;
        cam.world = world;
        if (c.type == "orthographic") {
            cam.orthographic = true;
            cam.yHalfHeight = float(c.orthographic.ymag);
            cam.znear = float(c.orthographic.znear);
            cam.zfar = float(c.orthographic.zfar);
            if (!(cam.yHalfHeight > 0)) rd.failAt(where, "orthographic camera with ymag <= 0");
        } else {
            cam.yfovDegrees = degrees(float(c.perspective.yfov));
            cam.znear = float(c.perspective.znear);
            cam.zfar = float(c.perspective.zfar);
            if (!(cam.yfovDegrees > 0 && cam.yfovDegrees < 180)) rd.failAt(where, "camera yfov outside (0, pi)");
            if (!(cam.znear > 0)) rd.failAt(where, "camera znear must be > 0");
        }
        out.cameras.push_back(cam);
    }
    const auto ext = node.extensions.find("KHR_lights_punctual");
    if (ext == node.extensions.end() || !ext->second.Has("light")) return;
    const tinygltf::Value& index = ext->second.Get("light");
    if (!index.IsInt() || index.Get<int>() < 0 || std::size_t(index.Get<int>()) >= model.lights.size())
        rd.failAt(where + ".extensions.KHR_lights_punctual", "light index out of range");
    const tinygltf::Light& l = model.lights[std::size_t(index.Get<int>())];
    ImportedLight light;
    light.world = world;
    light.type = l.type;
    if (l.type != "directional" && l.type != "point" && l.type != "spot")
        rd.failAt(where + ".extensions.KHR_lights_punctual", "unknown light type '" + l.type + "'");
    if (l.color.size() == 3) light.color = {float(l.color[0]), float(l.color[1]), float(l.color[2])};
    light.intensity = float(l.intensity);
    light.range = float(l.range);
    light.innerConeDegrees = degrees(float(l.spot.innerConeAngle));
    light.outerConeDegrees = degrees(float(l.spot.outerConeAngle));
    if (!isFinite(light.color) || !std::isfinite(light.intensity) || light.intensity < 0)
        rd.failAt(where + ".extensions.KHR_lights_punctual", "light colour and intensity must be finite and >= 0");
    out.lights.push_back(light);
}

}  // namespace

Mesh loadGltf(const std::string& path, const ImportOptions& options) {
    // Read (and size-check) the file ourselves first: missing, empty and oversized files get
    // prism's messages; then tinygltf parses the bytes.
    const std::string bytes = readWholeFile(path, options);
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(keepEmbeddedBytes, nullptr);
    ExternalFiles external;
    external.maxBytes = options.maxFileBytes;
    tinygltf::Model model;
    std::string err, warnText;
    const std::string base = folderOf(path);
    const bool binary = lowerExtension(path) == ".glb" || bytes.compare(0, 4, "glTF") == 0;
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (bytes.size() > std::numeric_limits<unsigned>::max()) fail(path, "glTF files over 4 GiB are not supported");
    if (binary) checkGlbContainer(path, bytes);
    const std::string_view jsonText = binary ? glbJsonChunk(bytes) : std::string_view(bytes);
    // Embedded images are checked before tinygltf reads them (it trusts their bufferViews).
    const std::vector<GltfImageSource> imageSources = checkGltfImages(path, jsonText);
    // External buffers and images: resolved inside the model's folder (or refused) before any is
    // read; tinygltf asks for base + the decoded URI.
    for (const GltfExternalFile& f : gltfExternalFiles(jsonText)) {
        const std::string decoded = uriDecode(f.uri, path, f.where);
        if (decoded.empty()) continue;  // tinygltf reports an empty URI
        const std::string resolved = resolveReference(path, decoded, options.allowOutsidePaths, f.where);
        // tinygltf decodes '+' as a space: two URIs it cannot tell apart ("a+b.bin", "a b.bin")
        // naming two files is refused rather than answered with the wrong one.
        const auto [it, fresh] = external.byTinygltfPath.try_emplace(base + tinygltfRequestPath(f.uri),
                                                                     ExternalFiles::File{f.where, resolved, f.image});
        if (!fresh && it->second.resolved != resolved)
            fail(path, f.where + ": the URI '" + f.uri + "' and the one at " + it->second.where +
                           " name two files that tinygltf, which reads '+' as a space, asks for by one name; rename one "
                           "of them");
        if (options.readFiles) options.readFiles->push_back(resolved);
    }
    loader.SetFsCallbacks({&ExternalFiles::exists, &ExternalFiles::expand, &ExternalFiles::read, &ExternalFiles::write,
                           &external});
    bool ok = false;
    try {
        ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warnText, data, unsigned(bytes.size()), base)
                    : loader.LoadASCIIFromString(&model, &err, &warnText, bytes.data(), unsigned(bytes.size()), base);
    } catch (const std::exception& e) {  // exceptions never leave an importer as anything but Error
        fail(path, std::string("glTF: ") + e.what());
    }
    if (!external.error.empty()) fail(path, external.error);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        fail(path, "glTF: " + (err.empty() ? std::string("cannot parse the file") : err));
    }
    if (!warnText.empty()) warn(options, path, "tinygltf: " + warnText);
    // tinygltf skips properties of the wrong type silently: check the schema's types.
    checkGltfSchema(path, jsonText);
    // glTF 2.0, 3.12: an asset that requires an extension the loader does not support must not
    // be loaded (drawn without it, it would look wrong without a word: a technique's textures,
    // compressed geometry).
    for (std::size_t i = 0; i < model.extensionsRequired.size(); ++i) {
        const std::string& e = model.extensionsRequired[i];
        if (e != "KHR_texture_transform" && e != "KHR_lights_punctual")
            fail(path, "extensionsRequired[" + std::to_string(i) + "]: the file requires '" + e +
                           "', which prism does not support (it reads KHR_texture_transform and KHR_lights_punctual)");
    }

    Reader rd(path, model);
    Mesh mesh;
    std::vector<UvRule> uvRules;
    MaterialTextures textures(path, model, imageSources, rd, options);
    for (std::size_t k = 0; k < model.materials.size(); ++k) {
        const std::string& alphaMode = model.materials[k].alphaMode;
        if (alphaMode != "OPAQUE" && alphaMode != "MASK" && alphaMode != "BLEND")
            rd.failAt(indexed("materials", int(k)) + ".alphaMode", "'" + alphaMode + "' is not OPAQUE, MASK or BLEND");
        mesh.materials.push_back(toMaterial(model.materials[k]));
        mesh.textureFiles.emplace_back();
        mesh.textureInfo.emplace_back();
        mesh.materialMaps.emplace_back();
        uvRules.push_back(textures.resolve(int(k), mesh.textureFiles.back(), mesh.textureInfo.back(), mesh.materialMaps.back()));
        mesh.materials.back().normalScale = float(model.materials[k].normalTexture.scale);
        mesh.materials.back().occlusionStrength = std::clamp(float(model.materials[k].occlusionTexture.strength), 0.0f, 1.0f);
    }
    int defaultMaterial = -1;
    bool anyNormals = false, anyUvs = false, anyColors = false, allTangents = true;

    // Appends primitive `pi` of mesh `mi`, transformed by `world`.
    auto addPrimitive = [&](int mi, std::size_t pi, const Mat4& world) {
        const tinygltf::Primitive& prim = model.meshes[std::size_t(mi)].primitives[pi];
        const std::string where = "meshes[" + std::to_string(mi) + "].primitives[" + std::to_string(pi) + "]";
        if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
            prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
            warn(options, path, where + ": points and lines skipped");
            return;
        }
        const auto posIt = prim.attributes.find("POSITION");
        if (posIt == prim.attributes.end()) rd.failAt(where, "no POSITION attribute");
        const View pos = rd.accessor(posIt->second, where + ".attributes.POSITION");
        if (pos.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pos.components != 3)
            rd.failAt(where + ".attributes.POSITION", "must be a float VEC3");
        auto optional = [&](const char* name, int comps) -> std::optional<View> {
            const auto it = prim.attributes.find(name);
            if (it == prim.attributes.end()) return std::nullopt;
            const View v = rd.accessor(it->second, where + ".attributes." + name);
            if (v.count != pos.count) rd.failAt(where + ".attributes." + name, "count differs from POSITION's");
            if (v.components < comps) rd.failAt(where + ".attributes." + name, "too few components");
            return v;
        };
        const auto nrm = optional("NORMAL", 3);
        // TANGENT (glTF 2.0, 3.7.2.1: float VEC4, w = +-1 the handedness; only with NORMAL).
        auto tan = optional("TANGENT", 4);
        if (tan && (tan->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || tan->components != 4))
            rd.failAt(where + ".attributes.TANGENT", "must be a float VEC4");
        if (tan && !nrm) {
            warn(options, path, where + ": TANGENT without NORMAL ignored");
            tan.reset();
        }
        // The texture coordinates: the set the material's base colour texture names (TEXCOORD_0
        // for an untextured material, for prism's own textures).
        const bool hasMaterial = prim.material >= 0 && std::size_t(prim.material) < uvRules.size();
        const UvRule rule = hasMaterial ? uvRules[std::size_t(prim.material)] : UvRule{};
        const std::string uvName = "TEXCOORD_" + std::to_string(rule.set);
        if (rule.textured && !prim.attributes.count(uvName))
            warn(options, path, where + ": no " + uvName + ", which the textures of materials[" +
                                    std::to_string(prim.material) + "] reads; its texture coordinates are (0, 0)");
        const auto uv = optional(uvName.c_str(), 2);
        const auto col = optional("COLOR_0", 3);

        const std::size_t first = mesh.positions.size();
        if (first + pos.count > std::numeric_limits<std::uint32_t>::max()) rd.failAt(where, "too many vertices");
        Mat3 nmat;
        try {
            nmat = normalMatrix(world);
        } catch (const Error&) {
            rd.failAt(where, "the world transform of the node that draws it is singular (a scale of 0 or a matrix of "
                             "rank < 3): the mesh would be flat, its normals undefined");
        }
        // A mirroring transform (negative determinant) turns CCW into CW: swap to keep fronts
        // (below), and flip the tangents' handedness.
        const Mat3 world3 = world.upper3x3();
        const bool flip = determinant(world3) < 0;
        for (std::size_t i = 0; i < pos.count; ++i) {
            const Vec3 p{Reader::component(pos, i, 0), Reader::component(pos, i, 1), Reader::component(pos, i, 2)};
            if (!isFinite(p)) rd.failAt(where + ".attributes.POSITION", "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
            mesh.positions.push_back(transformPoint(world, p));
            Vec3 n{0, 0, 0};
            if (nrm) {
                n = nmat * Vec3{Reader::component(*nrm, i, 0), Reader::component(*nrm, i, 1), Reader::component(*nrm, i, 2)};
                if (!isFinite(n)) n = Vec3{0, 0, 0};
            }
            mesh.normals.push_back(n);
            Vec4 tg{0, 0, 0, 0};
            if (tan) {
                const Vec3 t3 = world3 * Vec3{Reader::component(*tan, i, 0), Reader::component(*tan, i, 1),
                                              Reader::component(*tan, i, 2)};
                const float w = Reader::component(*tan, i, 3);
                if (isFinite(t3) && std::isfinite(w)) tg = Vec4(t3, (w < 0.0f) != flip ? -1.0f : 1.0f);
            }
            mesh.tangents.push_back(tg);
            Vec2 t{0, 0};
            if (uv) {
                t = rule.apply({Reader::component(*uv, i, 0), Reader::component(*uv, i, 1)});
                if (!std::isfinite(t.x) || !std::isfinite(t.y)) rd.failAt(where + ".attributes." + uvName, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
                t.y = 1.0f - t.y;  // glTF's t = 0 is the top row
            }
            mesh.uvs.push_back(t);
            Vec3 c{1, 1, 1};
            if (col) c = {Reader::component(*col, i, 0), Reader::component(*col, i, 1), Reader::component(*col, i, 2)};
            mesh.colors.push_back(c);
        }
        anyNormals |= bool(nrm);
        allTangents &= bool(tan);
        anyUvs |= bool(uv);
        anyColors |= bool(col);

        // The corner list: the indices, or 0..count-1.
        std::vector<std::uint32_t> corners;
        if (prim.indices >= 0) {
            const View iv = rd.accessor(prim.indices, where + ".indices");
            if (iv.components != 1 || (iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                                       iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                                       iv.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
                rd.failAt(where + ".indices", "indices must be unsigned byte, short or int scalars");
            corners.reserve(iv.count);
            for (std::size_t i = 0; i < iv.count; ++i) {
                const std::uint32_t k = Reader::index(iv, i);
                if (k >= pos.count)
                    rd.failAt(where + ".indices", "index " + std::to_string(k) + " at position " + std::to_string(i) +
                                                      " out of range (" + std::to_string(pos.count) + " vertices)");
                corners.push_back(k);
            }
        } else {
            for (std::size_t i = 0; i < pos.count; ++i) corners.push_back(std::uint32_t(i));
        }
        // A mirroring transform (negative determinant) turns CCW into CW: swap to keep fronts.
        int mat = prim.material;
        if (mat < 0 || std::size_t(mat) >= model.materials.size()) {
            if (defaultMaterial < 0) {
                defaultMaterial = int(mesh.materials.size());
                mesh.materials.push_back(Material{});
                mesh.textureFiles.push_back("");
                mesh.textureInfo.emplace_back();
                mesh.materialMaps.emplace_back();
            }
            mat = defaultMaterial;
        }
        auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
            if (flip) std::swap(b, c);
            mesh.indices.insert(mesh.indices.end(), {std::uint32_t(first) + a, std::uint32_t(first) + b, std::uint32_t(first) + c});
            mesh.materialIds.push_back(mat);
        };
        if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
            for (std::size_t i = 0; i + 2 < corners.size(); ++i)
                if (i % 2 == 0) tri(corners[i], corners[i + 1], corners[i + 2]);
                else tri(corners[i + 1], corners[i], corners[i + 2]);
        } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
            for (std::size_t i = 1; i + 1 < corners.size(); ++i) tri(corners[0], corners[i], corners[i + 1]);
        } else {
            if (corners.size() % 3 != 0)
                warn(options, path, where + ": " + std::to_string(corners.size() % 3) + " trailing indices ignored");
            for (std::size_t i = 0; i + 2 < corners.size(); i += 3) tri(corners[i], corners[i + 1], corners[i + 2]);
        }
        if (mesh.triangleCount() > options.maxTriangles)
            rd.failAt(where, "more than " + std::to_string(options.maxTriangles) + " triangles in all");
    };

    // Walk the node tree; a node seen twice on one path is a cycle.
    std::vector<int> onPath(model.nodes.size(), 0);
    std::function<void(int, const Mat4&, int)> visit = [&](int ni, const Mat4& parent, int depth) {
        const std::string where = "nodes[" + std::to_string(ni) + "]";
        if (ni < 0 || std::size_t(ni) >= model.nodes.size()) fail(path, "node " + std::to_string(ni) + " does not exist");
        if (onPath[std::size_t(ni)]) rd.failAt(where, "the node is its own ancestor (a cycle in the node graph)");
        if (depth > 1000) rd.failAt(where, "the node hierarchy is deeper than 1000");
        const tinygltf::Node& node = model.nodes[std::size_t(ni)];
        const Mat4 world = parent * nodeMatrix(node);
        if (options.scene) collectCameraAndLight(model, node, world, where, rd, *options.scene);
        if (node.mesh >= 0) {
            if (std::size_t(node.mesh) >= model.meshes.size()) rd.failAt(where, "mesh " + std::to_string(node.mesh) + " does not exist");
            for (std::size_t p = 0; p < model.meshes[std::size_t(node.mesh)].primitives.size(); ++p) addPrimitive(node.mesh, p, world);
        }
        onPath[std::size_t(ni)] = 1;
        for (int c : node.children) visit(c, world, depth + 1);
        onPath[std::size_t(ni)] = 0;
    };
    if (!model.scenes.empty()) {
        const int si = model.defaultScene >= 0 && std::size_t(model.defaultScene) < model.scenes.size() ? model.defaultScene : 0;
        for (int n : model.scenes[std::size_t(si)].nodes) visit(n, Mat4{}, 0);
    } else {
        // No scene: every node that is nobody's child is a root.
        std::vector<bool> isChild(model.nodes.size(), false);
        for (const auto& n : model.nodes)
            for (int c : n.children)
                if (c >= 0 && std::size_t(c) < isChild.size()) isChild[std::size_t(c)] = true;
        for (std::size_t i = 0; i < model.nodes.size(); ++i)
            if (!isChild[i]) visit(int(i), Mat4{}, 0);
    }

    if (!anyUvs) mesh.uvs.clear();
    if (!anyColors) mesh.colors.clear();
    // The file's tangents when every primitive has them; otherwise prism computes them all
    // (MikkTSpace's way, prepareTangents), as glTF 2.0, 3.7.2.1 asks of a client.
    if (!allTangents || !anyUvs) mesh.tangents.clear();
    // Vertices of primitives without NORMAL hold zero normals: finishMesh computes those.
    if (!anyNormals) mesh.normals.clear();
    if (model.materials.empty() && defaultMaterial >= 0) {
        mesh.materials.clear();
        mesh.textureFiles.clear();
        mesh.textureInfo.clear();
        mesh.materialMaps.clear();
        mesh.materialIds.clear();
    }
    if (mesh.indices.empty()) warn(options, path, "no triangles in the default scene");
    finishMesh(mesh, path, options);
    return mesh;
}

#endif

}  // namespace prism
