// tests/reference/differential_scenes.h -- the scenes prism's rasterizer is compared with
// OpenGL on, each with the settings it is drawn with and the thresholds it must meet.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "prism/geometry/normals.h"
#include "prism/scene/import.h"
#include "reference/blend_scenes.h"
#include "reference/reference_scenes.h"

namespace prism::test {

struct DifferentialScene {
    std::string name;
    Scene scene;
    RenderSettings settings;
    double minPsnr = 40;        ///< dB, over RGB
    double maxDepthDiff = 1e-4; ///< over pixels covered in both, outliers aside
    /// Pixels covered in both allowed a larger depth difference, a fraction of coveredBoth.
    /// 0 for the Gouraud scenes: every pixel within maxDepthDiff (measured: 4.5e-6 at worst).
    double depthOutlierFraction = 0;
    /// Pixels covered in exactly one of the two, a fraction of all pixels.
    double coverageMismatchFraction = 1e-3;
};

/// gtest prints a parameter by its name.
inline void PrintTo(const DifferentialScene& d, std::ostream* os) { *os << d.name; }

/// --fit: the bounding box's centre to the origin, its largest extent scaled to 2.
inline Mat4 fitMatrix(const Mesh& m) { return fitTransform(m.bounds()); }

inline Material shinyMaterial(const Vec3& diffuse, float shininess = 32) {
    Material m;
    m.ambient = diffuse * 0.3f;
    m.diffuse = diffuse;
    m.specular = {0.6f, 0.6f, 0.6f};
    m.shininess = shininess;
    return m;
}

inline RenderSettings differentialSettings(ShadeMode shade = ShadeMode::Gouraud, CullMode cull = CullMode::Back) {
    RenderSettings s;
    s.width = 400;
    s.height = 300;
    s.shade = shade;
    s.cull = cull;
    s.threads = 2;
    return s;
}

inline std::string wusonPath() { return std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply"; }
/// An OBJ with twelve MTL materials (no textures) and no normals: per-triangle materials and
/// computed vertex normals.
inline std::string objMaterialsPath() { return std::string(PRISM_ASSIMP_MODELS) + "/OBJ/regr01.obj"; }

/// The Gouraud scenes of the acceptance criteria, then the flat, culling and colour variants.
inline std::vector<DifferentialScene> differentialScenes() {
    std::vector<DifferentialScene> out;
    const Vec3 warm(0.9f, 0.85f, 0.8f);

    {  // A lit sphere: one directional and one point light, a specular highlight.
        Scene s = sceneWith(makeSphere(1.2f, 64, 32));
        s.camera.eye = {0.5f, 0.8f, 4.5f};
        s.materials = {shinyMaterial({0.2f, 0.45f, 0.85f}, 40)};
        s.lights = {directionalLight({-1, 1, 1}, {0.5f, 0.5f, 0.5f}), pointLight({2, 2, 3}, warm)};
        s.background = {0.1f, 0.1f, 0.12f};
        out.push_back({"lit_sphere", s, differentialSettings()});
    }
    {  // A cube crossing the near plane: clipped, its inside seen (no culling, two-sided light).
        Scene s = sceneWith(makeCube(1), rotateY(20.0f));
        s.camera.eye = {1.1f, 1.3f, 2.2f};
        s.camera.near = 1.75f;
        s.camera.far = 10;
        s.camera.fovy = 60;
        s.materials = {shinyMaterial({0.8f, 0.5f, 0.2f}, 16)};
        s.lightModel.twoSided = true;
        // One light inside the cube (it lights the inner faces the clipping uncovers), one outside.
        s.lights = {pointLight({0, -0.3f, 0}, warm, 1, 0.3f, 0.1f), directionalLight({0.3f, 1, 0.5f}, {0.5f, 0.5f, 0.5f})};
        out.push_back({"cube_near_plane", s, differentialSettings(ShadeMode::Gouraud, CullMode::None)});
    }
    if (std::filesystem::exists(wusonPath())) {  // A real model from assimp-testmodels.
        Mesh wuson = loadMesh(wusonPath());
        const Mat4 fit = fitMatrix(wuson);
        Scene s = sceneWith(std::move(wuson), rotateY(110.0f) * fit);
        s.camera.eye = {0.3f, 0.5f, 2.3f};
        s.materials = {shinyMaterial({0.75f, 0.7f, 0.6f}, 24)};
        s.lights = {pointLight({2, 3, 4}, warm, 1, 0.05f, 0.01f), directionalLight({-1, 0.2f, 0.5f}, {0.25f, 0.25f, 0.3f})};
        out.push_back({"wuson", s, differentialSettings()});
    }
    if (std::filesystem::exists(objMaterialsPath())) {  // Per-triangle materials from an MTL file.
        Mesh obj = loadMesh(objMaterialsPath());
        const Mat4 fit = fitMatrix(obj);
        Scene s = sceneWith(std::move(obj), rotateY(35.0f) * rotateX(-70.0f) * fit);
        s.camera.eye = {0.4f, 1.2f, 3.0f};
        s.lights = {pointLight({2, 3, 4}, {0.6f, 0.6f, 0.6f}, 1, 0.05f, 0.01f), directionalLight({-1, 0.5f, 0.5f}, {0.3f, 0.3f, 0.3f})};
        out.push_back({"obj_materials", s, differentialSettings(ShadeMode::Gouraud, CullMode::None)});
    }
    {  // Several lights with attenuation: point, directional and spot, on a fine floor and a sphere.
        Scene s;
        s.camera.eye = {0, 3, 6};
        s.camera.target = {0, 0, 0};
        s.camera.near = 1;
        s.camera.far = 30;
        s.materials = {shinyMaterial({0.7f, 0.7f, 0.7f}, 20), shinyMaterial({0.9f, 0.3f, 0.3f}, 60)};
        s.meshes.push_back({std::make_shared<const Mesh>(makeGrid(4, 96)), rotateX(-90.0f), 0, {}});
        s.meshes.push_back({std::make_shared<const Mesh>(makeSphere(0.8f, 48, 24)), translate(Vec3(0.8f, 0.8f, 0)), 1, {}});
        Light spot = pointLight({-1.5f, 3, 1}, {0.9f, 0.9f, 0.6f}, 1, 0.05f, 0.02f);
        spot.spotDirection = Vec3(-1, 0, 0) - spot.position.xyz();
        spot.spotCutoff = 30;
        spot.spotExponent = 8;
        Light point = pointLight({2, 1.5f, 2}, {0.3f, 0.5f, 0.9f}, 0.5f, 0.2f, 0.1f);
        point.ambient = {0.05f, 0.05f, 0.1f};
        s.lights = {spot, point, directionalLight({0.2f, 1, 0.3f}, {0.25f, 0.2f, 0.2f})};
        s.lightModel.ambient = {0.1f, 0.1f, 0.1f};
        out.push_back({"several_lights", s, differentialSettings()});
    }
    {  // Orthographic: a sphere in front of a rotated cube.
        Scene s;
        s.camera.eye = {3, 2, 6};
        s.camera.orthoHalfHeight = 2;
        s.camera.near = 1;
        s.camera.far = 20;
        s.materials = {shinyMaterial({0.3f, 0.8f, 0.4f}, 30), shinyMaterial({0.8f, 0.8f, 0.3f}, 10)};
        s.meshes.push_back({std::make_shared<const Mesh>(makeCube(0.9f)), translate(Vec3(-0.6f, 0, -0.8f)) * rotateY(30.0f), 0, {}});
        s.meshes.push_back({std::make_shared<const Mesh>(makeSphere(0.9f, 48, 24)), translate(Vec3(0.7f, 0.2f, 0.6f)), 1, {}});
        s.lights = {directionalLight({1, 2, 3}, warm), pointLight({-2, 3, 2}, {0.4f, 0.4f, 0.5f}, 1, 0.1f, 0)};
        out.push_back({"orthographic", s, differentialSettings()});
    }
    {  // Per-vertex colours through GL_COLOR_MATERIAL, and instances with non-uniform scale.
        Mesh sphere = makeSphere(1, 48, 24);
        for (const Vec3& p : sphere.positions) sphere.colors.push_back({0.5f + 0.5f * p.x, 0.5f + 0.5f * p.y, 0.5f + 0.5f * p.z});
        auto shared = std::make_shared<const Mesh>(std::move(sphere));
        Scene s;
        s.camera.eye = {0, 0, 7};
        s.camera.near = 1;
        s.materials = {shinyMaterial({1, 1, 1}, 50)};
        s.meshes.push_back({shared, translate(Vec3(-1.4f, 0, 0)) * scale(Vec3(0.6f, 1.4f, 0.8f)), 0, {}});
        s.meshes.push_back({shared, translate(Vec3(1.3f, 0.3f, 0)) * rotateZ(40.0f) * scale(Vec3(1.2f, 0.5f, 1)), 0, {}});
        s.lights = {pointLight({0, 3, 5}, warm)};
        out.push_back({"vertex_colors_instances", s, differentialSettings()});
    }
    {  // Flat shading of a sphere: one colour per triangle.
        Scene s = sceneWith(makeSphere(1.2f, 24, 12));
        s.materials = {shinyMaterial({0.8f, 0.4f, 0.6f}, 20)};
        s.lights = {directionalLight({-1, 1, 1}, {0.8f, 0.8f, 0.8f})};
        out.push_back({"flat_sphere_directional", s, differentialSettings(ShadeMode::Flat)});
        // No specular term and a directional light: the colour depends on the face normal
        // alone, so GL's provoking vertex and prism's centroid give the same colour.
        Scene diffuseOnly = s;
        diffuseOnly.materials[0].specular = {0, 0, 0};
        out.push_back({"flat_sphere_diffuse", diffuseOnly, differentialSettings(ShadeMode::Flat)});
        // A point light and a local viewer: GL lights at the provoking (last) vertex, prism at
        // its own choice of point; both use the face normal, so the colours differ slightly.
        s.lights = {pointLight({1.5f, 1.5f, 2.5f}, warm)};
        out.push_back({.name = "flat_sphere_point", .scene = s, .settings = differentialSettings(ShadeMode::Flat),
                       .minPsnr = 30});
    }
    {  // Culling: the cube from outside with front faces culled shows its inside.
        Scene s = sceneWith(makeCube(1), rotateY(35.0f) * rotateX(20.0f));
        s.materials = {shinyMaterial({0.6f, 0.6f, 0.9f}, 10)};
        s.lights = {pointLight({1, 2, 4}, warm)};
        out.push_back({"cull_front", s, differentialSettings(ShadeMode::Gouraud, CullMode::Front)});
        out.push_back({"cull_back", s, differentialSettings(ShadeMode::Gouraud, CullMode::Back)});
    }
    {  // Multisampling, 4 samples per pixel, on the lit sphere's silhouette against a bright floor.
        Scene s = out.front().scene;
        s.background = {0.9f, 0.9f, 0.9f};
        RenderSettings rs = differentialSettings();
        rs.samples = 4;
        // The depth of a resolved multisampled buffer is not defined by GL (Mesa's blit keeps
        // one sample of its choosing): colour and coverage only.
        out.push_back({.name = "msaa4_sphere", .scene = s, .settings = rs, .depthOutlierFraction = 1});
    }
    {  // Wireframe: GL's diamond-exit lines against prism's Bresenham lines.
        Scene s = sceneWith(makeSphere(1.2f, 16, 8));
        s.materials = {shinyMaterial({0.9f, 0.9f, 0.3f}, 20)};
        s.lights = {directionalLight({-1, 1, 1}, {0.8f, 0.8f, 0.8f})};
        RenderSettings rs = differentialSettings();
        rs.wireframe = true;
        // Informational bounds: GL's diamond-exit rule and Bresenham's midpoint choice disagree
        // on ties (lines through pixel centres) and at the ends of segments.
        out.push_back({.name = "wireframe_sphere", .scene = s, .settings = rs, .minPsnr = 20, .maxDepthDiff = 1e-2,
                       .depthOutlierFraction = 0.01, .coverageMismatchFraction = 0.05});
    }
    {  // Fog (glFog), each mode: a floor receding to the far plane and spheres at several depths,
       // so the fog factor runs from 1 to 0 across the image.
        Scene s;
        s.camera.eye = {0, 1.2f, 6};
        s.camera.target = {0, 0.4f, -4};
        s.camera.near = 0.5f;
        s.camera.far = 40;
        s.materials = {shinyMaterial({0.6f, 0.65f, 0.5f}, 10), shinyMaterial({0.85f, 0.3f, 0.25f}, 40)};
        s.meshes.push_back({std::make_shared<const Mesh>(makeGrid(30, 60)), rotateX(-90.0f), 0, {}});
        const auto ball = std::make_shared<const Mesh>(makeSphere(0.7f, 40, 20));
        for (int k = 0; k < 5; ++k)
            s.meshes.push_back({ball, translate(Vec3(-2.4f + 1.2f * float(k), 0.7f, 2.0f - 3.5f * float(k))), 1, {}});
        s.lights = {directionalLight({-0.4f, 1, 0.6f}, {0.8f, 0.8f, 0.75f}), pointLight({2, 3, 3}, warm, 1, 0.05f, 0.01f)};
        s.background = {0.75f, 0.78f, 0.82f};
        s.fog.color = {0.75f, 0.78f, 0.82f};
        s.fog.mode = FogMode::Linear;
        s.fog.start = 3;
        s.fog.end = 18;
        out.push_back({"fog_linear", s, differentialSettings()});
        s.fog.mode = FogMode::Exp;
        s.fog.density = 0.12f;
        out.push_back({"fog_exp", s, differentialSettings()});
        s.fog.mode = FogMode::Exp2;
        s.fog.density = 0.1f;
        out.push_back({"fog_exp2", s, differentialSettings()});
        // Orthographic: |z_eye| from the orthographic depth mapping.
        s.camera.orthoHalfHeight = 3;
        s.fog.mode = FogMode::Linear;
        s.fog.color = {0.2f, 0.1f, 0.3f};
        out.push_back({"fog_linear_ortho", s, differentialSettings()});
    }
    {  // Blending, glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA), in scene order (not back to
       // front: the blend is order-dependent, and GL is given the same order), with texture alpha;
       // then under fog (fogged before blending), with 4 samples (blended per sample), and the
       // alpha test (MASK).
        RenderSettings rs = differentialSettings();
        rs.transparency = TransparencyMode::Unsorted;
        const Scene s = blendScene();
        out.push_back({"blend_unsorted", s, rs});
        Scene f = s;
        f.fog.mode = FogMode::Exp;
        f.fog.density = 0.12f;
        f.fog.color = {0.3f, 0.3f, 0.35f};
        out.push_back({"blend_fog", f, rs});
        RenderSettings ms = rs;
        ms.samples = 4;
        // The resolved depth is GL's choice of sample (msaa4_sphere): colour and coverage only.
        out.push_back({.name = "blend_msaa4", .scene = s, .settings = ms, .depthOutlierFraction = 1});
        // A texel boundary the two sample on either side of is a pixel one keeps and the other
        // drops (3 of 94610 covered pixels): their depths differ there.
        out.push_back({.name = "alpha_mask", .scene = maskScene(), .settings = differentialSettings(),
                       .depthOutlierFraction = 1e-3});
    }
    return out;
}

}  // namespace prism::test
