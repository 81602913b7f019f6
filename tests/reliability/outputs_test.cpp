// The outputs of a render, against hostile names and failing disks (docs/RELIABILITY.md, classes 2
// and 3): no output replaces a file the render reads, whatever name reaches it (the same path, a
// hard link, a symbolic link, a numbered frame); the outputs of one render are all written or
// none; a numbered series that stops says which frames are on disk. And class 4's models far from
// the origin, framed without --fit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "prism/image/image_io.h"
#include "reliability/cli.h"
#include "support/geometry_files.h"

namespace prism::test::outputs {
namespace {

namespace fs = std::filesystem;

constexpr double kQuick = 20;

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::string pngBytes() {
    TempDir t;
    writeImage(t.path() + "/t.png", Image8{2, 2, {packRgba8(255, 0, 0), packRgba8(0, 255, 0), packRgba8(0, 0, 255),
                                                  packRgba8(255, 255, 255)}});
    return readBytes(t.path() + "/t.png");
}

/// A textured triangle: an external buffer and the image t.png.
std::string gltfJson() {
    return R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
           R"("meshes":[{"primitives":[{"attributes":{"POSITION":0,"TEXCOORD_0":1},"material":0}]}],)"
           R"("materials":[{"pbrMetallicRoughness":{"baseColorTexture":{"index":0}}}],)"
           R"("textures":[{"source":0}],"images":[{"uri":"t.png"}],)"
           R"("buffers":[{"uri":"b.bin","byteLength":60}],)"
           R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":24}],)"
           R"("accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},)"
           R"({"bufferView":1,"componentType":5126,"count":3,"type":"VEC2"}]})";
}

void writeModels(const TempDir& d) {
    d.write("t.png", pngBytes());
    d.write("m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl a\nf 1/1 2/2 3/3\n");
    d.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd t.png\n");
    d.write("p.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    d.write("m.gltf", gltfJson());
    d.write("b.bin", floatBytes({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1}));
    d.write("st.json", R"({"materials":{"t":{"texture":{"file":"t.png"}}},"objects":[{"type":"sphere","material":"t"}]})");
    d.write("sm.json", R"({"objects":[{"type":"mesh","file":"m.obj"}]})");
}

/// How a render reads t.png.
struct Reading {
    const char* name;
    std::function<std::vector<std::string>(const std::string& dir)> args;
};

std::vector<std::string> renderArgs(const std::string& dir, const std::string& input, std::vector<std::string> extra = {}) {
    std::vector<std::string> a{"render", dir + "/" + input, "--width", "16", "--height", "12"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

const std::vector<Reading>& readings() {
    static const std::vector<Reading> r = {
        {"OBJ's map_Kd", [](const std::string& d) { return renderArgs(d, "m.obj"); }},
        {"glTF image", [](const std::string& d) { return renderArgs(d, "m.gltf"); }},
        {"scene texture", [](const std::string& d) { return renderArgs(d, "st.json"); }},
        {"scene mesh's map_Kd", [](const std::string& d) { return renderArgs(d, "sm.json"); }},
        {"--texture", [](const std::string& d) { return renderArgs(d, "p.obj", {"--texture", d + "/t.png"}); }},
    };
    return r;
}

/// The output flags that take a .png, and what each needs beside it.
const std::vector<std::vector<std::string>>& pngOutputs() {
    static const std::vector<std::vector<std::string>> o = {
        {"-o"}, {"--depth-out"}, {"--distance-out"}, {"--normal-out"}, {"--uv-out"}, {"--id-out"},
        {"--overdraw-out"}, {"--clip-out"}, {"--clipped-out"},
    };
    return o;
}

// ---- class 2: an output is never a file the render reads ---------------------------------------

TEST(OutputIsInput, NoOutputReplacesATextureWhateverItsName) {
    int cases = 0;
    for (const Reading& reading : readings())
        for (const auto& flag : pngOutputs())
            for (const char* spelling : {"same", "hard link", "symbolic link", "dot path"}) {
                TempDir d;
                writeModels(d);
                const std::string texture = d.path() + "/t.png";
                std::string target = texture;
                if (std::string(spelling) == "hard link") {
                    target = d.path() + "/hard.png";
                    fs::create_hard_link(texture, target);
                } else if (std::string(spelling) == "symbolic link") {
                    target = d.path() + "/soft.png";
                    fs::create_symlink(texture, target);
                } else if (std::string(spelling) == "dot path") {
                    target = d.path() + "/./t.png";
                }
                std::vector<std::string> a = reading.args(d.path());
                if (flag[0] != "-o") a.insert(a.end(), {"-o", d.path() + "/out.png"});
                a.insert(a.end(), {flag[0], target});
                const auto before = folderContents(d.path());
                const Outcome r = runPrism(a, kQuick);
                ++cases;
                SCOPED_TRACE(std::string(reading.name) + ", " + flag[0] + ", " + spelling);
                EXPECT_NE(r.status, 0) << r.err;
                EXPECT_TRUE(has(r.err, "a file this render reads")) << r.err;
                EXPECT_TRUE(has(r.err, flag[0] == "-o" ? "--output" : flag[0])) << r.err;
                EXPECT_FALSE(hasSanitizerReport(r.err)) << r.err;
                EXPECT_EQ(folderContents(d.path()), before) << "the texture or the folder changed";
            }
    ::testing::Test::RecordProperty("cases", cases);
}

TEST(OutputIsInput, NumberedFramesAndMeshFilesAreInputsToo) {
    TempDir d;
    writeModels(d);
    // An orbit's frame 1 is out_0001.png: here the texture the OBJ's MTL names.
    d.write("m.mtl", "newmtl a\nKd 1 1 1\nmap_Kd out_0001.png\n");
    fs::copy_file(d.path() + "/t.png", d.path() + "/out_0001.png");
    auto before = folderContents(d.path());
    Outcome r = runPrism(renderArgs(d.path(), "m.obj", {"-o", d.path() + "/out.png", "--orbit", "3"}), kQuick);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(has(r.err, "out_0001.png")) << r.err;
    EXPECT_TRUE(has(r.err, "a file this render reads")) << r.err;
    EXPECT_EQ(folderContents(d.path()), before);

    // A glTF's buffer and a scene's included file, reached through a .png or .pfm link.
    fs::create_hard_link(d.path() + "/b.bin", d.path() + "/buffer.pfm");
    before = folderContents(d.path());
    r = runPrism(renderArgs(d.path(), "m.gltf", {"-o", d.path() + "/out.png", "--depth-out", d.path() + "/buffer.pfm"}), kQuick);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(has(r.err, "b.bin")) << r.err;
    EXPECT_EQ(folderContents(d.path()), before);
    // A scene's mesh file, reached through a symbolic link.
    fs::create_symlink(d.path() + "/m.obj", d.path() + "/mesh.png");
    before = folderContents(d.path());
    r = runPrism(renderArgs(d.path(), "sm.json", {"-o", d.path() + "/out.png", "--uv-out", d.path() + "/mesh.png"}), kQuick);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(has(r.err, "m.obj")) << r.err;
    EXPECT_TRUE(has(r.err, "a file this render reads")) << r.err;
    EXPECT_EQ(folderContents(d.path()), before);
}

TEST(OutputIsInput, TwoOutputsThatAreOneFileAreRefused) {
    TempDir d;
    writeModels(d);
    d.write("a.png", pngBytes());
    fs::create_hard_link(d.path() + "/a.png", d.path() + "/b.png");
    const auto before = folderContents(d.path());
    const Outcome r = runPrism(renderArgs(d.path(), "p.obj", {"-o", d.path() + "/a.png", "--normal-out", d.path() + "/b.png"}), kQuick);
    EXPECT_NE(r.status, 0);
    EXPECT_TRUE(has(r.err, "same file as the output")) << r.err;
    EXPECT_EQ(folderContents(d.path()), before);
}

TEST(OutputIsInput, DistinctFilesStillRender) {
    // The check must not refuse what is fine: a texture beside outputs of other names.
    for (const Reading& reading : readings()) {
        TempDir d;
        writeModels(d);
        std::vector<std::string> a = reading.args(d.path());
        a.insert(a.end(), {"-o", d.path() + "/out.png", "--normal-out", d.path() + "/n.png"});
        const Outcome r = runPrism(a, kQuick);
        EXPECT_EQ(r.status, 0) << reading.name << "\n" << r.err;
        EXPECT_TRUE(fs::exists(d.path() + "/out.png")) << reading.name;
        EXPECT_EQ(readBytes(d.path() + "/t.png"), pngBytes()) << reading.name;
    }
}

// ---- class 3: all outputs or none --------------------------------------------------------------

/// Names in `dir` that look like temporary files (".NAME.tmp.XXXXXX...").
std::vector<std::string> temporaries(const std::string& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir))
        if (has(e.path().filename().string(), ".tmp.")) out.push_back(e.path().filename().string());
    return out;
}

TEST(AllOrNone, AFailedAovLeavesTheColourFileAsItWas) {
    // A full disk at one output (RLIMIT_FSIZE: every file of at most this many bytes): the
    // three-channel normal PFM of 200 x 150 is 360 kB, the colour PNG and the depth PFM below 128 kB.
    constexpr rlim_t kLimit = 128 * 1024;
    int cases = 0;
    for (const std::vector<std::string>& outs :
         {std::vector<std::string>{"--depth-out", "d.pfm", "--normal-out", "n.pfm"},
          std::vector<std::string>{"--normal-out", "n.pfm", "--depth-out", "d.pfm"},
          std::vector<std::string>{"--normal-out", "n.pfm", "--uv-out", "uv.png", "--id-out", "id.png"}}) {
        TempDir d;
        const std::string old = "an older picture, kept";
        d.write("out.png", old);
        d.write("d.pfm", old);
        std::vector<std::string> a{"render", "-o", d.path() + "/out.png", "--width", "200", "--height", "150"};
        for (std::size_t i = 0; i < outs.size(); i += 2) a.insert(a.end(), {outs[i], d.path() + "/" + outs[i + 1]});
        const Outcome r = runPrism(a, 60, kLimit);
        ++cases;
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_TRUE(has(r.err, d.path() + "/n.pfm: write failed")) << r.err;
        EXPECT_FALSE(has(r.err, ".tmp.")) << "the error names the output, not its temporary file: " << r.err;
        EXPECT_EQ(readBytes(d.path() + "/out.png"), old);
        EXPECT_EQ(readBytes(d.path() + "/d.pfm"), old);
        EXPECT_FALSE(fs::exists(d.path() + "/n.pfm"));
        EXPECT_FALSE(fs::exists(d.path() + "/uv.png"));
        EXPECT_TRUE(temporaries(d.path()).empty());
    }
    // The same outputs under a limit they all fit in are written.
    TempDir d;
    const Outcome r = runPrism({"render", "-o", d.path() + "/out.png", "--width", "200", "--height", "150", "--depth-out",
                                d.path() + "/d.pfm", "--normal-out", d.path() + "/n.pfm"},
                               60, 1024 * 1024);
    EXPECT_EQ(r.status, 0) << r.err;
    EXPECT_EQ(readImage(d.path() + "/out.png").width, 200);
    EXPECT_TRUE(fs::exists(d.path() + "/n.pfm"));
    EXPECT_TRUE(temporaries(d.path()).empty());
    ::testing::Test::RecordProperty("cases", cases + 1);
}

TEST(AllOrNone, AnOrbitThatStopsSaysWhichFramesWereWritten) {
    int cases = 0;
    for (int blocked : {0, 1, 3}) {
        TempDir d;
        // Frame `blocked`'s colour name is taken by a folder: its files cannot be put in place.
        char name[32];
        std::snprintf(name, sizeof name, "/o_%04d.png", blocked);
        fs::create_directory(d.path() + name);
        const Outcome r = runPrism({"render", "-o", d.path() + "/o.png", "--depth-out", d.path() + "/o.pfm", "--width", "32",
                                    "--height", "24", "--orbit", "4"},
                                   60);
        ++cases;
        SCOPED_TRACE("blocked frame " + std::to_string(blocked));
        EXPECT_EQ(r.status, 1) << r.err;
        EXPECT_TRUE(has(r.err, "of 4 frames")) << r.err;
        const std::string done = blocked == 0 ? "no frame was written"
                                 : blocked == 1 ? "frame 0 was written"
                                                : "frames 0-" + std::to_string(blocked - 1) + " were written";
        EXPECT_TRUE(has(r.err, done)) << r.err;
        const std::string notDone = blocked == 3 ? "frame 3 was not" : "frames " + std::to_string(blocked) + "-3 were not";
        EXPECT_TRUE(has(r.err, notDone)) << r.err;
        for (int i = 0; i < 4; ++i) {
            char png[32], pfm[32];
            std::snprintf(png, sizeof png, "/o_%04d.png", i);
            std::snprintf(pfm, sizeof pfm, "/o_%04d.pfm", i);
            if (i < blocked) {
                EXPECT_EQ(readImage(d.path() + png).width, 32) << i;
                EXPECT_TRUE(fs::exists(d.path() + pfm)) << i;
            } else {
                EXPECT_FALSE(fs::is_regular_file(d.path() + png)) << i;
                EXPECT_FALSE(fs::exists(d.path() + pfm)) << "frame " << i << "'s depth without its colour";
            }
        }
        EXPECT_TRUE(temporaries(d.path()).empty());
    }
    ::testing::Test::RecordProperty("cases", cases);
}

// ---- class 4: a model far from the origin, without --fit -----------------------------------------

TEST(FarModels, AMeshAtAnyDistanceIsFramedWithoutFit) {
    int cases = 0;
    for (double at : {1e-30, 1e8, 1e20, 1e30, 1e37}) {
        TempDir d;
        char obj[256];
        // A triangle at (at, at, 0) of extent at / 2, and of extent at / 10^4 (about 800 float
        // steps across: small, yet not a few rounding steps).
        for (double extent : {at * 0.5, at * 1e-4}) {
            std::snprintf(obj, sizeof obj, "v %.9g %.9g 0\nv %.9g %.9g 0\nv %.9g %.9g 0\nf 1 2 3\n", at, at, at + extent, at, at,
                          at + extent);
            const std::string f = d.write("t.obj", obj);
            const Outcome r = runPrism({"render", f, "-o", d.path() + "/o.png", "--width", "32", "--height", "24", "--cull",
                                        "none", "--background", "0,0,0"},
                                       kQuick);
            ++cases;
            SCOPED_TRACE("at " + std::to_string(at) + ", extent " + std::to_string(extent));
            ASSERT_EQ(r.status, 0) << r.err;
            const Image8 img = readImage(d.path() + "/o.png");
            std::size_t lit = 0;
            for (Rgba8 p : img.pixels) lit += (channel(p, 0) | channel(p, 1) | channel(p, 2)) != 0;
            EXPECT_GT(lit, 20u) << "the framed triangle should fill part of the picture";
        }
    }
    ::testing::Test::RecordProperty("cases", cases);
}

}  // namespace
}  // namespace prism::test::outputs
