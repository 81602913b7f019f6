// prism/geometry/primitives.h -- built-in meshes with normals and texture coordinates.
//
// All primitives wind counter-clockwise seen from outside (OpenGL front faces), store unit
// outward normals, and use the texture convention of the whole project: t = 0 is the bottom row
// of the image. Round shapes go around the +y axis with the angle
//     theta = pi + atan2(x, z)   in [0, 2 pi),
// so theta = 0 (s = 0, the seam) faces -z, and s = 0.5 faces +z (the default camera): seen from
// the front, s increases to the right. Seam vertices are duplicated so s runs to 1.
#pragma once

#include "prism/geometry/mesh.h"

namespace prism {

/// A UV sphere centred at the origin, poles on the y axis. `slices` >= 3 around y, `stacks` >= 2
/// from pole to pole. Spherical mapping s = theta / 2pi, t = 1 - phi / pi (phi from +y). Each pole
/// has one vertex per slice with s at the slice's middle, so the pole shows no twisted fan.
/// Triangles: 2 * slices * (stacks - 1).
Mesh uvSphere(float radius = 1, int slices = 32, int stacks = 16);

/// A cylinder of the given radius around the y axis from y = 0 to y = height. Cylindrical
/// mapping on the side: s = theta / 2pi, t = y / height. Caps (planar mapping s = 0.5 + x / 2r,
/// t = 0.5 - z / 2r on the top, t = 0.5 + z / 2r on the bottom, so neither is mirrored seen from
/// outside) have their own vertices with normals +-y. Triangles: 2 * slices (+ 2 * slices caps).
Mesh cylinder(float radius = 1, float height = 2, int slices = 32, bool caps = true);

/// A cone with its base circle (radius) at y = 0 and its apex at y = height. Side mapping as the
/// cylinder's; the apex has one vertex per slice (normal and s of the slice's middle). The
/// optional base cap is mapped as the cylinder's bottom cap. Triangles: slices (+ slices cap).
Mesh cone(float radius = 1, float height = 2, int slices = 32, bool cap = true);

/// A square in the xz plane, centred at the origin, normal +y, `divisions` x `divisions` quads.
/// s runs 0..repeat along +x, t runs 0..repeat along -z (seen from above with -z up, the texture
/// is upright). Triangles: 2 * divisions^2.
Mesh plane(float halfSize = 1, float repeat = 1, int divisions = 1);

/// An axis-aligned cube centred at the origin: 24 vertices (4 per face), per-face normals, each
/// face mapped to the whole [0, 1]^2, upright and not mirrored seen from outside (side faces have
/// t up along +y; the top face has t up along -z, the bottom along +z). 12 triangles.
Mesh cube(float halfSize = 1);

/// A torus around the y axis: the tube's centre circle has radius R (majorRadius) in the xz
/// plane, the tube radius r (minorRadius). `slices` segments around the y axis, `rings` segments
/// around the tube. s = theta / 2pi, t = psi / 2pi with psi the angle around the tube (0 at the
/// outer equator, increasing upwards). Both seams duplicated. Triangles: 2 * slices * rings.
Mesh torus(float majorRadius = 1, float minorRadius = 0.25f, int slices = 48, int rings = 24);

}  // namespace prism
