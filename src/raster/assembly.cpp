// Stage 2, primitive assembly: triangles from the index list, trivial reject, face culling,
// facing for two-sided lighting, the varyings each vertex carries, flat shading's one lighting
// evaluation per face; then it drives clipping (clip.cpp), the divide (viewport.cpp) and
// setup (setup.cpp) for the triangles that survive.
#include <algorithm>
#include <cmath>
#include <cstring>

#if !defined(PRISM_NO_SIMD)
#include <immintrin.h>
#endif

#include "prism/geometry/tangents.h"
#include "prism/raster/pipeline.h"
#include "prism/util/simd.h"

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

#if defined(PRISM_NO_SIMD)
bool simdAssemblyAvailable() { return false; }
#else
bool simdAssemblyAvailable() { return simdPathAvailable(SimdPath::Avx2); }
#endif

namespace {

/// Sets up one screen triangle (after clipping) and, if setup keeps it, appends it to the chunk
/// with its varyings: fill(out, k) writes the nv varyings of input vertex k (0..2) to out.
template <typename Fill>
void emitTriangle(SetupChunk& chunk, const WindowVertex& w0, const WindowVertex& w1, const WindowVertex& w2,
                  bool backFacing, std::uint32_t triangle, Rgba8 flatColor, int nv, int width, int height,
                  LazyDepthPlane& depthPlane, Fill&& fill) {
    std::array<int, 3> order;
    bool noSample = false;
    // Set up in place, at the end of the chunk's records (taken back if setup drops it).
    TriangleSetup& s = chunk.triangles.emplace_back();
    if (!setupTriangleInPlace(s, w0, w1, w2, backFacing, width, height, &order, &depthPlane,
                              chunk.draw->samples == 1 ? &noSample : nullptr)) {
        chunk.triangles.pop_back();
        // Set up, but it covers no pixel centre: nothing to store, bin or draw.
        if (noSample) ++chunk.stats.trianglesSetUp;
        return;
    }
    s.triangle = triangle;
    s.flatColor = flatColor;
    const std::size_t offset = chunk.varyings.size();
    s.varyingOffset = std::uint32_t(offset);
    chunk.varyings.resize(offset + 3 * std::size_t(nv));
    float* out = chunk.varyings.data() + offset;
    for (int k = 0; k < 3; ++k, out += nv) fill(out, order[std::size_t(k)]);
    chunk.order.push_back(std::uint32_t(chunk.triangles.size() - 1));
    ++chunk.stats.trianglesSetUp;
}

/// What the vector pre-pass computed for 8 triangles (lane l = triangle t + l), kept for the
/// ones it keeps: setupTriangle's values, by its operations (see prefilter4), so emitKept only
/// builds the record and gathers the varyings.
struct KeptLanes {
    double c[3][8];                   ///< edge constants with the fill-rule bias (exact integers)
    std::int32_t a[3][8], b[3][8];    ///< edge coefficients
    std::int32_t minX[8], minY[8], maxX[8], maxY[8];  ///< pixel bounds, clamped to the viewport
    std::int32_t swapped[8];          ///< -1: setup's order swaps input vertices 1 and 2
    std::int32_t back[8];             ///< -1: clockwise (homogeneousOrientation < 0)
    float invArea2[8], zRef[8], dzdx[8], dzdy[8];
    float invW[3][8];                 ///< in setup's order
};

/// The record setupTriangle builds for a triangle the pre-pass kept (lane l of `k`), and its
/// varyings: fill(out, j) writes the nv varyings of input vertex j.
template <typename Fill>
void emitKept(SetupChunk& chunk, const KeptLanes& k, int l, std::uint32_t triangle, Rgba8 flatColor, int nv,
              Fill&& fill) {
    const std::size_t offset = chunk.varyings.size();
    // Every field at once (no zeroing first).
    chunk.triangles.push_back(TriangleSetup{
        {std::int64_t(k.c[0][l]), std::int64_t(k.c[1][l]), std::int64_t(k.c[2][l])},
        {k.a[0][l], k.a[1][l], k.a[2][l]},
        {k.b[0][l], k.b[1][l], k.b[2][l]},
        k.minX[l], k.minY[l], k.maxX[l], k.maxY[l],
        k.invArea2[l],
        float(k.minX[l]), float(k.minY[l]), k.zRef[l], k.dzdx[l], k.dzdy[l],
        {k.invW[0][l], k.invW[1][l], k.invW[2][l]},
        std::uint32_t(offset), triangle, k.back[l] != 0, flatColor});
    const bool swapped = k.swapped[l] != 0;
    chunk.varyings.resize(offset + 3 * std::size_t(nv));
    float* out = chunk.varyings.data() + offset;
    fill(out, 0);
    fill(out + nv, swapped ? 2 : 1);
    fill(out + 2 * nv, swapped ? 1 : 2);
    chunk.order.push_back(std::uint32_t(chunk.triangles.size() - 1));
    ++chunk.stats.trianglesSetUp;
}


// ---- the vector pre-pass -------------------------------------------------------------------
// Four triangles in lanes, through the scalar path's own reject tests with the same operations
// in the same order (IEEE per lane; no FMA in either: the lanes are built for AVX2 alone) or
// exact integer ones, so a lane rejects exactly when the scalar path would, and counts it as
// the scalar path does. For the unclipped triangles it keeps it also computes setup's values
// (KeptLanes), so they are not set up a second time.

// 32-byte vectors by value outside AVX code change the ABI; these never leave the AVX2 function.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
using V4f = float __attribute__((vector_size(16)));
using V4i = std::int32_t __attribute__((vector_size(16)));
using V4d = double __attribute__((vector_size(32)));
using V4l = std::int64_t __attribute__((vector_size(32)));

[[gnu::always_inline]] inline V4i vmin(V4i a, V4i b) { return a < b ? a : b; }
[[gnu::always_inline]] inline V4i vmax(V4i a, V4i b) { return a > b ? a : b; }

struct PrefilterFrame {
    const Mat4& viewport;
    int width, height;
    CullMode cull;
    bool oneSample;  ///< the no-centre-sample reject applies
};

/// The lanes of one pre-pass call (a bit per lane): the ones the scalar path decides (clipped,
/// non-finite, a vertex at the eye), and the unclipped ones it keeps (set up by emitKept).
struct LaneMasks {
    unsigned scalar = 0, kept = 0;
};

#if !defined(PRISM_NO_SIMD)
/// Triangles idx[0..12) (4 x 3 indices), lanes base..base+3 of `out`: counts the rejected ones
/// in chunk.stats as the scalar path would; for the kept ones, stores setup's values in `out`.
__attribute__((target("avx2,popcnt"))) LaneMasks prefilter4(SetupChunk& chunk, const VertexBuffer& vb,
                                                           const std::uint32_t* idx, const PrefilterFrame& f,
                                                           KeptLanes& out, int base) {
    V4f x[3], y[3], z[3], w[3];
    V4i code[3];
    const __m128i stride = _mm_setr_epi32(0, 3, 6, 9), first = _mm_set1_epi32(int(vb.base));
    for (int k = 0; k < 3; ++k) {
        // The corners' elements in the vertex buffer's window: mesh index - vb.base.
        const __m128i j = _mm_sub_epi32(
            _mm_i32gather_epi32(reinterpret_cast<const int*>(idx), _mm_add_epi32(stride, _mm_set1_epi32(k)), 4), first);
        x[k] = _mm_i32gather_ps(vb.cx.data(), j, 4);
        y[k] = _mm_i32gather_ps(vb.cy.data(), j, 4);
        z[k] = _mm_i32gather_ps(vb.cz.data(), j, 4);
        w[k] = _mm_i32gather_ps(vb.cw.data(), j, 4);
        const V4i jj = V4i(j);
        code[k] = V4i{vb.clipCodes[std::uint32_t(jj[0])], vb.clipCodes[std::uint32_t(jj[1])],
                      vb.clipCodes[std::uint32_t(jj[2])], vb.clipCodes[std::uint32_t(jj[3])]};
    }
    // Finite: the scalar path's sum, in its order; not finite when its exponent is all ones.
    const V4f sum = x[0] + y[0] + z[0] + w[0] + x[1] + y[1] + z[1] + w[1] + x[2] + y[2] + z[2] + w[2];
    const V4i finite = (V4i(sum) & 0x7f800000) != 0x7f800000;
    constexpr int kPlanes = (1 << VertexBuffer::kGuardBandShift) - 1;
    const V4i outside = finite & ((code[0] & code[1] & code[2] & kPlanes) != 0);
    const V4i clipped = (((code[0] | code[1] | code[2]) >> VertexBuffer::kGuardBandShift) & kPlanes) != 0;

    // orientationOf, in double.
    const V4d ax = __builtin_convertvector(x[0], V4d), ay = __builtin_convertvector(y[0], V4d);
    const V4d aw = __builtin_convertvector(w[0], V4d), bx = __builtin_convertvector(x[1], V4d);
    const V4d by = __builtin_convertvector(y[1], V4d), bw = __builtin_convertvector(w[1], V4d);
    const V4d cx = __builtin_convertvector(x[2], V4d), cy = __builtin_convertvector(y[2], V4d);
    const V4d cw = __builtin_convertvector(w[2], V4d);
    const V4d orientation = ax * (by * cw - bw * cy) - ay * (bx * cw - bw * cx) + aw * (bx * cy - by * cx);
    const V4d zero = {0, 0, 0, 0};
    V4l keepL = orientation != zero;
    if (f.cull == CullMode::Back) keepL &= orientation > zero;
    if (f.cull == CullMode::Front) keepL &= orientation < zero;
    const V4i survives = __builtin_convertvector(keepL, V4i);
    const V4i back = __builtin_convertvector(V4l(orientation < zero), V4i);
    const V4i culled = finite & ~outside & ~survives;
    const V4i candidate = finite & ~outside & survives & ~clipped;
    // The scalar path: non-finite input, and survivors it clips.
    const unsigned scalar = unsigned(_mm_movemask_ps(__m128(~finite | (finite & ~outside & survives & clipped))));
    const V4i rejected0 = outside | culled;
    chunk.stats.trianglesOutside += unsigned(__builtin_popcount(unsigned(_mm_movemask_ps(__m128(outside)))));
    chunk.stats.trianglesCulled += unsigned(__builtin_popcount(unsigned(_mm_movemask_ps(__m128(culled)))));
    if (!_mm_movemask_ps(__m128(candidate))) {
        chunk.stats.trianglesIn += unsigned(__builtin_popcount(unsigned(_mm_movemask_ps(__m128(rejected0)))));
        return {scalar, 0};
    }

    // toWindowPosition's x and y, then setup's snap (round half away from zero, exact in int32
    // inside the guard band), area, facing, bounds and candidate centres.
    const Mat4& m = f.viewport;
    V4i X[3], Y[3];
    V4f invWs[3];  // toWindowPosition's 1 / w
    V4l notANumber = {0, 0, 0, 0};  // a vertex at the eye (0/0): left to the scalar path
    const V4d half = {0.5, 0.5, 0.5, 0.5};
    for (int k = 0; k < 3; ++k) {
        const V4f invW = 1.0f / w[k];
        invWs[k] = invW;
        const V4f nx = x[k] * invW, ny = y[k] * invW, nz = z[k] * invW;
        const V4f wx = m.c[0].x * nx + m.c[1].x * ny + m.c[2].x * nz + m.c[3].x;
        const V4f wy = m.c[0].y * nx + m.c[1].y * ny + m.c[2].y * nz + m.c[3].y;
        const V4d dx = __builtin_convertvector(wx, V4d) * double(kSubpixelOne);
        const V4d dy = __builtin_convertvector(wy, V4d) * double(kSubpixelOne);
        notANumber |= (dx != dx) | (dy != dy);
        X[k] = __builtin_convertvector(dx < zero ? dx - half : dx + half, V4i);
        Y[k] = __builtin_convertvector(dy < zero ? dy - half : dy + half, V4i);
    }
    const V4d area2 = __builtin_convertvector(X[1] - X[0], V4d) * __builtin_convertvector(Y[2] - Y[0], V4d) -
                      __builtin_convertvector(Y[1] - Y[0], V4d) * __builtin_convertvector(X[2] - X[0], V4d);
    const V4i negative = __builtin_convertvector(V4l(area2 < zero), V4i);
    const V4i areaZero = __builtin_convertvector(V4l(area2 == zero), V4i);
    const V4i flipped = negative != back;
    const V4i minXf = vmin(vmin(X[0], X[1]), X[2]), maxXf = vmax(vmax(X[0], X[1]), X[2]);
    const V4i minYf = vmin(vmin(Y[0], Y[1]), Y[2]), maxYf = vmax(vmax(Y[0], Y[1]), Y[2]);
    const V4i zeroI = {0, 0, 0, 0};
    const V4i wm1 = zeroI + (f.width - 1), hm1 = zeroI + (f.height - 1);
    const V4i minX = vmax(zeroI, minXf >> kSubpixelBits), minY = vmax(zeroI, minYf >> kSubpixelBits);
    const V4i maxX = vmin(wm1, (maxXf - 1) >> kSubpixelBits), maxY = vmin(hm1, (maxYf - 1) >> kSubpixelBits);
    const V4i offViewport = (minX > maxX) | (minY > maxY);
    const int h = int(kSubpixelHalf);
    const V4i sx0 = vmax(minX, -((h - minXf) >> kSubpixelBits)), sx1 = vmin(maxX, (maxXf - h) >> kSubpixelBits);
    const V4i sy0 = vmax(minY, -((h - minYf) >> kSubpixelBits)), sy1 = vmin(maxY, (maxYf - h) >> kSubpixelBits);
    const V4i nx = sx1 - sx0, ny = sy1 - sy0;  // candidate columns and rows, minus one
    const V4i noRange = (nx < 0) | (ny < 0);
    // At most 4 candidates ((nx + 1) (ny + 1) <= 4): the scalar path tests each exactly.
    const V4i few = ~noRange & (((nx <= 3) & (ny == 0)) | ((nx == 0) & (ny <= 3)) | ((nx == 1) & (ny == 1)));
    // The edge functions of the counter-clockwise order (vertices 1 and 2 swapped when the
    // snapped area is negative), at the first candidate centre, in double (every value an
    // integer below 2^48: exact).
    const V4i X1 = negative ? X[2] : X[1], X2 = negative ? X[1] : X[2];
    const V4i Y1 = negative ? Y[2] : Y[1], Y2 = negative ? Y[1] : Y[2];
    const V4i PX[3] = {X[0], X1, X2}, PY[3] = {Y[0], Y1, Y2};
    // The edge functions relative to their first vertex i, E_k = a_k (X - X_i) + b_k (Y - Y_i)
    // + bias (c_k = -(a_k X_i + b_k Y_i)): at the candidates of a triangle whose snapped bounds
    // are below 2^14 (64 px) across, every term is below 2^14 (2^14 + 3 px), so E_k is exact in
    // int32 (|E| < 2^30). Lanes with a few candidates but larger bounds go to the scalar path.
    using V4u = std::uint32_t __attribute__((vector_size(16)));  // wrapping arithmetic
    auto sub = [](const V4i& p, const V4i& q) { return V4i(V4u(p) - V4u(q)); };
    const V4i large = (sub(maxXf, minXf) >= (1 << 14)) | (sub(maxYf, minYf) >= (1 << 14));
    const V4i SX = (sx0 << kSubpixelBits) + h, SY = (sy0 << kSubpixelBits) + h;
    V4i inside = zeroI;
    V4i edgeA[3], edgeB[3], bias[3];  // setup's a, b, and its fill-rule bias of c
    {
        V4i e[3], A[3], B[3];
        for (int k = 0; k < 3; ++k) {
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            const V4i a = PY[i] - PY[j], b = PX[j] - PX[i];
            const V4i topLeft = (a > 0) | ((a == 0) & (b < 0));
            edgeA[k] = a;
            edgeB[k] = b;
            bias[k] = topLeft ? zeroI : zeroI - 1;
            e[k] = V4i(V4u(a) * V4u(sub(SX, PX[i])) + V4u(b) * V4u(sub(SY, PY[i])) + V4u(bias[k]));
            A[k] = a << kSubpixelBits;
            B[k] = b << kSubpixelBits;
        }
        // The candidates (dx, dy) of every shape of at most 4 cells, each if inside the range:
        // the edge values stepped by whole pixels, as setup steps them (exact integers).
        auto step = [](const V4i& v, const V4i& d) { return V4i(V4u(v) + V4u(d)); };
        auto test = [&](const V4i (&v)[3], const V4i& valid) { inside |= valid & ((v[0] | v[1] | v[2]) >= 0); };
        V4i row[3] = {e[0], e[1], e[2]}, p[3];
        test(row, nx >= 0);
        for (int dx = 1; dx <= 3; ++dx) {
            for (int k = 0; k < 3; ++k) p[k] = step(dx == 1 ? row[k] : p[k], A[k]);
            test(p, nx >= dx);
        }
        for (int k = 0; k < 3; ++k) row[k] = step(row[k], B[k]);
        test(row, ny >= 1);
        for (int k = 0; k < 3; ++k) p[k] = step(row[k], A[k]);
        test(p, (nx >= 1) & (ny >= 1));
        for (int dy = 2; dy <= 3; ++dy) {
            for (int k = 0; k < 3; ++k) row[k] = step(row[k], B[k]);
            test(row, ny >= dy);
        }
    }
    const V4i flat = candidate & ~__builtin_convertvector(notANumber, V4i);
    const V4i dropped = flat & (areaZero | flipped | offViewport);
    // One sample: a few candidates and large bounds, left to the scalar path.
    const V4i undecided = f.oneSample ? flat & ~dropped & ~noRange & few & large : zeroI;
    const V4i noSample = f.oneSample ? flat & ~dropped & (noRange | (few & ~large & ~inside)) : zeroI;
    const V4i rejected = rejected0 | dropped | noSample;
    chunk.stats.trianglesSetUp += unsigned(__builtin_popcount(unsigned(_mm_movemask_ps(__m128(noSample)))));
    chunk.stats.trianglesIn += unsigned(__builtin_popcount(unsigned(_mm_movemask_ps(__m128(rejected)))));
    const unsigned kept = unsigned(_mm_movemask_ps(__m128(flat & ~rejected & ~undecided)));
    if (kept) {
        // Setup's values for emitKept (every lane; only the kept ones are read), by setup's
        // operations: 1 / area2 and the depth plane (windowDepthPlane, then its value at the
        // bounds' corner) in double, each lane rounded as the scalar code rounds.
        auto store = [&](std::int32_t* to, const V4i& v) { std::memcpy(to + base, &v, sizeof v); };
        auto storeF = [&](float* to, const V4d& v) {
            const V4f f4 = __builtin_convertvector(v, V4f);
            std::memcpy(to + base, &f4, sizeof f4);
        };
        const V4f invW1 = negative ? invWs[2] : invWs[1], invW2 = negative ? invWs[1] : invWs[2];
        const V4f invWo[3] = {invWs[0], invW1, invW2};
        for (int k = 0; k < 3; ++k) {
            // c = X_i Y_j - Y_i X_j + bias, in double (exact: below 2^46).
            const int i = (k + 1) % 3, j = (k + 2) % 3;
            const V4d c = __builtin_convertvector(PX[i], V4d) * __builtin_convertvector(PY[j], V4d) -
                          __builtin_convertvector(PY[i], V4d) * __builtin_convertvector(PX[j], V4d) +
                          __builtin_convertvector(bias[k], V4d);
            store(out.a[k], edgeA[k]);
            store(out.b[k], edgeB[k]);
            std::memcpy(out.c[k] + base, &c, sizeof c);
            std::memcpy(out.invW[k] + base, &invWo[k], sizeof invWo[k]);
        }
        store(out.minX, minX);
        store(out.minY, minY);
        store(out.maxX, maxX);
        store(out.maxY, maxY);
        store(out.swapped, negative);
        store(out.back, back);
        const V4d one = {1, 1, 1, 1};
        storeF(out.invArea2, one / (area2 < zero ? -area2 : area2));
        const V4d az = __builtin_convertvector(z[0], V4d), bz = __builtin_convertvector(z[1], V4d);
        const V4d cz = __builtin_convertvector(z[2], V4d);
        const V4d& det = orientation;
        const V4d pa = (az * (by * cw - bw * cy) - ay * (bz * cw - bw * cz) + aw * (bz * cy - by * cz)) / det;
        const V4d pb = (ax * (bz * cw - bw * cz) - az * (bx * cw - bw * cx) + aw * (bx * cz - bz * cx)) / det;
        const V4d pc = (ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)) / det;
        const V4d p0 = pa / double(f.width), p1 = pb / double(f.height), p2 = (pc - pa - pb + one) / 2.0;
        const V4d xRef = __builtin_convertvector(__builtin_convertvector(minX, V4f), V4d);
        const V4d yRef = __builtin_convertvector(__builtin_convertvector(minY, V4f), V4d);
        storeF(out.zRef, p0 * xRef + p1 * yRef + p2);
        storeF(out.dzdx, p0);
        storeF(out.dzdy, p1);
    }
    return {scalar | unsigned(_mm_movemask_ps(__m128((candidate & ~flat) | undecided))), kept};
}
#endif  // !PRISM_NO_SIMD
#pragma GCC diagnostic pop

}  // namespace

namespace {

/// The world-space tangent of mesh vertex `vertex` as a corner of triangle t: the mesh's own
/// (tangents.h), or where it has none the triangle's dP/ds with its uv orientation (a flat
/// frame per triangle), transformed by the model matrix.
Vec4 tangentOf(const DrawContext& draw, std::size_t t, std::size_t vertex) {
    const Mesh& mesh = *draw.mesh;
    Vec4 tg;
    if (!mesh.tangents.empty()) {
        tg = mesh.tangents[vertex];
    } else {
        const std::uint32_t* c = &mesh.indices[3 * t];
        const TriangleTangent f = triangleTangent(mesh.positions[c[0]], mesh.positions[c[1]], mesh.positions[c[2]],
                                                  mesh.uvs[c[0]], mesh.uvs[c[1]], mesh.uvs[c[2]]);
        tg = Vec4(f.tangent, f.orientation < 0.0f ? -1.0f : 1.0f);
    }
    return Vec4(draw.tangentMatrix * tg.xyz(), tg.w * draw.tangentSign);
}

}  // namespace

void assembleChunk(SetupChunk& chunk, std::size_t begin, std::size_t end, const Mat4& viewportMatrix, int width,
                   int height) {
    const DrawContext& draw = *chunk.draw;
    const VertexBuffer& vb = *chunk.vertices;
    const Mesh& mesh = *draw.mesh;
    // vi[] below index the vertex buffer's window: mesh vertex base + vi[k].
    const std::uint32_t base = vb.base;
    const VaryingLayout& L = draw.layout;
    const int nv = L.count;
    const Vec2 gb = guardBand(width, height);
    // Most triangles give one screen triangle (or, in wireframe mode, three lines).
    const std::size_t n = end - begin;
    chunk.triangles.reserve(n);
    chunk.varyings.reserve(n * 3 * std::size_t(nv));
    chunk.order.reserve(draw.wireframe ? 3 * n : n);
    if (draw.wireframe) chunk.lines.reserve(3 * n);

    // The shading inputs of triangle t (corners vi): facing for two-sided lighting, material,
    // face normal (flat shading, meshes without normals), flat shading's lit face colour.
    struct FaceShading {
        bool useBack;
        const Material* material;
        Vec3 fn, flatLit;
        Rgba8 flatColor = 0;
    };
    auto faceShading = [&](std::size_t t, const std::uint32_t* vi, bool back) {
        FaceShading f{back && draw.twoSidedFor(draw.materialOf(t)), &draw.materialOf(t),
                      (!draw.hasNormals || draw.shade == ShadeMode::Flat) ? faceNormal(draw, t) : Vec3(0, 0, 1), {}};
        // Flat shading: one lighting evaluation per face, face normal at the centroid (vertex
        // colours, when present, averaged).
        if (draw.shade == ShadeMode::Flat) {
            const Vec3 centroid =
                (vb.worldPosition[vi[0]] + vb.worldPosition[vi[1]] + vb.worldPosition[vi[2]]) * (1.0f / 3.0f);
            Vec3 avg;
            if (draw.hasColors)
                avg = (mesh.colors[base + vi[0]] + mesh.colors[base + vi[1]] + mesh.colors[base + vi[2]]) * (1.0f / 3.0f);
            const SurfaceColors sc = surfaceColors(*f.material, draw.hasColors ? &avg : nullptr);
            f.flatLit = blinnPhong(centroid, f.useBack ? -f.fn : f.fn, draw.eye, sc, draw.lights, *draw.lightModel);
            f.flatColor = toRgba8(f.flatLit);
        }
        return f;
    };
    // The varyings of corner k (0..2) of triangle t, written to v: gathered into the chunk after
    // setup keeps an unclipped triangle, into the ClipTriangle for clipping and wireframe. (The
    // draw's modes by value: the stores through v cannot change them, so they are not reloaded.)
    auto gatherCorner = [&, lay = L, shade = draw.shade, perCorner = vb.perCorner, hasNormals = draw.hasNormals, base,
                        cornerBase = vb.cornerBase](
                            float* v, std::size_t t, const std::uint32_t* vi, int k, const FaceShading& f) {
        if (lay.color >= 0) {
            Vec3 c;
            if (shade == ShadeMode::Flat) {
                // Textured flat faces carry the face colour to the fragments, which texture it.
                c = f.flatLit;
            } else if (shade == ShadeMode::Gouraud) {
                const std::size_t li = perCorner ? 3 * t + std::size_t(k) - cornerBase : vi[k];
                c = f.useBack ? vb.litBack[li] : vb.litFront[li];
            } else {
                c = mesh.colors[base + vi[k]];
            }
            v[lay.color] = c.x, v[lay.color + 1] = c.y, v[lay.color + 2] = c.z;
        }
        if (lay.normal >= 0) {
            const Vec3 n = hasNormals ? vb.worldNormal[vi[k]] : f.fn;
            v[lay.normal] = n.x, v[lay.normal + 1] = n.y, v[lay.normal + 2] = n.z;
        }
        if (lay.position >= 0) {
            const Vec3& p = vb.worldPosition[vi[k]];
            v[lay.position] = p.x, v[lay.position + 1] = p.y, v[lay.position + 2] = p.z;
        }
        if (lay.uv >= 0) {
            const Vec2& uv = mesh.uvs[base + vi[k]];
            v[lay.uv] = uv.x, v[lay.uv + 1] = uv.y;
        }
        if (lay.tangent >= 0) {
            const Vec4 tg = tangentOf(draw, t, base + vi[k]);
            v[lay.tangent] = tg.x, v[lay.tangent + 1] = tg.y, v[lay.tangent + 2] = tg.z, v[lay.tangent + 3] = tg.w;
        }
    };


    // One triangle through the scalar path.
    auto one = [&](std::size_t t) {
        ++chunk.stats.trianglesIn;
        const std::uint32_t vi[3] = {mesh.indices[3 * t] - base, mesh.indices[3 * t + 1] - base,
                                     mesh.indices[3 * t + 2] - base};
        ClipTriangle tri;
        for (int k = 0; k < 3; ++k)
            tri.v[std::size_t(k)].position = {vb.cx[vi[k]], vb.cy[vi[k]], vb.cz[vi[k]], vb.cw[vi[k]]};
        const Vec4& p0 = tri.v[0].position;
        const Vec4& p1 = tri.v[1].position;
        const Vec4& p2 = tri.v[2].position;

        // A vertex that is not a number (NaN or infinite input) invalidates the triangle.
        if (!std::isfinite(p0.x + p0.y + p0.z + p0.w + p1.x + p1.y + p1.z + p1.w + p2.x + p2.y + p2.z + p2.w)) {
            ++chunk.stats.trianglesOutside;
            return;
        }
        // Trivial reject: all three vertices outside the same plane of the view volume.
        const unsigned c0 = vb.clipCodes[vi[0]], c1 = vb.clipCodes[vi[1]], c2 = vb.clipCodes[vi[2]];
        constexpr unsigned kPlanes = (1u << VertexBuffer::kGuardBandShift) - 1;
        if (c0 & c1 & c2 & kPlanes) {
            ++chunk.stats.trianglesOutside;
            return;
        }
        // Face culling on the window-space winding (computed before the divide, so it is
        // right for triangles crossing the near plane too).
        const double orientation = orientationOf(p0, p1, p2);
        if (!survives(orientation, draw.mixedSides ? draw.cullOf(t) : draw.cull)) {
            ++chunk.stats.trianglesCulled;
            return;
        }
        const bool back = orientation < 0.0;
        const FaceShading f = faceShading(t, vi, back);
        const bool useBack = f.useBack;
        const Material& material = *f.material;
        const Vec3& fn = f.fn;
        const Vec3& flatLit = f.flatLit;
        const Rgba8 flatColor = f.flatColor;
        auto gather = [&](float* v, int k) { gatherCorner(v, t, vi, k, f); };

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
                    const SurfaceColors sc = surfaceColors(material, draw.hasColors ? &mesh.colors[base + vi[k]] : nullptr);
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
            return;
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
            return;
        }
        ++chunk.stats.trianglesClipped;
        for (int k = 0; k < 3; ++k) gather(tri.v[std::size_t(k)].v.data(), k);
        const ClipPolygon poly = clipTriangle(tri, nv, planes, gb.x, gb.y);
        if (poly.count < 3) return;
        // The clipped polygon is convex: a fan from its first vertex.
        WindowVertex w[kMaxClipVertices];
        for (int k = 0; k < poly.count; ++k) w[k] = toWindow(poly.v[std::size_t(k)], viewportMatrix, nv);
        for (int k = 1; k + 1 < poly.count; ++k) {
            const WindowVertex* piece[3] = {&w[0], &w[k], &w[k + 1]};
            emitTriangle(chunk, w[0], w[k], w[k + 1], back, std::uint32_t(t), flatColor, nv, width, height, depthPlane,
                         [&](float* out, int j) { std::copy_n(piece[j]->v.data(), nv, out); });
        }
    };

    std::size_t t = begin;
#if !defined(PRISM_NO_SIMD)
    if (draw.simdAssembly && !draw.wireframe && !draw.mixedSides) {  // mixed sides: culled per triangle, scalar
        const PrefilterFrame frame{viewportMatrix, width, height, draw.cull, draw.samples == 1};
        // One triangle the pre-pass kept (finite, inside, not culled, not clipped), set up in
        // lane l.
        auto kept = [&](std::size_t tk, const KeptLanes& lanes, int l) {
            ++chunk.stats.trianglesIn;
            const std::uint32_t vi[3] = {mesh.indices[3 * tk] - base, mesh.indices[3 * tk + 1] - base,
                                         mesh.indices[3 * tk + 2] - base};
            const FaceShading f = faceShading(tk, vi, lanes.back[l] != 0);
            emitKept(chunk, lanes, l, std::uint32_t(tk), f.flatColor, nv,
                     [&](float* v, int k) { gatherCorner(v, tk, vi, k, f); });
        };
        KeptLanes lanes;
        for (; t + 8 <= end; t += 8) {
            const LaneMasks lo = prefilter4(chunk, vb, &mesh.indices[3 * t], frame, lanes, 0);
            const LaneMasks hi = prefilter4(chunk, vb, &mesh.indices[3 * (t + 4)], frame, lanes, 4);
            const unsigned keptMask = lo.kept | hi.kept << 4;
            // In triangle order, as the scalar path stores them.
            for (unsigned todo = lo.scalar | hi.scalar << 4 | keptMask; todo; todo &= todo - 1) {
                const int l = __builtin_ctz(todo);
                if ((keptMask >> l) & 1) kept(t + std::size_t(l), lanes, l);
                else one(t + std::size_t(l));
            }
        }
    }
#endif
    for (; t < end; ++t) one(t);
    // The storage was reserved for every triangle of the chunk and is kept (not shrunk to what
    // survived): the renderer reuses the chunk for the next batch and frame, so a repeated frame
    // allocates nothing. Pages of the reserve that no kept triangle writes are never touched.
}

}  // namespace prism::raster
