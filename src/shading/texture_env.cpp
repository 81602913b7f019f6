// The texture environment (OpenGL 2.1 section 3.13, "Texture Environments and Texture
// Functions"): how a texel is combined with the fragment's colour.
#include <algorithm>

#include "prism/shading/texenv.h"

namespace prism {

namespace {
inline Vec3 min1(const Vec3& a) { return {std::min(a.x, 1.0f), std::min(a.y, 1.0f), std::min(a.z, 1.0f)}; }
}  // namespace

Vec4 texEnvCombine(const Vec4& f, const Vec4& t, TexEnv mode, const Vec4& cc) {
    const Vec3 cf = f.xyz(), ct = t.xyz();
    switch (mode) {
        case TexEnv::Modulate: return {cf * ct, f.w * t.w};
        case TexEnv::Replace: return t;
        case TexEnv::Decal: return {cf * (1.0f - t.w) + ct * t.w, f.w};
        case TexEnv::Blend: return {cf * (Vec3(1.0f) - ct) + cc.xyz() * ct, f.w * t.w};
        case TexEnv::Add: return {min1(cf + ct), f.w * t.w};
    }
    return f;
}

Vec3 applyTextureToLitColor(const Vec3& litPrimary, const Vec4& texel, TexEnv mode, const Vec3& envColor) {
    return texEnvCombine(Vec4(litPrimary, 1.0f), texel, mode, Vec4(envColor, 0.0f)).xyz();
}

SurfaceColors applyTexture(SurfaceColors c, const Vec4& texel, TexEnv mode, const Vec3& envColor) {
    const Vec4 cc(envColor, 0.0f);
    c.ambient = texEnvCombine(Vec4(c.ambient, 1.0f), texel, mode, cc).xyz();
    c.diffuse = texEnvCombine(Vec4(c.diffuse, 1.0f), texel, mode, cc).xyz();
    return c;
}

LitColors litSeparateSpecular(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                              std::span<const Light> lights, const LightModel& model,
                              std::span<const bool> shadowed) {
    // Primary: everything but the specular terms.
    SurfaceColors noSpecular = m;
    noSpecular.specular = {0, 0, 0};
    // Secondary: only the specular terms (no emission, no ambient, no diffuse; the global
    // ambient term is ka * Ia, so it vanishes with ka).
    SurfaceColors onlySpecular = m;
    onlySpecular.ambient = onlySpecular.diffuse = onlySpecular.emission = {0, 0, 0};
    return {blinnPhong(p, n, eye, noSpecular, lights, model, shadowed),
            blinnPhong(p, n, eye, onlySpecular, lights, model, shadowed)};
}

}  // namespace prism
