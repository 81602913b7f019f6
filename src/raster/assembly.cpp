// Stage 2, primitive assembly: triangles from the index list, trivial reject, face culling,
// facing for two-sided lighting, the varyings each vertex carries, flat shading's one lighting
// evaluation per face; then it drives clipping (clip.cpp), the divide (viewport.cpp) and
// setup (setup.cpp) for the triangles that survive.
#include <algorithm>
#include <cmath>

#include "prism/raster/pipeline.h"

namespace prism::raster {

namespace {
// The bodies of homogeneousOrientation and survivesCulling, inlined into the triangle loop.
[[gnu::always_inline]] inline double orientationOf(const Vec4& a, const Vec4& b, const Vec4& c) {
    // det [a.x a.y a.w; b.x b.y b.w; c.x c.y c.w]: dividing each row by its w > 0 gives the NDC
    // area determinant, so for visible pieces the sign is the window-space winding.
    const double ax = a.x, ay = a.y, aw = a.w, bx = b.x, by = b.y, bw = b.w, cx = c.x, cy = c.y, cw = c.w;
    return ax * (by * cw - bw * cy) - ay * (bx * cw - bw * cx) + aw * (bx * cy - by * cx);
}
[[gnu::always_inline]] inline bool survives(double orientation, CullMode mode) {
    if (orientation == 0.0) return false;  // edge-on: no area
    switch (mode) {
        case CullMode::Back: return orientation > 0.0;
        case CullMode::Front: return orientation < 0.0;
        default: return true;
    }
}
}  // namespace

double homogeneousOrientation(const Vec4& a, const Vec4& b, const Vec4& c) { return orientationOf(a, b, c); }

bool survivesCulling(double orientation, CullMode mode) { return survives(orientation, mode); }

namespace {

/// Sets up one screen triangle (after clipping) and, if setup keeps it, appends it to the chunk
/// with its varyings: fill(out, k) writes the nv varyings of input vertex k (0..2) to out.
template <typename Fill>
void emitTriangle(SetupChunk& chunk, const WindowVertex& w0, const WindowVertex& w1, const WindowVertex& w2,
                  bool backFacing, std::uint32_t triangle, Rgba8 flatColor, int nv, int width, int height,
                  LazyDepthPlane& depthPlane, Fill&& fill) {
    std::array<int, 3> order;
    bool noSample = false;
    std::optional<TriangleSetup> s = setupTriangle(w0, w1, w2, backFacing, width, height, &order, &depthPlane,
                                                   chunk.draw->samples == 1 ? &noSample : nullptr);
    if (!s) {
        // Set up, but it covers no pixel centre: nothing to store, bin or draw.
        if (noSample) ++chunk.stats.trianglesSetUp;
        return;
    }
    s->triangle = triangle;
    s->flatColor = flatColor;
    const std::size_t offset = chunk.varyings.size();
    s->varyingOffset = std::uint32_t(offset);
    chunk.varyings.resize(offset + 3 * std::size_t(nv));
    float* out = chunk.varyings.data() + offset;
    for (int k = 0; k < 3; ++k, out += nv) fill(out, order[std::size_t(k)]);
    chunk.order.push_back(std::uint32_t(chunk.triangles.size()));
    chunk.triangles.push_back(*s);
    ++chunk.stats.trianglesSetUp;
}

}  // namespace

void assembleChunk(SetupChunk& chunk, std::size_t begin, std::size_t end, const Mat4& viewportMatrix, int width,
                   int height) {
    const DrawContext& draw = *chunk.draw;
    const VertexBuffer& vb = *chunk.vertices;
    const Mesh& mesh = *draw.mesh;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    const Vec2 gb = guardBand(width, height);
    // Most triangles give one screen triangle (or, in wireframe mode, three lines).
    const std::size_t n = end - begin;
    chunk.triangles.reserve(n);
    chunk.varyings.reserve(n * 3 * std::size_t(nv));
    chunk.order.reserve(draw.wireframe ? 3 * n : n);
    if (draw.wireframe) chunk.lines.reserve(3 * n);

    for (std::size_t t = begin; t < end; ++t) {
        ++chunk.stats.trianglesIn;
        const std::uint32_t vi[3] = {mesh.indices[3 * t], mesh.indices[3 * t + 1], mesh.indices[3 * t + 2]};
        ClipTriangle tri;
        for (int k = 0; k < 3; ++k)
            tri.v[std::size_t(k)].position = {vb.cx[vi[k]], vb.cy[vi[k]], vb.cz[vi[k]], vb.cw[vi[k]]};
        const Vec4& p0 = tri.v[0].position;
        const Vec4& p1 = tri.v[1].position;
        const Vec4& p2 = tri.v[2].position;

        // A vertex that is not a number (NaN or infinite input) invalidates the triangle.
        if (!std::isfinite(p0.x + p0.y + p0.z + p0.w + p1.x + p1.y + p1.z + p1.w + p2.x + p2.y + p2.z + p2.w)) {
            ++chunk.stats.trianglesOutside;
            continue;
        }
        // Trivial reject: all three vertices outside the same plane of the view volume.
        const unsigned c0 = vb.clipCodes[vi[0]], c1 = vb.clipCodes[vi[1]], c2 = vb.clipCodes[vi[2]];
        constexpr unsigned kPlanes = (1u << VertexBuffer::kGuardBandShift) - 1;
        if (c0 & c1 & c2 & kPlanes) {
            ++chunk.stats.trianglesOutside;
            continue;
        }
        // Face culling on the window-space winding (computed before the divide, so it is
        // right for triangles crossing the near plane too).
        const double orientation = orientationOf(p0, p1, p2);
        if (!survives(orientation, draw.cull)) {
            ++chunk.stats.trianglesCulled;
            continue;
        }
        const bool back = orientation < 0.0;
        const bool useBack = back && draw.twoSided;
        const Material& material = draw.materialOf(t);

        // The varyings of corner k (0..2), written to v: gathered into the chunk after setup
        // keeps an unclipped triangle, into the ClipTriangle for clipping and wireframe.
        const Vec3 fn = (!draw.hasNormals || draw.shade == ShadeMode::Flat) ? faceNormal(draw, t) : Vec3(0, 0, 1);
        Vec3 flatLit;
        auto gather = [&](float* v, int k) {
            if (L.color >= 0) {
                Vec3 c;
                if (draw.shade == ShadeMode::Flat) {
                    // Textured flat faces carry the face colour to the fragments, which texture it.
                    c = flatLit;
                } else if (draw.shade == ShadeMode::Gouraud) {
                    const std::size_t li = vb.perCorner ? 3 * t + std::size_t(k) : vi[k];
                    c = useBack ? vb.litBack[li] : vb.litFront[li];
                } else {
                    c = mesh.colors[vi[k]];
                }
                v[L.color] = c.x, v[L.color + 1] = c.y, v[L.color + 2] = c.z;
            }
            if (L.normal >= 0) {
                const Vec3 n = draw.hasNormals ? vb.worldNormal[vi[k]] : fn;
                v[L.normal] = n.x, v[L.normal + 1] = n.y, v[L.normal + 2] = n.z;
            }
            if (L.position >= 0) {
                const Vec3& p = vb.worldPosition[vi[k]];
                v[L.position] = p.x, v[L.position + 1] = p.y, v[L.position + 2] = p.z;
            }
            if (L.uv >= 0) {
                const Vec2& uv = mesh.uvs[vi[k]];
                v[L.uv] = uv.x, v[L.uv + 1] = uv.y;
            }
        };

        // Flat shading: one lighting evaluation per face, face normal at the centroid (vertex
        // colours, when present, averaged).
        Rgba8 flatColor = 0;
        if (draw.shade == ShadeMode::Flat) {
            const Vec3 centroid =
                (vb.worldPosition[vi[0]] + vb.worldPosition[vi[1]] + vb.worldPosition[vi[2]]) * (1.0f / 3.0f);
            Vec3 avg;
            if (draw.hasColors) avg = (mesh.colors[vi[0]] + mesh.colors[vi[1]] + mesh.colors[vi[2]]) * (1.0f / 3.0f);
            const SurfaceColors sc = surfaceColors(material, draw.hasColors ? &avg : nullptr);
            flatLit = blinnPhong(centroid, useBack ? -fn : fn, draw.eye, sc, draw.lights, *draw.lightModel);
            flatColor = toRgba8(flatLit);
        }

        if (draw.wireframe) {
            // glPolygonMode(GL_LINE): the triangle's three edges as depth-tested lines, coloured
            // with the face colour (flat) or the vertex colours (Gouraud; Phong lights the ends).
            for (int k = 0; k < 3; ++k) gather(tri.v[std::size_t(k)].v.data(), k);
            Vec3 col[3];
            for (int k = 0; k < 3; ++k) {
                const Vec3& p = vb.worldPosition[vi[k]];
                if (draw.shade == ShadeMode::Flat) {
                    col[k] = flatLit;
                } else if (draw.shade == ShadeMode::Gouraud) {
                    const float* v = tri.v[std::size_t(k)].v.data();
                    col[k] = {v[L.color], v[L.color + 1], v[L.color + 2]};
                } else {
                    const Vec3 n = draw.hasNormals ? vb.worldNormal[vi[k]] : fn;
                    const SurfaceColors sc = surfaceColors(material, draw.hasColors ? &mesh.colors[vi[k]] : nullptr);
                    col[k] = blinnPhong(p, useBack ? -n : n, draw.eye, sc, draw.lights, *draw.lightModel);
                }
            }
            for (int k = 0; k < 3; ++k) {
                const int j = (k + 1) % 3;
                std::optional<LineSetup> l = setupLine(
                    tri.v[std::size_t(k)].position, tri.v[std::size_t(j)].position, col[k], col[j],
                    eyeDistance(draw, vb.worldPosition[vi[k]]), eyeDistance(draw, vb.worldPosition[vi[j]]), 1.0f,
                    viewportMatrix, width, height);
                if (!l) continue;
                chunk.order.push_back(std::uint32_t(chunk.lines.size()) | kLineBit);
                chunk.lines.push_back(*l);
                ++chunk.stats.linesSetUp;
            }
            continue;
        }

        // One depth plane for the triangle and every piece clipping cuts from it.
        // (Computed by setup on first use, for the triangles it keeps.)
        LazyDepthPlane depthPlane(p0, p1, p2, orientation, width, height);
        // Clip only against the planes some vertex is outside of (near, far, guard band).
        // (The vertex stage computed each vertex's guard-band outcode once.)
        const unsigned planes = ((c0 | c1 | c2) >> VertexBuffer::kGuardBandShift) & kPlanes;
        if (!planes) {
            // Window positions only; the varyings go straight into the chunk if setup keeps it.
            emitTriangle(chunk, toWindowPosition(p0, viewportMatrix), toWindowPosition(p1, viewportMatrix),
                         toWindowPosition(p2, viewportMatrix), back, std::uint32_t(t), flatColor, nv, width, height,
                         depthPlane, gather);
            continue;
        }
        ++chunk.stats.trianglesClipped;
        for (int k = 0; k < 3; ++k) gather(tri.v[std::size_t(k)].v.data(), k);
        const ClipPolygon poly = clipTriangle(tri, nv, planes, gb.x, gb.y);
        if (poly.count < 3) continue;
        // The clipped polygon is convex: a fan from its first vertex.
        WindowVertex w[kMaxClipVertices];
        for (int k = 0; k < poly.count; ++k) w[k] = toWindow(poly.v[std::size_t(k)], viewportMatrix, nv);
        for (int k = 1; k + 1 < poly.count; ++k) {
            const WindowVertex* piece[3] = {&w[0], &w[k], &w[k + 1]};
            emitTriangle(chunk, w[0], w[k], w[k + 1], back, std::uint32_t(t), flatColor, nv, width, height, depthPlane,
                         [&](float* out, int j) { std::copy_n(piece[j]->v.data(), nv, out); });
        }
    }
    // The storage was reserved for every triangle of the chunk; on a fine mesh a third or less
    // survive, so keep only what they use until the tiles are drawn (a copy of the kept records).
    chunk.triangles.shrink_to_fit();
    chunk.varyings.shrink_to_fit();
    chunk.order.shrink_to_fit();
    chunk.lines.shrink_to_fit();
}

}  // namespace prism::raster
