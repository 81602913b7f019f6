// prism/explain/ray.h -- `prism explain ray`'s data as JSON, for every shell: the CLI prints it
// (--json), the Python package returns it as a dict (prism.explain_ray).
#pragma once

#include <array>
#include <string>

#include "prism/math/ray.h"

namespace prism {

/// The primitive a ray is explained against, as the CLI's flags give it.
struct RayPrimitive {
    enum class Kind {
        Sphere,         ///< --sphere cx,cy,cz,r
        PlaneEquation,  ///< --plane nx,ny,nz,d (the plane n.x = d)
        PlanePoint,     ///< --plane px,py,pz,nx,ny,nz (through p with normal n)
        Triangle,       ///< --triangle x0,y0,z0,x1,y1,z1,x2,y2,z2
    };
    Kind kind = Kind::Sphere;
    std::array<float, 9> values{};  ///< the flag's numbers, in order (4, 4, 6 or 9 used)
};

/// The JSON document of `prism explain ray ... --json`: "ray" {origin, dir, tmin, tmax},
/// "primitive" {type, ...}, the primitive's algebra (sphere: a, b, c, discriminant, real_roots,
/// roots, origin_inside; plane: n_dot_d, n_dot_p_minus_o; triangle: e1, e2, p, q, det, u, v (null
/// when det = 0), front_facing, watertight_hit) and the verdict (valid_ray, hit, t, point,
/// normal, reason), from explainSphere / explainPlane / explainTriangle (prism/raycast/explain.h).
/// Indented by `indent` spaces (the CLI uses 2).
std::string explainRayJson(const Ray& ray, const RayPrimitive& primitive, int indent = 2);

}  // namespace prism
