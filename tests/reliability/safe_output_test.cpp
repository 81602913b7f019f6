// Safe output: a render that fails -- after parsing, while writing, on a full disk, into a
// missing folder -- leaves no temporary file and no partial file, and an existing output byte
// for byte as it was; an output path that is an input (directly, through a symlink or a hard
// link, for -o, --depth-out and --distance-out) is refused before anything is read.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "reliability/cli.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

const std::string kOld = "the previous good image\n";
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

void expectOnly(const TempDir& d, const std::map<std::string, std::string>& want, const Outcome& r) {
    EXPECT_EQ(folderContents(d.path()), want) << r.err;
}

TEST(SafeOutput, FullDiskLeavesTheOldImageAndNoTemporary) {
    TempDir d;
    const std::string out = d.write("out.png", kOld);
    // Every file the process writes is capped at 2 KiB: the PNG of a 200 x 150 render is larger.
    const Outcome r = runPrism({"render", "-o", out, "--width", "200", "--height", "150", "--threads", "2"}, 120, 2048);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("out.png"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("write failed"), std::string::npos) << r.err;
    expectOnly(d, {{"out.png", kOld}}, r);
}

TEST(SafeOutput, FullDiskOnTheDepthImage) {
    TempDir d;
    const std::string out = d.write("out.png", kOld), depth = d.write("depth.pfm", kOld);
    // 40 x 30: the PNG fits in 8 KiB, the depth PFM (4800 bytes + header) does not fit in 4 KiB.
    const Outcome r = runPrism({"render", "-o", out, "--depth-out", depth, "--width", "40", "--height", "30"}, 120, 4096);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("depth.pfm"), std::string::npos) << r.err;
    const auto left = folderContents(d.path());
    EXPECT_EQ(left.size(), 2u) << r.err;  // no temporary file
    EXPECT_EQ(left.count("depth.pfm") ? left.at("depth.pfm") : "", kOld);
}

TEST(SafeOutput, MissingFolderCreatesNothing) {
    TempDir d;
    const Outcome r = runPrism({"render", "-o", d.path() + "/no/such/folder/out.png", "--width", "16", "--height", "16"});
    EXPECT_GE(r.status, 1) << r.err;
    EXPECT_LT(r.status, 128) << r.err;
    EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
    expectOnly(d, {}, r);
}

TEST(SafeOutput, OutputIsAFolder) {
    TempDir d;
    fs::create_directory(d.path() + "/out.png");
    const Outcome r = runPrism({"render", "-o", d.path() + "/out.png", "--width", "16", "--height", "16"});
    EXPECT_GE(r.status, 1);
    EXPECT_LT(r.status, 128);
    expectOnly(d, {{"out.png", "<folder>"}}, r);
}

TEST(SafeOutput, UnknownOutputFormatIsRefusedBeforeRendering) {
    // An unusable output name must not cost a render, nor leave a half-written set of outputs:
    // the -o image must not be replaced when --depth-out is unusable.
    TempDir d;
    const std::string out = d.write("out.png", kOld);
    const Outcome r = runPrism({"render", "-o", out, "--depth-out", d.path() + "/depth.jpg", "--width", "16", "--height", "16"});
    EXPECT_GE(r.status, 1) << r.err;
    EXPECT_LT(r.status, 128);
    EXPECT_NE(r.err.find("depth.jpg"), std::string::npos) << r.err;
    expectOnly(d, {{"out.png", kOld}}, r);
    const Outcome r2 = runPrism({"render", "-o", d.path() + "/out.bmp", "--width", "16", "--height", "16"});
    EXPECT_GE(r2.status, 1) << r2.err;
    EXPECT_NE(r2.err.find("out.bmp"), std::string::npos) << r2.err;
    expectOnly(d, {{"out.png", kOld}}, r2);
}

TEST(SafeOutput, ErrorAfterParsingLeavesTheOldImage) {
    // The scene parses; the mesh it names is broken: the failure comes after the scene is read.
    TempDir d;
    d.write("broken.obj", "v 0 0 0\nf 1 2 3\n");
    const std::string scene = d.write("scene.json", R"({"objects": [{"type": "cube"}, {"type": "mesh", "file": "broken.obj"}]})");
    TempDir o;
    const std::string out = o.write("out.png", kOld);
    const Outcome r = runPrism({"render", scene, "-o", out, "--width", "16", "--height", "16"});
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("broken.obj:2:"), std::string::npos) << r.err;
    expectOnly(o, {{"out.png", kOld}}, r);
}

TEST(SafeOutput, ReadOnlyFolder) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: permissions do not stop root";
    TempDir d;
    const std::string out = d.write("out.png", kOld);
    fs::permissions(d.path(), fs::perms::owner_read | fs::perms::owner_exec);
    const Outcome r = runPrism({"render", "-o", out, "--width", "16", "--height", "16"});
    fs::permissions(d.path(), fs::perms::owner_all);
    EXPECT_EQ(r.status, 1) << r.err;
    EXPECT_NE(r.err.find("out.png"), std::string::npos) << r.err;
    expectOnly(d, {{"out.png", kOld}}, r);
}

TEST(SafeOutput, OutputEqualToInputIsRefused) {
    TempDir d;
    const std::string obj = d.write("model.obj", kTriangle);
    fs::create_symlink(obj, d.path() + "/link.png");
    fs::create_symlink(obj, d.path() + "/link.pfm");
    fs::create_hard_link(obj, d.path() + "/hard.pfm");
    const auto before = folderContents(d.path());
    for (const std::vector<std::string>& extra : std::vector<std::vector<std::string>>{
             {"-o", obj},
             {"-o", d.path() + "/link.png"},
             {"--depth-out", d.path() + "/link.pfm"},
             {"--depth-out", d.path() + "/hard.pfm"},
             {"--distance-out", d.path() + "/link.pfm"}}) {
        std::vector<std::string> args{"render", obj, "--width", "16", "--height", "16"};
        args.insert(args.end(), extra.begin(), extra.end());
        if (extra[0] != "-o") args.insert(args.end(), {"-o", d.path() + "/fine.png"});
        const Outcome r = runPrism(args);
        EXPECT_GE(r.status, 1) << extra[1] << "\n" << r.err;
        EXPECT_LT(r.status, 128);
        // (-o model.obj is already refused by its extension.)
        EXPECT_TRUE(r.err.find("refusing") != std::string::npos || r.err.find("must end in") != std::string::npos)
            << extra[1] << "\n" << r.err;
        EXPECT_EQ(folderContents(d.path()), before) << extra[1];
    }
    // A scene file as the output of its own render.
    const std::string scene = d.write("scene.json", R"({"objects": [{"type": "cube"}]})");
    const Outcome r = runPrism({"render", scene, "-o", scene});
    EXPECT_GE(r.status, 1);
    EXPECT_EQ(readBytes(scene), R"({"objects": [{"type": "cube"}]})");
}

TEST(SafeOutput, SuccessfulRenderLeavesOnlyItsOutputs) {
    TempDir d;
    const Outcome r = runPrism({"render", "-o", d.path() + "/a.png", "--depth-out", d.path() + "/a.pfm", "--distance-out",
                            d.path() + "/b.pfm", "--width", "24", "--height", "16", "--quiet"});
    EXPECT_EQ(r.status, 0) << r.err;
    const auto left = folderContents(d.path());
    ASSERT_EQ(left.size(), 3u);
    EXPECT_EQ(left.at("a.png").substr(1, 3), "PNG");
    EXPECT_EQ(left.at("a.pfm").substr(0, 2), "Pf");
    EXPECT_TRUE(r.err.empty()) << "--quiet prints nothing on success: " << r.err;
}

}  // namespace
}  // namespace prism::test
