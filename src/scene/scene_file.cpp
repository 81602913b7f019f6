// The JSON scene reader: nlohmann::json for the syntax, a hand-written validator for the
// meaning, so every message can say where (the JSON path) and what was expected.
#include "prism/scene/scene_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include <nlohmann/json.hpp>

#include "prism/geometry/bspline.h"
#include "prism/geometry/normals.h"
#include "prism/geometry/patch.h"
#include "prism/geometry/primitives.h"
#include "prism/geometry/teapot.h"
#include "prism/scene/import.h"
#include "prism/scene/import_range.h"
#include "prism/scene/texturing.h"
#include "prism/util/error.h"
#include "prism/util/input_file.h"
#include "prism/util/path.h"

namespace prism {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diag = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

/// Shared state of one load: the file stack (to refuse a scene that includes itself) and the
/// materials by name.
struct Loader {
    std::vector<std::string> fileStack;
    SceneFile out;
    std::map<std::string, int> materialIndex;
    std::map<std::string, std::shared_ptr<const Mesh>> meshCache;
    int depth = 0;
    SceneLimits limits;
    std::size_t triangles = 0;  ///< so far, all objects (an instanced mesh counts each time)
    bool allowOutsidePaths = false;  ///< SceneLimits::allowOutsidePaths or the file's "allow_outside_paths"
    TextureBudget textures;          ///< every texture of the load, against SceneLimits::maxTextureBytes
};

/// A JSON value with its location, for messages.
struct Node {
    const json& j;
    std::string path;  ///< JSON pointer, e.g. /objects/2/transform
    const std::string& file;

    [[noreturn]] void fail(const std::string& what) const {
        throw Error(file + ": " + (path.empty() ? "/" : path) + ": " + what);
    }
    Node operator[](const std::string& key) const { return {j.at(key), path + "/" + key, file}; }
    Node at(std::size_t i) const { return {j.at(i), path + "/" + std::to_string(i), file}; }
    bool has(const std::string& key) const { return j.is_object() && j.contains(key); }

    void requireObject(const char* what) const {
        if (!j.is_object()) fail(std::string("expected ") + what + " (a JSON object), got " + j.type_name());
    }
    /// Unknown keys are errors, with the nearest known key as a suggestion.
    void allowKeys(std::initializer_list<const char*> keys) const {
        for (auto it = j.begin(); it != j.end(); ++it) {
            bool ok = false;
            std::string best;
            std::size_t bestD = 1000;
            for (const char* k : keys) {
                if (it.key() == k) { ok = true; break; }
                const std::size_t d = editDistance(it.key(), k);
                if (d < bestD) { bestD = d; best = k; }
            }
            if (!ok) {
                std::string msg = "unknown key '" + it.key() + "'";
                if (bestD <= std::max<std::size_t>(2, it.key().size() / 3)) msg += " (did you mean '" + best + "'?)";
                else {
                    msg += " (known keys:";
                    for (const char* k : keys) msg += std::string(" ") + k;
                    msg += ")";
                }
                Node{it.value(), path + "/" + it.key(), file}.fail(msg);
            }
        }
    }
    double number() const {
        if (!j.is_number()) fail(std::string("expected a number, got ") + j.type_name());
        const double v = j.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        // Every value ends up in a float; one beyond its range would become infinity there.
        if (std::fabs(v) > double(std::numeric_limits<float>::max()))
            fail("the number " + fmt(v) + " does not fit a float (at most " +
                 fmt(double(std::numeric_limits<float>::max())) + " in magnitude)");
        return v;
    }
    double number(double lo, double hi) const {
        const double v = number();
        if (v < lo || v > hi) fail("expected a number in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
        return v;
    }
    int integer(int lo, int hi) const {
        if (!j.is_number_integer()) fail(std::string("expected an integer, got ") + j.type_name());
        const auto v = j.get<long long>();
        if (v < lo || v > hi) fail("expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
        return int(v);
    }
    bool boolean() const {
        if (!j.is_boolean()) fail(std::string("expected true or false, got ") + j.type_name());
        return j.get<bool>();
    }
    std::string string() const {
        if (!j.is_string()) fail(std::string("expected a string, got ") + j.type_name());
        return j.get<std::string>();
    }
    std::vector<double> numbers(std::size_t n) const {
        if (!j.is_array() || j.size() != n) fail("expected an array of " + std::to_string(n) + " numbers");
        std::vector<double> v;
        for (std::size_t i = 0; i < n; ++i) v.push_back(at(i).number());
        return v;
    }
    Vec3 vec3() const {
        const auto v = numbers(3);
        return {float(v[0]), float(v[1]), float(v[2])};
    }
    Vec3 color() const {
        const Vec3 c = vec3();
        if (c.x < 0 || c.y < 0 || c.z < 0) fail("colour components must be >= 0");
        return c;
    }
    template <typename E>
    E choice(std::initializer_list<std::pair<const char*, E>> options) const {
        const std::string s = string();
        std::string names;
        for (const auto& [name, value] : options) {
            if (s == name) return value;
            names += std::string(names.empty() ? "" : ", ") + name;
        }
        fail("'" + s + "' is not one of " + names);
    }
    static std::string fmt(double v) {
        std::ostringstream ss;
        ss << v;
        return ss.str();
    }
};

/// Counts `n` more triangles against the limit, before the object is built.
void addTriangles(Loader& L, std::size_t n, const Node& at) {
    if (n > L.limits.maxTriangles || L.triangles > L.limits.maxTriangles - n)
        at.fail("the scene would hold more than " + std::to_string(L.limits.maxTriangles) +
                " triangles (the limit; prism render --max-triangles raises it)");
    L.triangles += n;
}

/// Parses JSON text of the file `path`: a syntax error names the line and column; a key that
/// appears twice in one object (JSON parsers keep one of them silently) is an error naming the
/// JSON path; a number too large for a double is an error, not an exception of the parser's.
json parseJson(const std::string& text, const std::string& path) {
    json parsed;
    try {
        parsed = json::parse(text);
    } catch (const json::parse_error& e) {
        // Turn the byte offset into a line and column.
        std::size_t line = 1, col = 1;
        for (std::size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
            if (text[i] == '\n') { ++line; col = 1; }
            else ++col;
        }
        std::string what = e.what();
        const auto colon = what.find(": ", what.find("parse error"));
        throw Error(path + ":" + std::to_string(line) + ":" + std::to_string(col) + ": invalid JSON" +
                    (colon != std::string::npos ? what.substr(colon) : ": " + what));
    } catch (const json::exception& e) {  // e.g. out_of_range.406: a number too large for a double
        throw Error(path + ": invalid JSON: " + e.what());
    }
    // The keys of every object, in a second pass over the text (a SAX pass without a DOM: nlohmann's
    // parse callback re-scans an array at the end of each of its objects, quadratic in a scene of
    // 100000 objects).
    struct Keys : json::json_sax_t {
        struct Frame {
            bool object;
            std::set<std::string> keys;
            std::string key;
            std::size_t index = 0;
        };
        const std::string& path;
        std::vector<Frame> stack;
        explicit Keys(const std::string& p) : path(p) {}
        std::string pointer() const {
            std::string p;
            for (std::size_t k = 0; k + 1 < stack.size(); ++k)
                p += "/" + (stack[k].object ? stack[k].key : std::to_string(stack[k].index));
            return p;
        }
        bool element() {  // one more element of the enclosing array
            if (!stack.empty() && !stack.back().object) ++stack.back().index;
            return true;
        }
        bool null() override { return element(); }
        bool boolean(bool) override { return element(); }
        bool number_integer(number_integer_t) override { return element(); }
        bool number_unsigned(number_unsigned_t) override { return element(); }
        bool number_float(number_float_t, const string_t&) override { return element(); }
        bool string(string_t&) override { return element(); }
        bool binary(binary_t&) override { return element(); }
        bool start_object(std::size_t) override {
            stack.push_back({true, {}, {}, 0});
            return true;
        }
        bool key(string_t& k) override {
            Frame& f = stack.back();
            f.key = k;
            if (!f.keys.insert(f.key).second)
                throw Error(path + ": " + (stack.size() > 1 ? pointer() : std::string("/")) + ": the key '" + f.key +
                            "' appears twice in one object (JSON keys must be unique)");
            return true;
        }
        bool end_object() override {
            stack.pop_back();
            return element();
        }
        bool start_array(std::size_t) override {
            stack.push_back({false, {}, {}, 0});
            return true;
        }
        bool end_array() override {
            stack.pop_back();
            return element();
        }
        bool parse_error(std::size_t, const std::string&, const json::exception&) override { return false; }
    } keys(path);
    json::sax_parse(text, &keys);
    return parsed;
}

/// A file named by a scene file (a mesh, a texture, an include): inside the scene file's folder
/// unless outside paths are allowed (resolveReference).
std::string resolvePath(const Node& n, const Loader& L) {
    const std::string asset = n.string();
    if (asset.empty()) n.fail("the file name is empty");
    return resolveReference(n.file, asset, L.allowOutsidePaths, n.path);
}

// ---- transforms ------------------------------------------------------------------------------
Mat4d transformOf(const Node& n) {
    // Either one step object or a list of steps applied left to right like OpenGL calls.
    if (n.j.is_array()) {
        Mat4d m;
        for (std::size_t i = 0; i < n.j.size(); ++i) m = m * transformOf(n.at(i));
        return m;
    }
    n.requireObject("a transform step such as {\"translate\": [x, y, z]}");
    if (n.j.size() != 1) n.fail("a transform step has exactly one key: translate, rotate, euler, scale or matrix");
    n.allowKeys({"translate", "rotate", "euler", "scale", "matrix"});
    try {
        if (n.has("translate")) {
            const auto v = n["translate"].numbers(3);
            return translate(Vec3d(v[0], v[1], v[2]));
        }
        if (n.has("scale")) {
            const Node s = n["scale"];
            if (s.j.is_number()) return scale(Vec3d(s.number()));
            const auto v = s.numbers(3);
            return scale(Vec3d(v[0], v[1], v[2]));
        }
        if (n.has("rotate")) {
            const Node r = n["rotate"];
            r.requireObject("{\"angle\": degrees, \"axis\": [x, y, z]}");
            r.allowKeys({"angle", "axis"});
            if (!r.has("angle") || !r.has("axis")) r.fail("rotate needs \"angle\" (degrees) and \"axis\"");
            const auto a = r["axis"].numbers(3);
            return rotate(r["angle"].number(), Vec3d(a[0], a[1], a[2]));
        }
        if (n.has("euler")) {
            // Euler angles in degrees, applied x first, then y, then z: R = Rz * Ry * Rx.
            const auto e = n["euler"].numbers(3);
            return rotateZ(e[2]) * rotateY(e[1]) * rotateX(e[0]);
        }
        const auto v = n["matrix"].numbers(16);
        // Written in reading order, row by row, as the textbooks print matrices.
        Mat4d m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m(r, c) = v[std::size_t(r * 4 + c)];
        if (m(3, 0) != 0 || m(3, 1) != 0 || m(3, 2) != 0 || m(3, 3) != 1)
            n["matrix"].fail("a modeling matrix must be affine: its last row must be 0, 0, 0, 1");
        return m;
    } catch (const Error& e) {
        const std::string what = e.what();
        if (what.rfind(n.file + ":", 0) == 0) throw;
        n.fail(what);
    }
}

// ---- textures ----------------------------------------------------------------------------------
Vec4 rgbaOf(const Node& n) {
    if (!n.j.is_array() || (n.j.size() != 3 && n.j.size() != 4)) n.fail("expected a colour [r, g, b] or [r, g, b, a]");
    Vec4 c{0, 0, 0, 1};
    for (std::size_t i = 0; i < n.j.size(); ++i) c[int(i)] = float(n.at(i).number(0, 1));
    return c;
}

template <typename E, typename F>
E namedValue(const Node& n, F fromName, const char* names) {
    const std::string v = n.string();
    const auto e = fromName(v);
    if (!e) n.fail("'" + v + "' is not one of " + names);
    return *e;
}

/// A material's "texture": the image (a file or a procedural pattern) and its parameters, added
/// to scene.textures; returns its index.
int textureOf(const Node& n, Loader& L) {
    Scene& scene = L.out.scene;
    n.requireObject("a texture, e.g. {\"file\": \"wood.png\"} or {\"procedural\": \"checker\"}");
    n.allowKeys({"file", "procedural", "size", "cells", "colors", "wrap", "wrap_s", "wrap_t", "border", "filter",
                 "min_filter", "mag_filter", "anisotropy", "env", "env_color", "srgb"});
    if (n.has("file") == n.has("procedural")) n.fail("a texture needs exactly one of \"file\" and \"procedural\"");
    TextureSource src;
    src.maxSize = L.limits.maxTextureSize;
    src.budget = &L.textures;
    if (n.has("file")) {
        src.file = resolvePath(n["file"], L);
        if (n.has("size") || n.has("cells") || n.has("colors"))
            n.fail("\"size\", \"cells\" and \"colors\" are for procedural textures");
    } else {
        src.procedural = n["procedural"].string();
        if (!isProceduralTextureName(src.procedural))
            n["procedural"].fail("'" + src.procedural + "' is not one of checker, grid, uvtest");
        if (n.has("size")) src.size = n["size"].integer(1, 8192);
        if (n.has("cells")) src.cells = n["cells"].integer(1, src.size);
        if (n.has("colors")) {
            const Node c = n["colors"];
            if (!c.j.is_array() || c.j.size() != 2) c.fail("expected two colours [[r, g, b], [r, g, b]]");
            src.color0 = rgbaOf(c.at(0));
            src.color1 = rgbaOf(c.at(1));
        }
    }
    if (n.has("srgb")) src.space = n["srgb"].boolean() ? ColorSpace::Srgb : ColorSpace::Linear;
    TextureMap map;
    if (!src.file.empty()) L.out.inputFiles.push_back(src.file);
    try {
        map.texture = std::make_shared<const Texture>(makeTexture(src));
    } catch (const Error& e) {
        n[n.has("file") ? "file" : "procedural"].fail(e.what());
    }
    Sampler& s = map.sampler;
    if (n.has("wrap")) s.wrapS = s.wrapT = namedValue<Wrap>(n["wrap"], wrapFromName, wrapNames());
    if (n.has("wrap_s")) s.wrapS = namedValue<Wrap>(n["wrap_s"], wrapFromName, wrapNames());
    if (n.has("wrap_t")) s.wrapT = namedValue<Wrap>(n["wrap_t"], wrapFromName, wrapNames());
    if (n.has("border")) s.borderColor = rgbaOf(n["border"]);
    if (n.has("filter") && !applyFilterPreset(n["filter"].string(), s))
        n["filter"].fail("'" + n["filter"].string() + "' is not one of " + filterPresetNames());
    if (n.has("min_filter")) s.minFilter = namedValue<Filter>(n["min_filter"], filterFromName, filterNames());
    if (n.has("mag_filter")) {
        s.magFilter = namedValue<Filter>(n["mag_filter"], filterFromName, "nearest, linear");
        if (s.magFilter != Filter::Nearest && s.magFilter != Filter::Linear)
            n["mag_filter"].fail("magnification is nearest or linear");
    }
    if (n.has("anisotropy")) s.maxAnisotropy = float(n["anisotropy"].number(1, 16));
    if (n.has("env")) map.env = namedValue<TexEnv>(n["env"], texEnvFromName, texEnvNames());
    if (n.has("env_color")) map.envColor = n["env_color"].color();
    scene.textures.push_back(std::move(map));
    return int(scene.textures.size()) - 1;
}

// ---- materials and lights --------------------------------------------------------------------
Material materialOf(const Node& n, Loader& L) {
    n.requireObject("a material");
    n.allowKeys({"ambient", "diffuse", "specular", "emission", "shininess", "reflectivity", "transparency", "ior",
                 "texture", "double_sided", "opacity", "alpha_mode", "alpha_cutoff"});
    Material m;
    if (n.has("texture")) m.texture = textureOf(n["texture"], L);
    if (n.has("ambient")) m.ambient = n["ambient"].color();
    if (n.has("diffuse")) m.diffuse = n["diffuse"].color();
    if (n.has("specular")) m.specular = n["specular"].color();
    if (n.has("emission")) m.emission = n["emission"].color();
    if (n.has("shininess")) m.shininess = float(n["shininess"].number(0, 128));
    if (n.has("reflectivity")) m.reflectivity = float(n["reflectivity"].number(0, 1));
    if (n.has("transparency")) m.transparency = float(n["transparency"].number(0, 1));
    if (n.has("ior")) m.ior = float(n["ior"].number(1e-3, 10));
    if (n.has("double_sided")) m.doubleSided = n["double_sided"].boolean();
    // Alpha (shading/blend.h): "opacity" below 1 blends unless "alpha_mode" says otherwise.
    if (n.has("opacity")) m.opacity = float(n["opacity"].number(0, 1));
    if (n.has("alpha_mode"))
        m.alphaMode = n["alpha_mode"].choice<AlphaMode>(
            {{"opaque", AlphaMode::Opaque}, {"mask", AlphaMode::Mask}, {"blend", AlphaMode::Blend}});
    else if (m.opacity < 1)
        m.alphaMode = AlphaMode::Blend;
    if (n.has("alpha_cutoff")) m.alphaCutoff = float(n["alpha_cutoff"].number(0, 1));
    return m;
}

void readLight(const Node& n, Scene& scene) {
    n.requireObject("a light");
    if (!n.has("type")) n.fail("a light needs a \"type\": point, directional, spot or ambient");
    const std::string type = n["type"].string();
    if (type == "ambient") {
        n.allowKeys({"type", "color"});
        scene.lightModel.ambient = n.has("color") ? n["color"].color() : Vec3(0.2f);
        return;
    }
    Light l;
    if (type == "directional") {
        n.allowKeys({"type", "direction", "color", "specular", "ambient"});
        if (!n.has("direction")) n.fail("a directional light needs \"direction\" (the direction it shines in)");
        const Vec3 d = n["direction"].vec3();
        if (length(d) == 0) n["direction"].fail("the direction must not be zero");
        l.position = {-d, 0};  // OpenGL stores the direction towards the light
    } else if (type == "point" || type == "spot") {
        if (type == "point") n.allowKeys({"type", "position", "color", "specular", "ambient", "attenuation"});
        else n.allowKeys({"type", "position", "direction", "cutoff", "exponent", "color", "specular", "ambient", "attenuation"});
        if (!n.has("position")) n.fail("a " + type + " light needs \"position\"");
        l.position = {n["position"].vec3(), 1};
        if (type == "spot") {
            if (!n.has("direction")) n.fail("a spot light needs \"direction\"");
            l.spotDirection = n["direction"].vec3();
            if (length(l.spotDirection) == 0) n["direction"].fail("the direction must not be zero");
            l.spotCutoff = n.has("cutoff") ? float(n["cutoff"].number(0, 90)) : 30.0f;
            l.spotExponent = n.has("exponent") ? float(n["exponent"].number(0, 128)) : 0.0f;
        }
        if (n.has("attenuation")) {
            const auto a = n["attenuation"].numbers(3);
            if (a[0] < 0 || a[1] < 0 || a[2] < 0 || (a[0] == 0 && a[1] == 0 && a[2] == 0))
                n["attenuation"].fail("[kc, kl, kq] must be >= 0 and not all 0");
            l.constantAttenuation = float(a[0]);
            l.linearAttenuation = float(a[1]);
            l.quadraticAttenuation = float(a[2]);
        }
    } else {
        n["type"].fail("'" + type + "' is not a light type (point, directional, spot, ambient)");
    }
    if (n.has("color")) l.diffuse = l.specular = n["color"].color();
    if (n.has("specular")) l.specular = n["specular"].color();
    if (n.has("ambient")) l.ambient = n["ambient"].color();
    scene.lights.push_back(l);
}

void readCamera(const Node& n, Camera& c) {
    n.requireObject("a camera");
    n.allowKeys({"eye", "target", "up", "fovy", "near", "far", "ortho"});
    if (n.has("eye")) c.eye = n["eye"].vec3();
    if (n.has("target")) c.target = n["target"].vec3();
    if (n.has("up")) c.up = n["up"].vec3();
    if (n.has("fovy")) c.fovy = float(n["fovy"].number(1e-3, 179.999));
    if (n.has("near")) c.near = float(n["near"].number());
    if (n.has("far")) c.far = float(n["far"].number());
    if (n.has("ortho")) c.orthoHalfHeight = float(n["ortho"].number(1e-9, 1e30));
    // As prism render checks it: info and render must judge a scene file the same way.
    if (!(c.near < c.far))
        n.fail("the near plane (" + Node::fmt(c.near) + ") must be closer than the far plane (" + Node::fmt(c.far) + ")");
    try {
        (void)c.view();
        (void)c.projection(1.0f);
    } catch (const Error& e) {
        n.fail(e.what());
    }
}

/// "fog": glFog's state; giving the object turns fog on (GL_EXP, OpenGL's default mode, unless
/// "mode" says otherwise).
void readFog(const Node& n, Fog& fog) {
    n.requireObject("fog settings");
    n.allowKeys({"mode", "color", "start", "end", "density"});
    fog.mode = FogMode::Exp;
    if (n.has("mode"))
        fog.mode = n["mode"].choice<FogMode>(
            {{"off", FogMode::Off}, {"linear", FogMode::Linear}, {"exp", FogMode::Exp}, {"exp2", FogMode::Exp2}});
    if (n.has("color")) fog.color = n["color"].color();
    if (n.has("start")) fog.start = float(n["start"].number());
    if (n.has("end")) fog.end = float(n["end"].number());
    if (n.has("density")) fog.density = float(n["density"].number(0, 1e30));
    try {
        checkFog(fog);
    } catch (const Error& e) {
        n.fail(e.what());
    }
}

/// The rasterizer's shadow maps: {"filter": "none" | "pcf", "pcf_size": N, "resolution": N,
/// "bias": B, "slope_bias": S}, each key optional.
void readShadowMap(const Node& n, ShadowMapSettings& s) {
    n.requireObject("shadow map settings");
    n.allowKeys({"filter", "pcf_size", "resolution", "bias", "slope_bias"});
    if (n.has("filter")) s.filter = n["filter"].choice<ShadowFilter>({{"none", ShadowFilter::None}, {"pcf", ShadowFilter::Pcf}});
    if (n.has("pcf_size")) s.pcfSize = n["pcf_size"].integer(1, kMaxPcfSize);
    if (n.has("resolution")) s.resolution = n["resolution"].integer(1, kMaxShadowResolution);
    if (n.has("bias")) s.bias = float(n["bias"].number(0, 1e30));
    if (n.has("slope_bias")) s.slopeBias = float(n["slope_bias"].number(0, 1e30));
    try {
        checkShadowMapSettings(s);
    } catch (const Error& e) {
        n.fail(e.what());
    }
}

void readRender(const Node& n, SceneFile& f) {
    n.requireObject("render settings");
    n.allowKeys({"width", "height", "renderer", "shade", "cull", "samples", "background", "wireframe", "two_sided",
                 "shadows", "shadow_map", "bounces", "fog", "transparency"});
    RenderSettings& s = f.settings;
    if (n.has("width")) { s.width = n["width"].integer(1, 16384); f.hasResolution = true; }
    if (n.has("height")) { s.height = n["height"].integer(1, 16384); f.hasResolution = true; }
    if (n.has("renderer"))
        f.renderer = n["renderer"].choice<RendererKind>({{"raster", RendererKind::Raster}, {"raycast", RendererKind::Raycast}});
    if (n.has("shade"))
        s.shade = n["shade"].choice<ShadeMode>({{"flat", ShadeMode::Flat}, {"gouraud", ShadeMode::Gouraud}, {"phong", ShadeMode::Phong}});
    if (n.has("cull"))
        s.cull = n["cull"].choice<CullMode>({{"back", CullMode::Back}, {"front", CullMode::Front}, {"none", CullMode::None}});
    if (n.has("samples")) s.samples = n["samples"].integer(1, 64);
    if (n.has("wireframe")) s.wireframe = n["wireframe"].boolean();
    if (n.has("shadows")) s.shadows = n["shadows"].boolean();
    if (n.has("shadow_map")) readShadowMap(n["shadow_map"], s.shadowMap);
    if (n.has("bounces")) s.bounces = n["bounces"].integer(0, 16);
    if (n.has("background")) f.scene.background = n["background"].color();
    if (n.has("two_sided")) f.scene.lightModel.twoSided = n["two_sided"].boolean();
    if (n.has("fog")) readFog(n["fog"], f.scene.fog);
    if (n.has("transparency"))
        s.transparency = n["transparency"].choice<TransparencyMode>(
            {{"sorted", TransparencyMode::Sorted}, {"unsorted", TransparencyMode::Unsorted}, {"oit", TransparencyMode::Oit}});
}

// ---- objects ----------------------------------------------------------------------------------
int materialRef(const Node& n, Loader& L) {
    if (n.j.is_string()) {
        const std::string name = n.string();
        const auto it = L.materialIndex.find(name);
        if (it == L.materialIndex.end()) {
            std::string best;
            std::size_t bestD = 1000;
            for (const auto& [k, v] : L.materialIndex)
                if (editDistance(k, name) < bestD) { bestD = editDistance(k, name); best = k; }
            n.fail("no material named '" + name + "'" + (bestD <= 3 ? " (did you mean '" + best + "'?)" : ""));
        }
        return it->second;
    }
    L.out.scene.materials.push_back(materialOf(n, L));
    return int(L.out.scene.materials.size()) - 1;
}

bool isTranslateUniformScale(const Mat4d& m, double& s) {
    const Vec3d c0 = m.c[0].xyz(), c1 = m.c[1].xyz(), c2 = m.c[2].xyz();
    s = c0.x;
    auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
    return s > 0 && near(c1.y, s) && near(c2.z, s) && near(c0.y, 0) && near(c0.z, 0) && near(c1.x, 0) &&
           near(c1.z, 0) && near(c2.x, 0) && near(c2.y, 0);
}

void readObjects(const Node& list, const Mat4d& parent, Loader& L, const std::string& file);

// ---- curves and patches ------------------------------------------------------------------------
/// Control points: an array of [x, y, z] (or [x, y], z = 0), mapped by the object's transform.
std::vector<Vec3d> controlPointsOf(const Node& n, const Mat4d& model, std::size_t minCount) {
    if (!n.j.is_array()) n.fail("expected an array of control points [x, y, z]");
    if (n.j.size() < minCount)
        n.fail("expected at least " + std::to_string(minCount) + " control points, got " + std::to_string(n.j.size()));
    std::vector<Vec3d> pts;
    for (std::size_t i = 0; i < n.j.size(); ++i) {
        const Node p = n.at(i);
        if (!p.j.is_array() || (p.j.size() != 2 && p.j.size() != 3)) p.fail("expected a point [x, y, z] or [x, y]");
        const double z = p.j.size() == 3 ? p.at(2).number() : 0.0;
        pts.push_back(transformPoint(model, Vec3d(p.at(0).number(), p.at(1).number(), z)));
    }
    return pts;
}

std::vector<double> numberList(const Node& n) {
    if (!n.j.is_array()) n.fail("expected an array of numbers");
    std::vector<double> v;
    for (std::size_t i = 0; i < n.j.size(); ++i) v.push_back(n.at(i).number());
    return v;
}

/// An integer or a pair [u, v] of integers (subdivisions, degrees, sizes per direction).
std::pair<int, int> intPair(const Node& n, int lo, int hi) {
    if (n.j.is_array()) {
        if (n.j.size() != 2) n.fail("expected an integer or [u, v]");
        return {n.at(0).integer(lo, hi), n.at(1).integer(lo, hi)};
    }
    const int v = n.integer(lo, hi);
    return {v, v};
}

/// Runs f; a prism::Error from the geometry library gets the JSON path of `n` in front.
template <typename F>
void withPath(const Node& n, F&& f) {
    try {
        f();
    } catch (const Error& e) {
        n.fail(e.what());
    }
}

/// The control net of a patch: "points" with "size": [columns (along u), rows (along v)]; 16
/// points without a size are a bicubic 4 x 4 net.
std::pair<int, int> patchSize(const Node& n, std::size_t pointCount) {
    if (n.has("size")) return intPair(n["size"], 2, 64);
    if (pointCount == 16) return {4, 4};
    n.fail("a patch needs \"size\": [columns, rows] unless it has 16 points (a bicubic 4 x 4 net)");
}

/// "control_net": true or a colour: the net's rows and columns as anti-aliased polylines
/// (world space), drawn depth-tested with the surface.
void addControlNet(const Node& key, const std::vector<Vec3d>& pts, int countU, int countV, const Mat4d& model,
                   Scene& scene) {
    Vec3 color(0.95f, 0.8f, 0.35f);
    if (key.j.is_array()) color = key.color();
    else if (!key.boolean()) return;
    auto line = [&](int i0, int j0, int di, int dj, int count) {
        Polyline pl;
        for (int k = 0; k < count; ++k)
            pl.points.emplace_back(transformPoint(model, pts[std::size_t((j0 + k * dj) * countU + i0 + k * di)]));
        pl.color = color;
        pl.antialiased = true;
        scene.polylines.push_back(std::move(pl));
    };
    for (int j = 0; j < countV; ++j) line(0, j, 1, 0, countU);
    for (int i = 0; i < countU; ++i) line(i, 0, 0, 1, countV);
}

void readCurve(const Node& n, const Mat4d& model, Scene& scene) {
    n.allowKeys({"type", "name", "transform", "kind", "points", "degree", "knots", "weights", "closed", "color",
                 "width", "antialiased", "control_polygon", "construction_u", "tolerance"});
    SceneCurve c;
    if (n.has("kind"))
        c.kind = n["kind"].choice<SceneCurve::Kind>({{"bezier", SceneCurve::Kind::Bezier},
                                                     {"rational", SceneCurve::Kind::Rational},
                                                     {"bspline", SceneCurve::Kind::BSpline}});
    if (!n.has("points")) n.fail("a curve needs \"points\": its control points [[x, y, z], ...]");
    c.points = controlPointsOf(n["points"], model, 2);
    const bool bspline = c.kind == SceneCurve::Kind::BSpline;
    for (const char* key : {"degree", "knots", "closed"})
        if (n.has(key) && !bspline) n[key].fail(std::string("\"") + key + "\" belongs to B-splines: set \"kind\": \"bspline\"");
    if (n.has("weights") && c.kind != SceneCurve::Kind::Rational)
        n["weights"].fail("weights make a curve rational: set \"kind\": \"rational\"");
    if (c.kind == SceneCurve::Kind::Rational) {
        if (!n.has("weights")) n.fail("a rational curve needs \"weights\", one per control point");
        const Node wn = n["weights"];
        c.weights = numberList(wn);
        if (c.weights.size() != c.points.size())
            wn.fail("expected " + std::to_string(c.points.size()) + " weights (one per control point), got " +
                    std::to_string(c.weights.size()));
        for (std::size_t i = 0; i < c.weights.size(); ++i)
            if (!(c.weights[i] > 0)) wn.at(i).fail("weights must be > 0");
    }
    if (bspline) {
        c.degree = n.has("degree") ? n["degree"].integer(1, 20) : 3;
        if (c.points.size() < std::size_t(c.degree) + 1)
            n["points"].fail("a B-spline of degree " + std::to_string(c.degree) + " needs at least " +
                             std::to_string(c.degree + 1) + " control points, got " + std::to_string(c.points.size()));
        const bool closed = n.has("closed") && n["closed"].boolean();
        if (closed && n.has("knots")) n["knots"].fail("a closed B-spline makes its own (periodic) knots");
        if (closed) {
            const BSpline<Vec3d> b = periodicBSpline(c.points, c.degree);
            c.points = b.points;
            c.knots = b.knots;
        } else if (n.has("knots")) {
            c.knots = numberList(n["knots"]);
            withPath(n["knots"], [&] { validateKnots(c.knots, c.points.size(), c.degree); });
        } else {
            c.knots = clampedUniformKnots(c.points.size(), c.degree);
        }
    }
    if (n.has("color")) c.color = n["color"].color();
    if (n.has("width")) c.width = float(n["width"].number(0.1, 64));
    if (n.has("antialiased")) c.antialiased = n["antialiased"].boolean();
    if (n.has("control_polygon")) c.showControlPolygon = n["control_polygon"].boolean();
    if (n.has("tolerance")) c.tolerancePx = n["tolerance"].number(0.01, 100);
    if (n.has("construction_u")) {
        double lo = 0, hi = 1;
        if (bspline) std::tie(lo, hi) = BSpline<Vec3d>{c.degree, c.knots, c.points}.domain();
        c.constructionU = n["construction_u"].number(lo, hi);
    }
    scene.curves.push_back(std::move(c));
}

void readObject(const Node& n, const Mat4d& parent, Loader& L, const std::string& file) {
    n.requireObject("an object");
    if (!n.has("type"))
        n.fail("an object needs a \"type\": mesh, sphere, plane, cube, cylinder, cone, torus, teapot, bezier_patch, "
               "bspline_patch, curve, group or include");
    const std::string type = n["type"].string();
    const Mat4d model = parent * (n.has("transform") ? transformOf(n["transform"]) : Mat4d());
    if (type != "group" && type != "include" && type != "curve") {
        // The renderers need the inverse transpose for normals: a transform that flattens the
        // object (a scale of 0, a matrix of rank < 3) is refused here, with its place.
        try {
            const Mat4 m(model);
            for (const auto& col : m.c)
                if (!isFinite(col.xyz()) || !std::isfinite(col.w)) throw Error("not finite");
            (void)normalMatrix(m);
        } catch (const Error&) {
            (n.has("transform") ? n["transform"] : n)
                .fail("the transform is singular (a scale of 0 or a matrix of rank < 3, here or in an enclosing "
                      "group: it flattens the object, whose normals are then undefined) or its values overflow a float");
        }
    }
    const int material = n.has("material") ? materialRef(n["material"], L) : 0;
    std::optional<ShadeMode> shade;
    if (n.has("shade"))
        shade = n["shade"].choice<ShadeMode>({{"flat", ShadeMode::Flat}, {"gouraud", ShadeMode::Gouraud}, {"phong", ShadeMode::Phong}});
    Scene& scene = L.out.scene;
    const UvMapping uv = n.has("uv") ? namedValue<UvMapping>(n["uv"], uvMappingFromName, "sphere, cylinder, mesh, sphere-course")
                                     : UvMapping::Mesh;
    auto place = [&](Mesh mesh) {
        applyUvMapping(mesh, uv);
        MeshInstance inst;
        inst.mesh = std::make_shared<Mesh>(std::move(mesh));
        inst.model = Mat4(model);
        inst.material = material;
        inst.shade = shade;
        scene.meshes.push_back(inst);
    };
    auto intAt = [&](const char* key, int def, int lo, int hi) { return n.has(key) ? n[key].integer(lo, hi) : def; };
    auto numAt = [&](const char* key, double def, double lo, double hi) { return n.has(key) ? n[key].number(lo, hi) : def; };
    constexpr double kBig = 1e30;

    if (type == "group") {
        n.allowKeys({"type", "name", "transform", "children"});
        if (n.has("children")) readObjects(n["children"], model, L, file);
    } else if (type == "include") {
        n.allowKeys({"type", "name", "transform", "file"});
        if (!n.has("file")) n.fail("an include needs \"file\": another scene file whose objects are placed here");
        const std::string path = resolvePath(n["file"], L);
        std::error_code ec;
        for (const auto& open : L.fileStack)
            if (fs::equivalent(open, path, ec))
                n["file"].fail("'" + path + "' includes itself (through " + std::to_string(L.fileStack.size()) + " file(s))");
        if (L.depth >= L.limits.maxDepth)
            n["file"].fail("groups and includes nest deeper than " + std::to_string(L.limits.maxDepth) +
                           " levels (the limit; prism render --max-depth raises it)");
        std::string text;
        try {
            L.out.inputFiles.push_back(path);
            text = readInputFile(path, L.limits.maxFileBytes, "SceneLimits::maxFileBytes");
        } catch (const Error& e) {
            n["file"].fail(e.what());
        }
        const json sub = parseJson(text, path);
        L.fileStack.push_back(path);
        const Node root{sub, "", L.fileStack.back()};
        root.requireObject("a scene");
        ++L.depth;
        if (root.has("objects")) readObjects(root["objects"], model, L, path);
        --L.depth;
        L.fileStack.pop_back();
    } else if (type == "mesh") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "file", "normals", "fit", "uv"});
        if (!n.has("file")) n.fail("a mesh needs \"file\" (.obj, .ply, .stl, .gltf, .glb)");
        const std::string path = resolvePath(n["file"], L);
        ImportOptions opt;
        opt.allowOutsidePaths = L.allowOutsidePaths;
        opt.warnings = &L.out.warnings;
        opt.readFiles = &L.out.inputFiles;
        opt.textureBudget = &L.textures;
        opt.maxTextureSize = L.limits.maxTextureSize;
        opt.maxTriangles = L.limits.maxTriangles - L.triangles;
        if (n.has("normals"))
            opt.weighting = n["normals"].choice<NormalWeighting>({{"area", NormalWeighting::Area}, {"angle", NormalWeighting::Angle}});
        const bool fit = n.has("fit") && n["fit"].boolean();
        if (L.limits.rangeMeshes && uv == UvMapping::Mesh) {
            // Left for loadScene to read a share of (SceneLimits::rangeMeshes).
            std::optional<std::size_t> triangles;
            try {
                triangles = rangeReadableTriangles(path, opt);
            } catch (const Error& e) {
                n["file"].fail(e.what());
            }
            if (triangles) {
                addTriangles(L, *triangles, n["file"]);
                L.out.inputFiles.push_back(path);
                MeshInstance inst;
                inst.mesh = std::make_shared<const Mesh>();
                inst.model = Mat4(model);
                inst.material = material;
                inst.shade = shade;
                inst.fromFile = true;
                L.out.rangeMeshes.push_back({scene.meshes.size(), path, *triangles, opt.weighting, fit});
                scene.meshes.push_back(inst);
                return;
            }
        }
        std::shared_ptr<const Mesh> mesh;
        const std::string key = path + (opt.weighting == NormalWeighting::Angle ? "#angle" : "");
        if (auto it = L.meshCache.find(key); it != L.meshCache.end()) mesh = it->second;
        else {
            try {
                mesh = std::make_shared<Mesh>(loadMesh(path, opt));
            } catch (const Error& e) {
                n["file"].fail(e.what());
            }
            L.meshCache[key] = mesh;
        }
        if (uv != UvMapping::Mesh) {
            auto mapped = std::make_shared<Mesh>(*mesh);
            applyUvMapping(*mapped, uv);
            mesh = mapped;
        }
        addTriangles(L, mesh->triangleCount(), n["file"]);
        MeshInstance inst;
        inst.mesh = mesh;
        // "fit": first centre the mesh's box on the origin and scale its largest extent to 2.
        inst.model = fit ? Mat4(model) * fitTransform(mesh->bounds()) : Mat4(model);
        inst.material = material;
        inst.shade = shade;
        inst.fromFile = true;
        scene.meshes.push_back(inst);
    } else if (type == "sphere") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "center", "radius", "slices", "stacks", "uv"});
        const Vec3 center = n.has("center") ? n["center"].vec3() : Vec3(0, 0, 0);
        const double radius = numAt("radius", 1, 1e-30, kBig);
        const int slices = intAt("slices", 48, 3, 4096), stacks = intAt("stacks", 24, 2, 4096);
        addTriangles(L, std::size_t(slices) * std::size_t(stacks) * 2, n);  // as the rasterizer tessellates it
        double s = 1;
        if (isTranslateUniformScale(model, s) && (uv == UvMapping::Mesh || uv == UvMapping::Sphere)) {
            // Stays analytic: the ray caster intersects it exactly, the rasterizer tessellates it.
            Sphere sp;
            sp.center = Vec3(transformPoint(model, Vec3d(center)));
            sp.radius = float(radius * s);
            sp.material = material;
            sp.shade = shade;
            sp.slices = slices;
            sp.stacks = stacks;
            scene.spheres.push_back(sp);
        } else {
            Mesh m = uvSphere(float(radius), slices, stacks);
            for (Vec3& p : m.positions) p += center;
            place(std::move(m));
        }
    } else if (type == "plane") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "size", "repeat", "divisions", "uv"});
        // A square of side `size` in the xz plane, normal +y, before the transform.
        const double size = numAt("size", 2, 1e-30, kBig);
        const std::size_t div = std::size_t(intAt("divisions", 1, 1, 4096));
        addTriangles(L, div * div * 2, n);
        place(plane(float(size / 2), float(numAt("repeat", 1, 1e-6, 1e6)), intAt("divisions", 1, 1, 4096)));
    } else if (type == "cube") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "size", "uv"});
        addTriangles(L, 12, n);
        place(cube(float(numAt("size", 2, 1e-30, kBig) / 2)));
    } else if (type == "cylinder") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "radius", "height", "slices", "caps", "uv"});
        addTriangles(L, std::size_t(intAt("slices", 48, 3, 4096)) * 4, n);
        place(cylinder(float(numAt("radius", 1, 1e-30, kBig)), float(numAt("height", 2, 1e-30, kBig)),
                       intAt("slices", 48, 3, 4096), n.has("caps") ? n["caps"].boolean() : true));
    } else if (type == "cone") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "radius", "height", "slices", "cap", "uv"});
        addTriangles(L, std::size_t(intAt("slices", 48, 3, 4096)) * 2, n);
        place(cone(float(numAt("radius", 1, 1e-30, kBig)), float(numAt("height", 2, 1e-30, kBig)),
                   intAt("slices", 48, 3, 4096), n.has("cap") ? n["cap"].boolean() : true));
    } else if (type == "torus") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "major_radius", "minor_radius", "slices", "rings", "uv"});
        addTriangles(L, std::size_t(intAt("slices", 64, 3, 4096)) * std::size_t(intAt("rings", 32, 3, 4096)) * 2, n);
        place(torus(float(numAt("major_radius", 1, 1e-30, kBig)), float(numAt("minor_radius", 0.25, 1e-30, kBig)),
                    intAt("slices", 64, 3, 4096), intAt("rings", 32, 3, 4096)));
    } else if (type == "teapot") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "subdivisions", "control_net"});
        place(teapot(intAt("subdivisions", 8, 1, 64)));
        if (n.has("control_net"))
            for (const BezierPatch& p : teapotPatches()) addControlNet(n["control_net"], p.points, 4, 4, model, scene);
    } else if (type == "bezier_patch") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "points", "size", "subdivisions", "control_net"});
        if (!n.has("points")) n.fail("a Bezier patch needs \"points\": its control net, row by row");
        BezierPatch patch;
        patch.points = controlPointsOf(n["points"], Mat4d(), 4);
        const auto [cu, cv] = patchSize(n, patch.points.size());
        if (patch.points.size() != std::size_t(cu) * std::size_t(cv))
            n["points"].fail("expected " + std::to_string(cu * cv) + " points (size " + std::to_string(cu) + " x " +
                             std::to_string(cv) + "), got " + std::to_string(patch.points.size()));
        patch.degreeU = cu - 1;
        patch.degreeV = cv - 1;
        TessellationOptions to;
        if (n.has("subdivisions")) std::tie(to.segmentsU, to.segmentsV) = intPair(n["subdivisions"], 1, 1024);
        place(tessellate(patch, to));
        if (n.has("control_net")) addControlNet(n["control_net"], patch.points, cu, cv, model, scene);
    } else if (type == "bspline_patch") {
        n.allowKeys({"type", "name", "transform", "material", "shade", "points", "size", "degree", "knots_u", "knots_v",
                     "subdivisions", "control_net"});
        if (!n.has("points")) n.fail("a B-spline patch needs \"points\": its control net, row by row");
        BSplinePatch patch;
        patch.points = controlPointsOf(n["points"], Mat4d(), 4);
        std::tie(patch.countU, patch.countV) = patchSize(n, patch.points.size());
        if (patch.points.size() != std::size_t(patch.countU) * std::size_t(patch.countV))
            n["points"].fail("expected " + std::to_string(patch.countU * patch.countV) + " points (size " +
                             std::to_string(patch.countU) + " x " + std::to_string(patch.countV) + "), got " +
                             std::to_string(patch.points.size()));
        std::tie(patch.degreeU, patch.degreeV) = n.has("degree") ? intPair(n["degree"], 1, 20) : std::pair{3, 3};
        if (patch.degreeU >= patch.countU || patch.degreeV >= patch.countV)
            n[n.has("degree") ? "degree" : "size"].fail(
                "a B-spline patch of degree " + std::to_string(patch.degreeU) + " x " + std::to_string(patch.degreeV) +
                " needs at least " + std::to_string(patch.degreeU + 1) + " x " + std::to_string(patch.degreeV + 1) +
                " control points");
        auto knots = [&](const char* key, std::size_t count, int degree) {
            if (!n.has(key)) return clampedUniformKnots(count, degree);
            std::vector<double> k = numberList(n[key]);
            withPath(n[key], [&] { validateKnots(k, count, degree); });
            return k;
        };
        patch.knotsU = knots("knots_u", std::size_t(patch.countU), patch.degreeU);
        patch.knotsV = knots("knots_v", std::size_t(patch.countV), patch.degreeV);
        TessellationOptions to;
        if (n.has("subdivisions")) std::tie(to.segmentsU, to.segmentsV) = intPair(n["subdivisions"], 1, 1024);
        withPath(n, [&] { place(tessellate(patch, to)); });
        if (n.has("control_net"))
            addControlNet(n["control_net"], patch.points, patch.countU, patch.countV, model, scene);
    } else if (type == "curve") {
        readCurve(n, model, scene);
    } else {
        n["type"].fail("'" + type + "' is not an object type (mesh, sphere, plane, cube, cylinder, cone, torus, "
                       "teapot, bezier_patch, bspline_patch, curve, group, include)");
    }
}

void readObjects(const Node& list, const Mat4d& parent, Loader& L, const std::string& file) {
    if (!list.j.is_array()) list.fail("expected an array of objects");
    if (++L.depth > L.limits.maxDepth)
        list.fail("groups and includes nest deeper than " + std::to_string(L.limits.maxDepth) +
                  " levels (the limit; prism render --max-depth raises it)");
    for (std::size_t i = 0; i < list.j.size(); ++i) readObject(list.at(i), parent, L, file);
    --L.depth;
}

}  // namespace

SceneFile parseSceneFile(const std::string& text, const std::string& path, const SceneLimits& limits) {
    const json j = parseJson(text, path);
    Loader L;
    L.limits = limits;
    L.textures.maxBytes = limits.maxTextureBytes;
    if (L.limits.maxDepth < 1 || L.limits.maxDepth > kMaxSceneDepth)
        throw Error(path + ": SceneLimits::maxDepth must be in [1, " + std::to_string(kMaxSceneDepth) + "]");
    if (L.limits.maxTextureSize < 1 || L.limits.maxTextureSize > kMaxTextureSize)
        throw Error(path + ": SceneLimits::maxTextureSize must be in [1, " + std::to_string(kMaxTextureSize) + "]");
    L.fileStack.push_back(path);
    const Node root{j, "", path};
    root.requireObject("a scene");
    root.allowKeys({"camera", "cameras", "lights", "materials", "objects", "render", "$schema", "description",
                    "allow_outside_paths"});
    L.allowOutsidePaths = limits.allowOutsidePaths || (root.has("allow_outside_paths") && root["allow_outside_paths"].boolean());
    Scene& scene = L.out.scene;
    scene.lights.clear();
    if (root.has("render")) readRender(root["render"], L.out);
    if (root.has("camera")) {
        readCamera(root["camera"], scene.camera);
        L.out.hasCamera = true;
    }
    if (root.has("cameras")) {
        // A camera list: one frame per camera, each starting from "camera" (or the default).
        const Node list = root["cameras"];
        if (!list.j.is_array() || list.j.empty()) list.fail("expected a non-empty array of cameras");
        if (list.j.size() > kMaxSceneCameras)
            list.fail("more than " + std::to_string(kMaxSceneCameras) + " cameras");
        for (std::size_t i = 0; i < list.j.size(); ++i) {
            Camera c = scene.camera;
            readCamera(list.at(i), c);
            L.out.cameras.push_back(c);
        }
    }
    if (root.has("lights")) {
        const Node lights = root["lights"];
        if (!lights.j.is_array()) lights.fail("expected an array of lights");
        for (std::size_t i = 0; i < lights.j.size(); ++i) readLight(lights.at(i), scene);
        L.out.hasLights = true;
    }
    if (root.has("materials")) {
        const Node mats = root["materials"];
        mats.requireObject("materials by name, e.g. {\"red\": {\"diffuse\": [1, 0, 0]}}");
        for (auto it = mats.j.begin(); it != mats.j.end(); ++it) {
            scene.materials.push_back(materialOf(mats[it.key()], L));
            L.materialIndex[it.key()] = int(scene.materials.size()) - 1;
        }
    }
    if (root.has("objects")) readObjects(root["objects"], Mat4d(), L, path);
    // The mesh files' own textures (OBJ map_Kd) for materials that have none.
    try {
        loadMeshTextures(scene, {}, TexEnv::Modulate, std::nullopt, &L.out.warnings, L.limits.maxTextureSize,
                         &L.textures);
    } catch (const Error& e) {
        throw Error(path + ": " + e.what());
    }
    L.out.textureBytes = L.textures.used;
    return std::move(L.out);
}

bool isSceneFile(const std::string& path) { return lowerExtension(path) == ".json"; }

SceneFile loadSceneFile(const std::string& path, const SceneLimits& limits) {
    SceneFile file = parseSceneFile(readInputFile(path, limits.maxFileBytes, "SceneLimits::maxFileBytes"), path, limits);
    file.inputFiles.insert(file.inputFiles.begin(), path);
    return file;
}

}  // namespace prism
