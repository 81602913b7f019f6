// Importer tests: real models from assimp-testmodels, crafted files, and bad input of every kind.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>

#include "prism/geometry/mesh_stats.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::errorOf;
using prism::test::floatBytes;
using prism::test::assimpModel;
using prism::test::TempDir;

namespace {

/// The message of the prism::Error that f throws, or "" if it throws nothing.
#define EXPECT_IMPORT_ERROR(expr, ...)                                                   \
    do {                                                                                 \
        const std::string msg_ = errorOf([&] { (void)(expr); });                          \
        EXPECT_FALSE(msg_.empty()) << "no error from " #expr;                            \
        for (const char* part_ : {__VA_ARGS__}) EXPECT_NE(msg_.find(part_), std::string::npos) \
            << "message '" << msg_ << "' lacks '" << part_ << "'";                        \
    } while (0)

bool allUnit(const std::vector<Vec3>& v) {
    for (const Vec3& n : v)
        if (std::fabs(length(n) - 1.0f) > 1e-4f) return false;
    return true;
}

std::string le32(std::uint32_t v) { return std::string{char(v), char(v >> 8), char(v >> 16), char(v >> 24)}; }
std::string f32(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return le32(u);
}
std::string be32(std::uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; }
std::string f32be(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return be32(u);
}

/// A binary STL of the given triangles (9 floats each), with the given 80-byte header start.
std::string binaryStl(const std::vector<std::array<float, 9>>& tris, const std::string& header = "prism test") {
    std::string s = header;
    s.resize(80, ' ');
    s += le32(std::uint32_t(tris.size()));
    for (const auto& t : tris) {
        for (int k = 0; k < 3; ++k) s += f32(0);
        for (float v : t) s += f32(v);
        s += std::string(2, '\0');
    }
    return s;
}

}  // namespace

// ---- dispatch --------------------------------------------------------------------------------

TEST(Import, DispatchByExtensionIgnoresCase) {
    const Mesh m = loadMesh(assimpModel("STL/3DSMaxExport.STL"));
    EXPECT_GT(m.triangleCount(), 0u);
    EXPECT_IMPORT_ERROR(loadMesh("/tmp/model.xyz"), "model.xyz", "unknown mesh format", ".xyz");
    EXPECT_IMPORT_ERROR(loadMesh("/tmp/noext"), "no file extension");
}

TEST(Import, MissingAndEmptyFiles) {
    for (const char* ext : {".obj", ".ply", ".stl"}) {
        const std::string missing = std::string("/nonexistent/dir/model") + ext;
        EXPECT_IMPORT_ERROR(loadMesh(missing), missing.c_str(), "no such file");
    }
    for (const char* f : {"invalid/empty.obj", "invalid/empty.ply"})
        EXPECT_IMPORT_ERROR(loadMesh(assimpModel(f)), f, "empty");
    TempDir dir;
    EXPECT_IMPORT_ERROR(loadMesh(dir.write("e.stl", "")), "e.stl", "empty");
    std::filesystem::create_directory(dir.path() + "/folder.obj");
    EXPECT_IMPORT_ERROR(loadMesh(dir.path() + "/folder.obj"), "folder");
}

// ---- OBJ -------------------------------------------------------------------------------------

TEST(ImportObj, BoxFromAssimp) {
    const Mesh m = loadObj(assimpModel("OBJ/box.obj"));
    EXPECT_EQ(m.triangleCount(), 12u);  // 6 quads, triangulated
    const Aabb b = m.bounds();
    EXPECT_FLOAT_EQ(b.lo.x, -0.5f);
    EXPECT_FLOAT_EQ(b.hi.z, 0.5f);
    EXPECT_EQ(m.normals.size(), m.positions.size());  // computed
    EXPECT_TRUE(allUnit(m.normals));
    EXPECT_TRUE(stats(m).clean() || stats(m).duplicatePositions > 0);
}

TEST(ImportObj, MaterialsFromMtl) {
    const Mesh m = loadObj(assimpModel("OBJ/cube_usemtl.obj"));
    // mtl and mtl2 from the MTL, then a default for the faces that use the undefined "mtl3".
    ASSERT_EQ(m.materials.size(), 3u);
    EXPECT_FLOAT_EQ(m.materials[0].specular.x, 0.05f);
    EXPECT_FLOAT_EQ(m.materials[1].shininess, 16.0f);
    EXPECT_FLOAT_EQ(m.materials[0].shininess, 128.0f);  // Ns 200 clamped to OpenGL's range
    ASSERT_EQ(m.materialIds.size(), m.triangleCount());
    bool used[3] = {};
    for (int id : m.materialIds) {
        ASSERT_TRUE(id >= 0 && id <= 2);
        used[id] = true;
    }
    EXPECT_TRUE(used[0] && used[2]);
    EXPECT_FLOAT_EQ(m.materials[2].diffuse.x, Material{}.diffuse.x);
}

TEST(ImportObj, TextureFilesResolvedAgainstTheObjFolder) {
    const Mesh m = loadObj(assimpModel("OBJ/spider.obj"));
    EXPECT_GT(m.triangleCount(), 1000u);
    ASSERT_FALSE(m.textureFiles.empty());
    EXPECT_EQ(m.textureFiles.size(), m.materials.size());
    bool found = false;
    for (const std::string& f : m.textureFiles)
        if (f == assimpModel("OBJ/wal67ar_small.jpg")) found = true;  // was ".\wal67ar_small.jpg"
    EXPECT_TRUE(found);
    EXPECT_EQ(m.uvs.size(), m.positions.size());
}

TEST(ImportObj, CraftedMaterialAllFields) {
    TempDir dir;
    dir.write("m.mtl", "newmtl red\nKa 0.1 0.2 0.3\nKd 0.4 0.5 0.6\nKs 0.7 0.8 0.9\nKe 0.01 0.02 0.03\nNs 42\nmap_Kd tex/red.png\n");
    const std::string obj = dir.write("m.obj",
                                      "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                                      "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl red\nf 1/1 2/2 3/3 4/4\n");
    const Mesh m = loadMesh(obj);
    ASSERT_EQ(m.materials.size(), 1u);
    const Material& mat = m.materials[0];
    EXPECT_FLOAT_EQ(mat.ambient.z, 0.3f);
    EXPECT_FLOAT_EQ(mat.diffuse.y, 0.5f);
    EXPECT_FLOAT_EQ(mat.specular.x, 0.7f);
    EXPECT_FLOAT_EQ(mat.emission.z, 0.03f);
    EXPECT_FLOAT_EQ(mat.shininess, 42.0f);
    EXPECT_EQ(m.textureFiles[0], dir.path() + "/tex/red.png");
    EXPECT_EQ(m.triangleCount(), 2u);
    // vt kept as in the file: t = 0 at the bottom. The vertex at (0, 1, 0) has uv (0, 1).
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i] == Vec3{0, 1, 0}) {
            EXPECT_EQ(m.uvs[i], (Vec2{0, 1}));
        }
    // Normals computed from the CCW winding: +z.
    for (const Vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(ImportObj, VertexColors) {
    const Mesh m = loadObj(assimpModel("OBJ/cube_with_vertexcolors.obj"));
    ASSERT_EQ(m.colors.size(), m.positions.size());
    bool found = false;
    for (std::size_t i = 0; i < m.positions.size(); ++i)
        if (m.positions[i] == Vec3{0, 0, 0}) {
            EXPECT_NEAR(m.colors[i].x, 0.48627f, 1e-5f);
            found = true;
        }
    EXPECT_TRUE(found);
    const Mesh plain = loadObj(assimpModel("OBJ/box.obj"));
    EXPECT_TRUE(plain.colors.empty());
}

TEST(ImportObj, NegativeIndicesAndPolygons) {
    TempDir dir;
    const Mesh m = loadMesh(dir.write("n.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0.5 1.5 0\nv 0 1 0\nf -5 -4 -3 -2 -1\n"));
    EXPECT_EQ(m.triangleCount(), 3u);  // a pentagon
    EXPECT_TRUE(m.materials.empty());
    EXPECT_TRUE(m.materialIds.empty());
}

TEST(ImportObj, UnknownMaterialGetsADefault) {
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    // (assimp's invalid/malformed2.obj also has an empty "f" line, which is now an error.)
    TempDir d;
    const std::string obj = d.write("unknown_mtl.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl DoesNotExist\nf 1 2 3\n");
    const Mesh m = loadObj(obj, opt);
    EXPECT_GT(m.triangleCount(), 0u);
    EXPECT_IMPORT_ERROR(loadObj(assimpModel("invalid/malformed2.obj")), "malformed2.obj:", "at least 3 vertices");
    EXPECT_FALSE(warnings.empty());
    for (int id : m.materialIds) EXPECT_LT(std::size_t(id), m.materials.size());
}

TEST(ImportObj, BadInput) {
    EXPECT_IMPORT_ERROR(loadObj(assimpModel("invalid/malformed.obj")), "malformed.obj:", "out of range");
    EXPECT_IMPORT_ERROR(loadObj(assimpModel("OBJ/box_UTF16BE.obj")), "box_UTF16BE.obj:1:", "UTF-16");
    TempDir dir;
    EXPECT_IMPORT_ERROR(loadObj(dir.write("a.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n")), "a.obj:4:",
                        "vertex index 4 out of range", "3 vertices defined so far");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("b.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n")), "b.obj:4:", "index 0");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("c.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n")), "c.obj:2:", "NaN");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("d.obj", "v 0 0 0\nv 1 inf 0\n")), "d.obj:2:", "infinite");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("d2.obj", "v 0 0 0\nv 1 1e39 0\n")), "d2.obj:2:", "infinite");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n")), "e.obj:4:", "out of range");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n")), "f.obj:4:",
                        "texture coordinate index 1 out of range");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("g.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//2 3//1\n")),
                        "g.obj:5:", "normal index 2");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("h.obj", "v 0 zero 0\n")), "h.obj:1:", "expected a number", "'zero'");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("i.obj", "v 0 0\n")), "i.obj:1:", "3 coordinates");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("j.obj", std::string("v 0 0 0\r\nv 1\0 0 0\r\n", 20))), "j.obj:2:", "NUL");
    EXPECT_IMPORT_ERROR(loadObj(dir.write("k.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n")), "k.obj:4:", "bad vertex index");
    // Lone-CR line ends count as lines too.
    EXPECT_IMPORT_ERROR(loadObj(dir.write("l.obj", "v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 9\r")), "l.obj:4:");
}

TEST(ImportObj, AllAssimpObjFilesLoadOrFailCleanly) {
    for (const auto& e : std::filesystem::directory_iterator(assimpModel("OBJ"))) {
        if (e.path().extension() != ".obj") continue;
        try {
            const Mesh m = loadObj(e.path().string());
            EXPECT_TRUE(stats(m).outOfRangeIndices == 0) << e.path();
        } catch (const Error& err) {
            EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos) << err.what();
        }
    }
}

// ---- PLY -------------------------------------------------------------------------------------

TEST(ImportPly, AssimpModels) {
    const Mesh cube = loadPly(assimpModel("PLY/cube.ply"));
    EXPECT_EQ(cube.positions.size(), 8u);
    EXPECT_EQ(cube.triangleCount(), 12u);
    const Mesh bin = loadPly(assimpModel("PLY/cube_binary.ply"));
    EXPECT_EQ(bin.positions.size(), 8u);
    EXPECT_EQ(bin.triangleCount(), 12u);
    const Mesh uv = loadPly(assimpModel("PLY/cube_uv.ply"));
    EXPECT_EQ(uv.uvs.size(), 24u);
    EXPECT_EQ(uv.normals.size(), 24u);
    const Mesh wuson = loadPly(assimpModel("PLY/Wuson.ply"));
    EXPECT_EQ(wuson.positions.size(), 11184u);
    EXPECT_GE(wuson.triangleCount(), 3732u);
    EXPECT_EQ(wuson.uvs.size(), wuson.positions.size());
    EXPECT_EQ(stats(wuson).outOfRangeIndices, 0u);
    const Mesh fc = loadPly(assimpModel("PLY/float-color.ply"));
    ASSERT_EQ(fc.colors.size(), 3u);
    for (const Vec3& c : fc.colors) EXPECT_TRUE(c.x >= 0 && c.x <= 1);
}

TEST(ImportPly, PointCloudsHaveNoTriangles) {
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    const Mesh pts = loadPly(assimpModel("PLY/points.ply"), opt);
    EXPECT_EQ(pts.positions.size(), 4u);
    EXPECT_EQ(pts.triangleCount(), 0u);
    ASSERT_EQ(pts.colors.size(), 4u);
    EXPECT_FALSE(warnings.empty());
    // pond.0.ply is itself truncated: 70051 vertices of 31 bytes need 2171581 bytes, 2171512 follow.
    EXPECT_IMPORT_ERROR(loadPly(assimpModel("PLY/pond.0.ply")), "pond.0.ply:3:", "70051", "2171512");
}

TEST(ImportPly, Issue623ListOnVertexIsAnErrorWithLine) {
    // The header declares a list on each vertex that the data lines do not hold.
    const std::string msg = errorOf([] { (void)loadPly(assimpModel("PLY/issue623.ply")); });
    EXPECT_NE(msg.find("issue623.ply:"), std::string::npos) << msg;
}

TEST(ImportPly, BinaryBigEndianUnknownElementsAndTypes) {
    // A quad (two triangles) with ushort indices in a uint list, uchar colours, an unknown
    // element before the faces and unknown properties, big endian.
    std::string s =
        "ply\nformat binary_big_endian 1.0\ncomment crafted\nelement vertex 4\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nproperty short junk\n"
        "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
        "element face 1\nproperty uchar flags\nproperty list uchar ushort vertex_index\nproperty list uchar float texcoord\n"
        "end_header\n";
    const float pos[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    for (const auto& p : pos) {
        for (float v : p) s += f32be(v);
        s += std::string{char(255), char(0), char(51)};
        s += std::string{char(0x12), char(0x34)};
    }
    s += be32(0) + be32(1);                                   // the edge
    s += std::string{char(7), char(4)};                       // flags, 4 indices
    for (int i : {0, 1, 2, 3}) s += std::string{char(0), char(i)};
    s += std::string{char(2)} + f32be(0.5f) + f32be(0.5f);    // skipped list
    TempDir dir;
    const Mesh m = loadMesh(dir.write("be.PLY", s));
    ASSERT_EQ(m.positions.size(), 4u);
    EXPECT_EQ(m.positions[2], (Vec3{1, 1, 0}));
    ASSERT_EQ(m.triangleCount(), 2u);
    EXPECT_EQ(m.indices, (std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}));
    ASSERT_EQ(m.colors.size(), 4u);
    EXPECT_FLOAT_EQ(m.colors[0].x, 1.0f);
    EXPECT_FLOAT_EQ(m.colors[0].z, 0.2f);
    for (const Vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(ImportPly, AsciiUvNames) {
    TempDir dir;
    for (const char* names : {"u v", "s t", "texture_u texture_v"}) {
        std::string u(names), v = u.substr(u.find(' ') + 1);
        u = u.substr(0, u.find(' '));
        const std::string s = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                              "property float " + u + "\nproperty float " + v + "\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n0 0 0 0 0\n1 0 0 1 0\n0 1 0 0 0.75\n3 0 1 2\n";
        const Mesh m = loadPly(dir.write("uv.ply", s));
        ASSERT_EQ(m.uvs.size(), 3u) << names;
        EXPECT_FLOAT_EQ(m.uvs[2].y, 0.75f) << names;
    }
}

TEST(ImportPly, BadInput) {
    TempDir dir;
    const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                             "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_IMPORT_ERROR(loadPly(dir.write("a.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n")), "a.ply:13:",
                        "vertex index 3 out of range");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("b.ply", head + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n")), "b.ply:11:", "NaN");
    // Found by the PLY fuzzer: an ASCII index such as 4e25 is integer-valued but fits no integer
    // type; the message converted it to long long (undefined behaviour).
    EXPECT_IMPORT_ERROR(loadPly(dir.write("h.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 4e25\n")), "h.ply:13:",
                        "vertex index 4e+25 out of range");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("c.ply", head + "0 0 0\n1 0 0\n0 1\n")), "c.ply:", "end of file");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("d.ply", head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.5\n")), "d.ply:13:", "integer");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("e.ply", "plx\nformat ascii 1.0\n")), "e.ply:1:", "not a PLY");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("f.ply", "ply\nformat ascii 1.0\nelement vertex 3\n")), "f.ply:", "end_header");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("g.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float128 x\nend_header\n")),
                        "g.ply:4:", "unknown type");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("h.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n")), "h.ply:2:",
                        "unknown format");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("i.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n2\n")),
                        "i.ply:3:", "x, y, z");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("j.ply", "ply\nelement vertex 1\nproperty float x\nend_header\n1\n")), "j.ply:", "format");
    // Absurd counts: rejected from the header, before any allocation.
    EXPECT_IMPORT_ERROR(loadPly(dir.write("k.ply",
                                          "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
                                          "property float y\nproperty float z\nend_header\n" + std::string(36, '\0'))),
                        "k.ply:3:", "4000000000", "absurd");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("l.ply",
                                          "ply\nformat ascii 1.0\nelement vertex 18446744073709551615\nproperty float x\n"
                                          "property float y\nproperty float z\nend_header\n0 0 0\n")),
                        "l.ply:3:");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("m.ply", "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n")), "m.ply:3:",
                        "non-negative");
    // A binary list length that runs past the end of the file.
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) bin += f32(float(i % 2));
    bin += le32(0xFFFFFFF0u) + le32(0) + le32(1) + le32(2);
    const std::string at = "n.ply: byte " + std::to_string(bin.size() - 16) + ":";  // the list count
    EXPECT_IMPORT_ERROR(loadPly(dir.write("n.ply", bin)), at.c_str(), "impossible length");
    // The same file with its last vertex cut in half: truncated, with the byte of the value.
    std::string cutBin = bin.substr(0, bin.size() - 16 - 2);
    EXPECT_IMPORT_ERROR(loadPly(dir.write("n2.ply", cutBin)), "n2.ply:", "truncated");
    // Face before vertex; face without index list; garbage header keyword.
    EXPECT_IMPORT_ERROR(loadPly(dir.write("o.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                                                   "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                                   "end_header\n3 0 1 2\n0 0 0\n1 0 0\n0 1 0\n")),
                        "o.ply:3:", "before");
    EXPECT_IMPORT_ERROR(loadPly(dir.write("p.ply", "ply\nformat ascii 1.0\nbogus line\nend_header\n")), "p.ply:",
                        "no element 'vertex'");
    // A free-text header line (Blender 2.4 writes one) is skipped with a warning.
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    EXPECT_NO_THROW(loadPly(dir.write("q.ply", head.substr(0, 21) + "Created by hand\n" + head.substr(21) +
                                                 "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), opt));
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("line 3"), std::string::npos) << warnings[0];
}

// ---- STL -------------------------------------------------------------------------------------

TEST(ImportStl, AsciiModels) {
    const Mesh t = loadStl(assimpModel("STL/triangle.stl"));
    EXPECT_EQ(t.triangleCount(), 1u);
    EXPECT_EQ(t.positions.size(), 3u);
    EXPECT_NEAR(t.normals[0].z, 1.0f, 1e-6f);  // from the winding
    EXPECT_EQ(loadStl(assimpModel("STL/triangle_with_two_solids.stl")).triangleCount(), 2u);
    EXPECT_EQ(loadStl(assimpModel("STL/triangle_with_empty_solid.stl")).triangleCount(), 1u);
}

TEST(ImportStl, AsciiAndBinarySpiderAgree) {
    const Mesh a = loadStl(assimpModel("STL/Spider_ascii.stl"));
    const Mesh b = loadStl(assimpModel("STL/Spider_binary.stl"));
    EXPECT_EQ(a.triangleCount(), b.triangleCount());
    EXPECT_EQ(b.triangleCount(), (68484u - 84u) / 50u);
    EXPECT_LT(b.positions.size(), 3 * b.triangleCount());  // welded
    const Aabb ba = a.bounds(), bb = b.bounds();
    EXPECT_NEAR(ba.lo.x, bb.lo.x, 1e-3f);
    EXPECT_NEAR(ba.hi.y, bb.hi.y, 1e-3f);
}

TEST(ImportStl, BinaryThatStartsWithSolid) {
    TempDir dir;
    const std::string s = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0, 0, 1, 0}}, "solid but binary");
    const Mesh m = loadStl(dir.write("s.stl", s));
    EXPECT_EQ(m.triangleCount(), 2u);
    EXPECT_EQ(m.positions.size(), 4u);  // the shared edge welded
    EXPECT_EQ(stats(m).boundaryEdges, 4u);
    EXPECT_EQ(loadMesh(assimpModel("STL/Wuson.stl")).triangleCount(), (186684u - 84u) / 50u);
}

TEST(ImportStl, BadInput) {
    TempDir dir;
    const std::string good = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}});
    EXPECT_IMPORT_ERROR(loadStl(dir.write("t.stl", good.substr(0, good.size() - 1))), "t.stl: byte 80:", "size mismatch",
                        "1 triangles");
    std::string huge = good;
    huge[83] = char(0x7f);  // count ~ 2 billion, 134 bytes of file
    EXPECT_IMPORT_ERROR(loadStl(dir.write("h.stl", huge)), "h.stl: byte 80:", "size mismatch");
    const std::string nan = binaryStl({{0, 0, 0, std::nanf(""), 0, 0, 0, 1, 0}});
    EXPECT_IMPORT_ERROR(loadStl(dir.write("n.stl", nan)), "n.stl: byte 108:", "NaN");
    EXPECT_IMPORT_ERROR(loadStl(dir.write("short.stl", "hello")), "short.stl:", "not an STL");
    const std::string ascii = "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n";
    EXPECT_NO_THROW(loadStl(dir.write("ok.stl", ascii)));
    EXPECT_IMPORT_ERROR(loadStl(dir.write("a.stl", ascii.substr(0, 60))), "a.stl:5:", "end of file");
    std::string badnum = ascii;
    badnum.replace(badnum.find("vertex 1 0 0"), 12, "vertex 1 q 0");
    EXPECT_IMPORT_ERROR(loadStl(dir.write("b.stl", badnum)), "b.stl:5:", "'q'");
    std::string inf = ascii;
    inf.replace(inf.find("vertex 1 0 0"), 12, "vertex 1 inf 0");
    EXPECT_IMPORT_ERROR(loadStl(dir.write("c.stl", inf)), "c.stl:5:", "infinite");
    EXPECT_IMPORT_ERROR(loadStl(dir.write("d.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nendloop\nendfacets\n")),
                        "d.stl:6:", "endfacet");
    EXPECT_IMPORT_ERROR(loadStl(dir.write("e.stl", std::string("solid \0\0\0", 9))), "e.stl:", "binary data");
}

// ---- truncated copies of every valid model -----------------------------------------------------

TEST(Import, TruncatedCopiesNeverCrash) {
    TempDir dir;
    int files = 0, cuts = 0, errors = 0;
    for (const char* folder : {"OBJ", "PLY", "STL"}) {
        for (const auto& e : std::filesystem::directory_iterator(assimpModel(folder))) {
            if (!e.is_regular_file()) continue;
            std::string ext = e.path().extension().string();
            for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
            if (ext != ".obj" && ext != ".ply" && ext != ".stl") continue;
            const std::string bytes = prism::test::readBytes(e.path().string());
            bool loads = true;
            try {
                (void)loadMesh(e.path().string());
            } catch (const Error&) {
                loads = false;
            }
            if (!loads) continue;  // only valid models are truncated
            ++files;
            for (double f : {0.0001, 0.01, 0.1, 0.25, 0.5, 0.77, 0.9, 0.97}) {
                const std::size_t n = std::max<std::size_t>(1, std::size_t(double(bytes.size()) * f));
                if (n >= bytes.size()) continue;
                const std::string cut = dir.write("cut" + ext, std::string_view(bytes).substr(0, n));
                ++cuts;
                const std::string msg = errorOf([&] { (void)loadMesh(cut); });
                if (!msg.empty()) {
                    ++errors;
                    EXPECT_NE(msg.find("cut" + ext), std::string::npos) << msg;
                } else {
                    // Only text formats cut exactly between records may survive: OBJ (line based)
                    // and an ASCII STL cut right after an "endsolid". Binary files never do.
                    const bool text = ext == ".obj" || bytes.compare(0, 5, "solid") == 0;
                    EXPECT_TRUE(text && (ext == ".obj" || bytes.substr(0, n).rfind("endsolid") != std::string::npos))
                        << e.path() << " cut at " << n << " loaded without error";
                }
            }
        }
    }
    EXPECT_GT(files, 15);
    EXPECT_GT(errors, cuts / 2);
    std::printf("truncated copies: %d models, %d cuts, %d errors\n", files, cuts, errors);
}

// A small deterministic fuzz: random byte edits of small valid models in every format. Only
// prism::Error may come out (anything else fails the test; a crash fails the program).
TEST(Import, MutatedCopiesOnlyThrowError) {
    TempDir dir;
    std::mt19937 rng(12345);
    int errors = 0, loads = 0;
    for (const char* f : {"OBJ/box.obj", "OBJ/cube_usemtl.obj", "PLY/cube.ply", "PLY/cube_binary.ply", "PLY/cube_uv.ply",
                          "STL/triangle.stl", "STL/Spider_binary.stl", "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"}) {
        const std::string bytes = prism::test::readBytes(assimpModel(f));
        const std::string ext = std::filesystem::path(f).extension().string();
        for (int iter = 0; iter < 150; ++iter) {
            std::vector<char> m(bytes.begin(), bytes.end());  // (a vector: GCC 12 -Wrestrict misfires on string edits)
            const int edits = 1 + int(rng() % 8);
            for (int e = 0; e < edits; ++e) {
                const std::size_t at = rng() % m.size();
                const auto it = m.begin() + std::ptrdiff_t(at);
                switch (rng() % 3) {
                    case 0: *it = char(rng()); break;  // overwrite
                    case 1: m.erase(it, it + std::ptrdiff_t(std::min<std::size_t>(1 + rng() % 16, m.size() - at))); break;
                    default: m.insert(it, "0123456789-.e \n/"[rng() % 16]);  // insert a plausible char
                }
                if (m.empty()) m.push_back('x');
            }
            const std::string path = dir.write("fuzz" + ext, std::string_view(m.data(), m.size()));
            try {
                (void)loadMesh(path);
                ++loads;
            } catch (const Error&) {
                ++errors;
            } catch (const std::exception& e) {
                ADD_FAILURE() << f << " iteration " << iter << ": non-prism exception " << e.what();
            }
        }
    }
    std::printf("mutated copies: %d loaded, %d errors\n", loads, errors);
    EXPECT_GT(errors, 0);
}
