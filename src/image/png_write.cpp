// PNG encoding (encodePng, prism/image/image_io.h): 8-bit RGB (colour type 2), each row filtered
// with the filter that gives the smallest sum of absolute byte values (the heuristic of the PNG
// specification and libpng), the whole image compressed as one zlib stream by libdeflate, the
// chunks' CRCs by libdeflate's crc32. docs/PERFORMANCE.md ("PNG encoding") gives the size and
// time of each level.
#include <libdeflate.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "prism/image/image_io.h"
#include "prism/util/error.h"

namespace prism {

namespace {

void put32(std::string& out, std::uint32_t v) {
    out.push_back(char(v >> 24));
    out.push_back(char(v >> 16));
    out.push_back(char(v >> 8));
    out.push_back(char(v));
}

/// A chunk: length, type, data, CRC of type and data.
void chunk(std::string& out, const char type[5], const std::uint8_t* data, std::size_t n) {
    put32(out, std::uint32_t(n));
    const std::size_t crcFrom = out.size();
    out.append(type, 4);
    out.append(reinterpret_cast<const char*>(data), n);
    put32(out, std::uint32_t(libdeflate_crc32(0, out.data() + crcFrom, n + 4)));
}

int paeth(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

/// Filters one row of `n` bytes (3 a pixel) given the previous one (zeros for the first) into
/// out[0] (the filter type) and out[1..n]: each of the five filters is tried, the one with the
/// smallest sum of |signed byte| kept.
void filterRow(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n, std::uint8_t* out,
               std::vector<std::uint8_t>& trial) {
    constexpr std::size_t bpp = 3;
    trial.resize(5 * n);
    std::array<std::uint64_t, 5> cost{};
    for (std::size_t i = 0; i < n; ++i) {
        const int x = row[i], a = i >= bpp ? row[i - bpp] : 0, b = prev[i], c = i >= bpp ? prev[i - bpp] : 0;
        const std::uint8_t f[5] = {std::uint8_t(x), std::uint8_t(x - a), std::uint8_t(x - b),
                                   std::uint8_t(x - ((a + b) >> 1)), std::uint8_t(x - paeth(a, b, c))};
        for (int k = 0; k < 5; ++k) {
            trial[std::size_t(k) * n + i] = f[k];
            cost[std::size_t(k)] += std::uint64_t(std::abs(int(std::int8_t(f[k]))));
        }
    }
    std::size_t best = 0;
    for (std::size_t k = 1; k < 5; ++k)
        if (cost[k] < cost[best]) best = k;
    out[0] = std::uint8_t(best);
    std::copy_n(trial.data() + best * n, n, out + 1);
}

struct CompressorDeleter {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};

}  // namespace

std::string encodePng(const Image8& image, int level) {
    if (image.width <= 0 || image.height <= 0) throw Error("PNG: the image is empty");
    if (level < 0 || level > kMaxPngLevel)
        throw Error("PNG: compression level " + std::to_string(level) + " is outside 0.." + std::to_string(kMaxPngLevel));
    const std::size_t w = std::size_t(image.width), h = std::size_t(image.height), n = w * 3;
    // The filtered rows: a filter byte, then the row's RGB bytes (alpha is always opaque).
    std::vector<std::uint8_t> filtered(h * (n + 1));
    std::vector<std::uint8_t> row(n), prev(n, 0), trial;
    for (std::size_t y = 0; y < h; ++y) {
        const Rgba8* px = &image.pixels[y * w];
        for (std::size_t x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) row[3 * x + std::size_t(c)] = channel(px[x], c);
        std::uint8_t* out = &filtered[y * (n + 1)];
        if (level == 0) {  // stored: no filter either
            out[0] = 0;
            std::copy(row.begin(), row.end(), out + 1);
        } else {
            filterRow(row.data(), prev.data(), n, out, trial);
        }
        std::swap(row, prev);
    }
    const std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor(libdeflate_alloc_compressor(level));
    if (!compressor) throw std::bad_alloc();
    std::vector<std::uint8_t> z(libdeflate_zlib_compress_bound(compressor.get(), filtered.size()));
    const std::size_t zn = libdeflate_zlib_compress(compressor.get(), filtered.data(), filtered.size(), z.data(), z.size());
    if (zn == 0) throw Error("PNG: compression failed");

    std::string out("\x89PNG\r\n\x1a\n", 8);
    out.reserve(8 + 25 + zn + 12 + 12);
    std::uint8_t ihdr[13] = {};
    for (int i = 0; i < 4; ++i) {
        ihdr[i] = std::uint8_t(std::uint32_t(image.width) >> (24 - 8 * i));
        ihdr[4 + i] = std::uint8_t(std::uint32_t(image.height) >> (24 - 8 * i));
    }
    ihdr[8] = 8;  // bit depth
    ihdr[9] = 2;  // colour type: RGB (compression, filter method and interlace 0)
    chunk(out, "IHDR", ihdr, sizeof ihdr);
    chunk(out, "IDAT", z.data(), zn);
    chunk(out, "IEND", nullptr, 0);
    return out;
}

}  // namespace prism
