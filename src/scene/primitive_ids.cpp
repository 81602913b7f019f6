#include "prism/scene/primitive_ids.h"

#include <algorithm>

#include "prism/util/error.h"

namespace prism {

PrimitiveIds primitiveIds(const Scene& scene) { return primitiveIds(scene, {}); }

PrimitiveIds primitiveIds(const Scene& scene, std::span<const std::size_t> meshTriangles) {
    PRISM_CHECK(meshTriangles.empty() || meshTriangles.size() == scene.meshes.size());
    PrimitiveIds ids;
    std::int64_t next = 0;
    ids.firstOfMesh.reserve(scene.meshes.size());
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshInstance& inst = scene.meshes[i];
        if (inst.firstId >= 0) next = inst.firstId;
        ids.firstOfMesh.push_back(next);
        if (!meshTriangles.empty()) next += std::int64_t(meshTriangles[i]);
        else if (inst.mesh) next += std::int64_t(inst.mesh->triangleCount());
    }
    if (scene.firstAnalyticId >= 0) next = scene.firstAnalyticId;
    ids.firstSphere = next;
    next += std::int64_t(scene.spheres.size());
    ids.firstPlane = next;
    next += std::int64_t(scene.planes.size());
    ids.count = next;
    return ids;
}

std::int32_t objectOfPrimitive(const PrimitiveIds& ids, std::int32_t primitive) {
    const std::int64_t p = primitive;
    if (p < 0 || p >= ids.count) return primitive;
    const std::int64_t meshes = std::int64_t(ids.firstOfMesh.size());
    if (p >= ids.firstPlane) return std::int32_t(meshes + (ids.firstPlane - ids.firstSphere) + (p - ids.firstPlane));
    if (p >= ids.firstSphere) return std::int32_t(meshes + (p - ids.firstSphere));
    // The last mesh whose first id is <= p (instances with no triangles share a first id with
    // the next one and are skipped: upper_bound finds the last of equal firsts).
    const auto it = std::upper_bound(ids.firstOfMesh.begin(), ids.firstOfMesh.end(), p);
    return std::int32_t(std::distance(ids.firstOfMesh.begin(), it) - 1);
}

void objectIds(const Scene& scene, const std::vector<std::int32_t>& triangleIds, std::vector<std::int32_t>& objects) {
    const PrimitiveIds ids = primitiveIds(scene);
    objects.resize(triangleIds.size());
    // Neighbouring pixels mostly see the same object: remember the last range found.
    std::int32_t lastId = -1, lastObject = -1;
    for (std::size_t i = 0; i < triangleIds.size(); ++i) {
        const std::int32_t id = triangleIds[i];
        if (id != lastId) {
            lastId = id;
            lastObject = objectOfPrimitive(ids, id);
        }
        objects[i] = lastObject;
    }
}

}  // namespace prism
