// prism/raster/pipeline.h -- the stages of the rasterization pipeline and the data type that
// flows between each pair of them. One source file per stage under src/raster/:
//
//   DrawContext + Mesh --vertex_stage.cpp--> VertexBuffer             (SoA clip coordinates,
//                                                                      world position/normal,
//                                                                      Gouraud colours)
//   VertexBuffer --assembly.cpp--> ClipTriangle (culled, facing known, varyings gathered)
//   ClipTriangle --clip.cpp--> ClipPolygon     (Sutherland-Hodgman in homogeneous clip space)
//   ClipPolygon --viewport.cpp--> WindowVertex (perspective divide + glViewport)
//   WindowVertex x3 --setup.cpp--> TriangleSetup (fixed-point edge functions, fill rule)
//   TriangleSetup --binning.cpp--> TileBins     (per chunk, per 64x64 tile command lists)
//   TileBins --rasterize.cpp--> samples          (block reject/accept, depth, fragments)
//   Fragment --fragment.cpp--> colour           (flat / Gouraud / Phong with blinnPhong)
//   lines.cpp: Bresenham lines; msaa.cpp: sample patterns and the resolve; aov.cpp: the
//   normal, uv and triangle id AOVs of a visible sample.
//
// Everything here is in namespace prism::raster and is public so tests can drive each stage on
// its own; library users call prism::renderRaster (renderer.h).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "prism/raster/limits.h"
#include "prism/raster/renderer.h"
#include "prism/scene/scene.h"
#include "prism/shading/illumination.h"
#include "prism/util/parallel.h"

namespace prism::raster {

struct ShadowMaps;  // shadow_map.h

// ---- per-draw state ---------------------------------------------------------------------------

/// Where each attribute lives in a vertex's varying array (-1: not carried in this draw).
struct VaryingLayout {
    int color = -1;     ///< 3 floats: Gouraud lit colour, or the vertex colour in Phong mode
    int normal = -1;    ///< 3 floats: world-space normal (Phong, normal AOV)
    int position = -1;  ///< 3 floats: world-space position (Phong, distance AOV)
    int uv = -1;        ///< 2 floats: texture coordinates
    int count = 0;
};

/// Everything the stages need to know about one mesh instance being drawn, resolved once.
struct DrawContext {
    const Mesh* mesh = nullptr;
    Mat4 model;
    Mat3 normalMatrix;
    Mat4 modelViewProjection;
    /// Per triangle material, resolved (mesh materials via materialIds), only when the
    /// triangles do not all share one; empty otherwise (materialOf gives `material`).
    std::vector<const Material*> triangleMaterial;
    const Material* material = nullptr;  ///< the first triangle's material (every one's if uniform)
    bool uniformMaterial = true;  ///< all triangles share one material
    const Material& materialOf(std::size_t triangle) const {
        return triangleMaterial.empty() ? *material : *triangleMaterial[triangle];
    }
    bool hasNormals = false, hasColors = false, hasUvs = false;
    ShadeMode shade = ShadeMode::Gouraud;
    /// The draw's culling and two-sided lighting: RenderSettings::cull and LightModel::twoSided,
    /// or None and true when every triangle's material is double-sided (Material::doubleSided).
    CullMode cull = CullMode::Back;
    bool wireframe = false;
    bool twoSided = false;
    /// Some triangles' materials are double-sided and others not: culling is decided per
    /// triangle (cullOf; assembly's scalar path), and the vertex stage lights back sides too.
    bool mixedSides = false;
    CullMode cullOf(std::size_t triangle) const {
        return mixedSides && materialOf(triangle).doubleSided ? CullMode::None : cull;
    }
    /// Whether a back face of material m is lit with the flipped normal.
    bool twoSidedFor(const Material& m) const { return twoSided || m.doubleSided; }
    /// Whether the vertex stage lights the back side of vertices (litBack).
    bool lightsBackSides() const { return twoSided || mixedSides; }
    VaryingLayout layout;
    // Lighting environment (world space).
    Vec3 eye;
    bool orthographic = false;  ///< distance AOV: -z_eye (orthographic) or |p - eye|
    Vec3 viewAxis;              ///< the camera's w axis, normalize(eye - target)
    std::span<const Light> lights;
    const LightModel* lightModel = nullptr;
    /// Scene::textures, indexed by Material::texture (validated by makeDrawContext).
    std::span<const TextureMap> textures;
    /// Some triangle's material has a texture: flat shading then carries its face colour as a
    /// varying, so the fragment stage can texture it.
    bool textured = false;
    /// The guard-band factors of the framebuffer (guardBand(width, height)), for the per-vertex
    /// clip codes the vertex stage computes.
    float guardBandX = 1, guardBandY = 1;
    /// The triangle id AOV of this draw's triangle t: idBase + t, or idBase for every triangle
    /// of a tessellated sphere or plane (prism/scene/primitive_ids.h). Set by the renderer.
    std::int64_t idBase = 0;
    bool idPerTriangle = true;
    /// Samples per pixel (RenderSettings::samples): with 1, setup drops triangles that cover no
    /// pixel centre before they are stored and binned.
    int samples = 1;
    /// RenderSettings::simd on a CPU with AVX2: assembly rejects and sets up triangles 4 at a
    /// time in vector lanes before the scalar path (the same decisions and records, so the
    /// same bytes; see assembleChunk).
    bool simdAssembly = false;
    /// RenderSettings::shadows with lights: every shading mode carries the world position to the
    /// fragments (and flat its face colour), which read the light's shadow maps there.
    bool shadowed = false;
    /// The frame's shadow maps (set by the renderer when `shadowed`): the fragment stage scales
    /// each light's diffuse and specular by its visibility (shadeFragment).
    const ShadowMaps* shadowMaps = nullptr;
};

/// Builds the DrawContext of one instance. Throws prism::Error on a bad material index or an
/// index beyond the vertices (the first one, in index order). With a pool, the index check runs
/// in parallel blocks.
DrawContext makeDrawContext(const Scene& scene, const MeshInstance& instance, const RenderSettings& settings,
                            const Mat4& viewProjection, bool wantDistance, ThreadPool* pool = nullptr);

/// The material colours of a point whose mesh may carry a vertex colour (which replaces ambient
/// and diffuse, as glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE)).
inline SurfaceColors surfaceColors(const Material& m, const Vec3* vertexColor) {
    SurfaceColors s = SurfaceColors::of(m);
    if (vertexColor) s.ambient = s.diffuse = *vertexColor;
    return s;
}

// ---- stage 1: vertices ------------------------------------------------------------------------

/// Output of the vertex stage, structure of arrays. It lives until the draw's tiles are drawn,
/// so it holds only what assembly reads after the stage: a Gouraud draw without the normal or
/// distance AOV keeps clip coordinates, clip codes and lit colours (30 bytes a vertex), no world
/// position or normal.
struct VertexBuffer {
    /// std::allocator, except that resize() leaves the new elements uninitialised (the types are
    /// trivially copyable and the stage writes every element, in its parallel blocks: no serial
    /// zero fill of ~15 MB on a 500k-vertex mesh before them).
    template <typename T>
    struct NoInitAllocator : std::allocator<T> {
        template <typename U>
        struct rebind {
            using other = NoInitAllocator<U>;
        };
        NoInitAllocator() = default;
        template <typename U>
        NoInitAllocator(const NoInitAllocator<U>&) noexcept {}  // NOLINT: converting, as std::allocator's
        template <typename U>
        void construct(U*) noexcept {
            static_assert(std::is_trivially_copyable_v<U> && std::is_trivially_destructible_v<U>);
        }
        template <typename U, typename... A>
        void construct(U* p, A&&... a) {
            ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
        }
    };
    template <typename T>
    using Array = std::vector<T, NoInitAllocator<T>>;

    Array<float> cx, cy, cz, cw;           ///< clip coordinates
    /// M * p, only when read after the stage: the position varying (Phong, distance AOV), flat
    /// shading (face centroids) and wireframe lines (eye distance); empty otherwise.
    Array<Vec3> worldPosition;
    /// normalize(N * n), only with mesh normals and the normal varying (Phong, normal AOV).
    Array<Vec3> worldNormal;
    /// Gouraud: lit colours clamped to [0, 1], per vertex, or per triangle corner (3 t + k) when
    /// `perCorner` (mesh without normals -> face normals, or several materials in one mesh).
    Array<Vec3> litFront, litBack;         ///< litBack only with two-sided lighting
    bool perCorner = false;
    /// Per vertex: outcode() in bits 0-5, guardBandOutcode() at the draw's guard band in bits
    /// 6-11 (kGuardBandShift), so assembly tests each vertex once, not once per triangle.
    Array<std::uint16_t> clipCodes;
    static constexpr int kGuardBandShift = 6;
    /// The window held: mesh vertices [base, base + size()) at [0, size()) (vertex i of the mesh
    /// is element i - base), and, when perCorner, triangle corners [cornerBase, ...) at 0 (corner
    /// 3 t + k is element 3 t + k - cornerBase). Both 0 for a whole buffer.
    std::uint32_t base = 0;
    std::size_t cornerBase = 0;
    std::size_t size() const { return cx.size(); }
};

/// The part of a draw the vertex stage computes: vertices [vertexBegin, vertexEnd) of the mesh
/// and, for per-corner lighting, the corners of triangles [triangleBegin, triangleEnd). It must
/// hold every vertex those triangles index (assembly reads only the triangles of the window).
/// The default is the whole mesh.
struct VertexWindow {
    std::size_t vertexBegin = 0, vertexEnd = std::size_t(-1);
    std::size_t triangleBegin = 0, triangleEnd = std::size_t(-1);
};

/// Transforms and (for Gouraud) lights every vertex of the draw's mesh, in parallel blocks. With
/// draw.simdAssembly (RenderSettings::simd on an AVX2 CPU; never with PRISM_NO_SIMD) 8 vertices
/// at a time in vector lanes, lit with blinnPhongOf<Float8>, per-vertex Gouraud included; the
/// last n % 8 of a block, and per-corner lighting, go through the scalar code. Both give the same
/// bits (the same operations in the same order). With a window, only its vertices and corners
/// (VertexBuffer::base, cornerBase): each vertex's result does not depend on the window, so a
/// windowed buffer holds the bits of the whole buffer's elements.
VertexBuffer runVertexStage(const DrawContext& draw, ThreadPool& pool, const VertexWindow& window = {});
/// The same into `out`, reusing its storage (the renderer's buffers live from frame to frame).
void runVertexStage(const DrawContext& draw, ThreadPool& pool, const VertexWindow& window, VertexBuffer& out);

/// The unit world-space face normal of triangle t: the object-space normal of its
/// counter-clockwise front, (p1 - p0) x (p2 - p0), taken to world space by the normal matrix
/// (as OpenGL transforms any normal, so a mirroring model matrix behaves as in GL); (0,0,1) if
/// degenerate.
Vec3 faceNormal(const DrawContext& draw, std::size_t t);

// ---- stage 2: primitive assembly ----------------------------------------------------------------

struct ClipVertex {
    Vec4 position;                            ///< homogeneous clip coordinates
    std::array<float, kMaxVaryings> v{};      ///< varyings, laid out by VaryingLayout
};

struct ClipTriangle {
    std::array<ClipVertex, 3> v;
    bool backFacing = false;  ///< clockwise in window space
    Vec3 flatColor;           ///< flat shading: the face's one lighting evaluation
};

/// Window-space facing of a triangle from its clip coordinates, valid even when it crosses the
/// near plane: the sign of det[x y w] of the three vertices equals the sign of the window-space
/// area of every piece clipping leaves. > 0: counter-clockwise (front), < 0: back, 0: degenerate.
double homogeneousOrientation(const Vec4& a, const Vec4& b, const Vec4& c);

/// Whether a triangle with this orientation is drawn under `mode`.
bool survivesCulling(double orientation, CullMode mode);

/// The guard-band factors for a framebuffer: |x_ndc| <= gx keeps window x within
/// kGuardBandPixels of the viewport centre.
inline Vec2 guardBand(int width, int height) {
    return {2.0f * float(kGuardBandPixels) / float(width), 2.0f * float(kGuardBandPixels) / float(height)};
}

/// The fog coordinate |z_eye| of a sample from its window depth d (glDepthRange(0, 1)): the
/// projection P maps eye z to z_ndc = 2 d - 1 = (P22 z + P23) / (P32 z + P33), solved for z in
/// double (perspective and orthographic alike). This is Mesa's default fog coordinate, |z_eye|
/// per vertex interpolated to the fragment (fog.h), evaluated at the fragment's own point.
struct FogCoordinate {
    double p22 = -1, p23 = 0, p32 = 0, p33 = 1;
    explicit FogCoordinate(const Mat4& projection)
        : p22(projection(2, 2)), p23(projection(2, 3)), p32(projection(3, 2)), p33(projection(3, 3)) {}
    float operator()(float windowDepth) const {
        const double zn = 2.0 * double(windowDepth) - 1.0;
        return float(std::abs((p23 - zn * p33) / (zn * p32 - p22)));
    }
};

/// The eye distance AOV of a world-space point: |p - eye|, or -z_eye for orthographic views.
inline float eyeDistance(const DrawContext& d, const Vec3& p) {
    return d.orthographic ? dot(d.eye - p, d.viewAxis) : length(p - d.eye);
}


// ---- stage 3: clipping ------------------------------------------------------------------------

/// Outcode bits of a clip-space point: one per plane it is outside of.
enum ClipPlaneBit : unsigned {
    kClipNear = 1, kClipFar = 2, kClipLeft = 4, kClipRight = 8, kClipBottom = 16, kClipTop = 32,
};

struct ClipPolygon {
    std::array<ClipVertex, kMaxClipVertices> v;
    int count = 0;
};

/// The outcode against the exact view volume -w <= x, y, z <= w.
unsigned outcode(const Vec4& p);
/// The outcode against near, far and the guard-band side planes |x| <= gx w, |y| <= gy w.
unsigned guardBandOutcode(const Vec4& p, float gx, float gy);

/// Sutherland-Hodgman: clips the triangle against the planes in `planes` (ClipPlaneBit mask;
/// the side planes at the guard band gx, gy, use 1, 1 for the exact view volume). Attributes are
/// interpolated linearly in clip space. Returns the polygon (count 0 if nothing is left).
ClipPolygon clipTriangle(const ClipTriangle& tri, int varyingCount, unsigned planes, float gx = 1, float gy = 1);

/// Liang-Barsky in clip space against the exact view volume: clips a segment, returns false if
/// nothing is left; t0, t1 are the parameters of the kept part on the original segment.
bool clipLine(const Vec4& a, const Vec4& b, float& t0, float& t1);

// ---- stage 4: divide + viewport -----------------------------------------------------------------

struct WindowVertex {
    float x = 0, y = 0, z = 0;  ///< window coordinates, z in [0, 1]
    float invW = 1;             ///< 1 / w_clip, for perspective-correct interpolation
    std::array<float, kMaxVaryings> v{};
};

/// Perspective divide then the viewport transform `viewportMatrix` (prism::viewport).
WindowVertex toWindow(const ClipVertex& c, const Mat4& viewportMatrix, int varyingCount);

/// toWindow without varyings (assembly's unclipped triangles carry theirs separately); inline,
/// the body toWindow uses.
inline WindowVertex toWindowPosition(const Vec4& clip, const Mat4& viewportMatrix) {
    // NDC = clip.xyz / clip.w; window = viewport * (NDC, 1) (x, y in pixels, z in [0, 1]).
    const float invW = 1.0f / clip.w;
    const Vec3 ndc = clip.xyz() * invW;
    const Vec3 win = transformPoint(viewportMatrix, ndc);
    WindowVertex w;
    w.x = win.x;
    w.y = win.y;
    w.z = std::clamp(win.z, 0.0f, 1.0f);  // glDepthRange clamps; clipping leaves only rounding
    w.invW = invW;
    return w;
}

// ---- stage 5: triangle setup ----------------------------------------------------------------

/// A screen triangle ready to rasterize. Edge function i (opposite vertex i) at fixed-point
/// sample position (X, Y) is E_i = a_i X + b_i Y + c_i; the sample is inside iff all E_i >= 0
/// (c_i includes the fill-rule bias of -1 for edges that are neither top nor left).
/// E_i / area2 is vertex i's screen-space barycentric coordinate.
struct TriangleSetup {
    std::array<std::int64_t, 3> c;
    std::array<std::int32_t, 3> a, b;
    int minX = 0, minY = 0, maxX = -1, maxY = -1;  ///< inclusive pixel bounds, inside the viewport
    float invArea2 = 0;                            ///< 1 / (twice the area in fixed-point units^2)
    /// The depth plane z(x, y) = zRef + dzdx (x - xRef) + dzdy (y - yRef) in pixels, from the
    /// unsnapped window positions (snapping moves vertices by up to 1/512 px, which would tilt
    /// the plane of a guard-band-sized triangle by more than a depth buffer's resolution).
    float xRef = 0, yRef = 0, zRef = 0, dzdx = 0, dzdy = 0;
    std::array<float, 3> invW;                     ///< 1 / w of each vertex
    std::uint32_t varyingOffset = 0;               ///< into the chunk's varying store: 3 x count
    std::uint32_t triangle = 0;                    ///< the mesh triangle it came from
    bool backFacing = false;
    Rgba8 flatColor = 0;
};

/// The window depth plane of a triangle (windowDepthPlane, below), computed from its clip
/// coordinates on first use: setup asks for it only for the triangles it keeps, and the fan
/// pieces of a clipped triangle share one. The vertices must outlive it.
class LazyDepthPlane {
public:
    LazyDepthPlane(const Vec4& p0, const Vec4& p1, const Vec4& p2, double det, int width, int height)
        : p_{&p0, &p1, &p2}, det_(det), width_(width), height_(height) {}
    const std::array<double, 3>& get();

private:
    const Vec4* p_[3];
    double det_;
    int width_, height_;
    bool ready_ = false;
    std::array<double, 3> plane_{};
};

/// Snaps to kSubpixelBits fixed point and builds the edge functions. Returns nothing for a
/// triangle with zero snapped area, with a snapped winding that contradicts `backFacing` (a
/// sliver flipped by snapping) or with no pixel inside the viewport. Vertices are reordered to
/// counter-clockwise; `order` receives the permutation (order[k] = input index of vertex k).
/// `depthPlane`, when given, gives the window depth plane z = p[0] x + p[1] y + p[2] of the
/// unclipped triangle (windowDepthPlane); otherwise the plane comes from the three vertices.
/// `noCentreSample`, when given (one sample per pixel, at its centre), also rejects a triangle
/// that provably covers no pixel centre: none lies inside its snapped bounds, or each of the few
/// (at most 4) that do fails an edge function. It is set to true for that reason only (the
/// triangle was set up; it would draw nothing).
std::optional<TriangleSetup> setupTriangle(const WindowVertex& v0, const WindowVertex& v1, const WindowVertex& v2,
                                           bool backFacing, int width, int height,
                                           std::array<int, 3>* order = nullptr,
                                           LazyDepthPlane* depthPlane = nullptr, bool* noCentreSample = nullptr);

/// setupTriangle writing into `out`, for assembly to build its records in place: true when it
/// keeps the triangle, with every field but triangle, varyingOffset and flatColor (left as they
/// are) set as setupTriangle sets them; false (out's contents unspecified) when it drops it.
bool setupTriangleInPlace(TriangleSetup& out, const WindowVertex& v0, const WindowVertex& v1,
                          const WindowVertex& v2, bool backFacing, int width, int height,
                          std::array<int, 3>* order = nullptr, LazyDepthPlane* depthPlane = nullptr,
                          bool* noCentreSample = nullptr);

/// The window-space depth plane z_w = p[0] x_w + p[1] y_w + p[2] of a triangle, from its clip
/// coordinates: solving z = a x + b y + c w at the three vertices gives z_ndc = a x_ndc + b y_ndc
/// + c, which holds for every piece clipping cuts from it. Computed in double from the original
/// vertices, it avoids the float rounding of clipped vertices far out in the guard band (an ulp
/// is 1/1024 px at x = 8192), which would tilt the plane. `det` = homogeneousOrientation != 0.
std::array<double, 3> windowDepthPlane(const Vec4& p0, const Vec4& p1, const Vec4& p2, double det, int width,
                                       int height);

/// Whether the edge from (ax, ay) to (bx, by) (fixed point, counter-clockwise triangle, y up) is a
/// top or left edge under the fill rule.
inline bool isTopLeftEdge(std::int64_t ax, std::int64_t ay, std::int64_t bx, std::int64_t by) {
    const std::int64_t a = ay - by, b = bx - ax;
    return a > 0 || (a == 0 && b < 0);
}

/// How a line is drawn, beyond its colour and width.
struct LineStyle {
    /// false: Bresenham, `width` pixels replicated along the minor axis (OpenGL's aliased wide
    /// lines). true: coverage from the pixel centre's distance to the segment, blended over the
    /// framebuffer (see drawLinesInTile).
    bool antialiased = false;
    bool depthWrite = true;  ///< aliased: always; anti-aliased: where the coverage is >= 1/2
    /// Subtracted from the line's window depth before the depth test, so an overlay drawn on top
    /// of its own curve is not hidden by the curve's depth (kOverlayDepthBias).
    float depthBias = 0;
    /// A point marker at the segment's first end: a width x width square (aliased) or a disc of
    /// diameter width (anti-aliased).
    bool marker = false;
    /// Anti-aliased: the polyline the segment belongs to (> 0). Consecutive segments of one
    /// stroke take the maximum coverage per pixel, so joints are not blended twice.
    std::uint32_t stroke = 0;
};

/// A screen line segment ready to rasterize with Bresenham or, anti-aliased, by distance
/// (lines.cpp).
struct LineSetup {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< end pixels, inside the viewport
    float z0 = 0, z1 = 0;                ///< window depth at the ends
    Vec3 color0, color1;                 ///< colour at the ends (interpolated along the line)
    int width = 1;
    float d0 = 0, d1 = 0;                ///< eye distance at the ends (distance AOV)
    int minX = 0, minY = 0, maxX = -1, maxY = -1;
    // Drawing state (LineStyle), and for anti-aliased lines the exact window positions of the
    // (clipped) ends and half the width, in pixels.
    bool antialiased = false, depthWrite = true;
    float depthBias = 0;
    std::uint32_t stroke = 0;
    float fx0 = 0, fy0 = 0, fx1 = 0, fy1 = 0, halfWidth = 0.5f;
};

/// Clips a 3D segment in clip space, maps it to the window and rounds its ends to pixels
/// (anti-aliased lines keep them exact).
std::optional<LineSetup> setupLine(const Vec4& a, const Vec4& b, const Vec3& colorA, const Vec3& colorB,
                                   float distA, float distB, float width, const Mat4& viewportMatrix,
                                   int fbWidth, int fbHeight, const LineStyle& style = {});

/// The anti-aliased line profile: the overlap of the line's cross-section [-halfWidth, halfWidth]
/// with a one-pixel box centred at the pixel centre's distance `d` from the line. For a line at
/// least one pixel wide it is 1 up to halfWidth - 1/2 and falls linearly to 0 at halfWidth + 1/2;
/// summed across a long straight line it gives the width.
inline float lineCoverage(float d, float halfWidth) {
    const float hi = d + 0.5f < halfWidth ? d + 0.5f : halfWidth;
    const float lo = d - 0.5f > -halfWidth ? d - 0.5f : -halfWidth;
    return hi > lo ? (hi - lo < 1.0f ? hi - lo : 1.0f) : 0.0f;
}

/// The window-depth bias of overlay strokes (control polygons, constructions, markers): about
/// 40 steps of a 24-bit depth buffer, a few thousandths of a unit at typical viewing distances.
constexpr float kOverlayDepthBias = 1.0f / (1 << 18);

/// A polyline to draw (world space) with its style: what Scene::polylines and the expansion of a
/// SceneCurve become before line setup.
struct Stroke {
    std::vector<Vec3> points;
    Vec3 color{1, 1, 1};
    float width = 1;
    LineStyle style;  ///< with style.marker every point is drawn as a marker
};

/// What a curve draws, in this order: its control polygon (dimmed towards `background`, thinner)
/// when asked for or when a construction is shown; the curve, flattened adaptively to
/// c.tolerancePx with the frame's projection (viewProjection and a width x height viewport);
/// the control points' markers; then the construction at c.constructionU (de Casteljau for Bezier and rational
/// curves, de Boor for B-splines), one colour per level with markers at its points, and the
/// point C(u). Overlays carry kOverlayDepthBias and do not write depth. Throws prism::Error for
/// an invalid curve (knots, weights, too few points).
std::vector<Stroke> curveStrokes(const SceneCurve& c, const Mat4& viewProjection, int width, int height,
                                 const Vec3& background);

/// The colour of construction level r >= 1 (cycled through a palette); level 0, the control
/// polygon, is the curve's colour dimmed, and the point C(u) has constructionLevelColor(0).
Vec3 constructionLevelColor(int level);

// ---- stage 6: binning -------------------------------------------------------------------------

/// A bin entry: a primitive index in its chunk, with kLineBit set for lines.
constexpr std::uint32_t kLineBit = 0x80000000u;

/// The primitives of one chunk, sorted by tile (compressed rows: tile t's entries are
/// entries[start[t] .. start[t + 1]) in submission order).
struct TileBins {
    std::vector<std::uint32_t> start;
    std::vector<std::uint32_t> entries;
    /// binChunk's scratch (the (tile, entry) hits and the fill cursors), kept with the chunk so
    /// that a repeated frame allocates nothing.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> hits;
    std::vector<std::uint32_t> fill;
};

struct TileGrid {
    int width = 0, height = 0;     ///< framebuffer size in pixels
    int tilesX = 0, tilesY = 0;
    int count() const { return tilesX * tilesY; }
    static TileGrid of(int width, int height) {
        return {width, height, (width + kTileSize - 1) / kTileSize, (height + kTileSize - 1) / kTileSize};
    }
};

/// One chunk of set-up primitives from one draw, in submission order.
struct SetupChunk {
    const DrawContext* draw = nullptr;
    const VertexBuffer* vertices = nullptr;
    std::vector<TriangleSetup> triangles;
    std::vector<float> varyings;
    std::vector<LineSetup> lines;
    std::vector<std::uint32_t> order;  ///< submission order: indices with kLineBit for lines
    TileBins bins;
    RasterStats stats;  ///< this chunk's share, summed in chunk order
    /// 0: every triangle of the range is drawn; a draw with both Blend and other triangles is
    /// assembled twice, its opaque-phase chunks drawing only the others (1), its blend-phase
    /// chunks only the Blend ones (2) (renderer.cpp).
    std::uint8_t phase = 0;
    /// Empties the chunk for another range, keeping its storage (the renderer reuses chunks
    /// from batch to batch).
    void reset() {
        draw = nullptr;
        vertices = nullptr;
        triangles.clear();
        varyings.clear();
        lines.clear();
        order.clear();
        bins.start.clear();
        bins.entries.clear();
        stats = {};
        phase = 0;
    }
    /// Its set-up primitives: triangles and line segments.
    std::size_t primitives() const { return triangles.size() + lines.size(); }
};

/// Stages 2 to 5 for triangles [begin, end) of the chunk's draw: fetch, trivially reject, cull,
/// gather varyings, light flat faces, clip, divide + viewport and set up (or, in wireframe mode,
/// set up the three edges as lines). Appends to chunk.triangles / lines / order / varyings.
/// With draw.simdAssembly, the triangles go 8 at a time through a vector pre-pass (4 lanes,
/// the same operations in the same order as the scalar code, or exact integer ones): the ones
/// it proves outside, culled, of zero or flipped snapped area, off the viewport or covering no
/// pixel centre are counted and dropped there; the unclipped ones it keeps are set up from the
/// lanes' values (the same records as setupTriangle's); the rest (clipped, non-finite, a
/// vertex at the eye, a few candidate centres in large bounds) take the scalar path, which
/// decides for them as without the pre-pass.
void assembleChunk(SetupChunk& chunk, std::size_t begin, std::size_t end, const Mat4& viewportMatrix,
                   int width, int height);

/// Whether this CPU runs assembly's vector pre-pass (AVX2).
bool simdAssemblyAvailable();

/// Bins every primitive of the chunk to the tiles its bounds overlap, rejecting tiles that a
/// triangle's edge functions prove empty.
void binChunk(SetupChunk& chunk, const TileGrid& grid);

/// True if some sample of the pixel rectangle [x0, x1) x [y0, y1) may be inside the triangle
/// (conservative: used for tile and block trivial reject).
inline bool rectMayOverlap(const TriangleSetup& t, int x0, int y0, int x1, int y1) {
    const std::int64_t X0 = std::int64_t(x0) << kSubpixelBits, X1 = std::int64_t(x1) << kSubpixelBits;
    const std::int64_t Y0 = std::int64_t(y0) << kSubpixelBits, Y1 = std::int64_t(y1) << kSubpixelBits;
    for (int k = 0; k < 3; ++k) {
        // The rectangle's corner where E_k is largest.
        const std::int64_t a = t.a[std::size_t(k)], b = t.b[std::size_t(k)];
        const std::int64_t e = a * (a > 0 ? X1 : X0) + b * (b > 0 ? Y1 : Y0) + t.c[std::size_t(k)];
        if (e < 0) return false;
    }
    return true;
}

/// True if every point of the pixel rectangle is inside the triangle (trivial accept).
inline bool rectFullyInside(const TriangleSetup& t, int x0, int y0, int x1, int y1) {
    const std::int64_t X0 = std::int64_t(x0) << kSubpixelBits, X1 = std::int64_t(x1) << kSubpixelBits;
    const std::int64_t Y0 = std::int64_t(y0) << kSubpixelBits, Y1 = std::int64_t(y1) << kSubpixelBits;
    for (int k = 0; k < 3; ++k) {
        // The rectangle's corner where E_k is smallest.
        const std::int64_t a = t.a[std::size_t(k)], b = t.b[std::size_t(k)];
        const std::int64_t e = a * (a > 0 ? X0 : X1) + b * (b > 0 ? Y0 : Y1) + t.c[std::size_t(k)];
        if (e < 0) return false;
    }
    return true;
}


// ---- stage 7: Bresenham -----------------------------------------------------------------------

/// Bresenham's integer line from (x0, y0) to (x1, y1), both ends included, every octant and
/// direction. Along the major axis each step moves one pixel; the minor coordinate is the one
/// nearest the ideal line, ties going to the smaller coordinate, so a segment and its reverse
/// give the same pixels. The state can start at any step (for tiles) without walking from 0.
class Bresenham {
public:
    Bresenham(int x0, int y0, int x1, int y1);
    int steps() const { return n_; }  ///< number of pixels - 1
    bool xMajor() const { return xMajor_; }
    /// Positions the walk at step i in [0, steps()].
    void seek(int i);
    /// Advances one step.
    void next();
    int x() const { return xMajor_ ? major_ : minor_; }
    int y() const { return xMajor_ ? minor_ : major_; }
    int step() const { return i_; }
    /// The decision variable 2 (i dMinor - k n): twice the distance from the pixel to the ideal
    /// line, scaled by n (prism explain line prints it).
    std::int64_t error() const { return err_; }
    std::int64_t minorExtent() const { return dMinor_; }
    /// The rule next() steps the minor coordinate by: e >= n when it falls (sMinor < 0, so that
    /// a tie goes to the smaller coordinate), e > n when it rises.
    bool stepsOnTie() const { return roundUp_; }
    /// All pixels of the line, for tests and simple callers.
    template <typename F>
    void forEach(F&& plot) {
        seek(0);
        for (;;) {
            plot(x(), y());
            if (i_ == n_) break;
            next();
        }
    }

private:
    bool xMajor_ = true;
    int major0_ = 0, minor0_ = 0;  ///< start pixel
    int sMajor_ = 1, sMinor_ = 1;  ///< directions
    std::int64_t dMinor_ = 0;      ///< |minor extent|
    int n_ = 0;                    ///< |major extent|
    bool roundUp_ = false;         ///< ties step away from the start (sMinor < 0)
    int i_ = 0, major_ = 0, minor_ = 0;
    std::int64_t err_ = 0;         ///< 2 (i dMinor - k n), in (-n, n]
};

// ---- stage 8: fragments -------------------------------------------------------------------------

/// What the fragment stage knows about one pixel of one primitive (perspective-correct).
struct Fragment {
    int x = 0, y = 0;
    /// color: Gouraud's interpolated lit colour, flat's face colour (textured draws only), or
    /// Phong's interpolated vertex colour.
    Vec3 position, normal, color;
    Vec2 uv;
    /// Screen-space derivatives of uv over the pixel's 2x2 quad (quadUvDerivatives), one value
    /// for the four pixels of a quad, as GL's implicit derivatives; for mip selection.
    Vec2 duvdx, duvdy;
    bool backFacing = false;
};

/// The colour of a fragment for the draw's shading mode: Gouraud's interpolated colour, flat's
/// face colour or Phong's blinnPhong (with shadow maps: each light's visibility at f.position
/// given to blinnPhong under Phong, shadowedVertexColor under Gouraud and flat), then, when the
/// material has a texture, the texture environment applied to that lit colour (GL: texturing
/// follows lighting):
/// applyTextureToLitColor(lit, sample(map, uv, duvdx, duvdy), map.env, map.envColor).
Vec3 shadeFragment(const DrawContext& draw, const Material& material, const Fragment& f);
/// shadeFragment's colour with the fragment's alpha (fragmentAlpha: the material's opacity,
/// through the texture environment with the texel's alpha), for Mask and Blend materials.
Vec4 shadeFragmentRgba(const DrawContext& draw, const Material& material, const Fragment& f);

/// The 2x2 pixel quad a pixel belongs to: quads start at even window x and y. The derivatives
/// of a varying are differences across the quad, one pair per quad (as llvmpipe's implicit
/// derivatives): d/dx along the quad's row kQuadRowY (0 or 1), d/dy along its left column.
/// kQuadRowY = 1 is the quad's upper row in GL window coordinates (y up), which is llvmpipe's
/// "top" row since gallium rasterizes with y down.
constexpr int kQuadRowY = 1;
inline int quadOriginX(int x) { return x & ~1; }
inline int quadOriginY(int y) { return y & ~1; }

// ---- multisampling ----------------------------------------------------------------------------

/// Sample offsets inside the pixel in fixed point (0 .. kSubpixelOne), for 1, 2, 4 (rotated grid)
/// or 8 samples. Throws prism::Error for other counts.
std::span<const std::array<int, 2>> samplePattern(int samples);

}  // namespace prism::raster
