// The implementations of Debian's header-only libraries, which the native build links from
// Debian's shared libraries (libstb, libtinyobjloader) and the wasm build compiles here.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>

#include <cstdlib>
#include <cstring>

#include "image/deflate.h"
#include "prism/util/error.h"

// The PNG writer's compression back end (src/image/deflate.h) in the wasm build: stb's zlib, as
// Debian has no libdeflate for wasm (the native build uses libdeflate, src/image/deflate.cpp).
// Same pixels, other bytes; the page itself writes no PNG file.
namespace prism::detail {

void zlibCompress(const std::uint8_t* data, std::size_t size, int level, std::vector<std::uint8_t>& out) {
    if (size > std::size_t(0x7fffffff)) throw Error("PNG: the image is too large for this build's compressor");
    int n = 0;
    unsigned char* z = stbi_zlib_compress(const_cast<unsigned char*>(data), int(size), &n, level);
    if (!z) throw Error("PNG: compression failed");
    out.assign(z, z + n);
    std::free(z);
}

std::uint32_t crc32(std::uint32_t crc, const void* data, std::size_t size) {
    const auto* p = static_cast<const std::uint8_t*>(data);
    crc = ~crc;
    for (std::size_t i = 0; i < size; ++i) {
        crc ^= p[i];
        for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

}  // namespace prism::detail
