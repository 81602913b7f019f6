// prism/shading/light.h -- lights and materials of the OpenGL 1.x fixed-function model.
#pragma once

#include <vector>

#include "prism/math/vec.h"

namespace prism {

/// One light, as glLightfv describes it. Positions and directions are in world space.
struct Light {
    /// w = 1: a point (positional) light at xyz; w = 0: a directional light shining from xyz
    /// towards the origin (the direction to the light is normalize(xyz)).
    Vec4 position{0, 0, 1, 0};
    Vec3 ambient{0, 0, 0};
    Vec3 diffuse{1, 1, 1};
    Vec3 specular{1, 1, 1};
    /// Attenuation 1 / (kc + kl d + kq d^2) for positional lights; directional ones ignore it.
    float constantAttenuation = 1, linearAttenuation = 0, quadraticAttenuation = 0;
    /// Spot light: cutoff in degrees in [0, 90], or 180 for none (GL_SPOT_CUTOFF), the spot
    /// direction and exponent (GL_SPOT_DIRECTION, GL_SPOT_EXPONENT).
    Vec3 spotDirection{0, 0, -1};
    float spotCutoff = 180;
    float spotExponent = 0;

    bool positional() const { return position.w != 0.0f; }
};

/// How a material's alpha (Material::opacity times the texture's alpha) is used: glTF 2.0's
/// alphaMode. Opaque ignores it; Mask keeps a fragment where alpha >= alphaCutoff and drops it
/// otherwise (OpenGL's glAlphaFunc(GL_GEQUAL, cutoff)), the kept ones drawn opaque; Blend draws
/// it over what is behind, C = alpha Cs + (1 - alpha) Cd, without writing depth
/// (shading/blend.h, docs/ALGORITHMS.md "Blending and transparency").
enum class AlphaMode { Opaque, Mask, Blend };

/// The fixed-function material: the Blinn-Phong coefficients per RGB channel.
struct Material {
    Vec3 ambient{0.2f, 0.2f, 0.2f};  ///< ka (OpenGL's default)
    Vec3 diffuse{0.8f, 0.8f, 0.8f};  ///< kd
    Vec3 specular{0, 0, 0};          ///< ks
    Vec3 emission{0, 0, 0};          ///< ke
    float shininess = 0;             ///< the specular exponent, in [0, 128] in OpenGL
    float reflectivity = 0;          ///< mirror reflection weight (ray caster, --bounces)
    float transparency = 0;          ///< refraction weight (ray caster, --bounces)
    float ior = 1.5f;                ///< index of refraction
    /// Coverage alpha in [0, 1] (OpenGL's GL_DIFFUSE alpha, glTF's baseColorFactor[3], MTL `d`):
    /// a thin surface letting 1 - alpha of what is behind through, unrefracted, in both
    /// renderers, when alphaMode is Mask or Blend. Not `transparency`, which is the ray
    /// caster's refraction weight (glass, --bounces); the two combine (shading/blend.h).
    float opacity = 1;
    AlphaMode alphaMode = AlphaMode::Opaque;
    float alphaCutoff = 0.5f;        ///< Mask: glTF's alphaCutoff (default 0.5)
    int texture = -1;                ///< index into Scene::textures, or -1
    /// glTF's doubleSided: the rasterizer never culls this material's triangles, and both
    /// renderers light their back side with the flipped normal (two-sided lighting), whatever
    /// RenderSettings::cull and LightModel::twoSided say. False (OpenGL's one-sided state) for
    /// everything else.
    bool doubleSided = false;
};

/// GL_LIGHT_MODEL_*: the global ambient light and two-sided lighting. The viewer is always
/// local (GL_LIGHT_MODEL_LOCAL_VIEWER = true).
struct LightModel {
    Vec3 ambient{0.2f, 0.2f, 0.2f};
    bool twoSided = false;
};

}  // namespace prism
