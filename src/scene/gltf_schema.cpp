// src/scene/gltf_schema.cpp -- type checks of glTF 2.0's core schema (gltf_schema.h). Only the
// properties prism reads or that hold the structure together are checked, each where the
// schema defines it; unknown properties are left alone (glTF allows them).
#include "scene/gltf_schema.h"

#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <utility>

#include <nlohmann/json.hpp>

#include "scene/import_common.h"

namespace prism::import_detail {

namespace {

using nlohmann::json;

enum class Kind { Uint, Number, String, Bool, Object, Array, Numbers, Uints, Strings, TextureInfo };

class Checker {
public:
    explicit Checker(const std::string& path) : path_(path) {}

    [[noreturn]] void bad(const std::string& at, const std::string& what) const { fail(path_, at + ": " + what); }

    void expect(const json& j, Kind k, const std::string& at) const {
        switch (k) {
            case Kind::Uint:
                if (!j.is_number_integer() || (j.is_number_integer() && !j.is_number_unsigned() && j.get<std::int64_t>() < 0))
                    bad(at, "expected a non-negative integer, got " + show(j));
                break;
            case Kind::Number:
                if (!j.is_number()) bad(at, "expected a number, got " + show(j));
                break;
            case Kind::String:
                if (!j.is_string()) bad(at, "expected a string, got " + show(j));
                break;
            case Kind::Bool:
                if (!j.is_boolean()) bad(at, "expected true or false, got " + show(j));
                break;
            case Kind::Object:
                if (!j.is_object()) bad(at, "expected an object, got " + show(j));
                common(j, at);
                break;
            case Kind::Array:
                if (!j.is_array()) bad(at, "expected an array, got " + show(j));
                break;
            case Kind::Numbers:
            case Kind::Uints:
            case Kind::Strings: {
                if (!j.is_array()) bad(at, "expected an array, got " + show(j));
                const Kind e = k == Kind::Numbers ? Kind::Number : k == Kind::Uints ? Kind::Uint : Kind::String;
                for (std::size_t i = 0; i < j.size(); ++i) expect(j[i], e, at + "[" + std::to_string(i) + "]");
                break;
            }
            case Kind::TextureInfo:
                expect(j, Kind::Object, at);
                fields(j, at, {{"index", Kind::Uint}, {"texCoord", Kind::Uint}, {"scale", Kind::Number}, {"strength", Kind::Number}});
                if (auto e = j.find("extensions"); e != j.end() && e->contains("KHR_texture_transform"))
                    fields((*e)["KHR_texture_transform"], at + ".extensions.KHR_texture_transform",
                           {{"offset", Kind::Numbers}, {"rotation", Kind::Number}, {"scale", Kind::Numbers},
                            {"texCoord", Kind::Uint}});
                break;
        }
    }

    /// Properties every glTF object may have: name (string), extensions (object of objects).
    void common(const json& o, const std::string& at) const {
        if (auto it = o.find("name"); it != o.end()) expect(*it, Kind::String, at + ".name");
        if (auto it = o.find("extensions"); it != o.end()) {
            if (!it->is_object()) bad(at + ".extensions", "expected an object, got " + show(*it));
            for (auto e = it->begin(); e != it->end(); ++e) expect(e.value(), Kind::Object, at + ".extensions." + e.key());
        }
    }

    void fields(const json& o, const std::string& at, std::initializer_list<std::pair<const char*, Kind>> list) const {
        for (const auto& [key, kind] : list)
            if (auto it = o.find(key); it != o.end()) expect(*it, kind, at + "." + key);
    }

    /// A top-level array of objects: checks each with `each`.
    template <typename F>
    void arrayOf(const json& root, const char* key, F each) const {
        const auto it = root.find(key);
        if (it == root.end()) return;
        expect(*it, Kind::Array, key);
        for (std::size_t i = 0; i < it->size(); ++i) {
            const std::string at = std::string(key) + "[" + std::to_string(i) + "]";
            expect((*it)[i], Kind::Object, at);
            each((*it)[i], at);
        }
    }

private:
    static std::string show(const json& j) {
        std::string s = j.dump();
        if (s.size() > 40) s = s.substr(0, 40) + "...";
        return std::string(j.type_name()) + " " + s;
    }
    const std::string& path_;
};

}  // namespace

std::string_view glbJsonChunk(std::string_view bytes) {
    if (bytes.size() < 20 || bytes.compare(0, 4, "glTF") != 0) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);  // little endian, as every host prism runs on
    if (bytes.compare(16, 4, "JSON") != 0 || length > bytes.size() - 20) return {};
    return bytes.substr(20, length);
}

void checkGltfSchema(const std::string& path, std::string_view jsonText) {
    json root;
    try {
        root = json::parse(jsonText.begin(), jsonText.end());
    } catch (const json::exception& e) {
        fail(path, std::string("invalid JSON: ") + e.what());
    }
    const Checker c(path);
    c.expect(root, Kind::Object, "(root)");
    c.fields(root, "(root)", {{"scene", Kind::Uint}, {"asset", Kind::Object}, {"extensionsUsed", Kind::Strings},
                              {"extensionsRequired", Kind::Strings}});
    c.arrayOf(root, "scenes", [&](const json& s, const std::string& at) { c.fields(s, at, {{"nodes", Kind::Uints}}); });
    c.arrayOf(root, "nodes", [&](const json& n, const std::string& at) {
        c.fields(n, at, {{"children", Kind::Uints}, {"mesh", Kind::Uint}, {"camera", Kind::Uint}, {"skin", Kind::Uint},
                         {"matrix", Kind::Numbers}, {"rotation", Kind::Numbers}, {"scale", Kind::Numbers},
                         {"translation", Kind::Numbers}, {"weights", Kind::Numbers}});
    });
    c.arrayOf(root, "meshes", [&](const json& m, const std::string& at) {
        c.fields(m, at, {{"weights", Kind::Numbers}});
        const auto p = m.find("primitives");
        if (p == m.end()) c.bad(at, "a mesh needs \"primitives\"");
        c.expect(*p, Kind::Array, at + ".primitives");
        for (std::size_t i = 0; i < p->size(); ++i) {
            const std::string pa = at + ".primitives[" + std::to_string(i) + "]";
            const json& prim = (*p)[i];
            c.expect(prim, Kind::Object, pa);
            c.fields(prim, pa, {{"attributes", Kind::Object}, {"indices", Kind::Uint}, {"material", Kind::Uint},
                                {"mode", Kind::Uint}, {"targets", Kind::Array}});
            if (auto a = prim.find("attributes"); a != prim.end())
                for (auto e = a->begin(); e != a->end(); ++e)
                    c.expect(e.value(), Kind::Uint, pa + ".attributes." + e.key());
        }
    });
    c.arrayOf(root, "accessors", [&](const json& a, const std::string& at) {
        c.fields(a, at, {{"bufferView", Kind::Uint}, {"byteOffset", Kind::Uint}, {"componentType", Kind::Uint},
                         {"normalized", Kind::Bool}, {"count", Kind::Uint}, {"type", Kind::String},
                         {"max", Kind::Numbers}, {"min", Kind::Numbers}, {"sparse", Kind::Object}});
    });
    c.arrayOf(root, "bufferViews", [&](const json& v, const std::string& at) {
        c.fields(v, at, {{"buffer", Kind::Uint}, {"byteOffset", Kind::Uint}, {"byteLength", Kind::Uint},
                         {"byteStride", Kind::Uint}, {"target", Kind::Uint}});
    });
    c.arrayOf(root, "buffers", [&](const json& b, const std::string& at) {
        c.fields(b, at, {{"uri", Kind::String}, {"byteLength", Kind::Uint}});
    });
    c.arrayOf(root, "materials", [&](const json& m, const std::string& at) {
        c.fields(m, at, {{"pbrMetallicRoughness", Kind::Object}, {"normalTexture", Kind::TextureInfo},
                         {"occlusionTexture", Kind::TextureInfo}, {"emissiveTexture", Kind::TextureInfo},
                         {"emissiveFactor", Kind::Numbers}, {"alphaMode", Kind::String}, {"alphaCutoff", Kind::Number},
                         {"doubleSided", Kind::Bool}});
        if (auto p = m.find("pbrMetallicRoughness"); p != m.end())
            c.fields(*p, at + ".pbrMetallicRoughness",
                     {{"baseColorFactor", Kind::Numbers}, {"baseColorTexture", Kind::TextureInfo},
                      {"metallicFactor", Kind::Number}, {"roughnessFactor", Kind::Number},
                      {"metallicRoughnessTexture", Kind::TextureInfo}});
    });
    c.arrayOf(root, "textures", [&](const json& t, const std::string& at) {
        c.fields(t, at, {{"sampler", Kind::Uint}, {"source", Kind::Uint}});
    });
    c.arrayOf(root, "images", [&](const json& i, const std::string& at) {
        c.fields(i, at, {{"uri", Kind::String}, {"mimeType", Kind::String}, {"bufferView", Kind::Uint}});
    });
    c.arrayOf(root, "samplers", [&](const json& s, const std::string& at) {
        c.fields(s, at, {{"magFilter", Kind::Uint}, {"minFilter", Kind::Uint}, {"wrapS", Kind::Uint}, {"wrapT", Kind::Uint}});
    });
    c.arrayOf(root, "cameras", [&](const json& cam, const std::string& at) {
        c.fields(cam, at, {{"type", Kind::String}, {"perspective", Kind::Object}, {"orthographic", Kind::Object}});
    });
    c.arrayOf(root, "skins", [&](const json& s, const std::string& at) {
        c.fields(s, at, {{"joints", Kind::Uints}, {"skeleton", Kind::Uint}, {"inverseBindMatrices", Kind::Uint}});
    });
    c.arrayOf(root, "animations", [&](const json& a, const std::string& at) {
        c.fields(a, at, {{"channels", Kind::Array}, {"samplers", Kind::Array}});
    });
}

namespace {

/// The value of 0..63 of a base64 character, or -1.
int base64Value(char c) {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    return -1;
}

/// The media types tinygltf's data: URI decoder accepts (any other stops it with a vaguer message).
bool tinygltfDecodesDataUri(std::string_view type) {
    for (const char* t : {"application/octet-stream", "image/jpeg", "image/png", "image/bmp", "image/gif", "text/plain",
                          "application/gltf-buffer"})
        if (type == t) return true;
    return false;
}

}  // namespace

std::vector<GltfImageSource> checkGltfImages(const std::string& path, std::string_view jsonText) {
    const json root = json::parse(jsonText.begin(), jsonText.end(), nullptr, /*allow_exceptions=*/false);
    std::vector<GltfImageSource> out;
    if (!root.is_object() || !root.contains("images") || !root["images"].is_array()) return out;
    const Checker c(path);
    // An index into a top-level array, or null (a missing array or a bad index: that is reported where the
    // index is).
    auto element = [&](const char* array, const json& index) -> const json* {
        if (!index.is_number_unsigned() || !root.contains(array) || !root[array].is_array()) return nullptr;
        const json& a = root[array];
        return index.get<std::uint64_t>() < a.size() ? &a[std::size_t(index.get<std::uint64_t>())] : nullptr;
    };
    const json& images = root["images"];
    for (std::size_t i = 0; i < images.size(); ++i) {
        const std::string at = "images[" + std::to_string(i) + "]";
        const json& img = images[i];
        GltfImageSource src;
        if (!img.is_object()) {
            out.push_back(src);
            continue;  // the schema check reports it
        }
        if (auto m = img.find("mimeType"); m != img.end() && m->is_string()) src.mimeType = m->get<std::string>();
        if (auto bv = img.find("bufferView"); bv != img.end()) {
            src.embedded = true;
            src.where = at + ".bufferView";
            if (!bv->is_number_unsigned()) c.bad(src.where, "expected a non-negative integer");
            const json* view = element("bufferViews", *bv);
            if (!view || !view->is_object())
                c.bad(src.where, "bufferView " + bv->dump() + " does not exist");
            const std::string va = "bufferViews[" + bv->dump() + "]";
            const json* buffer = view->contains("buffer") ? element("buffers", (*view)["buffer"]) : nullptr;
            if (!buffer || !buffer->is_object()) c.bad(va + ".buffer", "the image's buffer does not exist");
            auto number = [](const json& o, const char* key) -> std::uint64_t {
                const auto it = o.find(key);
                return it != o.end() && it->is_number_unsigned() ? it->get<std::uint64_t>() : 0;
            };
            const std::uint64_t offset = number(*view, "byteOffset"), length = number(*view, "byteLength");
            const std::uint64_t size = number(*buffer, "byteLength");
            if (length == 0) c.bad(src.where, "the image's " + va + " is empty (byteLength 0)");
            if (offset > size || length > size - offset)
                c.bad(src.where, "the image's " + va + " (byteOffset " + std::to_string(offset) + " + byteLength " +
                                     std::to_string(length) + ") runs past the end of its buffer (" + std::to_string(size) +
                                     " bytes)");
        } else if (auto u = img.find("uri"); u != img.end() && u->is_string() && u->get<std::string>().rfind("data:", 0) == 0) {
            src.embedded = true;
            src.where = at + ".uri";
            const std::string& uri = u->get_ref<const std::string&>();
            const std::size_t comma = uri.find(',');
            if (comma == std::string::npos) c.bad(src.where, "a data: URI without ',' before its data");
            const std::string_view header(uri.data() + 5, comma - 5);  // after "data:"
            const std::size_t semi = header.find(';');
            if (semi == std::string_view::npos || header.substr(semi) != ";base64")
                c.bad(src.where, "only base64 data: URIs are supported (\"data:image/png;base64,...\")");
            const std::string type(header.substr(0, semi));
            if (!tinygltfDecodesDataUri(type))
                c.bad(src.where, "data: URI of type '" + type + "': embedded images must be image/png or image/jpeg");
            if (type != "application/octet-stream" || src.mimeType.empty()) src.mimeType = type;
            // The base64 text: complete groups of 4 characters, '=' padding only at the end.
            const std::string_view data(uri.data() + comma + 1, uri.size() - comma - 1);
            std::size_t end = data.size();
            for (int pad = 0; pad < 2 && end > 0 && data[end - 1] == '='; ++pad) --end;
            if (end == 0) c.bad(src.where, "the data: URI holds no bytes (a zero-size image)");
            for (std::size_t k = 0; k < end; ++k)
                if (base64Value(data[k]) < 0)
                    c.bad(src.where, "character " + quote(data.substr(k, 1)) + " at offset " + std::to_string(k) +
                                         " of the base64 data is not base64");
            if (data.size() % 4 != 0)
                c.bad(src.where, "the base64 data is truncated (" + std::to_string(data.size()) +
                                     " characters, not a multiple of 4)");
        }
        out.push_back(src);
    }
    return out;
}

std::vector<GltfExternalFile> gltfExternalFiles(std::string_view jsonText) {
    const json root = json::parse(jsonText.begin(), jsonText.end(), nullptr, /*allow_exceptions=*/false);
    std::vector<GltfExternalFile> out;
    if (!root.is_object()) return out;
    for (const char* array : {"buffers", "images"}) {
        const auto a = root.find(array);
        if (a == root.end() || !a->is_array()) continue;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const json& e = (*a)[i];
            if (!e.is_object()) continue;
            const auto u = e.find("uri");
            if (u == e.end() || !u->is_string() || u->get_ref<const std::string&>().rfind("data:", 0) == 0) continue;
            out.push_back({std::string(array) + "[" + std::to_string(i) + "].uri", u->get<std::string>(),
                           std::string_view(array) == "images"});
        }
    }
    return out;
}

namespace {
int hexDigit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}
}  // namespace

std::string uriDecode(std::string_view uri, const std::string& path, const std::string& where) {
    std::string out;
    out.reserve(uri.size());
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] != '%') {
            out += uri[i];  // '+' included: it is a literal character in a URI path (RFC 3986, 2.2)
            continue;
        }
        const int hi = i + 1 < uri.size() ? hexDigit(uri[i + 1]) : -1;
        const int lo = i + 2 < uri.size() ? hexDigit(uri[i + 2]) : -1;
        if (hi < 0 || lo < 0)
            throw Error(path + ": " + where + ": the URI '" + std::string(uri) + "' has a bad percent escape '" +
                        std::string(uri.substr(i, 3)) + "' at character " + std::to_string(i + 1) +
                        " ('%' must be followed by two hexadecimal digits, RFC 3986 2.1; write '%25' for a '%')");
        if (hi == 0 && lo == 0)
            throw Error(path + ": " + where + ": the URI '" + std::string(uri) +
                        "' holds '%00' (a NUL byte), which no file name can hold");
        out += char((hi << 4) | lo);
        i += 2;
    }
    return out;
}

std::string tinygltfRequestPath(std::string_view uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') out += ' ';
        else if (uri[i] == '%' && i + 2 < uri.size()) {
            const int hi = hexDigit(uri[i + 1]), lo = hexDigit(uri[i + 2]);
            out += char(((hi < 0 ? 0 : hi) << 4) | (lo < 0 ? 0 : lo));
            i += 2;
        } else out += uri[i];
    }
    return out;
}

}  // namespace prism::import_detail
