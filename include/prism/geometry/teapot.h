// prism/geometry/teapot.h -- the Utah teapot, tessellated from its 32 bicubic Bezier patches.
//
// Martin Newell's 1975 data set (public domain): 306 control points, 32 patches of 4 x 4 in eight
// parts (rim, upper and lower body, handle, spout, lid knob, lid, bottom). The classic data is
// z-up; prism rotates it to +y up (x, y, z) -> (x, z, -y), a proper rotation, so handedness is
// kept. It is about 6.4 units wide (spout to handle), 3.15 high, standing on y = 0.
#pragma once

#include <string>
#include <vector>

#include "prism/geometry/patch.h"

namespace prism {

inline constexpr int kTeapotPatchCount = 32;
inline constexpr int kTeapotPointCount = 306;

/// The 32 patches, y up, every one oriented so that S_u x S_v points out of the teapot.
std::vector<BezierPatch> teapotPatches();
/// The part of the teapot that patch i (0..31) belongs to ("rim", "body", "handle", ...).
std::string teapotPartName(int patch);
/// Whether patch i's u direction was reversed to make its normals point outwards.
bool teapotPatchFlipped(int patch);

/// The teapot as a mesh: every patch an n x n grid (n = subdivisions >= 1), exact normals,
/// (u, v) texture coordinates per patch, CCW front faces outward. The slivers at the lid's and
/// the bottom's poles are dropped: 32 * 2 n^2 - 8 n triangles.
Mesh teapot(int subdivisions);

}  // namespace prism
