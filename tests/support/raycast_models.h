// Test-only meshes for the ray caster: generated closed meshes (real models come from
// prism::loadMesh).
#pragma once

#include <cstdint>
#include <vector>

#include "prism/geometry/mesh.h"

namespace prism::test {

/// The closed unit cube [-1, 1]^3: 8 shared vertices, 12 triangles, counter-clockwise outside.
Mesh closedCube();
/// A closed UV sphere with `slices` x `stacks` quads (poles are single shared vertices), radius
/// 1 + bump sin(7 theta) sin(5 phi): every edge is shared by exactly two triangles.
Mesh closedSphere(int slices, int stacks, float bump = 0.0f);

/// The 3 corners of every triangle, in order (Bvh::build's input).
std::vector<Vec3> corners(const Mesh& mesh);

}  // namespace prism::test
