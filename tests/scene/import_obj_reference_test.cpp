// prism's OBJ reader against tinyobjloader, an independent parser: every OBJ of the test
// corpus (the repository's and Debian's assimp-testmodels) that both accept, and generated
// files with every corner form, negative indices, polygons up to 9 corners (convex and
// concave: the quad split and the ear clipping), vertex colours and materials, must give the
// same Mesh: the same positions, normals, texture coordinates, colours, triangles, material
// ids and materials, bit for bit.
#include <gtest/gtest.h>
#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>
#include <unordered_map>

#include "prism/scene/import.h"
#include "prism/util/input_file.h"
#include "scene/import_common.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

/// The Mesh that tinyobjloader's parse gives, built as prism's reader did when it called it:
/// corners welded by (position, texture coordinate, normal) in order of first appearance.
std::optional<Mesh> referenceMesh(const std::string& path, const ImportOptions& options) {
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> mats;
    std::string warn, err;
    std::ifstream in(path, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);
    std::istringstream stream(text);
    tinyobj::MaterialFileReader reader(fs::path(path).parent_path().string() + "/");
    if (!tinyobj::LoadObj(&attrib, &shapes, &mats, &warn, &err, &stream, &reader, true, false)) return std::nullopt;
    const bool colors = !attrib.colors.empty() && attrib.colors.size() == attrib.vertices.size();
    Mesh mesh;
    for (const tinyobj::material_t& m : mats) {
        Material out;
        out.ambient = {m.ambient[0], m.ambient[1], m.ambient[2]};
        out.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
        out.specular = {m.specular[0], m.specular[1], m.specular[2]};
        out.emission = {m.emission[0], m.emission[1], m.emission[2]};
        out.shininess = std::clamp(m.shininess, 0.0f, 128.0f);
        mesh.materials.push_back(out);
        std::string tex = m.diffuse_texname;
        std::replace(tex.begin(), tex.end(), '\\', '/');
        mesh.textureFiles.push_back(tex.empty() ? "" : resolveReference(path, tex, true, "map_Kd"));
    }
    std::map<std::tuple<int, int, int>, std::uint32_t> corners;
    int fallback = -1;
    for (const tinyobj::shape_t& shape : shapes) {
        for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
            for (std::size_t k = 0; k < 3; ++k) {
                const tinyobj::index_t& c = shape.mesh.indices[3 * f + k];
                const auto [it, added] = corners.try_emplace({c.vertex_index, c.texcoord_index, c.normal_index},
                                                             std::uint32_t(mesh.positions.size()));
                if (added) {
                    const std::size_t v = std::size_t(c.vertex_index);
                    mesh.positions.push_back({attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]});
                    if (colors) mesh.colors.push_back({attrib.colors[3 * v], attrib.colors[3 * v + 1], attrib.colors[3 * v + 2]});
                    if (!attrib.texcoords.empty()) {
                        const int t = c.texcoord_index;
                        mesh.uvs.push_back(t < 0 ? Vec2{0, 0} : Vec2{attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]});
                    }
                    if (!attrib.normals.empty()) {
                        const int n = c.normal_index;
                        mesh.normals.push_back(n < 0 ? Vec3{0, 0, 0}
                                                     : Vec3{attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]});
                    }
                }
                mesh.indices.push_back(it->second);
            }
            int mid = shape.mesh.material_ids[f];
            if (mid < 0) {
                if (fallback < 0) {
                    fallback = int(mesh.materials.size());
                    mesh.materials.push_back(Material{});
                    mesh.textureFiles.push_back("");
                }
                mid = fallback;
            }
            mesh.materialIds.push_back(mid);
        }
    }
    if (mats.empty()) {
        mesh.materials.clear();
        mesh.textureFiles.clear();
        mesh.materialIds.clear();
    }
    import_detail::finishMesh(mesh, path, options);
    return mesh;
}

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool sameBits(const Vec3& a, const Vec3& b) { return sameBits(a.x, b.x) && sameBits(a.y, b.y) && sameBits(a.z, b.z); }
bool sameBits(const Vec2& a, const Vec2& b) { return sameBits(a.x, b.x) && sameBits(a.y, b.y); }

template <class T>
void expectSameArray(const std::vector<T>& a, const std::vector<T>& b, const char* what, const std::string& file) {
    ASSERT_EQ(a.size(), b.size()) << file << ": " << what;
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(sameBits(a[i], b[i])) << file << ": " << what << "[" << i << "]";
}

/// Loads `path` with both readers; false if either refuses it.
bool compareWithReference(const std::string& path) {
    ImportOptions options;
    options.allowOutsidePaths = true;
    std::optional<Mesh> ours;
    try {
        ours = loadObj(path, options);
    } catch (const Error&) {
        return false;
    }
    const std::optional<Mesh> ref = referenceMesh(path, options);
    if (!ref) return false;
    expectSameArray(ours->positions, ref->positions, "positions", path);
    expectSameArray(ours->normals, ref->normals, "normals", path);
    expectSameArray(ours->uvs, ref->uvs, "uvs", path);
    expectSameArray(ours->colors, ref->colors, "colors", path);
    EXPECT_EQ(ours->indices, ref->indices) << path;
    EXPECT_EQ(ours->materialIds, ref->materialIds) << path;
    EXPECT_EQ(ours->textureFiles, ref->textureFiles) << path;
    EXPECT_EQ(ours->materials.size(), ref->materials.size()) << path;
    for (std::size_t i = 0; i < std::min(ours->materials.size(), ref->materials.size()); ++i) {
        const Material& a = ours->materials[i];
        const Material& b = ref->materials[i];
        EXPECT_TRUE(sameBits(a.ambient, b.ambient) && sameBits(a.diffuse, b.diffuse) && sameBits(a.specular, b.specular) &&
                    sameBits(a.emission, b.emission) && sameBits(a.shininess, b.shininess))
            << path << ": material " << i;
    }
    return true;
}

TEST(ImportObjReference, TheCorpusGivesTinyobjloadersMeshes) {
    std::vector<std::string> files;
    for (const char* dir : {PRISM_SOURCE_DIR "/tests", PRISM_ASSIMP_MODELS})
        for (const auto& e : fs::recursive_directory_iterator(dir))
            if (e.is_regular_file() && e.path().extension() == ".obj") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    std::size_t compared = 0;
    for (const std::string& f : files) compared += compareWithReference(f);
    // Most of the corpus loads in both (the rest is refused by one, on purpose: UTF-16,
    // malformed files, point clouds and lines without faces).
    EXPECT_GE(compared, 22u) << "of " << files.size();
}

/// A random OBJ: vertices (with colours or not), texture coordinates and normals in several
/// number formats, faces of 3-9 corners in every corner form, negative indices, and usemtl
/// switching between the materials of an MTL (one name unknown).
std::string randomObj(std::mt19937& rng, bool colors) {
    std::uniform_real_distribution<float> u(-10, 10);
    std::ostringstream o;
    o << "mtllib r.mtl\n";
    char buf[64];
    auto num = [&](float v) {
        switch (rng() % 4) {
            case 0: std::snprintf(buf, sizeof buf, "%.6f", double(v)); break;
            case 1: std::snprintf(buf, sizeof buf, "%.9g", double(v)); break;
            case 2: std::snprintf(buf, sizeof buf, "%.4e", double(v)); break;
            default: std::snprintf(buf, sizeof buf, "%.3f", double(v)); break;
        }
        return std::string(buf);
    };
    int nv = 0, nt = 0, nn = 0;
    for (int block = 0; block < 20; ++block) {
        // A polygon of k corners in a random plane: a star (concave) or a circle (convex).
        const int k = 3 + int(rng() % 7);
        const bool star = rng() % 2;
        const float cx = u(rng), cy = u(rng), cz = u(rng), tilt = u(rng) * 0.1f;
        for (int i = 0; i < k; ++i) {
            const float a = 6.2831853f * float(i) / float(k);
            const float r = star && i % 2 ? 0.4f : 1.0f;
            o << "v " << num(cx + r * std::cos(a)) << " " << num(cy + r * std::sin(a)) << " " << num(cz + tilt * float(i));
            if (colors) o << " " << num(0.5f) << " " << num(0.25f) << " " << num(1.0f);
            o << "\n";
            o << "vt " << num(u(rng)) << " " << num(u(rng)) << "\n";
            o << "vn " << num(u(rng)) << " " << num(u(rng)) << " " << num(u(rng)) << "\n";
        }
        nv += k;
        nt += k;
        nn += k;
        if (rng() % 3 == 0) o << "usemtl " << (rng() % 4 == 0 ? "nosuch" : rng() % 2 ? "red" : "tex") << "\n";
        if (rng() % 5 == 0) o << "g part" << block << "\n";
        const int form = int(rng() % 4);
        o << "f";
        for (int i = 0; i < k; ++i) {
            const int v = nv - k + 1 + i;
            const bool rel = rng() % 3 == 0;
            auto idx = [&](int one, int count) { return std::to_string(rel ? one - count - 1 : one); };
            o << " " << idx(v, nv);
            if (form == 1) o << "/" << idx(v, nt);
            if (form == 2) o << "//" << idx(v, nn);
            if (form == 3) o << "/" << idx(v, nt) << "/" << idx(v, nn);
        }
        o << "\n";
        // A corner shared with the previous polygon, so welding sees repeated corners.
        if (block > 0) o << "f " << nv - k << " " << nv - k + 1 << " " << nv - k + 2 << "\n";
    }
    return o.str();
}

TEST(ImportObjReference, GeneratedFilesGiveTinyobjloadersMeshes) {
    TempDir d;
    d.write("r.mtl", "newmtl red\nKa 0.1 0.2 0.3\nKd 0.8 0.1 0.1\nKs 0.5 0.5 0.5\nNs 32\n"
                     "newmtl tex\nNs 200.5\nKe 0.25 0 0\nmap_Kd -s 1 1 1 -clamp on wood.png\n");
    std::mt19937 rng(15);
    for (int i = 0; i < 40; ++i) {
        const std::string path = d.write("r" + std::to_string(i) + ".obj", randomObj(rng, i % 3 == 0));
        EXPECT_TRUE(compareWithReference(path)) << path;
    }
}

}  // namespace
}  // namespace prism::test
