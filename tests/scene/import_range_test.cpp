// Reading a range of a mesh file's triangles (prism/scene/import_range.h): the same mesh, byte
// for byte, as loading the whole file and cutting the range out of it, for every range.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include "prism/api/request.h"
#include "prism/distributed/share.h"
#include "prism/geometry/mesh.h"
#include "prism/scene/import.h"
#include "prism/scene/import_range.h"
#include "support/geometry_files.h"

using namespace prism;

namespace {

/// A binary STL of these triangles (9 floats each).
std::string rangeTestStl(const std::vector<std::array<float, 9>>& tris) {
    std::string s(80, ' ');
    const std::uint32_t n = std::uint32_t(tris.size());
    s.append(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : tris) {
        const float normal[3] = {0, 0, 0};
        s.append(reinterpret_cast<const char*>(normal), 12);
        s.append(reinterpret_cast<const char*>(t.data()), 36);
        s.append(2, '\0');
    }
    return s;
}

/// A bumpy grid of w x h quads (shared vertices, so the normals need the neighbours), a
/// degenerate triangle, a triangle repeated later (the same positions: welded), and a vertex at
/// -0 where the first appearance is +0.
std::vector<std::array<float, 9>> rangeTestGrid(int w, int h) {
    auto z = [](int i, int j) { return 0.3f * std::sin(float(i) * 0.9f) * std::cos(float(j) * 0.7f); };
    std::vector<std::array<float, 9>> t;
    for (int j = 0; j < h; ++j)
        for (int i = 0; i < w; ++i) {
            const float x0 = float(i), x1 = float(i + 1), y0 = float(j), y1 = float(j + 1);
            t.push_back({x0, y0, z(i, j), x1, y0, z(i + 1, j), x1, y1, z(i + 1, j + 1)});
            t.push_back({x0, y0, z(i, j), x1, y1, z(i + 1, j + 1), x0, y1, z(i, j + 1)});
        }
    t.push_back({0, 0, z(0, 0), 1, 0, z(1, 0), 2, 0, z(2, 0)});  // nearly degenerate
    t.push_back({5, 5, 5, 5, 5, 5, 5, 5, 5});                    // degenerate
    t.push_back(t[7]);                                            // the same triangle again
    t.push_back({-0.0f, -0.0f, z(0, 0), 1, -1, 0, 0, -1, 0.5f});   // -0 welds with +0
    return t;
}

void expectSameRangeMesh(const Mesh& a, const Mesh& b) {
    ASSERT_EQ(a.positions.size(), b.positions.size());
    ASSERT_EQ(a.normals.size(), b.normals.size());
    if (!a.positions.empty()) {  // (memcmp of an empty vector's null data() is undefined)
        EXPECT_EQ(std::memcmp(a.positions.data(), b.positions.data(), a.positions.size() * sizeof(Vec3)), 0);
    }
    if (!a.normals.empty()) {
        EXPECT_EQ(std::memcmp(a.normals.data(), b.normals.data(), a.normals.size() * sizeof(Vec3)), 0);
    }
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.uvs.size(), b.uvs.size());
    EXPECT_EQ(a.colors.size(), b.colors.size());
    EXPECT_EQ(a.materialIds, b.materialIds);
}

}  // namespace

TEST(ImportRange, EveryRangeOfABinaryStlIsTheWholeMeshsRange) {
    test::TempDir dir;
    const auto tris = rangeTestGrid(9, 7);
    const std::string path = dir.write("grid.stl", rangeTestStl(tris));
    ASSERT_EQ(rangeReadableTriangles(path), tris.size());
    const Mesh whole = loadMesh(path);
    ASSERT_EQ(whole.triangleCount(), tris.size());
    const std::size_t n = tris.size();
    for (std::size_t b : {std::size_t(0), std::size_t(1), std::size_t(17), std::size_t(63), n - 3, n})
        for (std::size_t e : {b, b + 1, b + 40, n}) {
            if (e > n || e < b) continue;
            SCOPED_TRACE("triangles [" + std::to_string(b) + ", " + std::to_string(e) + ")");
            const MeshFileRange r = loadMeshRange(path, b, e);
            expectSameRangeMesh(r.mesh, triangleRange(whole, b, e));
            EXPECT_EQ(r.fileTriangles, n);
            EXPECT_EQ(r.bytesRead, 84 + 50 * (e - b + n));  // the range, then the whole file streamed
            Aabb box;
            for (const Vec3& p : whole.positions) box.extend(p);
            EXPECT_EQ(r.fileBounds.lo, box.lo);
            EXPECT_EQ(r.fileBounds.hi, box.hi);
        }
    ImportOptions angle;
    angle.weighting = NormalWeighting::Angle;
    expectSameRangeMesh(loadMeshRange(path, 20, 90, angle).mesh, triangleRange(loadMesh(path, angle), 20, 90));
}

TEST(ImportRange, AsciiStlAndPlyAreReadWhole) {
    test::TempDir dir;
    EXPECT_FALSE(rangeReadableTriangles(dir.write("a.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                                           "vertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n")));
    EXPECT_FALSE(rangeReadableTriangles(dir.write("b.ply", "ply\nformat ascii 1.0\nend_header\n")));
    EXPECT_FALSE(rangeReadableTriangles(dir.write("short.stl", std::string(83, ' '))));
    EXPECT_NE(test::errorOf([&] { (void)rangeReadableTriangles(dir.path() + "/missing.stl"); }).find("no such file"),
              std::string::npos);
}

TEST(ImportRange, ErrorsAreTheWholeFileLoadersAndNameTheFile) {
    test::TempDir dir;
    auto tris = rangeTestGrid(3, 3);
    tris[13][4] = std::nanf("");
    const std::string bad = dir.write("nan.stl", rangeTestStl(tris));
    const std::string whole = test::errorOf([&] { (void)loadMesh(bad); });
    ASSERT_FALSE(whole.empty());
    // A NaN outside the range read is found too (the whole file is checked), with the same message.
    EXPECT_EQ(test::errorOf([&] { (void)loadMeshRange(bad, 0, 2); }), whole);
    const std::string ok = dir.write("ok.stl", rangeTestStl(rangeTestGrid(3, 3)));
    ImportOptions few;
    few.maxTriangles = 5;
    EXPECT_NE(test::errorOf([&] { (void)loadMeshRange(ok, 0, 2, few); }).find("over the limit of 5"), std::string::npos);
    EXPECT_NE(test::errorOf([&] { (void)loadMeshRange(ok, 3, 1000); }).find("outside the file's"), std::string::npos);
}

TEST(ImportRange, ALoadedShareIsTheWholeScenesShare) {
    // loadScene with a triangle range: the share scene of the whole load (mesh, global ids,
    // camera framed to the whole file, --fit of the whole file, default light).
    test::TempDir dir;
    const std::string path = dir.write("grid.stl", rangeTestStl(rangeTestGrid(12, 10)));
    for (bool fit : {false, true}) {
        SceneRequest rq;
        rq.input = path;
        rq.fit = fit;
        const SceneFile all = loadScene(rq);
        const std::size_t n = all.scene.meshes[0].mesh->triangleCount();
        for (const distributed::Share& sh : distributed::splitShares(std::vector<std::size_t>{n}, 3, 16)) {
            SCOPED_TRACE("share [" + std::to_string(sh.begin) + ", " + std::to_string(sh.end) + ")" + (fit ? " --fit" : ""));
            SceneRequest part = rq;
            part.triangles = SceneRequest::TriangleRange{sh.begin, sh.end};
            const SceneFile mine = loadScene(part);
            const Scene expected = distributed::shareScene(all.scene, sh);
            ASSERT_EQ(mine.scene.meshes.size(), 1u);
            ASSERT_EQ(expected.meshes.size(), sh.begin < sh.end ? 1u : 0u);
            if (!expected.meshes.empty()) {
                expectSameRangeMesh(*mine.scene.meshes[0].mesh, *expected.meshes[0].mesh);
                EXPECT_EQ(mine.scene.meshes[0].firstId, expected.meshes[0].firstId);
                EXPECT_EQ(std::memcmp(&mine.scene.meshes[0].model, &expected.meshes[0].model, sizeof(Mat4)), 0);
            }
            const Camera &c = mine.scene.camera, &d = all.scene.camera;
            EXPECT_EQ(std::memcmp(&c.eye, &d.eye, sizeof(Vec3)), 0);
            EXPECT_EQ(std::memcmp(&c.target, &d.target, sizeof(Vec3)), 0);
            EXPECT_EQ(std::memcmp(&c.up, &d.up, sizeof(Vec3)), 0);
            EXPECT_EQ(c.near, d.near);
            EXPECT_EQ(c.far, d.far);
            EXPECT_EQ(c.fovy, d.fovy);
            ASSERT_EQ(mine.scene.lights.size(), all.scene.lights.size());
            for (std::size_t i = 0; i < all.scene.lights.size(); ++i)
                EXPECT_EQ(std::memcmp(&mine.scene.lights[i].position, &all.scene.lights[i].position, sizeof(Vec4)), 0);
        }
    }
    SceneRequest demo;
    demo.triangles = SceneRequest::TriangleRange{0, 1};
    EXPECT_NE(test::errorOf([&] { (void)loadScene(demo); }).find("only a mesh file"), std::string::npos);
}

TEST(ImportRange, AScenesShareReadsItsMeshFilesByRanges) {
    // loadScene with a share of a scene file: the binary STL meshes are read by ranges (one
    // with "fit", one with angle-weighted normals), the cube is cut; the meshes equal the
    // share scene of the whole load, with the global ids; the sphere stays in every share, the
    // last one drawing it.
    test::TempDir dir;
    // (Over kMinSplitTriangles each, so that shares cut them.)
    dir.write("a.stl", rangeTestStl(rangeTestGrid(60, 40)));
    dir.write("b.stl", rangeTestStl(rangeTestGrid(50, 45)));
    const std::string scene = dir.write("s.json", R"({
      "camera": {"eye": [0, 3, 30], "target": [0, 0, 0]},
      "objects": [
        {"type": "cube", "size": 0.5},
        {"type": "mesh", "file": "a.stl", "transform": {"translate": [-1, 0, 0]}},
        {"type": "sphere", "center": [0, -0.5, 1], "radius": 0.4},
        {"type": "mesh", "file": "b.stl", "fit": true, "normals": "angle", "transform": {"rotate": {"angle": 30, "axis": [0, 1, 0]}}}
      ]})");
    SceneRequest rq;
    rq.input = scene;
    const SceneFile all = loadScene(rq);
    ASSERT_FALSE(all.share);
    const std::vector<std::size_t> counts = distributed::meshTriangleCounts(all.scene);
    ASSERT_EQ(counts.size(), 3u);
    for (int processes : {1, 2, 3, 5}) {
        const std::vector<distributed::Share> shares = distributed::splitShares(counts, processes, distributed::kMinSplitTriangles);
        for (int rank = 0; rank < processes; ++rank) {
            SCOPED_TRACE("process " + std::to_string(rank) + " of " + std::to_string(processes));
            SceneRequest part = rq;
            part.share = SceneRequest::ShareOf{rank, processes};
            const SceneFile mine = loadScene(part);
            distributed::Share sh = shares[std::size_t(rank)];
            ASSERT_TRUE(mine.share);
            EXPECT_EQ(mine.share->analytic, sh.analytic);
            EXPECT_EQ(mine.share->ranges, sh.end > counts[0]);  // it reaches a.stl or b.stl
            sh.analytic = true;  // (kept in every share's scene)
            const Scene expected = distributed::shareScene(all.scene, sh);
            ASSERT_EQ(mine.scene.meshes.size(), expected.meshes.size());
            for (std::size_t i = 0; i < expected.meshes.size(); ++i) {
                expectSameRangeMesh(*mine.scene.meshes[i].mesh, *expected.meshes[i].mesh);
                EXPECT_EQ(mine.scene.meshes[i].firstId, expected.meshes[i].firstId);
                EXPECT_EQ(std::memcmp(&mine.scene.meshes[i].model, &expected.meshes[i].model, sizeof(Mat4)), 0);
            }
            EXPECT_EQ(mine.scene.spheres.size(), 1u);
            EXPECT_EQ(mine.scene.firstAnalyticId, expected.firstAnalyticId);
            // Every file is still known, so that no output replaces one of them.
            for (const char* f : {"/a.stl", "/b.stl"})
                EXPECT_NE(std::find(mine.inputFiles.begin(), mine.inputFiles.end(), dir.path() + f), mine.inputFiles.end()) << f;
        }
    }
    // A mesh file input with a share: read by ranges, its share.
    SceneRequest mesh;
    mesh.input = dir.path() + "/a.stl";
    mesh.share = SceneRequest::ShareOf{1, 2};
    const SceneFile half = loadScene(mesh);
    ASSERT_TRUE(half.share && half.share->ranges);
    SceneRequest whole;
    whole.input = mesh.input;
    EXPECT_LT(half.scene.meshes[0].mesh->triangleCount(), loadScene(whole).scene.meshes[0].mesh->triangleCount());
    mesh.share = SceneRequest::ShareOf{2, 2};
    EXPECT_NE(test::errorOf([&] { (void)loadScene(mesh); }).find("rank"), std::string::npos);
}
