// prism/raycast/raycaster.h -- the second renderer: one primary ray per pixel (or per sample),
// the nearest hit, shaded with the same blinnPhong() as the rasterizer's Phong mode.
//
// Differences from the rasterizer, by design:
// - Nothing is culled: RenderSettings::cull does not apply to rays (a ray sees whatever surface
//   is nearest, front or back). For closed meshes seen from outside the pictures agree.
// - Analytic spheres and planes are intersected exactly (the rasterizer tessellates them).
// - RenderSettings::shade is ignored: shading is always per hit (= Phong), wireframe likewise.
#pragma once

#include <cstdint>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/raycast/accel.h"
#include "prism/scene/scene.h"

namespace prism {

class ThreadPool;

/// Primary rays from the rasterizer's camera. Window coordinates as the rasterizer's: x right,
/// y up, pixel (i, j) covers [i, i+1) x [j, j+1), its centre is (i + 0.5, j + 0.5).
class RayCamera {
public:
    RayCamera(const Camera& camera, int width, int height);
    /// The ray through window point (x, y). Perspective: origin at the eye, direction
    /// -w + x_c u + y_c v (camera-space z component -1, not normalized), so t is the view depth
    /// and [tMin, tMax] = [near, far] is exactly the rasterizer's near/far clipping.
    /// Orthographic: origin on the eye plane at the pixel, direction -w (unit), same t range.
    Ray ray(float x, float y) const;
    /// The window depth the rasterizer would store for world point p: (z_ndc + 1) / 2 with z_ndc
    /// from the projection * view matrix.
    float windowDepth(const Vec3& p) const;
    /// The distance AOV for a hit at t on ray(...): |t d| (perspective: from the eye;
    /// orthographic: from the pixel's point on the eye plane).
    float distance(const Ray& ray, float t) const;
    /// The fog coordinate of world point p: its eye-plane depth |z_eye| = |(p - eye) . w|
    /// (prism/shading/fog.h).
    float eyePlaneDepth(const Vec3& p) const { return std::abs(dot(p - eye_, w_)); }
    const Vec3& eye() const { return eye_; }

private:
    Vec3 eye_, u_, v_, w_;
    float halfW_ = 1, halfH_ = 1;  ///< perspective: tan(fovy/2) * (aspect, 1); ortho: half extents
    float centerX_ = 0, centerY_ = 0;  ///< an off-centre window's centre on the z = -1 plane (Camera::frustumWindow)
    float near_ = 0, far_ = 0;
    bool ortho_ = false;
    int width_ = 1, height_ = 1;
    Mat4 viewProjection_;
};

/// The sample positions inside a pixel for `samples` samples, as offsets in [0, 1)^2 from its
/// lower-left corner. 1 sample: the centre. A perfect square n^2: one jittered sample per cell of
/// an n x n grid. Otherwise n-rooks: sample k in column k and row perm(k) of an n x n grid
/// (a per-pixel shuffle), jittered. Jitter comes from a hash of (x, y, k): deterministic.
Vec2 samplePosition(int x, int y, int k, int samples);

/// What the ray caster computed for one pixel, by the code renderRaycast runs for it (for
/// `prism explain pixel --renderer raycast`, prism/explain/pixel.h).
struct RayPixelTrace {
    struct ShadowRay {
        int light = 0;
        bool cast = false;      ///< false: the point faces away from the light (no ray needed)
        Ray ray;                ///< origin offset off the surface; tMax 1 - 1e-5 for a positional light
        bool occluded = false;
    };
    struct Sample {
        Vec2 position;          ///< in the pixel, [0, 1)^2 from its lower-left corner
        Ray ray;                ///< the primary ray (before the hit shortened it)
        bool hit = false;
        Hit nearest;
        Vec3 point;             ///< the hit point (world)
        Vec3 color;             ///< the sample's colour (shaded, textured, reflections), float
        std::vector<ShadowRay> shadows;
    };
    std::vector<Sample> samples;
    int nearestSample = -1;     ///< the sample whose depth, distance and AOVs the pixel keeps
    Rgba8 color = 0;            ///< the pixel, as renderRaycast stores it
    float depth = 1;            ///< window depth (1: nothing hit)
    std::int32_t id = -1;       ///< the triangle id AOV
};
/// Traces pixel (x, y) (window coordinates, y up) as renderRaycast does.
RayPixelTrace traceRaycastPixel(const SceneAccel& accel, const RenderSettings& settings, int x, int y);

/// Renders the scene: colour (RGBA8, alpha 1), window depth (1 where nothing was hit) and, when
/// settings.wantDistance, the distance AOV. Pixels are computed in 16x16 tiles spread over
/// `pool`; the bytes do not depend on the thread count. With samples > 1 the colour is the mean
/// of the samples' colours and depth/distance are those of the nearest sample.
/// settings.shadows: a shadow ray towards every light that faces the point; settings.bounces:
/// Whitted mirror reflection and refraction up to that depth, weighted by the material's
/// reflectivity and transparency: c = (1 - kr - kt) local + kr reflected + kt refracted.
Framebuffer renderRaycast(const Scene& scene, const RenderSettings& settings, ThreadPool& pool);
/// The same with a prebuilt accelerator (for rendering one scene many times).
Framebuffer renderRaycast(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool);
/// The same into `target`, whose storage is reused (Framebuffer::reset): no allocation when the
/// size and the AOVs asked for are those of its last frame.
void renderRaycastInto(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool, Framebuffer& target);

/// renderRaycast without the resolve, for sort-last compositing (prism/distributed/share.h):
/// every sample's hit distance t along its primary ray (+inf where it hit nothing), its colour
/// before the pixel's mean (the background where it hit nothing), and the window depth and the
/// AOVs the settings ask for of its hit (the values a pixel keeps when that sample is its
/// nearest; the cleared values where it hit nothing). resolveRaySamples(renderRaycastSamples(...))
/// has the bytes of renderRaycast(...).
struct RaySampleBuffer {
    int width = 0, height = 0, samples = 1;
    std::vector<float> t;
    std::vector<Vec3> color;
    std::vector<float> depth, distance;
    std::vector<Vec3> normal;
    std::vector<Vec2> uv;
    std::vector<std::int32_t> id;

    std::size_t index(int x, int y, int s) const {
        return (std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(samples) + std::size_t(s);
    }
    std::size_t size() const { return t.size(); }
};
RaySampleBuffer renderRaycastSamples(const SceneAccel& accel, const RenderSettings& settings, ThreadPool& pool);
/// The pixels of renderRaycast from its samples: the mean of the samples' colours, the depth,
/// distance and AOVs of the nearest sample (the first of equally near ones).
Framebuffer resolveRaySamples(const RaySampleBuffer& samples);

}  // namespace prism
