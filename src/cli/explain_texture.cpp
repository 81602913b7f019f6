// prism explain texture: one texture lookup (wrap, texels, bilinear weights, level of detail,
// mip levels) and the spherical/cylindrical mapping of a point, with numbers. The figures and the
// JSON document come from the library (prism/explain/texture.h, over explainSample, sphericalUV,
// generateSphericalUVs, ...); this file only parses and prints.
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <sstream>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/explain/texture.h"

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
    std::string out = "[";
    out += b(c.x);
    for (float x : {c.y, c.z, c.w}) {
        out += ' ';
        out += b(x);
    }
    out += ']';
    return out;
}

Wrap parseWrap(const std::string& v, const std::string& flag) {
    if (const auto w = wrapOfName(v)) return *w;
    throw UsageError(flag + ": '" + v + "' is not a wrap mode (repeat, clamp, mirror, border)");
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
    if (const auto f = filterOfName(v)) return *f;
    throw UsageError("--filter: '" + v +
                     "' is not a filter (nearest, linear, nearest-mipmap-nearest, linear-mipmap-nearest, "
                     "nearest-mipmap-linear, trilinear)");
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

/// Parses "x,y,z;x,y,z;x,y,z".
std::array<Vec3, 3> parsePoints3(const std::string& text, const std::string& flag) {
    std::vector<Vec3> out;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, ';')) {
        const auto f = parseFloats(item, 3, flag);
        out.push_back({f[0], f[1], f[2]});
    }
    if (out.size() != 3) throw UsageError(flag + ": expected three points \"x,y,z;x,y,z;x,y,z\", got '" + text + "'");
    return {out[0], out[1], out[2]};
}

// ---- the lookup ------------------------------------------------------------------------------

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

int explainLookup(const Texture& tex, const std::string& what, const Sampler& s, const TextureLookup& lookup, bool json) {
    if (json) {
        std::cout << explainTextureLookupJson(tex, what, s, lookup) << "\n";
        return 0;
    }
    const SampleExplanation e = explainTextureLookup(tex, s, lookup);
    const Vec2 uv = lookup.uv;
    const bool lod = lookup.lod.has_value();
    const Vec2 wrapped{wrapCoordinate(s.wrapS, uv.x), wrapCoordinate(s.wrapT, uv.y)};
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

int explainMapping(bool sphere, Vec3 p, const UvFrame& frame, float height, const std::optional<std::array<Vec3, 3>>& triangle,
                   bool json) {
    const UvMappingExplanation e = explainUvMapping(sphere, p, frame, height, triangle);
    if (json) {
        std::cout << explainUvMappingJson(e) << "\n";
        return 0;
    }
    const Vec2 uv = e.uv;
    const Vec3 a = e.axis, r = e.seam, b = e.quarter, d = e.offset;
    const float along = e.along, perp = e.perp, len = e.len;
    const double theta = e.theta, theta2pi = e.theta2pi;
    const bool onAxis = e.onAxis;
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
            const double phi = e.phi;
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
            const Vec2 fin = e.meshUvs[std::size_t(c)];
            const Vec2 r0 = e.rawUvs[std::size_t(c)];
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
    std::optional<std::array<Vec3, 3>> triangle;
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
            s.magFilter = magFilterOf(s.minFilter);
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
        tex = explainGradientTexture(size.x, size.y, space);
        what = "a gradient texture (red = i/(w-1), green = j/(h-1))";
    }
    TextureLookup lookup{*uv, lod, std::nullopt};
    if (duv) lookup.duv = std::array<float, 4>{(*duv)[0], (*duv)[1], (*duv)[2], (*duv)[3]};
    return explainLookup(tex, what, s, lookup, json);
}

const char* explainTextureHelp() { return kTextureHelp; }

}  // namespace prism::cli
