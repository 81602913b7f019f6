// Warnings about legal but awkward input (prism/scene/warnings.h).
#include "prism/scene/warnings.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "prism/geometry/mesh_stats.h"

namespace prism {

namespace {

/// Vertices equal in every attribute to an earlier one (position, normal, uv, colour): pure
/// redundancy. (Equal positions alone are normal: a cube's corners, a sphere's seam.)
std::size_t exactDuplicates(const Mesh& m) {
    std::set<std::vector<float>> seen;
    std::size_t dup = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        std::vector<float> key{m.positions[i].x, m.positions[i].y, m.positions[i].z};
        if (i < m.normals.size()) key.insert(key.end(), {m.normals[i].x, m.normals[i].y, m.normals[i].z});
        if (i < m.uvs.size()) key.insert(key.end(), {m.uvs[i].x, m.uvs[i].y});
        if (i < m.colors.size()) key.insert(key.end(), {m.colors[i].x, m.colors[i].y, m.colors[i].z});
        if (!seen.insert(std::move(key)).second) ++dup;
    }
    return dup;
}

}  // namespace

/// Legal but awkward input: counted, printed as one line ("prism: 5 warnings (3 degenerate
/// triangles, 2 duplicated vertices)"), and the image is still rendered.
std::string warningSummary(const Scene& scene, const std::vector<std::string>& importWarnings) {
    std::vector<std::pair<std::size_t, std::string>> items;
    std::size_t degenerate = 0, zeroNormals = 0, duplicates = 0, behind = 0, huge = 0;
    std::set<const Mesh*> seen;
    const Camera& cam = scene.camera;
    const Vec3 gaze = normalize(cam.target - cam.eye);
    bool inside = false;
    for (const auto& inst : scene.meshes) {
        if (seen.insert(inst.mesh.get()).second) {
            const MeshStats st = stats(*inst.mesh);
            degenerate += st.degenerateTriangles;
            zeroNormals += st.zeroLengthNormals;
            if (inst.fromFile) duplicates += exactDuplicates(*inst.mesh);
        }
        Aabb box;
        for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
        if (box.empty()) continue;
        const Vec3 lo = box.lo, hi = box.hi;
        if (std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x), std::fabs(hi.y), std::fabs(hi.z)}) > 1e15f)
            ++huge;
        if (cam.eye.x > lo.x && cam.eye.x < hi.x && cam.eye.y > lo.y && cam.eye.y < hi.y && cam.eye.z > lo.z && cam.eye.z < hi.z)
            inside = true;
        // Behind the camera: every corner of the box on the far side of the eye's plane.
        bool allBehind = true;
        for (int c = 0; c < 8 && allBehind; ++c) {
            const Vec3 corner{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
            allBehind = dot(corner - cam.eye, gaze) < 0;
        }
        if (allBehind) ++behind;
    }
    if (degenerate) items.push_back({degenerate, "degenerate triangle"});
    if (zeroNormals) items.push_back({zeroNormals, "zero-length normal"});
    if (duplicates) items.push_back({duplicates, "duplicated vertex"});
    if (behind) items.push_back({behind, "object behind the camera"});
    if (huge) items.push_back({huge, "object with coordinates beyond 1e15"});
    if (inside) items.push_back({1, "camera inside an object's bounds"});
    if (cam.orthoHalfHeight <= 0 && cam.near > 0 && cam.far / cam.near > 1e6f)
        items.push_back({1, "far / near ratio over 1e6 (depth precision is lost)"});
    if (!importWarnings.empty()) items.push_back({importWarnings.size(), "importer warning"});
    std::size_t total = 0;
    std::string list;
    for (const auto& [n, what] : items) {
        total += n;
        list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + what;
        if (n != 1 && what == "duplicated vertex") list.replace(list.size() - 6, 6, "vertices");
        else if (n != 1) list += what.back() == 'x' ? "es" : "s";
    }
    if (!total) return "";
    return "prism: " + std::to_string(total) + (total == 1 ? " warning (" : " warnings (") + list + ")";
}

}  // namespace prism
