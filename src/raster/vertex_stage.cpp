// Stage 1, the vertex stage: model-view-projection to clip space, normals by the normal matrix
// (renormalized, as GL_NORMALIZE), and per-vertex lighting for Gouraud shading.
//
// Lighting runs in world space. OpenGL lights in eye space, but the view matrix is rigid (a
// rotation and a translation), which preserves dot products and distances, so every term of
// the lighting equation is the same in both spaces.
#include <algorithm>
#include <string>

#include "prism/raster/pipeline.h"
#include "prism/util/error.h"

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
    if (d.shade == ShadeMode::Gouraud || (d.shade == ShadeMode::Phong && d.hasColors) ||
        (d.shade == ShadeMode::Flat && d.textured))
        L.color = take(3);
    if (d.shade == ShadeMode::Phong || settings.wantNormal) L.normal = take(3);
    if (d.shade == ShadeMode::Phong || wantDistance) L.position = take(3);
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

VertexBuffer runVertexStage(const DrawContext& draw, ThreadPool& pool) {
    const Mesh& mesh = *draw.mesh;
    const std::size_t nv = mesh.positions.size();
    VertexBuffer vb;
    vb.cx.resize(nv);
    vb.cy.resize(nv);
    vb.cz.resize(nv);
    vb.cw.resize(nv);
    vb.worldPosition.resize(nv);
    vb.clipCodes.resize(nv);
    if (draw.hasNormals) vb.worldNormal.resize(nv);

    // Transform: clip = MVP p, world = M p, normal = normalize(N n).
    const Mat4& mvp = draw.modelViewProjection;
    const int blocks = int((nv + kVertexBlock - 1) / kVertexBlock);
    pool.parallelFor(blocks, [&](int block, int) {
        const std::size_t begin = std::size_t(block) * kVertexBlock, end = std::min(nv, begin + kVertexBlock);
        for (std::size_t i = begin; i < end; ++i) {
            const Vec3& p = mesh.positions[i];
            const Vec4 c = mvp * Vec4(p, 1.0f);
            vb.cx[i] = c.x;
            vb.cy[i] = c.y;
            vb.cz[i] = c.z;
            vb.cw[i] = c.w;
            vb.clipCodes[i] = std::uint16_t(outcode(c) | (guardBandOutcode(c, draw.guardBandX, draw.guardBandY)
                                                           << VertexBuffer::kGuardBandShift));
            vb.worldPosition[i] = transformPoint(draw.model, p);
            if (draw.hasNormals) {
                const Vec3 n = draw.normalMatrix * mesh.normals[i];
                const float len = length(n);
                vb.worldNormal[i] = len > 0.0f ? n / len : Vec3(0, 0, 0);
            }
        }
    });
    if (draw.shade != ShadeMode::Gouraud) return vb;

    // Gouraud: light per vertex (or per triangle corner when a vertex has no single normal or
    // material). Colours are clamped here, before interpolation, as in OpenGL.
    vb.perCorner = !draw.hasNormals || !draw.uniformMaterial;
    const std::size_t n = vb.perCorner ? 3 * mesh.triangleCount() : nv;
    vb.litFront.resize(n);
    if (draw.twoSided) vb.litBack.resize(n);
    const int lightBlocks = int((n + kVertexBlock - 1) / kVertexBlock);
    pool.parallelFor(lightBlocks, [&](int block, int) {
        const std::size_t begin = std::size_t(block) * kVertexBlock, end = std::min(n, begin + kVertexBlock);
        for (std::size_t k = begin; k < end; ++k) {
            const std::size_t vi = vb.perCorner ? mesh.indices[k] : k;
            const Material& mat = vb.perCorner ? draw.materialOf(k / 3) : *draw.material;
            const Vec3 nrm = draw.hasNormals ? vb.worldNormal[vi] : faceNormal(draw, k / 3);
            const SurfaceColors sc = surfaceColors(mat, draw.hasColors ? &mesh.colors[vi] : nullptr);
            vb.litFront[k] = blinnPhong(vb.worldPosition[vi], nrm, draw.eye, sc, draw.lights, *draw.lightModel);
            if (draw.twoSided)
                vb.litBack[k] = blinnPhong(vb.worldPosition[vi], -nrm, draw.eye, sc, draw.lights, *draw.lightModel);
        }
    });
    return vb;
}

}  // namespace prism::raster
