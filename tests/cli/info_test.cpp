// `prism info FILE`: counts, bounds, attributes, materials and problems of a mesh or scene file,
// as text and JSON, and its errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "prism/scene/import.h"
#include "support/cli_run.h"

using prism::test::CliResult;
using prism::test::runCli;

namespace {

std::string testDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return prism::test::scratchDir(std::string("info-") + info->name());
}
void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// Two materials (one with a texture), normals and texture coordinates, four triangles: a square
// of two, a degenerate one (a repeated vertex) and a flap making edge 1-3 non-manifold.
const char* kMtl = "newmtl red\nKd 1 0 0\nKs 0.5 0.5 0.5\nNs 20\nnewmtl wood\nKd 0.6 0.4 0.2\nmap_Kd wood.png\n";
const char* kObj =
    "mtllib m.mtl\n"
    "v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nv 1 0.5 3\n"
    "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvt 0.5 0.5\n"
    "vn 0 0 1\n"
    "usemtl red\n"
    "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"
    "usemtl wood\n"
    "f 1/1/1 1/1/1 2/2/1\nf 1/1/1 3/3/1 5/5/1\n";

}  // namespace

TEST(Info, MeshJsonCountsBoundsMaterialsProblems) {
    const std::string dir = testDir();
    writeText(dir + "/m.mtl", kMtl);
    writeText(dir + "/model.obj", kObj);
    const CliResult r = runCli({"info", dir + "/model.obj", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["kind"], "mesh");
    EXPECT_EQ(j["triangles"], 4);
    EXPECT_EQ(j["materials"], 2);
    EXPECT_EQ(j["textures"], 1);
    // As the importer sees the file: the vertex count is what loadMesh makes of it.
    EXPECT_EQ(j["vertices"], prism::loadMesh(dir + "/model.obj").positions.size());
    EXPECT_EQ(j["bounds"]["min"], nlohmann::json::array({0.0, 0.0, 0.0}));
    EXPECT_EQ(j["bounds"]["max"], nlohmann::json::array({2.0, 1.0, 3.0}));
    EXPECT_EQ(j["attributes"]["normals"], true);
    EXPECT_EQ(j["attributes"]["uvs"], true);
    EXPECT_EQ(j["attributes"]["colors"], false);
    ASSERT_EQ(j["material_list"].size(), 2u);
    EXPECT_EQ(j["material_list"][0]["diffuse"], nlohmann::json::array({1.0, 0.0, 0.0}));
    EXPECT_EQ(j["material_list"][0]["shininess"], 20.0);
    EXPECT_NE(j["material_list"][1]["texture"].get<std::string>().find("wood.png"), std::string::npos);
    EXPECT_EQ(j["problems"]["degenerate_triangles"], 1);
    EXPECT_EQ(j["problems"]["non_manifold_edges"], 1);
    EXPECT_FALSE(j["topology"]["closed"].get<bool>());
    // The same as text.
    const CliResult t = runCli({"info", dir + "/model.obj"});
    ASSERT_EQ(t.status, 0) << t.err;
    for (const char* s : {"triangles:   4\n", "materials:   2\n", "textures:    1\n", "bounds:      min (0, 0, 0) max (2, 1, 3)",
                          "attributes:  positions, normals, uvs\n", "1 degenerate triangles", "1 non-manifold edges",
                          "material 0: diffuse (1, 0, 0)"})
        EXPECT_NE(t.out.find(s), std::string::npos) << s << "\n" << t.out;
    // --strict turns problems into exit status 1.
    EXPECT_EQ(runCli({"info", dir + "/model.obj", "--strict"}).status, 1);
}

TEST(Info, CleanClosedMeshHasNoProblems) {
    const std::string dir = testDir();
    writeText(dir + "/tetra.ply",
              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
              "0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
    const CliResult r = runCli({"info", dir + "/tetra.ply", "--json", "--strict"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["vertices"], 4);
    EXPECT_EQ(j["triangles"], 4);
    EXPECT_TRUE(j["problems"].empty()) << j["problems"];
    EXPECT_TRUE(j["topology"]["closed"].get<bool>());
    EXPECT_EQ(j["attributes"]["normals"], false);  // as the file has them: none computed
    const CliResult t = runCli({"info", dir + "/tetra.ply"});
    EXPECT_NE(t.out.find("problems:    none"), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("topology:    closed"), std::string::npos) << t.out;
}

TEST(Info, SceneFilePerObject) {
    const std::string dir = testDir();
    writeText(dir + "/m.mtl", kMtl);
    writeText(dir + "/model.obj", kObj);
    writeText(dir + "/scene.json", R"({
        "render": {"width": 320, "height": 200, "shade": "phong"},
        "camera": {"eye": [0, 0, 9]},
        "lights": [{"type": "point", "position": [1, 2, 3]}, {"type": "directional", "direction": [0, -1, 0]}],
        "materials": {"gold": {"diffuse": [1, 0.8, 0]}},
        "objects": [
            {"type": "mesh", "file": "model.obj", "transform": {"translate": [10, 0, 0]}},
            {"type": "cube", "size": 2, "material": "gold"},
            {"type": "sphere", "center": [0, 5, 0], "radius": 0.5}
        ]})");
    const CliResult r = runCli({"info", dir + "/scene.json", "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["kind"], "scene");
    EXPECT_EQ(j["render"]["width"], 320);
    EXPECT_EQ(j["render"]["shade"], "phong");
    EXPECT_EQ(j["camera"]["eye"], nlohmann::json::array({0.0, 0.0, 9.0}));
    EXPECT_EQ(j["lights"], 2);
    EXPECT_EQ(j["triangles"], 4 + 12);
    ASSERT_EQ(j["objects"].size(), 3u);
    EXPECT_EQ(j["objects"][0]["type"], "mesh");
    EXPECT_EQ(j["objects"][0]["triangles"], 4);
    EXPECT_EQ(j["objects"][0]["problems"]["degenerate_triangles"], 1);
    EXPECT_EQ(j["objects"][0]["world_bounds"]["min"][0], 10.0);  // placed by its transform
    EXPECT_EQ(j["objects"][1]["triangles"], 12);
    EXPECT_TRUE(j["objects"][1]["problems"].empty());
    EXPECT_EQ(j["objects"][2]["type"], "sphere");
    EXPECT_EQ(j["objects"][2]["radius"], 0.5);
    EXPECT_EQ(j["bounds"]["max"], nlohmann::json::array({12.0, 5.5, 3.0}));
    const CliResult t = runCli({"info", dir + "/scene.json"});
    ASSERT_EQ(t.status, 0) << t.err;
    for (const char* s : {"scene, raster renderer, 320 x 200, phong shading", "lights:      2", "mesh 0 (material",
                          "mesh 1 (material", "sphere 0: centre (0, 5, 0) radius 0.5", "1 degenerate triangles"})
        EXPECT_NE(t.out.find(s), std::string::npos) << s << "\n" << t.out;
    EXPECT_EQ(runCli({"info", dir + "/scene.json", "--strict"}).status, 1);
}

TEST(Info, RealModel) {
    const std::string model = std::string(PRISM_ASSIMP_MODELS) + "/PLY/Wuson.ply";
    if (!std::filesystem::exists(model)) GTEST_SKIP() << "assimp-testmodels is not installed";
    const CliResult r = runCli({"info", model, "--json"});
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["vertices"], 11184);
    EXPECT_EQ(j["triangles"], 3732);
    EXPECT_EQ(j["attributes"]["normals"], true);
    EXPECT_EQ(j["attributes"]["uvs"], true);
}

TEST(Info, Errors) {
    const std::string dir = testDir();
    CliResult r = runCli({"info"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("prism info: expected a mesh or scene file"), std::string::npos) << r.err;
    r = runCli({"info", dir + "/missing.obj"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("missing.obj"), std::string::npos) << r.err;
    writeText(dir + "/a.xyz", "x");
    r = runCli({"info", dir + "/a.xyz"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("expected .obj, .ply, .stl, .gltf or .glb"), std::string::npos) << r.err;
    writeText(dir + "/bad.json", "{\"objects\": [{\"type\": \"sphere\", \"radus\": 1}]}");
    r = runCli({"info", dir + "/bad.json"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("did you mean 'radius'"), std::string::npos) << r.err;
    writeText(dir + "/broken.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n");
    r = runCli({"info", dir + "/broken.ply"});
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.err.find("broken.ply"), std::string::npos) << r.err;
    r = runCli({"info", dir + "/a.xyz", "--colour"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("unknown option '--colour'"), std::string::npos) << r.err;
    EXPECT_EQ(runCli({"info", "a.obj", "b.obj"}).status, 2);
    r = runCli({"info", "--help"});
    EXPECT_EQ(r.status, 0);
    EXPECT_NE(r.out.find("examples:"), std::string::npos);
}
