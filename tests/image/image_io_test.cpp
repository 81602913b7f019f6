// Image files: what is written is what is read back, rows in the right order, and writes are
// atomic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "prism/util/error.h"
#include "support/cli_run.h"

using namespace prism;
namespace fs = std::filesystem;

namespace {
Framebuffer pattern() {
    Framebuffer fb(5, 3, packRgba8(0, 0, 0));
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 5; ++x) {
            fb.color[fb.index(x, y)] = packRgba8(std::uint8_t(x * 50), std::uint8_t(y * 100), 7);
            fb.depth[fb.index(x, y)] = 0.1f * float(x + 5 * y);
        }
    return fb;
}
std::string slurp(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
}  // namespace

TEST(Rgba8, QuantizesByRoundingAndClamps) {
    EXPECT_EQ(toRgba8(Vec3(0, 0.5f, 1)), packRgba8(0, 128, 255));
    EXPECT_EQ(toRgba8(Vec3(-1, 2, std::nanf(""))), packRgba8(0, 255, 0));
    EXPECT_EQ(toRgba8(Vec3(1.0f / 255 * 0.49f, 1.0f / 255 * 0.51f, 0)), packRgba8(0, 1, 0));
    const Vec3 back = fromRgba8(packRgba8(255, 0, 51));
    EXPECT_FLOAT_EQ(back.x, 1);
    EXPECT_FLOAT_EQ(back.z, 0.2f);
}

TEST(ImageIo, PngRoundTripFlipsToTopFirst) {
    const std::string dir = test::scratchDir("image-io-png");
    const Framebuffer fb = pattern();
    const Image8 img = toImage(fb);
    // Row 0 of the file is the framebuffer's top row (y = 2).
    EXPECT_EQ(img.pixels[0], fb.pixel(0, 2));
    EXPECT_EQ(img.pixels[2 * 5 + 4], fb.pixel(4, 0));
    writeImage(dir + "/a.png", img);
    const Image8 back = readImage(dir + "/a.png");
    ASSERT_EQ(back.width, 5);
    ASSERT_EQ(back.height, 3);
    EXPECT_EQ(back.pixels, img.pixels);
}

TEST(ImageIo, PpmHeaderAndBytes) {
    const std::string dir = test::scratchDir("image-io-ppm");
    writeImage(dir + "/a.ppm", toImage(pattern()));
    const std::string bytes = slurp(dir + "/a.ppm");
    ASSERT_EQ(bytes.rfind("P6\n5 3\n255\n", 0), 0u);
    EXPECT_EQ(bytes.size(), std::string("P6\n5 3\n255\n").size() + 5 * 3 * 3);
    // The first pixel written is the top-left one: x = 0, y = 2 -> (0, 200, 7).
    EXPECT_EQ(std::uint8_t(bytes[11]), 0);
    EXPECT_EQ(std::uint8_t(bytes[12]), 200);
    EXPECT_EQ(std::uint8_t(bytes[13]), 7);
    const Image8 back = readImage(dir + "/a.ppm");
    EXPECT_EQ(back.pixels, toImage(pattern()).pixels);
}

TEST(ImageIo, PfmIsBottomRowFirstLittleEndian) {
    const std::string dir = test::scratchDir("image-io-pfm");
    const Framebuffer fb = pattern();
    writePfm(dir + "/d.pfm", 5, 3, fb.depth);
    const std::string bytes = slurp(dir + "/d.pfm");
    ASSERT_EQ(bytes.rfind("Pf\n5 3\n-1.0\n", 0), 0u);
    int w = 0, h = 0;
    const auto values = readPfm(dir + "/d.pfm", w, h);
    EXPECT_EQ(w, 5);
    EXPECT_EQ(h, 3);
    EXPECT_EQ(values, fb.depth);
    EXPECT_FLOAT_EQ(values[1], 0.1f);  // x = 1 of the bottom row comes second
}

TEST(ImageIo, WritesAreAtomicAndErrorsNameTheFile) {
    const std::string dir = test::scratchDir("image-io-atomic");
    const Image8 img = toImage(pattern());
    // An existing file is replaced only by a complete new one.
    writeImage(dir + "/out.png", img);
    const auto before = slurp(dir + "/out.png");
    EXPECT_THROW(writeImage(dir + "/out.png", Image8{}), Error);  // empty image: refused
    EXPECT_EQ(slurp(dir + "/out.png"), before);
    try {
        writeImage(dir + "/missing-folder/out.png", img);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("missing-folder"), std::string::npos) << e.what();
    }
    try {
        writeImage(dir + "/out.bmp", img);
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("unknown image format"), std::string::npos) << e.what();
    }
    EXPECT_THROW(writePfm(dir + "/d.png", 5, 3, std::vector<float>(15)), Error);
    EXPECT_THROW(writePfm(dir + "/d.pfm", 5, 3, std::vector<float>(14)), Error);
    // No temporary files are left behind.
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
}

TEST(ImageIo, ReadErrorsNameTheFile) {
    const std::string dir = test::scratchDir("image-io-read");
    std::ofstream(dir + "/empty.png").close();
    std::ofstream(dir + "/junk.png") << "this is not a png";
    for (const char* name : {"/empty.png", "/junk.png", "/none.png"}) {
        try {
            readImage(dir + name);
            FAIL() << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name + 1), std::string::npos) << e.what();
        }
    }
}
