// prism/image/image_io.h -- image files in and out. Every writer is atomic: it writes a
// temporary file beside the target and renames it into place, so a failed write never leaves a
// truncated file or destroys an existing one.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "prism/image/framebuffer.h"

namespace prism {

/// An 8-bit RGBA image in file order: row 0 is the top.
struct Image8 {
    int width = 0, height = 0;
    std::vector<Rgba8> pixels;
};

/// The framebuffer's colour in file order (flipped so row 0 is the top).
Image8 toImage(const Framebuffer& fb);

/// Writes PNG or PPM, chosen by the extension (.png, .ppm). Throws prism::Error.
void writeImage(const std::string& path, const Image8& image);
/// Writes a one-channel PFM ("Pf", little-endian, rows bottom to top as the format says).
/// `values` are width * height floats, bottom row first (a Framebuffer's order).
void writePfm(const std::string& path, int width, int height, const std::vector<float>& values);
/// The largest width or height readImage accepts by default: a texture is decoded to RGBA8 and
/// its mip chain is built in float (16 bytes a texel), so 8192 x 8192 costs about 1.3 GiB.
inline constexpr int kDefaultMaxImageSize = 8192;
/// Reads a PNG (or anything stb_image reads) as 8-bit RGBA. Throws prism::Error, also when
/// the header announces a width or height over maxSize (checked before decoding).
Image8 readImage(const std::string& path, int maxSize = kDefaultMaxImageSize);
/// The same for an encoded image already in memory (a PNG or JPEG embedded in a glTF file), with
/// the same checks and limits; `name` starts every error message ("model.glb: images[0]").
Image8 decodeImage(std::string_view bytes, const std::string& name, int maxSize = kDefaultMaxImageSize);
/// Reads a one-channel PFM, bottom row first.
std::vector<float> readPfm(const std::string& path, int& width, int& height);

/// Writes `bytes` to `path` atomically (temporary file beside it, then rename).
void writeFileAtomic(const std::string& path, const std::string& bytes);

}  // namespace prism
