// src/scene/import_obj.cpp -- Wavefront OBJ with its MTL, through tinyobjloader.
//
// tinyobjloader parses and triangulates, but it does not check indices against the arrays, it
// reads "nan" and garbage as numbers without complaint, and it knows nothing of encodings. So a
// first pass here checks every line the way tinyobjloader will read it (encoding, numbers,
// index ranges, with the line number for the message); only a file that passes goes to
// tinyobjloader, which therefore never indexes out of its arrays.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <unordered_map>

#include <tiny_obj_loader.h>

#include "prism/util/input_file.h"
#include "scene/import_common.h"

namespace prism {
namespace {

using namespace import_detail;

bool isBlank(char c) { return c == ' ' || c == '\t'; }

/// Splits a line into words at spaces and tabs.
std::vector<std::string_view> splitWords(std::string_view s) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && isBlank(s[i])) ++i;
        std::size_t j = i;
        while (j < s.size() && !isBlank(s[j])) ++j;
        if (j > i) out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

bool parseNumber(std::string_view t, double& v) {
    if (t.empty()) return false;
    const char* first = t.data() + (t[0] == '+' ? 1 : 0);
    const auto [p, ec] = import_detail::parseDouble(first, t.data() + t.size(), v);
    return ec == std::errc() && p == t.data() + t.size();
}

struct ScanResult {
    std::size_t vertices = 0, texcoords = 0, normals = 0;
    bool allVerticesHaveColors = true;
};

/// Checks one index of a face corner: 1-based, or negative = relative to the end so far.
void checkIndex(const std::string& path, std::size_t line, std::string_view text, std::size_t count,
                const char* what, const char* plural) {
    long long idx = 0;
    const auto [p, ec] = std::from_chars(text.data(), text.data() + text.size(), idx);
    if (ec != std::errc() || p != text.data() + text.size())
        failAtLine(path, line, std::string("bad ") + what + " index " + quote(text));
    if (idx == 0) failAtLine(path, line, std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    const long long n = static_cast<long long>(count);
    if (idx > n || idx < -n)
        failAtLine(path, line, std::string(what) + " index " + std::to_string(idx) + " out of range (" +
                                   std::to_string(count) + " " + plural + " defined so far)");
}

ScanResult scan(const std::string& path, std::string_view data) {
    if (data.size() >= 2 && ((unsigned char)data[0] == 0xFE && (unsigned char)data[1] == 0xFF))
        failAtLine(path, 1, "the file is UTF-16 (big endian) encoded; OBJ must be ASCII or UTF-8");
    if (data.size() >= 2 && ((unsigned char)data[0] == 0xFF && (unsigned char)data[1] == 0xFE))
        failAtLine(path, 1, "the file is UTF-16 (little endian) encoded; OBJ must be ASCII or UTF-8");
    ScanResult r;
    std::size_t pos = 0, line = 0;
    while (pos < data.size()) {
        // One line, ended by \n, \r\n or a lone \r (as tinyobjloader splits them).
        std::size_t end = pos;
        while (end < data.size() && data[end] != '\n' && data[end] != '\r') ++end;
        const std::string_view text = data.substr(pos, end - pos);
        ++line;
        pos = end;
        if (pos < data.size() && data[pos] == '\r') ++pos;
        if (pos < data.size() && data[pos] == '\n') ++pos;
        if (text.find('\0') != std::string_view::npos)
            failAtLine(path, line, "binary data (a NUL byte) in a text format");
        const auto w = splitWords(text);
        if (w.empty() || w[0][0] == '#') continue;
        if (w[0] == "v") {
            if (w.size() < 4) failAtLine(path, line, "a vertex needs 3 coordinates");
            double c[6] = {};
            const std::size_t nums = std::min<std::size_t>(w.size() - 1, 6);
            for (std::size_t k = 0; k < nums; ++k) {
                if (!parseNumber(w[k + 1], c[k]))
                    failAtLine(path, line, "expected a number, found " + quote(w[k + 1]));
                if (!std::isfinite(c[k]) || (k < 3 && std::fabs(c[k]) > 3.4e38))
                    failAtLine(path, line, "vertex coordinate " + quote(w[k + 1]) + " is NaN or infinite");
            }
            if (nums < 6) r.allVerticesHaveColors = false;
            ++r.vertices;
        } else if (w[0] == "vt" || w[0] == "vn") {
            const std::size_t need = w[0] == "vn" ? 3 : 1;
            if (w.size() < need + 1) failAtLine(path, line, std::string("'") + std::string(w[0]) + "' needs " +
                                                                 std::to_string(need) + " numbers");
            for (std::size_t k = 1; k < w.size() && k <= 3; ++k) {
                double v;
                if (!parseNumber(w[k], v)) failAtLine(path, line, "expected a number, found " + quote(w[k]));
                if (!std::isfinite(v)) failAtLine(path, line, "value " + quote(w[k]) + " is NaN or infinite");
            }
            (w[0] == "vt" ? r.texcoords : r.normals)++;
        } else if (w[0] == "f") {
            if (w.size() < 4)
                failAtLine(path, line, "a face needs at least 3 vertices, found " + std::to_string(w.size() - 1));
            for (std::size_t k = 1; k < w.size(); ++k) {
                // v, v/t, v//n or v/t/n
                const std::string_view corner = w[k];
                const std::size_t s1 = corner.find('/');
                checkIndex(path, line, corner.substr(0, s1), r.vertices, "vertex", "vertices");
                if (s1 == std::string_view::npos) continue;
                const std::size_t s2 = corner.find('/', s1 + 1);
                const std::string_view t = corner.substr(s1 + 1, s2 == std::string_view::npos ? std::string_view::npos : s2 - s1 - 1);
                if (!t.empty()) checkIndex(path, line, t, r.texcoords, "texture coordinate", "texture coordinates");
                if (s2 != std::string_view::npos) {
                    const std::string_view n = corner.substr(s2 + 1);
                    if (!n.empty()) checkIndex(path, line, n, r.normals, "normal", "normals");
                }
            }
        }
    }
    if (r.vertices == 0) r.allVerticesHaveColors = false;
    return r;
}

struct CornerKey {
    int v, t, n;
    bool operator==(const CornerKey& o) const { return v == o.v && t == o.t && n == o.n; }
};
struct CornerHash {
    std::size_t operator()(const CornerKey& k) const {
        return std::hash<long long>()((static_cast<long long>(k.v) * 73856093) ^ (static_cast<long long>(k.t) * 19349663) ^
                                      (static_cast<long long>(k.n) * 83492791));
    }
};

Vec3 rgb(const tinyobj::real_t c[3]) { return {float(c[0]), float(c[1]), float(c[2])}; }

/// tinyobjloader's MTL reader, replaced so that an mtllib is read like every other input
/// (readInputFile: no FIFO, no device, a size limit), resolves inside the OBJ's folder, and a
/// missing file, a folder or a file that is not an MTL is a warning with its reason.
class MtlReader : public tinyobj::MaterialReader {
public:
    MtlReader(const std::string& objPath, const ImportOptions& options) : objPath_(objPath), options_(options) {}

    bool operator()(const std::string& matId, std::vector<tinyobj::material_t>* materials,
                    std::map<std::string, int>* matMap, std::string* warnOut, std::string* err) override {
        std::string name = matId;
        std::replace(name.begin(), name.end(), '\\', '/');
        const std::string file = resolveReference(objPath_, name, options_.allowOutsidePaths, "mtllib " + quote(matId));
        auto warnLine = [&](const std::string& what) {
            if (warnOut) *warnOut += "mtllib " + quote(matId) + ": " + what + "; its materials are left out\n";
            return false;
        };
        const std::string kind = fileKind(file);
        if (kind == "missing") return warnLine(file + " not found");
        if (kind == "a folder") return warnLine(file + " is a folder, not an MTL file");
        const std::string text = readInputFile(file, options_.maxFileBytes, "ImportOptions::maxFileBytes");
        if (text.find('\0') != std::string::npos) return warnLine(file + " is not an MTL file (binary data)");
        if (!hasNewmtl(text)) return warnLine(file + " is not an MTL file (no newmtl line)");
        std::istringstream in(text);
        tinyobj::LoadMtl(matMap, materials, &in, warnOut, err);
        return true;
    }

private:
    static bool hasNewmtl(const std::string& text) {
        for (std::size_t at = text.find("newmtl"); at != std::string::npos; at = text.find("newmtl", at + 1)) {
            std::size_t k = at;
            while (k > 0 && (text[k - 1] == ' ' || text[k - 1] == '\t')) --k;
            if (k == 0 || text[k - 1] == '\n' || text[k - 1] == '\r') return true;
        }
        return false;
    }

    const std::string& objPath_;
    const ImportOptions& options_;
};

}  // namespace

Mesh loadObj(const std::string& path, const ImportOptions& options) {
    std::string data = readWholeFile(path, options);
    if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) data.erase(0, 3);  // UTF-8 BOM
    const ScanResult sr = scan(path, data);

    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> mats;
    std::string warnText, errText;
    std::istringstream stream(data);
    MtlReader mtlReader(path, options);
    bool ok = false;
    try {
        ok = tinyobj::LoadObj(&attrib, &shapes, &mats, &warnText, &errText, &stream, &mtlReader,
                              /*triangulate=*/true, /*default_vcols_fallback=*/false);
    } catch (const Error&) {  // from the MTL reader: it names the file already
        throw;
    } catch (const std::exception& e) {  // exceptions never leave an importer as anything but Error
        fail(path, std::string("tinyobjloader: ") + e.what());
    }
    if (!ok) fail(path, "tinyobjloader: " + (errText.empty() ? std::string("failed to parse") : errText));
    {
        std::istringstream ws(warnText + errText);
        for (std::string l; std::getline(ws, l);)
            if (!l.empty()) warn(options, path, l);
    }
    if (attrib.vertices.size() != sr.vertices * 3 || attrib.texcoords.size() / 2 != sr.texcoords ||
        attrib.normals.size() != sr.normals * 3)
        fail(path, "internal: tinyobjloader read different counts than the checking pass");

    Mesh mesh;
    // Materials from the MTL.
    for (const tinyobj::material_t& m : mats) {
        Material out;
        out.ambient = rgb(m.ambient);
        out.diffuse = rgb(m.diffuse);
        out.specular = rgb(m.specular);
        out.emission = rgb(m.emission);
        out.shininess = std::clamp(float(m.shininess), 0.0f, 128.0f);
        if (m.shininess > 128) warn(options, path, "material '" + m.name + "': Ns " + std::to_string(m.shininess) +
                                                       " clamped to OpenGL's maximum shininess 128");
        mesh.materials.push_back(out);
        // Resolve map_Kd inside the OBJ's folder; MTLs written on Windows use '\\' separators.
        std::string tex = m.diffuse_texname;
        std::replace(tex.begin(), tex.end(), '\\', '/');
        if (!tex.empty())
            tex = resolveReference(path, tex, options.allowOutsidePaths, "material '" + m.name + "': map_Kd");
        mesh.textureFiles.push_back(tex);
    }
    int defaultMaterial = -1;

    const bool hasColors = sr.allVerticesHaveColors && attrib.colors.size() == attrib.vertices.size();
    const bool anyUv = !attrib.texcoords.empty();
    const bool anyNormal = !attrib.normals.empty();
    std::unordered_map<CornerKey, std::uint32_t, CornerHash> corners;
    for (const tinyobj::shape_t& shape : shapes) {
        const auto& idx = shape.mesh.indices;
        const std::size_t tris = shape.mesh.num_face_vertices.size();
        std::size_t at = 0;
        for (std::size_t f = 0; f < tris; ++f) {
            const std::size_t nv = shape.mesh.num_face_vertices[f];
            if (nv != 3 || at + 3 > idx.size()) fail(path, "internal: tinyobjloader left a non-triangle face");
            for (std::size_t k = 0; k < 3; ++k) {
                const tinyobj::index_t& c = idx[at + k];
                const CornerKey key{c.vertex_index, c.texcoord_index, c.normal_index};
                auto [it, inserted] = corners.try_emplace(key, std::uint32_t(mesh.positions.size()));
                if (inserted) {
                    if (c.vertex_index < 0 || std::size_t(c.vertex_index) >= sr.vertices)
                        fail(path, "internal: vertex index out of range after the checking pass");
                    const std::size_t v = std::size_t(c.vertex_index);
                    mesh.positions.push_back({attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]});
                    if (hasColors)
                        mesh.colors.push_back({attrib.colors[3 * v], attrib.colors[3 * v + 1], attrib.colors[3 * v + 2]});
                    if (anyUv) {
                        Vec2 uv{0, 0};
                        if (c.texcoord_index >= 0 && std::size_t(c.texcoord_index) < sr.texcoords)
                            uv = {attrib.texcoords[2 * c.texcoord_index], attrib.texcoords[2 * c.texcoord_index + 1]};
                        mesh.uvs.push_back(uv);
                    }
                    if (anyNormal) {
                        Vec3 n{0, 0, 0};  // zero = missing: finishMesh computes it
                        if (c.normal_index >= 0 && std::size_t(c.normal_index) < sr.normals)
                            n = {attrib.normals[3 * c.normal_index], attrib.normals[3 * c.normal_index + 1],
                                 attrib.normals[3 * c.normal_index + 2]};
                        mesh.normals.push_back(n);
                    }
                }
                mesh.indices.push_back(it->second);
            }
            at += 3;
            int mid = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
            if (mid < 0 || std::size_t(mid) >= mesh.materials.size()) {
                if (defaultMaterial < 0) {
                    defaultMaterial = int(mesh.materials.size());
                    mesh.materials.push_back(Material{});
                    mesh.textureFiles.push_back("");
                }
                mid = defaultMaterial;
            }
            mesh.materialIds.push_back(mid);
            if (mesh.triangleCount() > options.maxTriangles)
                fail(path, "more than " + std::to_string(options.maxTriangles) + " triangles");
        }
    }
    // A file without an MTL gets no materials: the scene's material applies.
    if (mats.empty()) {
        mesh.materials.clear();
        mesh.textureFiles.clear();
        mesh.materialIds.clear();
    }
    if (mesh.indices.empty()) warn(options, path, "no faces: nothing to draw");
    finishMesh(mesh, path, options);
    return mesh;
}

}  // namespace prism
