// web/src/page.cpp -- the web page's shell over the library, exported to JavaScript through
// embind. A thin shell: it loads scenes with the library's loaders, applies what the page's
// controls say to a copy of the loaded scene, renders with the library's renderers and hands
// the pixels of the colour and AOV buffers to the page. The page speaks JSON with it (the
// same names as the scene format and the CLI's flags), so nothing here knows about the DOM.
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <emscripten/bind.h>
#include <emscripten/val.h>
#include <nlohmann/json.hpp>

#include "prism/explain/pixel.h"
#include "prism/image/viewable.h"
#include "prism/raster/views.h"
#include "prism/prism.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/demo.h"
#include "prism/scene/texturing.h"
#include "prism/util/parallel.h"

namespace prism::web {

using Json = nlohmann::json;

namespace {

Json vec(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }
Json vec(const Vec4& v) { return Json::array({v.x, v.y, v.z, v.w}); }
Vec3 vec3(const Json& j) { return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>()}; }
Vec4 vec4(const Json& j) {
    return {j.at(0).get<float>(), j.at(1).get<float>(), j.at(2).get<float>(), j.at(3).get<float>()};
}

const char* shadeName(ShadeMode s) {
    return s == ShadeMode::Flat ? "flat" : s == ShadeMode::Phong ? "phong" : "gouraud";
}
ShadeMode shadeFromName(const std::string& s) {
    if (s == "flat") return ShadeMode::Flat;
    if (s == "phong") return ShadeMode::Phong;
    if (s == "gouraud") return ShadeMode::Gouraud;
    throw Error("shade: '" + s + "' is not one of flat, gouraud, phong");
}

/// The model matrix M = T * Rz * Ry * Rx * S of the page's model-transform controls (angles in
/// degrees, as glRotate).
Mat4 modelMatrix(const Json& m) {
    const Vec3 t = vec3(m.at("translate")), r = vec3(m.at("rotate")), s = vec3(m.at("scale"));
    return translate(t) * rotateZ(r.z) * rotateY(r.y) * rotateX(r.x) * scale(s);
}

}  // namespace

/// One page's state: the loaded scene, the scene as the controls changed it, the last frame.
class Page {
public:
    /// The built-in demo, a gallery scene (/scenes/NAME.json in the module's file system) or a
    /// mesh file the page wrote there: the library's loaders. Returns the scene's description.
    std::string load(const std::string& path) {
        loaded_ = path.empty() ? demoSceneFile() : loadScene(path);
        return describe(loaded_).dump();
    }

    /// Applies the page's state (describe()'s shape, every key optional) to a copy of the loaded
    /// scene and renders it. Returns {"ms": render time, "M": the model matrix, column-major}.
    std::string render(const std::string& stateText) {
        const Json state = Json::parse(stateText);
        current_ = loaded_;
        apply(state, current_);
        RenderSettings& s = current_.settings;
        s.threads = 1;
        s.wantNormal = s.wantUv = s.wantTriangleId = true;
        const auto t0 = std::chrono::steady_clock::now();
        fb_ = current_.renderer == RendererKind::Raycast ? renderRaycast(current_.scene, s, pool_)
                                                          : renderRaster(current_.scene, s, pool_);
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        Json out{{"ms", ms}, {"width", fb_.width}, {"height", fb_.height}};
        if (state.contains("model")) {
            const Mat4 m = modelMatrix(state["model"]);
            Json cols = Json::array();
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) cols.push_back(m(r, c));
            out["M"] = cols;
        }
        return out.dump();
    }

    /// The last frame's buffer as RGBA8, row 0 at the top: "color", "depth" (linearised over the
    /// visible range, as --depth-out .png), "normal", "uv", "id", "overdraw" (the rasterizer's
    /// fragments per pixel as a heat map, as --overdraw-out).
    emscripten::val pixels(const std::string& buffer) {
        const Camera& cam = current_.scene.camera;
        if (buffer == "color") view_ = toImage(fb_);
        else if (buffer == "depth") view_ = viewableDepth(fb_, cam.near, cam.far, cam.orthographic());
        else if (buffer == "overdraw")
            view_ = heatMap(overdrawCounts(current_.scene, current_.settings, pool_), fb_.width, fb_.height);
        else if (buffer == "normal") view_ = normalAovImage(fb_);
        else if (buffer == "uv") view_ = uvAovImage(fb_);
        else if (buffer == "id") view_ = triangleIdAovImage(fb_);
        else throw Error("no buffer named '" + buffer + "'");
        return emscripten::val(emscripten::typed_memory_view(view_.pixels.size() * 4,
                                                             reinterpret_cast<const std::uint8_t*>(view_.pixels.data())));
    }

    /// The last frame's window depth, row 0 at the top (1 where nothing was drawn).
    emscripten::val depth() {
        depthTop_.resize(fb_.depth.size());
        for (int y = 0; y < fb_.height; ++y)
            for (int x = 0; x < fb_.width; ++x)
                depthTop_[std::size_t(fb_.height - 1 - y) * std::size_t(fb_.width) + std::size_t(x)] = fb_.depth[fb_.index(x, y)];
        return emscripten::val(emscripten::typed_memory_view(depthTop_.size(), depthTop_.data()));
    }

    /// What the last frame holds at pixel (x, y), row 0 at the top: the AOVs' values.
    std::string probe(int x, int y) const {
        if (x < 0 || y < 0 || x >= fb_.width || y >= fb_.height) throw Error("the pixel is outside the image");
        const std::size_t i = fb_.index(x, fb_.height - 1 - y);
        const Rgba8 c = fb_.color[i];
        Json out{{"pixel", {x, y}}, {"color", {channel(c, 0), channel(c, 1), channel(c, 2)}}, {"depth", fb_.depth[i]},
                 {"triangle", fb_.triangleId[i]}};
        return out.dump();
    }

    /// `prism explain pixel` of the last frame's scene and settings at (x, y), row 0 at the top:
    /// {"text": what the CLI prints, "json": what --json prints}.
    std::string explain(int x, int y) {
        RenderSettings s = current_.settings;
        s.wantNormal = s.wantUv = s.wantTriangleId = false;
        const PixelExplanation e = explainPixel(current_.scene, s, current_.renderer, x, y, pool_);
        return Json{{"text", e.text}, {"json", e.json}}.dump();
    }

private:
    static Json describe(const SceneFile& f) {
        const Scene& s = f.scene;
        const Camera& c = s.camera;
        Json lights = Json::array(), materials = Json::array();
        for (const Light& l : s.lights)
            lights.push_back({{"position", vec(l.position)}, {"diffuse", vec(l.diffuse)}, {"specular", vec(l.specular)},
                              {"ambient", vec(l.ambient)},
                              {"attenuation", {l.constantAttenuation, l.linearAttenuation, l.quadraticAttenuation}}});
        for (const Material& m : s.materials)
            materials.push_back({{"ambient", vec(m.ambient)}, {"diffuse", vec(m.diffuse)}, {"specular", vec(m.specular)},
                                 {"emission", vec(m.emission)}, {"shininess", m.shininess}});
        return {{"camera", {{"eye", vec(c.eye)}, {"target", vec(c.target)}, {"up", vec(c.up)}, {"fovy", c.fovy},
                            {"near", c.near}, {"far", c.far}, {"ortho", c.orthoHalfHeight}}},
                {"lights", lights},
                {"materials", materials},
                {"meshes", s.meshes.size()},
                {"textures", s.textures.size()},
                {"settings", {{"width", f.settings.width}, {"height", f.settings.height}, {"shade", shadeName(f.settings.shade)},
                              {"samples", f.settings.samples}, {"shadows", f.settings.shadows}}},
                {"renderer", f.renderer == RendererKind::Raycast ? "raycast" : "raster"}};
    }

    static void apply(const Json& j, SceneFile& f) {
        Scene& s = f.scene;
        if (j.contains("camera")) {
            const Json& c = j["camera"];
            Camera& cam = s.camera;
            if (c.contains("eye")) cam.eye = vec3(c["eye"]);
            if (c.contains("target")) cam.target = vec3(c["target"]);
            if (c.contains("up")) cam.up = vec3(c["up"]);
            if (c.contains("fovy")) cam.fovy = c["fovy"].get<float>();
            if (c.contains("near")) cam.near = c["near"].get<float>();
            if (c.contains("far")) cam.far = c["far"].get<float>();
            if (c.contains("ortho")) cam.orthoHalfHeight = c["ortho"].get<float>();
            if (!(cam.near > 0 && cam.near < cam.far)) throw Error("the camera needs 0 < near < far");
        }
        if (j.contains("lights")) {
            const Json& ls = j["lights"];
            for (std::size_t i = 0; i < ls.size() && i < s.lights.size(); ++i) {
                Light& l = s.lights[i];
                const Json& e = ls[i];
                if (e.contains("position")) l.position = vec4(e["position"]);
                if (e.contains("diffuse")) l.diffuse = vec3(e["diffuse"]);
                if (e.contains("specular")) l.specular = vec3(e["specular"]);
                if (e.contains("ambient")) l.ambient = vec3(e["ambient"]);
                if (e.contains("attenuation")) {
                    const Vec3 a = vec3(e["attenuation"]);
                    if (a.x < 0 || a.y < 0 || a.z < 0 || a.x + a.y + a.z == 0)
                        throw Error("attenuation kc, kl, kq must be >= 0 and not all 0");
                    l.constantAttenuation = a.x, l.linearAttenuation = a.y, l.quadraticAttenuation = a.z;
                }
            }
        }
        if (j.contains("materials")) {
            const Json& ms = j["materials"];
            for (std::size_t i = 0; i < ms.size() && i < s.materials.size(); ++i) {
                Material& m = s.materials[i];
                const Json& e = ms[i];
                if (e.contains("ambient")) m.ambient = vec3(e["ambient"]);
                if (e.contains("diffuse")) m.diffuse = vec3(e["diffuse"]);
                if (e.contains("specular")) m.specular = vec3(e["specular"]);
                if (e.contains("emission")) m.emission = vec3(e["emission"]);
                if (e.contains("shininess")) m.shininess = std::clamp(e["shininess"].get<float>(), 0.0f, 128.0f);
            }
        }
        if (j.contains("model")) {
            // The model transform goes before each mesh's own: M * model (the meshes, not the
            // analytic spheres and planes, which keep their exact shape for the ray caster).
            const Mat4 m = modelMatrix(j["model"]);
            for (MeshInstance& inst : s.meshes) inst.model = m * inst.model;
        }
        if (j.contains("texture")) {
            const Json& t = j["texture"];
            for (TextureMap& map : s.textures) {
                if (t.contains("wrap")) {
                    const auto w = wrapFromName(t["wrap"].get<std::string>());
                    if (!w) throw Error("wrap: not one of " + std::string(wrapNames()));
                    map.sampler.wrapS = map.sampler.wrapT = *w;
                }
                if (t.contains("filter") && !applyFilterPreset(t["filter"].get<std::string>(), map.sampler))
                    throw Error("filter: not one of " + std::string(filterPresetNames()));
            }
        }
        RenderSettings& r = f.settings;
        if (j.contains("settings")) {
            const Json& e = j["settings"];
            if (e.contains("width")) r.width = std::clamp(e["width"].get<int>(), 1, 4096);
            if (e.contains("height")) r.height = std::clamp(e["height"].get<int>(), 1, 4096);
            if (e.contains("shade")) r.shade = shadeFromName(e["shade"].get<std::string>());
            if (e.contains("samples")) r.samples = e["samples"].get<int>();
            if (e.contains("shadows")) r.shadows = e["shadows"].get<bool>();
        }
        if (j.contains("renderer")) {
            const std::string k = j["renderer"].get<std::string>();
            if (k != "raster" && k != "raycast") throw Error("renderer: '" + k + "' is not one of raster, raycast");
            f.renderer = k == "raycast" ? RendererKind::Raycast : RendererKind::Raster;
        }
    }

    SceneFile loaded_, current_;
    ThreadPool pool_{1};
    Framebuffer fb_;
    Image8 view_;
    std::vector<float> depthTop_;
};

/// Exceptions cross into JavaScript as their message (embind's own exceptions are opaque
/// numbers there): every exported call runs through this.
template <typename F>
auto guarded(F&& f) -> decltype(f()) {
    try {
        return f();
    } catch (const std::exception& e) {
        emscripten::val::global("Error").new_(std::string(e.what())).throw_();
    }
    __builtin_unreachable();
}

std::string pageLoad(Page& p, const std::string& path) { return guarded([&] { return p.load(path); }); }
std::string pageRender(Page& p, const std::string& state) { return guarded([&] { return p.render(state); }); }
emscripten::val pagePixels(Page& p, const std::string& b) { return guarded([&] { return p.pixels(b); }); }
emscripten::val pageDepth(Page& p) { return guarded([&] { return p.depth(); }); }
std::string pageProbe(const Page& p, int x, int y) { return guarded([&] { return p.probe(x, y); }); }
std::string pageExplain(Page& p, int x, int y) { return guarded([&] { return p.explain(x, y); }); }

}  // namespace prism::web

EMSCRIPTEN_BINDINGS(prism_page) {
    using namespace prism::web;
    emscripten::class_<Page>("Page")
        .constructor<>()
        .function("load", &pageLoad)
        .function("render", &pageRender)
        .function("pixels", &pagePixels)
        .function("depth", &pageDepth)
        .function("probe", &pageProbe)
        .function("explain", &pageExplain);
    emscripten::function("version", emscripten::optional_override([] { return std::string(prism::version()); }));
}
