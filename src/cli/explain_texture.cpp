// prism explain texture: one texture lookup (wrap, texels, bilinear weights, level of detail,
// mip levels) and the spherical/cylindrical mapping of a point, with numbers. The figures come
// from the library (explainSample, sample, sphericalUV, generateSphericalUVs, ...); this file
// only parses and prints.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/shading/texcoords.h"
#include "prism/shading/texture_explain.h"

namespace prism::cli {

namespace {

const char* kTextureHelp = R"HELP(usage: prism explain texture --uv S,T [texture] [sampler] [--lod L | --duv DSDX,DTDX,DSDY,DTDY] [--json]
       prism explain texture --map sphere|cylinder --point X,Y,Z [frame] [--triangle "P0;P1;P2"] [--json]

How a texture coordinate becomes a colour, as OpenGL samples a texture: the wrap of each
coordinate, the texel coordinates u = s * width, v = t * height, the texel(s) chosen (nearest:
floor(u); linear: floor(u - 1/2) and the next, weights (1-a)(1-b), a(1-b), (1-a)b, ab), the
level of detail lambda from the derivatives, the mip level(s) and the final colour. Every
number is the library's (prism::explainSample, checked against prism::sample).

With --map, the generated texture coordinates of a point instead: theta about the axis from
the seam, phi from the axis, (s, t) = (theta / 2pi, 1 - phi / pi) for a sphere or
(theta / 2pi, height along the axis / H) for a cylinder; with --triangle, how
generateSphericalUVs / generateCylindricalUVs handle a triangle across the seam or at a pole.

texture (default: --size 4x4, a gradient: texel (i, j) = (255 i / (w-1), 255 j / (h-1), 0, 255)):
  --size WxH             the gradient's size (1..4096 each)
  --checker N            an N x N checkerboard (white cell at s = t = 0) of --size instead
  --texture FILE         a PNG or JPEG (row 0 of the file is the top, t = 1)
  --srgb                 decode the texels as sRGB (GL_SRGB8_ALPHA8)
sampler:
  --wrap MODE            both axes: repeat | clamp | mirror | border   (default repeat)
  --wrap-s MODE, --wrap-t MODE
  --border R,G,B,A       the border colour for --wrap border (default 0,0,0,0)
  --filter F             nearest | linear | nearest-mipmap-nearest | linear-mipmap-nearest |
                         nearest-mipmap-linear | trilinear (= linear-mipmap-linear); sets the
                         minification filter; magnification uses its within-level part
                         (default linear)
  --lod L                lambda_base given directly (as sampleLod; <= 0 magnifies)
  --duv DSDX,DTDX,DSDY,DTDY  the derivatives of (s, t) per pixel in x and y (as sample)
                         (neither: zero derivatives, lambda = -inf, magnification)
  --bias B               GL_TEXTURE_LOD_BIAS (default 0)
  --lod-mode M           llvmpipe (default, what OSMesa computes) | exact (the spec's log2)
mapping:
  --map sphere|cylinder|sphere-course  the projection; sphere-course is the textbook's
                         theta = atan2(z, x), s = theta / 2pi, t = 1 - phi / pi (axis +y, seam +x,
                         theta clockwise seen from +y; prism's sphere has s = (3/4 - s_course) mod 1)
  --point X,Y,Z          the point to map
  --center X,Y,Z         the sphere's centre / the cylinder's bottom centre (default 0,0,0)
  --axis X,Y,Z           towards t = 1 (default 0,1,0)
  --seam X,Y,Z           where s = 0 (default 0,0,-1)
  --height H             the cylinder's height (default 1)
  --triangle "X,Y,Z;X,Y,Z;X,Y,Z"  also map this triangle with the seam and pole handling
  --json                 print the same as JSON

examples:
  prism explain texture --uv 1.3,-0.2 --size 4x4 --wrap repeat --filter linear
  prism explain texture --uv 0.375,0.625                 # a texel centre: that texel exactly
  prism explain texture --uv 1.3,0.5 --wrap mirror --filter nearest
  prism explain texture --uv 0.4,0.3 --size 8x8 --filter trilinear --duv 0.3,0,0,0.3
  prism explain texture --uv 0.5,0.5 --checker 4 --size 16x16 --filter trilinear --lod 1.5
  prism explain texture --map sphere --point 0,0,1
  prism explain texture --map sphere --point 1,0,0 --triangle "-0.1,0,-1;0.1,0,-1;0,0.5,-0.8"
  prism explain texture --map cylinder --point 0,0.5,1 --height 2 --json
)HELP";

std::string bytes(const Vec4& c) {
    auto b = [](float x) { return std::to_string(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); };
    return "[" + b(c.x) + " " + b(c.y) + " " + b(c.z) + " " + b(c.w) + "]";
}
nlohmann::json jnum(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return v;
}
template <typename V>
nlohmann::json jvec(const V& v, int n) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < n; ++i) a.push_back(jnum(v[i]));
    return a;
}

Wrap parseWrap(const std::string& v, const std::string& flag) {
    if (v == "repeat") return Wrap::Repeat;
    if (v == "clamp" || v == "clamp-to-edge") return Wrap::ClampToEdge;
    if (v == "mirror" || v == "mirrored-repeat") return Wrap::MirroredRepeat;
    if (v == "border" || v == "clamp-to-border") return Wrap::ClampToBorder;
    throw UsageError(flag + ": '" + v + "' is not a wrap mode (repeat, clamp, mirror, border)");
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
std::string wrapFormula(Wrap w, const std::string& c) {
    switch (w) {
        case Wrap::Repeat: return c + " - floor(" + c + ")";
        case Wrap::ClampToEdge: return "clamp(" + c + ", 0, 1); texels clamp to [0, size-1]";
        case Wrap::MirroredRepeat: return "frac(" + c + ") on even periods, 1 - frac(" + c + ") on odd ones";
        case Wrap::ClampToBorder: return "clamp(" + c + ", 0, 1); texels outside [0, size) are the border colour";
    }
    return "";
}
Filter parseFilter(const std::string& v) {
    if (v == "nearest") return Filter::Nearest;
    if (v == "linear" || v == "bilinear") return Filter::Linear;
    if (v == "nearest-mipmap-nearest") return Filter::NearestMipmapNearest;
    if (v == "linear-mipmap-nearest") return Filter::LinearMipmapNearest;
    if (v == "nearest-mipmap-linear") return Filter::NearestMipmapLinear;
    if (v == "trilinear" || v == "linear-mipmap-linear") return Filter::LinearMipmapLinear;
    throw UsageError("--filter: '" + v +
                     "' is not a filter (nearest, linear, nearest-mipmap-nearest, linear-mipmap-nearest, "
                     "nearest-mipmap-linear, trilinear)");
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

Vec2i parseSize(const std::string& v) {
    const auto x = v.find('x');
    if (x == std::string::npos) throw UsageError("--size: expected WxH, e.g. 4x4, got '" + v + "'");
    auto side = [&](const std::string& part) {
        const double d = parseDouble(part, "--size");
        if (d != std::floor(d) || d < 1 || d > 4096) throw UsageError("--size: '" + v + "': each side must be an integer in [1, 4096]");
        return int(d);
    };
    return {side(v.substr(0, x)), side(v.substr(x + 1))};
}

Texture gradientTexture(int w, int h) {
    std::vector<Rgba8> texels(std::size_t(w) * std::size_t(h));
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::uint32_t r = w > 1 ? std::uint32_t(std::lround(255.0 * i / (w - 1))) : 0u;
            const std::uint32_t g = h > 1 ? std::uint32_t(std::lround(255.0 * j / (h - 1))) : 0u;
            texels[std::size_t(j) * std::size_t(w) + std::size_t(i)] = r | (g << 8) | (0xffu << 24);
        }
    return Texture::fromTexels(w, h, std::move(texels));
}

/// Parses "x,y,z;x,y,z;x,y,z".
std::vector<Vec3> parsePoints3(const std::string& text, const std::string& flag) {
    std::vector<Vec3> out;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, ';')) {
        const auto f = parseFloats(item, 3, flag);
        out.push_back({f[0], f[1], f[2]});
    }
    if (out.size() != 3) throw UsageError(flag + ": expected three points \"x,y,z;x,y,z;x,y,z\", got '" + text + "'");
    return out;
}

// ---- the lookup ------------------------------------------------------------------------------

nlohmann::json levelJson(const LevelLookup& L) {
    nlohmann::json texels = nlohmann::json::array();
    for (int k = 0; k < L.count; ++k)
        texels.push_back({{"i", L.texels[k].x}, {"j", L.texels[k].y}, {"border", L.border[k]},
                          {"value", jvec(L.values[k], 4)}, {"weight", L.weights[k]}});
    auto axisJson = [&](const AxisLookup& a) {
        nlohmann::json j = {{"texel", jnum(a.texel)}, {"base", a.base}, {"index0", a.index0}};
        if (L.linear) {
            j["frac"] = a.frac;
            j["index1"] = a.index1;
        }
        return j;
    };
    return {{"level", L.level}, {"width", L.width}, {"height", L.height}, {"filter", L.linear ? "linear" : "nearest"},
            {"s", axisJson(L.s)}, {"t", axisJson(L.t)}, {"texels", texels}, {"color", jvec(L.color, 4)}};
}

void printAxis(std::ostream& out, const char* name, const char* texelName, float coord, const AxisLookup& a, int size,
               Wrap mode, bool linear) {
    out << "   " << texelName << " = " << name << " * " << size << " = " << num(coord) << " * " << size << " = "
        << num(a.texel) << "\n";
    if (!linear) {
        out << "   nearest: floor(" << texelName << ") = " << a.base << ", wrap(" << a.base << ") = "
            << (a.index0 < 0 ? std::string("border") : std::to_string(a.index0)) << " (" << wrapName(mode) << ")\n";
        return;
    }
    auto idx = [](int i) { return i < 0 ? std::string("border") : std::to_string(i); };
    out << "   linear: " << texelName << " - 1/2 = " << num(a.texel - 0.5f) << ", floor = " << a.base
        << ", weight of the second = frac = " << num(a.frac) << "\n"
        << "           wrap(" << a.base << ") = " << idx(a.index0) << ", wrap(" << a.base + 1 << ") = " << idx(a.index1)
        << " (" << wrapName(mode) << ")\n";
}

void printLevel(std::ostream& out, const LevelLookup& L, const Sampler& s, Vec2 uv) {
    out << "level " << L.level << " (" << L.width << "x" << L.height << "), " << (L.linear ? "bilinear" : "nearest") << ":\n";
    printAxis(out, "s", "u", uv.x, L.s, L.width, s.wrapS, L.linear);
    printAxis(out, "t", "v", uv.y, L.t, L.height, s.wrapT, L.linear);
    static const char* kWeightNames[4] = {"(1-a)(1-b)", "a(1-b)    ", "(1-a)b    ", "ab        "};
    Vec4 sum{0, 0, 0, 0};
    for (int k = 0; k < L.count; ++k) {
        out << "   texel (" << L.texels[k].x << ", " << L.texels[k].y << ")";
        if (L.border[k]) out << " border";
        if (L.linear) out << "  weight " << kWeightNames[k] << " = " << num(L.weights[k]);
        out << "  value " << vec(L.values[k], 4) << " " << bytes(L.values[k]) << "\n";
        sum += L.values[k] * L.weights[k];
    }
    if (L.linear) out << "   sum of weight * value = " << vec(sum, 4) << "\n";
    out << "   prism::sampleLevel gives " << vec(L.color, 4) << "\n";
}

int explainLookup(const Texture& tex, const std::string& what, const Sampler& s, Vec2 uv, std::optional<float> lod,
                  std::optional<std::vector<float>> duv, bool json) {
    const SampleExplanation e = lod ? explainSampleLod(tex, s, uv, *lod)
                                    : explainSample(tex, s, uv, duv ? Vec2{(*duv)[0], (*duv)[1]} : Vec2{0, 0},
                                                    duv ? Vec2{(*duv)[2], (*duv)[3]} : Vec2{0, 0});
    const Vec2 wrapped{wrapCoordinate(s.wrapS, uv.x), wrapCoordinate(s.wrapT, uv.y)};
    if (json) {
        nlohmann::json j;
        j["texture"] = {{"name", what}, {"width", tex.width()}, {"height", tex.height()}, {"levels", tex.levelCount()}};
        j["uv"] = jvec(uv, 2);
        j["wrap"] = {{"s", {{"mode", wrapName(s.wrapS)}, {"wrapped", wrapped.x}}},
                     {"t", {{"mode", wrapName(s.wrapT)}, {"wrapped", wrapped.y}}}};
        nlohmann::json lodj = {{"lambda_base", jnum(e.lambdaBase)}, {"lambda", jnum(e.lambda)}, {"magnified", e.magnified},
                               {"filter", filterName(e.filter)}, {"level_blend", e.levelBlend}};
        if (e.fromDerivatives) {
            lodj["duv_dx"] = jvec(e.dUVdx, 2);
            lodj["duv_dy"] = jvec(e.dUVdy, 2);
            lodj["rho2"] = jnum(e.rho2);
            lodj["mode"] = s.lodMode == LodMode::Exact ? "exact" : "llvmpipe";
        }
        j["lod"] = lodj;
        j["levels"] = nlohmann::json::array();
        for (const auto& L : e.levels) j["levels"].push_back(levelJson(L));
        j["color"] = jvec(e.color, 4);
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::ostream& out = std::cout;
    out << "Texture lookup at (s, t) = " << vec(uv, 2) << " in " << what << " (" << tex.width() << "x" << tex.height() << ", "
        << tex.levelCount() << " mip level" << (tex.levelCount() == 1 ? "" : "s") << ")\n\n";
    out << "1. Wrap (what the mode does to the coordinate; texels are wrapped the same way, per texel):\n"
        << "   s = " << num(uv.x) << " -> " << wrapName(s.wrapS) << ": " << wrapFormula(s.wrapS, "s") << " = " << num(wrapped.x) << "\n"
        << "   t = " << num(uv.y) << " -> " << wrapName(s.wrapT) << ": " << wrapFormula(s.wrapT, "t") << " = " << num(wrapped.y) << "\n";
    out << "\n2. Level of detail:\n";
    if (e.fromDerivatives) {
        const float w = float(tex.width()), h = float(tex.height());
        out << "   d(s,t)/dx = " << vec(e.dUVdx, 2) << ", d(s,t)/dy = " << vec(e.dUVdy, 2) << "\n"
            << "   in texels: d(u,v)/dx = " << vec(Vec2{e.dUVdx.x * w, e.dUVdx.y * h}, 2)
            << ", d(u,v)/dy = " << vec(Vec2{e.dUVdy.x * w, e.dUVdy.y * h}, 2) << "\n"
            << "   rho^2 = max(|d(u,v)/dx|^2, |d(u,v)/dy|^2) = " << num(e.rho2) << "\n";
        if (s.lodMode == LodMode::Exact)
            out << "   lambda_base = log2(rho^2) / 2 = " << num(e.lambdaBase) << " (the specification's log2)\n";
        else
            out << "   lambda_base = fastLog2(rho^2) / 2 = " << num(e.lambdaBase) << " (llvmpipe's piecewise-linear log2; exact log2 gives "
                << num(0.5 * std::log2(double(e.rho2))) << ")\n";
    } else {
        out << "   lambda_base = " << num(e.lambdaBase) << " (given)\n";
    }
    out << "   lambda = clamp(lambda_base + bias " << num(s.lodBias) << ", minLod " << num(s.minLod) << ", maxLod "
        << num(s.maxLod) << ") = " << num(e.lambda) << "\n";
    if (e.magnified)
        out << "   lambda <= 0: magnification, level 0 with the mag filter " << filterName(e.filter) << "\n";
    else {
        out << "   lambda > 0: minification with " << filterName(e.filter);
        if (e.levels.size() == 2)
            out << ": levels d1 = floor(lambda) = " << e.levels[0].level << " and d2 = " << e.levels[1].level
                << ", blended by frac(lambda) = " << num(e.levelBlend);
        else
            out << ": level " << e.levels[0].level;
        out << "\n";
    }
    for (std::size_t k = 0; k < e.levels.size(); ++k) {
        out << "\n" << 3 + k << ". ";
        printLevel(out, e.levels[k], s, uv);
    }
    out << "\nResult";
    if (e.levels.size() == 2)
        out << " (1 - " << num(e.levelBlend) << ") * level " << e.levels[0].level << " + " << num(e.levelBlend) << " * level "
            << e.levels[1].level << " = "
            << vec(e.levels[0].color + (e.levels[1].color - e.levels[0].color) * e.levelBlend, 4);
    out << ": prism::" << (lod ? "sampleLod" : "sample") << " gives " << vec(e.color, 4) << " " << bytes(e.color) << "\n";
    return 0;
}

// ---- the mapping -----------------------------------------------------------------------------

int explainMapping(bool sphere, Vec3 p, const UvFrame& frame, float height, const std::optional<std::vector<Vec3>>& triangle,
                   bool json) {
    // The frame as texcoords.h defines it (the library validates it in sphericalUV below).
    const Vec2 uv = sphere ? sphericalUV(p, frame) : cylindricalUV(p, frame, height);
    const Vec3 a = normalize(frame.axis);
    const Vec3 r = normalize(frame.seam - a * dot(frame.seam, a));
    const Vec3 b = frame.clockwise ? cross(r, a) : cross(a, r);
    const Vec3 d = p - frame.center;
    const float along = dot(d, a);
    const float perp = length(d - a * along);
    const double theta = std::atan2(double(dot(d, b)), double(dot(d, r)));
    const double theta2pi = theta < 0 ? theta + 2 * kPi : theta;
    const float len = length(d);
    const bool onAxis = perp <= 1e-6f * std::max(1.0f, len);

    Mesh tri;
    if (triangle) {
        tri.positions = *triangle;
        tri.indices = {0, 1, 2};
        if (sphere) generateSphericalUVs(tri, frame);
        else generateCylindricalUVs(tri, frame, height);
    }
    std::vector<Vec2> raw;
    if (triangle)
        for (const Vec3& q : *triangle) raw.push_back(sphere ? sphericalUV(q, frame) : cylindricalUV(q, frame, height));

    if (json) {
        nlohmann::json j;
        j["map"] = sphere ? "sphere" : "cylinder";
        j["point"] = jvec(p, 3);
        j["frame"] = {{"center", jvec(frame.center, 3)}, {"axis", jvec(a, 3)}, {"seam", jvec(r, 3)}, {"quarter", jvec(b, 3)}};
        if (!sphere) j["height"] = height;
        j["theta"] = theta2pi;
        if (sphere) j["phi"] = len > 0 ? std::acos(std::clamp(double(along) / double(len), -1.0, 1.0)) : 0.0;
        j["on_axis"] = onAxis;
        j["uv"] = jvec(uv, 2);
        if (triangle) {
            nlohmann::json corners = nlohmann::json::array();
            for (int c = 0; c < 3; ++c)
                corners.push_back({{"point", jvec((*triangle)[std::size_t(c)], 3)}, {"raw_uv", jvec(raw[std::size_t(c)], 2)},
                                   {"uv", jvec(tri.uvs[tri.indices[std::size_t(c)]], 2)}});
            j["triangle"] = corners;
        }
        std::cout << j.dump(2) << "\n";
        return 0;
    }
    std::ostream& out = std::cout;
    out << (sphere ? "Spherical" : "Cylindrical") << " texture coordinates of p = " << vec(p, 3) << "\n\n"
        << "frame: centre " << vec(frame.center, 3) << ", axis a = " << vec(a, 3) << " (t grows towards it)\n"
        << "       seam r = the seam direction without its part along a = " << vec(r, 3) << " (s = 0 = 1)\n"
        << "       b = " << (frame.clockwise ? "r x a" : "a x r") << " = " << vec(b, 3) << " (s = 1/4"
        << (frame.clockwise ? ": theta clockwise seen from +a, the course's atan2(z, x)" : "") << ")\n"
        << "d = p - centre = " << vec(d, 3) << ", d.a = " << num(along) << ", distance from the axis = " << num(perp) << "\n";
    if (onAxis)
        out << "theta: undefined (p is on the axis: a pole); atan2(0, 0) = 0 gives s = 0. Meshes get per-triangle\n"
            << "       copies of a pole vertex with s = the mean of the triangle's other corners (see --triangle)\n";
    else
        out << "theta = atan2(d.b, d.r) = atan2(" << num(dot(d, b)) << ", " << num(dot(d, r)) << ") = " << num(theta)
            << (theta < 0 ? " + 2pi = " + num(theta2pi) : std::string()) << " rad (" << num(degrees(theta2pi)) << " deg)\n";
    out << "s = theta / 2pi = " << num(uv.x) << "\n";
    if (sphere) {
        if (len > 0) {
            const double phi = std::acos(std::clamp(double(along) / double(len), -1.0, 1.0));
            out << "phi = acos(d.a / |d|) = acos(" << num(along / len) << ") = " << num(phi) << " rad (" << num(degrees(phi))
                << " deg from +a)\n"
                << "t = 1 - phi / pi = " << num(uv.y) << "\n";
        } else {
            out << "p is the centre: no direction, (s, t) = (0.5, 0.5)\n";
        }
    } else {
        out << "t = d.a / height = " << num(along) << " / " << num(height) << " = " << num(uv.y) << "\n";
    }
    out << "prism::" << (sphere ? "sphericalUV" : "cylindricalUV") << " gives (s, t) = " << vec(uv, 2) << "\n";
    if (triangle) {
        out << "\nThe triangle through prism::" << (sphere ? "generateSphericalUVs" : "generateCylindricalUVs")
            << " (seam: corners more than 1/2 below the highest s get s + 1; poles: the mean s of the other corners):\n";
        for (int c = 0; c < 3; ++c) {
            const Vec2 fin = tri.uvs[tri.indices[std::size_t(c)]];
            const Vec2 r0 = raw[std::size_t(c)];
            out << "   corner " << c << " " << vec((*triangle)[std::size_t(c)], 3) << ": per point " << vec(r0, 2) << " -> mesh "
                << vec(fin, 2);
            if (fin.x != r0.x) out << (std::abs(fin.x - r0.x - 1.0f) < 1e-6f ? "  (moved across the seam: s + 1)" : "  (pole: mean s)");
            out << "\n";
        }
    }
    return 0;
}

}  // namespace

int runExplainTexture(const std::vector<std::string>& args) {
    std::optional<Vec2> uv;
    Vec2i size{4, 4};
    std::optional<int> checker;
    std::string file;
    bool srgb = false, json = false;
    Sampler s;
    s.minFilter = Filter::Linear;
    s.magFilter = Filter::Linear;
    std::optional<float> lod;
    std::optional<std::vector<float>> duv;
    std::string map;
    std::optional<Vec3> point;
    UvFrame frame;
    float height = 1;
    std::optional<std::vector<Vec3>> triangle;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kTextureHelp, stdout); return 0; }
        else if (f == "--uv") { const auto v = r.floatList(2); uv = Vec2{v[0], v[1]}; }
        else if (f == "--size") size = parseSize(r.value());
        else if (f == "--checker") checker = r.intValue(1, 4096);
        else if (f == "--texture") file = r.value();
        else if (f == "--srgb") srgb = true;
        else if (f == "--wrap") s.wrapS = s.wrapT = parseWrap(r.value(), f);
        else if (f == "--wrap-s") s.wrapS = parseWrap(r.value(), f);
        else if (f == "--wrap-t") s.wrapT = parseWrap(r.value(), f);
        else if (f == "--border") s.borderColor = r.vec4Value();
        else if (f == "--filter") {
            s.minFilter = parseFilter(r.value());
            s.magFilter = (s.minFilter == Filter::Nearest || s.minFilter == Filter::NearestMipmapNearest ||
                           s.minFilter == Filter::NearestMipmapLinear) ? Filter::Nearest : Filter::Linear;
        }
        else if (f == "--lod") lod = r.floatValue();
        else if (f == "--duv") duv = r.floatList(4);
        else if (f == "--bias") s.lodBias = r.floatValue();
        else if (f == "--lod-mode") {
            const std::string m = r.value();
            if (m == "exact") s.lodMode = LodMode::Exact;
            else if (m == "llvmpipe") s.lodMode = LodMode::Llvmpipe;
            else throw UsageError("--lod-mode: '" + m + "' is not a mode (llvmpipe, exact)");
        }
        else if (f == "--map") {
            map = r.value();
            if (map != "sphere" && map != "cylinder" && map != "sphere-course")
                throw UsageError("--map: '" + map + "' is not a mapping (sphere, cylinder, sphere-course)");
        }
        else if (f == "--point") point = r.vec3Value();
        else if (f == "--center") frame.center = r.vec3Value();
        else if (f == "--axis") frame.axis = r.vec3Value();
        else if (f == "--seam") frame.seam = r.vec3Value();
        else if (f == "--height") {
            height = r.floatValue();
            if (!(height > 0)) throw UsageError("--height: the cylinder's height must be > 0");
        }
        else if (f == "--triangle") triangle = parsePoints3(r.value(), f);
        else if (f == "--json") json = true;
        else throw UsageError("unknown option '" + f + "' (see 'prism explain texture --help')");
    }
    if (!map.empty()) {
        if (!point) throw UsageError("--map needs --point X,Y,Z (see 'prism explain texture --help')");
        if (uv || lod || duv) throw UsageError("--map explains a mapping; --uv, --lod and --duv belong to a lookup");
        if (map == "sphere-course") {
            // The course's atan2(z, x) about +y: axis +y, seam +x, theta clockwise from +y.
            if (frame.axis != Vec3(0, 1, 0) || frame.seam != Vec3(0, 0, -1))
                throw UsageError("--map sphere-course fixes the axis (+y) and the seam (+x); give --center only");
            frame = courseSphereFrame(frame.center);
        }
        return explainMapping(map != "cylinder", *point, frame, height, triangle, json);
    }
    if (point || triangle) throw UsageError("--point and --triangle need --map sphere|cylinder");
    if (!uv) throw UsageError("--uv S,T is required (or --map; see 'prism explain texture --help')");
    if (lod && duv) throw UsageError("give --lod or --duv, not both");
    if (!file.empty() && checker) throw UsageError("give --texture or --checker, not both");
    Texture tex;
    std::string what;
    const ColorSpace space = srgb ? ColorSpace::Srgb : ColorSpace::Linear;
    if (!file.empty()) {
        tex = Texture::load(file, space);
        what = file;
    } else if (checker) {
        tex = checkerTexture(size.x, size.y, *checker, *checker);
        if (srgb) tex = Texture::fromTexels(size.x, size.y, tex.level(0).texels, space);
        what = "a " + std::to_string(*checker) + "x" + std::to_string(*checker) + " checkerboard";
    } else {
        tex = gradientTexture(size.x, size.y);
        if (srgb) tex = Texture::fromTexels(size.x, size.y, tex.level(0).texels, space);
        what = "a gradient texture (red = i/(w-1), green = j/(h-1))";
    }
    return explainLookup(tex, what, s, *uv, lod, duv, json);
}

const char* explainTextureHelp() { return kTextureHelp; }

}  // namespace prism::cli
