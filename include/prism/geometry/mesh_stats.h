// prism/geometry/mesh_stats.h -- what a mesh holds and what is wrong with it (`prism info`).
#pragma once

#include <cstddef>

#include "prism/geometry/mesh.h"

namespace prism {

struct MeshStats {
    std::size_t vertices = 0;
    std::size_t triangles = 0;
    std::size_t materials = 0;
    Aabb bounds;                          ///< over all positions (finite or not)
    bool hasNormals = false, hasUvs = false, hasColors = false;

    // Problems found. A renderer copes with all of them; `prism info` reports them.
    std::size_t indexCountNotMultipleOf3 = 0;  ///< 0, or indices.size() % 3
    std::size_t outOfRangeIndices = 0;         ///< indices >= vertices
    std::size_t badArraySizes = 0;             ///< normals/uvs/colors/materialIds of wrong length
    std::size_t badMaterialIds = 0;            ///< materialIds outside [0, materials)
    std::size_t nonFinitePositions = 0;        ///< NaN or infinite coordinates
    std::size_t degenerateTriangles = 0;       ///< a repeated index or zero area
    std::size_t zeroLengthNormals = 0;         ///< stored normals of length < 1e-6 (or NaN)
    std::size_t unreferencedVertices = 0;      ///< vertices no triangle uses
    std::size_t duplicatePositions = 0;        ///< vertices - distinct positions
    // Topology after welding vertices by exact position.
    std::size_t boundaryEdges = 0;             ///< edges used by one triangle
    std::size_t nonManifoldEdges = 0;          ///< edges used by three or more triangles

    /// True when nothing of the "problems" part is set (boundary edges are not a problem: an
    /// open mesh is legal).
    bool clean() const;
};

/// Counts, bounds and problems of a mesh; never throws, whatever the mesh holds.
MeshStats stats(const Mesh& mesh);

}  // namespace prism
