// prism/scene/framing.h -- a camera for a scene that brings none: its bounds, the framed view
// and the default light; a glTF file's own cameras and lights. `prism render MESH`, prism::loadScene and the other shells over the
// library frame a model with these, so they all show it the same way.
#pragma once

#include <optional>

#include "prism/math/ray.h"
#include "prism/scene/import.h"
#include "prism/scene/scene.h"

namespace prism {

/// The world-space bounding box of the scene's mesh instances (through their model matrices),
/// analytic spheres and finite planes. Empty for an empty scene.
Aabb sceneBounds(const Scene& scene);
/// The same for the mesh instances and spheres only (what `--fit` scales).
Aabb meshAndSphereBounds(const Scene& scene);

/// Frames `box`: the target at its centre, the eye along `direction` from it, far enough that
/// the box's bounding sphere fits cam.fovy (with 5 % to spare), and the near and far planes
/// around the box as seen from the eye. `eye`, if given, places the eye there instead (near and
/// far still fit the box). The diagonal is measured in double, so a box with coordinates near
/// 1e30 (whose squared diagonal overflows a float) is framed too. Throws prism::Error for a zero
/// direction.
void frameBox(Camera& cam, const Aabb& box, const Vec3& direction = {0, 0, 1}, const std::optional<Vec3>& eye = {});

/// The light a scene without lights gets: directional, from over the viewer's right shoulder
/// (direction u / 2 + v + w of the camera frame), white.
Light defaultLight(const Camera& cam);

/// A glTF camera as the scene's camera: the node's origin is the eye, it looks down its -z
/// with +y up; near from the file (or `nearPlane` when given), far from the file or, for an
/// infinite projection, beyond `box` as seen from the eye.
void applyImportedCamera(Camera& cam, const ImportedCamera& camera, const Aabb& box,
                         const std::optional<float>& nearPlane = {});

/// KHR_lights_punctual lights as OpenGL lights: the colour times the intensity, divided by the
/// largest intensity in the file (so the brightest light has its full colour; glTF's photometric
/// units have no fixed-function equivalent); point and spot lights unattenuated, as OpenGL's
/// default; a spot's cutoff is its outer cone angle.
std::vector<Light> importedLights(const std::vector<ImportedLight>& lights);

}  // namespace prism
