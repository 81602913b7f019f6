// glTF textures: samplers (wrap and filter modes) onto prism's texture parameters, embedded
// images (data: URIs in .gltf, bufferViews in .glb) decoded in memory, TEXCOORD_n,
// KHR_texture_transform, and the errors for bad embedded images.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <optional>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "prism/scene/scene_file.h"
#include "prism/scene/texturing.h"
#include "prism/util/error.h"
#include "support/cli_run.h"
#include "support/geometry_files.h"

using namespace prism;
using prism::test::errorOf;
using prism::test::floatBytes;
using prism::test::assimpModel;
using prism::test::base64;
using prism::test::TempDir;

namespace {

/// The 2x2 test image in file order (row 0 at the top): red, green / blue, white.
const Rgba8 kTexels[2][2] = {{packRgba8(255, 0, 0), packRgba8(0, 255, 0)}, {packRgba8(0, 0, 255), packRgba8(255, 255, 255)}};

/// The 2x2 test image as PNG bytes (written by prism's own PNG writer).
std::string pngBytes(int width = 2, int height = 2) {
    TempDir dir;
    Image8 img{width, height, std::vector<Rgba8>(std::size_t(width) * std::size_t(height))};
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) img.pixels[std::size_t(j * width + i)] = kTexels[j % 2][i % 2];
    writeImage(dir.path() + "/t.png", img);
    return test::readBytes(dir.path() + "/t.png");
}

/// Where the generated file keeps its image.
enum class Store { DataUri, BufferView, External };

/// A square (-1..1 in x and y, facing +z) seen by an orthographic camera that frames it exactly,
/// textured with the 2x2 image through `sampler` (JSON of one glTF sampler, or "" for none).
/// Its glTF texture coordinates run from -1 to 2 on both axes (u to the right, v downwards, as
/// glTF's image space), so every wrap mode shows. `image` is the JSON of images[0] when given
/// (replacing the store's own), `imageBytes` the bytes a BufferView store puts in the buffer.
struct QuadFile {
    std::string sampler = R"({"wrapS": 33071, "wrapT": 33071, "magFilter": 9728, "minFilter": 9728})";
    Store store = Store::DataUri;
    std::optional<std::string> image;
    std::string imageBytes = pngBytes();
    std::string textureInfoExtra;  ///< more members of baseColorTexture (texCoord, extensions)
    std::string attributesExtra;   ///< more primitive attributes
    std::string materialExtra;     ///< more members of materials[0]
    std::string pbr = R"("metallicFactor": 0)";  ///< materials[0].pbrMetallicRoughness's other members
    std::optional<std::size_t> imageViewLength;  ///< the image's bufferView byteLength, if not the image's size

    /// Geometry: positions, TEXCOORD_0, TEXCOORD_1 (all zero), ushort indices.
    std::string geometry() const {
        std::string b = floatBytes({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});   // 0: 48 bytes
        b += floatBytes({-1, 2, 2, 2, 2, -1, -1, -1});                           // 48: 32 bytes
        b += floatBytes({0.25f, 0.5f, 0.25f, 0.5f, 0.25f, 0.5f, 0.25f, 0.5f});   // 80: 32 bytes
        for (std::uint16_t i : {0, 1, 2, 0, 2, 3}) b.append(reinterpret_cast<const char*>(&i), 2);  // 112: 12
        return b;  // 124 bytes
    }

    /// The JSON; `bufferUri` is buffers[0]'s uri member ("" in a GLB).
    std::string json(const std::string& bufferUri, std::size_t bufferLength) const {
        std::string img;
        if (image) img = *image;
        else if (store == Store::DataUri) img = R"({"uri": "data:image/png;base64,)" + base64(imageBytes) + R"("})";
        else if (store == Store::BufferView) img = R"({"bufferView": 4, "mimeType": "image/png"})";
        else img = R"({"uri": "quad.png"})";
        const std::string texture = sampler.empty() ? R"({"source": 0})" : R"({"source": 0, "sampler": 0})";
        return R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
          "nodes": [{"mesh": 0}, {"translation": [0, 0, 3], "camera": 0}],
          "cameras": [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.5, "zfar": 10}}],
          "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1)" + attributesExtra +
               R"(}, "indices": 3, "material": 0}]}],
          "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0)" + textureInfoExtra +
               R"(}, )" + pbr + "}" + materialExtra + R"(}],
          "textures": [)" + texture + R"(],
          "samplers": [)" + (sampler.empty() ? std::string("{}") : sampler) + R"(],
          "images": [)" + img + R"(],
          "buffers": [{"byteLength": )" + std::to_string(bufferLength) + bufferUri + R"(}],
          "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 32},
                          {"buffer": 0, "byteOffset": 80, "byteLength": 32}, {"buffer": 0, "byteOffset": 112, "byteLength": 12})" +
               (store == Store::BufferView ? R"(, {"buffer": 0, "byteOffset": 124, "byteLength": )" +
                                                 std::to_string(imageViewLength.value_or(imageBytes.size())) + "}"
                                           : std::string()) + R"(],
          "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                        {"bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC2"},
                        {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
                        {"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}]})";
    }

    /// Writes dir/name (.gltf: buffer as a data: URI; .glb: a binary container whose BIN chunk
    /// holds the geometry and, for Store::BufferView, the image) and the external image beside it.
    std::string write(const TempDir& dir, const std::string& name) const {
        const std::string geo = geometry();
        if (store == Store::External) dir.write("quad.png", imageBytes);
        if (name.size() > 4 && name.substr(name.size() - 4) == ".glb") {
            std::string bin = geo + (store == Store::BufferView ? imageBytes : "");
            while (bin.size() % 4) bin += '\0';
            std::string js = json("", bin.size());
            while (js.size() % 4) js += ' ';
            auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
            const std::string glb = "glTF" + u32(2) + u32(std::uint32_t(12 + 8 + js.size() + 8 + bin.size())) +
                                    u32(std::uint32_t(js.size())) + "JSON" + js + u32(std::uint32_t(bin.size())) + "BIN" +
                                    std::string(1, '\0') + bin;
            return dir.write(name, glb);
        }
        return dir.write(name, json(R"(, "uri": "data:application/octet-stream;base64,)" + base64(geo) + "\"", geo.size()));
    }
};

/// OpenGL's wrap of a texel index (an independent statement of the three glTF modes).
int wrapped(int gl, int i, int size) {
    if (gl == 33071) return std::clamp(i, 0, size - 1);
    const int m = ((i % (2 * size)) + 2 * size) % (2 * size);
    if (gl == 10497) return m % size;
    return m < size ? m : 2 * size - 1 - m;  // 33648: mirrored repeat
}

/// Renders `file` at n x n with the texel replacing the lit colour; returns the image.
Image8 renderReplace(const std::string& file, int n, std::vector<std::string> extra = {}) {
    const std::string out = file + ".png";
    std::vector<std::string> args = {"render", file, "--width", std::to_string(n), "--height", std::to_string(n),
                                     "--tex-env", "replace", "-o", out, "--quiet"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = test::runCli(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return readImage(out);
}

/// Every pixel of the quad drawn with NEAREST filtering under wrap modes (s, t) is the texel
/// glTF's conventions name: u = -1 + 3 x', v = -1 + 3 y' over the window (x' rightwards, y'
/// downwards, both 0..1), texel (wrap(floor(2 u)), wrap(floor(2 v))) counted from the image's
/// top-left. Pixel centres are never on a texel edge (2 u = -2 + 6 (px + 0.5) / n, n = 48).
void expectWrapped(const Image8& img, int wrapS, int wrapT) {
    const int n = img.width;
    int bad = 0;
    for (int py = 0; py < n; ++py)
        for (int px = 0; px < n; ++px) {
            const double u = -1 + 3 * (px + 0.5) / n, v = -1 + 3 * (py + 0.5) / n;
            const int i = wrapped(wrapS, int(std::floor(2 * u)), 2), j = wrapped(wrapT, int(std::floor(2 * v)), 2);
            const Rgba8 want = kTexels[j][i] | 0xff000000u, got = img.pixels[std::size_t(py * n + px)] | 0xff000000u;
            if (want != got && bad++ < 5)
                ADD_FAILURE() << "pixel (" << px << ", " << py << ") wrap " << wrapS << "/" << wrapT << ": " << std::hex
                              << got << " want " << want;
        }
    EXPECT_EQ(bad, 0);
}

}  // namespace

TEST(GltfTexture, SamplerReachesTheMaterial) {
    TempDir dir;
    QuadFile q;
    q.sampler = R"({"wrapS": 33648, "wrapT": 33071, "magFilter": 9728, "minFilter": 9985})";
    const Mesh m = loadMesh(q.write(dir, "s.gltf"));
    ASSERT_EQ(m.textureInfo.size(), 1u);
    const MeshTexture& t = m.textureInfo[0];
    EXPECT_EQ(t.wrapS, Wrap::MirroredRepeat);
    EXPECT_EQ(t.wrapT, Wrap::ClampToEdge);
    EXPECT_EQ(t.magFilter, Filter::Nearest);
    EXPECT_EQ(t.minFilter, Filter::LinearMipmapNearest);
    ASSERT_TRUE(t.image);
    EXPECT_EQ(t.image->width, 2);
    EXPECT_EQ(m.textureFiles[0], dir.path() + "/s.gltf#images[0]");

    // Into the scene's texture map, over the caller's sampler (its anisotropy stays).
    Scene scene;
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(m);
    scene.meshes.push_back(inst);
    Sampler base;
    base.maxAnisotropy = 4;
    loadMeshTextures(scene, base);
    ASSERT_EQ(scene.textures.size(), 1u);
    const Sampler& s = scene.textures[0].sampler;
    EXPECT_EQ(s.wrapS, Wrap::MirroredRepeat);
    EXPECT_EQ(s.wrapT, Wrap::ClampToEdge);
    EXPECT_EQ(s.magFilter, Filter::Nearest);
    EXPECT_EQ(s.minFilter, Filter::LinearMipmapNearest);
    EXPECT_EQ(s.maxAnisotropy, 4);
    EXPECT_EQ(scene.meshes[0].mesh->materials[0].texture, 0);
    // The texture holds the image with t = 0 at the bottom: file row 1 (blue, white) is row 0.
    EXPECT_EQ(scene.textures[0].texture->level(0).at(0, 0) | 0xff000000u, kTexels[1][0] | 0xff000000u);
}

// A glTF mesh in a scene file brings its sampler and embedded image along, as on the command line.
TEST(GltfTexture, SceneFileMeshKeepsTheFileSampler) {
    TempDir dir;
    QuadFile q;
    q.store = Store::BufferView;
    q.sampler = R"({"wrapS": 33648, "wrapT": 10497, "magFilter": 9728, "minFilter": 9729})";
    (void)q.write(dir, "quad.glb");
    const SceneFile f = loadSceneFile(dir.write("s.json", R"({"objects": [{"type": "mesh", "file": "quad.glb"}]})"));
    ASSERT_EQ(f.scene.textures.size(), 1u);
    const Sampler& s = f.scene.textures[0].sampler;
    EXPECT_EQ(s.wrapS, Wrap::MirroredRepeat);
    EXPECT_EQ(s.wrapT, Wrap::Repeat);
    EXPECT_EQ(s.magFilter, Filter::Nearest);
    EXPECT_EQ(s.minFilter, Filter::Linear);
    EXPECT_EQ(f.scene.textures[0].texture->width(), 2);
}

TEST(GltfTexture, NoSamplerMeansRepeatAndPrismsFilters) {
    TempDir dir;
    QuadFile q;
    q.sampler = "";
    const Mesh m = loadMesh(q.write(dir, "n.gltf"));
    ASSERT_EQ(m.textureInfo.size(), 1u);
    EXPECT_EQ(m.textureInfo[0].wrapS, Wrap::Repeat);
    EXPECT_EQ(m.textureInfo[0].wrapT, Wrap::Repeat);
    EXPECT_FALSE(m.textureInfo[0].magFilter);
    EXPECT_FALSE(m.textureInfo[0].minFilter);
    // A sampler without wrap members: glTF's default REPEAT, even over a caller's clamp.
    q.sampler = R"({"magFilter": 9729})";
    const Mesh d = loadMesh(q.write(dir, "d.gltf"));
    Sampler clamp;
    clamp.wrapS = clamp.wrapT = Wrap::ClampToEdge;
    const Sampler s = d.textureInfo[0].applyTo(clamp);
    EXPECT_EQ(s.wrapS, Wrap::Repeat);
    EXPECT_EQ(s.magFilter, Filter::Linear);
    EXPECT_EQ(s.minFilter, Filter::LinearMipmapLinear);
}

TEST(GltfTexture, BadSamplerValuesAreErrors) {
    TempDir dir;
    QuadFile q;
    q.sampler = R"({"wrapS": 12345})";
    std::string msg = errorOf([&] { (void)loadMesh(q.write(dir, "w.gltf")); });
    EXPECT_NE(msg.find("w.gltf: samplers[0].wrapS: 12345 is not a wrap mode"), std::string::npos) << msg;
    q.sampler = R"({"magFilter": 9987})";  // a mipmap filter is no magnification filter
    msg = errorOf([&] { (void)loadMesh(q.write(dir, "m.gltf")); });
    EXPECT_NE(msg.find("m.gltf: samplers[0].magFilter: 9987"), std::string::npos) << msg;
    q.sampler = R"({"minFilter": 1})";
    msg = errorOf([&] { (void)loadMesh(q.write(dir, "n.gltf")); });
    EXPECT_NE(msg.find("samplers[0].minFilter: 1 is not"), std::string::npos) << msg;
    q.sampler = R"({"wrapT": "repeat"})";
    msg = errorOf([&] { (void)loadMesh(q.write(dir, "t.gltf")); });
    EXPECT_NE(msg.find("samplers[0].wrapT: expected a non-negative integer"), std::string::npos) << msg;
}

// The rendered pixels of a quad whose coordinates leave [0, 1] follow each wrap mode, with the
// image in a data: URI, a GLB bufferView and an external file; the three render the same bytes.
TEST(GltfTexture, RenderedWrapModesAndStoresAgree) {
    TempDir dir;
    const int modes[] = {33071, 10497, 33648};
    for (int s : modes)
        for (int t : modes) {
            QuadFile q;
            q.sampler = R"({"wrapS": )" + std::to_string(s) + R"(, "wrapT": )" + std::to_string(t) +
                        R"(, "magFilter": 9728, "minFilter": 9728})";
            const std::string tag = std::to_string(s) + "_" + std::to_string(t);
            const Image8 data = renderReplace(q.write(dir, "d" + tag + ".gltf"), 48);
            expectWrapped(data, s, t);
            q.store = Store::BufferView;
            const Image8 glb = renderReplace(q.write(dir, "b" + tag + ".glb"), 48);
            q.store = Store::External;
            const Image8 ext = renderReplace(q.write(dir, "e" + tag + ".gltf"), 48);
            EXPECT_EQ(glb.pixels, data.pixels) << tag;
            EXPECT_EQ(ext.pixels, data.pixels) << tag;
        }
}

// LINEAR magnification blends neighbouring texels (a pixel between red and green is neither), and
// the command line's flags override the file's sampler.
TEST(GltfTexture, FilterAndCommandLineOverride) {
    TempDir dir;
    QuadFile q;
    q.sampler = R"({"wrapS": 33071, "wrapT": 33071, "magFilter": 9729, "minFilter": 9729})";
    const std::string file = q.write(dir, "l.gltf");
    const Image8 lin = renderReplace(file, 48);
    // Pixel (24, 24): u = v = 0.53125, texel coordinate 1.0625 on both axes -- between the four
    // texels, so every channel is a mix (NEAREST gives 0 or 255 in each).
    const Rgba8 mid = lin.pixels[std::size_t(24 * 48 + 24)];
    for (int c = 0; c < 3; ++c) {
        EXPECT_GT(channel(mid, c), 60) << c;
        EXPECT_LT(channel(mid, c), 200) << c;
    }
    const Image8 near = renderReplace(file, 48, {"--mag-filter", "nearest"});
    expectWrapped(near, 33071, 33071);
    const Image8 rep = renderReplace(file, 48, {"--filter", "nearest", "--wrap", "repeat"});
    expectWrapped(rep, 10497, 10497);
}

// baseColorFactor x texture: the factor is the Blinn-Phong diffuse (and, with metallicFactor 1,
// the specular; ambient is 0.2 x diffuse), the texel modulates the lit colour, so with no
// emission the pixel scales with the factor channel by channel.
TEST(GltfTexture, BaseColorFactorTimesTexture) {
    TempDir dir;
    QuadFile q;
    q.pbr = R"("baseColorFactor": [0.4, 0.4, 0.4, 1], "metallicFactor": 1)";
    const Image8 a = renderReplace(q.write(dir, "a.gltf"), 48, {"--tex-env", "modulate"});
    q.pbr = R"("baseColorFactor": [0.2, 0.1, 0.4, 1], "metallicFactor": 1)";
    const Image8 b = renderReplace(q.write(dir, "b.gltf"), 48, {"--tex-env", "modulate"});
    // Pixel (40, 40) shows the white texel, pixel (8, 8) the red one (CLAMP_TO_EDGE, NEAREST).
    const Rgba8 wa = a.pixels[40 * 48 + 40], wb = b.pixels[40 * 48 + 40];
    ASSERT_GT(channel(wa, 0), 100);
    EXPECT_NEAR(channel(wb, 0), channel(wa, 0) * 0.5, 1.0);
    EXPECT_NEAR(channel(wb, 1), channel(wa, 1) * 0.25, 1.0);
    EXPECT_NEAR(channel(wb, 2), channel(wa, 2), 1.0);
    const Rgba8 ra = a.pixels[8 * 48 + 8];
    EXPECT_GT(channel(ra, 0), 100);
    EXPECT_EQ(channel(ra, 1), 0);
    EXPECT_EQ(channel(ra, 2), 0);
}

TEST(GltfTexture, TexCoordSetAndTransform) {
    TempDir dir;
    QuadFile q;
    q.attributesExtra = R"(, "TEXCOORD_1": 2)";
    q.textureInfoExtra = R"(, "texCoord": 1)";
    const Mesh one = loadMesh(q.write(dir, "one.gltf"));
    ASSERT_EQ(one.uvs.size(), 4u);
    for (const Vec2& t : one.uvs) EXPECT_EQ(t, (Vec2{0.25f, 0.5f}));  // TEXCOORD_1 = (0.25, 0.5), t flipped
    // The set named but missing: a warning, and coordinates (0, 0).
    q.attributesExtra = "";
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    const Mesh missing = loadMesh(q.write(dir, "missing.gltf"), opt);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("meshes[0].primitives[0]: no TEXCOORD_1"), std::string::npos) << warnings[0];

    // KHR_texture_transform: uv' = T R S uv. Vertex 1 has glTF uv (2, 2).
    const float r = 0.5f;
    q.textureInfoExtra = R"(, "extensions": {"KHR_texture_transform": {"offset": [0.25, -0.5], "rotation": 0.5, "scale": [2, 3]}})";
    warnings.clear();
    const Mesh tr = loadMesh(q.write(dir, "tr.gltf"), opt);
    EXPECT_TRUE(warnings.empty()) << warnings[0];
    const float su = 2 * 2, sv = 3 * 2;  // S * (2, 2)
    const float u = std::cos(r) * su + std::sin(r) * sv + 0.25f, v = -std::sin(r) * su + std::cos(r) * sv - 0.5f;
    EXPECT_NEAR(tr.uvs[1].x, u, 1e-5f);
    EXPECT_NEAR(tr.uvs[1].y, 1 - v, 1e-5f);
    // Its texCoord overrides the texture info's.
    q.attributesExtra = R"(, "TEXCOORD_1": 2)";
    q.textureInfoExtra = R"(, "extensions": {"KHR_texture_transform": {"texCoord": 1, "offset": [1, 0]}})";
    const Mesh over = loadMesh(q.write(dir, "over.gltf"));
    EXPECT_NEAR(over.uvs[0].x, 1.25f, 1e-6f);
    EXPECT_NEAR(over.uvs[0].y, 0.5f, 1e-6f);
    q.textureInfoExtra = R"(, "extensions": {"KHR_texture_transform": {"offset": [1]}})";
    const std::string msg = errorOf([&] { (void)loadMesh(q.write(dir, "bad.gltf")); });
    EXPECT_NE(msg.find("baseColorTexture.extensions.KHR_texture_transform.offset: expected an array of 2 numbers"),
              std::string::npos) << msg;
}

// The Khronos test model: every transformed material carries its transform into the
// coordinates. "Offset U", "Offset V" and "Offset UV" (materials 0-2) share one TEXCOORD_0
// accessor, offset by 0.5 in u, v or both; "Scale" (material 4, scale 1.5) shares the accessor of
// the untransformed "Correct" marker (material 6).
TEST(GltfTexture, TextureTransformSampleModel) {
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    const Mesh m = loadMesh(assimpModel("glTF2/textureTransform/TextureTransformTest.gltf"), opt);
    for (const std::string& w : warnings) EXPECT_EQ(w.find("KHR_texture_transform"), std::string::npos) << w;
    ASSERT_EQ(m.materials.size(), 9u);
    // The range of u and of glTF's v = 1 - t over a material's triangles.
    struct Range {
        float u0 = 1e9f, u1 = -1e9f, v0 = 1e9f, v1 = -1e9f;
    };
    auto range = [&](int material) {
        Range r;
        for (std::size_t t = 0; t < m.triangleCount(); ++t)
            if (m.materialIds[t] == material)
                for (std::size_t k = 0; k < 3; ++k) {
                    const Vec2 uv = m.uvs[m.indices[3 * t + k]];
                    r.u0 = std::min(r.u0, uv.x), r.u1 = std::max(r.u1, uv.x);
                    r.v0 = std::min(r.v0, 1 - uv.y), r.v1 = std::max(r.v1, 1 - uv.y);
                }
        return r;
    };
    const Range u = range(0), v = range(1), uv = range(2), scaled = range(4), plain = range(6);
    EXPECT_NEAR(u.u0, v.u0 + 0.5f, 1e-5f);
    EXPECT_NEAR(u.u1, v.u1 + 0.5f, 1e-5f);
    EXPECT_NEAR(v.v0, u.v0 + 0.5f, 1e-5f);
    EXPECT_NEAR(uv.u0, u.u0, 1e-5f);
    EXPECT_NEAR(uv.v1, v.v1, 1e-5f);
    EXPECT_NEAR(scaled.u0, 1.5f * plain.u0, 1e-5f);
    EXPECT_NEAR(scaled.u1, 1.5f * plain.u1, 1e-5f);
    EXPECT_NEAR(scaled.v1, 1.5f * plain.v1, 1e-5f);
    EXPECT_GT(plain.u1 - plain.u0, 0.5f);
    EXPECT_EQ(m.textureInfo[0].wrapS, Wrap::ClampToEdge);
}

// assimp-testmodels' BoxTextured three ways. The embedded (data: URI) and binary (bufferView)
// files hold the same image with a REPEAT sampler and render the same bytes; the external file
// uses MIRRORED_REPEAT x CLAMP_TO_EDGE (its u runs to 6, so a face shows the logo mirrored) and
// differs, until --wrap repeat makes its sampler the others'.
TEST(GltfTexture, BoxTexturedEmbeddedExternalBinary) {
    const std::string dir = test::scratchDir("gltf-box");
    auto render = [&](const std::string& model, const std::string& out, std::vector<std::string> extra = {}) {
        std::vector<std::string> args = {"render", assimpModel("glTF2/" + model), "--width", "96", "--height", "72",
                                         "-o", dir + "/" + out, "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        const auto r = test::runCli(args);
        EXPECT_EQ(r.status, 0) << r.err;
        return test::readBytes(dir + "/" + out);
    };
    const std::string embedded = render("BoxTextured-glTF-Embedded/BoxTextured.gltf", "e.png");
    const std::string binary = render("BoxTextured-glTF-Binary/BoxTextured.glb", "b.png");
    const std::string external = render("BoxTextured-glTF/BoxTextured.gltf", "x.png");
    const std::string externalRepeat = render("BoxTextured-glTF/BoxTextured.gltf", "xr.png", {"--wrap", "repeat"});
    EXPECT_EQ(embedded, binary);
    EXPECT_EQ(externalRepeat, embedded);
    EXPECT_NE(external, embedded);
    // Textured at all: the untextured box (--material replaces the file's) is another picture.
    const std::string plain = render("BoxTextured-glTF-Binary/BoxTextured.glb", "p.png", {"--mat-diffuse", "1,1,1"});
    EXPECT_NE(plain, binary);
}

// A bad embedded image is an error naming the file and the image's JSON path, `prism render`
// exits non-zero and writes no picture.
TEST(GltfTexture, BadEmbeddedImages) {
    TempDir dir;
    const std::string png = pngBytes();
    struct Case {
        const char* name;
        Store store;
        std::optional<std::string> image;
        std::string bytes;
        const char* expect;
    };
    const std::string b64 = base64(png);
    const Case cases[] = {
        {"truncated.gltf", Store::DataUri, R"({"uri": "data:image/png;base64,)" + b64.substr(0, b64.size() - 3) + "\"}", png,
         "images[0].uri: the base64 data is truncated"},
        {"cut.gltf", Store::DataUri, R"({"uri": "data:image/png;base64,)" + b64.substr(0, 40) + "\"}", png,
         "images[0]: cannot decode the image"},
        {"notbase64.gltf", Store::DataUri, R"({"uri": "data:image/png;base64,iVBO*w0K"})", png,
         "images[0].uri: character '*' at offset 4"},
        {"empty.gltf", Store::DataUri, R"({"uri": "data:image/png;base64,"})", png,
         "images[0].uri: the data: URI holds no bytes"},
        {"webp.gltf", Store::DataUri, R"({"uri": "data:image/webp;base64,)" + b64 + "\"}", png,
         "images[0].uri: data: URI of type 'image/webp'"},
        {"gif.gltf", Store::DataUri, R"({"uri": "data:image/gif;base64,)" + b64 + "\"}", png,
         "images[0]: images of type 'image/gif' are not supported"},
        {"plain.gltf", Store::DataUri, R"({"uri": "data:image/png,rawbytes"})", png,
         "images[0].uri: only base64 data: URIs"},
        {"garbage.glb", Store::BufferView, std::nullopt, "this is not an image at all", "images[0]: cannot decode the image"},
        {"ktx.glb", Store::BufferView, R"({"bufferView": 4, "mimeType": "image/ktx2"})", png,
         "images[0]: images of type 'image/ktx2' are not supported"},
        {"range.glb", Store::BufferView, R"({"bufferView": 9, "mimeType": "image/png"})", png,
         "images[0].bufferView: bufferView 9 does not exist"},
        {"past.glb", Store::BufferView, std::nullopt, png,
         "images[0].bufferView: the image's bufferViews[4] (byteOffset 124 + byteLength 4000) runs past the end of its buffer"},
        {"zero.glb", Store::BufferView, std::nullopt, "", "images[0].bufferView: the image's bufferViews[4] is empty"},
    };
    for (const Case& c : cases) {
        QuadFile q;
        q.store = c.store;
        q.image = c.image;
        q.imageBytes = c.bytes;
        if (std::string(c.name) == "past.glb") q.imageViewLength = 4000;
        const std::string file = q.write(dir, c.name);
        const std::string expect = c.expect;
        const std::string msg = errorOf([&] { (void)loadMesh(file); });
        EXPECT_NE(msg.find(file), std::string::npos) << c.name << ": " << msg;
        EXPECT_NE(msg.find(expect), std::string::npos) << c.name << ": " << msg;
        const std::string out = dir.path() + "/" + c.name + ".png";
        const auto r = test::runCli({"render", file, "--width", "16", "--height", "16", "-o", out, "--quiet"});
        EXPECT_NE(r.status, 0) << c.name;
        EXPECT_NE(r.err.find(expect), std::string::npos) << c.name << ": " << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
    }
}

// Embedded images pass the limits of image files: over 8192 texels a side is refused.
TEST(GltfTexture, EmbeddedImageLimits) {
    TempDir dir;
    QuadFile q;
    q.imageBytes = pngBytes(8193, 1);
    const std::string msg = errorOf([&] { (void)loadMesh(q.write(dir, "wide.gltf")); });
    EXPECT_NE(msg.find("wide.gltf: images[0]: the image is 8193 x 1 pixels, over the limit of 8192"), std::string::npos) << msg;
}

TEST(GltfTexture, IgnoredMaterialPartsAreWarned) {
    TempDir dir;
    QuadFile q;
    q.materialExtra = R"(, "normalTexture": {"index": 0}, "alphaMode": "BLEND")";
    std::vector<std::string> warnings;
    ImportOptions opt;
    opt.warnings = &warnings;
    const Mesh m = loadMesh(q.write(dir, "w.gltf"), opt);
    ASSERT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("materials[0]: normalTexture ignored"), std::string::npos) << warnings[0];
    // The alpha mode is read (shading/blend.h), not warned about.
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].alphaMode, AlphaMode::Blend);
}

TEST(GltfTexture, AlphaModesAndCutoffAreRead) {
    TempDir dir;
    QuadFile q;
    q.materialExtra = R"(, "alphaMode": "MASK", "alphaCutoff": 0.3)";
    Mesh m = loadMesh(q.write(dir, "mask.gltf"));
    ASSERT_EQ(m.materials.size(), 1u);
    EXPECT_EQ(m.materials[0].alphaMode, AlphaMode::Mask);
    EXPECT_FLOAT_EQ(m.materials[0].alphaCutoff, 0.3f);
    q.materialExtra = R"(, "alphaMode": "OPAQUE")";
    m = loadMesh(q.write(dir, "opaque.gltf"));
    EXPECT_EQ(m.materials[0].alphaMode, AlphaMode::Opaque);
    q.materialExtra = R"(, "alphaMode": "GLASS")";
    const std::string msg = errorOf([&] { (void)loadMesh(q.write(dir, "bad.gltf")); });
    EXPECT_NE(msg.find("bad.gltf: materials[0].alphaMode: 'GLASS' is not OPAQUE, MASK or BLEND"), std::string::npos) << msg;
}

// glTF's base colour textures are sRGB-encoded (glTF 2.0, 3.9.2), decoded so by default: a grey
// texel of 128 is ((128 / 255 + 0.055) / 1.055)^2.4 = 0.2158 in linear light, drawn as 55;
// --linear-texture keeps OpenGL's GL_RGBA8 reading (128), --srgb-texture gives the default's bytes.
TEST(GltfTexture, BaseColorTextureIsSrgbByDefault) {
    TempDir dir;
    QuadFile q;
    Image8 grey{2, 2, std::vector<Rgba8>(4, packRgba8(128, 128, 128))};
    writeImage(dir.path() + "/grey.png", grey);
    q.imageBytes = test::readBytes(dir.path() + "/grey.png");
    const std::string file = q.write(dir, "grey.gltf");
    const int want = int(std::lround(std::pow((128 / 255.0 + 0.055) / 1.055, 2.4) * 255));
    ASSERT_EQ(want, 55);
    const Image8 byDefault = renderReplace(file, 16);
    const Image8 linear = renderReplace(file, 16, {"--linear-texture"});
    const Image8 srgb = renderReplace(file, 16, {"--srgb-texture"});
    for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(channel(byDefault.pixels[8 * 16 + 8], c), want) << c;
        EXPECT_EQ(channel(linear.pixels[8 * 16 + 8], c), 128) << c;
    }
    EXPECT_EQ(byDefault.pixels, srgb.pixels);
    // The importer says so; the texture stage decodes with it.
    const Mesh m = loadMesh(file);
    ASSERT_EQ(m.textureInfo.size(), 1u);
    EXPECT_EQ(m.textureInfo[0].space, ColorSpace::Srgb);
    Scene scene;
    MeshInstance inst;
    inst.mesh = std::make_shared<Mesh>(m);
    scene.meshes.push_back(inst);
    loadMeshTextures(scene);
    ASSERT_EQ(scene.textures.size(), 1u);
    EXPECT_EQ(scene.textures[0].texture->colorSpace(), ColorSpace::Srgb);
    EXPECT_NEAR(scene.textures[0].texture->texel(0, 0, 0).x, 0.21586, 1e-4);
}

// An image uri with percent escapes names the file with the escapes decoded ("%20": a space).
TEST(GltfTexture, PercentEncodedImageUri) {
    TempDir dir;
    QuadFile q;
    q.store = Store::External;
    q.image = R"({"uri": "my%20quad%5Fimage.png"})";
    dir.write("my quad_image.png", q.imageBytes);
    const std::string file = q.write(dir, "pct.gltf");
    const Mesh m = loadMesh(file);
    ASSERT_EQ(m.textureFiles.size(), 1u);
    EXPECT_EQ(m.textureFiles[0], dir.path() + "/my quad_image.png");
    expectWrapped(renderReplace(file, 48), 33071, 33071);
}

// doubleSided reaches the material (false when absent, as glTF's default).
TEST(GltfTexture, DoubleSidedReachesTheMaterial) {
    TempDir dir;
    QuadFile q;
    EXPECT_FALSE(loadMesh(q.write(dir, "one.gltf")).materials.at(0).doubleSided);
    q.materialExtra = R"(, "doubleSided": true)";
    EXPECT_TRUE(loadMesh(q.write(dir, "two.gltf")).materials.at(0).doubleSided);
}
