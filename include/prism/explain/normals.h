// prism/explain/normals.h -- `prism explain normals`'s mesh and JSON, for every shell: the CLI
// prints the JSON (--json), the Python package returns it as a dict (prism.explain_normals).
#pragma once

#include <cstdint>
#include <string>

#include "prism/geometry/mesh.h"
#include "prism/geometry/normals.h"

namespace prism {

/// The mesh `--mesh NAME` names: a built-in (cube, sphere, cylinder, cone, torus, plane) or a
/// mesh file read without computing missing normals (so its own normals, if any, show).
/// Throws prism::Error for a file that cannot be read.
Mesh explainNormalsMesh(const std::string& name);

/// The JSON document of `prism explain normals --mesh NAME --vertex N [--weight] [--no-weld]
/// --json` for `mesh` (named `name`): "mesh", "vertex", "position", "weighting", "weld",
/// "welded", "faces" (each with triangle, corners, corner, face_normal, area, angle, weight),
/// "sum", "total_weight", "fallback", "normal", "computeVertexNormals" (what the library's
/// computeVertexNormals gives) and "stored_normal" when the mesh has its own normals.
/// Throws prism::UsageError for a vertex the mesh does not have. Indented by `indent` spaces.
std::string explainNormalsJson(const Mesh& mesh, const std::string& name, std::uint32_t vertex,
                               NormalWeighting weighting, bool weld, int indent = 2);

/// The vertex check both shells make: throws prism::UsageError naming the mesh's vertex range.
void requireVertex(const Mesh& mesh, const std::string& name, long long vertex);

}  // namespace prism
