// Image writers and readers (PNG read through stb, written by png_write.cpp; PPM and PFM by
// hand), all atomic.
#include "prism/image/image_io.h"

#include <algorithm>
#include <bit>
#include <cctype>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <type_traits>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "prism/util/error.h"
#include "prism/util/input_file.h"
#include "prism/util/path.h"
#include "prism/util/temp_files.h"

// The implementation lives in Debian's libstb (linked through pkg-config). PNG files are
// written by encodePng (png_write.cpp, libdeflate).
#include <stb/stb_image.h>

namespace prism {

namespace fs = std::filesystem;

void writeFileAtomic(const std::string& path, const std::string& bytes) { writeFileAtomic(path, {std::string_view(bytes)}); }

void writeFileAtomic(const std::string& path, std::initializer_list<std::string_view> pieces) {
    if (path.empty()) throw Error("output path is empty");
    const fs::path target(path);
    const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) throw Error(path + ": the folder " + dir.string() + " does not exist");
    if (fs::is_directory(target, ec)) throw Error(path + ": is a folder, not a file");
    // The file is replaced by a rename: never do that to a device, a pipe or a socket.
    if (fs::exists(target, ec) && !fs::is_regular_file(target, ec))
        throw Error(path + ": exists and is not a regular file; prism replaces only regular files");
    // A unique temporary file beside the target, removed on SIGINT/SIGTERM (temp_files.h).
    struct Tracked {
        int slot = -1;
        ~Tracked() { untrackTempFile(slot); }
    } tracked;
    std::string name;
    const int fd = createTempFileBeside(path, "", name, tracked.slot);
    for (const std::string_view bytes : pieces) {
        std::size_t written = 0;
        while (written < bytes.size()) {
            const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
            if (n < 0) {
                if (errno == EINTR) continue;
                const std::string why = std::strerror(errno);
                ::close(fd);
                ::unlink(name.c_str());
                throw Error(path + ": write failed: " + why);
            }
            written += std::size_t(n);
        }
    }
    // mkstemp creates the file 0600; give it the permissions a normal new file gets.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    if (::fchmod(fd, 0666 & ~mask) != 0 || ::close(fd) != 0) {
        ::unlink(name.c_str());
        throw Error(path + ": write failed: " + std::strerror(errno));
    }
    if (std::rename(name.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        ::unlink(name.c_str());
        throw Error(path + ": cannot move the finished file into place: " + why);
    }
}

Image8 toImage(const Framebuffer& fb) {
    Image8 img{fb.width, fb.height, std::vector<Rgba8>(fb.color.size())};
    for (int y = 0; y < fb.height; ++y)
        std::memcpy(&img.pixels[std::size_t(fb.height - 1 - y) * std::size_t(fb.width)],
                    &fb.color[fb.index(0, y)], sizeof(Rgba8) * std::size_t(fb.width));
    return img;
}

void encodeSrgb(Image8& img) {
    std::uint8_t lut[256];
    for (int i = 0; i < 256; ++i) {
        const float v = float(i) / 255.0f;
        const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        lut[i] = std::uint8_t(std::lround(std::clamp(e, 0.0f, 1.0f) * 255.0f));
    }
    for (Rgba8& px : img.pixels)
        px = packRgba8(lut[channel(px, 0)], lut[channel(px, 1)], lut[channel(px, 2)], channel(px, 3));
}

Image8View view(const Image8& image) {
    return {image.pixels.empty() ? nullptr : image.pixels.data(), image.width, image.height, image.width};
}

Image8View colorView(const Framebuffer& fb) {
    if (fb.width <= 0 || fb.height <= 0 || fb.color.size() != std::size_t(fb.width) * std::size_t(fb.height)) return {};
    return {&fb.color[fb.index(0, fb.height - 1)], fb.width, fb.height, -std::ptrdiff_t(fb.width)};
}

std::string encodePng(const Image8& image, int level) {
    if (image.pixels.size() != std::size_t(std::max(image.width, 0)) * std::size_t(std::max(image.height, 0)))
        throw Error("PNG: the image has " + std::to_string(image.pixels.size()) + " pixels, not " +
                    std::to_string(image.width) + " x " + std::to_string(image.height));
    return encodePng(view(image), level);
}

std::string encodeImage(const std::string& path, const Image8View& image, int pngLevel, ThreadPool* pool) {
    if (image.width <= 0 || image.height <= 0 || !image.top) throw Error(path + ": the image is empty");
    const std::string ext = lowerExtension(path);
    if (ext == ".png") {
        try {
            return encodePng(image, pngLevel, pool);
        } catch (const Error& e) {
            throw Error(path + ": " + e.what());
        }
    }
    if (ext == ".ppm") {
        std::string bytes = "P6\n" + std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
        bytes.reserve(bytes.size() + std::size_t(image.width) * std::size_t(image.height) * 3);
        for (int y = 0; y < image.height; ++y) {
            const Rgba8* row = image.top + std::ptrdiff_t(y) * image.stride;
            for (int x = 0; x < image.width; ++x)
                for (int c = 0; c < 3; ++c) bytes.push_back(char(channel(row[x], c)));
        }
        return bytes;
    }
    throw Error(path + ": unknown image format '" + ext + "' (use .png or .ppm)");
}

void writeImage(const std::string& path, const Image8View& image, int pngLevel) {
    writeFileAtomic(path, encodeImage(path, image, pngLevel));
}

void writeImage(const std::string& path, const Image8& image, int pngLevel) {
    if (image.pixels.size() != std::size_t(std::max(image.width, 0)) * std::size_t(std::max(image.height, 0)))
        throw Error(path + ": the image has " + std::to_string(image.pixels.size()) + " pixels, not " +
                    std::to_string(image.width) + " x " + std::to_string(image.height));
    writeImage(path, view(image), pngLevel);
}

namespace {
/// Writes a PFM with `channels` = 1 ("Pf") or 3 ("PF") floats a pixel, its header then the
/// `count` floats straight from `values`. Scale -1 means little-endian (prism's targets are);
/// rows run bottom to top.
void writePfmFloats(const std::string& path, int width, int height, int channels, const float* values, std::size_t count) {
    static_assert(std::endian::native == std::endian::little, "PFM files are written little-endian");
    if (lowerExtension(path) != ".pfm") throw Error(path + ": PFM images are written as .pfm");
    if (width <= 0 || height <= 0) throw Error(path + ": the image is empty");
    if (count != std::size_t(width) * std::size_t(height) * std::size_t(channels)) throw Error(path + ": PFM size mismatch");
    const std::string header = std::string(channels == 3 ? "PF" : "Pf") + "\n" + std::to_string(width) + " " +
                               std::to_string(height) + "\n-1.0\n";
    writeFileAtomic(path, {header, std::string_view(reinterpret_cast<const char*>(values), count * sizeof(float))});
}
}  // namespace

void writePfm(const std::string& path, int width, int height, const std::vector<float>& values) {
    writePfmFloats(path, width, height, 1, values.data(), values.size());
}

void writePfm3(const std::string& path, int width, int height, const std::vector<float>& values) {
    writePfmFloats(path, width, height, 3, values.data(), values.size());
}

Rgba8 idFalseColor(std::int32_t id) {
    // The "lowbias32" integer finalizer: one id step changes about half the bits.
    std::uint32_t x = std::uint32_t(id);
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    auto hashed = [&](int i) { return std::uint8_t(48 + ((x >> (8 * i)) & 0xffu) * 192u / 255u); };
    // Green steps by 97 of 192 levels per id, so consecutive ids (neighbouring triangles of a
    // mesh, mostly) always differ by at least 95 in it; red and blue come from the hash.
    const auto green = std::uint8_t(48 + (std::uint64_t(std::uint32_t(id)) * 97u) % 192u);
    return packRgba8(hashed(0), green, hashed(1));
}

namespace {
/// An 8-bit image of a framebuffer plane in file order (row 0 at the top), pixel by pixel.
template <typename F>
Image8 planeImage(const Framebuffer& fb, F&& colorOf) {
    Image8 img{fb.width, fb.height, std::vector<Rgba8>(std::size_t(fb.width) * std::size_t(fb.height))};
    for (int y = 0; y < fb.height; ++y)
        for (int x = 0; x < fb.width; ++x)
            img.pixels[std::size_t(fb.height - 1 - y) * std::size_t(fb.width) + std::size_t(x)] = colorOf(fb.index(x, y));
    return img;
}

/// Checks an AOV file's extension and that the plane was rendered; true for PFM, false for PNG.
bool aovIsPfm(const std::string& path, bool present, const char* what, const char* setting) {
    const std::string ext = lowerExtension(path);
    if (ext != ".pfm" && ext != ".png")
        throw Error(path + ": the " + std::string(what) + " AOV is written as .pfm or .png, not '" + ext + "'");
    if (!present)
        throw Error(path + ": no " + std::string(what) + " AOV was rendered (set RenderSettings::" + setting + ")");
    return ext == ".pfm";
}

std::uint8_t unit8(float v) { return std::uint8_t(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); }
}  // namespace

void writeNormalAov(const std::string& path, const Framebuffer& fb, int pngLevel) {
    if (aovIsPfm(path, !fb.normal.empty(), "normal", "wantNormal")) {
        // The plane as it is: three floats a pixel, no copy.
        static_assert(sizeof(Vec3) == 3 * sizeof(float) && std::is_standard_layout_v<Vec3>);
        writePfmFloats(path, fb.width, fb.height, 3, &fb.normal.data()->x, fb.normal.size() * 3);
        return;
    }
    writeImage(path, normalAovImage(fb), pngLevel);
}

Image8 normalAovImage(const Framebuffer& fb) {
    if (fb.normal.empty()) throw Error("the normal AOV was not rendered (RenderSettings::wantNormal)");
    return planeImage(fb, [&](std::size_t i) {
        const Vec3& n = fb.normal[i];
        if (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f) return packRgba8(0, 0, 0);
        return packRgba8(unit8(0.5f + 0.5f * n.x), unit8(0.5f + 0.5f * n.y), unit8(0.5f + 0.5f * n.z));
    });
}

void writeUvAov(const std::string& path, const Framebuffer& fb, int pngLevel) {
    if (aovIsPfm(path, !fb.uv.empty(), "uv", "wantUv")) {
        std::vector<float> v(fb.uv.size() * 3);
        for (std::size_t i = 0; i < fb.uv.size(); ++i) v[3 * i] = fb.uv[i].x, v[3 * i + 1] = fb.uv[i].y, v[3 * i + 2] = 0;
        writePfm3(path, fb.width, fb.height, v);
        return;
    }
    writeImage(path, uvAovImage(fb), pngLevel);
}

Image8 uvAovImage(const Framebuffer& fb) {
    if (fb.uv.empty()) throw Error("the uv AOV was not rendered (RenderSettings::wantUv)");
    return planeImage(fb, [&](std::size_t i) {
        const Vec2& t = fb.uv[i];
        if (!std::isfinite(t.x) || !std::isfinite(t.y)) return packRgba8(0, 0, 0);
        return packRgba8(unit8(t.x - std::floor(t.x)), unit8(t.y - std::floor(t.y)), 0);
    });
}

void writeTriangleIdAov(const std::string& path, const Framebuffer& fb, int pngLevel) {
    if (aovIsPfm(path, !fb.triangleId.empty(), "triangle id", "wantTriangleId")) {
        std::vector<float> v(fb.triangleId.size());
        for (std::size_t i = 0; i < v.size(); ++i) {
            const std::int32_t id = fb.triangleId[i];
            if (id >= Framebuffer::kAovMaxExactId)
                throw Error(path + ": triangle id " + std::to_string(id) + " is over 2^24 = 16777216, beyond which a "
                            "float does not hold every integer; write the id AOV as .png or draw fewer triangles");
            v[i] = float(id);
        }
        writePfm(path, fb.width, fb.height, v);
        return;
    }
    writeImage(path, triangleIdAovImage(fb), pngLevel);
}

Image8 triangleIdAovImage(const Framebuffer& fb) {
    if (fb.triangleId.empty()) throw Error("the triangle id AOV was not rendered (RenderSettings::wantTriangleId)");
    return planeImage(fb, [&](std::size_t i) {
        const std::int32_t id = fb.triangleId[i];
        if (id == Framebuffer::kAovNoPrimitive) return packRgba8(0, 0, 0);
        if (id == Framebuffer::kAovLine) return packRgba8(255, 255, 255);
        return idFalseColor(id);
    });
}

namespace {
std::string readWholeFile(const std::string& path) {
    return readInputFile(path, kDefaultMaxInputBytes, "");
}
}  // namespace

std::uint64_t textureBytes(int width, int height) {
    std::uint64_t w = std::uint64_t(std::max(width, 1)), h = std::uint64_t(std::max(height, 1));
    std::uint64_t total = 4 * w * h;  // the decoded image
    for (;;) {                        // the mip chain, level 0 down to 1 x 1
        total += 4 * w * h;
        if (w == 1 && h == 1) break;
        w = std::max<std::uint64_t>(w / 2, 1);
        h = std::max<std::uint64_t>(h / 2, 1);
    }
    return total;
}

void TextureBudget::charge(const std::string& name, int width, int height) {
    const std::uint64_t cost = textureBytes(width, height);
    if (cost > maxBytes || used > maxBytes - cost)
        throw Error(name + ": a " + std::to_string(width) + " x " + std::to_string(height) + " texture takes " +
                    std::to_string(cost) + " bytes (decoded, with its mipmaps); with the " + std::to_string(used) +
                    " bytes of textures before it that is over the texture memory limit of " + std::to_string(maxBytes) +
                    " bytes (prism render --max-texture-bytes raises it)");
    used += cost;
}

Image8 readImage(const std::string& path, int maxSize, TextureBudget* budget) {
    return decodeImage(readWholeFile(path), path, maxSize, budget);
}

Image8 decodeImage(std::string_view bytes, const std::string& name, int maxSize, TextureBudget* budget) {
    if (bytes.empty()) throw Error(name + ": the image is empty (0 bytes)");
    if (bytes.size() > std::size_t(std::numeric_limits<int>::max()))
        throw Error(name + ": too large to be an image (" + std::to_string(bytes.size()) + " bytes)");
    auto overLimit = [&](std::uint64_t width, std::uint64_t height) {
        throw Error(name + ": the image is " + std::to_string(width) + " x " + std::to_string(height) +
                    " pixels, over the limit of " + std::to_string(maxSize) +
                    " per side (the texture size limit; prism render --max-texture-size raises it)");
    };
    // The header first: a bogus or huge size is refused before anything is allocated. A PNG's
    // size is read here from its IHDR chunk, because stb_image rejects a header over 2^30 bytes
    // of pixels only as an "unknown image type".
    static constexpr unsigned char kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (bytes.size() >= 24 && std::memcmp(bytes.data(), kPngSignature, 8) == 0 && bytes.compare(12, 4, "IHDR") == 0) {
        auto be32 = [&](std::size_t at) {
            std::uint64_t v = 0;
            for (std::size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
            return v;
        };
        const std::uint64_t pw = be32(16), ph = be32(20);
        if (pw > std::uint64_t(maxSize) || ph > std::uint64_t(maxSize)) overLimit(pw, ph);
    }
    // A binary PPM/PGM's maxval: stb_image divides by it without a check, so a maxval of 0 (or
    // over the format's 65535) is refused here.
    if (bytes.size() >= 3 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '6') &&
        std::isspace(static_cast<unsigned char>(bytes[2]))) {
        std::size_t at = 2;
        std::string fields[3];
        for (std::string& f : fields) {
            for (;;) {
                while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
                if (at < bytes.size() && bytes[at] == '#') {
                    while (at < bytes.size() && bytes[at] != '\n') ++at;
                    continue;
                }
                break;
            }
            while (at < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[at])) && f.size() < 12) f += bytes[at++];
        }
        const long long maxval = fields[2].empty() ? -1 : std::stoll(fields[2]);
        if (maxval < 1 || maxval > 65535)
            throw Error(name + ": a PPM/PGM maxval of " + (fields[2].empty() ? std::string("(none)") : fields[2]) +
                        "; it must be in [1, 65535]");
    }
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    int w = 0, h = 0, n = 0;
    if (!stbi_info_from_memory(data, int(bytes.size()), &w, &h, &n))
        throw Error(name + ": cannot decode the image: " + stbi_failure_reason());
    if (w <= 0 || h <= 0) throw Error(name + ": the image is " + std::to_string(w) + " x " + std::to_string(h) + " pixels");
    if (w > maxSize || h > maxSize) overLimit(std::uint64_t(w), std::uint64_t(h));
    if (budget) budget->charge(name, w, h);  // before a pixel is decoded
    stbi_uc* pixels = stbi_load_from_memory(data, int(bytes.size()), &w, &h, &n, 4);
    if (!pixels) throw Error(name + ": cannot decode the image: " + stbi_failure_reason());
    Image8 img{w, h, std::vector<Rgba8>(std::size_t(w) * std::size_t(h))};
    std::memcpy(img.pixels.data(), pixels, img.pixels.size() * 4);
    stbi_image_free(pixels);
    return img;
}

bool looksLikePfm(std::string_view bytes) {
    return bytes.size() >= 3 && bytes[0] == 'P' && (bytes[1] == 'f' || bytes[1] == 'F') &&
           std::isspace(static_cast<unsigned char>(bytes[2]));
}

FloatImage decodePfm(std::string_view bytes, const std::string& name) {
    if (!looksLikePfm(bytes)) throw Error(name + ": not a PFM file (it does not start with 'Pf' or 'PF')");
    FloatImage img;
    img.channels = bytes[1] == 'F' ? 3 : 1;
    // The header: magic, width, height, scale, each followed by white space (one after the scale).
    std::size_t at = 2;
    auto token = [&](const char* what) {
        while (at < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
        const std::size_t start = at;
        while (at < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[at]))) ++at;
        if (start == at || at >= bytes.size()) throw Error(name + ": PFM header: the " + std::string(what) + " is missing");
        return std::string(bytes.substr(start, at - start));
    };
    auto integer = [&](const char* what) {
        const std::string t = token(what);
        long long v = 0;
        const auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size() || v <= 0 || v > 1 << 20)
            throw Error(name + ": PFM header: the " + what + " '" + t + "' is not a size in [1, 1048576]");
        return int(v);
    };
    img.width = integer("width");
    img.height = integer("height");
    const std::string scaleText = token("scale");
    // strtod, not from_chars: the WebAssembly build's standard library has no floating from_chars.
    char* scaleEnd = nullptr;
    const double scaleValue = std::strtod(scaleText.c_str(), &scaleEnd);
    if (scaleEnd != scaleText.c_str() + scaleText.size() || scaleValue == 0 || !std::isfinite(scaleValue))
        throw Error(name + ": PFM header: the scale '" + scaleText + "' is not a non-zero number");
    if (scaleValue > 0) throw Error(name + ": a big-endian PFM (positive scale); prism reads little-endian PFM files");
    ++at;  // the one white space character after the scale
    const std::size_t count = std::size_t(img.width) * std::size_t(img.height) * std::size_t(img.channels);
    if (bytes.size() - at != count * sizeof(float))
        throw Error(name + ": PFM data is " + std::to_string(bytes.size() - at) + " bytes, expected " +
                    std::to_string(count * sizeof(float)) + " for " + std::to_string(img.width) + " x " +
                    std::to_string(img.height) + " x " + std::to_string(img.channels) + " floats" +
                    (bytes.size() - at < count * sizeof(float) ? " (truncated)" : ""));
    img.values.resize(count);
    std::memcpy(img.values.data(), bytes.data() + at, count * sizeof(float));
    return img;
}

namespace {
std::vector<float> readPfmChannels(const std::string& path, int& width, int& height, int channels) {
    FloatImage img = decodePfm(readWholeFile(path), path);
    if (img.channels != channels)
        throw Error(path + (channels == 3 ? ": not a three-channel PFM file (\"PF\")" : ": not a one-channel PFM file (\"Pf\")"));
    width = img.width;
    height = img.height;
    return std::move(img.values);
}
}  // namespace

std::vector<float> readPfm(const std::string& path, int& width, int& height) {
    return readPfmChannels(path, width, height, 1);
}

std::vector<float> readPfm3(const std::string& path, int& width, int& height) {
    return readPfmChannels(path, width, height, 3);
}

}  // namespace prism
