// prism explain normals: the printed sum against computeVertexNormals and hand-computed cases,
// and explainVertexNormal against computeVertexNormals for every vertex of several meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "prism/geometry/normals.h"
#include "prism/geometry/primitives.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;
using prism::test::runCli;

namespace {

nlohmann::json runJson(std::vector<std::string> args) {
    args.insert(args.begin(), {"explain", "normals"});
    args.push_back("--json");
    const auto r = runCli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(r.out);
}

Vec3 jsonVec3(const nlohmann::json& j) { return {j[0].get<float>(), j[1].get<float>(), j[2].get<float>()}; }

/// A mesh with welded seams, a zero-area face, a repeated index and an unused vertex.
Mesh awkwardMesh() {
    Mesh m = uvSphere(1, 7, 5);
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> jitter(-0.05f, 0.05f);
    for (auto& p : m.positions) p += Vec3(jitter(rng), jitter(rng), jitter(rng));
    const auto n = std::uint32_t(m.positions.size());
    m.positions.push_back(m.positions[0] * 2.0f);  // collinear with 0 and the origin-side point below
    m.positions.push_back(m.positions[0] * 3.0f);
    m.positions.push_back({9, 9, 9});  // unused
    m.indices.insert(m.indices.end(), {0, n, n + 1, 1, 1, 2});
    return m;
}

}  // namespace

TEST(VertexNormalExplain, EqualsComputeVertexNormalsForEveryVertex) {
    const std::vector<Mesh> meshes = {cube(), uvSphere(1, 12, 6), torus(1, 0.3f, 9, 7), cone(1, 2, 8), awkwardMesh()};
    for (std::size_t k = 0; k < meshes.size(); ++k)
        for (NormalWeighting w : {NormalWeighting::Area, NormalWeighting::Angle})
            for (bool weld : {true, false}) {
                Mesh computed = meshes[k];
                computeVertexNormals(computed, w, weld);
                for (std::uint32_t v = 0; v < meshes[k].positions.size(); ++v) {
                    const VertexNormalExplanation e = explainVertexNormal(meshes[k], v, w, weld);
                    ASSERT_EQ(e.normal, computed.normals[v]) << "mesh " << k << " vertex " << v << " weld " << weld;
                    double total = 0;
                    for (const auto& t : e.terms) total += t.weight;
                    EXPECT_DOUBLE_EQ(total, e.totalWeight);
                }
            }
    EXPECT_THROW(explainVertexNormal(cube(), 24), Error);
}

TEST(ExplainNormals, CubeCornerAngleWeightedIsTheDiagonal) {
    // Vertex 0 of the cube is the corner (1, -1, 1): three faces meet there at 90 degrees each,
    // however they are split into triangles, so n = (1, -1, 1) / sqrt(3).
    const auto j = runJson({"--mesh", "cube", "--vertex", "0", "--weight", "angle"});
    const Vec3 n = jsonVec3(j["normal"]);
    const float r3 = 1.0f / std::sqrt(3.0f);
    EXPECT_NEAR(n.x, r3, 1e-6f);
    EXPECT_NEAR(n.y, -r3, 1e-6f);
    EXPECT_NEAR(n.z, r3, 1e-6f);
    EXPECT_NEAR(j["total_weight"].get<double>(), 3 * kPi / 2, 1e-12);
    EXPECT_EQ(j["welded"].size(), 3u);  // the three copies of the corner, one per face
    EXPECT_EQ(jsonVec3(j["computeVertexNormals"]), n);
    const auto r = runCli({"explain", "normals", "--mesh", "cube", "--vertex", "0", "--weight", "angle"});
    EXPECT_NE(r.out.find("n = sum / |sum| = (0.57735, -0.57735, 0.57735)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("(the same)"), std::string::npos) << r.out;
}

TEST(ExplainNormals, CubeCornerAreaWeightedByHand) {
    // The corner lies in both triangles of the +x and -y faces and in one of the +z face (area 2
    // each): sum = 4 (1, 0, 0) + 4 (0, -1, 0) + 2 (0, 0, 1), n = (2, -2, 1) / 3.
    const auto j = runJson({"--mesh", "cube", "--vertex", "0"});
    EXPECT_EQ(j["faces"].size(), 5u);
    const Vec3 sum = jsonVec3(j["sum"]);
    EXPECT_EQ(sum, Vec3(4, -4, 2));
    const Vec3 n = jsonVec3(j["normal"]);
    EXPECT_NEAR(n.x, 2.0f / 3, 1e-6f);
    EXPECT_NEAR(n.y, -2.0f / 3, 1e-6f);
    EXPECT_NEAR(n.z, 1.0f / 3, 1e-6f);
    for (const auto& f : j["faces"]) EXPECT_EQ(f["weight"].get<double>(), 2.0);
    // Without welding, the vertex sees only its own face: the +x face's normal.
    const auto u = runJson({"--mesh", "cube", "--vertex", "0", "--no-weld"});
    EXPECT_EQ(u["welded"].size(), 1u);
    EXPECT_EQ(jsonVec3(u["normal"]), Vec3(1, 0, 0));
}

TEST(ExplainNormals, MeshFileWithoutNormals) {
    // A square pyramid: by symmetry the apex normal is +y; a zero-area face adds nothing.
    const std::string dir = prism::test::scratchDir("explain_normals");
    const std::string file = dir + "/pyramid.obj";
    std::ofstream(file) << "v -1 0 1\nv 1 0 1\nv 1 0 -1\nv -1 0 -1\nv 0 1 0\nv 0 2 0\n"
                           "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 5 6 6\n";
    // The importer numbers vertices in the order the faces use them: find the apex.
    ImportOptions options;
    options.computeMissingNormals = false;
    const Mesh mesh = loadMesh(file, options);
    std::uint32_t apex = 0;
    while (apex < mesh.positions.size() && mesh.positions[apex] != Vec3(0, 1, 0)) ++apex;
    ASSERT_LT(apex, mesh.positions.size());
    const auto j = runJson({"--mesh", file, "--vertex", std::to_string(apex)});
    EXPECT_EQ(j["faces"].size(), 5u);
    EXPECT_EQ(j["faces"][4]["weight"].get<double>(), 0.0);
    const Vec3 n = jsonVec3(j["normal"]);
    EXPECT_NEAR(n.x, 0, 1e-6f);
    EXPECT_NEAR(n.y, 1, 1e-6f);
    EXPECT_NEAR(n.z, 0, 1e-6f);
    EXPECT_FALSE(j.contains("stored_normal"));
    // Each side face's normal: (b - a) x (c - a) of (-1,0,1), (1,0,1), (0,1,0) is (0, 2, 2).
    const Vec3 f0 = jsonVec3(j["faces"][0]["face_normal"]);
    EXPECT_NEAR(f0.y, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(f0.z, std::sqrt(0.5f), 1e-6f);
    EXPECT_NEAR(j["faces"][0]["area"].get<double>(), std::sqrt(2.0), 1e-12);
    const auto r = runCli({"explain", "normals", "--mesh", file, "--vertex", std::to_string(apex)});
    EXPECT_NE(r.out.find("(zero area: contributes nothing)"), std::string::npos) << r.out;
}

TEST(ExplainNormals, BadArgumentsAreClearErrors) {
    auto fails = [](std::vector<std::string> args, int status, const std::string& message) {
        args.insert(args.begin(), {"explain", "normals"});
        const auto r = runCli(args);
        EXPECT_EQ(r.status, status) << r.out;
        EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
        EXPECT_TRUE(r.out.empty()) << r.out;
    };
    fails({}, 2, "--mesh and --vertex are required");
    fails({"--mesh", "cube"}, 2, "--mesh and --vertex are required");
    fails({"--mesh", "cube", "--vertex", "24"}, 2, "cube has 24 vertices (0..23)");
    fails({"--mesh", "cube", "--vertex", "-1"}, 2, "out of range");
    fails({"--mesh", "cube", "--vertex", "0", "--weight", "uniform"}, 2, "'uniform' is not a weighting");
    fails({"--mesh", "/nonexistent/m.obj", "--vertex", "0"}, 1, "/nonexistent/m.obj");
    fails({"--mesh", "cube", "--vertex", "0", "--bogus"}, 2, "unknown option '--bogus'");
}
