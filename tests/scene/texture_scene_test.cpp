// Textures in scene files: a material's "texture" (files and procedural patterns with their
// parameters), objects' "uv" mappings, and the error messages for mistakes in them.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "prism/image/image_io.h"
#include "prism/scene/demo.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;

namespace {
std::string errorOf(const std::string& text, const std::string& path = "test.json") {
    try {
        parseSceneFile(text, path);
    } catch (const Error& e) {
        return e.what();
    }
    return "no error";
}
}  // namespace

TEST(SceneTextures, ProceduralTextureWithEveryParameter) {
    const SceneFile f = parseSceneFile(R"({
      "materials": {"floor": {"diffuse": [1, 1, 1], "texture": {
        "procedural": "checker", "size": 64, "cells": 4, "colors": [[1, 0, 0], [0, 0, 1, 1]],
        "wrap_s": "mirror", "wrap_t": "border", "border": [0, 1, 0, 1], "min_filter": "nearest_mipmap_linear",
        "mag_filter": "nearest", "anisotropy": 4, "env": "blend", "env_color": [0.5, 0.5, 0.5]}}},
      "objects": [{"type": "plane", "material": "floor"}]
    })", "t.json");
    ASSERT_EQ(f.scene.textures.size(), 1u);
    const TextureMap& m = f.scene.textures[0];
    EXPECT_EQ(f.scene.materials[1].texture, 0);
    ASSERT_TRUE(m.texture);
    EXPECT_EQ(m.texture->width(), 64);
    EXPECT_EQ(m.texture->level(0).at(0, 0), 0xff0000ffu);  // cell (0, 0) is the first colour
    EXPECT_EQ(m.sampler.wrapS, Wrap::MirroredRepeat);
    EXPECT_EQ(m.sampler.wrapT, Wrap::ClampToBorder);
    EXPECT_EQ(m.sampler.borderColor.y, 1.0f);
    EXPECT_EQ(m.sampler.minFilter, Filter::NearestMipmapLinear);
    EXPECT_EQ(m.sampler.magFilter, Filter::Nearest);
    EXPECT_EQ(m.sampler.maxAnisotropy, 4.0f);
    EXPECT_EQ(m.env, TexEnv::Blend);
    EXPECT_EQ(m.envColor.x, 0.5f);
}

TEST(SceneTextures, FilterPresetAndFileRelativeToTheScene) {
    const std::string dir = test::scratchDir("scene_textures");
    writeImage(dir + "/t.png", Image8{2, 2, {0xff0000ffu, 0xff00ff00u, 0xffff0000u, 0xffffffffu}});
    std::ofstream(dir + "/s.json") << R"({"materials": {"m": {"texture": {"file": "t.png", "filter": "nearest", "srgb": true}}},
                                         "objects": [{"type": "cube", "material": "m"}]})";
    const SceneFile f = loadSceneFile(dir + "/s.json");
    ASSERT_EQ(f.scene.textures.size(), 1u);
    EXPECT_EQ(f.scene.textures[0].texture->width(), 2);
    EXPECT_EQ(f.scene.textures[0].texture->colorSpace(), ColorSpace::Srgb);
    EXPECT_EQ(f.scene.textures[0].sampler.minFilter, Filter::Nearest);
    // The file's top-left texel is red; after the flip it is texel (0, 1).
    EXPECT_EQ(f.scene.textures[0].texture->level(0).at(0, 1), 0xff0000ffu);
}

TEST(SceneTextures, UvMappings) {
    const SceneFile f = parseSceneFile(R"({"objects": [
        {"type": "cube", "uv": "sphere"},
        {"type": "torus", "uv": "cylinder"},
        {"type": "sphere", "uv": "cylinder"},
        {"type": "sphere"}
    ]})", "t.json");
    ASSERT_EQ(f.scene.meshes.size(), 3u);  // the cylinder-mapped sphere became a mesh
    EXPECT_EQ(f.scene.spheres.size(), 1u);
    // Spherical about the cube's centre: its top corners are 54.7 degrees (acos(1/sqrt(3))) from
    // the +y pole, so t = 1 - phi / pi there.
    float maxT = 0;
    for (const Vec2& uv : f.scene.meshes[0].mesh->uvs) maxT = std::max(maxT, uv.y);
    EXPECT_NEAR(maxT, 1.0 - std::acos(1.0 / std::sqrt(3.0)) / kPi, 1e-4);
    // Cylindrical over the torus's height: t spans [0, 1].
    float lo = 1, hi = 0;
    for (const Vec2& uv : f.scene.meshes[1].mesh->uvs) lo = std::min(lo, uv.y), hi = std::max(hi, uv.y);
    EXPECT_NEAR(lo, 0.0f, 1e-5);
    EXPECT_NEAR(hi, 1.0f, 1e-5);
}

TEST(SceneTextures, Errors) {
    EXPECT_EQ(errorOf(R"({"materials": {"m": {"texture": {"procedural": "checker", "wrapp": "repeat"}}}})"),
              "test.json: /materials/m/texture/wrapp: unknown key 'wrapp' (did you mean 'wrap'?)");
    EXPECT_EQ(errorOf(R"({"materials": {"m": {"texture": {"procedural": "marble"}}}})"),
              "test.json: /materials/m/texture/procedural: 'marble' is not one of checker, grid, uvtest");
    EXPECT_EQ(errorOf(R"({"materials": {"m": {"texture": {"procedural": "grid", "wrap": "loop"}}}})"),
              "test.json: /materials/m/texture/wrap: 'loop' is not one of repeat, clamp, mirror, border");
    EXPECT_EQ(errorOf(R"({"materials": {"m": {"texture": {}}}})"),
              "test.json: /materials/m/texture: a texture needs exactly one of \"file\" and \"procedural\"");
    EXPECT_EQ(errorOf(R"({"objects": [{"type": "cube", "uv": "planar"}]})"),
              "test.json: /objects/0/uv: 'planar' is not one of sphere, cylinder, mesh, sphere-course");
    // A missing file and an empty file are named.
    const std::string missing = errorOf(R"({"materials": {"m": {"texture": {"file": "nope.png"}}}})", "/tmp/x/s.json");
    EXPECT_NE(missing.find("/materials/m/texture/file"), std::string::npos) << missing;
    EXPECT_NE(missing.find("/tmp/x/nope.png"), std::string::npos) << missing;
    const std::string dir = test::scratchDir("scene_textures_empty");
    std::ofstream(dir + "/empty.png").flush();
    const std::string empty = errorOf(R"({"materials": {"m": {"texture": {"file": "empty.png"}}}})", dir + "/s.json");
    EXPECT_NE(empty.find(dir + "/empty.png"), std::string::npos) << empty;
    EXPECT_NE(empty.find("empty"), std::string::npos) << empty;
}

TEST(SceneTextures, DemoHasTexturedObjects) {
    const SceneFile f = demoSceneFile();
    EXPECT_GE(f.scene.textures.size(), 3u);
    int trilinear = 0;
    for (const TextureMap& m : f.scene.textures) trilinear += m.sampler.minFilter == Filter::LinearMipmapLinear;
    EXPECT_EQ(trilinear, int(f.scene.textures.size()));
}
