// The ray caster: camera rays, nearest hit, blinnPhong shading, shadow rays, Whitted bounces.
#include "prism/raycast/raycaster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "prism/scene/primitive_ids.h"
#include "prism/shading/blend.h"
#include "prism/shading/fog.h"
#include "prism/shading/illumination.h"
#include "prism/shading/texcoords.h"
#include "prism/shading/texenv.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

namespace prism {

namespace {

constexpr int kTile = 16;             ///< tile edge in pixels: one parallelFor item per tile
constexpr int kMaxSamples = 256;      ///< samples per pixel are clamped to [1, this]
constexpr float kRelOffset = 1e-4f;   ///< secondary-ray offset, relative to the hit's magnitude
constexpr float kScaleOffset = 1e-7f; ///< ... plus this fraction of the scene's size (points at 0)
constexpr int kMaxLayers = 1024;      ///< Mask and Blend surfaces a primary ray passes, at most

float maxAbs(const Vec3& v) { return std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z))); }

/// A 32-bit integer hash (the "lowbias32" finalizer): good avalanche, cheap, deterministic.
std::uint32_t hash32(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}
float hashFloat(std::uint32_t h) { return float(h >> 8) * 0x1p-24f; }  // in [0, 1)

/// The rays through the neighbouring pixel positions (x + 1, y) and (x, y + 1) of a primary
/// ray: the pixel footprint, from which the texture's (s, t) derivatives are taken.
struct RayDifferential {
    Ray dx, dy;
};

struct Tracer {
    const SceneAccel& accel;
    const Scene& scene;
    const RenderSettings& settings;
    Vec3 cameraEye;
    float sceneScale;
    /// Some material is Mask or Blend: primary rays then walk on through what they let pass.
    bool layered = false;

    /// Moves p off the surface along the geometric normal, to the side `towards` points to.
    Vec3 offsetPoint(const Vec3& p, const Vec3& ng, const Vec3& towards) const {
        const float eps = kRelOffset * maxAbs(p) + kScaleOffset * sceneScale;
        return dot(ng, towards) >= 0.0f ? p + ng * eps : p - ng * eps;
    }

    /// The texture coordinates where `r` meets the tangent plane of the surface at the hit:
    /// the hit's own (s, t) extended linearly over the plane, as the rasterizer's plane
    /// equations extend them to a quad's neighbouring pixels.
    Vec2 uvOnTangentPlane(const Ray& r, const Ray& ray, const Hit& hit, const SurfacePoint& sp) const {
        const Vec3& n = sp.geometricNormal;
        const float denom = dot(r.dir, n);
        if (!(std::abs(denom) > 1e-12f)) return sp.uv;  // grazing: no usable footprint
        const Vec3 q = r.origin + r.dir * (dot(sp.point - r.origin, n) / denom);
        switch (hit.kind) {
        case HitKind::Triangle: {
            const MeshInstance& inst = scene.meshes[hit.instance];
            const Mesh& m = *inst.mesh;
            const std::uint32_t* tri = &m.indices[3 * std::size_t(hit.prim)];
            const Vec3 p0 = transformPoint(inst.model, m.positions[tri[0]]);
            const Vec3 e1 = transformPoint(inst.model, m.positions[tri[1]]) - p0;
            const Vec3 e2 = transformPoint(inst.model, m.positions[tri[2]]) - p0;
            const Vec3 e = q - p0;
            const float d11 = dot(e1, e1), d12 = dot(e1, e2), d22 = dot(e2, e2);
            const float det = d11 * d22 - d12 * d12;
            if (!(std::abs(det) > 0.0f)) return sp.uv;
            const float b1 = (d22 * dot(e, e1) - d12 * dot(e, e2)) / det;
            const float b2 = (d11 * dot(e, e2) - d12 * dot(e, e1)) / det;
            if (m.uvs.empty()) return {b1, b2};
            return m.uvs[tri[0]] * (1.0f - b1 - b2) + m.uvs[tri[1]] * b1 + m.uvs[tri[2]] * b2;
        }
        case HitKind::Sphere: {
            // The tangent-plane point projected back onto the sphere, then the sphere's own
            // mapping there (the seam is handled by the caller's seamAwareDelta).
            const Sphere& s = scene.spheres[hit.prim];
            const Vec3 radial = q - s.center;
            const float len = length(radial);
            if (!(len > 0.0f)) return sp.uv;
            Ray probe;
            probe.origin = s.center + radial * (2.0f * s.radius / len);
            probe.dir = -radial / len;
            const auto h = intersectSphere(probe, s.center, s.radius);
            return h ? h->uv : sp.uv;
        }
        case HitKind::Plane: {
            const Plane& p = scene.planes[hit.prim];
            const auto a = intersectPlane(r, p.point, p.normal), b = intersectPlane(ray, p.point, p.normal);
            if (!a || !b) return sp.uv;
            // The infinite plane's (s, t) are lengths; a square's span [0, 1] over its side.
            const float k = p.halfSize > 0 ? 0.5f / p.halfSize : 1.0f;
            return sp.uv + (a->uv - b->uv) * k;
        }
        case HitKind::None: break;
        }
        return sp.uv;
    }

    Vec3 shade(const Ray& ray, const Hit& hit, const Vec3& viewer, int depth,
               const RayDifferential* footprint = nullptr,
               std::vector<RayPixelTrace::ShadowRay>* shadowLog = nullptr) const {
        const SurfacePoint sp = accel.surface(ray, hit);
        SurfaceColors colors = SurfaceColors::of(*sp.material);
        if (sp.hasColor) colors.ambient = colors.diffuse = sp.color;  // GL_AMBIENT_AND_DIFFUSE
        // Two-sided lighting: light the side the viewer sees (the geometric normal decides, as
        // the rasterizer's facing does); one-sided: the front normal, as OpenGL does.
        Vec3 n = sp.shadingNormal;
        const bool backFacing = dot(sp.geometricNormal, ray.dir) > 0.0f;
        if ((scene.lightModel.twoSided || sp.material->doubleSided) && backFacing) n = -n;

        std::array<bool, 64> shadowedStore{};
        std::span<const bool> shadowed;
        if (settings.shadows && !scene.lights.empty()) {
            const std::size_t nl = std::min(scene.lights.size(), shadowedStore.size());
            for (std::size_t i = 0; i < nl; ++i) {
                const Light& L = scene.lights[i];
                const Vec3 l = directionToLight(L, sp.point);
                if (dot(n, l) <= 0.0f) {  // unlit side: no diffuse to block
                    if (shadowLog) shadowLog->push_back({int(i), false, Ray(), false});
                    continue;
                }
                Ray sr;
                sr.origin = offsetPoint(sp.point, sp.geometricNormal, l);
                if (L.positional()) {
                    sr.dir = L.position.xyz() / L.position.w - sr.origin;
                    sr.tMax = 1.0f - 1e-5f;  // stop just short of the light
                } else {
                    sr.dir = l;
                }
                shadowedStore[i] = accel.occluded(sr);
                if (shadowLog) shadowLog->push_back({int(i), true, sr, shadowedStore[i]});
            }
            shadowed = std::span<const bool>(shadowedStore.data(), nl);
        }
        Vec3 local = blinnPhong(sp.point, n, viewer, colors, scene.lights, scene.lightModel, shadowed);

        const Material& m = *sp.material;
        if (m.texture >= 0 && std::size_t(m.texture) < scene.textures.size()) {
            // Texturing after lighting, as the rasterizer (and GL) do. The (s, t) derivatives
            // are those of the neighbouring pixels' rays on the hit's tangent plane; secondary
            // rays have no footprint and sample at the finest level (magnification).
            Vec2 ddx{0, 0}, ddy{0, 0};
            if (footprint) {
                ddx = seamAwareDelta(uvOnTangentPlane(footprint->dx, ray, hit, sp) - sp.uv);
                ddy = seamAwareDelta(uvOnTangentPlane(footprint->dy, ray, hit, sp) - sp.uv);
            }
            const TextureMap& map = scene.textures[std::size_t(m.texture)];
            local = applyTextureToLitColor(local, sample(map, sp.uv, ddx, ddy), map.env, map.envColor);
        }
        if (depth >= settings.bounces || (m.reflectivity <= 0.0f && m.transparency <= 0.0f)) return local;
        // Whitted: mirror reflection and refraction about the normal facing the incoming ray.
        const Vec3 d = normalize(ray.dir);
        const Vec3 nf = dot(sp.shadingNormal, d) < 0.0f ? sp.shadingNormal : -sp.shadingNormal;
        const float kr = std::clamp(m.reflectivity, 0.0f, 1.0f);
        const float kt = std::clamp(m.transparency, 0.0f, 1.0f - kr);
        Vec3 c = local * (1.0f - kr - kt);
        const Vec3 refl = normalize(reflect(d, nf));
        if (kr > 0.0f) c += trace(spawn(sp, refl), depth + 1) * kr;
        if (kt > 0.0f) {
            // Entering when the ray meets the front side (geometric normal against it).
            const float eta = backFacing ? m.ior : 1.0f / m.ior;
            const float cosi = -dot(nf, d);
            const float k = 1.0f - eta * eta * (1.0f - cosi * cosi);
            const Vec3 dir = k < 0.0f ? refl : normalize(d * eta + nf * (eta * cosi - std::sqrt(k)));
            c += trace(spawn(sp, dir), depth + 1) * kt;
        }
        return clamp01(c);
    }

    /// The fragment alpha at a hit (fragmentAlpha): the material's opacity, with its texture's
    /// alpha sampled as shade() samples the colour.
    float alphaAt(const Ray& ray, const Hit& hit, const SurfacePoint& sp, const RayDifferential* footprint) const {
        const Material& m = *sp.material;
        if (m.texture < 0 || std::size_t(m.texture) >= scene.textures.size()) return fragmentAlpha(m);
        Vec2 ddx{0, 0}, ddy{0, 0};
        if (footprint) {
            ddx = seamAwareDelta(uvOnTangentPlane(footprint->dx, ray, hit, sp) - sp.uv);
            ddy = seamAwareDelta(uvOnTangentPlane(footprint->dy, ray, hit, sp) - sp.uv);
        }
        const TextureMap& map = scene.textures[std::size_t(m.texture)];
        const Vec4 texel = sample(map, sp.uv, ddx, ddy);
        return fragmentAlpha(m, &texel, map.env);
    }

    /// What a primary ray sees through Mask cut-outs and Blend surfaces (shading/blend.h): from
    /// its nearest hit on, an Opaque surface (or a Mask one where alpha >= cutoff) ends it; a
    /// Mask surface where alpha < cutoff is passed; a Blend surface adds alpha times its colour
    /// (fogged at its own depth) and lets 1 - alpha through: the transmission ray goes on
    /// straight, unrefracted (from just beyond the hit, on the same ray). So C = a1 S1 + (1 - a1)
    /// (a2 S2 + (1 - a2) (... C_opaque or the background)), front to back: the rasterizer's
    /// sorted blending, back to front, of surfaces that do not overlap in depth. A Blend surface
    /// the rasterizer would cull (its back under --cull back, unless double-sided) is passed
    /// without a contribution, as the rasterizer never draws it. `surface`: the opaque hit
    /// (depth and AOVs), if the ray ends on one.
    Vec3 shadeThrough(const Ray& primary, const Hit& first, const RayDifferential* footprint,
                      std::vector<RayPixelTrace::ShadowRay>* shadowLog, const RayCamera& camera, Hit& surface,
                      bool& opaque) const {
        Vec3 sum(0.0f);
        float through = 1.0f;
        Hit hit = first;
        for (int layer = 0; layer < kMaxLayers; ++layer) {
            const SurfacePoint sp = accel.surface(primary, hit);
            const Material& m = *sp.material;
            const bool backFacing = dot(sp.geometricNormal, primary.dir) > 0.0f;
            const float alpha = m.alphaMode == AlphaMode::Opaque ? 1.0f : alphaAt(primary, hit, sp, footprint);
            const bool culled = !m.doubleSided && ((settings.cull == CullMode::Back && backFacing) ||
                                                   (settings.cull == CullMode::Front && !backFacing));
            const bool ends = m.alphaMode == AlphaMode::Opaque || (m.alphaMode == AlphaMode::Mask && passesAlphaTest(m, alpha));
            if (ends || (m.alphaMode == AlphaMode::Blend && !culled)) {
                Vec3 c = shade(primary, hit, cameraEye, 0, footprint, shadowLog);
                if (scene.fog.enabled()) c = applyFog(scene.fog, c, camera.eyePlaneDepth(sp.point));
                if (ends) {
                    surface = hit;
                    opaque = true;
                    return sum + c * through;
                }
                sum += clamp01(c) * (alpha * through);
                through *= 1.0f - alpha;
            }
            // On along the same ray, from just beyond this hit.
            Ray next = primary;
            next.tMin = hit.t + (kRelOffset * maxAbs(sp.point) + kScaleOffset * sceneScale) / std::max(length(primary.dir), 1e-30f);
            if (!accel.intersect(next, hit)) break;
        }
        opaque = false;
        return sum + scene.background * through;
    }

    Ray spawn(const SurfacePoint& sp, const Vec3& dir) const {
        Ray r;
        r.origin = offsetPoint(sp.point, sp.geometricNormal, dir);
        r.dir = dir;
        return r;
    }

    /// A secondary ray: its colour, or the background.
    Vec3 trace(Ray ray, int depth) const {
        Hit hit;
        const Vec3 origin = ray.origin;
        if (!accel.intersect(ray, hit)) return scene.background;
        return shade(ray, hit, origin, depth);
    }
};

/// The normal, uv and id AOVs of a primary hit (framebuffer.h, primitive_ids.h): the shading
/// normal as shade() lights it, the hit's texture coordinates, the primitive's id.
void aovOfHit(const SceneAccel& accel, const PrimitiveIds& ids, const Ray& ray, const Hit& hit, Vec3& normal,
              Vec2& uv, std::int32_t& id) {
    const SurfacePoint sp = accel.surface(ray, hit);
    const Scene& scene = accel.scene();
    normal = sp.shadingNormal;
    if ((scene.lightModel.twoSided || sp.material->doubleSided) && dot(sp.geometricNormal, ray.dir) > 0.0f) normal = -normal;
    uv = sp.uv;
    switch (hit.kind) {
    case HitKind::Triangle:
        if (scene.meshes[hit.instance].mesh->uvs.empty()) uv = Framebuffer::kAovNoUv;
        id = std::int32_t(ids.firstOfMesh[hit.instance] + std::int64_t(hit.prim));
        break;
    case HitKind::Sphere: id = std::int32_t(ids.firstSphere + std::int64_t(hit.prim)); break;
    case HitKind::Plane: id = std::int32_t(ids.firstPlane + std::int64_t(hit.prim)); break;
    case HitKind::None: id = Framebuffer::kAovNoPrimitive; break;
    }
}

/// Whether a material of the scene (its own or a mesh's) is Mask or Blend.
bool hasLayers(const Scene& scene) {
    for (const Material& m : scene.materials)
        if (m.alphaMode != AlphaMode::Opaque) return true;
    for (const MeshInstance& inst : scene.meshes)
        if (inst.mesh)
            for (const Material& m : inst.mesh->materials)
                if (m.alphaMode != AlphaMode::Opaque) return true;
    return false;
}

float sceneScaleOf(const SceneAccel& accel) {
    const Scene& s = accel.scene();
    float scale = maxAbs(s.camera.eye);
    if (!accel.bvh().empty()) {
        const Aabb b = accel.bvh().bounds();
        scale = std::max(scale, std::max(maxAbs(b.lo), maxAbs(b.hi)));
    }
    for (const Sphere& sp : s.spheres) scale = std::max(scale, maxAbs(sp.center) + sp.radius);
    for (const Plane& p : s.planes) scale = std::max(scale, maxAbs(p.point) + p.halfSize);
    return std::isfinite(scale) ? scale : 0.0f;
}

}  // namespace

// ---- the camera --------------------------------------------------------------------------------
RayCamera::RayCamera(const Camera& camera, int width, int height)
    : eye_(camera.eye), near_(camera.near), far_(camera.far), ortho_(camera.orthographic()),
      width_(std::max(width, 1)), height_(std::max(height, 1)) {
    const TLookAt<float> frame = lookAtFrame(camera.eye, camera.target, camera.up);
    u_ = frame.u;
    v_ = frame.v;
    w_ = frame.w;
    const float aspect = float(width_) / float(height_);
    if (ortho_) {
        halfH_ = camera.orthoHalfHeight;
        halfW_ = camera.orthoHalfHeight * aspect;
    } else if (camera.frustumWindow) {
        // glFrustum's window at `near`, scaled to the z = -1 plane.
        const Vec4& w = *camera.frustumWindow;
        halfW_ = (w.y - w.x) * 0.5f / camera.near;
        halfH_ = (w.w - w.z) * 0.5f / camera.near;
        centerX_ = (w.y + w.x) * 0.5f / camera.near;
        centerY_ = (w.w + w.z) * 0.5f / camera.near;
    } else {
        halfH_ = std::tan(radians(camera.fovy) * 0.5f);
        halfW_ = halfH_ * aspect;
    }
    viewProjection_ = camera.projection(aspect) * frame.view;
}

Ray RayCamera::ray(float x, float y) const {
    // Window to NDC, then to the camera-space point on the z = -1 plane (or the eye plane).
    const float nx = 2.0f * x / float(width_) - 1.0f;
    const float ny = 2.0f * y / float(height_) - 1.0f;
    Ray r;
    if (ortho_) {
        r.origin = eye_ + u_ * (nx * halfW_) + v_ * (ny * halfH_);
        r.dir = -w_;
    } else {
        r.origin = eye_;
        r.dir = u_ * (centerX_ + nx * halfW_) + v_ * (centerY_ + ny * halfH_) - w_;
    }
    r.tMin = near_;
    r.tMax = far_;
    return r;
}

float RayCamera::windowDepth(const Vec3& p) const {
    const Vec4 clip = viewProjection_ * Vec4(p, 1.0f);
    return std::clamp((clip.z / clip.w + 1.0f) * 0.5f, 0.0f, 1.0f);
}

float RayCamera::distance(const Ray& ray, float t) const { return t * length(ray.dir); }

// ---- sampling ----------------------------------------------------------------------------------
Vec2 samplePosition(int x, int y, int k, int samples) {
    if (samples <= 1) return {0.5f, 0.5f};
    const std::uint32_t seed = hash32(std::uint32_t(x) * 0x9e3779b9U ^ hash32(std::uint32_t(y) + 0x632be5abU));
    const std::uint32_t h = hash32(seed ^ (std::uint32_t(k) * 0x85ebca6bU));
    const float jx = hashFloat(h), jy = hashFloat(hash32(h ^ 0x27d4eb2fU));
    const int n = int(std::lround(std::sqrt(double(samples))));
    if (n * n == samples) return {(float(k % n) + jx) / float(n), (float(k / n) + jy) / float(n)};
    // n-rooks: the row of sample k is perm(k), a per-pixel Fisher-Yates shuffle of 0..samples-1.
    std::array<std::uint16_t, kMaxSamples> perm{};
    for (int i = 0; i < samples; ++i) perm[std::size_t(i)] = std::uint16_t(i);
    std::uint32_t state = seed;
    for (int i = samples - 1; i > 0; --i) {
        state = hash32(state + 0x9e3779b9U);
        std::swap(perm[std::size_t(i)], perm[state % std::uint32_t(i + 1)]);
    }
    return {(float(k) + jx) / float(samples), (float(perm[std::size_t(k)]) + jy) / float(samples)};
}

// ---- the renderer ------------------------------------------------------------------------------
namespace {

/// What one frame's pixels share.
struct PixelContext {
    const SceneAccel& accel;
    const Scene& scene;
    const RayCamera& camera;
    const Tracer& tracer;
    const PrimitiveIds& ids;
    int samples;
    bool wantAov;
};

struct PixelResult {
    Rgba8 color = 0;
    bool found = false;  ///< some sample hit
    float depth = 1.0f, distance = std::numeric_limits<float>::infinity();
    Vec3 normal{0, 0, 0};
    Vec2 uv = Framebuffer::kAovNoUv;
    std::int32_t id = Framebuffer::kAovNoPrimitive;
};

/// Where shadePixel writes each sample of its pixel (renderRaycastSamples): the buffer and the
/// index of the pixel's first sample.
struct SampleSink {
    RaySampleBuffer* buffer = nullptr;
    std::size_t first = 0;
};

/// Pixel (x, y): every sample's primary ray, its nearest hit and shading, the mean colour and
/// the nearest sample's depth, distance and AOVs. One sample: `found0` / `hit0` are the packet
/// traversal's hit for the centre ray (the same as intersect's). `trace`: record each step.
/// `sink`: also write each sample's t, colour, depth and AOVs there.
PixelResult shadePixel(const PixelContext& c, int x, int y, const bool* found0, const Hit* hit0, RayPixelTrace* trace,
                       const SampleSink* sink = nullptr) {
    PixelResult out;
    Vec3 sum(0.0f);
    float bestT = std::numeric_limits<float>::infinity();
    for (int k = 0; k < c.samples; ++k) {
        const Vec2 s = samplePosition(x, y, k, c.samples);
        Ray ray = c.camera.ray(float(x) + s.x, float(y) + s.y);
        const Ray primary = ray;
        Hit hit;
        const bool found = found0 ? *found0 : c.accel.intersect(ray, hit);
        if (hit0) hit = *hit0;
        RayPixelTrace::Sample* log = nullptr;
        if (trace) {
            trace->samples.push_back({});
            log = &trace->samples.back();
            log->position = s;
            log->ray = primary;
            log->hit = found;
            if (found) log->nearest = hit;
        }
        if (!found) {
            sum += c.scene.background;
            if (log) log->color = c.scene.background;
            if (sink) sink->buffer->color[sink->first + std::size_t(k)] = c.scene.background;
            continue;
        }
        const RayDifferential footprint{c.camera.ray(float(x) + s.x + 1.0f, float(y) + s.y),
                                        c.camera.ray(float(x) + s.x, float(y) + s.y + 1.0f)};
        Vec3 color;
        if (c.tracer.layered) {
            // Through Mask cut-outs and Blend surfaces (each fogged at its own depth); the depth
            // and AOVs are those of the opaque surface the ray ends on, if any.
            bool opaque = false;
            color = c.tracer.shadeThrough(primary, hit, &footprint, log ? &log->shadows : nullptr, c.camera, hit, opaque);
            if (!opaque) {
                sum += color;
                if (log) log->color = color;
                if (sink) sink->buffer->color[sink->first + std::size_t(k)] = color;
                continue;
            }
        } else {
            color = c.tracer.shade(primary, hit, c.tracer.cameraEye, 0, &footprint, log ? &log->shadows : nullptr);
            // OpenGL's fog at the primary hit's eye-plane depth, after reflections and refractions.
            if (c.scene.fog.enabled())
                color = applyFog(c.scene.fog, color, c.camera.eyePlaneDepth(c.accel.surface(primary, hit).point));
        }
        sum += color;
        if (log) {
            log->color = color;
            log->point = c.accel.surface(primary, hit).point;
        }
        if (sink) {
            // Every sample's own values, as the pixel keeps them for its nearest sample.
            RaySampleBuffer& b = *sink->buffer;
            const std::size_t i = sink->first + std::size_t(k);
            b.t[i] = hit.t;
            b.color[i] = color;
            b.depth[i] = c.camera.windowDepth(c.accel.surface(primary, hit).point);
            if (!b.distance.empty()) b.distance[i] = c.camera.distance(primary, hit.t);
            if (c.wantAov) {
                Vec3 n(0.0f);
                Vec2 uv = Framebuffer::kAovNoUv;
                std::int32_t id = Framebuffer::kAovNoPrimitive;
                aovOfHit(c.accel, c.ids, primary, hit, n, uv, id);
                if (!b.normal.empty()) b.normal[i] = n;
                if (!b.uv.empty()) b.uv[i] = uv;
                if (!b.id.empty()) b.id[i] = id;
            }
        }
        if (hit.t < bestT) {
            bestT = hit.t;
            out.found = true;
            if (trace) trace->nearestSample = k;
            const SurfacePoint sp = c.accel.surface(primary, hit);
            out.depth = c.camera.windowDepth(sp.point);
            out.distance = c.camera.distance(primary, hit.t);
            if (c.wantAov) aovOfHit(c.accel, c.ids, primary, hit, out.normal, out.uv, out.id);
        }
    }
    out.color = toRgba8(c.samples == 1 ? sum : sum / float(c.samples));
    return out;
}

}  // namespace

RayPixelTrace traceRaycastPixel(const SceneAccel& accel, const RenderSettings& settings, int x, int y) {
    const Scene& scene = accel.scene();
    const int width = std::max(settings.width, 1), height = std::max(settings.height, 1);
    const PrimitiveIds ids = primitiveIds(scene);
    const RayCamera camera(scene.camera, width, height);
    const Tracer tracer{accel, scene, settings, scene.camera.eye, sceneScaleOf(accel), hasLayers(scene)};
    const PixelContext ctx{accel, scene, camera, tracer, ids, std::clamp(settings.samples, 1, kMaxSamples), true};
    RayPixelTrace trace;
    const PixelResult p = shadePixel(ctx, x, y, nullptr, nullptr, &trace);
    trace.color = p.color;
    trace.depth = p.depth;
    trace.id = p.id;
    return trace;
}

Framebuffer renderRaycast(const Scene& scene, const RenderSettings& settings, ThreadPool& pool) {
    const SceneAccel accel(scene, pool, bvhOptionsFor(settings));
    return renderRaycast(accel, settings, pool);
}

Framebuffer renderRaycast(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool) {
    Framebuffer fb;
    renderRaycastInto(accel, settings, pool, fb);
    return fb;
}

namespace {

/// The frame's pixels over `pool`, in 16 x 16 tiles (those RenderSettings::tileMask selects):
/// pixel(ctx, x, y, found0, hit0) with, for one sample a pixel, the hit of its centre ray.
template <typename Pixel>
void forEachPixel(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool, Pixel&& pixel) {
    const Scene& scene = accel.scene();
    const int width = std::max(settings.width, 1), height = std::max(settings.height, 1);
    const bool wantAov = settings.wantNormal || settings.wantUv || settings.wantTriangleId;
    const PrimitiveIds ids = primitiveIds(scene);
    if (settings.wantTriangleId && ids.count > kMaxPrimitiveIds)
        throw Error("the scene has " + std::to_string(ids.count) + " primitives, more than the triangle id AOV's " +
                    std::to_string(kMaxPrimitiveIds));
    const RayCamera camera(scene.camera, width, height);
    const Tracer tracer{accel, scene, settings, scene.camera.eye, sceneScaleOf(accel), hasLayers(scene)};
    const int samples = std::clamp(settings.samples, 1, kMaxSamples);
    const int tilesX = (width + kTile - 1) / kTile, tilesY = (height + kTile - 1) / kTile;
    static_assert(kRegionTileSize % kTile == 0, "a region tile of RenderSettings::tileMask is whole ray tiles");
    (void)tileSelected(settings, 0, 0);  // throws for a mask of the wrong size
    const PixelContext ctx{accel, scene, camera, tracer, ids, samples, wantAov};

    if (settings.progress) settings.progress->total += tilesX * tilesY;
    pool.parallelFor(tilesX * tilesY, [&](int tile, int) {
        if (settings.progress) ++settings.progress->done;
        const int x0 = (tile % tilesX) * kTile, y0 = (tile / tilesX) * kTile;
        const int x1 = std::min(x0 + kTile, width), y1 = std::min(y0 + kTile, height);
        if (!tileSelected(settings, x0 / kRegionTileSize, y0 / kRegionTileSize)) return;  // left as cleared
        // One sample per pixel: the tile's primary rays are cast first, in packets of 4 x 2
        // pixels (SceneAccel::intersect8 gives the hits intersect() gives one ray at a time).
        std::array<Hit, kTile * kTile> tileHit;
        std::array<bool, kTile * kTile> tileFound{};
        if (samples == 1)
            for (int by = y0; by < y1; by += 2)
                for (int bx = x0; bx < x1; bx += 4) {
                    Ray rays[8];
                    Hit hits[8];
                    int slot[8], n = 0;
                    for (int y = by; y < std::min(by + 2, y1); ++y)
                        for (int x = bx; x < std::min(bx + 4, x1); ++x) {
                            rays[n] = camera.ray(float(x) + 0.5f, float(y) + 0.5f);
                            slot[n++] = (y - y0) * kTile + (x - x0);
                        }
                    const unsigned found = accel.intersect8(rays, hits, n);
                    for (int i = 0; i < n; ++i) {
                        tileFound[std::size_t(slot[i])] = found & (1u << i);
                        tileHit[std::size_t(slot[i])] = hits[i];
                    }
                }
        for (int y = y0; y < y1; ++y)
            for (int x = x0; x < x1; ++x) {
                const std::size_t inTile = std::size_t((y - y0) * kTile + (x - x0));
                pixel(ctx, x, y, samples == 1 ? &tileFound[inTile] : nullptr, samples == 1 ? &tileHit[inTile] : nullptr);
            }
    });
}

}  // namespace

void renderRaycastInto(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool, Framebuffer& fb) {
    const int width = std::max(settings.width, 1), height = std::max(settings.height, 1);
    fb.reset(width, height, toRgba8(accel.scene().background), settings.wantDistance, settings.wantNormal,
             settings.wantUv, settings.wantTriangleId);
    forEachPixel(accel, settings, pool, [&](const PixelContext& ctx, int x, int y, const bool* found0, const Hit* hit0) {
                const PixelResult p = shadePixel(ctx, x, y, found0, hit0, nullptr);
                const std::size_t i = fb.index(x, y);
                fb.color[i] = p.color;
                if (p.found) {
                    fb.depth[i] = p.depth;
                    if (settings.wantDistance) fb.distance[i] = p.distance;
                    if (settings.wantNormal) fb.normal[i] = p.normal;
                    if (settings.wantUv) fb.uv[i] = p.uv;
                    if (settings.wantTriangleId) fb.triangleId[i] = p.id;
                }
    });
}

RaySampleBuffer renderRaycastSamples(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool) {
    RaySampleBuffer b;
    b.width = std::max(settings.width, 1);
    b.height = std::max(settings.height, 1);
    b.samples = std::clamp(settings.samples, 1, kMaxSamples);
    const std::size_t n = std::size_t(b.width) * std::size_t(b.height) * std::size_t(b.samples);
    b.t.assign(n, std::numeric_limits<float>::infinity());
    b.color.assign(n, accel.scene().background);
    b.depth.assign(n, 1.0f);
    if (settings.wantDistance) b.distance.assign(n, std::numeric_limits<float>::infinity());
    if (settings.wantNormal) b.normal.assign(n, Vec3(0.0f));
    if (settings.wantUv) b.uv.assign(n, Framebuffer::kAovNoUv);
    if (settings.wantTriangleId) b.id.assign(n, Framebuffer::kAovNoPrimitive);
    forEachPixel(accel, settings, pool, [&](const PixelContext& ctx, int x, int y, const bool* found0, const Hit* hit0) {
        const SampleSink sink{&b, b.index(x, y, 0)};
        (void)shadePixel(ctx, x, y, found0, hit0, nullptr, &sink);
    });
    return b;
}

Framebuffer resolveRaySamples(const RaySampleBuffer& b) {
    // As shadePixel: the colours summed in sample order, the first strictly nearest sample kept.
    Framebuffer fb;
    fb.reset(b.width, b.height, 0, !b.distance.empty(), !b.normal.empty(), !b.uv.empty(), !b.id.empty());
    const std::size_t S = std::size_t(b.samples);
    for (std::size_t p = 0; p < std::size_t(b.width) * std::size_t(b.height); ++p) {
        Vec3 sum(0.0f);
        float bestT = std::numeric_limits<float>::infinity();
        std::size_t nearest = 0;
        bool found = false;
        for (std::size_t k = p * S; k < (p + 1) * S; ++k) {
            sum += b.color[k];
            if (b.t[k] < bestT) {
                bestT = b.t[k];
                nearest = k;
                found = true;
            }
        }
        fb.color[p] = toRgba8(S == 1 ? sum : sum / float(S));
        if (!found) continue;
        fb.depth[p] = b.depth[nearest];
        if (!b.distance.empty()) fb.distance[p] = b.distance[nearest];
        if (!b.normal.empty()) fb.normal[p] = b.normal[nearest];
        if (!b.uv.empty()) fb.uv[p] = b.uv[nearest];
        if (!b.id.empty()) fb.triangleId[p] = b.id[nearest];
    }
    return fb;
}

}  // namespace prism
