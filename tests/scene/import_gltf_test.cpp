// glTF importer: sample models, the flip of t, transforms, and the malformed files assimp ships.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "prism/geometry/mesh_stats.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::errorOf;
using prism::test::floatBytes;
using prism::test::assimpModel;
using prism::test::TempDir;
using prism::test::base64;

namespace {

/// A glTF with one triangle (positions, TEXCOORD_0, ushort indices) under one node.
/// `node` is the node's JSON body; `indices` the three indices.
std::string crafted(const std::string& node, std::uint16_t i0 = 0, std::uint16_t i1 = 1, std::uint16_t i2 = 2,
                    float x1 = 1) {
    std::string buf = floatBytes({0, 0, 0, x1, 0, 0, 0, 1, 0}) + floatBytes({0, 0, 1, 0, 0, 0.25f});
    for (std::uint16_t i : {i0, i1, i2}) buf.append(reinterpret_cast<const char*>(&i), 2);
    buf.append(2, '\0');
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{)" + node +
           R"("mesh":0}],"meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"indices":2,"material":0}]}],)"
           R"("materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.5,0.25,1.0,1.0],"metallicFactor":0.0}}],)"
           R"("buffers":[{"byteLength":68,"uri":"data:application/octet-stream;base64,)" + base64(buf) + R"("}],)"
           R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24},)"
           R"({"buffer":0,"byteOffset":60,"byteLength":6}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
           R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"},)"
           R"({"bufferView":2,"componentType":5123,"count":3,"type":"SCALAR"}]})";
}

}  // namespace

TEST(ImportGltf, CraftedTriangle) {
    TempDir dir;
    const Mesh m = loadMesh(dir.write("t.gltf", crafted("")));
    ASSERT_EQ(m.triangleCount(), 1u);
    ASSERT_EQ(m.uvs.size(), 3u);
    // t flipped (glTF's t = 0 is the top row): (0, 0) -> (0, 1), (1, 0) -> (1, 1), (0, 0.25) -> (0, 0.75).
    EXPECT_EQ(m.uvs[0], (Vec2{0, 1}));
    EXPECT_EQ(m.uvs[1], (Vec2{1, 1}));
    EXPECT_EQ(m.uvs[2], (Vec2{0, 0.75f}));
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_FLOAT_EQ(m.materials[0].diffuse.y, 0.25f);
    EXPECT_FLOAT_EQ(m.materials[0].specular.x, 0.04f);
    for (const Vec3& n : m.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(ImportGltf, NodeTransformsAndMirroring) {
    TempDir dir;
    const Mesh t = loadMesh(dir.write("t.gltf", crafted(R"("translation":[1,2,3],"scale":[2,2,2],)")));
    EXPECT_EQ(t.positions[1], (Vec3{3, 2, 3}));  // T * S * (1, 0, 0)
    // 90 degrees about z: (1, 0, 0) -> (0, 1, 0).
    const float h = std::sqrt(0.5f);
    const Mesh r = loadMesh(dir.write("r.gltf", crafted(R"("rotation":[0,0,)" + std::to_string(h) + "," + std::to_string(h) + "],")));
    EXPECT_NEAR(r.positions[1].x, 0.0f, 1e-6f);
    EXPECT_NEAR(r.positions[1].y, 1.0f, 1e-6f);
    // A mirror (scale x by -1) keeps the front: the winding is swapped, the normal stays +z.
    const Mesh mir = loadMesh(dir.write("m.gltf", crafted(R"("matrix":[-1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,0,1],)")));
    for (const Vec3& n : mir.normals) EXPECT_NEAR(n.z, 1.0f, 1e-6f);
}

TEST(ImportGltf, CraftedBadInput) {
    TempDir dir;
    std::string msg = errorOf([&] { (void)loadMesh(dir.write("i.gltf", crafted("", 0, 1, 7))); });
    EXPECT_NE(msg.find("i.gltf: meshes[0].primitives[0].indices: index 7"), std::string::npos) << msg;
    msg = errorOf([&] { (void)loadMesh(dir.write("n.gltf", crafted("", 0, 1, 2, std::nanf("")))); });
    EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
    msg = errorOf([&] { (void)loadMesh(dir.write("c.gltf", crafted(R"("children":[0],)"))); });
    EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
    std::string big = crafted("");
    big.replace(big.find(R"("count":3,"type":"VEC3")"), 23, R"("count":3000000000,"type":"VEC3")");
    msg = errorOf([&] { (void)loadMesh(dir.write("b.gltf", big)); });
    EXPECT_NE(msg.find("accessors[0]"), std::string::npos) << msg;
    msg = errorOf([&] { (void)loadMesh(dir.write("j.gltf", "{\"asset\": ")); });
    EXPECT_NE(msg.find("j.gltf: glTF:"), std::string::npos) << msg;
    msg = errorOf([&] { (void)loadMesh(dir.write("g.glb", "glTF\x02\0\0\0garbage")); });
    EXPECT_NE(msg.find("g.glb"), std::string::npos) << msg;
}

TEST(ImportGltf, SampleModels) {
    const Mesh box = loadMesh(assimpModel("glTF2/BoxTextured-glTF/BoxTextured.gltf"));
    EXPECT_EQ(box.triangleCount(), 12u);
    EXPECT_EQ(box.uvs.size(), box.positions.size());
    ASSERT_EQ(box.textureFiles.size(), 1u);
    EXPECT_EQ(box.textureFiles[0], assimpModel("glTF2/BoxTextured-glTF/CesiumLogoFlat.png"));
    const Mesh glb = loadMesh(assimpModel("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
    EXPECT_EQ(glb.triangleCount(), 12u);
    const Aabb a = box.bounds(), b = glb.bounds();
    EXPECT_NEAR(a.lo.x, b.lo.x, 1e-6f);
    EXPECT_NEAR(a.hi.y, b.hi.y, 1e-6f);
    const Mesh engine = loadMesh(assimpModel("glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb"));
    EXPECT_GT(engine.triangleCount(), 10000u);
    EXPECT_EQ(stats(engine).outOfRangeIndices, 0u);
}

TEST(ImportGltf, AssimpMalformedFilesAreErrors) {
    for (const char* f : {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf",
                          "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "glTF2/RecursiveNodes/RecursiveNodes.gltf",
                          "glTF2/MissingBin/BoxTextured.gltf", "glTF2/SchemaFailures/sceneWrongType.gltf"}) {
        const std::string msg = errorOf([&] { (void)loadMesh(assimpModel(f)); });
        EXPECT_FALSE(msg.empty()) << f << " loaded without error";
        EXPECT_NE(msg.find(std::filesystem::path(f).filename().string()), std::string::npos) << msg;
        std::printf("%s -> %s\n", f, msg.c_str());
    }
}

TEST(ImportGltf, EveryAssimpGltfLoadsOrFailsCleanly) {
    int loaded = 0, failed = 0;
    for (const auto& e : std::filesystem::recursive_directory_iterator(assimpModel("glTF2"))) {
        const std::string ext = e.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        try {
            const Mesh m = loadMesh(e.path().string());
            EXPECT_EQ(stats(m).outOfRangeIndices, 0u);
            ++loaded;
        } catch (const Error& err) {
            EXPECT_NE(std::string(err.what()).find(e.path().filename().string()), std::string::npos) << err.what();
            ++failed;
        }
    }
    std::printf("glTF2 folder: %d loaded, %d errors\n", loaded, failed);
    EXPECT_GT(loaded, 10);
}

TEST(ImportGltf, TruncatedGlbCopies) {
    TempDir dir;
    const std::string bytes = prism::test::readBytes(assimpModel("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
    for (std::size_t n : {std::size_t(1), std::size_t(11), std::size_t(20), bytes.size() / 3, bytes.size() / 2, bytes.size() - 1}) {
        const std::string cut = dir.write("cut.glb", std::string_view(bytes).substr(0, n));
        const std::string msg = errorOf([&] { (void)loadMesh(cut); });
        EXPECT_FALSE(msg.empty()) << "cut at " << n;
    }
}
