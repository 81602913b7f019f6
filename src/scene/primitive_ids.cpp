#include "prism/scene/primitive_ids.h"

namespace prism {

PrimitiveIds primitiveIds(const Scene& scene) {
    PrimitiveIds ids;
    std::int64_t next = 0;
    ids.firstOfMesh.reserve(scene.meshes.size());
    for (const MeshInstance& inst : scene.meshes) {
        if (inst.firstId >= 0) next = inst.firstId;
        ids.firstOfMesh.push_back(next);
        if (inst.mesh) next += std::int64_t(inst.mesh->triangleCount());
    }
    if (scene.firstAnalyticId >= 0) next = scene.firstAnalyticId;
    ids.firstSphere = next;
    next += std::int64_t(scene.spheres.size());
    ids.firstPlane = next;
    next += std::int64_t(scene.planes.size());
    ids.count = next;
    return ids;
}

}  // namespace prism
