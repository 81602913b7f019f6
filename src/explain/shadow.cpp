// explainShadow: the shadow-map test at one pixel (prism/explain/shadow.h).
#include "prism/explain/shadow.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "prism/raster/renderer.h"
#include "prism/scene/tessellate.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

namespace prism {

namespace {

using Json = nlohmann::ordered_json;

/// 7 significant digits (a float's), -0 printed as 0.
std::string num(double v) {
    if (v == 0) v = 0;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.7g", v);
    return buf;
}
std::string vec3(const Vec3d& v) {
    char buf[96];  // snprintf: GCC 12's -Wrestrict misfires on the equivalent string concatenation
    std::snprintf(buf, sizeof buf, "(%s, %s, %s)", num(v.x).c_str(), num(v.y).c_str(), num(v.z).c_str());
    return buf;
}
Json jnum(double v) { return std::isfinite(v) ? Json(v == 0 ? 0.0 : v) : Json(v > 0 ? "inf" : "-inf"); }
Json jvec3(const Vec3d& v) { return Json::array({jnum(v.x), jnum(v.y), jnum(v.z)}); }

const char* kindName(raster::LightShadowMap::Kind k) {
    switch (k) {
        case raster::LightShadowMap::Kind::Directional: return "directional";
        case raster::LightShadowMap::Kind::Spot: return "spot";
        case raster::LightShadowMap::Kind::Cube: return "cube";
    }
    return "?";
}
const char* kFaceNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

std::string objectName(const raster::ProbeFragment& f) {
    using Source = raster::ProbeFragment::Source;
    switch (f.source) {
        case Source::Mesh: return "mesh " + std::to_string(f.object);
        case Source::Sphere: return "sphere " + std::to_string(f.object);
        case Source::Plane: return "plane " + std::to_string(f.object);
        case Source::Line: return "line";
    }
    return "?";
}

}  // namespace

ShadowExplanation explainShadow(const Scene& scene, const RenderSettings& settingsIn, int x, int y, int light,
                                ThreadPool& pool) {
    RenderSettings settings = settingsIn;
    settings.shadows = true;
    settings.progress = nullptr;
    const int W = settings.width, H = settings.height;
    if (x < 0 || y < 0 || x >= W || y >= H)
        throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") is outside the " +
                    std::to_string(W) + " x " + std::to_string(H) + " image");
    if (scene.lights.empty()) throw Error("the scene has no lights, so nothing casts a shadow");
    if (light < -1 || light >= int(scene.lights.size()))
        throw Error("--light " + std::to_string(light) + ": the scene has " + std::to_string(scene.lights.size()) +
                    " light" + (scene.lights.size() == 1 ? "" : "s") + " (0 to " +
                    std::to_string(scene.lights.size() - 1) + ")");
    checkShadowMapSettings(settings.shadowMap);

    ShadowExplanation out;
    out.x = x;
    out.y = y;
    // The visible point: the probe's winning fragment at the explained (nearest) sample.
    const int wy = H - 1 - y;
    raster::RasterDebug debug;
    debug.probe = std::array<int, 2>{x, wy};
    const raster::RasterResult r = raster::renderRasterDetailed(scene, settings, pool, debug);
    int nearest = 0;
    for (int s = 1; s < settings.samples; ++s)
        if (r.probe.finalDepth[std::size_t(s)] < r.probe.finalDepth[std::size_t(nearest)]) nearest = s;
    const raster::ProbeFragment* winner = nullptr;
    for (const raster::ProbeFragment& f : r.probe.fragments)
        if ((f.wroteDepth & (1u << nearest)) && f.source != raster::ProbeFragment::Source::Line) winner = &f;
    if (winner && winner->positionOffset >= 0) {
        // The fragment stage's position: shadePixel's perspective-correct weights, in its order.
        float l[3], q[3];
        for (int k = 0; k < 3; ++k) l[k] = float(winner->edge[std::size_t(k)]) * winner->invArea2;
        for (int k = 0; k < 3; ++k) q[k] = l[k] * winner->invW[std::size_t(k)];
        const float inv = 1.0f / (q[0] + q[1] + q[2]);
        for (float& w : q) w *= inv;
        const int o = winner->positionOffset;
        float p[3];
        for (int c = 0; c < 3; ++c)
            p[c] = q[0] * winner->varyings[0][std::size_t(o + c)] + q[1] * winner->varyings[1][std::size_t(o + c)] +
                   q[2] * winner->varyings[2][std::size_t(o + c)];
        out.point = {p[0], p[1], p[2]};
        out.hasPoint = true;
        out.object = objectName(*winner);
    }

    std::ostringstream t;
    Json j;
    j["pixel"] = Json::array({x, y});
    const ShadowMapSettings& ms = settings.shadowMap;
    const int taps = ms.filter == ShadowFilter::Pcf ? ms.pcfSize : 1;
    j["settings"] = {{"filter", shadowFilterName(ms.filter)}, {"pcf_size", taps}, {"resolution", ms.resolution},
                     {"bias", ms.bias}, {"slope_bias", ms.slopeBias}};
    t << "Shadow maps at pixel (" << x << ", " << y << ") of " << W << " x " << H
      << " (row 0 at the top), rasterizer; maps of " << ms.resolution << " x " << ms.resolution << " texels, bias "
      << num(ms.bias) << ", slope bias " << num(ms.slopeBias) << ", "
      << (taps > 1 ? "PCF " + std::to_string(taps) + " x " + std::to_string(taps) : std::string("no filtering"))
      << "\n";
    if (!out.hasPoint) {
        t << "nothing is drawn there (the background): no shadow test\n";
        j["point"] = nullptr;
        j["lights"] = Json::array();
        out.text = t.str();
        out.json = j.dump(2);
        return out;
    }
    const Vec3d p = Vec3d(out.point);
    t << "the visible point p = " << vec3(p) << " (" << out.object
      << "), the world position the fragment stage interpolates\n";
    j["point"] = jvec3(p);
    j["object"] = out.object;

    const auto analytic = tessellateAnalytic(scene);
    const raster::ShadowMaps maps =
        raster::buildShadowMaps(scene, scene.meshes, analytic, ms, float(W) / float(H), pool);
    Json jl = Json::array();
    for (int i = 0; i < int(scene.lights.size()); ++i) {
        if (light >= 0 && i != light) continue;
        const raster::LightShadowMap& L = maps.lights[std::size_t(i)];
        const raster::ShadowLookup s = raster::lookupShadow(maps, std::size_t(i), out.point);
        const raster::ShadowFace& f = L.faces[std::size_t(s.face)];
        out.lights.push_back(i);
        out.lookups.push_back(s);
        Json e;
        e["light"] = i;
        e["map"] = kindName(L.kind);
        e["face"] = s.face;
        e["perspective"] = f.perspective;
        e["frame"] = {{"origin", jvec3(f.origin)}, {"axis_x", jvec3(f.axisX)}, {"axis_y", jvec3(f.axisY)},
                      {"forward", jvec3(f.forward)}};
        e["scale"] = Json::array({jnum(f.scaleX), jnum(f.scaleY)});
        e["near"] = jnum(f.near);
        e["resolution"] = f.resolution;
        e["in_front"] = s.inFront;
        e["depth"] = jnum(s.depth);
        e["uv"] = Json::array({jnum(s.u), jnum(s.v)});
        t << "\nlight " << i << ": ";
        switch (L.kind) {
            case raster::LightShadowMap::Kind::Directional:
                t << "directional, an orthographic map along " << vec3(f.forward) << " fitted to the visible scene ("
                  << num(2 / f.scaleX) << " x " << num(2 / f.scaleY) << " world units)\n";
                break;
            case raster::LightShadowMap::Kind::Spot:
                t << "spot at " << vec3(L.lightPosition) << ", a perspective map along " << vec3(f.forward) << " (half angle "
                  << num(std::atan(1 / f.scaleX) * 180 / 3.14159265358979323846) << " degrees)\n";
                break;
            case raster::LightShadowMap::Kind::Cube:
                t << "point at " << vec3(L.lightPosition) << ", a cube map: face " << kFaceNames[s.face]
                  << " (the major axis of p - light), 90 degrees\n";
                break;
        }
        const Vec3d rel = p - f.origin;
        t << "  light space: x = (p - o).ax = " << num(dot(rel, f.axisX)) << ", y = (p - o).ay = "
          << num(dot(rel, f.axisY)) << ", depth d = (p - o).forward = " << num(s.depth) << "\n";
        if (!s.inFront) {
            t << "  p is not in front of the map (d <= near = " << num(f.near) << "): lit\n";
        } else {
            t << "  map coordinates: " << (f.perspective ? "s = x / (d tan), t = y / (d tan)" : "s = x / half width, t = y / half height")
              << ", (u, v) = ((s + 1) / 2, (t + 1) / 2) * " << f.resolution << " = (" << num(s.u) << ", " << num(s.v)
              << ") texels\n";
            if (taps > 1) t << "  PCF: " << taps << " x " << taps << " taps at (u + ox, v + oy)\n";
        }
        Json jt = Json::array();
        int lit = 0;
        for (const raster::ShadowTap& tap : s.taps) {
            Json q;
            q["offset"] = Json::array({tap.ox, tap.oy});
            q["texel"] = Json::array({tap.tx, tap.ty});
            q["in_map"] = tap.inMap;
            q["stored"] = jnum(tap.stored);
            q["slope"] = jnum(tap.slope);
            q["bias"] = jnum(tap.bias);
            q["shadowed"] = tap.shadowed;
            jt.push_back(q);
            lit += !tap.shadowed;
            char whereBuf[64] = "  ";
            if (taps > 1) std::snprintf(whereBuf, sizeof whereBuf, "  tap (%s, %s): ", num(tap.ox).c_str(), num(tap.oy).c_str());
            const std::string where = whereBuf;
            if (!tap.inMap) {
                t << where << "texel (" << tap.tx << ", " << tap.ty << ") is off the map: lit\n";
                continue;
            }
            t << where << "texel (" << tap.tx << ", " << tap.ty << "): stored depth z = " << num(tap.stored);
            if (!std::isfinite(tap.stored)) {
                t << " (nothing drawn there): lit\n";
                continue;
            }
            t << ", slope m = " << num(tap.slope) << " per texel\n";
            t << std::string(where.size(), ' ') << "bias = B + S m (1 + |ox| + |oy|) = " << num(ms.bias) << " + "
              << num(ms.slopeBias) << " * " << num(tap.slope) << " * " << num(1 + std::abs(tap.ox) + std::abs(tap.oy))
              << " = " << num(tap.bias) << "; d - z = "
              << num(s.depth - double(tap.stored)) << (tap.shadowed ? " > bias: in shadow\n" : " <= bias: lit\n");
        }
        e["taps"] = jt;
        e["visibility"] = s.visibility;
        t << "  visibility " << num(s.visibility);
        if (s.taps.size() > 1) t << " (" << lit << " of " << s.taps.size() << " taps lit)";
        t << (s.visibility == 1 ? ": the light's diffuse and specular reach p in full\n"
              : s.visibility == 0 ? ": in shadow, only the light's ambient term remains\n"
                                  : ": its diffuse and specular scaled by this fraction\n");
        jl.push_back(e);
    }
    j["lights"] = jl;
    out.text = t.str();
    out.json = j.dump(2);
    return out;
}

}  // namespace prism
