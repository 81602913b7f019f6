// prism/image/image_io.h -- image files in and out. Every writer is atomic: it writes a
// temporary file beside the target and renames it into place, so a failed write never leaves a
// truncated file or destroys an existing one.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "prism/image/framebuffer.h"

namespace prism {

class ThreadPool;  // prism/util/parallel.h

/// An 8-bit RGBA image in file order: row 0 is the top.
struct Image8 {
    int width = 0, height = 0;
    std::vector<Rgba8> pixels;
};

/// The framebuffer's colour in file order (flipped so row 0 is the top).
Image8 toImage(const Framebuffer& fb);

/// The sRGB transfer function applied to the 8-bit colour channels (alpha kept), in place: for
/// viewers that expect sRGB-encoded files, where prism's colours (as OpenGL's) are linear
/// (`prism render --gamma`).
void encodeSrgb(Image8& image);

/// A read-only view of 8-bit RGBA rows in file order: row y (0 = the top) starts at
/// `top + y * stride` pixels. A Framebuffer's colour (bottom row first) is viewed in place with a
/// negative stride (colorView), so it is encoded without a flipped copy.
struct Image8View {
    const Rgba8* top = nullptr;
    int width = 0, height = 0;
    std::ptrdiff_t stride = 0;
};
Image8View view(const Image8& image);
/// The framebuffer's colour in file order, without a copy (valid while `fb` lives unchanged).
Image8View colorView(const Framebuffer& fb);

/// The compression levels of PNG files: libdeflate's, 0 (stored) to 12 (smallest, slowest).
inline constexpr int kMaxPngLevel = 12;
/// The level used unless one is asked for (`prism render --png-level`), chosen by measurement
/// (docs/PERFORMANCE.md, "PNG encoding"): the fastest level; higher ones shrink a rendered
/// image's file by a few per cent for twice the time and more.
inline constexpr int kDefaultPngLevel = 2;
/// The image as a PNG file's bytes: 8-bit RGB (alpha dropped: prism's pixels are opaque),
/// adaptive row filters (none at level 0), one zlib stream compressed by libdeflate at `level`.
/// Throws prism::Error for an empty image or a level outside 0..kMaxPngLevel. With a pool, the
/// rows are filtered in bands on its threads (the same bytes).
std::string encodePng(const Image8View& image, int level = kDefaultPngLevel, ThreadPool* pool = nullptr);
std::string encodePng(const Image8& image, int level = kDefaultPngLevel);
/// The bytes of an image file, PNG or PPM chosen by the extension of `path` (.png, .ppm).
std::string encodeImage(const std::string& path, const Image8View& image, int pngLevel = kDefaultPngLevel,
                        ThreadPool* pool = nullptr);

/// Writes PNG or PPM, chosen by the extension (.png, .ppm). Throws prism::Error.
void writeImage(const std::string& path, const Image8& image, int pngLevel = kDefaultPngLevel);
void writeImage(const std::string& path, const Image8View& image, int pngLevel = kDefaultPngLevel);
/// Writes a one-channel PFM ("Pf", little-endian, rows bottom to top as the format says).
/// `values` are width * height floats, bottom row first (a Framebuffer's order).
void writePfm(const std::string& path, int width, int height, const std::vector<float>& values);
/// Writes a three-channel PFM ("PF", little-endian, rows bottom to top): `values` are
/// width * height RGB triples, bottom row first.
void writePfm3(const std::string& path, int width, int height, const std::vector<float>& values);

// The AOV files (Framebuffer::normal, uv, triangleId), by extension; each throws prism::Error if
// the framebuffer lacks the plane. All rows bottom to top in PFM, top to bottom in PNG.
/// .pfm: three channels, the normal (0, 0, 0 where nothing was drawn). .png: 8-bit
/// 0.5 + 0.5 n per channel for viewing, black where nothing was drawn or n = 0.
void writeNormalAov(const std::string& path, const Framebuffer& fb, int pngLevel = kDefaultPngLevel);
/// .pfm: three channels (u, v, 0), NaN in u and v where there are none. .png: (fract(u),
/// fract(v), 0) in 8 bits (so repeating coordinates show their tiling), black where none.
void writeUvAov(const std::string& path, const Framebuffer& fb, int pngLevel = kDefaultPngLevel);
/// .pfm: one channel, the id as a float (exact: ids of 2^24 and more are refused with an error,
/// a float cannot hold them all); -1 where nothing was drawn, -2 on lines. .png: a false colour
/// per id (idFalseColor), black where nothing was drawn, white on lines.
void writeTriangleIdAov(const std::string& path, const Framebuffer& fb, int pngLevel = kDefaultPngLevel);
/// The id AOV's PNG colour: red and blue from a hash of the id, green stepping by 97 of 192
/// levels per id, so consecutive ids always differ visibly; every channel is in [48, 240], so
/// no id is black (the background) or white (lines).
Rgba8 idFalseColor(std::int32_t id);
/// The PNG forms of the three AOVs as images in memory (row 0 at the top), for a viewer that
/// shows them without a file (the web page); each throws prism::Error if the plane is missing.
Image8 normalAovImage(const Framebuffer& fb);
Image8 uvAovImage(const Framebuffer& fb);
Image8 triangleIdAovImage(const Framebuffer& fb);

/// The texture memory a render may use by default (`prism render --max-texture-bytes`): a
/// 4096 x 4096 texture takes 149 MiB (its decoded RGBA8 image and mip chain), an 8000 x 8000
/// one 570 MiB, over it.
inline constexpr std::uint64_t kDefaultMaxTextureBytes = std::uint64_t(256) << 20;  // 256 MiB

/// What a texture of width x height texels costs, counted before it is decoded: the decoded
/// RGBA8 image (4 bytes a texel) plus its complete mip chain (4 bytes a texel per level).
std::uint64_t textureBytes(int width, int height);

/// Texture memory counted against a limit, image by image, before each is decoded or built. One
/// budget serves one render (every texture of its scene, its mesh files and flags).
struct TextureBudget {
    std::uint64_t maxBytes = kDefaultMaxTextureBytes;
    std::uint64_t used = 0;
    /// Adds textureBytes(width, height); throws prism::Error naming `name`, the sizes and the
    /// limit when the total would exceed maxBytes (nothing is added then).
    void charge(const std::string& name, int width, int height);
};

/// The largest width or height readImage accepts by default: a texture is decoded to RGBA8 and
/// its mip chain is built in float (16 bytes a texel), so 8192 x 8192 costs about 1.3 GiB.
inline constexpr int kDefaultMaxImageSize = 8192;
/// Reads a PNG (or anything stb_image reads) as 8-bit RGBA. Throws prism::Error, also when
/// the header announces a width or height over maxSize (checked before decoding).
/// With a budget, the image's textureBytes are charged from its header, before decoding.
Image8 readImage(const std::string& path, int maxSize = kDefaultMaxImageSize, TextureBudget* budget = nullptr);
/// The same for an encoded image already in memory (a PNG or JPEG embedded in a glTF file), with
/// the same checks and limits; `name` starts every error message ("model.glb: images[0]").
Image8 decodeImage(std::string_view bytes, const std::string& name, int maxSize = kDefaultMaxImageSize,
                   TextureBudget* budget = nullptr);
/// A PFM image in memory: one ("Pf") or three ("PF") float channels per pixel, rows bottom to
/// top as the format stores them.
struct FloatImage {
    int width = 0, height = 0, channels = 1;
    std::vector<float> values;  ///< width * height * channels
};
/// True when `bytes` start like a PFM file ("Pf" or "PF" and a white space).
bool looksLikePfm(std::string_view bytes);
/// Decodes a little-endian PFM of one or three channels; `name` starts every error message.
/// Throws prism::Error for a bad header, a big-endian file or truncated data.
FloatImage decodePfm(std::string_view bytes, const std::string& name);
/// Reads a one-channel PFM, bottom row first.
std::vector<float> readPfm(const std::string& path, int& width, int& height);
/// Reads a three-channel little-endian PFM ("PF"): width * height triples, bottom row first.
std::vector<float> readPfm3(const std::string& path, int& width, int& height);

/// Writes `bytes` to `path` atomically (temporary file beside it, then rename).
void writeFileAtomic(const std::string& path, const std::string& bytes);
/// The same for a file made of several pieces, written one after the other straight from where
/// they are (a PFM's header and the framebuffer's plane: no copy of the plane).
void writeFileAtomic(const std::string& path, std::initializer_list<std::string_view> pieces);

}  // namespace prism
