// glTF materials beyond the base colour: image URIs decoded as RFC 3986 says ('+' literal, a
// bad escape an error), emissiveFactor x emissiveTexture, occlusionTexture with its strength,
// normalTexture with its scale and the TANGENT attribute; and the sample model of
// assimp-testmodels that uses them (ClearCoatTest: normal maps without tangents, emissive
// labels), rendered with a numeric check each.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "prism/image/image_io.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/import.h"
#include "prism/scene/texturing.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "support/cli_run.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::assimpModel;
using prism::test::errorOf;
using prism::test::floatBytes;
using prism::test::TempDir;

namespace {

/// A PNG of one colour, w x h, as bytes (prism's writer).
std::string solidPng(const TempDir& dir, Rgba8 c, int w = 2, int h = 2) {
    Image8 img{w, h, std::vector<Rgba8>(std::size_t(w * h), c)};
    writeImage(dir.path() + "/solid.png", img);
    return test::readBytes(dir.path() + "/solid.png");
}

/// The quad [-1, 1]^2 at z = 0 facing +z with uv over [0, 1]^2 (glTF's v downwards), its
/// geometry in the external buffer `bufferUri` (written as `bufferFile`), one material
/// (`material`: the JSON object) whose textures 0..n-1 use images `images` (JSON objects), and
/// extra attributes (`attributes`, e.g. TANGENT: accessor 3).
struct GltfQuad {
    std::string material = R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}})";
    std::vector<std::string> images;
    std::string bufferUri = "quad.bin", bufferFile = "quad.bin";
    std::string attributes;
    std::string required;  ///< the extensionsRequired array's entries (JSON strings), if any
    Vec4 tangent{1, 0, 0, 1};

    std::string write(const TempDir& dir, const std::string& name) const {
        std::string b = floatBytes({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});             // 0: positions
        b += floatBytes({0, 1, 1, 1, 1, 0, 0, 0});                                           // 48: uv
        b += floatBytes({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1});                               // 80: normals
        for (int i = 0; i < 4; ++i) b += floatBytes({tangent.x, tangent.y, tangent.z, tangent.w});  // 128: tangents
        for (std::uint16_t i : {0, 1, 2, 0, 2, 3}) b.append(reinterpret_cast<const char*>(&i), 2);  // 192: indices
        dir.write(bufferFile, b);
        std::string imgs, texs;
        for (std::size_t i = 0; i < images.size(); ++i) {
            imgs += (i ? ", " : "") + images[i];
            texs += (i ? ", " : "") + std::string(R"({"source": )") + std::to_string(i) + "}";
        }
        const std::string json = (required.empty() ? std::string("{") : R"({"extensionsRequired": [)" + required + R"(],
          "extensionsUsed": [)" + required + "], ") + R"("asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
          "nodes": [{"mesh": 0}],
          "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1, "NORMAL": 2)" + attributes +
                                 R"(}, "indices": 4, "material": 0}]}],
          "materials": [)" + material + R"(],
          "textures": [)" + texs + R"(], "images": [)" + imgs + R"(],
          "buffers": [{"byteLength": 204, "uri": ")" + bufferUri + R"("}],
          "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                          {"buffer": 0, "byteOffset": 80, "byteLength": 48}, {"buffer": 0, "byteOffset": 128, "byteLength": 64},
                          {"buffer": 0, "byteOffset": 192, "byteLength": 12}],
          "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC3"},
                        {"bufferView": 3, "componentType": 5126, "count": 4, "type": "VEC4"},
                        {"bufferView": 4, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
        return dir.write(name, json);
    }
};

/// The file loaded as the CLI loads a mesh file (its textures, tangents), seen from +z by an
/// orthographic camera framing the quad, 32 x 32, rasterized or ray cast, with `lights` and
/// the global ambient `ambient`.
Framebuffer renderQuad(const std::string& file, std::vector<Light> lights, Vec3 ambient, bool raycast = false,
                       bool normals = false) {
    Scene s;
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(loadMesh(file));
    s.meshes.push_back(inst);
    loadMeshTextures(s);
    s.camera.eye = {0, 0, 5};
    s.camera.orthoHalfHeight = 1;
    s.camera.near = 1;
    s.camera.far = 10;
    s.lights = std::move(lights);
    s.lightModel.ambient = ambient;
    RenderSettings rs;
    rs.width = rs.height = 32;
    rs.wantNormal = normals;
    ThreadPool pool(2);
    return raycast ? renderRaycast(s, rs, pool) : renderRaster(s, rs, pool);
}

}  // namespace

// RFC 3986: '+' is an ordinary character of a URI path (only HTML forms' query strings read
// it as a space); "%20" is a space, "%2B" a '+'. The buffer and the image are both found (the
// buffer is read through tinygltf, which itself reads '+' as a space: prism answers it with the
// file prism's decoding names).
TEST(GltfMaterial, PlusIsLiteralAndEscapesAreDecoded) {
    TempDir dir;
    GltfQuad q;
    q.bufferUri = "my%20quad+1.bin";
    q.bufferFile = "my quad+1.bin";
    q.material = R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})";
    q.images = {R"({"uri": "tex+%2B%25.png"})"};
    dir.write("tex++%.png", solidPng(dir, packRgba8(255, 0, 0)));
    dir.write("tex  %.png", solidPng(dir, packRgba8(0, 255, 0)));  // what '+' as a space would name
    const std::string file = q.write(dir, "plus.gltf");
    const Mesh m = loadMesh(file);
    ASSERT_EQ(m.textureFiles.size(), 1u);
    EXPECT_EQ(m.textureFiles[0], dir.path() + "/tex++%.png");
    EXPECT_EQ(m.triangleCount(), 2u);
}

// glTF 2.0, 3.12: a file requiring an extension prism does not read is refused, naming it; one
// requiring only what prism reads loads.
TEST(GltfMaterial, ARequiredExtensionPrismDoesNotReadIsAnError) {
    TempDir dir;
    GltfQuad q;
    q.required = R"("KHR_texture_transform", "KHR_technique_webgl")";
    const std::string file = q.write(dir, "required.gltf");
    const std::string e = errorOf([&] { loadMesh(file); });
    EXPECT_NE(e.find(file + ": extensionsRequired[1]: the file requires 'KHR_technique_webgl'"), std::string::npos) << e;
    q.required = R"("KHR_texture_transform", "KHR_lights_punctual")";
    EXPECT_EQ(loadMesh(q.write(dir, "supported.gltf")).triangleCount(), 2u);
}

// A '%' not followed by two hexadecimal digits makes the URI invalid (RFC 3986, 2.1): an error
// naming the file, the place and the URI, never a NUL byte in a file name. "%00" too.
TEST(GltfMaterial, BadPercentEscapesAreErrors) {
    TempDir dir;
    for (const char* uri : {"bad%zzname.png", "end%2", "nul%00.png"}) {
        GltfQuad q;
        q.material = R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})";
        q.images = {std::string(R"({"uri": ")") + uri + "\"}"};
        const std::string file = q.write(dir, "bad.gltf");
        const std::string e = errorOf([&] { loadMesh(file); });
        EXPECT_NE(e.find(file), std::string::npos) << e;
        EXPECT_NE(e.find("images[0].uri"), std::string::npos) << e;
        EXPECT_NE(e.find(std::string("'") + uri + "'"), std::string::npos) << e;
    }
    GltfQuad q;
    q.bufferUri = "quad%g1.bin";
    const std::string file = q.write(dir, "badbuffer.gltf");
    const std::string e = errorOf([&] { loadMesh(file); });
    EXPECT_NE(e.find("buffers[0].uri: the URI 'quad%g1.bin' has a bad percent escape '%g1'"), std::string::npos) << e;
}

// Two URIs that name two files but reach tinygltf as one name ("a+b" and "a%20b": tinygltf reads
// '+' as a space) are refused rather than answered with the wrong file.
TEST(GltfMaterial, UrisTinygltfCannotTellApartAreRefused) {
    TempDir dir;
    GltfQuad q;
    q.bufferUri = "a+b.bin";
    q.bufferFile = "a+b.bin";
    q.material = R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})";
    q.images = {R"({"uri": "a%20b.bin"})"};
    dir.write("a b.bin", "x");
    const std::string file = q.write(dir, "clash.gltf");
    const std::string e = errorOf([&] { loadMesh(file); });
    EXPECT_NE(e.find("asks for by one name"), std::string::npos) << e;
}

// emissiveFactor x emissiveTexture, the texture sRGB-decoded: a grey 128 texel is 0.2158 in
// linear light, times the factor (1, 0.5, 0.25), with no light and a black base colour: the
// pixel is (55, 28, 14). Without the texture, the factor alone (255, 128, 64). Both renderers.
TEST(GltfMaterial, EmissiveFactorTimesSrgbTexture) {
    TempDir dir;
    dir.write("grey.png", solidPng(dir, packRgba8(128, 128, 128)));
    GltfQuad q;
    q.material = R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}, "emissiveFactor": [1, 0.5, 0.25],
                     "emissiveTexture": {"index": 0}})";
    q.images = {R"({"uri": "grey.png"})"};
    const std::string file = q.write(dir, "emissive.gltf");
    const double grey = std::pow((128 / 255.0 + 0.055) / 1.055, 2.4);
    for (const bool raycast : {false, true}) {
        const Framebuffer fb = renderQuad(file, {}, {0, 0, 0}, raycast);
        const Rgba8 c = fb.pixel(16, 16);
        EXPECT_NEAR(channel(c, 0), 255 * grey, 0.51) << raycast;
        EXPECT_NEAR(channel(c, 1), 255 * grey * 0.5, 0.51);
        EXPECT_NEAR(channel(c, 2), 255 * grey * 0.25, 0.51);
    }
    GltfQuad plain = q;
    plain.material = R"({"pbrMetallicRoughness": {"baseColorFactor": [0, 0, 0, 1]}, "emissiveFactor": [1, 0.5, 0.25]})";
    plain.images.clear();
    const Rgba8 c = renderQuad(plain.write(dir, "factor.gltf"), {}, {0, 0, 0}).pixel(16, 16);
    EXPECT_EQ(channel(c, 0), 255);
    EXPECT_EQ(channel(c, 1), 128);
    EXPECT_EQ(channel(c, 2), 64);
}

// occlusionTexture darkens the ambient terms only: a white base colour (ambient 0.2 by prism's
// glTF mapping) under a global ambient of 1 gives 0.2 (51) unoccluded; the texture's red
// channel 64/255 (linear, not sRGB) with strength 0.5 scales it by 1 + 0.5 (64/255 - 1), 0.6255:
// 32. A directional light of diffuse 0.5 straight on adds 0.5 (the base colour's diffuse 1 times
// 0.5) untouched by the occlusion. Both renderers.
TEST(GltfMaterial, OcclusionModulatesAmbientOnly) {
    TempDir dir;
    dir.write("occ.png", solidPng(dir, packRgba8(64, 255, 255)));
    GltfQuad q;
    q.material = R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0, "roughnessFactor": 1},
                     "occlusionTexture": {"index": 0, "strength": 0.5}})";
    q.images = {R"({"uri": "occ.png"})"};
    const std::string file = q.write(dir, "occ.gltf");
    const double factor = 1 + 0.5 * (64 / 255.0 - 1);
    Light l;
    l.position = {0, 0, 1, 0};
    l.diffuse = {0.5f, 0.5f, 0.5f};
    l.specular = {0, 0, 0};
    for (const bool raycast : {false, true}) {
        EXPECT_NEAR(channel(renderQuad(file, {}, {1, 1, 1}, raycast).pixel(16, 16), 0), 51 * factor, 0.6) << raycast;
        EXPECT_NEAR(channel(renderQuad(file, {l}, {1, 1, 1}, raycast).pixel(16, 16), 0), 255 * (0.2 * factor + 0.5), 0.6);
    }
    const Mesh m = loadMesh(file);
    EXPECT_FLOAT_EQ(m.materials.at(0).occlusionStrength, 0.5f);
}

// normalTexture with its scale, in the frame of the file's TANGENT attribute: the texel
// (200, 128, 230) is (0.5686, 0.0039, 0.8039); with TANGENT (0, 1, 0, -1) the frame is T = +y,
// B = -cross(+z, +y) = +x, so the normal AOV is normalize(0.0039 s, 0.5686 s, 0.8039) for the
// scale s. Without TANGENT prism computes the frame from the uvs (MikkTSpace): T = +x (u to the
// right), B = +y (glTF's v runs down the image, so "up" in the image is +y here).
TEST(GltfMaterial, NormalTextureScaleAndTangents) {
    TempDir dir;
    dir.write("n.png", solidPng(dir, packRgba8(200, 128, 230)));
    const Vec3d t(2 * 200 / 255.0 - 1, 2 * 128 / 255.0 - 1, 2 * 230 / 255.0 - 1);
    for (const double scale : {1.0, 0.5}) {
        for (const bool fileTangents : {true, false}) {
            GltfQuad q;
            q.material = std::string(R"({"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]},
                                          "normalTexture": {"index": 0, "scale": )") + std::to_string(scale) + "}}";
            q.images = {R"({"uri": "n.png"})"};
            q.tangent = {0, 1, 0, -1};
            if (fileTangents) q.attributes = R"(, "TANGENT": 3)";
            const std::string file = q.write(dir, "nt.gltf");
            const Mesh m = loadMesh(file);
            EXPECT_EQ(m.tangents.size(), fileTangents ? 4u : 0u);
            const Vec3d want = fileTangents ? normalize(Vec3d(t.y * scale, t.x * scale, t.z))
                                            : normalize(Vec3d(t.x * scale, t.y * scale, t.z));
            for (const bool raycast : {false, true}) {
                const Framebuffer fb = renderQuad(file, {}, {0.2f, 0.2f, 0.2f}, raycast, true);
                const Vec3 n = fb.normal[fb.index(16, 16)];
                EXPECT_NEAR(n.x, want.x, 1e-4) << scale << fileTangents << raycast;
                EXPECT_NEAR(n.y, want.y, 1e-4);
                EXPECT_NEAR(n.z, want.z, 1e-4);
            }
        }
    }
}

// ClearCoatTest (glTF-Sample-Models, in assimp-testmodels): its normal maps (RibsNormal.png and
// PlasticWrap_normals.jpg, no TANGENT: prism computes MikkTSpace frames) and its emissive labels
// (emissiveFactor 1 x ClearCoatLabels.png, black text on white). It loads with no warning
// about those maps and renders through the CLI. The labels: with the texture the text shows
// (dark pixels inside the white label quads; the factor alone would paint the quads uniformly
// white). The normal maps: the AOV normals of the normal-mapped rows differ from the same
// spheres' unperturbed normals by more than 0.1 on a good share of their pixels.
TEST(GltfMaterial, ClearCoatSampleModel) {
    const std::string model = assimpModel("glTF2/ClearCoat-glTF/ClearCoatTest.gltf");
    if (model.empty()) GTEST_SKIP() << "assimp-testmodels is not installed";
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    Scene s;
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(loadMesh(model, opt));
    s.meshes.push_back(inst);
    for (const std::string& w : warnings) {
        const std::string ignored = w.substr(0, w.find(" ignored ("));
        EXPECT_EQ(ignored.find("normalTexture"), std::string::npos) << w;
        EXPECT_EQ(ignored.find("emissiveTexture"), std::string::npos) << w;
    }
    loadMeshTextures(s, {}, TexEnv::Modulate, std::nullopt, &warnings);
    const Mesh& m = *s.meshes[0].mesh;
    ASSERT_EQ(m.materials.size(), 19u);
    EXPECT_GE(m.materials[9].normalTexture, 0);   // BaseNorm_Base
    EXPECT_GE(m.materials[18].emissiveTexture, 0);  // LabelMaterial
    EXPECT_EQ(m.tangents.size(), m.positions.size());
    ThreadPool pool(2);
    RenderSettings rs;
    rs.width = rs.height = 160;
    // The label column (x = -5.36) of rows 3 to 5, straight on, no lights (the labels emit).
    s.camera.eye = {-5.36f, -3.2f, 6};
    s.camera.target = {-5.36f, -3.2f, 0};
    s.lights = {};
    const Framebuffer labels = renderRaster(s, rs, pool);
    int white = 0, dark = 0;
    for (const Rgba8 c : labels.color) {
        white += channel(c, 0) > 230;
        dark += channel(c, 0) < 60;
    }
    EXPECT_GT(white, 1000);
    EXPECT_GT(dark, 1000);
    // The three rows with normal maps (y = -1.05, -3.15, -5.25), all three columns.
    s.camera.eye = {0, -3.15f, 12};
    s.camera.target = {0, -3.15f, 0};
    Light l;
    l.position = {1, 1, 1, 0};
    s.lights = {l};
    rs.wantNormal = true;
    const Framebuffer mapped = renderRaster(s, rs, pool);
    Scene unmapped = s;
    auto copy = std::make_shared<Mesh>(m);
    for (Material& mat : copy->materials) mat.normalTexture = -1;
    unmapped.meshes[0].mesh = copy;
    const Framebuffer flat = renderRaster(unmapped, rs, pool);
    int covered = 0, changed = 0;
    for (std::size_t i = 0; i < mapped.normal.size(); ++i) {
        if (mapped.normal[i] == Vec3(0, 0, 0)) continue;
        ++covered;
        changed += length(mapped.normal[i] - flat.normal[i]) > 0.1f;
    }
    EXPECT_GT(covered, 4000);
    EXPECT_GT(changed, covered / 5) << changed << " of " << covered;
    // The CLI renders it (both renderers) without an error.
    TempDir dir;
    for (const char* renderer : {"raster", "raycast"}) {
        const auto r = test::runCli({"render", model, "--renderer", renderer, "--width", "96", "--height", "96", "-o",
                                     dir.path() + "/cc.png", "--quiet"});
        EXPECT_EQ(r.status, 0) << r.err;
    }
}
