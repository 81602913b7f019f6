// Reading a range of a binary PLY file's triangles (prism/scene/import_range.h): the same mesh,
// byte for byte, as loading the whole file and cutting the range out of it (polygons fanned,
// stored and computed normals, welded positions, both byte orders), the same errors, and a
// process holding one piece of the file at a time, never the whole of it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>

#include "prism/api/request.h"
#include "prism/distributed/share.h"
#include "prism/geometry/mesh.h"
#include "prism/scene/import.h"
#include "prism/scene/import_range.h"
#include "support/geometry_files.h"
#include "support/random_ply.h"

namespace prism::test {
namespace {

template <class T>
bool sameVectorBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

void expectSameMesh(const Mesh& a, const Mesh& b) {
    EXPECT_TRUE(sameVectorBits(a.positions, b.positions));
    EXPECT_TRUE(sameVectorBits(a.normals, b.normals));
    EXPECT_TRUE(sameVectorBits(a.uvs, b.uvs));
    EXPECT_TRUE(sameVectorBits(a.colors, b.colors));
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.materialIds, b.materialIds);
}

struct PlyShape {
    bool bigEndian = false;
    bool normals = false, uvs = false, colors = false;
    bool zeroNormals = false;   ///< some stored normals are (0, 0, 0): computed in their place
    bool intCounts = false;     ///< "property list int uint vertex_indices"
    bool extraFaceProp = false; ///< a uchar after each face's list
    bool elementsAround = false;///< an element with a list before the vertices and after the faces
};

/// A bumpy grid of w x h cells: quads, pairs of triangles and a pentagon here and there; then
/// the first row's vertices again (the same positions: their normals weld with the first row's)
/// used by a strip of faces, a vertex at -0 where another is at +0, a degenerate face and an
/// unused vertex.
std::string gridPly(int w, int h, const PlyShape& s) {
    struct V {
        float p[3];
    };
    std::vector<V> vs;
    auto z = [](int i, int j) { return 0.3f * std::sin(float(i) * 0.9f) * std::cos(float(j) * 0.7f); };
    for (int j = 0; j <= h; ++j)
        for (int i = 0; i <= w; ++i) vs.push_back({{float(i), float(j), z(i, j)}});
    const int grid = int(vs.size());
    for (int i = 0; i <= w; ++i) vs.push_back({{float(i), 0.0f, z(i, 0)}});  // row 0 again
    vs.push_back({{-0.0f, -1.0f, 0.0f}});  // a -0 (x) ...
    vs.push_back({{0.0f, -1.0f, 0.0f}});   // ... and a +0 at the same place
    vs.push_back({{1.0f, -1.0f, 0.5f}});
    vs.push_back({{7.0f, 7.0f, 7.0f}});    // unused
    auto at = [&](int i, int j) { return std::uint32_t(j * (w + 1) + i); };
    std::vector<std::vector<std::uint32_t>> faces;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if ((i + j) % 3 == 0) faces.push_back({a, b, c, d});
            else if ((i + j) % 3 == 1) faces.push_back({a, b, c}), faces.push_back({a, c, d});
            else if (i + 1 < w) faces.push_back({a, b, at(i + 2, j), at(i + 1, j + 1), d}), ++i;  // a pentagon
            else faces.push_back({a, c, d}), faces.push_back({a, b, c});
        }
    for (int i = 0; i < w; ++i)  // a strip below row 0, on row 0's copies
        faces.push_back({std::uint32_t(grid + i + 1), std::uint32_t(grid + i), std::uint32_t(grid + w + 2)});
    faces.push_back({std::uint32_t(grid + w + 1), std::uint32_t(grid + w + 3), std::uint32_t(grid + w + 2)});
    faces.push_back({at(2, 2), at(2, 2), at(2, 2)});  // degenerate

    const bool be = s.bigEndian;
    std::string hd = std::string("ply\nformat ") + (be ? "binary_big_endian" : "binary_little_endian") + " 1.0\n";
    hd += "comment a test grid\n";
    if (s.elementsAround) hd += "element info 2\nproperty list uchar ushort codes\nproperty float weight\n";
    hd += "element vertex " + std::to_string(vs.size()) + "\nproperty float x\nproperty float y\nproperty float z\n";
    if (s.normals) hd += "property float nx\nproperty float ny\nproperty float nz\n";
    if (s.uvs) hd += "property float u\nproperty float v\n";
    if (s.colors) hd += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    hd += "property double confidence\n";
    hd += "element face " + std::to_string(faces.size()) + "\n";
    hd += s.intCounts ? "property list int uint vertex_indices\n" : "property list uchar int vertex_indices\n";
    if (s.extraFaceProp) hd += "property uchar flags\n";
    if (s.elementsAround) hd += "element edge 3\nproperty int vertex1\nproperty list uchar int more\n";
    hd += "end_header\n";
    std::string body;
    if (s.elementsAround)
        for (int k = 0; k < 2; ++k) {
            putValue(body, "uchar", 3, be);
            for (int q = 0; q < 3; ++q) putValue(body, "ushort", 7 * q + k, be);
            putValue(body, "float", 0.5, be);
        }
    for (std::size_t i = 0; i < vs.size(); ++i) {
        for (float c : vs[i].p) putValue(body, "float", c, be);
        if (s.normals) {
            const bool zero = s.zeroNormals && i % 7 == 3;
            putValue(body, "float", zero ? 0.0 : 0.1 * double(i % 5), be);
            putValue(body, "float", zero ? 0.0 : -0.2, be);
            putValue(body, "float", zero ? 0.0 : 2.0 + double(i % 3), be);
        }
        if (s.uvs) putValue(body, "float", double(i) / 97.0, be), putValue(body, "float", double(i % 11) / 10.0, be);
        if (s.colors)
            for (int k = 0; k < 3; ++k) putValue(body, "uchar", double((i * 37 + std::size_t(k) * 91) % 256), be);
        putValue(body, "double", double(i) * 0.25, be);
    }
    for (const auto& f : faces) {
        putValue(body, s.intCounts ? "int" : "uchar", double(f.size()), be);
        for (std::uint32_t v : f) putValue(body, s.intCounts ? "uint" : "int", double(v), be);
        if (s.extraFaceProp) putValue(body, "uchar", 9, be);
    }
    if (s.elementsAround)
        for (int k = 0; k < 3; ++k) {
            putValue(body, "int", k, be);
            putValue(body, "uchar", 1, be);
            putValue(body, "int", k + 1, be);
        }
    return hd + body;
}

/// Every range of interest of a file: at its ends, inside a polygon's fan, the shares of 1 to 5
/// processes.
std::vector<std::array<std::size_t, 2>> rangesOf(std::size_t n) {
    std::vector<std::array<std::size_t, 2>> r = {{0, n}, {0, 0}, {n, n}, {0, 1}, {1, 2}, {n - 1, n}, {3, n - 3}};
    for (std::size_t p = 2; p <= 5; ++p)
        for (std::size_t k = 0; k < p; ++k) r.push_back({k * n / p, (k + 1) * n / p});
    return r;
}

void expectEveryRangeIsTheWholeMeshsRange(const std::string& path, const ImportOptions& options = {}) {
    const Mesh whole = loadMesh(path, options);
    const std::optional<std::size_t> n = rangeReadableTriangles(path);
    ASSERT_TRUE(n);
    ASSERT_EQ(*n, whole.triangleCount());
    Aabb box;
    for (const Vec3& p : whole.positions) box.extend(p);
    for (const auto& [b, e] : rangesOf(*n)) {
        SCOPED_TRACE("triangles [" + std::to_string(b) + ", " + std::to_string(e) + ")");
        const MeshFileRange r = loadMeshRange(path, b, e, options);
        expectSameMesh(r.mesh, triangleRange(whole, b, e));
        EXPECT_EQ(r.fileTriangles, *n);
        EXPECT_EQ(r.fileBounds.lo, box.lo);
        EXPECT_EQ(r.fileBounds.hi, box.hi);
    }
}

TEST(ImportRangePly, EveryRangeIsTheWholeMeshsRange) {
    TempDir dir;
    // Without normals (computed, welded), little endian, quads and pentagons fanned.
    expectEveryRangeIsTheWholeMeshsRange(dir.write("plain.ply", gridPly(11, 7, {})));
    ImportOptions angle;
    angle.weighting = NormalWeighting::Angle;
    expectEveryRangeIsTheWholeMeshsRange(dir.write("angle.ply", gridPly(9, 6, {})), angle);
    ImportOptions none;
    none.computeMissingNormals = false;
    expectEveryRangeIsTheWholeMeshsRange(dir.write("none.ply", gridPly(9, 6, {})), none);
    // Big endian (the general reader), every attribute stored.
    PlyShape be;
    be.bigEndian = be.normals = be.uvs = be.colors = true;
    expectEveryRangeIsTheWholeMeshsRange(dir.write("be.ply", gridPly(10, 5, be)));
    // Stored normals, some zero: those computed; int counts, a property after the list,
    // elements with lists before the vertices and after the faces.
    PlyShape odd;
    odd.normals = odd.zeroNormals = odd.intCounts = odd.extraFaceProp = odd.elementsAround = true;
    std::vector<std::string> warnings;
    ImportOptions warned;
    warned.warnings = &warnings;
    expectEveryRangeIsTheWholeMeshsRange(dir.write("odd.ply", gridPly(8, 8, odd)), warned);
    EXPECT_FALSE(warnings.empty());
    odd.bigEndian = true;
    odd.zeroNormals = false;
    expectEveryRangeIsTheWholeMeshsRange(dir.write("odd-be.ply", gridPly(8, 8, odd)), none);
}

TEST(ImportRangePly, RandomFilesGiveTheWholeReadersMeshesAndErrors) {
    // The random layouts of the fast-path test, whole and damaged (a NaN position, an index out
    // of range, a face of two corners, a truncated face section, a negative index; the triangle
    // limit): each range gives triangleRange of the whole mesh, or the whole reader's message.
    TempDir d;
    std::mt19937 rng(7);
    std::size_t meshes = 0, errors = 0;
    for (int i = 0; i < 80; ++i) {
        const Break brk = i < 40 ? Break::None : Break(1 + i % 5);
        const std::string path = d.write("r" + std::to_string(i) + ".ply", randomPly(rng, brk, i % 4 == 3));
        ImportOptions options;
        if (i % 13 == 0) options.maxTriangles = 15;
        Mesh whole;
        const std::string wholeError = errorOf([&] { whole = loadMesh(path, options); });
        const std::optional<std::size_t> n = rangeReadableTriangles(path, options);
        ASSERT_TRUE(n) << path;
        if (wholeError.empty()) {
            ASSERT_EQ(*n, whole.triangleCount()) << path;
        }
        for (const auto& range : std::vector<std::array<std::size_t, 2>>{{0, *n}, {0, *n / 3}, {*n / 2, *n}, {*n, *n}}) {
            const std::size_t b = range[0], e = range[1];  // (not a structured binding: captured below)
            SCOPED_TRACE(path + " [" + std::to_string(b) + ", " + std::to_string(e) + ")");
            MeshFileRange r;
            const std::string error = errorOf([&] { r = loadMeshRange(path, b, e, options); });
            EXPECT_EQ(error, wholeError);
            if (error.empty()) {
                expectSameMesh(r.mesh, triangleRange(whole, b, e));
                ++meshes;
            } else {
                ++errors;
            }
        }
    }
    EXPECT_GT(meshes, 100u);
    EXPECT_GT(errors, 100u);
}

TEST(ImportRangePly, ErrorsNameTheFileThePlaceAndTheProblem) {
    TempDir dir;
    const std::string good = gridPly(6, 4, {});
    auto expectAsWhole = [&](const std::string& name, const std::string& bytes, const std::string& says) {
        const std::string path = dir.write(name, bytes);
        const std::string whole = errorOf([&] { (void)loadMesh(path); });
        ASSERT_NE(whole.find(path + ": byte "), std::string::npos) << whole;
        EXPECT_NE(whole.find(says), std::string::npos) << whole;
        const std::optional<std::size_t> n = rangeReadableTriangles(path);
        ASSERT_TRUE(n);
        EXPECT_EQ(errorOf([&] { (void)loadMeshRange(path, 0, std::min<std::size_t>(*n, 2)); }), whole);
        EXPECT_EQ(errorOf([&] { (void)loadMeshRange(path, *n / 2, *n); }), whole);
    };
    // A truncated face section.
    expectAsWhole("truncated.ply", good.substr(0, good.size() - 5), "truncated data: the file ends inside a vertex index");
    // Counts past the end: the last face's count raised (over what is left; over its own indices).
    std::string past = good;
    past[past.size() - 13] = char(40);
    expectAsWhole("past.ply", past, "list 'vertex_indices' has an impossible length");
    past[past.size() - 13] = char(4);
    expectAsWhole("past4.ply", past, "truncated data: the file ends inside a vertex index");
    // A vertex index out of range in a face of the second half.
    std::string bad = good;
    const std::uint32_t big = 5000;
    std::memcpy(&bad[bad.size() - 12], &big, 4);
    expectAsWhole("index.ply", bad, "vertex index 5000 out of range");
    // A range outside the file, and a file that is not readable by ranges.
    const std::string ok = dir.write("ok.ply", good);
    EXPECT_NE(errorOf([&] { (void)loadMeshRange(ok, 3, 100000); }).find("outside the file's"), std::string::npos);
    EXPECT_FALSE(rangeReadableTriangles(dir.write("a.ply", "ply\nformat ascii 1.0\nelement vertex 0\nend_header\n")));
}

TEST(ImportRangePly, AProcessHoldsOnePieceOfTheFileAtATime) {
    // A 2.7 MB file: a quarter of its triangles read through one buffer of at most 1 MiB (plus
    // the header's), the mesh a quarter of the whole one.
    TempDir dir;
    const std::string path = dir.write("big.ply", gridPly(300, 250, {}));
    const std::size_t size = readBytes(path).size();
    ASSERT_GT(size, std::size_t(2) << 20);
    const std::size_t n = *rangeReadableTriangles(path);
    const MeshFileRange r = loadMeshRange(path, n / 4, n / 2);
    EXPECT_LE(r.largestBuffer, (std::size_t(1) << 20) + 4096);
    EXPECT_GE(r.bytesRead, size);  // streamed: the checks and the normals see the whole file
    const Mesh whole = loadMesh(path);
    expectSameMesh(r.mesh, triangleRange(whole, n / 4, n / 2));
    EXPECT_LT(r.mesh.positions.size(), whole.positions.size() / 3);
}

TEST(ImportRangePly, AScenesShareReadsItsPlyFilesByRanges) {
    // A scene file with two binary PLY meshes (one without normals, one big endian with them):
    // every process's share equals the whole load's share scene, the meshes read by ranges.
    TempDir dir;
    dir.write("a.ply", gridPly(70, 40, {}));
    PlyShape be;
    be.bigEndian = be.normals = be.colors = true;
    dir.write("b.ply", gridPly(60, 45, be));
    const std::string scene = dir.write("s.json", R"({
      "camera": {"eye": [0, 3, 30], "target": [0, 0, 0]},
      "objects": [
        {"type": "cube", "size": 0.5},
        {"type": "mesh", "file": "a.ply", "transform": {"translate": [-1, 0, 0]}},
        {"type": "mesh", "file": "b.ply", "fit": true, "normals": "angle"}
      ]})");
    SceneRequest rq;
    rq.input = scene;
    const SceneFile all = loadScene(rq);
    const std::vector<std::size_t> counts = distributed::meshTriangleCounts(all.scene);
    for (int processes : {2, 3}) {
        const std::vector<distributed::Share> shares = distributed::splitShares(counts, processes, distributed::kMinSplitTriangles);
        for (int rank = 0; rank < processes; ++rank) {
            SCOPED_TRACE("process " + std::to_string(rank) + " of " + std::to_string(processes));
            SceneRequest part = rq;
            part.share = SceneRequest::ShareOf{rank, processes};
            const SceneFile mine = loadScene(part);
            distributed::Share sh = shares[std::size_t(rank)];
            ASSERT_TRUE(mine.share);
            EXPECT_EQ(mine.share->ranges, sh.end > counts[0]);
            sh.analytic = true;
            const Scene expected = distributed::shareScene(all.scene, sh);
            ASSERT_EQ(mine.scene.meshes.size(), expected.meshes.size());
            for (std::size_t i = 0; i < expected.meshes.size(); ++i) {
                // (A share holding a whole mesh keeps the vertices no triangle uses, which a
                // read by ranges leaves out: compared without them.)
                const Mesh& e = *expected.meshes[i].mesh;
                expectSameMesh(*mine.scene.meshes[i].mesh, triangleRange(e, 0, e.triangleCount()));
                EXPECT_EQ(mine.scene.meshes[i].firstId, expected.meshes[i].firstId);
                EXPECT_EQ(std::memcmp(&mine.scene.meshes[i].model, &expected.meshes[i].model, sizeof(Mat4)), 0);
            }
        }
    }
}

}  // namespace
}  // namespace prism::test
