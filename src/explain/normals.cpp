#include "prism/explain/normals.h"

#include <nlohmann/json.hpp>

#include "prism/geometry/primitives.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"

namespace prism {

namespace {

template <typename V>
nlohmann::json normalsVecJson(const V& v, int n) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < n; ++i) a.push_back(v[i]);
    return a;
}

}  // namespace

Mesh explainNormalsMesh(const std::string& name) {
    if (name == "cube") return cube();
    if (name == "sphere") return uvSphere();
    if (name == "cylinder") return cylinder();
    if (name == "cone") return cone();
    if (name == "torus") return torus();
    if (name == "plane") return plane();
    ImportOptions options;
    options.computeMissingNormals = false;  // show the file's own normals, if any
    return loadMesh(name, options);
}

void requireVertex(const Mesh& mesh, const std::string& name, long long vertex) {
    if (vertex < 0 || std::size_t(vertex) >= mesh.positions.size())
        throw UsageError("--vertex " + std::to_string(vertex) + ": " + name + " has " +
                         std::to_string(mesh.positions.size()) + " vertices (0.." +
                         std::to_string(mesh.positions.empty() ? 0 : mesh.positions.size() - 1) + ")");
}

std::string explainNormalsJson(const Mesh& mesh, const std::string& name, std::uint32_t v, NormalWeighting weighting,
                               bool weld, int indent) {
    requireVertex(mesh, name, v);
    const VertexNormalExplanation e = explainVertexNormal(mesh, v, weighting, weld);
    Mesh computed = mesh;
    computeVertexNormals(computed, weighting, weld);
    nlohmann::json j;
    j["mesh"] = name;
    j["vertex"] = v;
    j["position"] = normalsVecJson(mesh.positions[v], 3);
    j["weighting"] = weighting == NormalWeighting::Area ? "area" : "angle";
    j["weld"] = weld;
    j["welded"] = e.welded;
    nlohmann::json faces = nlohmann::json::array();
    for (const auto& t : e.terms)
        faces.push_back({{"triangle", t.triangle}, {"corners", {t.corners[0], t.corners[1], t.corners[2]}},
                         {"corner", t.corner}, {"face_normal", normalsVecJson(t.faceNormal, 3)}, {"area", t.area},
                         {"angle", t.angle}, {"weight", t.weight}});
    j["faces"] = faces;
    j["sum"] = normalsVecJson(e.sum, 3);
    j["total_weight"] = e.totalWeight;
    j["fallback"] = e.fallback;
    j["normal"] = normalsVecJson(e.normal, 3);
    j["computeVertexNormals"] = normalsVecJson(computed.normals[v], 3);
    if (mesh.normals.size() == mesh.positions.size()) j["stored_normal"] = normalsVecJson(mesh.normals[v], 3);
    return j.dump(indent);
}

}  // namespace prism
