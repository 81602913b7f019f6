// src/image/deflate.h -- the compression back end of the PNG writer (png_write.cpp), internal:
// libdeflate in the native build (deflate.cpp), stb's zlib in the WebAssembly build
// (web/src/third_party.cpp), where Debian has no libdeflate for wasm.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace prism::detail {

/// `data` as one zlib stream (RFC 1950) at `level` (0..kMaxPngLevel, libdeflate's scale) into
/// `out` (resized to the stream's length). Throws prism::Error if compression fails.
void zlibCompress(const std::uint8_t* data, std::size_t size, int level, std::vector<std::uint8_t>& out);

/// The CRC-32 of PNG chunks (ISO 3309, as zlib's crc32), continued from `crc` (0 to start).
std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size);

}  // namespace prism::detail
