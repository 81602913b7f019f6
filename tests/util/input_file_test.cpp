// readInputFile and resolveReference (prism/util/input_file.h): the one way every reader opens a
// file and every reference inside a file is resolved.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "prism/util/input_file.h"
#include "support/geometry_files.h"

using namespace prism;
namespace fs = std::filesystem;

namespace {

/// A fresh folder for one test, removed at the end.
struct Folder {
    fs::path path;
    Folder() {
        std::string tmpl = (fs::temp_directory_path() / "prism-input-XXXXXX").string();
        path = ::mkdtemp(tmpl.data());
    }
    ~Folder() {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
    std::string write(const std::string& name, const std::string& bytes) const {
        const fs::path p = path / name;
        std::ofstream(p, std::ios::binary) << bytes;
        return p.string();
    }
    std::string operator/(const std::string& name) const { return (path / name).string(); }
};

}  // namespace

TEST(InputFile, ReadsRegularFilesWhole) {
    Folder d;
    const std::string bytes("a\0b\nc", 5);
    EXPECT_EQ(readInputFile(d.write("f", bytes), 100, ""), bytes);
    EXPECT_EQ(readInputFile(d.write("e", ""), 100, ""), "");
    EXPECT_EQ(readInputFile(d.write("g", "12345"), 5, ""), "12345");  // the limit itself is allowed
}

TEST(InputFile, RefusesWhatIsNotARegularFile) {
    Folder d;
    ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0644), 0);
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(test::errorOf([&] { readInputFile(d / "fifo", 100, ""); }),
              d / "fifo" + ": not a regular file (a FIFO); prism reads inputs only from regular files");
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10)) << "opening a FIFO must not block";
    EXPECT_EQ(test::errorOf([&] { readInputFile("/dev/zero", 100, ""); }),
              "/dev/zero: not a regular file (a character device); prism reads inputs only from regular files");
    EXPECT_EQ(test::errorOf([&] { readInputFile(d.path.string(), 100, ""); }), d.path.string() + ": is a folder, not a file");
    EXPECT_EQ(test::errorOf([&] { readInputFile(d / "none", 100, ""); }), d / "none" + ": no such file");
    EXPECT_EQ(test::errorOf([&] { readInputFile(d.write("f", "x") + "/below", 100, ""); }),
              d / "f" + "/below: no such file (a part of the path is not a folder)");
    EXPECT_EQ(test::errorOf([&] { readInputFile(std::string("a\0b", 3), 100, ""); }), "a\\x00b: a file name cannot hold a NUL byte");
    EXPECT_EQ(fileKind("/dev/null"), "a character device");
    EXPECT_EQ(fileKind(d.path.string()), "a folder");
    EXPECT_EQ(fileKind(d / "fifo"), "a FIFO");
    EXPECT_EQ(fileKind(d / "none"), "missing");
}

TEST(InputFile, RefusesFilesOverTheLimitWithTheLimitsName) {
    Folder d;
    EXPECT_EQ(test::errorOf([&] { readInputFile(d.write("f", "123456"), 5, "Thing::maxBytes"); }),
              d / "f" + ": larger than the limit of 5 bytes (the file is 6 bytes; Thing::maxBytes raises it)");
    // A file whose size fstat does not know (0 for /proc files) is still read, up to the limit.
    EXPECT_FALSE(readInputFile("/proc/self/status", 1 << 20, "").empty());
    EXPECT_NE(test::errorOf([&] { readInputFile("/proc/self/status", 10, ""); }).find("larger than the limit of 10 bytes (it grew while it was read"),
              std::string::npos);
    // Through an importer: the limit is ImportOptions::maxFileBytes.
    ImportOptions o;
    o.maxFileBytes = 10;
    const std::string obj = d.write("m.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    EXPECT_EQ(test::errorOf([&] { loadMesh(obj, o); }),
              obj + ": larger than the limit of 10 bytes (the file is 32 bytes; ImportOptions::maxFileBytes raises it)");
    EXPECT_EQ(test::errorOf([&] { loadMesh(d.write("e.obj", "")); }), d / "e.obj" + ": the file is empty");
}

TEST(ResolveReference, StaysInsideTheNamingFilesFolder) {
    Folder d;
    fs::create_directories(d.path / "m" / "sub");
    const std::string model = d.write("m/model.obj", "");
    EXPECT_EQ(resolveReference(model, "a.mtl", false, "mtllib"), d / "m/a.mtl");
    EXPECT_EQ(resolveReference(model, "./sub/../sub/t.png", false, ""), d / "m/sub/t.png");
    EXPECT_EQ(resolveReference("model.obj", "a.mtl", false, ""), "a.mtl");  // a bare name: the current folder
    const std::string lift = "; references must stay inside the folder of the file that names them (prism render "
                             "--allow-outside-paths, or \"allow_outside_paths\": true in a scene file, allows others)";
    EXPECT_EQ(test::errorOf([&] { resolveReference(model, "/etc/passwd", false, "images[0].uri"); }),
              model + ": images[0].uri: '/etc/passwd' is an absolute path" + lift);
    EXPECT_EQ(test::errorOf([&] { resolveReference(model, "sub/../../x.png", false, "map_Kd"); }),
              model + ": map_Kd: 'sub/../../x.png' leads outside the folder of " + model + lift);
    EXPECT_EQ(test::errorOf([&] { resolveReference(model, "../../../../etc/shadow", false, "map_Kd"); }),
              model + ": map_Kd: '../../../../etc/shadow' leads outside the folder of " + model + lift);
    // A symbolic link inside the folder that points out of it.
    fs::create_symlink("/etc/hostname", d.path / "m" / "link.png");
    EXPECT_NE(test::errorOf([&] { resolveReference(model, "link.png", false, "map_Kd"); }).find("'link.png' is a symbolic link to"),
              std::string::npos);
    // A link that stays inside is fine.
    d.write("m/sub/real.png", "x");
    fs::create_symlink("sub/real.png", d.path / "m" / "inner.png");
    EXPECT_EQ(resolveReference(model, "inner.png", false, ""), d / "m/inner.png");
    // Allowed: resolved as written.
    EXPECT_EQ(resolveReference(model, "/etc/passwd", true, ""), "/etc/passwd");
    EXPECT_EQ(resolveReference(model, "../x.png", true, ""), d / "x.png");
    EXPECT_EQ(resolveReference(model, "link.png", true, ""), d / "m/link.png");
}

TEST(TextureBytes, DecodedImagePlusItsMipChain) {
    EXPECT_EQ(textureBytes(1, 1), 8u);               // 4 decoded + 4 level 0
    EXPECT_EQ(textureBytes(2, 2), 16u + 16u + 4u);   // decoded, 2x2, 1x1
    EXPECT_EQ(textureBytes(4, 1), 16u + 16u + 8u + 4u);
    EXPECT_EQ(textureBytes(256, 256), 611668u);
    TextureBudget b;
    b.maxBytes = 100;
    b.charge("a", 2, 2);
    EXPECT_EQ(b.used, 36u);
    b.charge("b", 2, 2);
    EXPECT_EQ(b.used, 72u);
    EXPECT_EQ(test::errorOf([&] { b.charge("c.png", 2, 2); }),
              "c.png: a 2 x 2 texture takes 36 bytes (decoded, with its mipmaps); with the 72 bytes of textures before it "
              "that is over the texture memory limit of 100 bytes (prism render --max-texture-bytes raises it)");
    EXPECT_EQ(b.used, 72u) << "a refused texture is not counted";
}

TEST(ErrorMessages, ControlBytesArePrintedAsEscapes) {
    EXPECT_STREQ(Error(std::string("'a\0c' is bad", 12)).what(), "'a\\x00c' is bad");
    EXPECT_STREQ(Error("line\n\ttab\x1b[31m").what(), "line\n\ttab\\x1b[31m");
}
