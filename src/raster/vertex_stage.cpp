// Stage 1, the vertex stage: model-view-projection to clip space, normals by the normal matrix
// (renormalized, as GL_NORMALIZE), and per-vertex lighting for Gouraud shading.
//
// Lighting runs in world space. OpenGL lights in eye space, but the view matrix is rigid (a
// rotation and a translation), which preserves dot products and distances, so every term of
// the lighting equation is the same in both spaces.
#include <algorithm>
#include <cstring>
#include <string>

#include "prism/raster/pipeline.h"
#include "prism/util/error.h"

// The 8-lane path (AVX2, chosen at run time) unless every SIMD path is compiled out.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(PRISM_NO_SIMD)
#define PRISM_VERTEX_AVX2 1
#include "lanes8.h"
#endif

namespace prism::raster {

namespace {
/// Vertices per parallel work item.
constexpr int kVertexBlock = 4096;
}  // namespace

DrawContext makeDrawContext(const Scene& scene, const MeshInstance& instance, const RenderSettings& settings,
                            const Mat4& viewProjection, bool wantDistance, ThreadPool* pool) {
    DrawContext d;
    const Mesh& mesh = *instance.mesh;
    d.mesh = &mesh;
    d.model = instance.model;
    d.normalMatrix = normalMatrix(instance.model);
    d.modelViewProjection = viewProjection * instance.model;
    d.hasNormals = !mesh.normals.empty();
    d.hasColors = !mesh.colors.empty();
    d.hasUvs = !mesh.uvs.empty();
    d.samples = settings.samples;
    d.simdAssembly = settings.simd && simdAssemblyAvailable();
    if (d.hasNormals && mesh.normals.size() != mesh.positions.size())
        throw Error("mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                    std::to_string(mesh.positions.size()) + " positions");
    if (d.hasColors && mesh.colors.size() != mesh.positions.size())
        throw Error("mesh has " + std::to_string(mesh.colors.size()) + " colours for " +
                    std::to_string(mesh.positions.size()) + " positions");
    if (d.hasUvs && mesh.uvs.size() != mesh.positions.size())
        throw Error("mesh has " + std::to_string(mesh.uvs.size()) + " texture coordinates for " +
                    std::to_string(mesh.positions.size()) + " positions");
    // Every index names a vertex: blocks of indices checked in parallel, the first bad one reported.
    const std::size_t ni = mesh.indices.size(), nvert = mesh.positions.size();
    constexpr std::size_t kIndexBlock = std::size_t(1) << 16;
    const int indexBlocks = int((ni + kIndexBlock - 1) / kIndexBlock);
    std::vector<std::size_t> firstBad(std::size_t(indexBlocks), ni);
    auto checkBlock = [&](int b, int) {
        const std::size_t begin = std::size_t(b) * kIndexBlock, end = std::min(ni, begin + kIndexBlock);
        for (std::size_t k = begin; k < end; ++k)
            if (mesh.indices[k] >= nvert) {
                firstBad[std::size_t(b)] = k;
                return;
            }
    };
    if (pool && indexBlocks > 1) pool->parallelFor(indexBlocks, checkBlock);
    else for (int b = 0; b < indexBlocks; ++b) checkBlock(b, 0);
    for (std::size_t k : firstBad)
        if (k < ni)
            throw Error("mesh index " + std::to_string(mesh.indices[k]) + " out of range (" + std::to_string(nvert) +
                        " vertices)");

    // Materials: the mesh's own (via materialIds) when it has any, else the instance's. A
    // per-triangle array only when they differ.
    const std::size_t nt = mesh.triangleCount();
    if (!mesh.materials.empty()) {
        d.triangleMaterial.resize(nt);
        for (std::size_t t = 0; t < nt; ++t) {
            const int id = mesh.materialIds.empty() ? 0 : mesh.materialIds[t];
            if (id < 0 || std::size_t(id) >= mesh.materials.size())
                throw Error("triangle " + std::to_string(t) + " uses material " + std::to_string(id) + " of " +
                            std::to_string(mesh.materials.size()));
            d.triangleMaterial[t] = &mesh.materials[std::size_t(id)];
        }
        d.material = nt ? d.triangleMaterial.front() : &mesh.materials.front();
        d.uniformMaterial = std::all_of(d.triangleMaterial.begin(), d.triangleMaterial.end(),
                                        [&](const Material* m) { return m == d.material; });
        if (d.uniformMaterial) d.triangleMaterial = {};
    } else {
        if (instance.material < 0 || std::size_t(instance.material) >= scene.materials.size())
            throw Error("mesh instance uses material " + std::to_string(instance.material) + " but the scene has " +
                        std::to_string(scene.materials.size()));
        d.material = &scene.materials[std::size_t(instance.material)];
        d.uniformMaterial = true;
    }

    d.shade = instance.shade.value_or(settings.shade);
    d.cull = settings.cull;
    d.wireframe = settings.wireframe;
    d.twoSided = scene.lightModel.twoSided;
    // Double-sided materials (glTF doubleSided): not culled, lit on both sides.
    if (d.uniformMaterial) {
        if (d.material->doubleSided) {
            d.cull = CullMode::None;
            d.twoSided = true;
        }
    } else {
        const bool anyDouble = std::any_of(d.triangleMaterial.begin(), d.triangleMaterial.end(),
                                           [](const Material* m) { return m->doubleSided; });
        const bool allDouble = std::all_of(d.triangleMaterial.begin(), d.triangleMaterial.end(),
                                           [](const Material* m) { return m->doubleSided; });
        if (allDouble) {
            d.cull = CullMode::None;
            d.twoSided = true;
        } else if (anyDouble) {
            d.mixedSides = true;
        }
    }
    d.eye = scene.camera.eye;
    d.orthographic = scene.camera.orthographic();
    d.viewAxis = normalize(scene.camera.eye - scene.camera.target);
    d.lights = scene.lights;
    d.lightModel = &scene.lightModel;
    d.textures = scene.textures;
    const std::span<const Material* const> used =
        !d.triangleMaterial.empty() ? std::span<const Material* const>(d.triangleMaterial)
                                    : std::span<const Material* const>(&d.material, nt ? 1 : 0);
    for (const Material* m : used) {
        if (m->texture < 0) continue;
        if (std::size_t(m->texture) >= scene.textures.size())
            throw Error("a material uses texture " + std::to_string(m->texture) + " but the scene has " +
                        std::to_string(scene.textures.size()));
        d.textured = true;
    }
    const Vec2 gb = guardBand(settings.width, settings.height);
    d.guardBandX = gb.x;
    d.guardBandY = gb.y;

    // The varyings this draw carries through clipping to the fragments.
    VaryingLayout& L = d.layout;
    auto take = [&](int n) { const int o = L.count; L.count += n; return o; };
    // Shadow maps are read per fragment at its world position, in every shading mode.
    d.shadowed = settings.shadows && !scene.lights.empty();
    if (d.shade == ShadeMode::Gouraud || (d.shade == ShadeMode::Phong && d.hasColors) ||
        (d.shade == ShadeMode::Flat && (d.textured || d.shadowed)))
        L.color = take(3);
    if (d.shade == ShadeMode::Phong || settings.wantNormal) L.normal = take(3);
    if (d.shade == ShadeMode::Phong || wantDistance || d.shadowed) L.position = take(3);
    if (d.hasUvs) L.uv = take(2);
    PRISM_CHECK(L.count <= kMaxVaryings);
    return d;
}

Vec3 faceNormal(const DrawContext& draw, std::size_t t) {
    const Mesh& mesh = *draw.mesh;
    const Vec3& p0 = mesh.positions[mesh.indices[3 * t]];
    const Vec3& p1 = mesh.positions[mesh.indices[3 * t + 1]];
    const Vec3& p2 = mesh.positions[mesh.indices[3 * t + 2]];
    const Vec3 n = draw.normalMatrix * cross(p1 - p0, p2 - p0);
    const float len = length(n);
    return len > 0.0f ? n / len : Vec3(0, 0, 1);
}

namespace {

/// What one run of the stage computes and keeps, decided once per draw.
struct VertexPlan {
    bool keepPosition = false;  ///< vb.worldPosition is stored (read after the stage)
    bool keepNormal = false;    ///< vb.worldNormal is stored (read after the stage)
    bool lightVertices = false; ///< Gouraud lit per vertex, in the same pass as the transform
};

/// The whole stage for vertex i, scalar: clip position and codes, world position and normal,
/// and (plan.lightVertices) the lit colours.
inline void vertexScalar(const DrawContext& draw, const VertexPlan& plan, VertexBuffer& vb, std::size_t i) {
    const Mesh& mesh = *draw.mesh;
    const std::size_t o = i - vb.base;  // the element of mesh vertex i in the window
    const Vec3& p = mesh.positions[i];
    const Vec4 c = draw.modelViewProjection * Vec4(p, 1.0f);
    vb.cx[o] = c.x;
    vb.cy[o] = c.y;
    vb.cz[o] = c.z;
    vb.cw[o] = c.w;
    vb.clipCodes[o] = std::uint16_t(outcode(c) | (guardBandOutcode(c, draw.guardBandX, draw.guardBandY)
                                                   << VertexBuffer::kGuardBandShift));
    const Vec3 wp = transformPoint(draw.model, p);
    if (plan.keepPosition) vb.worldPosition[o] = wp;
    Vec3 wn;
    if (draw.hasNormals) {
        const Vec3 n = draw.normalMatrix * mesh.normals[i];
        const float len = length(n);
        wn = len > 0.0f ? n / len : Vec3(0, 0, 0);
        if (plan.keepNormal) vb.worldNormal[o] = wn;
    }
    if (plan.lightVertices) {
        const SurfaceColors sc = surfaceColors(*draw.material, draw.hasColors ? &mesh.colors[i] : nullptr);
        vb.litFront[o] = blinnPhong(wp, wn, draw.eye, sc, draw.lights, *draw.lightModel);
        if (draw.lightsBackSides()) vb.litBack[o] = blinnPhong(wp, -wn, draw.eye, sc, draw.lights, *draw.lightModel);
    }
}

#ifdef PRISM_VERTEX_AVX2
/// vertexScalar for vertices [begin, end) (a multiple of 8 apart), 8 at a time in AVX2 lanes:
/// every lane runs vertexScalar's operations in its order (the products and sums of Mat4 * Vec4
/// and Mat3 * Vec3 left to right, sqrtps for sqrtss, the divides, the clip-code comparisons,
/// blinnPhongOf<Float8> for blinnPhong), so the bits are the same.
__attribute__((target("avx2"))) void vertices8(const DrawContext& draw, const VertexPlan& plan, VertexBuffer& vb,
                                               std::size_t begin, std::size_t end) {
    using V3 = TVec3<Float8>;
    const Mesh& mesh = *draw.mesh;
    // The matrix elements, broadcast once (the loop's products take them from memory).
    Float8 m[4][4], w[4][3], nm[3][3];
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) {
            m[c][r] = Float8(draw.modelViewProjection.c[c][r]);
            if (r < 3) w[c][r] = Float8(draw.model.c[c][r]);
            if (r < 3 && c < 3) nm[c][r] = Float8(draw.normalMatrix.c[c][r]);
        }
    const Float8 gx(draw.guardBandX), gy(draw.guardBandY), ngx(-draw.guardBandX), ngy(-draw.guardBandY);
    constexpr int g = VertexBuffer::kGuardBandShift;
    BasicSurfaceColors<Float8> sc;
    if (plan.lightVertices) sc = BasicSurfaceColors<Float8>::of(*draw.material);
    for (std::size_t i = begin; i < end; i += 8) {
        const std::size_t o = i - vb.base;  // the element of mesh vertex i in the window
        const V3 p = loadXyz8(&mesh.positions[i].x);
        // Clip coordinates: MVP (p, 1) = ((c0 x + c1 y) + c2 z) + c3, per row.
        auto row4 = [&](int r) {
            return ((m[0][r] * p.x + m[1][r] * p.y) + m[2][r] * p.z) + m[3][r];
        };
        const Float8 cx = row4(0), cy = row4(1), cz = row4(2), cw = row4(3);
        storeLanes(&vb.cx[o], cx);
        storeLanes(&vb.cy[o], cy);
        storeLanes(&vb.cz[o], cz);
        storeLanes(&vb.cw[o], cw);
        // outcode (the side planes at 1) and guardBandOutcode (at gx, gy; near and far the same).
        const Float8 ncw = -cw;
        const V8i near = laneBit(cz < ncw, kClipNear), far = laneBit(cz > cw, kClipFar);
        const V8i code = near | far | laneBit(cx < Float8(-1.0f) * cw, kClipLeft) |
                         laneBit(cx > Float8(1.0f) * cw, kClipRight) | laneBit(cy < Float8(-1.0f) * cw, kClipBottom) |
                         laneBit(cy > Float8(1.0f) * cw, kClipTop) |
                         ((near | far | laneBit(cx < ngx * cw, kClipLeft) | laneBit(cx > gx * cw, kClipRight) |
                           laneBit(cy < ngy * cw, kClipBottom) | laneBit(cy > gy * cw, kClipTop))
                          << g);
        using V8u16 = std::uint16_t __attribute__((vector_size(16)));
        const V8u16 code16 = __builtin_convertvector(code, V8u16);
        std::memcpy(&vb.clipCodes[o], &code16, sizeof code16);
        // World position: M (p, 1).
        auto row3 = [&](int r) {
            return ((w[0][r] * p.x + w[1][r] * p.y) + w[2][r] * p.z) + w[3][r];
        };
        const V3 wp{row3(0), row3(1), row3(2)};
        if (plan.keepPosition) storeXyz8(&vb.worldPosition[o].x, wp);
        V3 wn;
        if (draw.hasNormals) {
            const V3 n0 = loadXyz8(&mesh.normals[i].x);
            // N n = (c0 x + c1 y) + c2 z, per row.
            auto rowN = [&](int r) {
                return (nm[0][r] * n0.x + nm[1][r] * n0.y) + nm[2][r] * n0.z;
            };
            const V3 n{rowN(0), rowN(1), rowN(2)};
            const Float8 len = laneSqrt(dot(n, n));
            wn = detail::select3(len > Float8(0.0f), n / len, V3(Float8(0.0f)));
            if (plan.keepNormal) storeXyz8(&vb.worldNormal[o].x, wn);
        }
        if (plan.lightVertices) {
            if (draw.hasColors) sc.ambient = sc.diffuse = loadXyz8(&mesh.colors[i].x);
            storeXyz8(&vb.litFront[o].x, blinnPhongOf<Float8>(wp, wn, draw.eye, sc, draw.lights, *draw.lightModel));
            if (draw.lightsBackSides())
                storeXyz8(&vb.litBack[o].x, blinnPhongOf<Float8>(wp, -wn, draw.eye, sc, draw.lights, *draw.lightModel));
        }
    }
}
#endif

}  // namespace

VertexBuffer runVertexStage(const DrawContext& draw, ThreadPool& pool, const VertexWindow& window) {
    VertexBuffer vb;
    runVertexStage(draw, pool, window, vb);
    return vb;
}

void runVertexStage(const DrawContext& draw, ThreadPool& pool, const VertexWindow& window, VertexBuffer& vb) {
    const Mesh& mesh = *draw.mesh;
    const std::size_t v0 = std::min(window.vertexBegin, mesh.positions.size());
    const std::size_t v1 = std::max(v0, std::min(window.vertexEnd, mesh.positions.size()));
    const std::size_t t0 = std::min(window.triangleBegin, mesh.triangleCount());
    const std::size_t t1 = std::max(t0, std::min(window.triangleEnd, mesh.triangleCount()));
    const std::size_t nv = v1 - v0;
    const VaryingLayout& L = draw.layout;
    vb.base = std::uint32_t(v0);
    vb.cornerBase = 0;
    // Gouraud lights per vertex when every vertex has one normal and one material; otherwise
    // per triangle corner (mesh without normals -> face normals, or several materials).
    const bool gouraud = draw.shade == ShadeMode::Gouraud;
    vb.perCorner = gouraud && (!draw.hasNormals || !draw.uniformMaterial);
    // After the stage, assembly reads world positions for the position varying (Phong, distance
    // AOV), flat shading's face centroid and wireframe lines' eye distance, and world normals for
    // the normal varying (Phong, normal AOV). Per-corner lighting needs both during the stage.
    VertexPlan plan;
    plan.keepPosition = L.position >= 0 || draw.shade == ShadeMode::Flat || draw.wireframe;
    plan.keepNormal = draw.hasNormals && L.normal >= 0;
    plan.lightVertices = gouraud && !vb.perCorner;
    const bool positionsForCorners = vb.perCorner && !plan.keepPosition;
    const bool normalsForCorners = vb.perCorner && draw.hasNormals && !plan.keepNormal;
    plan.keepPosition = plan.keepPosition || vb.perCorner;
    plan.keepNormal = plan.keepNormal || (vb.perCorner && draw.hasNormals);

    // Sized without initialisation, keeping the storage of the buffer's last use (planes not
    // needed are emptied, their storage kept for the next frame).
    auto size = [](auto& plane, bool keep, std::size_t n) {
        if (keep) plane.resize(n);
        else plane.clear();
    };
    size(vb.cx, true, nv);
    size(vb.cy, true, nv);
    size(vb.cz, true, nv);
    size(vb.cw, true, nv);
    size(vb.clipCodes, true, nv);
    size(vb.worldPosition, plan.keepPosition, nv);
    size(vb.worldNormal, plan.keepNormal, nv);
    size(vb.litFront, plan.lightVertices, nv);
    size(vb.litBack, plan.lightVertices && draw.lightsBackSides(), nv);

    // Transform (clip = MVP p, world = M p, normal = normalize(N n)) and, per vertex, light.
#ifdef PRISM_VERTEX_AVX2
    const bool lanes = draw.simdAssembly;
#endif
    const int blocks = int((nv + kVertexBlock - 1) / kVertexBlock);
    pool.parallelFor(blocks, [&](int block, int) {
        const std::size_t begin = v0 + std::size_t(block) * kVertexBlock, end = std::min(v1, begin + kVertexBlock);
        std::size_t i = begin;
#ifdef PRISM_VERTEX_AVX2
        if (lanes) {
            const std::size_t end8 = begin + (end - begin) / 8 * 8;
            vertices8(draw, plan, vb, begin, end8);
            i = end8;
        }
#endif
        for (; i < end; ++i) vertexScalar(draw, plan, vb, i);
    });
    if (!vb.perCorner) return;

    // Gouraud per triangle corner (3 t + k). Colours are clamped here, before interpolation, as
    // in OpenGL. Only the window's triangles.
    vb.cornerBase = 3 * t0;
    const std::size_t n = 3 * (t1 - t0);
    vb.litFront.resize(n);
    if (draw.lightsBackSides()) vb.litBack.resize(n);
    const int lightBlocks = int((n + kVertexBlock - 1) / kVertexBlock);
    pool.parallelFor(lightBlocks, [&](int block, int) {
        const std::size_t begin = std::size_t(block) * kVertexBlock, end = std::min(n, begin + kVertexBlock);
        for (std::size_t j = begin; j < end; ++j) {
            const std::size_t k = vb.cornerBase + j;  // the corner of the mesh
            const std::size_t vi = mesh.indices[k], o = vi - v0;
            const Material& mat = draw.materialOf(k / 3);
            const Vec3 nrm = draw.hasNormals ? vb.worldNormal[o] : faceNormal(draw, k / 3);
            const SurfaceColors sc = surfaceColors(mat, draw.hasColors ? &mesh.colors[vi] : nullptr);
            vb.litFront[j] = blinnPhong(vb.worldPosition[o], nrm, draw.eye, sc, draw.lights, *draw.lightModel);
            if (draw.lightsBackSides())
                vb.litBack[j] = blinnPhong(vb.worldPosition[o], -nrm, draw.eye, sc, draw.lights, *draw.lightModel);
        }
    });
    // What only the corner lighting read goes now, before the tiles are drawn.
    if (positionsForCorners) vb.worldPosition.clear();
    if (normalsForCorners) vb.worldNormal.clear();
}

}  // namespace prism::raster
