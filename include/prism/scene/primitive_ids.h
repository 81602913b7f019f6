// prism/scene/primitive_ids.h -- the numbering of a scene's primitives that the triangle id AOV
// (Framebuffer::triangleId) reports, the same in both renderers.
//
// Ids count the scene's surfaces in the order the Scene holds them:
//   mesh triangles:  firstOfMesh[i] + t for triangle t of Scene::meshes[i] (the meshes' triangle
//                    counts summed in order; an instance without a mesh counts 0), i.e. a global
//                    index into the scene's triangle list;
//   spheres:         firstSphere + i for Scene::spheres[i], one id for the whole sphere (the
//                    rasterizer's tessellated triangles all carry it);
//   planes:          firstPlane + j for Scene::planes[j], one id per plane.
// MeshInstance::firstId and Scene::firstAnalyticId, where set (>= 0), restart the count there: a
// part of a larger scene keeps the whole scene's ids.
// Nothing drawn is Framebuffer::kAovNoPrimitive (-1); lines (polylines, curves, wireframe edges)
// are Framebuffer::kAovLine (-2) where they write depth.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "prism/scene/scene.h"

namespace prism {

struct PrimitiveIds {
    std::vector<std::int64_t> firstOfMesh;  ///< one per Scene::meshes entry
    std::int64_t firstSphere = 0, firstPlane = 0;
    std::int64_t count = 0;  ///< ids in use: 0 .. count - 1 (one past the last object's ids)
};

PrimitiveIds primitiveIds(const Scene& scene);
/// The same with mesh i counted as meshTriangles[i] triangles, whatever its instance holds
/// (a scene whose meshes are not all read yet: SceneFile::rangeMeshes). Empty: as above.
PrimitiveIds primitiveIds(const Scene& scene, std::span<const std::size_t> meshTriangles);

/// The object an id of the triangle id AOV belongs to, for instance masks in one pass: mesh
/// instance i (Scene::meshes[i]) for its triangles' ids, then meshes.size() + j for sphere j and
/// meshes.size() + spheres.size() + k for plane k. kAovNoPrimitive (-1) and kAovLine (-2) map to
/// themselves; so does an id outside 0 .. count - 1 (which no renderer writes).
std::int32_t objectOfPrimitive(const PrimitiveIds& ids, std::int32_t primitive);
/// objectOfPrimitive for every pixel of a triangle id plane, into `objects` (resized to match).
/// An instance without triangles is never found (no id points to it).
void objectIds(const Scene& scene, const std::vector<std::int32_t>& triangleIds, std::vector<std::int32_t>& objects);

/// The largest id count the id AOV holds (its storage is int32).
constexpr std::int64_t kMaxPrimitiveIds = std::int64_t(1) << 31;
/// (A PFM id file holds ids below Framebuffer::kAovMaxExactId = 2^24 exactly; see image_io.h.)

}  // namespace prism
