// prism info FILE: what a mesh or scene file holds (counts, bounds, attributes, materials) and
// the problems found in it, as text or JSON.
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "prism/geometry/mesh_stats.h"
#include "prism/scene/import.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"

namespace prism::cli {

namespace {

const char* kInfoHelp = R"HELP(usage: prism info FILE [--json] [--strict] [--allow-outside-paths]

Tells what a mesh file (.obj, .ply, .stl, .gltf, .glb) or a scene file (.json) holds: counts
of vertices, triangles, materials and textures, the bounding box, which vertex attributes are
present (normals, texture coordinates, colours), the materials, and the problems found:
degenerate triangles, zero-length normals, non-manifold edges, unused vertices, out-of-range
indices, non-finite coordinates. For a scene file, the same for every object, plus the camera,
lights and render settings. Normals are reported as the file has them (none are computed).

options:
  --json      print the same as JSON
  --strict    exit with status 1 when a problem is found (for scripts and CI)
  --allow-outside-paths  let files name files outside their own folder (as prism render's flag)

exit status: 0 (1 with --strict and a problem found), 1 when the file cannot be read,
2 for a bad command line.

examples:
  prism info /usr/share/assimp/models/PLY/Wuson.ply
  prism info scene.json --json
  prism info model.obj --strict && echo clean
)HELP";

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x, v.y, v.z}); }
std::string fmt(float v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v == 0 ? 0.0f : v);
    return buf;
}
std::string fmt(const Vec3& v) {
    std::string s = "(";  // appended step by step: GCC 12 warns falsely on "(" + std::string (-Wrestrict)
    s += fmt(v.x);
    s += ", ";
    s += fmt(v.y);
    s += ", ";
    s += fmt(v.z);
    s += ")";
    return s;
}

struct Problem {
    const char* key;   ///< the JSON key
    const char* what;  ///< the text, after the count
    std::size_t count;
};

/// The problems found in a mesh; zero counts are left out. Boundary edges (an open mesh) and
/// vertices sharing a position (split at seams) are legal, so they are reported as topology.
std::vector<Problem> problems(const MeshStats& s) {
    const Problem all[] = {
        {"index_count_not_multiple_of_3", "index count not a multiple of 3 (left over)", s.indexCountNotMultipleOf3},
        {"out_of_range_indices", "indices past the last vertex", s.outOfRangeIndices},
        {"bad_array_sizes", "attribute arrays of the wrong length", s.badArraySizes},
        {"bad_material_ids", "material ids out of range", s.badMaterialIds},
        {"non_finite_positions", "positions with NaN or infinite coordinates", s.nonFinitePositions},
        {"degenerate_triangles", "degenerate triangles (repeated vertex or zero area)", s.degenerateTriangles},
        {"zero_length_normals", "zero-length normals", s.zeroLengthNormals},
        {"non_manifold_edges", "non-manifold edges (shared by 3 or more triangles)", s.nonManifoldEdges},
        {"unreferenced_vertices", "vertices no triangle uses", s.unreferencedVertices},
    };
    std::vector<Problem> found;
    for (const Problem& p : all)
        if (p.count) found.push_back(p);
    return found;
}

json materialJson(const Material& m, const std::string& texture) {
    json j = {{"ambient", vec(m.ambient)},   {"diffuse", vec(m.diffuse)},     {"specular", vec(m.specular)},
              {"emission", vec(m.emission)}, {"shininess", m.shininess}};
    if (m.reflectivity) j["reflectivity"] = m.reflectivity;
    if (m.transparency) j["transparency"] = m.transparency;
    if (!texture.empty()) j["texture"] = texture;
    return j;
}
std::string materialText(const Material& m, const std::string& texture) {
    std::string s = "diffuse " + fmt(m.diffuse) + " ambient " + fmt(m.ambient) + " specular " + fmt(m.specular) +
                    " shininess " + fmt(m.shininess);
    if (m.emission.x || m.emission.y || m.emission.z) s += " emission " + fmt(m.emission);
    if (!texture.empty()) s += " texture " + texture;
    return s;
}

std::size_t textureCount(const Mesh& mesh) {
    std::size_t n = 0;
    for (const auto& t : mesh.textureFiles) n += !t.empty();
    return n;
}

/// Everything about one mesh (its own coordinates).
json meshJson(const Mesh& mesh) {
    const MeshStats s = stats(mesh);
    json j;
    j["vertices"] = s.vertices;
    j["triangles"] = s.triangles;
    j["materials"] = s.materials;
    j["textures"] = textureCount(mesh);
    if (s.bounds.empty()) j["bounds"] = nullptr;
    else j["bounds"] = {{"min", vec(s.bounds.lo)}, {"max", vec(s.bounds.hi)}, {"size", vec(s.bounds.diagonal())}};
    j["attributes"] = {{"normals", s.hasNormals}, {"uvs", s.hasUvs}, {"colors", s.hasColors}};
    json mats = json::array();
    for (std::size_t i = 0; i < mesh.materials.size(); ++i)
        mats.push_back(materialJson(mesh.materials[i], i < mesh.textureFiles.size() ? mesh.textureFiles[i] : ""));
    j["material_list"] = mats;
    j["topology"] = {{"boundary_edges", s.boundaryEdges},
                     {"closed", s.boundaryEdges == 0 && s.nonManifoldEdges == 0 && s.triangles > 0},
                     {"shared_positions", s.duplicatePositions}};
    json probs = json::object();
    for (const Problem& p : problems(s)) probs[p.key] = p.count;
    j["problems"] = probs;
    return j;
}

void printMesh(const Mesh& mesh, const std::string& indent) {
    const MeshStats s = stats(mesh);
    const char* in = indent.c_str();
    std::printf("%svertices:    %zu\n", in, s.vertices);
    std::printf("%striangles:   %zu\n", in, s.triangles);
    std::printf("%smaterials:   %zu\n", in, s.materials);
    std::printf("%stextures:    %zu\n", in, textureCount(mesh));
    if (s.bounds.empty()) std::printf("%sbounds:      empty\n", in);
    else
        std::printf("%sbounds:      min %s max %s size %s\n", in, fmt(s.bounds.lo).c_str(), fmt(s.bounds.hi).c_str(),
                    fmt(s.bounds.diagonal()).c_str());
    std::string attrs = "positions";
    if (s.hasNormals) attrs += ", normals";
    if (s.hasUvs) attrs += ", uvs";
    if (s.hasColors) attrs += ", colors";
    std::printf("%sattributes:  %s\n", in, attrs.c_str());
    for (std::size_t i = 0; i < mesh.materials.size(); ++i)
        std::printf("%s  material %zu: %s\n", in, i,
                    materialText(mesh.materials[i], i < mesh.textureFiles.size() ? mesh.textureFiles[i] : "").c_str());
    const bool closed = s.boundaryEdges == 0 && s.nonManifoldEdges == 0 && s.triangles > 0;
    std::printf("%stopology:    %s, %zu boundary edges, %zu vertices share a position with another\n", in,
                closed ? "closed" : "open", s.boundaryEdges, s.duplicatePositions);
    const auto found = problems(s);
    if (found.empty()) std::printf("%sproblems:    none\n", in);
    else {
        std::printf("%sproblems:\n", in);
        for (const Problem& p : found) std::printf("%s  %zu %s\n", in, p.count, p.what);
    }
}

const char* shadeName(ShadeMode m) { return m == ShadeMode::Flat ? "flat" : m == ShadeMode::Phong ? "phong" : "gouraud"; }

int infoMesh(const std::string& path, bool asJson, bool strict, bool allowOutside) {
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.allowOutsidePaths = allowOutside;
    opt.computeMissingNormals = false;
    opt.warnings = &warnings;
    const Mesh mesh = loadMesh(path, opt);
    const bool bad = !problems(stats(mesh)).empty();
    if (asJson) {
        json j = meshJson(mesh);
        j["file"] = path;
        j["kind"] = "mesh";
        j["warnings"] = warnings;
        std::puts(j.dump(2).c_str());
    } else {
        std::printf("%s: mesh\n", path.c_str());
        printMesh(mesh, "  ");
        for (const auto& w : warnings) std::printf("  warning: %s\n", w.c_str());
    }
    return strict && bad ? 1 : 0;
}

int infoScene(const std::string& path, bool asJson, bool strict, bool allowOutside) {
    SceneLimits limits;
    limits.allowOutsidePaths = allowOutside;
    const SceneFile file = loadSceneFile(path, limits);
    const Scene& scene = file.scene;
    std::size_t vertices = 0, triangles = 0;
    bool bad = false;
    Aabb world;
    json objects = json::array();
    for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
        const MeshInstance& inst = scene.meshes[i];
        json o = meshJson(*inst.mesh);
        o["type"] = "mesh";
        o["index"] = i;
        o["material"] = inst.material;
        Aabb box;
        for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
        world.extend(box);
        o["world_bounds"] = box.empty() ? json(nullptr) : json{{"min", vec(box.lo)}, {"max", vec(box.hi)}};
        vertices += inst.mesh->positions.size();
        triangles += inst.mesh->triangleCount();
        bad = bad || !o["problems"].empty();
        objects.push_back(o);
    }
    for (std::size_t i = 0; i < scene.spheres.size(); ++i) {
        const Sphere& s = scene.spheres[i];
        world.extend(s.center - Vec3(s.radius));
        world.extend(s.center + Vec3(s.radius));
        objects.push_back({{"type", "sphere"}, {"index", i}, {"center", vec(s.center)}, {"radius", s.radius},
                           {"material", s.material}});
    }
    for (std::size_t i = 0; i < scene.planes.size(); ++i) {
        const Plane& p = scene.planes[i];
        objects.push_back({{"type", "plane"}, {"index", i}, {"point", vec(p.point)}, {"normal", vec(p.normal)},
                           {"half_size", p.halfSize}, {"material", p.material}});
    }
    for (std::size_t i = 0; i < scene.polylines.size(); ++i)
        objects.push_back({{"type", "polyline"}, {"index", i}, {"points", scene.polylines[i].points.size()}});

    const Camera& c = scene.camera;
    const RenderSettings& st = file.settings;
    if (asJson) {
        json j;
        j["file"] = path;
        j["kind"] = "scene";
        j["renderer"] = file.renderer == RendererKind::Raycast ? "raycast" : "raster";
        j["render"] = {{"width", st.width}, {"height", st.height}, {"shade", shadeName(st.shade)}, {"samples", st.samples}};
        j["camera"] = {{"eye", vec(c.eye)}, {"target", vec(c.target)}, {"up", vec(c.up)}, {"fovy", c.fovy},
                       {"near", c.near}, {"far", c.far}, {"ortho", c.orthoHalfHeight}};
        j["lights"] = scene.lights.size();
        j["materials"] = scene.materials.size();
        j["textures"] = scene.textures.size();
        j["vertices"] = vertices;
        j["triangles"] = triangles;
        j["bounds"] = world.empty() ? json(nullptr) : json{{"min", vec(world.lo)}, {"max", vec(world.hi)}};
        j["objects"] = objects;
        std::puts(j.dump(2).c_str());
    } else {
        std::printf("%s: scene, %s renderer, %d x %d, %s shading\n", path.c_str(),
                    file.renderer == RendererKind::Raycast ? "raycast" : "raster", st.width, st.height,
                    shadeName(st.shade));
        std::printf("  camera:      eye %s target %s up %s, %s\n", fmt(c.eye).c_str(), fmt(c.target).c_str(),
                    fmt(c.up).c_str(),
                    (c.orthographic() ? "ortho " + fmt(c.orthoHalfHeight) : "fovy " + fmt(c.fovy)).c_str());
        std::printf("  lights:      %zu\n", scene.lights.size());
        std::printf("  materials:   %zu\n", scene.materials.size());
        for (std::size_t i = 0; i < scene.materials.size(); ++i)
            std::printf("    material %zu: %s\n", i, materialText(scene.materials[i], "").c_str());
        std::printf("  textures:    %zu\n", scene.textures.size());
        std::printf("  objects:     %zu (%zu meshes, %zu spheres, %zu planes, %zu polylines)\n", objects.size(),
                    scene.meshes.size(), scene.spheres.size(), scene.planes.size(), scene.polylines.size());
        std::printf("  vertices:    %zu\n", vertices);
        std::printf("  triangles:   %zu\n", triangles);
        if (!world.empty())
            std::printf("  bounds:      min %s max %s\n", fmt(world.lo).c_str(), fmt(world.hi).c_str());
        for (std::size_t i = 0; i < scene.meshes.size(); ++i) {
            std::printf("  mesh %zu (material %d):\n", i, scene.meshes[i].material);
            printMesh(*scene.meshes[i].mesh, "    ");
        }
        for (std::size_t i = 0; i < scene.spheres.size(); ++i)
            std::printf("  sphere %zu: centre %s radius %s (material %d)\n", i, fmt(scene.spheres[i].center).c_str(),
                        fmt(scene.spheres[i].radius).c_str(), scene.spheres[i].material);
        for (std::size_t i = 0; i < scene.planes.size(); ++i)
            std::printf("  plane %zu: point %s normal %s %s (material %d)\n", i, fmt(scene.planes[i].point).c_str(),
                        fmt(scene.planes[i].normal).c_str(),
                        scene.planes[i].halfSize > 0 ? ("half size " + fmt(scene.planes[i].halfSize)).c_str() : "infinite",
                        scene.planes[i].material);
    }
    return strict && bad ? 1 : 0;
}

}  // namespace

const char* infoHelp() { return kInfoHelp; }

int runInfo(const std::vector<std::string>& args) {
    std::optional<std::string> file;
    bool asJson = false, strict = false, allowOutside = false;
    ArgReader r(args);
    while (r.next()) {
        const std::string f = r.current();
        if (!r.isFlag()) {
            if (file) throw UsageError("more than one file: '" + *file + "' and '" + f + "'");
            file = f;
        } else if (f == "--help" || f == "-h") {
            std::fputs(kInfoHelp, stdout);
            return 0;
        } else if (f == "--json") asJson = true;
        else if (f == "--strict") strict = true;
        else if (f == "--allow-outside-paths") allowOutside = true;
        else throw UsageError("unknown option '" + f + "' (see 'prism info --help')");
    }
    if (!file) throw UsageError("expected a mesh or scene file (see 'prism info --help')");
    return isSceneFile(*file) ? infoScene(*file, asJson, strict, allowOutside) : infoMesh(*file, asJson, strict, allowOutside);
}

}  // namespace prism::cli
