// prism/scene/scene.h -- everything a renderer needs to draw one picture. The scene is built
// by the scene-file reader, the mesh importers, the CLI or a library user; the renderers only
// read it. Data flows one way: Scene -> renderer -> Framebuffer -> image file.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "prism/geometry/mesh.h"
#include "prism/math/transform.h"
#include "prism/shading/light.h"
#include "prism/shading/texture.h"
#include "prism/util/progress.h"

namespace prism {

enum class ShadeMode { Flat, Gouraud, Phong };
enum class CullMode { Back, Front, None };

/// The viewing and projection set-up, as gluLookAt + gluPerspective (or glOrtho).
struct Camera {
    Vec3 eye{0, 0, 5};
    Vec3 target{0, 0, 0};
    Vec3 up{0, 1, 0};
    float fovy = 45;           ///< vertical field of view, degrees (perspective)
    float near = 0.1f, far = 100;
    float orthoHalfHeight = 0; ///< > 0: orthographic, top = this, right = this * aspect

    bool orthographic() const { return orthoHalfHeight > 0; }
    Mat4 view() const { return lookAt(eye, target, up); }
    Mat4 projection(float aspect) const;
};

/// A mesh placed in the world by a model matrix, with the material it is drawn with.
struct MeshInstance {
    std::shared_ptr<const Mesh> mesh;
    Mat4 model;
    /// Index into Scene::materials used for triangles whose mesh has no materials of its own.
    int material = 0;
    /// This object's shading mode, where it differs from RenderSettings::shade (the demo shows
    /// flat, Gouraud and Phong side by side).
    std::optional<ShadeMode> shade;
};

/// Analytic primitives: the ray caster intersects them exactly; the rasterizer tessellates them.
struct Sphere {
    Vec3 center;
    float radius = 1;
    int material = 0;
    std::optional<ShadeMode> shade;
    int slices = 48, stacks = 24;  ///< the rasterizer's tessellation
};
struct Plane {
    Vec3 point;
    Vec3 normal{0, 1, 0};
    float halfSize = 0;  ///< > 0: a square of this half size centred on `point`; 0: infinite
    int material = 0;
    std::optional<ShadeMode> shade;
};

/// A 3D polyline (world space) the rasterizer draws as depth-tested lines of `width` pixels:
/// curves, axes, debug geometry. The ray caster ignores polylines.
struct Polyline {
    std::vector<Vec3> points;
    Vec3 color{1, 1, 1};
    float width = 1;
    /// Coverage from the pixel centre's distance to the line, blended (lines.cpp); false:
    /// Bresenham, wide lines replicated along the minor axis (as OpenGL's aliased wide lines).
    bool antialiased = false;
};

/// A curve given by its control points (world space), flattened by the rasterizer at render
/// time to a pixel tolerance with the frame's own projection, so it is smooth at any zoom, and
/// drawn as a depth-tested polyline; optionally with its control polygon and the de Casteljau
/// (Bezier) or de Boor (B-spline) construction of one point as an overlay. The ray caster
/// ignores curves.
struct SceneCurve {
    enum class Kind { Bezier, Rational, BSpline };
    Kind kind = Kind::Bezier;
    std::vector<Vec3d> points;
    std::vector<double> weights;  ///< Rational: one weight > 0 per point
    int degree = 3;               ///< BSpline
    std::vector<double> knots;    ///< BSpline: points.size() + degree + 1 values
    Vec3 color{1, 1, 1};
    float width = 1;              ///< pixels
    bool antialiased = false;
    bool showControlPolygon = false;
    std::optional<double> constructionU;  ///< draw the construction of C(u) at this u
    double tolerancePx = 0.25;            ///< flattening: largest curve-to-polyline distance, px
};

struct Scene {
    Camera camera;
    std::vector<Light> lights;
    LightModel lightModel;
    std::vector<Material> materials{Material{}};
    std::vector<TextureMap> textures;  ///< indexed by Material::texture
    std::vector<MeshInstance> meshes;
    std::vector<Sphere> spheres;
    std::vector<Plane> planes;
    std::vector<Polyline> polylines;
    std::vector<SceneCurve> curves;  ///< drawn after the polylines
    Vec3 background{0, 0, 0};
};


/// How to draw: everything that is not the scene itself.
struct RenderSettings {
    int width = 640, height = 480;
    ShadeMode shade = ShadeMode::Gouraud;
    CullMode cull = CullMode::Back;
    bool wireframe = false;
    int samples = 1;   ///< multisampling (raster) or stratified samples per pixel (ray caster)
    int threads = 0;   ///< 0: all hardware threads
    bool wantDistance = false;
    bool shadows = false;  ///< ray caster: a shadow ray towards each light
    int bounces = 0;       ///< ray caster: Whitted reflection/refraction depth (0: none)
    /// Use SIMD kernels where the CPU has them (the rasterizer's AVX2 row kernel, one sample per
    /// pixel). They give the same bytes as the scalar code; false forces scalar (the CLI: PRISM_SIMD=0).
    bool simd = true;
    Progress* progress = nullptr;  ///< if set, the renderer counts its tiles there
};

}  // namespace prism
