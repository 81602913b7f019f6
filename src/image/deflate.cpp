// src/image/deflate.cpp -- the PNG writer's zlib streams and CRCs through libdeflate
// (src/image/deflate.h). The WebAssembly build replaces this file (web/CMakeLists.txt).
#include "image/deflate.h"

#include <libdeflate.h>

#include <memory>
#include <new>

#include "prism/util/error.h"

namespace prism::detail {

namespace {
struct CompressorDeleter {
    void operator()(libdeflate_compressor* c) const { libdeflate_free_compressor(c); }
};
}  // namespace

void zlibCompress(const std::uint8_t* data, std::size_t size, int level, std::vector<std::uint8_t>& out) {
    const std::unique_ptr<libdeflate_compressor, CompressorDeleter> compressor(libdeflate_alloc_compressor(level));
    if (!compressor) throw std::bad_alloc();
    // Into uninitialized storage of the bound's size (6 MiB for a 1080p frame, of which a
    // rendered image uses a few percent): only the pages written are touched, then the stream is
    // copied out at its size.
    const std::size_t bound = libdeflate_zlib_compress_bound(compressor.get(), size);
    const std::unique_ptr<std::uint8_t[]> buffer(new std::uint8_t[bound]);
    const std::size_t n = libdeflate_zlib_compress(compressor.get(), data, size, buffer.get(), bound);
    if (n == 0) throw Error("PNG: compression failed");
    out.assign(buffer.get(), buffer.get() + n);
}

std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size) {
    return std::uint32_t(libdeflate_crc32(crc, data, size));
}

}  // namespace prism::detail
