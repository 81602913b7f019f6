// The Blinn-Phong illumination of OpenGL's fixed-function pipeline (OpenGL 2.1 spec, 2.14.1):
// the float instantiation of the one template in illumination.h.
#include "prism/shading/illumination.h"

namespace prism {

Vec3 directionToLight(const Light& light, const Vec3& p, float* distanceOut) {
    float d = 0;
    const Vec3 l = directionToLightOf(light, p, d);
    if (distanceOut) *distanceOut = d;
    return l;
}

Vec3 blinnPhong(const Vec3& p, const Vec3& n, const Vec3& eye, const SurfaceColors& m,
                std::span<const Light> lights, const LightModel& model, std::span<const bool> shadowed,
                std::span<const float> visibility) {
    return blinnPhongOf<float>(p, n, eye, m, lights, model, shadowed, visibility);
}

}  // namespace prism
