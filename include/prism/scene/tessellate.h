// prism/scene/tessellate.h -- the analytic primitives of a scene as triangle meshes, for the
// rasterizer (the ray caster intersects them exactly).
#pragma once

#include <vector>

#include "prism/scene/scene.h"

namespace prism {

/// One mesh instance per Scene::spheres entry (a UV sphere of its slices x stacks, spherical
/// texture coordinates) and per Scene::planes entry (a square; an infinite plane becomes a
/// square reaching past the camera's far plane), with the same material and shading mode.
std::vector<MeshInstance> tessellateAnalytic(const Scene& scene);

}  // namespace prism
