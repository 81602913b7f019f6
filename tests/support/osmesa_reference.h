// tests/support/osmesa_reference.h -- the OpenGL reference: draws a prism Scene with Mesa's
// OSMesa and legacy fixed-function GL (glLightfv, glMaterialfv, glShadeModel, a local viewer),
// or, for Phong when asked, a GLSL per-pixel Blinn-Phong program over that same state, so
// prism's images can be held to what OpenGL itself draws.
//
// Used by the differential tests (tests/reference/) and by the scene benchmark, which times
// draw() against prism's rasterizer. Everything GL stays in the .cpp; this header needs no GL.
//
// What is drawn: every MeshInstance of the scene (analytic spheres and planes are not: the
// rasterizer tessellates those itself, and the tests build meshes instead). The set-up, one to
// one with prism's conventions:
//  - RGBA 8-bit colour, 24-bit depth, glViewport(0, 0, W, H), glDepthFunc(GL_LESS), dithering off.
//  - GL_PROJECTION = camera.projection(W / H); GL_MODELVIEW = view while the lights are
//    specified (so their world-space positions and spot directions end up in eye space as GL
//    expects), then view * model per instance.
//  - GL_LIGHT_MODEL_LOCAL_VIEWER on, GL_LIGHT_MODEL_AMBIENT = lightModel.ambient,
//    GL_LIGHT_MODEL_TWO_SIDE = lightModel.twoSided, GL_NORMALIZE on.
//  - Per triangle the material of the mesh (materials + materialIds) when it has any, else
//    scene.materials[instance.material]; per-vertex colours replace ambient and diffuse through
//    GL_COLOR_MATERIAL(GL_AMBIENT_AND_DIFFUSE).
//  - Normals: the mesh's, or each triangle's face normal (vertices unshared) when it has none.
//  - Gouraud = GL_SMOOTH. Flat = GL_FLAT; see OsmesaOptions::flatFaceNormals. Phong has no
//    fixed-function twin: it is refused, unless OsmesaOptions::glslPhong, which draws it with a
//    GLSL 1.20 program computing prism's per-pixel Blinn-Phong (prism::blinnPhongOf, texture
//    after lighting) from the same gl_LightSource / gl_FrontMaterial / gl_LightModel state.
//  - Fog per scene.fog: glFog with GL_FOG_COORD_SRC = GL_FRAGMENT_DEPTH (Mesa's default).
//  - Alpha per material (shading/blend.h): the diffuse alpha is the opacity; Mask ranges under
//    glAlphaFunc(GL_GEQUAL, cutoff); Blend ranges after every other range, in instance order,
//    with glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA) (colour; destination alpha kept) and
//    glDepthMask(GL_FALSE).
//  - Back-face culling per settings.cull (counter-clockwise front faces); wireframe through
//    glPolygonMode(GL_LINE); settings.samples > 1 renders into a multisampled framebuffer object
//    and resolves it with glBlitFramebuffer.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "prism/image/framebuffer.h"
#include "prism/scene/scene.h"

namespace prism::test {

struct OsmesaOptions {
    /// GALLIUM_DRIVER ("llvmpipe" or "softpipe"); applied only when the environment does not
    /// already set it, and only before the process's first OSMesa context (Mesa reads it once).
    std::string driver = "llvmpipe";
    /// LP_NUM_THREADS (llvmpipe's rasterizer threads); 0 leaves Mesa's default (one per core).
    /// Like `driver`, it only takes effect before the process's first OSMesa context.
    int threads = 0;
    /// Flat shading: GL lights a flat triangle once, at its provoking (last) vertex with that
    /// vertex's normal. When true (the default), every triangle's vertices are unshared and given
    /// the face normal, so GL's one lighting evaluation uses the face normal, as prism's flat
    /// shading does (the evaluation point is still GL's last vertex).
    bool flatFaceNormals = true;
    /// Read the depth buffer back (the benchmark may skip it).
    bool readDepth = true;
    /// Mesa 22.3 computes the specular factor of shininess 0 under an attenuated or spot light
    /// as (n.l)^(n.l) instead of the spec's 1 (see setMaterial in the .cpp). When true (the
    /// default) shininess 0 is sent as 1e-30, which Mesa evaluates by the spec.
    bool shininessZeroWorkaround = true;
    /// Draw ShadeMode::Phong with a GLSL per-pixel Blinn-Phong program (per light: distance
    /// attenuation, spot cone and exponent, local viewer, the half vector; two-sided lighting
    /// flips the normal on back faces; vertex colours as ambient and diffuse; a texture applied
    /// to the clamped lit colour in its environment, sampled with texture2D, so llvmpipe's own
    /// derivatives and mip selection). Off: Phong is refused, as fixed-function GL has no twin.
    bool glslPhong = false;
};

/// True when the tests were built with OSMesa (PRISM_HAVE_OSMESA) and a context can be created.
bool osmesaAvailable();

/// GL_RENDERER, GL_VERSION of the OSMesa context this process uses, e.g.
/// "llvmpipe (LLVM 15.0.6, 256 bits); 4.5 (Compatibility Profile) Mesa 22.3.6".
std::string osmesaRendererString();

/// One OSMesa context with a colour buffer, holding one prepared scene in GL buffer objects.
/// Not thread-safe; a context is current on the thread that calls.
class OsmesaRenderer {
public:
    explicit OsmesaRenderer(const OsmesaOptions& options = {});
    ~OsmesaRenderer();
    OsmesaRenderer(const OsmesaRenderer&) = delete;
    OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

    /// Uploads the scene's meshes (vertex and index buffers) and records the camera, lights and
    /// settings (and compiles the Phong programs). Throws prism::Error for what it cannot draw
    /// (Phong without options.glslPhong, more lights than GL_MAX_LIGHTS, shininess outside
    /// [0, 128]).
    void prepare(const Scene& scene, const RenderSettings& settings);
    /// Clears and draws the prepared scene, then glFinish: the part the benchmark times.
    void draw();
    /// The colour (and depth, unless options.readDepth is false) of the last draw(), rows
    /// bottom to top as prism's Framebuffer; depth is GL's window depth in [0, 1].
    Framebuffer readBack() const;
    /// prepare + draw + readBack.
    Framebuffer render(const Scene& scene, const RenderSettings& settings);

    /// Triangles the prepared scene submits per draw().
    std::size_t triangleCount() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Renders `scene` once with a fresh OsmesaRenderer.
Framebuffer renderOsmesa(const Scene& scene, const RenderSettings& settings, const OsmesaOptions& options = {});

}  // namespace prism::test
