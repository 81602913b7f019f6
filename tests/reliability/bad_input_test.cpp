// End-to-end bad input: `prism render` (and `prism info`, when the build has it) on malformed
// files must fail cleanly -- exit status in [1, 127], a message naming the file (and the place,
// for the crafted cases), no sanitizer report, no hang, no output file created and an existing
// output file left byte for byte as it was, with no temporary files left beside it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <limits>
#include <filesystem>
#include <string>
#include <vector>

#include "reliability/cli.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

const std::string kSentinel = "an existing output that a failed render must not touch\n";

/// Bad inputs (files or command lines) handed to prism so far in this test; each test reports
/// its count as the gtest property "bad_inputs" (docs/RELIABILITY.md, "Counts":
/// test_reliability --gtest_filter='BadInput.*' --gtest_output=xml:bad.xml).
int gBadInputs = 0;
void recordBadInputs() {
    ::testing::Test::RecordProperty("bad_inputs", gBadInputs);
    gBadInputs = 0;
}

/// Runs `prism render input` with an existing -o file and a --depth-out that does not exist,
/// and checks the failure was clean. Returns the run for further checks.
Outcome expectRefused(const std::string& input, const std::string& mustName, const std::vector<std::string>& extra = {}) {
    TempDir out;
    const std::string existing = out.write("existing.png", kSentinel);
    std::vector<std::string> args{"render", input, "-o", existing, "--depth-out", out.path() + "/new.pfm",
                                  "--width", "32", "--height", "24", "--threads", "2"};
    args.insert(args.end(), extra.begin(), extra.end());
    ++gBadInputs;
    const Outcome r = runPrism(args);
    const std::string what = "input " + input + "\nstderr: " + r.err;
    EXPECT_FALSE(r.timedOut) << what;
    EXPECT_GE(r.status, 1) << what;
    EXPECT_LT(r.status, 128) << what;
    EXPECT_FALSE(hasSanitizerReport(r.err)) << what;
    EXPECT_NE(r.err.find(mustName), std::string::npos) << "the message should name '" << mustName << "'\n" << what;
    const auto left = folderContents(out.path());
    EXPECT_EQ(left.size(), 1u) << "files left behind: " << left.size() << "\n" << what;
    EXPECT_EQ(left.count("existing.png") ? left.at("existing.png") : "", kSentinel) << what;
    return r;
}

/// `prism info FILE`, if the build has it: must fail cleanly too.
bool haveInfo() {
    static const bool have = runPrism({"--help"}).out.find("info") != std::string::npos;
    return have;
}
void expectInfoRefused(const std::string& input) {
    if (!haveInfo()) return;
    const Outcome r = runPrism({"info", input});
    EXPECT_FALSE(r.timedOut) << input;
    EXPECT_LT(r.status, 128) << input << "\n" << r.err;
    EXPECT_FALSE(hasSanitizerReport(r.err)) << input << "\n" << r.err;
}

std::vector<std::string> filesIn(const std::string& dir, const std::vector<std::string>& exts) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) {
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        if (e.is_regular_file() && (exts.empty() || std::find(exts.begin(), exts.end(), ext) != exts.end()))
            out.push_back(e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string baseName(const std::string& p) { return fs::path(p).filename().string(); }

// ---- assimp-testmodels' malformed files ------------------------------------------------------

TEST(BadInput, AssimpInvalidFolder) {
    const auto files = filesIn(assimpModel("invalid"), {});
    ASSERT_FALSE(files.empty());
    for (const auto& f : files) {
        expectRefused(f, baseName(f));
        expectInfoRefused(f);
    }
    recordBadInputs();
}

TEST(BadInput, AssimpGltfMalformed) {
    std::vector<std::string> files;
    for (const char* dir : {"glTF2/wrongTypes", "glTF2/IndexOutOfRange", "glTF2/BoxWithInfinites-glTF-Binary",
                            "glTF2/SchemaFailures"})
        for (const auto& f : filesIn(assimpModel(dir), {".gltf", ".glb"})) files.push_back(f);
    ASSERT_GE(files.size(), 10u);
    for (const auto& f : files) {
        expectRefused(f, baseName(f));
        expectInfoRefused(f);
    }
    recordBadInputs();
}

// Embedded images gone bad, made from assimp's BoxTextured: the data: URI's base64 cut short,
// its PNG signature broken, and the GLB image's bufferView reaching past the BIN chunk.
TEST(BadInput, GltfEmbeddedImages) {
    TempDir d;
    const std::string text = readBytes(assimpModel("glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf"));
    const std::string marker = "data:image/png;base64,";
    const std::size_t at = text.find(marker);
    ASSERT_NE(at, std::string::npos);
    const std::size_t end = text.find('"', at);
    std::string cut = text;
    cut.erase(end - 5, 5);  // 5 characters short: not a whole number of base64 groups
    expectRefused(d.write("cut.gltf", cut), "cut.gltf: images[0].uri: the base64 data is truncated");
    std::string sig = text;
    sig.replace(at + marker.size(), 4, "AAAA");  // the PNG signature's first three bytes zeroed
    expectRefused(d.write("sig.gltf", sig), "sig.gltf: images[0]: cannot decode the image");

    std::string glb = readBytes(assimpModel("glTF2/BoxTextured-glTF-Binary/BoxTextured.glb"));
    const std::string view = R"("byteOffset":840,"byteLength":2433})";
    const std::size_t v = glb.find(view);
    ASSERT_NE(v, std::string::npos);
    glb.replace(v, view.size(), R"("byteOffset":840,"byteLength":9433})");  // same length: the chunk stays valid
    expectRefused(d.write("past.glb", glb), "past.glb: images[0].bufferView: the image's bufferViews[3]");
}

TEST(BadInput, Utf16Obj) {
    const Outcome r = expectRefused(assimpModel("OBJ/box_UTF16BE.obj"), "box_UTF16BE.obj:1:");
    EXPECT_NE(r.err.find("UTF-16"), std::string::npos) << r.err;
    recordBadInputs();
}

TEST(BadInput, EmptyFiles) {
    TempDir d;
    for (const char* name : {"empty.obj", "empty.ply", "empty.stl", "empty.gltf", "empty.glb", "empty.json"}) {
        const std::string f = d.write(name, "");
        expectRefused(f, name);
        expectInfoRefused(f);
    }
    recordBadInputs();
}

TEST(BadInput, MissingFilesAndFolders) {
    TempDir d;
    expectRefused(d.path() + "/missing.obj", "missing.obj");
    expectRefused(d.path() + "/missing.json", "missing.json");
    fs::create_directory(d.path() + "/folder.ply");
    expectRefused(d.path() + "/folder.ply", "folder.ply");
    expectRefused(d.write("model.xyz", "v 0 0 0\n"), "model.xyz");
    recordBadInputs();
}

// ---- truncated copies of valid models, through the whole CLI ----------------------------------
// The importer tests cut every model at eight points through loadMesh; here a smaller set goes
// through `prism render`, so the renderers and writers see whatever the importers let through.
// A cut may leave a valid file (an OBJ cut at a line end is still an OBJ): then an image must
// come out; otherwise a clean failure.

TEST(BadInput, TruncatedCopiesEndToEnd) {
    std::vector<std::string> models;
    for (const char* dir : {"OBJ", "PLY", "STL"})
        for (const auto& f : filesIn(assimpModel(dir), {".obj", ".ply", ".stl"}))
            if (fs::file_size(f) <= 200'000) models.push_back(f);
    for (const auto& f : filesIn(assimpModel("glTF2/BoxTextured-glTF-Binary"), {".glb"})) models.push_back(f);
    ASSERT_GE(models.size(), 20u);
    TempDir d;
    int tried = 0, failed = 0;
    for (const auto& m : models) {
        const std::string bytes = readBytes(m);
        for (const double cut : {0.37, 0.81}) {
            const std::string copy = d.write("cut_" + std::to_string(tried) + "_" + baseName(m),
                                             bytes.substr(0, std::size_t(double(bytes.size()) * cut)));
            TempDir out;
            const std::string png = out.path() + "/out.png";
            const Outcome r = runPrism({"render", copy, "-o", png, "--width", "32", "--height", "24", "--threads", "2"});
            ++tried;
            ++gBadInputs;
            EXPECT_FALSE(r.timedOut) << copy;
            EXPECT_FALSE(hasSanitizerReport(r.err)) << copy << "\n" << r.err;
            if (r.status == 0) {
                EXPECT_TRUE(fs::exists(png)) << copy;
            } else {
                ++failed;
                EXPECT_LT(r.status, 128) << copy << "\n" << r.err;
                EXPECT_NE(r.err.find(baseName(copy)), std::string::npos) << r.err;
                EXPECT_TRUE(folderContents(out.path()).empty()) << copy;
            }
        }
    }
    RecordProperty("truncated_copies", tried);
    RecordProperty("refused", failed);
    recordBadInputs();
}

// ---- crafted files ---------------------------------------------------------------------------

struct Crafted {
    const char* name;      ///< file name (its extension picks the format)
    std::string bytes;
    const char* place;     ///< must appear in the message: "name:line:", "byte", a JSON path...
};

std::string binaryStl(std::uint32_t claimed, std::size_t actualTriangles, float value = 0) {
    std::string s(80, ' ');
    for (int k = 0; k < 4; ++k) s.push_back(char((claimed >> (8 * k)) & 255));
    std::string rec(50, '\0');
    for (int k = 0; k < 12; ++k) std::memcpy(&rec[std::size_t(k) * 4], &value, 4);
    for (std::size_t i = 0; i < actualTriangles; ++i) s += rec;
    return s;
}

std::vector<Crafted> craftedFiles() {
    const float inf = std::numeric_limits<float>::infinity();
    const std::string plyHead = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    return {
        {"index_range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "index_range.obj:4:"},
        {"index_zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "index_zero.obj:4:"},
        {"index_negative.obj", "v 0 0 0\nf -1 -2 -3\n", "index_negative.obj:2:"},
        {"nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", "nan.obj:2:"},
        {"inf.obj", "v 0 0 0\nv 1 inf 0\nv 0 1 0\nf 1 2 3\n", "inf.obj:2:"},
        {"overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n", "overflow.obj:2:"},
        {"nul.obj", std::string("v 0 0 0\nv 1 0\0 0\n", 17), "nul.obj:2:"},
        {"index_range.ply", plyHead + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "index_range.ply:"},
        {"nan.ply", plyHead + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", "nan.ply:"},
        {"huge_count.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
         "property float z\nend_header\n\1\2\3\4",
         "huge_count.ply:"},
        {"huge_list.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
         "element face 1\nproperty list uint int vertex_indices\nend_header\n" + std::string(36, '\0') +
             std::string("\xff\xff\xff\x7f", 4),
         "huge_list.ply: byte"},
        {"huge_count.stl", binaryStl(0xffffffffu, 2), "huge_count.stl: byte 80"},
        {"inf.stl", binaryStl(1, 1, inf), "inf.stl: byte"},
        {"truncated.stl", binaryStl(3, 2).substr(0, 150), "truncated.stl"},
        {"huge_count.gltf",
         R"({"asset":{"version":"2.0"},"buffers":[{"byteLength":12,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAA"}],
             "bufferViews":[{"buffer":0,"byteLength":12}],
             "accessors":[{"bufferView":0,"componentType":5126,"count":4000000000,"type":"VEC3"}],
             "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}],"scenes":[{"nodes":[0]}],"scene":0})",
         "accessors[0]"},
        {"cycle.gltf",
         R"({"asset":{"version":"2.0"},"nodes":[{"children":[1]},{"children":[0]}],"scenes":[{"nodes":[0]}],"scene":0})",
         "cycle.gltf"},
        {"bad_json.json", "{\"objects\": [\n  {\"type\": \"cube\",,}\n]}\n", "bad_json.json:2:"},
        {"unknown_key.json", R"({"objects": [{"type": "cube", "sise": 2}]})", "/objects/0/sise"},
        {"nan_camera.json", R"({"camera": {"eye": [0, 0, 1e999]}})", "nan_camera.json"},
        {"huge_array.json", "{\"camera\": {\"eye\": [" + [] {
             std::string s = "0";
             for (int i = 1; i < 1000000; ++i) s += ",0";
             return s;
         }() + "]}}", "/camera/eye"},
        {"deep_groups.json", [] {
             // 10^6 nested groups: must stop at the depth limit, not overflow the stack.
             std::string s = "{\"objects\": ";
             const int n = 1000000;
             for (int i = 0; i < n; ++i) s += "[{\"type\": \"group\", \"children\": ";
             s += "[]";
             for (int i = 0; i < n; ++i) s += "}]";
             return s + "}";
         }(), "deep_groups.json"},
        {"deep_arrays.json", std::string(1000000, '[') + std::string(1000000, ']'), "deep_arrays.json"},
        {"missing_mesh.json", R"({"objects": [{"type": "mesh", "file": "nowhere.obj"}]})", "nowhere.obj"},
    };
}

TEST(BadInput, CraftedFiles) {
    TempDir d;
    for (const Crafted& c : craftedFiles()) {
        SCOPED_TRACE(c.name);
        const std::string f = d.write(c.name, c.bytes);
        expectRefused(f, c.place);
        expectInfoRefused(f);
    }
    recordBadInputs();
}

TEST(BadInput, SceneThatIncludesItself) {
    TempDir d;
    const std::string self = d.write("self.json", R"({"objects": [{"type": "include", "file": "self.json"}]})");
    const Outcome r = expectRefused(self, "self.json");
    EXPECT_NE(r.err.find("includes itself"), std::string::npos) << r.err;
    // Through a second file: a.json -> b.json -> a.json.
    d.write("b.json", R"({"objects": [{"type": "include", "file": "a.json"}]})");
    const std::string a = d.write("a.json", R"({"objects": [{"type": "group", "children": [{"type": "include", "file": "b.json"}]}]})");
    const Outcome r2 = expectRefused(a, "/objects/0/file");
    EXPECT_NE(r2.err.find("includes itself"), std::string::npos) << r2.err;
    recordBadInputs();
}

TEST(BadInput, BadTextures) {
    // Texture images: a 0x0 PNG, a PNG whose header is bogus, a truncated PNG, an empty file.
    // Whether the renderer reads map_Kd depends on the build; it must never crash on them, and
    // when it reports an error, the message names the texture.
    TempDir d;
    const std::string png0 = std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\0\0\0\0\0\x08\x02\0\0\0\0\0\0\0", 33);
    const std::string bogus = std::string("\x89PNG\r\n\x1a\n", 8) + "this is not a chunk";
    for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
             {"zero.png", png0}, {"bogus.png", bogus}, {"cut.png", png0.substr(0, 20)}, {"empty.png", ""}}) {
        SCOPED_TRACE(name);
        d.write("m_" + name + ".mtl", "newmtl t\nKd 1 1 1\nmap_Kd " + name + "\n");
        d.write(name, bytes);
        const std::string obj = d.write("m_" + name + ".obj", "mtllib m_" + name + ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                                                "vt 0 0\nvt 1 0\nvt 0 1\nusemtl t\nf 1/1 2/2 3/3\n");
        TempDir out;
        ++gBadInputs;
        const Outcome r = runPrism({"render", obj, "-o", out.path() + "/out.png", "--width", "16", "--height", "16"});
        EXPECT_FALSE(r.timedOut);
        EXPECT_LT(r.status, 128) << r.err;
        EXPECT_FALSE(hasSanitizerReport(r.err)) << r.err;
        if (r.status != 0) {
            EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
            EXPECT_TRUE(folderContents(out.path()).empty());
        }
    }
    recordBadInputs();
}

TEST(BadInput, BadCommandLines) {
    // Usage errors are status 2 and write nothing.
    TempDir out;
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
             {"render", "--width", "0"}, {"render", "--width", "abc"}, {"render", "--threads", "-1"},
             {"render", "--frobnicate"}, {"render", "--eye", "1,2"}, {"render", "--samples", "1000"}}) {
        std::vector<std::string> a = args;
        a.insert(a.end(), {"-o", out.path() + "/out.png"});
        ++gBadInputs;
        const Outcome r = runPrism(a);
        EXPECT_EQ(r.status, 2) << a[1] << "\n" << r.err;
        EXPECT_FALSE(hasSanitizerReport(r.err));
    }
    EXPECT_TRUE(folderContents(out.path()).empty());
    recordBadInputs();
}

}  // namespace
}  // namespace prism::test
