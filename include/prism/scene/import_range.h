// prism/scene/import_range.h -- one range of a mesh file's triangles, read without holding the
// whole mesh: each process of a sort-last render (docs/DISTRIBUTED.md) loads only its share.
//
// Formats: binary PLY (both byte orders; src/scene/import_ply_range.cpp says how a process
// finds its faces and its vertices' normals) and binary STL, described here. ASCII PLY and
// STL, OBJ and glTF are read whole (loadMesh).
//
// Binary STL: fixed 50-byte records, so a range is one seek away. The triangles of
// the range are read directly; the vertex normals, which prism computes from every triangle
// around a vertex (computeVertexNormals, welded by position), need the triangles of other
// ranges that touch the range's vertices, so the file is also streamed once in bounded pieces,
// adding only those triangles to the range's sums, in file order, as loadMesh would. Memory is
// the range's (its vertices, triangles and sums) plus one read buffer, not the file's.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "prism/geometry/mesh.h"
#include "prism/math/ray.h"
#include "prism/scene/import.h"

namespace prism {

/// The triangle count of a mesh file that loadMeshRange can read by ranges, from its header
/// alone (binary STL) or its header and a scan of its face counts (binary PLY); nullopt for one
/// it cannot (ASCII STL or PLY, the other formats), which loadMesh reads whole. Throws
/// prism::Error for a file that cannot be opened (and a PLY header loadMesh refuses).
std::optional<std::size_t> rangeReadableTriangles(const std::string& path, const ImportOptions& options = {});

/// A range of a mesh file's triangles, and what only the whole file tells.
struct MeshFileRange {
    /// triangleRange(loadMesh(path, options), begin, end), byte for byte: the range's vertices
    /// in the whole mesh's order (first appearance in the file), their positions and normals,
    /// the triangles' indices into them.
    Mesh mesh;
    std::size_t fileTriangles = 0;  ///< the whole file's
    Aabb fileBounds;                ///< of every vertex of the file (framing a camera on it)
    /// What the read took from the file and the largest piece of it held at once: a process
    /// streams the file, it never holds it.
    std::size_t bytesRead = 0, largestBuffer = 0;
};

/// Reads triangles [begin, end) of `path` (rangeReadableTriangles must have said yes). Checks
/// the whole file as loadMesh does (its triangle count against options.maxTriangles, every
/// vertex finite), with loadMesh's messages. Throws prism::Error.
MeshFileRange loadMeshRange(const std::string& path, std::size_t begin, std::size_t end,
                            const ImportOptions& options = {});

}  // namespace prism
