// Hostile input, class by class (docs/RELIABILITY.md, "Classes of failure"): every reader and
// every reference a file can make, tried with special files (FIFOs, devices, folders), with paths
// outside the model's folder, with values that do not fit, with input that was once accepted
// silently; and `prism diff` on PFM and odd PPM files, GLB files cut short, `make bench`'s outputs.
// Each run is a fresh `prism` process with a timeout, so a hang is a failure, not a stuck suite.
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "prism/image/image_io.h"
#include "reliability/cli.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

/// A run that must end quickly: a FIFO that blocked or a device read without end times out here.
constexpr double kQuick = 20;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// ---- valid files each case builds on -----------------------------------------------------------

const char* kObj =
    "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n";
const char* kMtl = "newmtl a\nKd 1 1 1\nmap_Kd t.png\n";
const char* kPlainObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
const char* kPly = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
const char* kStl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
                   "endfacet\nendsolid t\n";

/// A textured triangle: an external buffer `buffer` and an external image `image`.
std::string gltfJson(const std::string& buffer = "b.bin", const std::string& image = "t.png") {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"material":0}]}],)"
           R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
           R"("textures":[{"source":0}],"images":[{"uri":")" + image + R"("}],)"
           R"("buffers":[{"uri":")" + buffer + R"(","byteLength":60}],)"
           R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
           R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}]})";
}
std::string gltfBuffer() { return floatBytes({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1}); }

/// A GLB holding `json` and `bin`.
std::string glb(const std::string& json, const std::string& bin) {
    auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
    std::string j = json;
    while (j.size() % 4) j += ' ';
    std::string b = bin;
    while (b.size() % 4) b += '\0';
    const std::uint32_t total = std::uint32_t(12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size()));
    std::string out = "glTF" + u32(2) + u32(total) + u32(std::uint32_t(j.size())) + "JSON" + j;
    if (!b.empty()) out += u32(std::uint32_t(b.size())) + std::string("BIN\0", 4) + b;
    return out;
}
std::string glbTriangle() {
    std::string json = gltfJson();
    json.replace(json.find(R"("uri":"b.bin",)"), std::string(R"("uri":"b.bin",)").size(), "");
    json.replace(json.find(R"("materials")"), json.find(R"("buffers")") - json.find(R"("materials")"), "");
    json.replace(json.find(R"(,"material":0)"), std::string(R"(,"material":0)").size(), "");
    return glb(json, gltfBuffer());
}

std::string pngBytes() {
    TempDir t;
    writeImage(t.path() + "/t.png", Image8{2, 2, {packRgba8(255, 0, 0), packRgba8(0, 255, 0), packRgba8(0, 0, 255),
                                                  packRgba8(255, 255, 255)}});
    return readBytes(t.path() + "/t.png");
}

/// Writes every file a case may need, so each case only replaces the one it tries.
void writeValidFiles(const TempDir& d) {
    d.write("m.obj", kObj);
    d.write("m.mtl", kMtl);
    d.write("p.obj", kPlainObj);
    d.write("t.png", pngBytes());
    d.write("a.png", pngBytes());
    d.write("b.png", pngBytes());
    d.write("m.ply", kPly);
    d.write("m.stl", kStl);
    d.write("m.gltf", gltfJson());
    d.write("b.bin", gltfBuffer());
    d.write("m.glb", glbTriangle());
    d.write("i.json", R"({"objects":[{"type":"cube"}]})");
    d.write("s.json", R"({"objects":[{"type":"include","file":"i.json"}]})");
    d.write("sm.json", R"({"objects":[{"type":"mesh","file":"p.obj"}]})");
    d.write("st.json", R"({"materials":{"t":{"texture":{"file":"t.png"}}},"objects":[{"type":"sphere","material":"t"}]})");
}

// ---- class 1: special files, for every reader ----------------------------------------------------

/// One way a file reaches a reader: the file that is replaced by a special one, and the command.
struct Reader {
    const char* name;
    const char* file;  ///< replaced by the special file
    std::function<std::vector<std::string>(const std::string& dir)> args;
    bool folderIsWarning = false;  ///< a folder here is a warning (the render goes on), not an error
};

std::vector<std::string> render(const std::string& dir, const std::string& input, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"render", dir + "/" + input, "-o", dir + "/out.png", "--width", "16", "--height", "12",
                               "--allow-outside-paths"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

const std::vector<Reader>& readers() {
    static const std::vector<Reader> r = {
        {"render OBJ", "m.obj", [](const std::string& d) { return render(d, "m.obj"); }},
        {"render PLY", "m.ply", [](const std::string& d) { return render(d, "m.ply"); }},
        {"render STL", "m.stl", [](const std::string& d) { return render(d, "m.stl"); }},
        {"render glTF", "m.gltf", [](const std::string& d) { return render(d, "m.gltf"); }},
        {"render GLB", "m.glb", [](const std::string& d) { return render(d, "m.glb"); }},
        {"render scene", "s.json", [](const std::string& d) { return render(d, "s.json"); }},
        {"OBJ mtllib", "m.mtl", [](const std::string& d) { return render(d, "m.obj"); }, true},
        {"MTL map_Kd", "t.png", [](const std::string& d) { return render(d, "m.obj"); }},
        {"glTF buffer", "b.bin", [](const std::string& d) { return render(d, "m.gltf"); }},
        {"glTF image", "t.png", [](const std::string& d) { return render(d, "m.gltf"); }},
        {"scene include", "i.json", [](const std::string& d) { return render(d, "s.json"); }},
        {"scene mesh", "p.obj", [](const std::string& d) { return render(d, "sm.json"); }},
        {"scene texture", "t.png", [](const std::string& d) { return render(d, "st.json"); }},
        {"--texture", "t.png", [](const std::string& d) { return render(d, "p.obj", {"--texture", d + "/t.png"}); }},
        {"info mesh", "m.obj", [](const std::string& d) { return std::vector<std::string>{"info", d + "/m.obj"}; }},
        {"info scene", "s.json", [](const std::string& d) { return std::vector<std::string>{"info", d + "/s.json"}; }},
        {"info mtllib", "m.mtl",
         [](const std::string& d) { return std::vector<std::string>{"info", d + "/m.obj", "--allow-outside-paths"}; }, true},
        {"explain normals --mesh", "p.obj",
         [](const std::string& d) { return std::vector<std::string>{"explain", "normals", "--mesh", d + "/p.obj", "--vertex", "0"}; }},
        {"diff A", "a.png", [](const std::string& d) { return std::vector<std::string>{"diff", d + "/a.png", d + "/b.png"}; }},
        {"diff B", "b.png", [](const std::string& d) { return std::vector<std::string>{"diff", d + "/a.png", d + "/b.png"}; }},
    };
    return r;
}

struct Special {
    const char* name;
    std::function<void(const std::string& path)> make;
    const char* message;  ///< what the error must say
};

const std::vector<Special>& specials() {
    static const std::vector<Special> s = {
        {"FIFO", [](const std::string& p) { ASSERT_EQ(::mkfifo(p.c_str(), 0644), 0); }, "not a regular file (a FIFO)"},
        {"/dev/zero", [](const std::string& p) { fs::create_symlink("/dev/zero", p); }, "not a regular file (a character device)"},
        {"/dev/urandom", [](const std::string& p) { fs::create_symlink("/dev/urandom", p); }, "not a regular file (a character device)"},
        {"folder", [](const std::string& p) { fs::create_directory(p); }, "is a folder"},
    };
    return s;
}

TEST(SpecialFiles, EveryReaderRefusesFifosDevicesAndFoldersWithoutBlocking) {
    int cases = 0;
    for (const Reader& reader : readers())
        for (const Special& special : specials()) {
            TempDir d;
            writeValidFiles(d);
            fs::remove(d.path() + "/" + reader.file);
            special.make(d.path() + "/" + reader.file);
            const Outcome r = runPrism(reader.args(d.path()), kQuick);
            ++cases;
            const std::string what = std::string(reader.name) + " with " + special.name + " as " + reader.file +
                                     "\nstatus " + std::to_string(r.status) + "\nstderr: " + r.err;
            ASSERT_FALSE(r.timedOut) << what;
            EXPECT_FALSE(hasSanitizerReport(r.err)) << what;
            if (reader.folderIsWarning && std::string(special.name) == "folder") {
                EXPECT_EQ(r.status, 0) << what;
                EXPECT_TRUE(has(r.err + r.out, "is a folder, not an MTL file")) << what;
                continue;
            }
            EXPECT_GE(r.status, 1) << what;
            EXPECT_LT(r.status, 128) << what;
            EXPECT_TRUE(has(r.err, special.message)) << "expected '" << special.message << "'\n" << what;
            EXPECT_TRUE(has(r.err, reader.file)) << "the message should name the file\n" << what;
            EXPECT_FALSE(fs::exists(d.path() + "/out.png")) << what;
        }
    ::testing::Test::RecordProperty("cases", cases);
    std::printf("special files: %d cases (%zu readers x %zu kinds)\n", cases, readers().size(), specials().size());
}

TEST(SpecialFiles, TheValidFilesOfEveryReaderCaseWork) {
    // The control: with no special file, each command succeeds (so the refusals above are the
    // special file's doing).
    for (const Reader& reader : readers()) {
        TempDir d;
        writeValidFiles(d);
        const Outcome r = runPrism(reader.args(d.path()), kQuick);
        EXPECT_EQ(r.status, 0) << reader.name << "\n" << r.err;
    }
}

// ---- class 6: paths outside the model's folder ------------------------------------------------------

/// One reference a file makes, written three ways out of its folder.
struct Reference {
    const char* name;
    /// Writes the referencing files into `model` (a folder), naming `target` for the reference;
    /// returns the file to render.
    std::function<std::string(const TempDir& model, const std::string& target)> write;
    const char* targetName;  ///< the valid file the reference points to (written outside)
    bool scene;              ///< a scene file's own reference (its "allow_outside_paths" lifts the rule)
};

const std::vector<Reference>& references() {
    static const std::vector<Reference> r = {
        {"OBJ mtllib",
         [](const TempDir& m, const std::string& t) {
             m.write("x.obj", "mtllib " + t + "\n" + kPlainObj);
             return m.path() + "/x.obj";
         },
         "m.mtl", false},
        {"MTL map_Kd",
         [](const TempDir& m, const std::string& t) {
             m.write("x.mtl", "newmtl a\nKd 1 1 1\nmap_Kd " + t + "\n");
             m.write("x.obj", std::string("mtllib x.mtl\n") + "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n");
             return m.path() + "/x.obj";
         },
         "t.png", false},
        {"glTF buffer",
         [](const TempDir& m, const std::string& t) {
             m.write("t.png", pngBytes());
             m.write("x.gltf", gltfJson(t, "t.png"));
             return m.path() + "/x.gltf";
         },
         "b.bin", false},
        {"glTF image",
         [](const TempDir& m, const std::string& t) {
             m.write("b.bin", gltfBuffer());
             m.write("x.gltf", gltfJson("b.bin", t));
             return m.path() + "/x.gltf";
         },
         "t.png", false},
        {"scene mesh",
         [](const TempDir& m, const std::string& t) {
             m.write("x.json", R"({"objects":[{"type":"mesh","file":")" + t + R"("}]})");
             return m.path() + "/x.json";
         },
         "p.obj", true},
        {"scene texture",
         [](const TempDir& m, const std::string& t) {
             m.write("x.json", R"({"materials":{"t":{"texture":{"file":")" + t +
                                   R"("}}},"objects":[{"type":"sphere","material":"t"}]})");
             return m.path() + "/x.json";
         },
         "t.png", true},
        {"scene include",
         [](const TempDir& m, const std::string& t) {
             m.write("x.json", R"({"objects":[{"type":"include","file":")" + t + R"("}]})");
             return m.path() + "/x.json";
         },
         "i.json", true},
    };
    return r;
}

TEST(OutsidePaths, EveryReferenceStaysInItsFolderUnlessAllowed) {
    int cases = 0;
    for (const Reference& ref : references())
        for (const char* how : {"absolute", "dotdot", "symlink"}) {
            TempDir outside, model;
            writeValidFiles(outside);
            const std::string real = outside.path() + "/" + ref.targetName;
            std::string target;
            if (std::string(how) == "absolute") target = real;
            else if (std::string(how) == "dotdot") target = "../" + fs::path(outside.path()).filename().string() + "/" + ref.targetName;
            else {
                target = std::string("link") + fs::path(ref.targetName).extension().string();
                fs::create_symlink(real, model.path() + "/" + target);
            }
            const std::string input = ref.write(model, target);
            const std::string what = std::string(ref.name) + " " + how + " (" + target + ")";
            // Refused by default, naming the reference, without opening the file.
            Outcome r = runPrism({"render", input, "-o", model.path() + "/out.png", "--width", "16", "--height", "12"}, kQuick);
            ++cases;
            EXPECT_EQ(r.status, 1) << what << "\n" << r.err;
            EXPECT_TRUE(has(r.err, "--allow-outside-paths")) << what << "\n" << r.err;
            EXPECT_TRUE(has(r.err, target)) << what << "\n" << r.err;
            EXPECT_FALSE(fs::exists(model.path() + "/out.png")) << what;
            // info judges it the same way.
            r = runPrism({"info", input}, kQuick);
            EXPECT_EQ(r.status, 1) << "info: " << what << "\n" << r.err;
            // --allow-outside-paths lifts it.
            r = runPrism({"render", input, "-o", model.path() + "/out.png", "--width", "16", "--height", "12",
                          "--allow-outside-paths"}, kQuick);
            EXPECT_EQ(r.status, 0) << "allowed: " << what << "\n" << r.err;
            EXPECT_TRUE(fs::exists(model.path() + "/out.png")) << what;
            if (ref.scene) {
                // So does the scene file's own option.
                std::string text = readBytes(input);
                text.insert(1, R"("allow_outside_paths": true, )");
                model.write("x.json", text);
                fs::remove(model.path() + "/out.png");
                r = runPrism({"render", input, "-o", model.path() + "/out.png", "--width", "16", "--height", "12"}, kQuick);
                EXPECT_EQ(r.status, 0) << "scene option: " << what << "\n" << r.err;
            }
        }
    ::testing::Test::RecordProperty("cases", cases);
    std::printf("outside paths: %d cases\n", cases);
}

TEST(OutsidePaths, ReferencesInsideTheFolderStillWork) {
    TempDir d;
    writeValidFiles(d);
    fs::create_directory(d.path() + "/sub");
    d.write("sub/q.obj", kPlainObj);
    d.write("n.json", R"({"objects":[{"type":"mesh","file":"sub/../sub/./q.obj"},{"type":"include","file":"./i.json"}]})");
    const Outcome r = runPrism({"render", d.path() + "/n.json", "-o", d.path() + "/out.png", "--width", "16", "--height", "12"}, kQuick);
    EXPECT_EQ(r.status, 0) << r.err;
}

// ---- class 4: values that do not fit, errors with their place and real cause --------------------

/// Renders scene `json` (written as x.json) and returns the run.
Outcome renderScene(const TempDir& d, const std::string& json, std::vector<std::string> extra = {}) {
    const std::string f = d.write("x.json", json);
    std::vector<std::string> a{"render", f, "-o", d.path() + "/out.png", "--width", "16", "--height", "12"};
    a.insert(a.end(), extra.begin(), extra.end());
    return runPrism(a, kQuick);
}

struct BadScene {
    const char* json;
    const char* place;  ///< the JSON path the message must name
    const char* cause;  ///< and the cause
};

const std::vector<BadScene>& badScenes() {
    static const std::vector<BadScene> b = {
        {R"({"lights":[{"type":"point","position":[0,0,0],"color":[1e39,1,1]}]})", "/lights/0/color/0", "does not fit a float"},
        {R"({"lights":[{"type":"directional","direction":[0,-1e39,0]}]})", "/lights/0/direction/1", "does not fit a float"},
        {R"({"materials":{"m":{"diffuse":[0.5,-1e39,0]}},"objects":[]})", "/materials/m/diffuse/1", "does not fit a float"},
        {R"({"camera":{"eye":[0,0,1e39]}})", "/camera/eye/2", "does not fit a float"},
        {R"({"objects":[{"type":"cube","transform":{"translate":[3.5e38,0,0]}}]})", "/objects/0/transform/translate/0", "does not fit a float"},
        {R"({"objects":[{"type":"sphere","radius":1e39}]})", "/objects/0/radius", "does not fit a float"},
        {R"({"objects":[{"type":"sphere","transform":{"scale":0}}]})", "/objects/0/transform", "singular"},
        {R"({"objects":[{"type":"mesh","file":"p.obj","transform":{"scale":[1,0,1]}}]})", "/objects/0/transform", "singular"},
        {R"({"objects":[{"type":"cube","transform":{"matrix":[1,0,0,0, 2,0,0,0, 0,0,1,0, 0,0,0,1]}}]})", "/objects/0/transform", "singular"},
        {R"({"objects":[{"type":"group","transform":{"scale":0},"children":[{"type":"torus"}]}]})", "/objects/0/children/0", "singular"},
        {R"({"lights":[{"type":"a\u0000c"}]})", "/lights/0/type", "'a\\x00c' is not a light type"},
        {R"({"materials":{"m\u0000n":{"diffuse":[2e39,0,0]}}})", "/materials/m\\x00n/diffuse/0", "does not fit a float"},
        {R"({"objects":[{"type":"group","transform":{"translate":[3e38,0,0]},"children":[{"type":"cube","transform":{"translate":[3e38,0,0]}}]}]})",
         "/objects/0/children/0/transform", "overflow a float"},
        {R"({"camera":{"near":5,"far":1}})", "/camera", "the near plane (5) must be closer than the far plane (1)"},
        // class 5: duplicate keys, at any depth and in included files
        {R"({"render":{"width":64,"width":32}})", "/render", "the key 'width' appears twice"},
        {R"({"objects":[{"type":"cube"},{"type":"cube","type":"sphere"}]})", "/objects/1", "the key 'type' appears twice"},
        {R"({"camera":{},"camera":{}})", "x.json: /: the key 'camera' appears twice", "appears twice"},
        {R"({"objects":[{"type":"include","file":"dup.json"}]})", "dup.json: /objects/0/transform", "the key 'scale' appears twice"},
        {R"({"materials":{"a":{"texture":{"procedural":"checker","size":8,"size":16}}}})", "/materials/a/texture", "the key 'size' appears twice"},
        // class 6 in a scene, for the same judgement by info
        {R"({"objects":[{"type":"mesh","file":"../p.obj"}]})", "/objects/0/file", "leads outside the folder"},
    };
    return b;
}

TEST(Values, EveryBadValueIsRefusedWithItsFileAndPlaceByRenderAndInfo) {
    int cases = 0;
    for (const BadScene& b : badScenes()) {
        TempDir d;
        writeValidFiles(d);
        d.write("dup.json", R"({"objects":[{"type":"cube","transform":{"scale":2,"scale":3}}]})");
        Outcome r = renderScene(d, b.json);
        ++cases;
        EXPECT_EQ(r.status, 1) << b.json << "\n" << r.err;
        EXPECT_TRUE(has(r.err, b.place)) << b.json << "\nexpected the place " << b.place << "\n" << r.err;
        EXPECT_TRUE(has(r.err, b.cause)) << b.json << "\nexpected the cause " << b.cause << "\n" << r.err;
        EXPECT_FALSE(fs::exists(d.path() + "/out.png"));
        // class 5: info judges the same input the same way.
        r = runPrism({"info", d.path() + "/x.json"}, kQuick);
        ++cases;
        EXPECT_EQ(r.status, 1) << "info " << b.json << "\n" << r.out << r.err;
        EXPECT_TRUE(has(r.err, b.place)) << "info " << b.json << "\n" << r.err;
    }
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(Values, GltfNodeWithAScaleOfZeroNamesThePrimitive) {
    TempDir d;
    writeValidFiles(d);
    std::string json = gltfJson();
    json.replace(json.find(R"({"mesh":0})"), 10, R"({"mesh":0,"scale":[1,0,1]})");
    const Outcome r = runPrism({"render", d.write("z.gltf", json), "-o", d.path() + "/o.png"}, kQuick);
    EXPECT_EQ(r.status, 1);
    EXPECT_TRUE(has(r.err, "z.gltf: meshes[0].primitives[0]: the world transform")) << r.err;
}

/// A triangle of extent `e`, placed at `e` from the origin.
std::string triangleAt(double e) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "v %g %g 0\nv %g %g 0\nv %g %g 0\nf 1 2 3\n", e, e, 2 * e, e, e, 2 * e);
    return buf;
}

TEST(Values, FitFramesAModelOfAnySize) {
    int cases = 0;
    for (double e : {1e-30, 1e-20, 1e-8, 1e8, 1e20, 1e30}) {
        TempDir d;
        const std::string f = d.write("t.obj", triangleAt(e));
        const Outcome r = runPrism({"render", f, "--fit", "-o", d.path() + "/o.png", "--width", "32", "--height", "24",
                                    "--cull", "none", "--background", "0,0,0"}, kQuick);
        ++cases;
        ASSERT_EQ(r.status, 0) << e << "\n" << r.err;
        const Image8 img = readImage(d.path() + "/o.png");
        std::size_t lit = 0;
        for (Rgba8 p : img.pixels) lit += (channel(p, 0) | channel(p, 1) | channel(p, 2)) != 0;
        EXPECT_GT(lit, 20u) << "extent " << e << ": the fitted triangle should fill part of the picture";
    }
    ::testing::Test::RecordProperty("cases", cases);
}

// ---- class 5: input that was accepted silently ---------------------------------------------------

std::string plyWithFace(int corners, bool binary) {
    std::string h = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                    " 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                    "element face 2\nproperty list uchar int vertex_indices\nend_header\n";
    if (!binary) {
        h += "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" + std::to_string(corners);
        for (int k = 0; k < corners; ++k) h += " " + std::to_string(k);
        return h + "\n";
    }
    h += floatBytes({0, 0, 0, 1, 0, 0, 0, 1, 0});
    auto face = [&](int n) {
        h += char(n);
        for (int k = 0; k < n; ++k) {
            const std::int32_t i = k;
            h.append(reinterpret_cast<const char*>(&i), 4);
        }
    };
    face(3);
    face(corners);
    return h;
}

TEST(SilentAcceptance, PlyFacesOfFewerThanThreeVerticesAreErrors) {
    int cases = 0;
    for (bool binary : {false, true})
        for (int corners : {0, 1, 2}) {
            TempDir d;
            const std::string f = d.write("f.ply", plyWithFace(corners, binary));
            for (const char* cmd : {"render", "info"}) {
                std::vector<std::string> a{cmd, f};
                if (std::string(cmd) == "render") a.insert(a.end(), {"-o", d.path() + "/o.png"});
                const Outcome r = runPrism(a, kQuick);
                ++cases;
                EXPECT_EQ(r.status, 1) << cmd << " " << corners << (binary ? " binary" : " ascii") << "\n" << r.err;
                EXPECT_TRUE(has(r.err, "face 1: a face needs at least 3 vertices, found " + std::to_string(corners)))
                    << cmd << "\n" << r.err;
                EXPECT_TRUE(has(r.err, binary ? "f.ply: byte " : "f.ply:")) << r.err;
            }
        }
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(SilentAcceptance, MaterialLibraryProblemsAreWarningsInRenderAsInInfo) {
    struct Case {
        const char* name;
        std::function<void(const TempDir&)> setup;
        const char* warning;
    };
    const std::vector<Case> cases = {
        {"missing mtllib", [](const TempDir& d) { fs::remove(d.path() + "/m.mtl"); }, "m.mtl not found"},
        {"mtllib is a folder", [](const TempDir& d) { fs::remove(d.path() + "/m.mtl"); fs::create_directory(d.path() + "/m.mtl"); },
         "is a folder, not an MTL file"},
        {"mtllib is not an MTL", [](const TempDir& d) { d.write("m.mtl", "this is no material library\n"); },
         "is not an MTL file (no newmtl line)"},
        {"mtllib is binary", [](const TempDir& d) { d.write("m.mtl", std::string("\x89PNG\0\0", 6)); }, "is not an MTL file (binary data)"},
        {"undefined usemtl", [](const TempDir& d) { d.write("m.mtl", "newmtl other\nKd 1 0 0\n"); }, "'a'"},
        {"missing map_Kd", [](const TempDir& d) { fs::remove(d.path() + "/t.png"); }, "t.png: texture file not found"},
    };
    for (const Case& c : cases) {
        TempDir d;
        writeValidFiles(d);
        c.setup(d);
        const Outcome r = runPrism({"render", d.path() + "/m.obj", "-o", d.path() + "/o.png", "--width", "16", "--height", "12"}, kQuick);
        EXPECT_EQ(r.status, 0) << c.name << "\n" << r.err;
        EXPECT_TRUE(has(r.err, c.warning)) << c.name << ": render should warn\n" << r.err;
        EXPECT_TRUE(has(r.err, "warning")) << c.name << "\n" << r.err;
        if (std::string(c.name) == "missing map_Kd") continue;  // a texture is not loaded by info
        const Outcome i = runPrism({"info", d.path() + "/m.obj"}, kQuick);
        EXPECT_EQ(i.status, 0) << c.name << "\n" << i.err;
        EXPECT_TRUE(has(i.out, c.warning)) << c.name << ": info should warn\n" << i.out;
        // --quiet silences them.
        const Outcome q = runPrism({"render", d.path() + "/m.obj", "-o", d.path() + "/o.png", "-q"}, kQuick);
        EXPECT_EQ(q.err, "") << c.name;
    }
    ::testing::Test::RecordProperty("cases", int(cases.size()) * 2);
}

// ---- class 7: texture memory, counted before decoding ----------------------------------------------

/// A w x h PNG of one colour (small on disk however large it is decoded).
std::string solidPng(int w, int h) {
    TempDir t;
    writeImage(t.path() + "/s.png", Image8{w, h, std::vector<Rgba8>(std::size_t(w) * std::size_t(h), packRgba8(90, 140, 200))});
    return readBytes(t.path() + "/s.png");
}

/// A PNG whose header announces w x h but whose pixel data is garbage: decoding it would fail,
/// so an error about its memory shows that the budget was checked first.
std::string pngHeaderOnly(int w, int h) {
    std::string png = solidPng(1, 1);
    auto be32 = [&](std::size_t at, std::uint32_t v) {
        for (int k = 0; k < 4; ++k) png[at + std::size_t(k)] = char((v >> (24 - 8 * k)) & 255);
    };
    be32(16, std::uint32_t(w));
    be32(20, std::uint32_t(h));
    return png;
}

/// Every way a texture reaches a render, with the image `png` in the role.
struct TextureWay {
    const char* name;
    std::function<std::vector<std::string>(const TempDir& d, const std::string& png)> setup;
};

const std::vector<TextureWay>& textureWays() {
    static const std::vector<TextureWay> w = {
        {"--texture", [](const TempDir& d, const std::string& png) {
             d.write("t.png", png);
             return std::vector<std::string>{d.path() + "/p.obj", "--texture", d.path() + "/t.png"};
         }},
        {"scene texture file", [](const TempDir& d, const std::string& png) {
             d.write("t.png", png);
             return std::vector<std::string>{d.path() + "/st.json"};
         }},
        {"OBJ map_Kd", [](const TempDir& d, const std::string& png) {
             d.write("t.png", png);
             return std::vector<std::string>{d.path() + "/m.obj"};
         }},
        {"OBJ map_Kd in a scene", [](const TempDir& d, const std::string& png) {
             d.write("t.png", png);
             d.write("so.json", R"({"objects":[{"type":"mesh","file":"m.obj"}]})");
             return std::vector<std::string>{d.path() + "/so.json"};
         }},
        {"glTF image file", [](const TempDir& d, const std::string& png) {
             d.write("t.png", png);
             return std::vector<std::string>{d.path() + "/m.gltf"};
         }},
        {"glTF data: URI", [](const TempDir& d, const std::string& png) {
             d.write("e.gltf", gltfJson("b.bin", "data:image/png;base64," + base64(png)));
             return std::vector<std::string>{d.path() + "/e.gltf"};
         }},
        {"glTF data: URI in a scene", [](const TempDir& d, const std::string& png) {
             d.write("e.gltf", gltfJson("b.bin", "data:image/png;base64," + base64(png)));
             d.write("se.json", R"({"objects":[{"type":"mesh","file":"e.gltf"}]})");
             return std::vector<std::string>{d.path() + "/se.json"};
         }},
    };
    return w;
}

TEST(TextureBudget, EveryTexturePathIsChargedBeforeDecoding) {
    int cases = 0;
    for (const TextureWay& way : textureWays()) {
        // A 256 x 256 texture costs textureBytes(256, 256) = 611,676 bytes.
        {
            TempDir d;
            writeValidFiles(d);
            std::vector<std::string> a{"render"};
            for (const auto& x : way.setup(d, solidPng(256, 256))) a.push_back(x);
            a.insert(a.end(), {"-o", d.path() + "/o.png", "--width", "16", "--height", "12"});
            std::vector<std::string> tight = a, roomy = a;
            tight.insert(tight.end(), {"--max-texture-bytes", "611667"});
            roomy.insert(roomy.end(), {"--max-texture-bytes", "611668"});
            Outcome r = runPrism(tight, kQuick);
            ++cases;
            EXPECT_EQ(r.status, 1) << way.name << "\n" << r.err;
            EXPECT_TRUE(has(r.err, "a 256 x 256 texture takes 611668 bytes")) << way.name << "\n" << r.err;
            EXPECT_TRUE(has(r.err, "over the texture memory limit of 611667 bytes")) << way.name << "\n" << r.err;
            r = runPrism(roomy, kQuick);
            ++cases;
            EXPECT_EQ(r.status, 0) << way.name << "\n" << r.err;
        }
        // The default limit refuses an 8000 x 8000 image from its header alone (its data is garbage).
        {
            TempDir d;
            writeValidFiles(d);
            std::vector<std::string> a{"render"};
            for (const auto& x : way.setup(d, pngHeaderOnly(8000, 8000))) a.push_back(x);
            a.insert(a.end(), {"-o", d.path() + "/o.png", "--width", "16", "--height", "12"});
            const Outcome r = runPrism(a, kQuick);
            ++cases;
            EXPECT_EQ(r.status, 1) << way.name << "\n" << r.err;
            EXPECT_TRUE(has(r.err, "a 8000 x 8000 texture takes")) << way.name << "\n" << r.err;
            EXPECT_TRUE(has(r.err, "--max-texture-bytes")) << way.name << "\n" << r.err;
        }
    }
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(TextureBudget, TexturesOfOneRenderShareOneBudget) {
    TempDir d;
    writeValidFiles(d);
    d.write("t1.png", solidPng(256, 256));
    d.write("t2.png", solidPng(256, 256));
    d.write("two.json", R"({"materials":{"a":{"texture":{"file":"t1.png"}},"b":{"texture":{"file":"t2.png"}}},)"
                        R"("objects":[{"type":"sphere","material":"a"},{"type":"cube","material":"b"}]})");
    const std::vector<std::string> base{"render", d.path() + "/two.json", "-o", d.path() + "/o.png", "--width", "16", "--height", "12"};
    auto with = [&](const char* n) {
        auto a = base;
        a.insert(a.end(), {"--max-texture-bytes", n});
        return runPrism(a, kQuick);
    };
    Outcome r = with("1223335");  // one byte short of two
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(has(r.err, "t2.png: a 256 x 256 texture takes 611668 bytes (decoded, with its mipmaps); with the 611668 bytes"))
        << r.err;
    EXPECT_EQ(with("1223336").status, 0);
    // A procedural pattern counts too, and so does --texture on top of a scene's textures.
    r = renderScene(d, R"({"materials":{"a":{"texture":{"procedural":"checker","size":4096}}},"objects":[{"type":"sphere","material":"a"}]})",
                    {"--max-texture-bytes", "100000000"});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_TRUE(has(r.err, "procedural texture 'checker': a 4096 x 4096 texture")) << r.err;
    auto a = base;
    a.insert(a.end(), {"--max-texture-bytes", "1223336", "--texture", d.path() + "/t1.png"});
    r = runPrism(a, kQuick);
    EXPECT_EQ(r.status, 1) << "the scene's two textures and --texture's: " << r.err;
}

// ---- class 8: prism diff's inputs, GLB files cut short ---------------------------------------------

TEST(DiffInputs, PfmFilesOfPrismItselfCompareValueByValue) {
    TempDir d;
    int cases = 0;
    for (const char* flag : {"--depth-out", "--distance-out", "--normal-out", "--uv-out", "--id-out"}) {
        const std::string a = d.path() + "/a.pfm", b = d.path() + "/b.pfm";
        ASSERT_EQ(runPrism({"render", "-o", d.path() + "/a.png", flag, a, "--width", "24", "--height", "16"}, kQuick).status, 0);
        ASSERT_EQ(runPrism({"render", "-o", d.path() + "/b.png", flag, b, "--width", "24", "--height", "16", "--eye", "0,3,9"},
                           kQuick).status, 0);
        Outcome r = runPrism({"diff", a, a}, kQuick);
        ++cases;
        EXPECT_EQ(r.status, 0) << flag << "\n" << r.err;
        EXPECT_TRUE(has(r.out, "psnr=inf max_diff=0 differing_pixels=0 pixels=384")) << flag << "\n" << r.out;
        r = runPrism({"diff", a, b, "--out", d.path() + "/where.png"}, kQuick);
        ++cases;
        EXPECT_EQ(r.status, 1) << flag << "\n" << r.err << r.out;
        EXPECT_TRUE(has(r.out, "over the threshold")) << flag << "\n" << r.out;
        EXPECT_EQ(readImage(d.path() + "/where.png").width, 24) << flag;
    }
    // A PFM against a PNG, a big-endian PFM, a truncated one.
    const std::string pfm = d.path() + "/a.pfm";
    Outcome r = runPrism({"diff", pfm, d.path() + "/a.png"}, kQuick);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(has(r.err, "is a PFM file and")) << r.err;
    d.write("big.pfm", "Pf\n2 1\n1.0\n" + floatBytes({1, 2}));
    r = runPrism({"diff", d.path() + "/big.pfm", d.path() + "/big.pfm"}, kQuick);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(has(r.err, "big-endian")) << r.err;
    d.write("short.pfm", "Pf\n2 2\n-1.0\n" + floatBytes({1, 2}));
    r = runPrism({"diff", d.path() + "/short.pfm", d.path() + "/short.pfm"}, kQuick);
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(has(r.err, "short.pfm: PFM data is 8 bytes, expected 16")) << r.err;
    cases += 3;
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(DiffInputs, BadPpmMaxvalAndFoldersAreClearErrors) {
    TempDir d;
    int cases = 0;
    for (const char* ppm : {"P6\n2 2\n0\n", "P5\n2 2\n0\n", "P6\n2 2\n70000\n", "P6\n# c\n2 2\n# c\n0\n"}) {
        const std::string f = d.write("z.ppm", std::string(ppm) + std::string(12, '\x40'));
        const Outcome r = runPrism({"diff", f, f}, kQuick);
        ++cases;
        EXPECT_EQ(r.status, 2) << ppm;
        EXPECT_TRUE(has(r.err, "z.ppm: a PPM/PGM maxval of")) << r.err;
    }
    fs::create_directory(d.path() + "/dir.png");
    const Outcome r = runPrism({"diff", d.path() + "/dir.png", d.path() + "/dir.png"}, kQuick);
    ++cases;
    EXPECT_EQ(r.status, 2);
    EXPECT_TRUE(has(r.err, "dir.png: is a folder, not a file")) << r.err;
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(DiffInputs, TruncatedGlbNamesTheOffset) {
    TempDir d;
    const std::string whole = glbTriangle();
    ASSERT_EQ(runPrism({"render", d.write("ok.glb", whole), "-o", d.path() + "/o.png", "--width", "8", "--height", "8"},
                       kQuick).status, 0);
    int cases = 0;
    for (std::size_t cut : {std::size_t(3), std::size_t(11), std::size_t(12), std::size_t(16), std::size_t(19),
                            std::size_t(20), std::size_t(60), whole.size() - 70, whole.size() - 1}) {
        // As cut, and with the header's length patched to the cut size (so the chunks are what is short).
        for (bool patched : {false, true}) {
            std::string bytes = whole.substr(0, cut);
            if (patched && cut < 12) continue;
            if (patched) {
                const auto n = std::uint32_t(cut);
                bytes.replace(8, 4, reinterpret_cast<const char*>(&n), 4);
            }
            const std::string f = d.write("cut.glb", bytes);
            const Outcome r = runPrism({"render", f, "-o", d.path() + "/o2.png", "--width", "8", "--height", "8"}, kQuick);
            ++cases;
            EXPECT_EQ(r.status, 1) << cut;
            EXPECT_TRUE(has(r.err, "cut.glb: byte ")) << cut << (patched ? " patched" : "") << ": " << r.err;
        }
    }
    ::testing::Test::RecordProperty("cases", cases);
}

// ---- class 3: a signal during the write -------------------------------------------------------------

/// Starts `prism render` writing a large PPM into `dir` and sends `sig` the moment its
/// temporary file appears (inotify), so the signal lands while the file is being written.
/// Returns the wait status, or -1 if the render finished before the signal could be sent.
int signalDuringWrite(const std::string& dir, int sig) {
    const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (in < 0 || ::inotify_add_watch(in, dir.c_str(), IN_CREATE) < 0) return -2;
    const std::string scene = dir + "/empty.json";
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        std::vector<std::string> args{PRISM_CLI_PATH, "render", scene, "-o", dir + "/out.ppm", "--width", "4096",
                                      "--height", "4096", "--threads", "2"};
        std::vector<char*> argv;
        for (auto& a : args) argv.push_back(a.data());
        argv.push_back(nullptr);
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    bool sent = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    int status = 0;
    while (!sent && std::chrono::steady_clock::now() < deadline) {
        pollfd p{in, POLLIN, 0};
        if (::poll(&p, 1, 10) > 0) {
            alignas(inotify_event) char buf[4096];
            const ssize_t n = ::read(in, buf, sizeof buf);
            for (ssize_t at = 0; at < n;) {
                const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
                if (e->len && std::string(e->name).rfind(".out.ppm.tmp.", 0) == 0) {
                    ::kill(pid, sig);
                    sent = true;
                    break;
                }
                at += ssize_t(sizeof(inotify_event) + e->len);
            }
        }
        if (!sent && ::waitpid(pid, &status, WNOHANG) == pid) {
            ::close(in);
            return -1;
        }
    }
    if (!sent) ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    ::close(in);
    return sent ? status : -3;
}

TEST(Interrupted, SigintAndSigtermDuringTheWriteLeaveNoTemporaryFile) {
    int cases = 0;
    for (int sig : {SIGINT, SIGTERM}) {
        TempDir d;
        d.write("empty.json", R"({"objects":[]})");
        const std::string old = d.write("out.ppm", "the previous image\n");
        int status = -1;
        for (int attempt = 0; attempt < 3 && status == -1; ++attempt) status = signalDuringWrite(d.path(), sig);
        ASSERT_GE(status, 0) << "the render never created its temporary file, or ended before the signal (" << status << ")";
        ++cases;
        EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig)
            << "the process should end as the signal ends it (shell status " << 128 + sig << "), got status " << status;
        for (const auto& [name, bytes] : folderContents(d.path()))
            EXPECT_EQ(name.find(".tmp."), std::string::npos) << "left behind: " << name;
        // Either the old file (the signal came during the write) or the whole new image (on a loaded
        // machine it may come just after the rename): never a part of one.
        const std::string now = readBytes(old);
        if (now != "the previous image\n") {
            EXPECT_EQ(readImage(old).width, 4096) << "a partial image was left";
        }
    }
    ::testing::Test::RecordProperty("cases", cases);
}

// ---- class 9: make bench writes into the build folder -------------------------------------------

TEST(BenchOutputs, MakeBenchWritesItsPlotsIntoTheBuildFolder) {
    // `make -n` prints the commands without running them.
    TempDir d;
    const std::string log = d.path() + "/make.txt";
    const std::string cmd = std::string("make -n -C ") + PRISM_SOURCE_DIR + " bench BUILD=" + d.path() + "/b > " + log + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readBytes(log);
    const std::string plan = readBytes(log);
    EXPECT_TRUE(has(plan, "bench/plot.py " + d.path() + "/b/bench/scenes.csv " + d.path() + "/b/bench")) << plan;
    EXPECT_FALSE(has(plan, " docs")) << plan;
    const std::string withDocs = std::string("make -n -C ") + PRISM_SOURCE_DIR + " bench-docs BUILD=" + d.path() + "/b > " + log + " 2>&1";
    ASSERT_EQ(std::system(withDocs.c_str()), 0) << readBytes(log);
    EXPECT_TRUE(has(readBytes(log), "cp " + d.path() + "/b/bench/perf-triangles.png " + d.path() + "/b/bench/perf-pixels.png docs/"))
        << readBytes(log);
}

}  // namespace
}  // namespace prism::test
