// encodePng (libdeflate) read back by two independent decoders: stb_image (readImage's) and
// libspng (CRCs checked). Every level gives the source pixels; higher levels no larger files.
#include <gtest/gtest.h>

#include <spng.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "prism/image/image_io.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

using namespace prism;

namespace {

/// A picture with flat areas, gradients and noise, so every row filter has its use.
Image8 pngTestImage(int w, int h) {
    Image8 img{w, h, std::vector<Rgba8>(std::size_t(w) * std::size_t(h))};
    std::uint32_t s = 12345;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            s = s * 1664525u + 1013904223u;
            const bool noisy = (x / 16 + y / 16) % 3 == 0;
            const auto r = std::uint8_t(noisy ? s >> 24 : x * 255 / std::max(w - 1, 1));
            const auto g = std::uint8_t(noisy ? s >> 16 : y * 255 / std::max(h - 1, 1));
            const auto b = std::uint8_t(x < w / 2 ? 40 : (x ^ y));
            img.pixels[std::size_t(y) * std::size_t(w) + std::size_t(x)] = packRgba8(r, g, b);
        }
    return img;
}

/// libspng's decoding of `png` to RGBA8, row 0 first.
std::vector<Rgba8> decodeWithSpng(const std::string& png, int& w, int& h) {
    spng_ctx* ctx = spng_ctx_new(0);
    EXPECT_NE(ctx, nullptr);
    spng_set_crc_action(ctx, SPNG_CRC_ERROR, SPNG_CRC_ERROR);  // a wrong CRC is an error
    EXPECT_EQ(spng_set_png_buffer(ctx, png.data(), png.size()), 0);
    spng_ihdr ihdr{};
    EXPECT_EQ(spng_get_ihdr(ctx, &ihdr), 0);
    w = int(ihdr.width);
    h = int(ihdr.height);
    std::size_t size = 0;
    EXPECT_EQ(spng_decoded_image_size(ctx, SPNG_FMT_RGBA8, &size), 0);
    std::vector<std::uint8_t> rgba(size);
    const int rc = spng_decode_image(ctx, rgba.data(), rgba.size(), SPNG_FMT_RGBA8, 0);
    EXPECT_EQ(rc, 0) << spng_strerror(rc);
    spng_ctx_free(ctx);
    std::vector<Rgba8> out(rgba.size() / 4);
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = packRgba8(rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2], rgba[4 * i + 3]);
    return out;
}

}  // namespace

TEST(PngWrite, TwoDecodersReadTheSourcePixelsAtEveryLevel) {
    for (const auto& [w, h] : {std::pair{1, 1}, {3, 7}, {257, 13}, {640, 360}}) {
        const Image8 src = pngTestImage(w, h);
        std::size_t lastSize = 0;
        for (int level : {0, 1, kDefaultPngLevel, 6, kMaxPngLevel}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " level " + std::to_string(level));
            const std::string png = encodePng(src, level);
            const Image8 stb = decodeImage(png, "test.png");
            ASSERT_EQ(stb.width, w);
            ASSERT_EQ(stb.height, h);
            EXPECT_EQ(stb.pixels, src.pixels);
            int sw = 0, sh = 0;
            EXPECT_EQ(decodeWithSpng(png, sw, sh), src.pixels);
            EXPECT_EQ(sw, w);
            EXPECT_EQ(sh, h);
            if (level == 0) {
                EXPECT_GT(png.size(), std::size_t(w) * std::size_t(h) * 3);  // stored
            }
            if (w == 640 && level >= 1 && lastSize) {
                EXPECT_LE(png.size(), lastSize + lastSize / 50) << level;
            }
            lastSize = png.size();
        }
    }
}

TEST(PngWrite, RowsFilteredInBandsOnAPoolGiveTheSameBytes) {
    // Bands of rows on 1, 2 and 3 threads (the last band shorter; an image too small for two
    // bands; a stride of another image's rows): the bytes of the one-pass encoding, which both
    // decoders read back.
    ThreadPool one(1), two(2), three(3);
    for (const auto& [w, h] : {std::pair{5, 40}, {257, 130}, {640, 389}}) {
        const Image8 src = pngTestImage(w, h);
        for (int level : {0, kDefaultPngLevel, 6}) {
            SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h) + " level " + std::to_string(level));
            const std::string serial = encodePng(view(src), level);
            for (ThreadPool* pool : {&one, &two, &three}) EXPECT_EQ(encodePng(view(src), level, pool), serial);
            int sw = 0, sh = 0;
            EXPECT_EQ(decodeWithSpng(encodePng(view(src), level, &three), sw, sh), src.pixels);
        }
    }
}

TEST(PngWrite, RefusesLevelsOutsideTheRangeAndEmptyImages) {
    const Image8 img = pngTestImage(4, 4);
    EXPECT_THROW(encodePng(img, -1), Error);
    EXPECT_THROW(encodePng(img, kMaxPngLevel + 1), Error);
    EXPECT_THROW(encodePng(Image8{}, 1), Error);
}

TEST(PngWrite, AFramebufferIsEncodedInPlaceAsItsFlippedCopy) {
    // colorView reads the framebuffer bottom row last, without the copy toImage makes.
    Framebuffer fb(37, 11, packRgba8(0, 0, 0));
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x) fb.color[fb.index(x, y)] = packRgba8(std::uint8_t(7 * x), std::uint8_t(20 * y), 99);
    const std::string inPlace = encodePng(colorView(fb), 1);
    EXPECT_EQ(inPlace, encodePng(toImage(fb), 1));
    int w = 0, h = 0;
    EXPECT_EQ(decodeWithSpng(inPlace, w, h), toImage(fb).pixels);
    EXPECT_EQ(decodeImage(inPlace, "fb.png").pixels[0], packRgba8(0, 200, 99));  // row 0 = the top (y = 10)
}
