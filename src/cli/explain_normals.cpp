// prism explain normals: where a vertex normal comes from, face by face. The figures come from
// prism::explainVertexNormal (the sum computeVertexNormals forms) and are checked against
// computeVertexNormals itself; this file only parses and prints.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/explain/normals.h"
#include "prism/geometry/normals.h"

namespace prism::cli {

namespace {

const char* kNormalsHelp = R"HELP(usage: prism explain normals --mesh FILE|cube|sphere|cylinder|cone|torus|plane --vertex N [--weight area|angle] [--no-weld] [--json]

Where a vertex normal comes from when a file has none: the triangles around the vertex, each
face normal n_f = (b - a) x (c - a) / |...|, its weight (area, or the angle at the vertex), the
weighted sum and the normalized result
  n(v) = normalize( sum_f w(f, v) n_f )
as prism::computeVertexNormals computes it (the importers call it for files without normals).
Vertices at exactly the same position are welded: they share one sum (--no-weld: each vertex
alone). The normals a file or primitive carries are shown too, for comparison.

options:
  --mesh M          a mesh file (.obj, .ply, .stl, .gltf, .glb) or a built-in primitive: cube
                    (24 vertices, 2 triangles per face), sphere (32 x 16 UV sphere), cylinder,
                    cone, torus, plane
  --vertex N        the vertex index (0-based, as stored: prism info FILE gives the counts)
  --weight W        area (default) or angle
  --no-weld         do not share sums between vertices at the same position
  --json            print the same as JSON

examples:
  prism explain normals --mesh cube --vertex 0
  prism explain normals --mesh cube --vertex 0 --weight angle     # (1, -1, 1) / sqrt(3)
  prism explain normals --mesh sphere --vertex 40 --json
)HELP";

}  // namespace

int runExplainNormals(const std::vector<std::string>& args) {
    std::string meshName;
    std::optional<long long> vertex;
    NormalWeighting weighting = NormalWeighting::Area;
    bool weld = true, json = false;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kNormalsHelp, stdout); return 0; }
        else if (f == "--mesh") meshName = r.value();
        else if (f == "--vertex") vertex = r.intValue(0, 2147483647);
        else if (f == "--weight") {
            const std::string w = r.value();
            if (w == "area") weighting = NormalWeighting::Area;
            else if (w == "angle") weighting = NormalWeighting::Angle;
            else throw UsageError("--weight: '" + w + "' is not a weighting (area, angle)");
        }
        else if (f == "--no-weld") weld = false;
        else if (f == "--json") json = true;
        else throw UsageError("unknown option '" + f + "' (see 'prism explain normals --help')");
    }
    if (meshName.empty() || !vertex)
        throw UsageError("--mesh and --vertex are required (see 'prism explain normals --help')");
    const Mesh mesh = explainNormalsMesh(meshName);
    requireVertex(mesh, meshName, *vertex);
    const auto v = std::uint32_t(*vertex);
    const VertexNormalExplanation e = explainVertexNormal(mesh, v, weighting, weld);
    Mesh computed = mesh;
    computeVertexNormals(computed, weighting, weld);
    const Vec3 library = computed.normals[v];
    const bool same = library == e.normal;
    const char* weightName = weighting == NormalWeighting::Area ? "area" : "angle";

    if (json) {
        std::cout << explainNormalsJson(mesh, meshName, v, weighting, weld) << "\n";
        return same ? 0 : 1;
    }
    std::ostream& out = std::cout;
    out << "The " << weightName << "-weighted normal of vertex " << v << " of " << meshName << " ("
        << mesh.positions.size() << " vertices, " << mesh.triangleCount() << " triangles), at " << vec(mesh.positions[v], 3)
        << "\n";
    if (weld) {
        out << "welded by position: " << e.welded.size() << " vertex" << (e.welded.size() == 1 ? " has" : "es share") << " the sum:";
        for (auto w : e.welded) out << " " << w;
        out << "\n";
    } else {
        out << "not welded: only the triangles using vertex " << v << " itself\n";
    }
    out << "\nface normal n_f = (b - a) x (c - a) / |(b - a) x (c - a)|, weight w = "
        << (weighting == NormalWeighting::Area ? "area = |(b - a) x (c - a)| / 2" : "the angle at the vertex, atan2(|e1 x e2|, e1 . e2)")
        << "\n";
    for (const auto& t : e.terms) {
        out << "  triangle " << t.triangle << " (" << t.corners[0] << ", " << t.corners[1] << ", " << t.corners[2]
            << "), corner " << t.corner << ": n_f = " << vec(t.faceNormal, 3) << ", area " << num(t.area) << ", angle "
            << num(degrees(t.angle)) << " deg -> w = " << num(t.weight);
        if (t.weight == 0) out << "  (zero area: contributes nothing)";
        out << "\n";
    }
    if (e.terms.empty()) out << "  (no triangle uses this vertex)\n";
    out << "\nsum of w n_f = " << vec(e.sum, 3) << ", |sum| = " << num(length(e.sum)) << ", total weight " << num(e.totalWeight)
        << "\n";
    if (e.fallback)
        out << "the sum is (near) zero: the vertex takes " << (e.terms.empty() || e.totalWeight == 0 ? "(0, 0, 1)" : "the first adjacent face's normal")
            << "\n";
    else
        out << "n = sum / |sum| = " << vec(e.normal, 3) << "\n";
    out << "prism::computeVertexNormals gives " << vec(library, 3) << (same ? " (the same)" : " (DIFFERENT: a bug in explain)")
        << "\n";
    if (mesh.normals.size() == mesh.positions.size())
        out << "the mesh's own normal at this vertex: " << vec(mesh.normals[v], 3) << "\n";
    return same ? 0 : 1;
}

const char* explainNormalsHelp() { return kNormalsHelp; }

}  // namespace prism::cli
