// The maps beyond the base texture in the scene format and in MTL files: the scene file's
// normal_map, normal_scale, bump, bump_scale, emission_texture, occlusion_texture and
// occlusion_strength; MTL's norm and bump / map_bump with -bm; tangents prepared at load.
#include <gtest/gtest.h>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "prism/scene/scene_file.h"
#include "prism/scene/texturing.h"
#include "prism/util/error.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::errorOf;
using prism::test::TempDir;

namespace {

const char* kQuadObj =
    "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
    "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n";

void writePng(const TempDir& dir, const std::string& name) {
    writeImage(dir.path() + "/" + name, Image8{2, 2, std::vector<Rgba8>(4, packRgba8(128, 128, 255))});
}

}  // namespace

TEST(MaterialMaps, SceneFileKeys) {
    TempDir dir;
    dir.write("quad.obj", kQuadObj);
    dir.write("s.json", R"({
      "materials": {"m": {"normal_map": {"procedural": "checker", "size": 8, "cells": 2}, "normal_scale": 0.5,
                          "bump": {"procedural": "grid", "size": 16, "cells": 2}, "bump_scale": -0.25,
                          "emission": [1, 1, 0], "emission_texture": {"procedural": "uvtest", "size": 16, "cells": 2},
                          "occlusion_texture": {"procedural": "checker", "size": 8}, "occlusion_strength": 0.75}},
      "objects": [{"type": "mesh", "file": "quad.obj", "material": "m"}]})");
    const SceneFile f = loadSceneFile(dir.path() + "/s.json");
    const Material& m = f.scene.materials.back();
    EXPECT_GE(m.normalTexture, 0);
    EXPECT_GE(m.bumpTexture, 0);
    EXPECT_GE(m.emissiveTexture, 0);
    EXPECT_GE(m.occlusionTexture, 0);
    EXPECT_LT(std::size_t(m.occlusionTexture), f.scene.textures.size());
    EXPECT_FLOAT_EQ(m.normalScale, 0.5f);
    EXPECT_FLOAT_EQ(m.bumpScale, -0.25f);
    EXPECT_FLOAT_EQ(m.occlusionStrength, 0.75f);
    EXPECT_EQ(m.texture, -1);
    // The mesh drawn with it got MikkTSpace tangents at load.
    ASSERT_EQ(f.scene.meshes.size(), 1u);
    ASSERT_EQ(f.scene.meshes[0].mesh->tangents.size(), 4u);
    EXPECT_EQ(f.scene.meshes[0].mesh->tangents[0], Vec4(1, 0, 0, 1));
    // Bad values name their place.
    dir.write("bad.json", R"({"materials": {"m": {"occlusion_strength": 2}}})");
    EXPECT_NE(errorOf([&] { loadSceneFile(dir.path() + "/bad.json"); }).find("occlusion_strength"), std::string::npos);
    dir.write("bad2.json", R"({"materials": {"m": {"normal_map": {"file": "missing.png"}}}})");
    EXPECT_NE(errorOf([&] { loadSceneFile(dir.path() + "/bad2.json"); }).find("normal_map"), std::string::npos);
}

// MTL: "norm file" is a normal map, "bump" / "map_bump" / "map_Bump" a bump map whose -bm is
// the bump scale; they are loaded linear with the mesh's textures, and tangents computed.
TEST(MaterialMaps, MtlNormAndBump) {
    TempDir dir;
    writePng(dir, "n.png");
    writePng(dir, "h.png");
    dir.write("q.mtl", "newmtl a\nKd 1 1 1\nnorm n.png\nnewmtl b\nmap_bump -bm 0.05 h.png\nnewmtl c\nbump h.png\n");
    dir.write("q.obj", std::string("mtllib q.mtl\nusemtl a\n") + kQuadObj + "usemtl b\nf 1/1/1 2/2/1 3/3/1\nusemtl c\nf 1/1/1 3/3/1 4/4/1\n");
    const Mesh mesh = loadMesh(dir.path() + "/q.obj");
    ASSERT_EQ(mesh.materialMaps.size(), mesh.materials.size());
    EXPECT_EQ(mesh.materialMaps[0].normal.file, dir.path() + "/n.png");
    EXPECT_TRUE(mesh.materialMaps[0].bump.empty());
    EXPECT_EQ(mesh.materialMaps[1].bump.file, dir.path() + "/h.png");
    EXPECT_FLOAT_EQ(mesh.materials[1].bumpScale, 0.05f);
    EXPECT_EQ(mesh.materialMaps[2].bump.file, dir.path() + "/h.png");
    EXPECT_FLOAT_EQ(mesh.materials[2].bumpScale, 1.0f);
    Scene scene;
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(mesh);
    scene.meshes.push_back(inst);
    loadMeshTextures(scene);
    const Mesh& loaded = *scene.meshes[0].mesh;
    ASSERT_GE(loaded.materials[0].normalTexture, 0);
    EXPECT_EQ(loaded.materials[1].bumpTexture, loaded.materials[2].bumpTexture);  // one image, one map
    EXPECT_EQ(scene.textures[std::size_t(loaded.materials[0].normalTexture)].texture->colorSpace(), ColorSpace::Linear);
    EXPECT_EQ(loaded.tangents.size(), loaded.positions.size());
}
