// The shadow-map stage (prism/raster/shadow_map.h): a depth-only pass of the scene's triangles
// from each light, before the frame, and the lookup the fragment stage makes.
#include "prism/raster/shadow_map.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "prism/math/transform.h"
#include "prism/scene/framing.h"
#include "prism/util/error.h"
#include "util/huge_pages.h"

namespace prism::raster {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// A spot light with a cutoff above this gets a cube map (one perspective map would need a field
/// of view near 180 degrees).
constexpr float kMaxSpotMapCutoff = 60.0f;
/// The stored slope is capped at this many texel widths (a surface at 83 degrees to the light):
/// an edge-on triangle's slope is unbounded, and its bias would leak light around it.
constexpr double kMaxSlopeTexels = 8.0;

Vec3d toD(const Vec3& v) { return {double(v.x), double(v.y), double(v.z)}; }

/// Two unit vectors completing `forward` to an orthonormal frame.
void frameAround(const Vec3d& forward, Vec3d& x, Vec3d& y) {
    const Vec3d helper = std::abs(forward.y) < 0.9 ? Vec3d(0, 1, 0) : Vec3d(1, 0, 0);
    x = normalize(cross(forward, helper));
    y = cross(x, forward);
}

ShadowFace perspectiveFace(const Vec3d& at, const Vec3d& forward, double tanHalf, double near, int res) {
    ShadowFace f;
    f.origin = at;
    f.forward = forward;
    frameAround(forward, f.axisX, f.axisY);
    f.perspective = true;
    f.scaleX = f.scaleY = 1.0 / tanHalf;
    f.near = near;
    f.resolution = res;
    return f;
}

/// A plane n . x + w >= 0 (the kept side).
struct HalfSpace {
    Vec3d n;
    double w;
};

/// Sutherland-Hodgman: the part of a convex polygon on the kept side of the plane.
std::vector<Vec3d> clipPolygon(const std::vector<Vec3d>& poly, const HalfSpace& h) {
    std::vector<Vec3d> out;
    for (std::size_t k = 0; k < poly.size(); ++k) {
        const Vec3d& a = poly[k];
        const Vec3d& b = poly[(k + 1) % poly.size()];
        const double da = dot(h.n, a) + h.w, db = dot(h.n, b) + h.w;
        if (da >= 0) out.push_back(a);
        if ((da >= 0) != (db >= 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
}

/// The six faces of a convex volume with these eight corners (corner k: bit 0 x, bit 1 y, bit 2 z).
std::array<std::vector<Vec3d>, 6> facesOf(const std::array<Vec3d, 8>& c) {
    return {{{c[0], c[2], c[6], c[4]}, {c[1], c[3], c[7], c[5]}, {c[0], c[1], c[5], c[4]},
             {c[2], c[3], c[7], c[6]}, {c[0], c[1], c[3], c[2]}, {c[4], c[5], c[7], c[6]}}};
}

/// The vertices of the intersection of the box [lo, hi] with the camera's view volume: each
/// one's faces clipped by the other's planes (the intersection's vertices all lie on such
/// pieces). Empty when they do not meet.
std::vector<Vec3d> visiblePart(const Camera& camera, float aspect, const Vec3d& lo, const Vec3d& hi) {
    Mat4d vp;
    {
        const Mat4 m = camera.projection(aspect) * camera.view();
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) vp.c[c][r] = double(m.c[c][r]);
    }
    auto row = [&](int r) { return Vec4d(vp.c[0][r], vp.c[1][r], vp.c[2][r], vp.c[3][r]); };
    // The view volume's planes (Gribb and Hartmann): row 3 +- row i of the view-projection.
    std::vector<HalfSpace> frustum;
    for (int i = 0; i < 3; ++i)
        for (double sgn : {1.0, -1.0}) {
            const Vec4d p = row(3) + row(i) * sgn;
            frustum.push_back({p.xyz(), p.w});
        }
    const std::vector<HalfSpace> box = {{{1, 0, 0}, -lo.x}, {{-1, 0, 0}, hi.x}, {{0, 1, 0}, -lo.y},
                                        {{0, -1, 0}, hi.y}, {{0, 0, 1}, -lo.z}, {{0, 0, -1}, hi.z}};
    std::array<Vec3d, 8> boxCorners, viewCorners;
    const Mat4d inv = inverse(vp);
    for (int k = 0; k < 8; ++k) {
        boxCorners[std::size_t(k)] = {(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z};
        const Vec4d w = inv * Vec4d((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1, 1);
        viewCorners[std::size_t(k)] = w.xyz() / w.w;
    }
    std::vector<Vec3d> out;
    auto clipFaces = [&](const std::array<Vec3d, 8>& corners, const std::vector<HalfSpace>& planes) {
        for (std::vector<Vec3d> poly : facesOf(corners)) {
            for (const HalfSpace& h : planes) {
                if (poly.empty()) break;
                poly = clipPolygon(poly, h);
            }
            out.insert(out.end(), poly.begin(), poly.end());
        }
    };
    clipFaces(boxCorners, frustum);
    clipFaces(viewCorners, box);
    return out;
}

/// The orthographic map of a directional light, fitted to the view: across the light, the
/// scene's finite bounds inside the camera's view volume (the receivers one can see), narrowed
/// to the light-space extent of the meshes and spheres (where a shadow can fall: an analytic
/// plane casts only there). Without either, the bounds, then the view volume, alone.
ShadowFace directionalFace(const Scene& scene, const Vec3d& forward, float aspect, int res) {
    ShadowFace f;
    f.forward = forward;
    frameAround(forward, f.axisX, f.axisY);
    f.perspective = false;
    const Aabb bounds = sceneBounds(scene);
    std::vector<Vec3d> pts;
    if (!bounds.empty()) pts = visiblePart(scene.camera, aspect, toD(bounds.lo), toD(bounds.hi));
    if (pts.empty() && !bounds.empty())
        for (int k = 0; k < 8; ++k)
            pts.push_back({double((k & 1) ? bounds.hi.x : bounds.lo.x), double((k & 2) ? bounds.hi.y : bounds.lo.y),
                           double((k & 4) ? bounds.hi.z : bounds.lo.z)});
    if (pts.empty()) pts = visiblePart(scene.camera, aspect, Vec3d(-1e30), Vec3d(1e30));
    // Light-space extent [x0, x1] x [y0, y1] of the points.
    auto extent = [&](const std::vector<Vec3d>& p, double e[4]) {
        e[0] = e[2] = kInf;
        e[1] = e[3] = -kInf;
        for (const Vec3d& q : p) {
            const double x = dot(q, f.axisX), y = dot(q, f.axisY);
            e[0] = std::min(e[0], x), e[1] = std::max(e[1], x);
            e[2] = std::min(e[2], y), e[3] = std::max(e[3], y);
        }
    };
    double e[4];
    extent(pts, e);
    const Aabb objects = meshAndSphereBounds(scene);
    if (!objects.empty()) {
        std::vector<Vec3d> oc;
        for (int k = 0; k < 8; ++k)
            oc.push_back({double((k & 1) ? objects.hi.x : objects.lo.x), double((k & 2) ? objects.hi.y : objects.lo.y),
                          double((k & 4) ? objects.hi.z : objects.lo.z)});
        double o[4];
        extent(oc, o);
        const double n[4] = {std::max(e[0], o[0]), std::min(e[1], o[1]), std::max(e[2], o[2]), std::min(e[3], o[3])};
        if (n[0] <= n[1] && n[2] <= n[3]) std::copy(n, n + 4, e);
    }
    const double cx = 0.5 * (e[0] + e[1]), cy = 0.5 * (e[2] + e[3]);
    f.origin = f.axisX * cx + f.axisY * cy;
    // A margin of one texel and 1 %, and never a zero extent.
    const double margin = 1.01 * (1.0 + 2.0 / res);
    const double minHalf = 1e-6 * std::max({1.0, e[1] - e[0], e[3] - e[2]});
    f.scaleX = 1.0 / std::max(0.5 * (e[1] - e[0]) * margin, minHalf);
    f.scaleY = 1.0 / std::max(0.5 * (e[3] - e[2]) * margin, minHalf);
    f.resolution = res;
    return f;
}

/// A triangle in one face's map: texel-space vertices and the plane of q (1 / depth for a
/// perspective face, depth for an orthographic one): q = qa u + qb v + qc.
struct MapTriangle {
    double u[3], v[3];
    double qa, qb, qc;
    int y0, y1;  ///< the texel rows its bounds touch
};

/// Projects one world triangle into the face (clipped at the near plane of a perspective face)
/// and appends the pieces that touch some texel row.
void projectTriangle(const ShadowFace& f, const Vec3d w[3], std::vector<MapTriangle>& out) {
    // Light-space vertices (x, y, depth), clipped against depth >= near (perspective).
    std::array<Vec3d, 4> poly;
    int n = 0;
    Vec3d ls[3];
    for (int k = 0; k < 3; ++k) {
        const Vec3d r = w[k] - f.origin;
        ls[k] = {dot(r, f.axisX), dot(r, f.axisY), dot(r, f.forward)};
    }
    if (!f.perspective) {
        for (int k = 0; k < 3; ++k) poly[std::size_t(n++)] = ls[k];
    } else {
        for (int k = 0; k < 3; ++k) {
            const Vec3d& a = ls[k];
            const Vec3d& b = ls[(k + 1) % 3];
            const bool ina = a.z >= f.near, inb = b.z >= f.near;
            if (ina) poly[std::size_t(n++)] = a;
            if (ina != inb) {
                const double t = (f.near - a.z) / (b.z - a.z);
                Vec3d c = a + (b - a) * t;
                c.z = f.near;
                poly[std::size_t(n++)] = c;
            }
        }
        if (n < 3) return;
    }
    const double res = f.resolution;
    Vec3d m[4];  // (u, v, q)
    for (int k = 0; k < n; ++k) {
        const Vec3d& p = poly[std::size_t(k)];
        const double sx = f.perspective ? p.x / p.z * f.scaleX : p.x * f.scaleX;
        const double sy = f.perspective ? p.y / p.z * f.scaleY : p.y * f.scaleY;
        m[k] = {(sx + 1.0) * 0.5 * res, (sy + 1.0) * 0.5 * res, f.perspective ? 1.0 / p.z : p.z};
    }
    // A fan of the (convex) polygon.
    for (int k = 1; k + 1 < n; ++k) {
        const Vec3d& a = m[0];
        const Vec3d& b = m[k];
        const Vec3d& c = m[k + 1];
        const double area2 = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
        if (!(std::abs(area2) > 0) || !std::isfinite(area2)) continue;  // edge-on to the light: covers no area
        MapTriangle t;
        t.u[0] = a.x, t.u[1] = b.x, t.u[2] = c.x;
        t.v[0] = a.y, t.v[1] = b.y, t.v[2] = c.y;
        // The plane of q through the three vertices.
        t.qa = ((b.z - a.z) * (c.y - a.y) - (c.z - a.z) * (b.y - a.y)) / area2;
        t.qb = ((c.z - a.z) * (b.x - a.x) - (b.z - a.z) * (c.x - a.x)) / area2;
        t.qc = a.z - t.qa * a.x - t.qb * a.y;
        const double vmin = std::min({a.y, b.y, c.y}), vmax = std::max({a.y, b.y, c.y});
        // Rows j whose centre j + 0.5 lies in [vmin, vmax].
        const double j0 = std::ceil(vmin - 0.5), j1 = std::floor(vmax - 0.5);
        if (j1 < 0 || j0 > res - 1 || j0 > j1) continue;
        t.y0 = int(std::max(0.0, j0));
        t.y1 = int(std::min(res - 1, j1));
        out.push_back(t);
    }
}

/// Draws the triangles into rows [r0, r1) of the face: per texel centre inside a triangle (all
/// three edge functions >= 0 for its orientation, edges included, so neighbours leave no
/// crack), the nearer depth wins; on equal depths the smaller slope.
std::uint64_t drawRows(ShadowFace& f, const std::vector<MapTriangle>& tris, int r0, int r1) {
    const int res = f.resolution;
    std::uint64_t written = 0;
    for (const MapTriangle& t : tris) {
        if (t.y1 < r0 || t.y0 >= r1) continue;
        const double umin = std::min({t.u[0], t.u[1], t.u[2]}), umax = std::max({t.u[0], t.u[1], t.u[2]});
        const int i0 = int(std::max(0.0, std::ceil(umin - 0.5)));
        const int i1 = int(std::min(double(res - 1), std::floor(umax - 0.5)));
        if (i0 > i1) continue;
        // Edge k opposite vertex k: e_k(u, v) = (u_b - u_a)(v - v_a) - (v_b - v_a)(u - u_a), with
        // a, b the other two vertices in order; its sign is the triangle's orientation inside.
        const double area2 = (t.u[1] - t.u[0]) * (t.v[2] - t.v[0]) - (t.u[2] - t.u[0]) * (t.v[1] - t.v[0]);
        const double sign = area2 > 0 ? 1.0 : -1.0;
        double ea[3], eb[3], ec[3];
        for (int k = 0; k < 3; ++k) {
            const int a = (k + 1) % 3, b = (k + 2) % 3;
            // e = -(v_b - v_a) u + (u_b - u_a) v + ((v_b - v_a) u_a - (u_b - u_a) v_a)
            ea[k] = -(t.v[b] - t.v[a]) * sign;
            eb[k] = (t.u[b] - t.u[a]) * sign;
            ec[k] = ((t.v[b] - t.v[a]) * t.u[a] - (t.u[b] - t.u[a]) * t.v[a]) * sign;
        }
        const double qmax = std::max(std::abs(t.qa), std::abs(t.qb));
        for (int j = std::max(t.y0, r0); j <= std::min(t.y1, r1 - 1); ++j) {
            const double vc = j + 0.5;
            float* drow = f.depth.data() + std::size_t(j) * std::size_t(res);
            float* srow = f.slope.data() + std::size_t(j) * std::size_t(res);
            for (int i = i0; i <= i1; ++i) {
                const double uc = i + 0.5;
                if (ea[0] * uc + eb[0] * vc + ec[0] < 0 || ea[1] * uc + eb[1] * vc + ec[1] < 0 ||
                    ea[2] * uc + eb[2] * vc + ec[2] < 0)
                    continue;
                const double q = t.qa * uc + t.qb * vc + t.qc;
                double d, m;
                if (f.perspective) {
                    if (!(q > 0)) continue;
                    d = 1.0 / q;
                    m = d * d * qmax;  // |d(1/q)/du| = |dq/du| / q^2
                } else {
                    d = q;
                    m = qmax;
                }
                const float df = float(d), mf = float(m);
                float& zd = drow[i];
                float& zs = srow[i];
                if (df < zd || (df == zd && mf < zs)) {
                    zd = df;
                    zs = mf;
                    ++written;
                }
            }
        }
    }
    return written;
}

/// Draws every caster triangle into the face, in parallel: triangles are projected in blocks
/// (kept in block order), then rows are drawn in bands, each band reading every piece.
void drawFace(ShadowFace& f, std::span<const MeshInstance* const> casters, ThreadPool& pool,
              ShadowBuildStats* stats) {
    const std::size_t texels = std::size_t(f.resolution) * std::size_t(f.resolution);
    // On huge pages: a 1024^2 map is 4 MiB a plane, and 4 KiB first-touch faults cost more
    // than the drawing (util/huge_pages.h).
    assignAdvised(f.depth, texels, std::numeric_limits<float>::infinity());
    assignAdvised(f.slope, texels, 0.0f);
    // Blocks of triangles over all casters: (caster, first, last).
    constexpr std::size_t kBlock = 4096;
    struct Block {
        const MeshInstance* inst;
        std::size_t t0, t1;
    };
    std::vector<Block> blocks;
    for (const MeshInstance* inst : casters) {
        const std::size_t nt = inst->mesh->triangleCount();
        for (std::size_t t = 0; t < nt; t += kBlock) blocks.push_back({inst, t, std::min(nt, t + kBlock)});
    }
    std::vector<std::vector<MapTriangle>> pieces(blocks.size());
    pool.parallelFor(int(blocks.size()), [&](int b, int) {
        const Block& blk = blocks[std::size_t(b)];
        const Mesh& mesh = *blk.inst->mesh;
        std::vector<MapTriangle>& out = pieces[std::size_t(b)];
        out.reserve(blk.t1 - blk.t0);
        for (std::size_t t = blk.t0; t < blk.t1; ++t) {
            Vec3d w[3];
            for (int k = 0; k < 3; ++k) {
                const std::uint32_t i = mesh.indices[3 * t + std::size_t(k)];
                // The world position as the vertex stage computes it (float), then in double.
                w[k] = toD(transformPoint(blk.inst->model, mesh.positions[i]));
            }
            projectTriangle(f, w, out);
        }
    });
    const int res = f.resolution;
    const int bands = std::max(1, std::min(res, pool.size() * 4));
    auto rowsOf = [&](int b, int& r0, int& r1) {
        r0 = int(std::int64_t(res) * b / bands);
        r1 = int(std::int64_t(res) * (b + 1) / bands);
    };
    std::vector<std::uint64_t> written(std::size_t(bands), 0);
    pool.parallelFor(bands, [&](int b, int) {
        int r0, r1;
        rowsOf(b, r0, r1);
        for (const std::vector<MapTriangle>& p : pieces) written[std::size_t(b)] += drawRows(f, p, r0, r1);
    });
    // Each texel's slope becomes the largest of its 3 x 3 neighbourhood's, capped at
    // kMaxSlopeTexels texel widths (see the header): a receiver on a neighbouring facet of a
    // curved tessellated surface, or between texels of two triangles, is then covered too.
    // Separable, in place: the row maxima of 3, then the column maxima of 3 of those (each band
    // keeps the row before it and the rows beside its neighbours' as they were).
    auto row = [&](int j) { return f.slope.data() + std::size_t(j) * std::size_t(res); };
    pool.parallelFor(bands, [&](int b, int) {
        int r0, r1;
        rowsOf(b, r0, r1);
        std::vector<float> own(static_cast<std::size_t>(res));
        for (int j = r0; j < r1; ++j) {
            float* s = row(j);
            std::copy(s, s + res, own.begin());
            for (int i = 0; i < res; ++i) {
                float m = own[std::size_t(i)];
                if (i > 0) m = std::max(m, own[std::size_t(i - 1)]);
                if (i + 1 < res) m = std::max(m, own[std::size_t(i + 1)]);
                s[i] = m;
            }
        }
    });
    std::vector<float> above(std::size_t(bands) * std::size_t(res)), below(std::size_t(bands) * std::size_t(res));
    for (int b = 0; b < bands; ++b) {
        int r0, r1;
        rowsOf(b, r0, r1);
        if (r0 > 0) std::copy(row(r0 - 1), row(r0 - 1) + res, above.begin() + std::ptrdiff_t(b) * res);
        if (r1 < res) std::copy(row(r1), row(r1) + res, below.begin() + std::ptrdiff_t(b) * res);
    }
    pool.parallelFor(bands, [&](int b, int) {
        int r0, r1;
        rowsOf(b, r0, r1);
        std::vector<float> prev(static_cast<std::size_t>(res)), cur(static_cast<std::size_t>(res));
        const bool hasAbove = r0 > 0;
        if (hasAbove) std::copy(above.begin() + std::ptrdiff_t(b) * res, above.begin() + std::ptrdiff_t(b + 1) * res, prev.begin());
        for (int j = r0; j < r1; ++j) {
            float* s = row(j);
            std::copy(s, s + res, cur.begin());
            const float* next = j + 1 < r1 ? row(j + 1) : (r1 < res ? below.data() + std::size_t(b) * std::size_t(res) : nullptr);
            const float* depth = f.depth.data() + std::size_t(j) * std::size_t(res);
            for (int i = 0; i < res; ++i) {
                float m = cur[std::size_t(i)];
                if (j > r0 || hasAbove) m = std::max(m, prev[std::size_t(i)]);
                if (next) m = std::max(m, next[i]);
                s[i] = std::isfinite(depth[i]) ? std::min(m, float(kMaxSlopeTexels * f.texelWidth(depth[i]))) : 0.0f;
            }
            std::swap(prev, cur);
        }
    });
    if (stats) {
        for (const auto& p : pieces) stats->triangles += p.size();
        for (std::uint64_t w : written) stats->texelsWritten += w;
    }
}

/// The near distance of a light's perspective maps: small against the scene's size.
double nearFor(const Scene& scene, const Vec3d& light) {
    const Aabb b = sceneBounds(scene);
    double size = 1;
    if (!b.empty()) size = length(toD(b.hi) - toD(b.lo)) + length(toD(b.center()) - light);
    if (!std::isfinite(size) || !(size > 0)) size = 1;
    return 1e-4 * size;
}

/// The filter's taps and their verdicts; `each(tap)` sees every tap. Returns the visibility.
template <typename Each>
float testPoint(const ShadowMaps& maps, std::size_t light, const Vec3& point, ShadowLookup* out, Each&& each) {
    const LightShadowMap& L = maps.lights[light];
    const Vec3d p = toD(point);
    const int fi = L.faceOf(p);
    const ShadowFace& f = L.faces[std::size_t(fi)];
    double u, v, d;
    const bool inFront = f.project(p, u, v, d);
    if (out) {
        out->face = fi;
        out->inFront = inFront;
        out->u = u;
        out->v = v;
        out->depth = d;
    }
    if (!inFront) return 1.0f;
    const ShadowMapSettings& s = maps.settings;
    const int N = s.filter == ShadowFilter::Pcf ? s.pcfSize : 1;
    const double half = double(N - 1) * 0.5;
    const int res = f.resolution;
    const bool clampToFace = L.kind == LightShadowMap::Kind::Cube;
    int lit = 0;
    for (int j = 0; j < N; ++j)
        for (int i = 0; i < N; ++i) {
            ShadowTap tap;
            tap.ox = double(i) - half;
            tap.oy = double(j) - half;
            const double tu = std::floor(u + tap.ox), tv = std::floor(v + tap.oy);
            tap.inMap = tu >= 0 && tv >= 0 && tu < res && tv < res;
            if (clampToFace) {
                tap.inMap = true;
                tap.tx = int(std::clamp(tu, 0.0, double(res - 1)));
                tap.ty = int(std::clamp(tv, 0.0, double(res - 1)));
            } else if (tap.inMap) {
                tap.tx = int(tu);
                tap.ty = int(tv);
            } else {
                // Off the map: keep the (clamped) texel index for the report only.
                tap.tx = int(std::clamp(tu, -1.0, double(res)));
                tap.ty = int(std::clamp(tv, -1.0, double(res)));
            }
            if (tap.inMap) {
                const std::size_t k = std::size_t(tap.ty) * std::size_t(res) + std::size_t(tap.tx);
                tap.stored = f.depth[k];
                tap.slope = f.slope[k];
                tap.bias = double(s.bias) + double(s.slopeBias) * double(tap.slope) * (1.0 + std::abs(tap.ox) + std::abs(tap.oy));
                tap.shadowed = d > double(tap.stored) + tap.bias;  // an empty texel (+inf) never shadows
            }
            if (!tap.shadowed) ++lit;
            each(tap);
        }
    const float vis = float(lit) / float(N * N);
    if (out) out->visibility = vis;
    return vis;
}

}  // namespace

bool ShadowFace::project(const Vec3d& p, double& u, double& v, double& d) const {
    const Vec3d r = p - origin;
    const double x = dot(r, axisX), y = dot(r, axisY);
    d = dot(r, forward);
    if (perspective && !(d > near)) {
        u = v = 0;
        return false;
    }
    const double sx = perspective ? x / d * scaleX : x * scaleX;
    const double sy = perspective ? y / d * scaleY : y * scaleY;
    u = (sx + 1.0) * 0.5 * resolution;
    v = (sy + 1.0) * 0.5 * resolution;
    return true;
}

double ShadowFace::texelWidth(double d) const {
    const double w = 2.0 / (std::min(scaleX, scaleY) * double(resolution));
    return perspective ? w * std::abs(d) : w;
}

int LightShadowMap::faceOf(const Vec3d& p) const {
    if (kind != Kind::Cube) return 0;
    const Vec3d r = p - lightPosition;
    const double ax = std::abs(r.x), ay = std::abs(r.y), az = std::abs(r.z);
    if (ax >= ay && ax >= az) return r.x >= 0 ? 0 : 1;
    if (ay >= az) return r.y >= 0 ? 2 : 3;
    return r.z >= 0 ? 4 : 5;
}

ShadowMaps buildShadowMaps(const Scene& scene, std::span<const MeshInstance> meshes,
                           std::span<const MeshInstance> analytic, const ShadowMapSettings& settings, float aspect,
                           ThreadPool& pool, ShadowBuildStats* stats) {
    checkShadowMapSettings(settings);
    ShadowMaps maps;
    maps.settings = settings;
    std::vector<const MeshInstance*> casters;
    for (const auto list : {meshes, analytic})
        for (const MeshInstance& inst : list)
            if (inst.mesh && inst.mesh->triangleCount() > 0) casters.push_back(&inst);
    const int res = settings.resolution;
    for (const Light& light : scene.lights) {
        LightShadowMap L;
        if (!light.positional()) {
            L.kind = LightShadowMap::Kind::Directional;
            const Vec3d toLight = toD(light.position.xyz());
            const double len = length(toLight);
            const Vec3d forward = len > 0 ? -toLight / len : Vec3d(0, 0, -1);
            L.faces.push_back(directionalFace(scene, forward, aspect, res));
        } else {
            L.lightPosition = toD(light.position.xyz()) / double(light.position.w);
            const double near = nearFor(scene, L.lightPosition);
            const Vec3d spot = toD(light.spotDirection);
            if (light.spotCutoff <= kMaxSpotMapCutoff && length(spot) > 0) {
                L.kind = LightShadowMap::Kind::Spot;
                // The cone's half angle with a margin of 2 % and half a degree.
                const double half = std::min(89.0, double(light.spotCutoff) * 1.02 + 0.5);
                L.faces.push_back(perspectiveFace(L.lightPosition, normalize(spot), std::tan(half * std::numbers::pi / 180.0), near, res));
            } else {
                L.kind = LightShadowMap::Kind::Cube;
                const Vec3d axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
                for (const Vec3d& a : axes) L.faces.push_back(perspectiveFace(L.lightPosition, a, 1.0, near, res));
            }
        }
        for (ShadowFace& f : L.faces) drawFace(f, casters, pool, stats);
        maps.lights.push_back(std::move(L));
    }
    return maps;
}

float shadowVisibility(const ShadowMaps& maps, std::size_t light, const Vec3& p) {
    if (light >= maps.lights.size()) return 1.0f;
    return testPoint(maps, light, p, nullptr, [](const ShadowTap&) {});
}

ShadowLookup lookupShadow(const ShadowMaps& maps, std::size_t light, const Vec3& p) {
    ShadowLookup out;
    if (light >= maps.lights.size()) return out;
    testPoint(maps, light, p, &out, [&](const ShadowTap& t) { out.taps.push_back(t); });
    return out;
}

Vec3 shadowedVertexColor(const Vec3& lit, const Vec3& unlit, std::span<const float> visibility) {
    if (visibility.empty()) return lit;
    float sum = 0;
    for (float v : visibility) sum += v;
    if (sum == float(visibility.size())) return lit;
    if (sum == 0.0f) return unlit;
    const float mean = sum / float(visibility.size());
    return unlit + (lit - unlit) * mean;
}

}  // namespace prism::raster
