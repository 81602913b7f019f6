// The Blinn-Phong illumination of OpenGL's fixed-function pipeline (OpenGL 2.1 spec, 2.14.1).
#include "prism/shading/illumination.h"

#include <cmath>
#include <limits>

namespace prism {

Vec3 directionToLight(const Light& light, const Vec3& p, float* distanceOut) {
    if (!light.positional()) {
        if (distanceOut) *distanceOut = std::numeric_limits<float>::infinity();
        return normalize(light.position.xyz());
    }
    const Vec3 toLight = light.position.xyz() / light.position.w - p;
    const float d = length(toLight);
    if (distanceOut) *distanceOut = d;
    return d > 0.0f ? toLight / d : Vec3(0, 0, 0);
}

Vec3 blinnPhong(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                std::span<const Light> lights, const LightModel& model, std::span<const bool> shadowed) {
    // Emission plus the material's ambient reflection of the global ambient light.
    Vec3 c = m.emission + m.ambient * model.ambient;
    const Vec3 toEye = eye - p;
    const float eyeDist = length(toEye);
    const Vec3 v = eyeDist > 0.0f ? toEye / eyeDist : Vec3(0, 0, 1);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& L = lights[i];
        float d = 0;
        const Vec3 l = directionToLight(L, p, &d);
        // Distance attenuation, positional lights only.
        float att = 1.0f;
        if (L.positional())
            att = 1.0f / (L.constantAttenuation + L.linearAttenuation * d + L.quadraticAttenuation * d * d);
        // Spot light: zero outside the cone, (cos angle)^exponent inside.
        if (L.spotCutoff != 180.0f) {
            const float cosAngle = dot(-l, normalize(L.spotDirection));
            const float cosCutoff = std::cos(radians(L.spotCutoff));
            att *= cosAngle < cosCutoff ? 0.0f : std::pow(std::max(cosAngle, 0.0f), L.spotExponent);
        }
        if (att == 0.0f) continue;
        Vec3 term = m.ambient * L.ambient;
        const float nl = dot(n, l);
        if (nl > 0.0f && !(i < shadowed.size() && shadowed[i])) {
            term += m.diffuse * L.diffuse * nl;
            // The half vector between the light and the viewer.
            const Vec3 hsum = l + v;
            const float hlen = length(hsum);
            if (hlen > 0.0f) {
                const float nh = std::max(dot(n, hsum / hlen), 0.0f);
                // 0^0 = 1 in OpenGL: shininess 0 gives the full specular colour.
                const float spec = m.shininess == 0.0f ? 1.0f : std::pow(nh, m.shininess);
                term += m.specular * L.specular * spec;
            }
        }
        c += term * att;
    }
    return clamp01(c);
}

}  // namespace prism
