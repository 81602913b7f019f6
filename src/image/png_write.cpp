// src/image/png_write.cpp -- encodePng (prism/image/image_io.h): 8-bit RGB (colour type 2), each
// row filtered with the filter of smallest sum of |signed byte| (the heuristic the PNG
// specification suggests and libpng uses), the whole image one zlib stream (deflate.h: libdeflate
// natively). docs/PERFORMANCE.md ("PNG encoding") gives the size and time of each level.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "image/deflate.h"
#include "util/huge_pages.h"
#include "prism/image/image_io.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

namespace prism {

// (A named namespace: in the unity build this file shares a translation unit with others.)
namespace png_write {
namespace {

constexpr std::size_t kBpp = 3;  // bytes a pixel: R, G, B

void put32(std::string& out, std::uint32_t v) {
    out.push_back(char(v >> 24));
    out.push_back(char(v >> 16));
    out.push_back(char(v >> 8));
    out.push_back(char(v));
}

/// One chunk: length, type, data, the CRC of type and data.
void chunk(std::string& out, const char (&type)[5], const std::uint8_t* data, std::size_t n) {
    put32(out, std::uint32_t(n));
    const std::size_t crcFrom = out.size();
    out.append(type, 4);
    if (n) out.append(reinterpret_cast<const char*>(data), n);
    put32(out, detail::crc32(0, out.data() + crcFrom, n + 4));
}

/// |v| of a filtered byte read as signed: the cost the filter choice minimizes.
inline std::uint32_t cost(std::uint8_t v) { return std::uint32_t(std::abs(int(std::int8_t(v)))); }

/// The filter types of the PNG specification (section 9.2).
enum Filter : std::uint8_t { kNone = 0, kSub = 1, kUp = 2, kAverage = 3, kPaeth = 4 };

/// Filters one row of `n` bytes given the row above (`prev`, zeros for the first row) into
/// out[0] (the filter type) and out[1..n]. `trial` holds 4 * n bytes: the Sub, Up, Average and
/// Paeth rows, each computed in a loop of its own (so the compiler vectorizes them) with its cost.
void filterRow(const std::uint8_t* row, const std::uint8_t* prev, std::size_t n, std::uint8_t* out,
               std::uint8_t* trial) {
    std::uint8_t* sub = trial;
    std::uint8_t* up = trial + n;
    std::uint8_t* avg = trial + 2 * n;
    std::uint8_t* pae = trial + 3 * n;
    std::array<std::uint64_t, 5> sum{};
    const std::size_t head = std::min(kBpp, n);  // the first pixel: no left neighbour (a = c = 0)
    for (std::size_t i = 0; i < head; ++i) {
        sub[i] = row[i];
        up[i] = std::uint8_t(row[i] - prev[i]);
        avg[i] = std::uint8_t(row[i] - (prev[i] >> 1));
        pae[i] = std::uint8_t(row[i] - prev[i]);  // Paeth(0, b, 0) = b
    }
    for (std::size_t i = head; i < n; ++i) sub[i] = std::uint8_t(row[i] - row[i - kBpp]);
    for (std::size_t i = head; i < n; ++i) up[i] = std::uint8_t(row[i] - prev[i]);
    for (std::size_t i = head; i < n; ++i) avg[i] = std::uint8_t(row[i] - ((row[i - kBpp] + prev[i]) >> 1));
    for (std::size_t i = head; i < n; ++i) {
        // Paeth: of a (left), b (above), c (above left), the one nearest p = a + b - c.
        const int a = row[i - kBpp], b = prev[i], c = prev[i - kBpp];
        const int pa = std::abs(b - c), pb = std::abs(a - c), pc = std::abs(a + b - 2 * c);
        const int pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
        pae[i] = std::uint8_t(row[i] - pred);
    }
    // The costs, each a loop of its own (32-bit partial sums: a row of 2^24 bytes cannot overflow).
    auto total = [n](const std::uint8_t* v) {
        std::uint64_t s = 0;
        for (std::size_t from = 0; from < n; from += std::size_t(1) << 24) {
            const std::size_t to = std::min(n, from + (std::size_t(1) << 24));
            std::uint32_t part = 0;
            for (std::size_t i = from; i < to; ++i) part += cost(v[i]);
            s += part;
        }
        return s;
    };
    sum[kNone] = total(row);
    sum[kSub] = total(sub);
    sum[kUp] = total(up);
    sum[kAverage] = total(avg);
    sum[kPaeth] = total(pae);
    std::size_t best = kNone;
    for (std::size_t k = kSub; k <= kPaeth; ++k)
        if (sum[k] < sum[best]) best = k;
    out[0] = std::uint8_t(best);
    std::copy_n(best == kNone ? row : trial + (best - 1) * n, n, out + 1);
}

}  // namespace
}  // namespace png_write

std::string encodePng(const Image8View& image, int level, ThreadPool* pool) {
    using namespace png_write;
    if (image.width <= 0 || image.height <= 0 || !image.top) throw Error("PNG: the image is empty");
    if (level < 0 || level > kMaxPngLevel)
        throw Error("PNG: compression level " + std::to_string(level) + " is outside 0.." + std::to_string(kMaxPngLevel));
    const std::size_t w = std::size_t(image.width), h = std::size_t(image.height), n = w * kBpp;
    // The filtered rows, each a filter byte then the row's RGB bytes (alpha is always opaque).
    // Every byte is written below: uninitialized storage, on huge pages (6 MiB at 1080p: a few
    // faults, not 1,500).
    const std::size_t filteredSize = h * (n + 1);
    const std::unique_ptr<std::uint8_t[]> filtered(new std::uint8_t[filteredSize]);
    adviseHugePages(filtered.get(), filteredSize);
    // Rows [y0, y1): each row's filter reads only its own pixels and the row above, so bands of
    // rows are filtered independently (on the pool's threads) with the bytes of one pass.
    auto filterBand = [&](std::size_t y0, std::size_t y1) {
        std::vector<std::uint8_t> rows(2 * n, 0), trial(level == 0 ? 0 : 4 * n);
        std::uint8_t* row = rows.data();
        std::uint8_t* prev = rows.data() + n;  // zeros above the first row
        auto unpack = [&](std::size_t y, std::uint8_t* to) {
            const Rgba8* px = image.top + std::ptrdiff_t(y) * image.stride;
            for (std::size_t x = 0; x < w; ++x) {
                to[kBpp * x] = channel(px[x], 0);
                to[kBpp * x + 1] = channel(px[x], 1);
                to[kBpp * x + 2] = channel(px[x], 2);
            }
        };
        if (y0 > 0 && level != 0) unpack(y0 - 1, prev);
        for (std::size_t y = y0; y < y1; ++y) {
            unpack(y, row);
            std::uint8_t* out = &filtered[y * (n + 1)];
            if (level == 0) {  // stored: no filter either
                out[0] = kNone;
                std::copy_n(row, n, out + 1);
            } else {
                filterRow(row, prev, n, out, trial.data());
            }
            std::swap(row, prev);
        }
    };
    // Bands of at least 64 rows (a smaller image is filtered in one).
    const int bands = pool ? int(std::min<std::size_t>(std::size_t(4 * pool->size()), (h + 63) / 64)) : 1;
    if (bands <= 1) {
        filterBand(0, h);
    } else {
        pool->parallelFor(bands, [&](int b, int) {
            filterBand(h * std::size_t(b) / std::size_t(bands), h * std::size_t(b + 1) / std::size_t(bands));
        });
    }
    std::vector<std::uint8_t> z;
    detail::zlibCompress(filtered.get(), filteredSize, level, z);

    std::string out("\x89PNG\r\n\x1a\n", 8);
    out.reserve(8 + 25 + (12 + z.size()) + 12);
    std::uint8_t ihdr[13] = {};
    for (int i = 0; i < 4; ++i) {
        ihdr[i] = std::uint8_t(std::uint32_t(image.width) >> (24 - 8 * i));
        ihdr[4 + i] = std::uint8_t(std::uint32_t(image.height) >> (24 - 8 * i));
    }
    ihdr[8] = 8;  // bit depth
    ihdr[9] = 2;  // colour type: RGB (compression, filter method and interlace: 0)
    chunk(out, "IHDR", ihdr, sizeof ihdr);
    chunk(out, "IDAT", z.data(), z.size());
    chunk(out, "IEND", nullptr, 0);
    return out;
}

}  // namespace prism
