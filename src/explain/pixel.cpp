// explainPixel: every fragment that reached one pixel (rasterizer, from RasterDebug::probe) or
// every object its primary ray met (ray caster, from traceRaycastPixel), the algebra around it
// recomputed in double, formatted as text and as JSON.
#include "prism/explain/pixel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "prism/math/chain.h"
#include "prism/raster/pipeline.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/accel.h"
#include "prism/raycast/explain.h"
#include "prism/raycast/intersect.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/tessellate.h"
#include "prism/shading/fog.h"
#include "prism/shading/illumination.h"
#include "prism/shading/texenv.h"
#include "prism/shading/texture.h"
#include "prism/shading/texture_explain.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

namespace prism {

// Its own namespace: the library is built as unity files, where other explain sources have
// helpers of the same names.
namespace pixel_explain {
namespace {

using Json = nlohmann::ordered_json;

/// 6 significant digits, -0 and values within a float's noise of 0 printed as 0.
std::string num(double v) {
    if (v == 0 || std::abs(v) < 1e-12) v = 0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}
template <typename V>
std::string vec(const V& v, int n) {
    std::string s = "(";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(double(v[i]));
    return s + ")";
}
template <typename V>
Json jvec(const V& v, int n) {
    Json a = Json::array();
    for (int i = 0; i < n; ++i) {
        const double x = double(v[i]);
        a.push_back(x == 0 ? 0.0 : x);
    }
    return a;
}
std::array<int, 3> rgbOf(Rgba8 c) { return {channel(c, 0), channel(c, 1), channel(c, 2)}; }
std::string rgbText(const std::array<int, 3>& c) {
    char buf[48];  // snprintf: GCC 12's -Wrestrict misfires on the equivalent string concatenation
    std::snprintf(buf, sizeof buf, "(%d, %d, %d)", c[0], c[1], c[2]);
    return buf;
}
Json rgbJson(const std::array<int, 3>& c) { return Json::array({c[0], c[1], c[2]}); }
const char* shadeName(ShadeMode m) {
    return m == ShadeMode::Flat ? "flat" : m == ShadeMode::Phong ? "phong" : "gouraud";
}

Mat4d toDouble(const Mat4& m) {
    Mat4d d;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) d(r, c) = double(m(r, c));
    return d;
}
Vec3d toDouble(const Vec3& v) { return {double(v.x), double(v.y), double(v.z)}; }

ChainSetup chainSetupOf(const Scene& scene, const RenderSettings& settings, const Mat4& model) {
    ChainSetup s;
    s.model = toDouble(model);
    s.eye = toDouble(scene.camera.eye);
    s.target = toDouble(scene.camera.target);
    s.up = toDouble(scene.camera.up);
    s.fovy = scene.camera.fovy;
    s.near = scene.camera.near;
    s.far = scene.camera.far;
    s.orthoHalfHeight = scene.camera.orthoHalfHeight;
    s.width = settings.width;
    s.height = settings.height;
    return s;
}

// ---- the lighting, term by term (the algebra of blinnPhong, in double) -------------------------

struct LightTerms {
    bool positional = false;
    Vec3d l, h;
    double distance = 0, attenuation = 1, spot = 1, nl = 0, nh = 0, specularFactor = 0;
    bool behind = false;  ///< n.l <= 0: no diffuse, the specular term not used
    Vec3d ambient, diffuse, specular, sum;
};
struct Lighting {
    Vec3d emission, globalAmbient;
    std::vector<LightTerms> lights;
    Vec3d total, clamped;
    Vec3 library;  ///< prism::blinnPhong's float result (what the renderers compute)
};

Lighting lightTerms(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& sc, std::span<const Light> lights,
                    const LightModel& model, std::span<const bool> shadowed = {}) {
    Lighting out;
    const Vec3d P = toDouble(p), N = toDouble(n), E = toDouble(eye);
    const Vec3d ka = toDouble(sc.ambient), kd = toDouble(sc.diffuse), ks = toDouble(sc.specular);
    out.emission = toDouble(sc.emission);
    out.globalAmbient = ka * toDouble(model.ambient);
    out.total = out.emission + out.globalAmbient;
    const Vec3d toEye = E - P;
    const Vec3d v = length(toEye) > 0 ? toEye / length(toEye) : Vec3d(0, 0, 1);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& L = lights[i];
        LightTerms t;
        t.positional = L.positional();
        if (t.positional) {
            const Vec3d lp = toDouble(L.position.xyz()) / double(L.position.w);
            const Vec3d d = lp - P;
            t.distance = length(d);
            t.l = t.distance > 0 ? d / t.distance : Vec3d(0, 0, 0);
            t.attenuation = 1.0 / (L.constantAttenuation + L.linearAttenuation * t.distance +
                                   L.quadraticAttenuation * t.distance * t.distance);
        } else {
            t.l = normalize(toDouble(L.position.xyz()));
            t.distance = std::numeric_limits<double>::infinity();
        }
        if (L.spotCutoff != 180.0f) {
            const double c = dot(-t.l, normalize(toDouble(L.spotDirection)));
            t.spot = c < std::cos(double(L.spotCutoff) * M_PI / 180.0) ? 0.0 : std::pow(std::max(c, 0.0), double(L.spotExponent));
        }
        t.nl = dot(N, t.l);
        t.behind = !(t.nl > 0) || (i < shadowed.size() && shadowed[i]);
        const Vec3d hs = t.l + v;
        t.h = length(hs) > 0 ? hs / length(hs) : Vec3d(0, 0, 0);
        t.nh = std::max(dot(N, t.h), 0.0);
        t.ambient = ka * toDouble(L.ambient);
        if (!t.behind) {
            t.diffuse = kd * toDouble(L.diffuse) * t.nl;
            t.specularFactor = sc.shininess == 0 ? 1.0 : std::pow(t.nh, double(sc.shininess));
            t.specular = ks * toDouble(L.specular) * t.specularFactor;
        }
        const double att = t.attenuation * t.spot;
        t.sum = (t.ambient + t.diffuse + t.specular) * att;
        if (att != 0) out.total += t.sum;
        out.lights.push_back(t);
    }
    out.clamped = {std::clamp(out.total.x, 0.0, 1.0), std::clamp(out.total.y, 0.0, 1.0), std::clamp(out.total.z, 0.0, 1.0)};
    out.library = blinnPhong(p, n, eye, sc, lights, model, shadowed);
    return out;
}

void printLighting(std::ostream& o, const Lighting& L, std::span<const Light> lights, const char* indent,
                   std::span<const bool> shadowed = {}) {
    o << indent << "emission ke = " << vec(L.emission, 3) << ", global ambient ka * Ia = " << vec(L.globalAmbient, 3) << "\n";
    for (std::size_t i = 0; i < L.lights.size(); ++i) {
        const LightTerms& t = L.lights[i];
        const Light& light = lights[i];
        o << indent << "light " << i << " ("
          << (t.positional ? "positional at " + vec(light.position.xyz() / light.position.w, 3)
                           : "directional from " + vec(light.position.xyz(), 3))
          << "): l = " << vec(t.l, 3);
        if (t.positional)
            o << ", d = " << num(t.distance) << ", attenuation 1 / (" << num(light.constantAttenuation) << " + "
              << num(light.linearAttenuation) << " d + " << num(light.quadraticAttenuation) << " d^2) = " << num(t.attenuation);
        if (light.spotCutoff != 180.0f) o << ", spot factor " << num(t.spot);
        o << "\n" << indent << "  n.l = " << num(t.nl);
        if (i < shadowed.size() && shadowed[i])
            o << " (in shadow: no diffuse, no specular)\n";
        else if (t.behind)
            o << " (<= 0: the light is behind the surface; diffuse 0, the specular term not used)\n";
        else
            o << ", h = " << vec(t.h, 3) << ", n.h = " << num(t.nh) << ", (n.h)^s = " << num(t.specularFactor) << "\n";
        o << indent << "  ambient " << vec(t.ambient, 3) << " + diffuse " << vec(t.diffuse, 3) << " + specular "
          << vec(t.specular, 3) << ", times " << num(t.attenuation * t.spot) << " = " << vec(t.sum, 3) << "\n";
    }
    o << indent << "sum " << vec(L.total, 3) << ", clamped " << vec(L.clamped, 3) << " (prism::blinnPhong: "
      << vec(L.library, 3) << ")\n";
}
Json lightingJson(const Lighting& L) {
    Json j;
    j["emission"] = jvec(L.emission, 3);
    j["global_ambient"] = jvec(L.globalAmbient, 3);
    Json ls = Json::array();
    for (const LightTerms& t : L.lights)
        ls.push_back({{"l", jvec(t.l, 3)},
                      {"attenuation", t.attenuation},
                      {"spot", t.spot},
                      {"n_dot_l", t.nl},
                      {"n_dot_h", t.nh},
                      {"specular_factor", t.specularFactor},
                      {"behind", t.behind},
                      {"ambient", jvec(t.ambient, 3)},
                      {"diffuse", jvec(t.diffuse, 3)},
                      {"specular", jvec(t.specular, 3)},
                      {"sum", jvec(t.sum, 3)}});
    j["lights"] = ls;
    j["total"] = jvec(L.total, 3);
    j["clamped"] = jvec(L.clamped, 3);
    return j;
}

// ---- the rasterizer --------------------------------------------------------------------------

/// The mesh instance a probed fragment came from (analytic shapes tessellated as the renderer
/// tessellates them).
const MeshInstance* instanceOf(const Scene& scene, const std::vector<MeshInstance>& analytic,
                               const raster::ProbeFragment& f) {
    using Source = raster::ProbeFragment::Source;
    if (f.source == Source::Mesh) return &scene.meshes[std::size_t(f.object)];
    if (f.source == Source::Sphere) return &analytic[std::size_t(f.object)];
    if (f.source == Source::Plane) {
        std::size_t a = scene.spheres.size();
        for (int j = 0; j < f.object; ++j)
            if (length(scene.planes[std::size_t(j)].normal) > 0) ++a;
        return &analytic[a];
    }
    return nullptr;
}

std::string objectName(const Scene& scene, const raster::ProbeFragment& f) {
    using Source = raster::ProbeFragment::Source;
    switch (f.source) {
    case Source::Mesh: {
        (void)scene;
        return "mesh " + std::to_string(f.object);
    }
    case Source::Sphere: return "sphere " + std::to_string(f.object);
    case Source::Plane: return "plane " + std::to_string(f.object);
    case Source::Line: return "line";
    }
    return "?";
}

/// Perspective-correct barycentrics (b) of the point of the triangle with clip coordinates c[]
/// that projects to NDC (xn, yn): sum b_i (x_i - xn w_i) = 0, sum b_i (y_i - yn w_i) = 0,
/// sum b_i = 1. Works for triangles crossing the near plane too (2D homogeneous rasterization).
std::optional<Vec3d> perspectiveBarycentrics(const std::array<Vec4d, 3>& c, double xn, double yn) {
    const double a0 = c[0].x - xn * c[0].w, a1 = c[1].x - xn * c[1].w, a2 = c[2].x - xn * c[2].w;
    const double b0 = c[0].y - yn * c[0].w, b1 = c[1].y - yn * c[1].w, b2 = c[2].y - yn * c[2].w;
    // Solve [a0 a1 a2; b0 b1 b2; 1 1 1] b = (0, 0, 1) by Cramer's rule.
    const double det = a0 * (b1 - b2) - a1 * (b0 - b2) + a2 * (b0 - b1);
    if (!(std::abs(det) > 0)) return std::nullopt;
    return Vec3d((a1 * b2 - a2 * b1) / det, (a2 * b0 - a0 * b2) / det, (a0 * b1 - a1 * b0) / det);
}

struct VertexData {
    PointChain chain;
    Vec3 object, world, normal, color;
    Vec2 uv;
};

struct RasterContext {
    const Scene& scene;
    const RenderSettings& settings;
    std::vector<MeshInstance> analytic;
    Mat4 viewProjection;
    int width, height;
};

/// The three vertices of a fragment's mesh triangle through the chain, with their attributes.
std::array<VertexData, 3> verticesOf(const RasterContext& rc, const MeshInstance& inst, std::uint32_t t,
                                     const raster::DrawContext& draw) {
    const Mesh& m = *inst.mesh;
    std::array<VertexData, 3> v;
    const ChainSetup setup = chainSetupOf(rc.scene, rc.settings, inst.model);
    const Vec3 fn = raster::faceNormal(draw, t);
    for (int k = 0; k < 3; ++k) {
        const std::uint32_t i = m.indices[3 * std::size_t(t) + std::size_t(k)];
        VertexData& d = v[std::size_t(k)];
        d.object = m.positions[i];
        d.chain = traceChain(toDouble(d.object), setup);
        d.world = transformPoint(inst.model, d.object);
        d.normal = m.normals.empty() ? fn : normalize(draw.normalMatrix * m.normals[i]);
        if (!m.uvs.empty()) d.uv = m.uvs[i];
        if (!m.colors.empty()) d.color = m.colors[i];
    }
    return v;
}

void explainRaster(const Scene& scene, const RenderSettings& settingsIn, int x, int y, ThreadPool& pool,
                   PixelExplanation& out, std::ostream& o, Json& j) {
    RenderSettings settings = settingsIn;
    settings.wantTriangleId = true;
    settings.progress = nullptr;
    const int W = settings.width, H = settings.height, S = settings.samples;
    const int wy = H - 1 - y;  // window row (y up)
    raster::RasterDebug debug;
    debug.probe = std::array<int, 2>{x, wy};
    const raster::RasterResult r = raster::renderRasterDetailed(scene, settings, pool, debug);
    const Framebuffer& fb = r.framebuffer;
    const std::size_t at = fb.index(x, wy);

    RasterContext rc{scene, settings, {}, {}, W, H};
    rc.viewProjection = scene.camera.projection(float(W) / float(H)) * scene.camera.view();
    bool analyticNeeded = false;
    for (const auto& f : r.probe.fragments)
        analyticNeeded |= f.source == raster::ProbeFragment::Source::Sphere || f.source == raster::ProbeFragment::Source::Plane;
    if (analyticNeeded) rc.analytic = tessellateAnalytic(scene);

    // The explained sample: the one the resolve keeps depth and id from (the nearest; the first
    // of equally near ones), as resolveTile does.
    int nearest = 0;
    for (int s = 1; s < S; ++s)
        if (r.probe.finalDepth[std::size_t(s)] < r.probe.finalDepth[std::size_t(nearest)]) nearest = s;
    out.explainedSample = nearest;
    int winner = -1;
    for (std::size_t i = 0; i < r.probe.fragments.size(); ++i)
        if (r.probe.fragments[i].wroteDepth & (1u << nearest)) winner = int(i);

    o << "Pixel (" << x << ", " << y << ") of " << W << " x " << H << " (row 0 at the top; window y = " << wy
      << ", y up), rasterizer, " << S << (S == 1 ? " sample at the pixel centre" : " samples") << ", "
      << shadeName(settings.shade) << " shading unless an object says otherwise\n";
    if (S > 1) {
        const auto pat = raster::samplePattern(S);
        o << "samples (offsets in the pixel):";
        for (int s = 0; s < S; ++s)
            o << " " << s << " " << vec(std::array<double, 2>{double(pat[std::size_t(s)][0]) / raster::kSubpixelOne,
                                                           double(pat[std::size_t(s)][1]) / raster::kSubpixelOne}, 2);
        o << "\nexplained: sample " << nearest << ", the nearest (the resolve keeps its depth and id; the colour is the"
          << " average of the samples, shading once per pixel at its centre)\n";
    }
    o << r.probe.fragments.size() << " fragment" << (r.probe.fragments.size() == 1 ? "" : "s")
      << " reached it, in drawing order (depth test GL_LESS, buffer cleared to 1):\n";

    Json frags = Json::array();
    const double xn = 2.0 * (x + 0.5) / W - 1.0, yn = 2.0 * (wy + 0.5) / H - 1.0;
    for (std::size_t fi = 0; fi < r.probe.fragments.size(); ++fi) {
        const raster::ProbeFragment& f = r.probe.fragments[fi];
        PixelFragment pf;
        pf.object = objectName(scene, f);
        pf.triangle = f.id;
        pf.passed = f.passed != 0;
        pf.color = rgbOf(f.color);
        Json jf;
        jf["object"] = pf.object;
        jf["triangle"] = pf.triangle;
        o << "\n#" << fi + 1 << "  " << pf.object;
        if (f.source == raster::ProbeFragment::Source::Line) {
            o << ": a line from pixel (" << f.lineX0 << ", " << H - 1 - f.lineY0 << ") to (" << f.lineX1 << ", "
              << H - 1 - f.lineY1 << ") (rows from the top), window depth " << num(f.lineZ0) << " to " << num(f.lineZ1)
              << " (Bresenham; its colour " << rgbText(pf.color) << ")\n";
            jf["line"] = {{"from", {f.lineX0, H - 1 - f.lineY0}}, {"to", {f.lineX1, H - 1 - f.lineY1}}};
        } else {
            const MeshInstance& inst = *instanceOf(scene, rc.analytic, f);
            const raster::DrawContext draw = raster::makeDrawContext(scene, inst, settings, rc.viewProjection, false);
            const std::array<VertexData, 3> v = verticesOf(rc, inst, f.triangle, draw);
            o << ", triangle " << f.triangle << " of its mesh (id " << f.id << ")" << (f.backFacing ? ", a back face" : "")
              << "\n";
            jf["mesh_triangle"] = f.triangle;
            jf["back_facing"] = f.backFacing;
            Json jv = Json::array();
            bool allInFront = true;
            for (int k = 0; k < 3; ++k) {
                const PointChain& c = v[std::size_t(k)].chain;
                allInFront &= c.clip.w > 0;
                o << "   v" << k << ": object " << vec(c.object, 3) << " -> world (M) " << vec(c.world, 3) << " -> eye (V) "
                  << vec(c.camera, 3) << "\n       -> clip (P) " << vec(c.clip, 4);
                if (c.clip.w > 0) o << " -> NDC " << vec(c.ndc, 3) << " -> window " << vec(c.window, 3);
                else o << " (w <= 0: behind the eye, no NDC)";
                o << "\n";
                jv.push_back({{"object", jvec(c.object, 3)}, {"world", jvec(c.world, 3)}, {"eye", jvec(c.camera, 3)},
                              {"clip", jvec(c.clip, 4)}, {"ndc", jvec(c.ndc, 3)}, {"window", jvec(c.window, 3)}});
            }
            jf["vertices"] = jv;
            bool clipped = false;
            for (int k = 0; k < 3; ++k) clipped |= v[std::size_t(k)].chain.clipped;
            if (clipped) o << "   (a vertex is outside the view volume: the rasterizer draws the clipped piece)\n";
            std::array<Vec4d, 3> clip{v[0].chain.clip, v[1].chain.clip, v[2].chain.clip};
            const std::optional<Vec3d> bp = perspectiveBarycentrics(clip, xn, yn);
            // The rasterizer's own numbers: edge values of the set-up triangle at the pixel centre.
            o << "   rasterizer at the centre (" << num(x + 0.5) << ", " << num(wy + 0.5) << "): edge values E = ("
              << f.edge[0] << ", " << f.edge[1] << ", " << f.edge[2] << "), l = E / (2 area) = "
              << vec(std::array<double, 3>{double(float(f.edge[0]) * f.invArea2), double(float(f.edge[1]) * f.invArea2),
                                           double(float(f.edge[2]) * f.invArea2)}, 3)
              << " (set-up order, counter-clockwise)\n";
            if (bp) {
                const Vec3d b = *bp;
                const double wsum = b.x * clip[0].w + b.y * clip[1].w + b.z * clip[2].w;
                const Vec3d l(b.x * clip[0].w / wsum, b.y * clip[1].w / wsum, b.z * clip[2].w / wsum);
                o << "   screen-space barycentrics l = " << vec(l, 3) << (allInFront ? "" : " (of the homogeneous triangle)")
                  << "\n   1/w = (" << num(1 / clip[0].w) << ", " << num(1 / clip[1].w) << ", " << num(1 / clip[2].w)
                  << "); perspective-correct b_i = (l_i / w_i) / sum(l_j / w_j) = " << vec(b, 3) << "\n";
                jf["screen_barycentrics"] = jvec(l, 3);
                jf["perspective_barycentrics"] = jvec(b, 3);
                const Mesh& m = *inst.mesh;
                if (!m.uvs.empty()) {
                    Vec2 naive, correct;
                    for (int k = 0; k < 3; ++k) {
                        naive += v[std::size_t(k)].uv * float(l[k]);
                        correct += v[std::size_t(k)].uv * float(b[k]);
                    }
                    o << "   uv: screen-linear sum l_i uv_i = " << vec(naive, 2)
                      << "; perspective-correct sum (l_i uv_i / w_i) / sum (l_i / w_i) = " << vec(correct, 2) << "\n";
                    jf["uv_screen_linear"] = jvec(naive, 2);
                    jf["uv_perspective"] = jvec(correct, 2);
                } else {
                    Vec3d naive, correct;
                    for (int k = 0; k < 3; ++k) {
                        naive += v[std::size_t(k)].chain.world.xyz() * l[k];
                        correct += v[std::size_t(k)].chain.world.xyz() * b[k];
                    }
                    o << "   world position: screen-linear sum l_i p_i = " << vec(naive, 3)
                      << "; perspective-correct sum (l_i p_i / w_i) / sum (l_i / w_i) = " << vec(correct, 3) << "\n";
                }
                const double zndc = (b.x * clip[0].z + b.y * clip[1].z + b.z * clip[2].z) / wsum;
                o << "   window depth z = (z_ndc + 1) / 2 = " << num((zndc + 1) / 2)
                  << " (z_ndc is linear in screen space: sum l_i z_ndc,i)\n";
            }
        }
        Json js = Json::array();
        for (int s = 0; s < S; ++s) {
            if (!(f.covered & (1u << s))) continue;
            const bool pass = f.passed & (1u << s);
            pf.samples.push_back(s);
            pf.depth.push_back(f.depth[std::size_t(s)]);
            pf.before.push_back(f.before[std::size_t(s)]);
            o << "   " << (S > 1 ? "sample " + std::to_string(s) + ": " : "") << "depth " << num(f.depth[std::size_t(s)])
              << (pass ? " < " : " >= ") << num(f.before[std::size_t(s)]) << " in the buffer: "
              << (!pass ? "failed, discarded (not shaded)"
                        : (f.wroteDepth & (1u << s)) ? "passed, written"
                                                     : "passed, blended into the colour (a blended material, an anti-aliased edge or an overlay: depth not written)")
              << "\n";
            js.push_back({{"sample", s}, {"depth", f.depth[std::size_t(s)]}, {"before", f.before[std::size_t(s)]},
                          {"passed", pass}});
        }
        if (f.passed) o << "   colour " << rgbText(pf.color) << (int(fi) == winner ? "  <- the winner" : "") << "\n";
        jf["samples"] = js;
        jf["passed"] = pf.passed;
        jf["color"] = rgbJson(pf.color);
        frags.push_back(jf);
        out.fragments.push_back(pf);
    }
    j["fragments"] = frags;

    const std::array<int, 3> pixel = rgbOf(fb.color[at]);
    out.winnerColor = pixel;
    out.winnerDepth = fb.depth[at];
    if (winner < 0) {
        out.hasWinner = false;
        o << "\nno fragment wrote the depth at the " << (S > 1 ? "explained sample" : "pixel") << ": depth "
          << num(fb.depth[at]) << ", the colour in the image " << rgbText(pixel) << "\n";
        j["winner"] = nullptr;
        j["background"] = rgbJson(pixel);
        return;
    }
    const raster::ProbeFragment& wf = r.probe.fragments[std::size_t(winner)];
    out.hasWinner = true;
    out.winnerTriangle = wf.id;
    out.winnerDepth = wf.depth[std::size_t(nearest)];
    Json jw{{"triangle", out.winnerTriangle}, {"depth", out.winnerDepth}, {"color", rgbJson(pixel)}};
    o << "\nwinner: fragment #" << winner + 1 << ", " << objectName(scene, wf) << ", id " << wf.id << ", depth "
      << num(out.winnerDepth) << "\n";

    // The winner's shading, recomputed term by term.
    if (wf.source != raster::ProbeFragment::Source::Line) {
        const MeshInstance& inst = *instanceOf(scene, rc.analytic, wf);
        const raster::DrawContext draw = raster::makeDrawContext(scene, inst, settings, rc.viewProjection, false);
        const std::array<VertexData, 3> v = verticesOf(rc, inst, wf.triangle, draw);
        const Material& mat = draw.materialOf(wf.triangle);
        const Mesh& m = *inst.mesh;
        const bool hasColors = !m.colors.empty();
        const bool flip = wf.backFacing && draw.twoSidedFor(draw.materialOf(wf.triangle));
        std::array<Vec4d, 3> clip{v[0].chain.clip, v[1].chain.clip, v[2].chain.clip};
        const Vec3d b = perspectiveBarycentrics(clip, xn, yn).value_or(Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3));
        Vec3 lit;
        Json js;
        js["mode"] = shadeName(draw.shade);
        o << "shading: " << shadeName(draw.shade) << (flip ? ", two-sided lighting: the normal flipped" : "") << "\n";
        if (draw.shade == ShadeMode::Flat) {
            const Vec3 centroid = (v[0].world + v[1].world + v[2].world) * (1.0f / 3.0f);
            const Vec3 fn = raster::faceNormal(draw, wf.triangle);
            const Vec3 avg = (v[0].color + v[1].color + v[2].color) * (1.0f / 3.0f);
            const SurfaceColors sc = raster::surfaceColors(mat, hasColors ? &avg : nullptr);
            const Lighting L = lightTerms(centroid, flip ? -fn : fn, draw.eye, sc, draw.lights, *draw.lightModel);
            o << "  once per face, at the centroid " << vec(centroid, 3) << " with the face normal "
              << vec(flip ? -fn : fn, 3) << "\n";
            printLighting(o, L, draw.lights, "    ");
            lit = L.library;
            js["lighting"] = lightingJson(L);
        } else if (draw.shade == ShadeMode::Gouraud) {
            o << "  lit at each vertex, the colours interpolated with the perspective-correct b\n";
            Json jl = Json::array();
            for (int k = 0; k < 3; ++k) {
                const VertexData& d = v[std::size_t(k)];
                const SurfaceColors sc = raster::surfaceColors(mat, hasColors ? &d.color : nullptr);
                const Lighting L = lightTerms(d.world, flip ? -d.normal : d.normal, draw.eye, sc, draw.lights, *draw.lightModel);
                o << "  v" << k << " at " << vec(d.world, 3) << ", n " << vec(flip ? -d.normal : d.normal, 3) << ":\n";
                printLighting(o, L, draw.lights, "    ");
                lit += L.library * float(b[k]);
                jl.push_back(lightingJson(L));
            }
            o << "  interpolated: " << vec(lit, 3) << "\n";
            js["vertices"] = jl;
        } else {
            Vec3 p, n, c;
            for (int k = 0; k < 3; ++k) {
                p += v[std::size_t(k)].world * float(b[k]);
                n += v[std::size_t(k)].normal * float(b[k]);
                c += v[std::size_t(k)].color * float(b[k]);
            }
            const Vec3 nn = length(n) > 0 ? normalize(n) : Vec3(0, 0, 0);
            o << "  per pixel: p = sum b_i p_i = " << vec(p, 3) << ", n = normalize(sum b_i n_i) = normalize(" << vec(n, 3)
              << ") = " << vec(flip ? -nn : nn, 3) << "\n";
            const SurfaceColors sc = raster::surfaceColors(mat, hasColors ? &c : nullptr);
            const Lighting L = lightTerms(p, flip ? -nn : nn, draw.eye, sc, draw.lights, *draw.lightModel);
            printLighting(o, L, draw.lights, "    ");
            lit = L.library;
            js["lighting"] = lightingJson(L);
        }
        if (mat.texture >= 0 && std::size_t(mat.texture) < scene.textures.size() && !m.uvs.empty()) {
            const TextureMap& map = scene.textures[std::size_t(mat.texture)];
            auto uvAt = [&](int px, int py) {
                const auto q = perspectiveBarycentrics(clip, 2.0 * (px + 0.5) / W - 1.0, 2.0 * (py + 0.5) / H - 1.0)
                                   .value_or(Vec3d(1.0 / 3, 1.0 / 3, 1.0 / 3));
                return v[0].uv * float(q.x) + v[1].uv * float(q.y) + v[2].uv * float(q.z);
            };
            const int qx = raster::quadOriginX(x), qy = raster::quadOriginY(wy);
            const Vec2 uv = uvAt(x, wy);
            const Vec2 uv00 = uvAt(qx, qy), uv01 = uvAt(qx, qy + 1), uv10 = uvAt(qx + 1, qy + raster::kQuadRowY);
            const Vec2 ddx = uv10 - (raster::kQuadRowY ? uv01 : uv00), ddy = uv01 - uv00;
            o << "texture " << mat.texture << ": uv = sum b_i uv_i = " << vec(uv, 2) << ", over the 2x2 quad d/dx "
              << vec(ddx, 2) << ", d/dy " << vec(ddy, 2) << "\n";
            if (map.texture) {
                const SampleExplanation se = explainSample(*map.texture, map.sampler, uv, ddx, ddy);
                o << "  lambda = " << num(se.lambda) << (se.magnified ? " (magnified)" : " (minified)") << ", "
                  << se.levels.size() << " level" << (se.levels.size() == 1 ? "" : "s");
                for (const LevelLookup& lv : se.levels) o << " [level " << lv.level << " " << lv.width << "x" << lv.height << "]";
                o << ", texel colour " << vec(se.color, 4) << "\n";
                const Vec3 textured = applyTextureToLitColor(lit, se.color, map.env, map.envColor);
                o << "  applied to the lit colour: " << vec(textured, 3) << "\n";
                lit = textured;
                js["texture"] = {{"uv", jvec(uv, 2)}, {"lambda", se.lambda}, {"texel", jvec(se.color, 4)}};
            }
        }
        const std::array<int, 3> recomputed = rgbOf(toRgba8(lit));
        o << "  8-bit: " << rgbText(recomputed) << "; the rasterizer's fragment: " << rgbText(rgbOf(wf.color))
          << (recomputed == rgbOf(wf.color) ? " (the same)" : " (float rounding in the renderer's order of operations)")
          << "\n";
        js["recomputed_color"] = rgbJson(recomputed);
        jw["shading"] = js;
    }
    if (scene.fog.enabled()) {
        // Fog, as the renderer applies it: on the stored sample at its window depth (fog.h).
        const float c = raster::FogCoordinate(scene.camera.projection(float(settings.width) / float(settings.height)))(
            out.winnerDepth);
        const float f = fogFactor(scene.fog, c);
        const std::array<int, 3> fogged = rgbOf(applyFog(scene.fog, wf.color, c));
        o << "fog (" << fogModeName(scene.fog.mode) << "): c = |z_eye| = " << num(c) << " (from the window depth "
          << num(out.winnerDepth) << "), f = " << num(f) << ": " << rgbText(rgbOf(wf.color)) << " f + fog colour "
          << vec(scene.fog.color, 3) << " (1 - f) = " << rgbText(fogged) << "\n";
        jw["fog"] = {{"mode", fogModeName(scene.fog.mode)}, {"coordinate", c}, {"factor", f}, {"color", rgbJson(fogged)}};
    }
    o << "final colour in the image: " << rgbText(pixel);
    if (S > 1) {
        o << " = the average of the samples";
        for (int s = 0; s < S; ++s) o << " " << rgbText(rgbOf(r.probe.finalColor[std::size_t(s)]));
    }
    o << "\n";
    j["winner"] = jw;
}

// ---- the ray caster --------------------------------------------------------------------------

void explainRaycast(const Scene& scene, const RenderSettings& settingsIn, int x, int y, ThreadPool& pool,
                    PixelExplanation& out, std::ostream& o, Json& j) {
    RenderSettings settings = settingsIn;
    settings.progress = nullptr;
    const int H = settings.height;
    const int wy = H - 1 - y;
    const SceneAccel accel(scene, pool);
    const RayPixelTrace trace = traceRaycastPixel(accel, settings, x, wy);
    const PrimitiveIds ids = primitiveIds(scene);
    const int explained = std::max(trace.nearestSample, 0);
    out.explainedSample = explained;
    o << "Pixel (" << x << ", " << y << ") of " << settings.width << " x " << H << " (row 0 at the top; window y = " << wy
      << "), ray caster, " << trace.samples.size() << (trace.samples.size() == 1 ? " ray" : " rays")
      << (settings.shadows ? ", shadows" : "") << "\n";
    if (trace.samples.size() > 1) {
        for (std::size_t k = 0; k < trace.samples.size(); ++k) {
            const auto& s = trace.samples[k];
            o << "  sample " << k << " at " << vec(s.position, 2) << ": " << (s.hit ? "hit, t = " + num(s.nearest.t) : "missed")
              << ", colour " << vec(s.color, 3) << "\n";
        }
        o << "explained: sample " << explained << " (the nearest hit: the pixel keeps its depth and id)\n";
    }
    const RayPixelTrace::Sample& s = trace.samples[std::size_t(explained)];
    const Ray& ray = s.ray;
    o << "primary ray: origin " << vec(ray.origin, 3) << ", direction " << vec(ray.dir, 3) << ", t in [" << num(ray.tMin)
      << ", " << num(ray.tMax) << "] (t is the view depth: the direction has eye-space z = -1)\n"
      << "every object tested (nearest t of each, by brute force; the BVH finds the same nearest):\n";
    Json frags = Json::array();
    auto add = [&](const std::string& name, std::int64_t id, std::optional<double> t, const std::string& detail) {
        PixelFragment f;
        f.object = name;
        f.triangle = id;
        f.t = t.value_or(0);
        f.passed = s.hit && t && std::abs(*t - double(s.nearest.t)) <= 1e-6 * std::max(1.0, std::abs(*t));
        o << "  " << name << ": " << (t ? "t = " + num(*t) + (id >= 0 ? " (id " + std::to_string(id) + ")" : "") : "missed")
          << detail << "\n";
        frags.push_back({{"object", name}, {"triangle", id}, {"t", t ? Json(*t) : Json(nullptr)}});
        out.fragments.push_back(f);
    };
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshInstance& inst = scene.meshes[i];
        if (!inst.mesh) continue;
        const Mesh& m = *inst.mesh;
        std::optional<double> best;
        std::int64_t bestTri = -1;
        for (std::size_t t = 0; t < m.triangleCount(); ++t) {
            const Vec3 p0 = transformPoint(inst.model, m.positions[m.indices[3 * t]]);
            const Vec3 p1 = transformPoint(inst.model, m.positions[m.indices[3 * t + 1]]);
            const Vec3 p2 = transformPoint(inst.model, m.positions[m.indices[3 * t + 2]]);
            const auto h = intersectWatertight(ray, p0, p1, p2);
            if (h && h->t >= ray.tMin && h->t <= ray.tMax && (!best || h->t < *best)) {
                best = h->t;
                bestTri = ids.firstOfMesh[i] + std::int64_t(t);
            }
        }
        add("mesh " + std::to_string(i), bestTri, best, " (" + std::to_string(m.triangleCount()) + " triangles)");
    }
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& sp = scene.spheres[i];
        const SphereExplanation e = explainSphere(ray, sp.center, sp.radius);
        std::optional<double> t;
        if (e.realRoots) {
            if (e.t0 >= ray.tMin && e.t0 <= ray.tMax) t = e.t0;
            else if (e.t1 >= ray.tMin && e.t1 <= ray.tMax) t = e.t1;
        }
        add("sphere " + std::to_string(i), ids.firstSphere + std::int64_t(i), t,
            ": a t^2 + b t + c = 0 with a = " + num(e.a) + ", b = " + num(e.b) + ", c = " + num(e.c) +
                ", discriminant " + num(e.discriminant) +
                (e.realRoots ? ", roots " + num(e.t0) + ", " + num(e.t1) : ", no real root"));
    }
    for (std::size_t i = 0; i < scene.planes.size(); ++i) {
        const Plane& p = scene.planes[i];
        if (!(length(p.normal) > 0)) continue;
        const auto h = p.halfSize > 0 ? intersectSquare(ray, p.point, p.normal, p.halfSize)
                                      : intersectPlane(ray, p.point, p.normal);
        std::optional<double> t;
        if (h && h->t >= ray.tMin && h->t <= ray.tMax) t = h->t;
        add("plane " + std::to_string(i), ids.firstPlane + std::int64_t(i), t, "");
    }
    j["fragments"] = frags;
    out.winnerColor = rgbOf(trace.color);
    out.winnerDepth = trace.depth;
    if (trace.nearestSample < 0) {
        out.hasWinner = false;
        bool passedThrough = false;  // hits on blended or cut-out surfaces only (shading/blend.h)
        for (const auto& sample : trace.samples) passedThrough = passedThrough || sample.hit;
        if (passedThrough)
            o << "no opaque surface was hit: the colour seen through blended or cut-out surfaces "
              << rgbText(out.winnerColor) << ", depth 1\n";
        else
            o << "nothing was hit: the background " << rgbText(out.winnerColor) << ", depth 1\n";
        j["winner"] = nullptr;
        j["background"] = rgbJson(out.winnerColor);
        return;
    }
    out.hasWinner = true;
    out.winnerTriangle = trace.id;
    const SurfacePoint sp = accel.surface(ray, s.nearest);
    o << "nearest hit: id " << trace.id << ", t = " << num(s.nearest.t) << ", point " << vec(sp.point, 3)
      << ", window depth " << num(trace.depth) << "\n";
    Vec3 n = sp.shadingNormal;
    const bool back = dot(sp.geometricNormal, ray.dir) > 0.0f;
    if ((scene.lightModel.twoSided || sp.material->doubleSided) && back) n = -n;
    o << "  shading normal " << vec(n, 3) << (back ? " (the back side)" : "") << "\n";
    std::vector<char> shadowStore(scene.lights.size(), 0);
    Json jsh = Json::array();
    for (const auto& sr : s.shadows) {
        if (!sr.cast) {
            o << "  shadow ray to light " << sr.light << ": not cast (the point faces away from it)\n";
            jsh.push_back({{"light", sr.light}, {"cast", false}});
            continue;
        }
        shadowStore[std::size_t(sr.light)] = sr.occluded;
        o << "  shadow ray to light " << sr.light << ": origin " << vec(sr.ray.origin, 3) << ", direction "
          << vec(sr.ray.dir, 3) << (sr.occluded ? ": blocked, in shadow" : ": reaches the light") << "\n";
        jsh.push_back({{"light", sr.light}, {"cast", true}, {"origin", jvec(sr.ray.origin, 3)},
                       {"direction", jvec(sr.ray.dir, 3)}, {"occluded", sr.occluded}});
    }
    std::array<bool, 64> shadowed{};
    for (std::size_t i = 0; i < shadowStore.size() && i < shadowed.size(); ++i) shadowed[i] = shadowStore[i] != 0;
    SurfaceColors colors = SurfaceColors::of(*sp.material);
    if (sp.hasColor) colors.ambient = colors.diffuse = sp.color;
    const Lighting L = lightTerms(sp.point, n, scene.camera.eye, colors, scene.lights, scene.lightModel,
                                  std::span<const bool>(shadowed.data(), std::min(scene.lights.size(), shadowed.size())));
    o << "  Blinn-Phong at the hit (per pixel, as Phong):\n";
    printLighting(o, L, scene.lights, "    ", std::span<const bool>(shadowed.data(), std::min(scene.lights.size(), shadowed.size())));
    if (sp.material->texture >= 0) o << "  textured at uv " << vec(sp.uv, 2) << "\n";
    if (sp.material->reflectivity > 0 || sp.material->transparency > 0)
        o << "  reflectivity " << num(sp.material->reflectivity) << ", transparency " << num(sp.material->transparency)
          << " (secondary rays up to --bounces " << settings.bounces << ")\n";
    Json jfog = nullptr;
    if (scene.fog.enabled()) {
        const float c = RayCamera(scene.camera, settings.width, settings.height).eyePlaneDepth(sp.point);
        const float f = fogFactor(scene.fog, c);
        o << "  fog (" << fogModeName(scene.fog.mode) << "): c = |z_eye| = " << num(c) << ", f = " << num(f)
          << ": the shaded colour f + fog colour " << vec(scene.fog.color, 3) << " (1 - f), in the sample colour\n";
        jfog = {{"mode", fogModeName(scene.fog.mode)}, {"coordinate", c}, {"factor", f}};
    }
    o << "  sample colour " << vec(s.color, 3) << "\nfinal colour in the image: " << rgbText(out.winnerColor) << "\n";
    j["winner"] = {{"triangle", out.winnerTriangle},
                   {"depth", out.winnerDepth},
                   {"color", rgbJson(out.winnerColor)},
                   {"t", s.nearest.t},
                   {"point", jvec(sp.point, 3)},
                   {"shadow_rays", jsh},
                   {"lighting", lightingJson(L)}};
    if (!jfog.is_null()) j["winner"]["fog"] = jfog;
}

}  // namespace
}  // namespace pixel_explain

PixelExplanation explainPixel(const Scene& scene, const RenderSettings& settings, RendererKind renderer, int x, int y,
                              ThreadPool& pool) {
    if (x < 0 || y < 0 || x >= settings.width || y >= settings.height)
        throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    std::to_string(settings.width) + " x " + std::to_string(settings.height) + " image");
    PixelExplanation out;
    out.x = x;
    out.y = y;
    out.renderer = renderer;
    out.samples = std::max(settings.samples, 1);
    using namespace pixel_explain;
    std::ostringstream text;
    Json j;
    j["pixel"] = {x, y};
    j["renderer"] = renderer == RendererKind::Raycast ? "raycast" : "raster";
    j["samples"] = out.samples;
    if (renderer == RendererKind::Raycast)
        explainRaycast(scene, settings, x, y, pool, out, text, j);
    else
        explainRaster(scene, settings, x, y, pool, out, text, j);
    j["explained_sample"] = out.explainedSample;
    out.text = text.str();
    out.json = j.dump(2);
    return out;
}

}  // namespace prism
