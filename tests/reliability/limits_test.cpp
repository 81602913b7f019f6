// Limits (a clear error instead of an out-of-memory) and awkward-but-legal geometry (rendered,
// with a warning count). docs/RELIABILITY.md lists the limits and their defaults.
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>

#include "prism/image/image_io.h"
#include "prism/scene/scene_file.h"
#include "prism/shading/texture.h"
#include "prism/util/error.h"
#include "reliability/cli.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

void expectLimit(const std::vector<std::string>& args, const std::string& flag, const TempDir& out) {
    const Outcome r = runPrism(args);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("limit"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(flag), std::string::npos) << "the message should name the flag " << flag << ": " << r.err;
    EXPECT_FALSE(hasSanitizerReport(r.err)) << r.err;
    EXPECT_TRUE(folderContents(out.path()).empty());
}

TEST(Limits, Pixels) {
    TempDir out;
    const std::string png = out.path() + "/out.png";
    // 16384 x 16384 is a legal size but over the default 2^26 samples: refused before allocation.
    expectLimit({"render", "--width", "16384", "--height", "16384", "-o", png}, "--max-pixels", out);
    // Multisampling counts: 4096 x 4096 x 8 samples.
    expectLimit({"render", "--width", "4096", "--height", "4096", "--samples", "8", "-o", png}, "--max-pixels", out);
    expectLimit({"render", "--width", "64", "--height", "64", "--max-pixels", "4000", "-o", png}, "--max-pixels", out);
    const Outcome ok = runPrism({"render", "--width", "64", "--height", "64", "--max-pixels", "4096", "--quiet", "-o", png});
    EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST(Limits, TrianglesInAMeshFile) {
    TempDir d, out;
    std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n";
    for (int i = 0; i < 50; ++i) obj += "f 1 2 3\nf 2 4 3\n";
    const std::string f = d.write("many.obj", obj);
    const Outcome r = runPrism({"render", f, "--max-triangles", "99", "-o", out.path() + "/o.png"});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("many.obj"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("99 triangles"), std::string::npos) << r.err;
    EXPECT_TRUE(folderContents(out.path()).empty());
    const Outcome ok = runPrism({"render", f, "--max-triangles", "100", "--width", "16", "--height", "16", "--quiet", "-o",
                             out.path() + "/o.png"});
    EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST(Limits, TrianglesInAScene) {
    TempDir d, out;
    // One sphere of 4096 x 4096 slices and stacks would be 33 million triangles: refused before
    // it is tessellated. So is a huge array of small objects.
    const std::string big = d.write("big.json", R"({"objects": [{"type": "sphere", "slices": 4096, "stacks": 4096}]})");
    expectLimit({"render", big, "-o", out.path() + "/o.png"}, "--max-triangles", out);
    std::string many = R"({"objects": [)";
    for (int i = 0; i < 100000; ++i) many += std::string(i ? "," : "") + R"({"type": "cone", "slices": 1000})";
    const std::string manyFile = d.write("many.json", many + "]}");
    // 2000 triangles a cone: the 101st is over 200000.
    const Outcome r = runPrism({"render", manyFile, "--max-triangles", "200000", "-o", out.path() + "/o.png"}, 120);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("/objects/100:"), std::string::npos) << "names the object over the limit: " << r.err;
    const std::string ball = d.write("ball.json", R"({"objects": [{"type": "sphere", "slices": 100, "stacks": 100}]})");
    expectLimit({"render", ball, "--max-triangles", "19999", "-o", out.path() + "/o.png"}, "--max-triangles", out);
    const Outcome ok = runPrism({"render", ball, "--max-triangles", "20000", "--width", "16", "--height", "16", "--quiet",
                                 "-o", out.path() + "/o.png"});
    EXPECT_EQ(ok.status, 0) << ok.err;
}

TEST(Limits, Depth) {
    TempDir d, out;
    auto nested = [](int n) {
        std::string s = "{\"objects\": ";
        for (int i = 0; i < n; ++i) s += "[{\"type\": \"group\", \"children\": ";
        s += "[{\"type\": \"cube\"}]";
        for (int i = 0; i < n; ++i) s += "}]";
        return s + "}";
    };
    const std::string deep = d.write("deep.json", nested(100));
    expectLimit({"render", deep, "-o", out.path() + "/o.png"}, "--max-depth", out);
    const Outcome ok = runPrism({"render", deep, "--max-depth", "101", "--width", "16", "--height", "16", "--quiet", "-o",
                             out.path() + "/o.png"});
    EXPECT_EQ(ok.status, 0) << ok.err;
    fs::remove(out.path() + "/o.png");
    // Includes count as levels too: a chain of 10 files with --max-depth 5.
    for (int i = 0; i < 10; ++i)
        d.write("chain" + std::to_string(i) + ".json",
                i == 9 ? std::string(R"({"objects": [{"type": "cube"}]})")
                       : R"({"objects": [{"type": "include", "file": "chain)" + std::to_string(i + 1) + R"(.json"}]})");
    expectLimit({"render", d.path() + "/chain0.json", "--max-depth", "5", "-o", out.path() + "/o.png"}, "--max-depth", out);
    // Bounces are bounded by the same limit, and --max-depth itself by 1000.
    const Outcome b = runPrism({"render", "--renderer", "raycast", "--bounces", "8", "--max-depth", "4", "-o", out.path() + "/o.png"});
    EXPECT_EQ(b.status, 2) << b.err;
    EXPECT_NE(b.err.find("--max-depth"), std::string::npos) << b.err;
    const Outcome m = runPrism({"render", "--max-depth", "100000", "-o", out.path() + "/o.png"});
    EXPECT_EQ(m.status, 2) << m.err;
    EXPECT_TRUE(folderContents(out.path()).empty());
}

TEST(Limits, BadLimitFlags) {
    for (const char* v : {"0", "-5", "abc", "1e9", "99999999999999999999"}) {
        const Outcome r = runPrism({"render", "--max-pixels", v, "-o", "/nonexistent/x.png"});
        EXPECT_EQ(r.status, 2) << v << ": " << r.err;
    }
}

TEST(Limits, TextureSizeIsCheckedBeforeDecoding) {
    // A PNG header announcing 10000 x 10000 pixels (400 MB decoded, 1.6 GB as float mipmaps)
    // with no data behind it. (stb_image itself refuses headers over 2^30 bytes.)
    TempDir d;
    std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\x27\x10\0\0\x27\x10\x08\x06\0\0\0", 29);
    png += std::string("\0\0\0\0", 4);  // CRC (stb does not check it)
    const std::string f = d.write("huge.png", png);
    try {
        (void)readImage(f);
        FAIL() << "a 100000 x 100000 image was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("huge.png"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
    }
    // A 0 x 0 PNG and a bogus header: errors that name the file.
    for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
             {"zero.png", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR\0\0\0\0\0\0\0\0\x08\x02\0\0\0\0\0\0\0", 33)},
             {"bogus.png", std::string("\x89PNG\r\n\x1a\nnot a chunk at all", 26)}}) {
        const std::string p = d.write(name, bytes);
        EXPECT_THROW((void)readImage(p), Error) << name;
        try {
            (void)readImage(p);
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    }
}

/// A PNG signature and IHDR chunk announcing width x height RGBA pixels, with no data behind it.
std::string pngHeader(std::uint32_t width, std::uint32_t height) {
    std::string png("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
    for (std::uint32_t v : {width, height})
        for (int shift = 24; shift >= 0; shift -= 8) png += char((v >> shift) & 255);
    png += std::string("\x08\x06\0\0\0", 5);
    return png + std::string("\0\0\0\0", 4);  // CRC (stb does not check it)
}

TEST(Limits, TextureSizeFlag) {
    TempDir d, out;
    const std::string png = out.path() + "/o.png";
    // 100000 x 100000 RGBA would be 40 GB decoded: refused from the header, under the default
    // limit and under the highest one the flag accepts, by every way a texture is named.
    const std::string huge = d.write("huge.png", pngHeader(100000, 100000));
    d.write("huge.mtl", "newmtl m\nKd 1 1 1\nmap_Kd huge.png\n");
    const std::string obj =
        d.write("quad.obj", "mtllib huge.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nusemtl m\nf 1/1 2/2 3/3\n");
    const std::string scene = d.write(
        "scene.json", R"({"materials": {"t": {"texture": {"file": "huge.png"}}}, "objects": [{"type": "cube", "material": "t"}]})");
    const std::vector<std::vector<std::string>> ways = {
        {"render", "--texture", huge}, {"render", obj}, {"render", scene}};
    for (const auto& way : ways) {
        for (const char* limit : {"", "65536"}) {
            std::vector<std::string> args = way;
            if (*limit) args.insert(args.end(), {"--max-texture-size", limit});
            args.insert(args.end(), {"--width", "16", "--height", "16", "-o", png});
            SCOPED_TRACE(args.back() + " " + way.back() + " " + limit);
            const Outcome r = runPrism(args);
            EXPECT_EQ(r.status, 1) << r.err;
            EXPECT_NE(r.err.find("huge.png"), std::string::npos) << "names the file: " << r.err;
            EXPECT_NE(r.err.find("100000 x 100000"), std::string::npos) << r.err;
            EXPECT_NE(r.err.find("--max-texture-size"), std::string::npos) << "names the flag: " << r.err;
            EXPECT_FALSE(hasSanitizerReport(r.err)) << r.err;
            EXPECT_TRUE(folderContents(out.path()).empty());
        }
    }
    // A real 64 x 32 texture: over a limit of 63 (the larger side counts), accepted at 64, by
    // the --texture flag and through a scene file's material.
    Image8 img{64, 32, std::vector<Rgba8>(64 * 32, 0xff336699u)};
    const std::string real = d.path() + "/real.png";
    writeImage(real, img);
    const std::string realScene = d.write(
        "real.json", R"({"materials": {"t": {"texture": {"file": "real.png"}}}, "objects": [{"type": "cube", "material": "t"}]})");
    for (const std::vector<std::string>& way : {std::vector<std::string>{"render", "--texture", real},
                                                 std::vector<std::string>{"render", realScene}}) {
        std::vector<std::string> low = way, ok = way;
        low.insert(low.end(), {"--max-texture-size", "63", "--width", "16", "--height", "16", "-o", png});
        expectLimit(low, "--max-texture-size", out);
        ok.insert(ok.end(), {"--max-texture-size", "64", "--width", "16", "--height", "16", "--quiet", "-o", png});
        const Outcome r = runPrism(ok);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_TRUE(fs::exists(png));
        fs::remove(png);
    }
    // The flag's own range.
    for (const char* v : {"0", "-1", "65537", "x"}) {
        const Outcome r = runPrism({"render", "--max-texture-size", v, "-o", png});
        EXPECT_EQ(r.status, 2) << v << ": " << r.err;
    }
}

TEST(Limits, TextureSizeInTheLibrary) {
    TempDir d;
    Image8 img{40, 8, std::vector<Rgba8>(40 * 8, 0xffffffffu)};
    writeImage(d.path() + "/t.png", img);
    const std::string text = R"({"materials": {"t": {"texture": {"file": "t.png"}}}, "objects": [{"type": "cube", "material": "t"}]})";
    SceneLimits l;
    l.maxTextureSize = 39;
    EXPECT_THROW((void)parseSceneFile(text, d.path() + "/s.json", l), Error);
    l.maxTextureSize = 40;
    EXPECT_EQ(parseSceneFile(text, d.path() + "/s.json", l).scene.textures.size(), 1u);
    l.maxTextureSize = 0;
    EXPECT_THROW((void)parseSceneFile("{}", "s.json", l), Error);
    EXPECT_THROW((void)Texture::load(d.path() + "/t.png", ColorSpace::Linear, 39), Error);
    EXPECT_EQ(Texture::load(d.path() + "/t.png", ColorSpace::Linear, 40).width(), 40);
}

TEST(Limits, SceneLimitsInTheLibrary) {
    SceneLimits l;
    l.maxTriangles = 11;
    EXPECT_THROW((void)parseSceneFile(R"({"objects": [{"type": "cube"}]})", "s.json", l), Error);
    l.maxTriangles = 12;
    EXPECT_NO_THROW((void)parseSceneFile(R"({"objects": [{"type": "cube"}]})", "s.json", l));
    l.maxDepth = 0;
    EXPECT_THROW((void)parseSceneFile("{}", "s.json", l), Error);
}

// ---- awkward but legal geometry: an image and a warning count --------------------------------

struct Awkward {
    const char* name;
    std::string obj;
    std::vector<std::string> flags;
    const char* warning;  ///< what the warning line must say ("" = no particular one)
};

TEST(Awkward, RendersWithAWarningCount) {
    const std::string quad = "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n";
    const std::vector<Awkward> cases = {
        {"degenerate.obj", quad + "v 0 0 0\nf 1 2 3\nf 1 3 4\nf 1 1 2\nf 5 5 5\nf 1 2 2\n", {}, "degenerate triangle"},
        {"zero_area.obj", quad + "v 2 -1 0\nv 3 -1 0\nf 1 2 3\nf 1 3 4\nf 1 5 6\n", {}, "degenerate triangle"},
        {"duplicates.obj", quad + "v -1 -1 0\nv 1 -1 0\nf 1 2 3\nf 5 6 3\n", {}, "duplicated vert"},
        {"zero_normals.obj", quad + "vn 0 0 0\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n", {}, ""},
        {"camera_inside.obj", quad + "v -1 -1 -2\nv 1 -1 -2\nv 1 1 -2\nv -1 1 -2\nf 1 2 3\nf 5 7 6\n",
         {"--eye", "0,0,-1", "--target", "0,0,-5", "--near", "0.01", "--cull", "none"}, "camera inside"},
        {"behind.obj", quad + "f 1 2 3\nf 1 3 4\n", {"--eye", "0,0,-3", "--target", "0,0,-10"}, "behind the camera"},
        {"near_tiny.obj", quad + "f 1 2 3\nf 1 3 4\n", {"--near", "1e-6", "--far", "100"}, "far / near"},
        // (With an explicit camera: framing a box 1e30 wide overflows the float camera math,
        // which is refused with a clear error -- see docs/RELIABILITY.md.)
        {"huge_coords.obj", "v -1e30 -1e30 0\nv 1e30 -1e30 0\nv 0 1e30 0\nf 1 2 3\n",
         {"--eye", "0,0,5", "--target", "0,0,0", "--near", "0.1", "--far", "100"}, "beyond 1e15"},
    };
    TempDir d;
    for (const Awkward& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string f = d.write(c.name, c.obj);
        TempDir out;
        std::vector<std::string> args{"render", f, "--width", "32", "--height", "24", "-o", out.path() + "/o.png"};
        args.insert(args.end(), c.flags.begin(), c.flags.end());
        const Outcome r = runPrism(args);
        EXPECT_EQ(r.status, 0) << r.err;
        EXPECT_FALSE(hasSanitizerReport(r.err)) << r.err;
        EXPECT_TRUE(fs::exists(out.path() + "/o.png"));
        if (*c.warning) {
            EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
            EXPECT_NE(r.err.find(c.warning), std::string::npos) << r.err;
        }
        // --quiet prints nothing, warnings included.
        args.push_back("--quiet");
        const Outcome q = runPrism(args);
        EXPECT_EQ(q.status, 0);
        EXPECT_TRUE(q.err.empty()) << q.err;
    }
}

TEST(Awkward, CleanSceneHasNoWarnings) {
    TempDir out;
    const Outcome r = runPrism({"render", "--width", "32", "--height", "24", "-o", out.path() + "/o.png"});
    EXPECT_EQ(r.status, 0);
    EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace prism::test
