// prism explain line | clip | triangle | shade: the rasterizer's and the lighting's algebra
// with numbers. The figures come from the library's own functions (Bresenham, clipTriangle,
// setupTriangle, blinnPhong); this file only prints them.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/geometry/normals.h"
#include "prism/raster/limits.h"
#include "prism/raster/pipeline.h"
#include "prism/shading/illumination.h"

namespace prism::cli {

namespace {

TVec2<int> intPair(ArgReader& r) {
    const auto v = r.floatList(2);
    if (v[0] != std::floor(v[0]) || v[1] != std::floor(v[1]) || std::abs(v[0]) > 1e6 || std::abs(v[1]) > 1e6)
        throw UsageError(r.current() + ": expected two integers (pixel coordinates)");
    return {int(v[0]), int(v[1])};
}

// ---- explain line ------------------------------------------------------------------------------
const char* kLineHelp = R"HELP(usage: prism explain line --from X0,Y0 --to X1,Y1

How Bresenham's algorithm decides which pixel comes next: integers only. Along the major axis
(the one with the larger extent n) every step moves one pixel; the error term
e = 2 (i dMinor - k n) (twice the distance from the pixel to the ideal line, times n) grows by
2 dMinor per step, and when it passes n (e > n; e >= n where the minor coordinate falls, so
that a tie goes to the smaller coordinate) the minor coordinate steps too and e drops by 2 n.
Beside it, the course's decision variable d = 2 dy - dx (dMinor and n here) at the start,
d += incrE = 2 dy without a minor step and d += incrNE = 2 dy - 2 dx with one; d = e + 2 dMinor
- n, so "step when d > 0" is the same decision.

example:
  prism explain line --from 0,0 --to 7,3
)HELP";

int explainLine(const std::vector<std::string>& args) {
    std::optional<TVec2<int>> from, to;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kLineHelp, stdout); return 0; }
        else if (f == "--from") from = intPair(r);
        else if (f == "--to") to = intPair(r);
        else throw UsageError("unknown option '" + f + "' (see 'prism explain line --help')");
    }
    if (!from || !to) throw UsageError("--from and --to are required (see 'prism explain line --help')");
    raster::Bresenham b(from->x, from->y, to->x, to->y);
    const int dx = to->x - from->x, dy = to->y - from->y;
    const std::int64_t n = b.steps(), dm = b.minorExtent();
    const bool tie = b.stepsOnTie();
    std::cout << "Bresenham from (" << from->x << ", " << from->y << ") to (" << to->x << ", " << to->y << ")\n"
              << "  dx = " << dx << ", dy = " << dy << ": " << (b.xMajor() ? "x" : "y") << " is the major axis (n = "
              << n << " steps), dMinor = " << dm << "\n"
              << "  each step: e += 2 dMinor = " << 2 * dm << "; if e " << (tie ? ">=" : ">") << " n (= " << n
              << ") the minor coordinate steps and e -= 2 n = " << 2 * n << "\n"
              << (tie ? "  (the minor coordinate falls: a tie, e == n, steps, so it goes to the smaller coordinate)\n"
                      : "  (a tie, e == n, does not step: it stays on the smaller coordinate)\n")
              << "  the course's d = 2 dMinor - n = " << 2 * dm - n << " at the start, incrE = 2 dMinor = " << 2 * dm
              << ", incrNE = 2 dMinor - 2 n = " << 2 * dm - 2 * n << "; the next pixel steps the minor coordinate when d "
              << (tie ? ">=" : ">") << " 0\n\n"
              << "  step     x     y     e = 2 (i dMinor - k n)     d (course, decides the next step)\n";
    int prevMinor = b.xMajor() ? b.y() : b.x();
    b.seek(0);
    for (;;) {
        const int minor = b.xMajor() ? b.y() : b.x();
        char line[160];
        const long long d = static_cast<long long>(b.error() + 2 * dm - n);
        std::snprintf(line, sizeof line, "  %4d %5d %5d %8lld %26lld%s\n", b.step(), b.x(), b.y(),
                      static_cast<long long>(b.error()), d, b.step() > 0 && minor != prevMinor ? "   minor step" : "");
        std::cout << line;
        prevMinor = minor;
        if (b.step() == b.steps()) break;
        b.next();
    }
    std::cout << "  " << b.steps() + 1 << " pixels\n";
    return 0;
}

// ---- explain clip ------------------------------------------------------------------------------
const char* kClipHelp = R"HELP(usage: prism explain clip --v0 X,Y,Z,W --v1 X,Y,Z,W --v2 X,Y,Z,W

Sutherland-Hodgman clipping of a triangle in homogeneous clip space, one plane at a time:
near (z >= -w), far (z <= w), left (x >= -w), right (x <= w), bottom (y >= -w), top (y <= w).
For each plane every edge is kept, cut or dropped; a cut point is p = a + t (b - a) with
t = d_a / (d_a - d_b), d the signed distance to the plane (e.g. z + w for near). Clipping happens
before the divide by w, so points behind the eye (w <= 0) never get mirrored through it.

example (a triangle crossing the near plane; a point behind the eye):
  prism explain clip --v0 0,0,0.5,1 --v1 1,0,-3,-1 --v2 0,1,0.5,1
)HELP";

int explainClip(const std::vector<std::string>& args) {
    raster::ClipTriangle tri;
    int given = 0;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kClipHelp, stdout); return 0; }
        else if (f == "--v0" || f == "--v1" || f == "--v2") {
            tri.v[std::size_t(f[3] - '0')].position = r.vec4Value();
            given |= 1 << (f[3] - '0');
        } else throw UsageError("unknown option '" + f + "' (see 'prism explain clip --help')");
    }
    if (given != 7) throw UsageError("--v0, --v1 and --v2 (clip coordinates x,y,z,w) are required");
    const struct { unsigned bit; const char* name; const char* inside; } planes[] = {
        {raster::kClipNear, "near", "z + w >= 0"},  {raster::kClipFar, "far", "w - z >= 0"},
        {raster::kClipLeft, "left", "x + w >= 0"},  {raster::kClipRight, "right", "w - x >= 0"},
        {raster::kClipBottom, "bottom", "y + w >= 0"}, {raster::kClipTop, "top", "w - y >= 0"}};
    std::cout << "Clipping the triangle\n";
    for (int i = 0; i < 3; ++i) {
        const unsigned code = raster::outcode(tri.v[std::size_t(i)].position);
        std::cout << "  v" << i << " = " << vec(tri.v[std::size_t(i)].position, 4) << "  outside:";
        bool any = false;
        for (const auto& p : planes)
            if (code & p.bit) { std::cout << " " << p.name; any = true; }
        std::cout << (any ? "" : " none") << "\n";
    }
    unsigned mask = 0;
    int previous = 3;
    for (const auto& p : planes) {
        mask |= p.bit;
        const raster::ClipPolygon poly = raster::clipTriangle(tri, 0, mask);
        std::cout << "\nafter the " << p.name << " plane (inside: " << p.inside << "): " << poly.count << " vertices"
                  << (poly.count == previous ? "" : "  (changed)") << "\n";
        for (int i = 0; i < poly.count; ++i) {
            const Vec4& c = poly.v[std::size_t(i)].position;
            std::cout << "  " << vec(c, 4);
            if (c.w > 0) std::cout << "  -> NDC " << vec(c.xyz() / c.w, 3);
            std::cout << "\n";
        }
        previous = poly.count;
        if (poly.count == 0) {
            std::cout << "\nnothing is left: the triangle is outside the view volume\n";
            return 0;
        }
    }
    std::cout << "\nthe polygon is drawn as a fan of " << previous - 2 << " triangle(s)\n";
    return 0;
}

// ---- explain triangle --------------------------------------------------------------------------
const char* kTriangleHelp = R"HELP(usage: prism explain triangle --v0 X,Y --v1 X,Y --v2 X,Y [--pixel PX,PY] [--width W --height H]

How a triangle becomes pixels: its window-space vertices are snapped to 1/256 pixel, each edge
gets an edge function E(X, Y) = a X + b Y + c (fixed point), positive inside a counter-clockwise
triangle; a sample at the pixel centre (px + 1/2, py + 1/2) is inside when all three are >= 0.
On an edge (E == 0) the top-left rule decides: only top and left edges own their samples, so
neighbouring triangles never both draw, nor both miss, a pixel (non-top-left edges get c - 1).

example:
  prism explain triangle --v0 1,1 --v1 9,2 --v2 4,7 --pixel 4,3
)HELP";

int explainTriangle(const std::vector<std::string>& args) {
    raster::WindowVertex v[3];
    int given = 0, width = 16, height = 16;
    std::optional<TVec2<int>> pixel;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kTriangleHelp, stdout); return 0; }
        else if (f == "--v0" || f == "--v1" || f == "--v2") {
            const auto p = r.floatList(2);
            v[f[3] - '0'].x = p[0];
            v[f[3] - '0'].y = p[1];
            given |= 1 << (f[3] - '0');
        } else if (f == "--pixel") pixel = intPair(r);
        else if (f == "--width") width = r.intValue(1, raster::kMaxFramebufferSize);
        else if (f == "--height") height = r.intValue(1, raster::kMaxFramebufferSize);
        else throw UsageError("unknown option '" + f + "' (see 'prism explain triangle --help')");
    }
    if (given != 7) throw UsageError("--v0, --v1 and --v2 (window x,y) are required");
    const double area2 = double(v[1].x - v[0].x) * (v[2].y - v[0].y) - double(v[2].x - v[0].x) * (v[1].y - v[0].y);
    const bool back = area2 < 0;
    std::array<int, 3> order{};
    const auto t = raster::setupTriangle(v[0], v[1], v[2], back, width, height, &order);
    std::cout << "Triangle (window coordinates, y up): v0 " << vec(std::array<float, 2>{v[0].x, v[0].y}, 2) << ", v1 "
              << vec(std::array<float, 2>{v[1].x, v[1].y}, 2) << ", v2 " << vec(std::array<float, 2>{v[2].x, v[2].y}, 2)
              << "\n  twice the signed area = " << num(area2) << (back ? " (clockwise: a back face)" : " (counter-clockwise: a front face)")
              << "\n";
    if (!t) {
        std::cout << "  nothing to draw: zero area after snapping, or no pixel inside the " << width << " x " << height
                  << " window\n";
        return 0;
    }
    const double one = double(raster::kSubpixelOne);
    std::cout << "  snapped to 1/" << raster::kSubpixelOne << " pixel; taken counter-clockwise as v" << order[0] << ", v"
              << order[1] << ", v" << order[2] << "\n\nedge functions E_i(X, Y) = a_i X + b_i Y + c_i (X, Y in 1/"
              << raster::kSubpixelOne << " pixel; edge i is opposite vertex i):\n";
    for (int i = 0; i < 3; ++i) {
        const int a = order[std::size_t((i + 1) % 3)], b = order[std::size_t((i + 2) % 3)];
        const std::int64_t ax = std::llround(v[a].x * one), ay = std::llround(v[a].y * one);
        const std::int64_t bx = std::llround(v[b].x * one), by = std::llround(v[b].y * one);
        const bool topLeft = raster::isTopLeftEdge(ax, ay, bx, by);
        std::cout << "  E" << i << " (v" << a << " -> v" << b << "): a = " << t->a[std::size_t(i)] << ", b = " << t->b[std::size_t(i)]
                  << ", c = " << t->c[std::size_t(i)] << (topLeft ? "   top/left edge: owns samples on it" : "   not top/left: c includes -1, samples on it belong to the neighbour")
                  << "\n";
    }
    std::cout << "  pixel bounds: x " << t->minX << ".." << t->maxX << ", y " << t->minY << ".." << t->maxY << "\n";
    auto edge = [&](int i, int px, int py) {
        const std::int64_t X = std::int64_t(px) * raster::kSubpixelOne + raster::kSubpixelHalf;
        const std::int64_t Y = std::int64_t(py) * raster::kSubpixelOne + raster::kSubpixelHalf;
        return std::int64_t(t->a[std::size_t(i)]) * X + std::int64_t(t->b[std::size_t(i)]) * Y + t->c[std::size_t(i)];
    };
    auto inside = [&](int px, int py) { return edge(0, px, py) >= 0 && edge(1, px, py) >= 0 && edge(2, px, py) >= 0; };
    if (pixel) {
        std::cout << "\npixel (" << pixel->x << ", " << pixel->y << "), sampled at its centre (" << num(pixel->x + 0.5) << ", "
                  << num(pixel->y + 0.5) << "):\n";
        double sum = 0;
        for (int i = 0; i < 3; ++i) sum += double(edge(i, pixel->x, pixel->y));
        for (int i = 0; i < 3; ++i)
            std::cout << "  E" << i << " = " << edge(i, pixel->x, pixel->y) << "   barycentric of v" << order[std::size_t(i)]
                      << " = E" << i << " / sum = " << num(double(edge(i, pixel->x, pixel->y)) / sum) << "\n";
        std::cout << "  " << (inside(pixel->x, pixel->y) ? "inside: the pixel is drawn" : "outside: not drawn") << "\n";
    }
    const int w = t->maxX - t->minX + 1, h = t->maxY - t->minY + 1;
    if (w <= 64 && h <= 40) {
        std::cout << "\ncovered pixels ('#'), top row first:\n";
        for (int py = t->maxY; py >= t->minY; --py) {
            char label[16];
            std::snprintf(label, sizeof label, "  %4d ", py);
            std::cout << label;
            for (int px = t->minX; px <= t->maxX; ++px) std::cout << (inside(px, py) ? '#' : '.');
            std::cout << "\n";
        }
    }
    return 0;
}

// ---- explain shade -----------------------------------------------------------------------------
const char* kShadeHelp = R"HELP(usage: prism explain shade --point X,Y,Z --normal X,Y,Z [--eye X,Y,Z] [lights] [material]

The Blinn-Phong lighting of OpenGL's fixed-function pipeline at one surface point, term by term:
  c = ke + ka Ia + sum_i att_i spot_i (ka La_i + kd Ld_i max(n.l, 0) + ks Ls_i max(n.h, 0)^s)
(the specular term is 0 where n.l <= 0), then clamped to [0, 1]. The total is checked against
prism::blinnPhong, the one function both renderers call.

options: --point, --normal (required), --eye (default 0,0,5), --light x,y,z,w (repeatable;
default 1,1,1,0) with --light-color, --light-specular, --light-ambient, --atten kc,kl,kq, --spot
dx,dy,dz,cutoff,exponent after it; --ambient r,g,b; --mat-ambient, --mat-diffuse, --mat-specular,
--mat-emission r,g,b, --shininess S (the defaults are OpenGL's).

Flat, Gouraud and Phong shading compared at a point of a triangle: give --triangle instead of
--point and --normal, the vertex normals with --normals (default: the face normal at every
vertex) and the point's barycentric coordinates with --bary. Flat lights the centroid once with
the face normal; Gouraud lights the three vertices with their normals and interpolates the
colours; Phong interpolates the position and the normal, renormalizes, and lights the point.
All three call prism::blinnPhong, as the rasterizer's three modes do.
  --triangle "X,Y,Z;X,Y,Z;X,Y,Z"   the triangle (world space, counter-clockwise)
  --normals "X,Y,Z;X,Y,Z;X,Y,Z"    its vertex normals
  --bary L0,L1,L2                  the point: l0 v0 + l1 v1 + l2 v2 (sum 1; default the centroid)
  --mode flat|gouraud|phong|all    which to show (default all)

examples:
  prism explain shade --point 0,0,0 --normal 0,0,1 --eye 0,0,5 --light 2,2,2,1 --atten 1,0.1,0 \
      --mat-specular 1,1,1 --shininess 20
  prism explain shade --triangle "-1,-1,0;1,-1,0;0,1,0" --normals "-0.5,-0.5,1;0.5,-0.5,1;0,0.5,1" \
      --bary 0.3,0.3,0.4 --light 0,0,2,1 --mat-specular 1,1,1 --shininess 50
)HELP";

std::vector<Vec3> points3(ArgReader& r) {
    const std::string text = r.value();
    std::vector<Vec3> out;
    std::string item;
    std::istringstream in(text);
    while (std::getline(in, item, ';')) {
        const auto f = parseFloats(item, 3, r.current());
        out.push_back({f[0], f[1], f[2]});
    }
    if (out.size() != 3) throw UsageError(r.current() + ": expected three points \"x,y,z;x,y,z;x,y,z\", got '" + text + "'");
    return out;
}

/// Flat vs Gouraud vs Phong at one barycentric point of a triangle, each through blinnPhong.
int explainShadingModes(const std::vector<Vec3>& tri, std::vector<Vec3> normals, Vec3 bary, const std::string& mode,
                        const Vec3& eye, const std::vector<Light>& lights, const LightModel& model, const SurfaceColors& sc) {
    const Vec3 face = faceNormal(tri[0], tri[1], tri[2]);
    if (face == Vec3(0, 0, 0)) throw UsageError("--triangle: the triangle has zero area (no face normal)");
    const bool defaultNormals = normals.empty();
    if (defaultNormals) normals = {face, face, face};
    for (const Vec3& n : normals)
        if (!(length(n) > 0)) throw UsageError("--normals: a normal is zero");
    for (Vec3& n : normals) n = normalize(n);
    const Vec3 p = tri[0] * bary.x + tri[1] * bary.y + tri[2] * bary.z;
    const bool all = mode == "all";
    auto rgb8 = [](const Vec3& c) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "(%ld, %ld, %ld)", std::lround(c.x * 255), std::lround(c.y * 255), std::lround(c.z * 255));
        return std::string(buf);
    };
    std::ostream& out = std::cout;
    out << "Flat, Gouraud and Phong shading of the triangle v0 " << vec(tri[0], 3) << ", v1 " << vec(tri[1], 3) << ", v2 "
        << vec(tri[2], 3) << "\n"
        << "at the barycentric point (" << num(bary.x) << ", " << num(bary.y) << ", " << num(bary.z) << "): p = " << vec(p, 3)
        << ", eye " << vec(eye, 3) << ", " << lights.size() << " light" << (lights.size() == 1 ? "" : "s") << "\n"
        << "face normal normalize((v1 - v0) x (v2 - v0)) = " << vec(face, 3) << "\n"
        << "vertex normals (normalized)" << (defaultNormals ? ", none given so the face normal" : "") << ": n0 "
        << vec(normals[0], 3) << ", n1 " << vec(normals[1], 3) << ", n2 " << vec(normals[2], 3) << "\n";
    Vec3 flat, gouraud, phong;
    if (all || mode == "flat") {
        const Vec3 centroid = (tri[0] + tri[1] + tri[2]) / 3.0f;
        flat = blinnPhong(centroid, face, eye, sc, lights, model);
        out << "\nflat: one blinnPhong per face, at the centroid " << vec(centroid, 3) << " with the face normal\n"
            << "  colour (every pixel of the face) = " << vec(flat, 3) << " = 8-bit " << rgb8(flat) << "\n";
    }
    if (all || mode == "gouraud") {
        Vec3 c[3];
        out << "\nGouraud: blinnPhong at each vertex with its normal (clamped there), then the colours interpolated\n";
        for (int k = 0; k < 3; ++k) {
            c[k] = blinnPhong(tri[std::size_t(k)], normals[std::size_t(k)], eye, sc, lights, model);
            out << "  c" << k << " = blinnPhong(v" << k << ", n" << k << ") = " << vec(c[k], 3) << "\n";
        }
        gouraud = c[0] * bary.x + c[1] * bary.y + c[2] * bary.z;
        out << "  colour = " << num(bary.x) << " c0 + " << num(bary.y) << " c1 + " << num(bary.z) << " c2 = " << vec(gouraud, 3)
            << " = 8-bit " << rgb8(gouraud) << "\n";
    }
    if (all || mode == "phong") {
        const Vec3 ni = normals[0] * bary.x + normals[1] * bary.y + normals[2] * bary.z;
        const Vec3 n = normalize(ni);
        phong = blinnPhong(p, n, eye, sc, lights, model);
        out << "\nPhong: the normal interpolated, renormalized, and blinnPhong at the point\n"
            << "  n = normalize(" << num(bary.x) << " n0 + " << num(bary.y) << " n1 + " << num(bary.z) << " n2) = normalize("
            << vec(ni, 3) << ") = " << vec(n, 3) << "\n"
            << "  colour = blinnPhong(p, n) = " << vec(phong, 3) << " = 8-bit " << rgb8(phong) << "\n";
    }
    if (all) {
        auto diff8 = [](const Vec3& a, const Vec3& b) {
            return std::lround(255 * std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)}));
        };
        out << "\ndifferences at this point (8-bit, max over r, g, b): Gouraud - Phong "
            << diff8(gouraud, phong) << ", flat - Phong "
            << diff8(flat, phong) << "\n"
            << "(Gouraud misses a highlight that falls between the vertices; flat shows the face's one colour)\n";
    }
    return 0;
}

int explainShade(const std::vector<std::string>& args) {
    std::optional<Vec3> point, normal;
    Vec3 eye(0, 0, 5);
    std::vector<Light> lights;
    LightModel model;
    Material m;
    std::vector<Vec3> triangle, triNormals;
    std::optional<Vec3> bary;
    std::string mode = "all";
    ArgReader r(args);
    auto last = [&]() -> Light& {
        if (lights.empty()) throw UsageError(r.current() + " applies to the --light before it; give a --light first");
        return lights.back();
    };
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kShadeHelp, stdout); return 0; }
        else if (f == "--point") point = r.vec3Value();
        else if (f == "--normal") normal = r.vec3Value();
        else if (f == "--eye") eye = r.vec3Value();
        else if (f == "--light") {
            Light l;
            l.position = r.vec4Value();
            if (l.position.w != 0 && l.position.w != 1) throw UsageError("--light: w must be 0 or 1");
            lights.push_back(l);
        } else if (f == "--light-color") { Light& l = last(); l.diffuse = l.specular = r.vec3Value(); }
        else if (f == "--light-specular") last().specular = r.vec3Value();
        else if (f == "--light-ambient") last().ambient = r.vec3Value();
        else if (f == "--atten") {
            Light& l = last();
            const Vec3 a = r.vec3Value();
            l.constantAttenuation = a.x;
            l.linearAttenuation = a.y;
            l.quadraticAttenuation = a.z;
        } else if (f == "--spot") {
            Light& l = last();
            const auto s = r.floatList(5);
            l.spotDirection = {s[0], s[1], s[2]};
            l.spotCutoff = s[3];
            l.spotExponent = s[4];
        } else if (f == "--ambient") model.ambient = r.vec3Value();
        else if (f == "--mat-ambient") m.ambient = r.vec3Value();
        else if (f == "--mat-diffuse") m.diffuse = r.vec3Value();
        else if (f == "--mat-specular") m.specular = r.vec3Value();
        else if (f == "--mat-emission") m.emission = r.vec3Value();
        else if (f == "--shininess") m.shininess = r.floatValue();
        else if (f == "--triangle") triangle = points3(r);
        else if (f == "--normals") triNormals = points3(r);
        else if (f == "--bary") bary = r.vec3Value();
        else if (f == "--mode") {
            mode = r.value();
            if (mode != "flat" && mode != "gouraud" && mode != "phong" && mode != "all")
                throw UsageError("--mode: '" + mode + "' is not a shading mode (flat, gouraud, phong, all)");
        }
        else throw UsageError("unknown option '" + f + "' (see 'prism explain shade --help')");
    }
    if (!triangle.empty()) {
        if (point || normal) throw UsageError("--triangle replaces --point and --normal; give one or the other");
        const Vec3 l = bary.value_or(Vec3(1.0f / 3, 1.0f / 3, 1.0f / 3));
        if (!(std::abs(l.x + l.y + l.z - 1) <= 1e-4f))
            throw UsageError("--bary: the barycentric coordinates must sum to 1, got " + num(l.x + l.y + l.z));
        if (lights.empty()) {
            Light def;
            def.position = {1, 1, 1, 0};
            lights.push_back(def);
        }
        return explainShadingModes(triangle, triNormals, l, mode, eye, lights, model, SurfaceColors::of(m));
    }
    if (!triNormals.empty() || bary || mode != "all")
        throw UsageError("--normals, --bary and --mode need --triangle (see 'prism explain shade --help')");
    if (!point || !normal) throw UsageError("--point and --normal are required (see 'prism explain shade --help')");
    if (!(length(*normal) > 0)) throw UsageError("--normal must not be zero");
    if (lights.empty()) {
        Light l;
        l.position = {1, 1, 1, 0};
        lights.push_back(l);
    }
    const Vec3 n = normalize(*normal), p = *point;
    const SurfaceColors sc = SurfaceColors::of(m);
    std::cout << "Blinn-Phong at p = " << vec(p, 3) << ", n = " << vec(n, 3) << " (normalized), eye " << vec(eye, 3) << "\n";
    const Vec3 v = normalize(eye - p);
    std::cout << "  v = normalize(eye - p) = " << vec(v, 3) << "\n"
              << "  emission ke                     = " << vec(sc.emission, 3) << "\n"
              << "  global ambient ka * Ia          = " << vec(sc.ambient * model.ambient, 3) << "\n";
    Vec3 total = sc.emission + sc.ambient * model.ambient;
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& L = lights[i];
        float d = 0;
        const Vec3 l = directionToLight(L, p, &d);
        std::cout << "\nlight " << i << ": " << (L.positional() ? "positional at " + vec(L.position.xyz(), 3) : "directional from " + vec(L.position.xyz(), 3))
                  << "\n  l = " << vec(l, 3) << (L.positional() ? ", distance d = " + num(d) : "") << "\n";
        float att = 1;
        if (L.positional()) {
            att = 1.0f / (L.constantAttenuation + L.linearAttenuation * d + L.quadraticAttenuation * d * d);
            std::cout << "  attenuation 1 / (kc + kl d + kq d^2) = 1 / (" << num(L.constantAttenuation) << " + "
                      << num(L.linearAttenuation) << " * " << num(d) << " + " << num(L.quadraticAttenuation) << " * " << num(d * d)
                      << ") = " << num(att) << "\n";
        }
        if (L.spotCutoff != 180.0f) {
            const float cosAngle = dot(-l, normalize(L.spotDirection));
            const float spot = cosAngle < std::cos(radians(L.spotCutoff)) ? 0.0f : std::pow(std::max(cosAngle, 0.0f), L.spotExponent);
            std::cout << "  spot: cos(angle to the axis) = " << num(cosAngle) << ", cos(cutoff) = " << num(std::cos(radians(L.spotCutoff)))
                      << " -> factor " << num(spot) << "\n";
            att *= spot;
        }
        const float nl = dot(n, l);
        const Vec3 h = normalize(l + v);
        const float nh = std::max(dot(n, h), 0.0f);
        const Vec3 amb = sc.ambient * L.ambient;
        const Vec3 dif = nl > 0 ? sc.diffuse * L.diffuse * nl : Vec3(0, 0, 0);
        const float specFactor = nl > 0 ? (sc.shininess == 0 ? 1.0f : std::pow(nh, sc.shininess)) : 0.0f;
        const Vec3 spe = sc.specular * L.specular * specFactor;
        std::cout << "  n.l = " << num(nl) << (nl <= 0 ? "  (<= 0: faces away, no diffuse and no specular)" : "") << "\n";
        if (nl > 0)
            std::cout << "  h = normalize(l + v) = " << vec(h, 3) << ", n.h = " << num(nh) << ", (n.h)^s = " << num(specFactor) << "\n";
        else
            std::cout << "  (n.h)^s: not used (the light is behind the surface)\n";
        std::cout
                  << "  ambient  ka * La              = " << vec(amb, 3) << "\n"
                  << "  diffuse  kd * Ld * max(n.l,0) = " << vec(dif, 3) << "\n"
                  << "  specular ks * Ls * (n.h)^s    = " << vec(spe, 3) << "\n"
                  << "  this light: att * (sum)       = " << vec((amb + dif + spe) * att, 3) << "\n";
        total += (amb + dif + spe) * att;
    }
    const Vec3 clamped = clamp01(total);
    const Vec3 library = blinnPhong(p, n, eye, sc, lights, model);
    std::cout << "\ntotal = " << vec(total, 3) << ", clamped to [0, 1]: " << vec(clamped, 3) << "\n"
              << "8-bit: (" << std::lround(clamped.x * 255) << ", " << std::lround(clamped.y * 255) << ", "
              << std::lround(clamped.z * 255) << ")\n"
              << "prism::blinnPhong gives " << vec(library, 3)
              << (length(library - clamped) < 1e-5f ? " (the same)" : " (DIFFERENT: a bug in explain)") << "\n";
    return 0;
}

}  // namespace

const char* explainLineHelp() { return kLineHelp; }
const char* explainClipHelp() { return kClipHelp; }
const char* explainTriangleHelp() { return kTriangleHelp; }
const char* explainShadeHelp() { return kShadeHelp; }

int runExplainPipeline(const std::string& what, const std::vector<std::string>& args) {
    if (what == "line") return explainLine(args);
    if (what == "clip") return explainClip(args);
    if (what == "triangle") return explainTriangle(args);
    if (what == "shade") return explainShade(args);
    throw UsageError("unknown explain topic '" + what + "'");
}

}  // namespace prism::cli
