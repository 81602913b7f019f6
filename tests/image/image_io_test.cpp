// Image files: what is written is what is read back, rows in the right order, and writes are
// atomic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <sys/stat.h>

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

TEST(ImageIo, NeverReplacesAnythingButARegularFile) {
    const std::string dir = test::scratchDir("image-io-fifo");
    const std::string fifo = dir + "/pipe.png";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    try {
        writeImage(fifo, toImage(pattern()));
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(fs::is_fifo(fifo));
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

// ---- AOV files ----------------------------------------------------------------------------------

namespace {
/// A 4 x 2 framebuffer with every AOV plane: pixel (x, y) has normal ~(x, y, 1), uv (x / 2, y
/// - 0.25), id x + 4 y; pixel (3, 1) is background.
Framebuffer aovPattern() {
    Framebuffer fb(4, 2, packRgba8(0, 0, 0));
    fb.enableNormal();
    fb.enableUv();
    fb.enableTriangleId();
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 4; ++x) {
            if (x == 3 && y == 1) continue;
            fb.normal[fb.index(x, y)] = normalize(Vec3(float(x), float(y), 1));
            fb.uv[fb.index(x, y)] = {float(x) * 0.5f, float(y) - 0.25f};
            fb.triangleId[fb.index(x, y)] = x + 4 * y;
        }
    return fb;
}
}  // namespace

TEST(AovFiles, ThreeChannelPfmRoundTripsBottomRowFirst) {
    const std::string dir = prism::test::scratchDir("aov-pfm3");
    const Framebuffer fb = aovPattern();
    writeNormalAov(dir + "/n.pfm", fb);
    EXPECT_EQ(slurp(dir + "/n.pfm").substr(0, 3), "PF\n");
    int w = 0, h = 0;
    const std::vector<float> n = readPfm3(dir + "/n.pfm", w, h);
    ASSERT_EQ(w, 4);
    ASSERT_EQ(h, 2);
    for (std::size_t i = 0; i < fb.normal.size(); ++i) {
        EXPECT_EQ(n[3 * i], fb.normal[i].x);
        EXPECT_EQ(n[3 * i + 1], fb.normal[i].y);
        EXPECT_EQ(n[3 * i + 2], fb.normal[i].z);
    }
    writeUvAov(dir + "/uv.pfm", fb);
    const std::vector<float> uv = readPfm3(dir + "/uv.pfm", w, h);
    EXPECT_EQ(uv[3 * fb.index(2, 1)], 1.0f);
    EXPECT_EQ(uv[3 * fb.index(2, 1) + 1], 0.75f);
    EXPECT_EQ(uv[3 * fb.index(2, 1) + 2], 0.0f);
    EXPECT_TRUE(std::isnan(uv[3 * fb.index(3, 1)]));  // background
    writeTriangleIdAov(dir + "/id.pfm", fb);
    const std::vector<float> id = readPfm(dir + "/id.pfm", w, h);
    EXPECT_EQ(id[fb.index(1, 1)], 5.0f);
    EXPECT_EQ(id[fb.index(3, 1)], -1.0f);
    // The one-channel reader refuses three channels and the other way round.
    EXPECT_THROW(readPfm(dir + "/n.pfm", w, h), Error);
    EXPECT_THROW(readPfm3(dir + "/id.pfm", w, h), Error);
}

TEST(AovFiles, PngEncodingsForViewing) {
    const std::string dir = prism::test::scratchDir("aov-png");
    Framebuffer fb = aovPattern();
    fb.triangleId[fb.index(2, 0)] = Framebuffer::kAovLine;
    writeNormalAov(dir + "/n.png", fb);
    writeUvAov(dir + "/uv.png", fb);
    writeTriangleIdAov(dir + "/id.png", fb);
    const Image8 n = readImage(dir + "/n.png"), uv = readImage(dir + "/uv.png"), id = readImage(dir + "/id.png");
    // Row 0 of the file is the top: framebuffer row 1.
    auto px = [](const Image8& img, int x, int yUp) { return img.pixels[std::size_t(1 - yUp) * 4 + std::size_t(x)]; };
    const Vec3 n10 = normalize(Vec3(1, 0, 1));
    EXPECT_EQ(px(n, 1, 0), packRgba8(std::uint8_t(std::lround((0.5f + 0.5f * n10.x) * 255)), 128,
                                     std::uint8_t(std::lround((0.5f + 0.5f * n10.z) * 255))));
    EXPECT_EQ(px(n, 3, 1), packRgba8(0, 0, 0));  // background: black
    // uv (1.5, 0.75) at (3, 1)? background; (3, 0) has uv (1.5, -0.25): fract -> (0.5, 0.75).
    EXPECT_EQ(px(uv, 3, 0), packRgba8(128, 191, 0));
    EXPECT_EQ(px(uv, 3, 1), packRgba8(0, 0, 0));
    EXPECT_EQ(px(id, 3, 1), packRgba8(0, 0, 0));
    EXPECT_EQ(px(id, 2, 0), packRgba8(255, 255, 255));
    EXPECT_EQ(px(id, 1, 0), idFalseColor(1));
    // Neighbouring ids differ visibly, and none is black or white.
    for (std::int32_t i = 0; i < 1000; ++i) {
        const Rgba8 a = idFalseColor(i), b = idFalseColor(i + 1);
        int diff = 0;
        for (int c = 0; c < 3; ++c) diff += std::abs(int(channel(a, c)) - int(channel(b, c)));
        EXPECT_GE(diff, 95) << i;
        for (int c = 0; c < 3; ++c) EXPECT_TRUE(channel(a, c) >= 48 && channel(a, c) <= 240);
    }
}

TEST(AovFiles, ErrorsNameTheFileAndTheProblem) {
    const std::string dir = prism::test::scratchDir("aov-errors");
    Framebuffer fb = aovPattern();
    auto message = [](auto&& f) {
        try {
            f();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message([&] { writeNormalAov(dir + "/n.jpg", fb); }).find(".pfm or .png"), std::string::npos);
    Framebuffer plain(2, 2, 0);
    EXPECT_NE(message([&] { writeUvAov(dir + "/uv.pfm", plain); }).find("wantUv"), std::string::npos);
    EXPECT_NE(message([&] { writeTriangleIdAov(dir + "/id.png", plain); }).find("wantTriangleId"), std::string::npos);
    // Ids from 2^24 on are not exact in a float: refused in PFM, fine in PNG.
    fb.triangleId[0] = Framebuffer::kAovMaxExactId;
    EXPECT_NE(message([&] { writeTriangleIdAov(dir + "/big.pfm", fb); }).find("2^24"), std::string::npos);
    EXPECT_FALSE(fs::exists(dir + "/big.pfm"));
    writeTriangleIdAov(dir + "/big.png", fb);
    EXPECT_TRUE(fs::exists(dir + "/big.png"));
    fb.triangleId[0] = Framebuffer::kAovMaxExactId - 1;
    writeTriangleIdAov(dir + "/edge.pfm", fb);
    int w = 0, h = 0;
    EXPECT_EQ(readPfm(dir + "/edge.pfm", w, h)[0], 16777215.0f);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}
