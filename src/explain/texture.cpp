#include "prism/explain/texture.h"

#include <algorithm>
#include <cmath>

#include <nlohmann/json.hpp>

#include "prism/geometry/mesh.h"

namespace prism {

namespace {

nlohmann::json texNum(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
}

template <typename V>
nlohmann::json texVec(const V& v, int n) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < n; ++i) a.push_back(texNum(v[i]));
    return a;
}

nlohmann::json levelJson(const LevelLookup& L) {
    nlohmann::json texels = nlohmann::json::array();
    for (int k = 0; k < L.count; ++k)
        texels.push_back({{"i", L.texels[k].x}, {"j", L.texels[k].y}, {"border", L.border[k]},
                          {"value", texVec(L.values[k], 4)}, {"weight", L.weights[k]}});
    auto axisJson = [&](const AxisLookup& a) {
        nlohmann::json j = {{"texel", texNum(a.texel)}, {"base", a.base}, {"index0", a.index0}};
        if (L.linear) {
            j["frac"] = a.frac;
            j["index1"] = a.index1;
        }
        return j;
    };
    return {{"level", L.level}, {"width", L.width}, {"height", L.height}, {"filter", L.linear ? "linear" : "nearest"},
            {"s", axisJson(L.s)}, {"t", axisJson(L.t)}, {"texels", texels}, {"color", texVec(L.color, 4)}};
}

}  // namespace

std::optional<Wrap> wrapOfName(const std::string& v) {
    if (v == "repeat") return Wrap::Repeat;
    if (v == "clamp" || v == "clamp-to-edge") return Wrap::ClampToEdge;
    if (v == "mirror" || v == "mirrored-repeat") return Wrap::MirroredRepeat;
    if (v == "border" || v == "clamp-to-border") return Wrap::ClampToBorder;
    return std::nullopt;
}

std::optional<Filter> filterOfName(const std::string& v) {
    if (v == "nearest") return Filter::Nearest;
    if (v == "linear" || v == "bilinear") return Filter::Linear;
    if (v == "nearest-mipmap-nearest") return Filter::NearestMipmapNearest;
    if (v == "linear-mipmap-nearest") return Filter::LinearMipmapNearest;
    if (v == "nearest-mipmap-linear") return Filter::NearestMipmapLinear;
    if (v == "trilinear" || v == "linear-mipmap-linear") return Filter::LinearMipmapLinear;
    return std::nullopt;
}

const char* wrapName(Wrap w) {
    switch (w) {
        case Wrap::Repeat: return "repeat";
        case Wrap::ClampToEdge: return "clamp";
        case Wrap::MirroredRepeat: return "mirror";
        case Wrap::ClampToBorder: return "border";
    }
    return "?";
}

const char* filterName(Filter f) {
    switch (f) {
        case Filter::Nearest: return "nearest";
        case Filter::Linear: return "linear";
        case Filter::NearestMipmapNearest: return "nearest-mipmap-nearest";
        case Filter::LinearMipmapNearest: return "linear-mipmap-nearest";
        case Filter::NearestMipmapLinear: return "nearest-mipmap-linear";
        case Filter::LinearMipmapLinear: return "trilinear (linear-mipmap-linear)";
    }
    return "?";
}

Filter magFilterOf(Filter f) {
    return (f == Filter::Nearest || f == Filter::NearestMipmapNearest || f == Filter::NearestMipmapLinear) ? Filter::Nearest
                                                                                                           : Filter::Linear;
}

Texture explainGradientTexture(int w, int h, ColorSpace space) {
    std::vector<Rgba8> texels(std::size_t(w) * std::size_t(h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::uint32_t r = w > 1 ? std::uint32_t(std::lround(255.0 * i / (w - 1))) : 0u;
            const std::uint32_t g = h > 1 ? std::uint32_t(std::lround(255.0 * j / (h - 1))) : 0u;
            texels[std::size_t(j) * std::size_t(w) + std::size_t(i)] = r | (g << 8) | (0xffu << 24);
        }
    return Texture::fromTexels(w, h, std::move(texels), space);
}

SampleExplanation explainTextureLookup(const Texture& tex, const Sampler& s, const TextureLookup& lookup) {
    if (lookup.lod) return explainSampleLod(tex, s, lookup.uv, *lookup.lod);
    const auto& d = lookup.duv;
    return explainSample(tex, s, lookup.uv, d ? Vec2{(*d)[0], (*d)[1]} : Vec2{0, 0}, d ? Vec2{(*d)[2], (*d)[3]} : Vec2{0, 0});
}

std::string explainTextureLookupJson(const Texture& tex, const std::string& name, const Sampler& s,
                                     const TextureLookup& lookup, int indent) {
    const SampleExplanation e = explainTextureLookup(tex, s, lookup);
    const Vec2 uv = lookup.uv;
    const Vec2 wrapped{wrapCoordinate(s.wrapS, uv.x), wrapCoordinate(s.wrapT, uv.y)};
    nlohmann::json j;
    j["texture"] = {{"name", name}, {"width", tex.width()}, {"height", tex.height()}, {"levels", tex.levelCount()}};
    j["uv"] = texVec(uv, 2);
    j["wrap"] = {{"s", {{"mode", wrapName(s.wrapS)}, {"wrapped", wrapped.x}}},
                 {"t", {{"mode", wrapName(s.wrapT)}, {"wrapped", wrapped.y}}}};
    nlohmann::json lodj = {{"lambda_base", texNum(e.lambdaBase)}, {"lambda", texNum(e.lambda)}, {"magnified", e.magnified},
                           {"filter", filterName(e.filter)}, {"level_blend", e.levelBlend}};
    if (e.fromDerivatives) {
        lodj["duv_dx"] = texVec(e.dUVdx, 2);
        lodj["duv_dy"] = texVec(e.dUVdy, 2);
        lodj["rho2"] = texNum(e.rho2);
        lodj["mode"] = s.lodMode == LodMode::Exact ? "exact" : "llvmpipe";
    }
    j["lod"] = lodj;
    j["levels"] = nlohmann::json::array();
    for (const auto& L : e.levels) j["levels"].push_back(levelJson(L));
    j["color"] = texVec(e.color, 4);
    return j.dump(indent);
}

UvMappingExplanation explainUvMapping(bool sphere, Vec3 p, const UvFrame& frame, float height,
                                      const std::optional<std::array<Vec3, 3>>& triangle) {
    UvMappingExplanation e;
    e.sphere = sphere;
    e.point = p;
    e.frame = frame;
    e.height = height;
    // The frame as texcoords.h defines it (the library validates it in sphericalUV first).
    e.uv = sphere ? sphericalUV(p, frame) : cylindricalUV(p, frame, height);
    e.axis = normalize(frame.axis);
    e.seam = normalize(frame.seam - e.axis * dot(frame.seam, e.axis));
    e.quarter = frame.clockwise ? cross(e.seam, e.axis) : cross(e.axis, e.seam);
    e.offset = p - frame.center;
    e.along = dot(e.offset, e.axis);
    e.perp = length(e.offset - e.axis * e.along);
    e.theta = std::atan2(double(dot(e.offset, e.quarter)), double(dot(e.offset, e.seam)));
    e.theta2pi = e.theta < 0 ? e.theta + 2 * kPi : e.theta;
    e.len = length(e.offset);
    e.phi = e.len > 0 ? std::acos(std::clamp(double(e.along) / double(e.len), -1.0, 1.0)) : 0.0;
    e.onAxis = e.perp <= 1e-6f * std::max(1.0f, e.len);
    if (triangle) {
        e.triangle = triangle;
        Mesh tri;
        tri.positions.assign(triangle->begin(), triangle->end());
        tri.indices = {0, 1, 2};
        if (sphere) generateSphericalUVs(tri, frame);
        else generateCylindricalUVs(tri, frame, height);
        for (std::size_t c = 0; c < 3; ++c) {
            const Vec3& q = (*triangle)[c];
            e.rawUvs[c] = sphere ? sphericalUV(q, frame) : cylindricalUV(q, frame, height);
            e.meshUvs[c] = tri.uvs[tri.indices[c]];
        }
    }
    return e;
}

std::string explainUvMappingJson(const UvMappingExplanation& e, int indent) {
    nlohmann::json j;
    j["map"] = e.sphere ? "sphere" : "cylinder";
    j["point"] = texVec(e.point, 3);
    j["frame"] = {{"center", texVec(e.frame.center, 3)}, {"axis", texVec(e.axis, 3)}, {"seam", texVec(e.seam, 3)},
                  {"quarter", texVec(e.quarter, 3)}};
    if (!e.sphere) j["height"] = e.height;
    j["theta"] = e.theta2pi;
    if (e.sphere) j["phi"] = e.phi;
    j["on_axis"] = e.onAxis;
    j["uv"] = texVec(e.uv, 2);
    if (e.triangle) {
        nlohmann::json corners = nlohmann::json::array();
        for (std::size_t c = 0; c < 3; ++c)
            corners.push_back({{"point", texVec((*e.triangle)[c], 3)}, {"raw_uv", texVec(e.rawUvs[c], 2)},
                               {"uv", texVec(e.meshUvs[c], 2)}});
        j["triangle"] = corners;
    }
    return j.dump(indent);
}

}  // namespace prism
