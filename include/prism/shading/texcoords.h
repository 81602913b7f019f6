// prism/shading/texcoords.h -- generated texture coordinates: spherical and cylindrical
// projection of any mesh about a chosen centre and axis, with the seam and the poles handled.
//
// The frame: `axis` points to the north pole (t grows towards +axis); `seam` is a direction
// (its part perpendicular to the axis is used) where s = 0 = 1. theta is the angle about the
// axis from `seam`, counter-clockwise seen from +axis (right-handed about the axis), so the
// texture reads unmirrored from outside. With the defaults (axis +y, seam -z) the seam is at
// the back and s = 0.5 faces +z, the default camera.
//   spherical:   s = theta / 2 pi,  t = 1 - phi / pi  (phi = angle from +axis)
//   cylindrical: s = theta / 2 pi,  t = (p - center) . axis / height
// `clockwise` counts theta the other way (seen from +axis): the textbook's spherical mapping
// theta = atan2(z, x) about +y is axis +y, seam +x, clockwise (it reads mirrored from outside;
// prism's default gives s_prism = (3/4 - s_course) mod 1, the same t).
#pragma once

#include <cmath>

#include "prism/geometry/mesh.h"

namespace prism {

struct UvFrame {
    Vec3 center{0, 0, 0};  ///< the sphere's centre; the cylinder's bottom centre
    Vec3 axis{0, 1, 0};    ///< towards t = 1 (need not be unit length)
    Vec3 seam{0, 0, -1};   ///< where s = 0; must not be parallel to axis
    bool clockwise = false;  ///< theta clockwise seen from +axis (the course's atan2(z, x))
};
/// The frame of the course's spherical mapping: theta = atan2(z - cz, x - cx), s = theta / 2 pi
/// (in [0, 1)), t = 1 - phi / pi with phi from +y.
inline UvFrame courseSphereFrame(const Vec3& center = {0, 0, 0}) { return {center, {0, 1, 0}, {1, 0, 0}, true}; }

/// (s, t) of one point, no seam or pole handling (s in [0, 1), t in [0, 1]). The ray caster
/// uses these for analytic spheres per hit.
Vec2 sphericalUV(const Vec3& p, const UvFrame& frame = {});
Vec2 cylindricalUV(const Vec3& p, const UvFrame& frame = {}, float height = 1);

/// Writes spherical texture coordinates into mesh.uvs (replacing any). Triangles that straddle
/// the seam (s range > 1/2) get their low-s corners moved up by 1 on duplicated vertices, so s
/// runs on to 1 instead of back through the whole texture. Corners on the axis (the poles, where
/// theta is undefined) get the mean s of their triangle's other corners, on a vertex duplicated
/// per triangle, so a pole fan shows no twisted wedge. Other attributes are copied onto the
/// duplicates; indices are rewritten; the original vertices stay (a pole's original may end up
/// unused). Throws Error for an axis of zero length or a seam parallel to it.
void generateSphericalUVs(Mesh& mesh, const UvFrame& frame = {});

/// Cylindrical coordinates, the same seam and axis handling (cap centres lie on the axis).
/// height > 0: t = ((p - center) . axis) / height; height <= 0: t spans the mesh's extent along
/// the axis, 0 at its lowest point, 1 at its highest.
void generateCylindricalUVs(Mesh& mesh, const UvFrame& frame = {}, float height = 0);

/// A difference of two texture coordinates across a seam, brought back to the short way round
/// in s (ds in [-1/2, 1/2]): for derivatives of generated coordinates (the ray caster's
/// differentials on an analytic sphere), so the level of detail does not explode at the seam.
inline Vec2 seamAwareDelta(Vec2 d) { return {d.x - std::round(d.x), d.y}; }

}  // namespace prism
