// Textures: construction from images, the box-filtered mip chain, procedural patterns.
// Sampling lives in texture_sample.cpp.
#include "prism/shading/texture.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "prism/util/error.h"

namespace prism {

namespace {

// ---- colour-space tables -----------------------------------------------------------------------

float srgbToLinear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}
float linearToSrgb(float c) {
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
}

struct DecodeTables {
    std::array<float, 256> linear{}, srgb{};
    DecodeTables() {
        for (int i = 0; i < 256; ++i) {
            linear[std::size_t(i)] = float(i) / 255.0f;
            srgb[std::size_t(i)] = srgbToLinear(float(i) / 255.0f);
        }
    }
};
const DecodeTables& tables() {
    static const DecodeTables t;
    return t;
}
const float* tableFor(ColorSpace space) {
    return space == ColorSpace::Srgb ? tables().srgb.data() : tables().linear.data();
}

std::uint8_t quantize01(float v) {
    const float c = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
    return std::uint8_t(int(c * 255.0f + 0.5f));  // round half up (c >= 0)
}

/// A level as linear floats, 4 per texel (the working format of the mip filter).
struct FloatLevel {
    int width = 0, height = 0;
    std::vector<float> v;
};

FloatLevel toFloat(const TextureLevel& l, ColorSpace space) {
    const float* lut = tableFor(space);
    FloatLevel f{l.width, l.height, std::vector<float>(l.texels.size() * 4)};
    for (std::size_t i = 0; i < l.texels.size(); ++i) {
        const Rgba8 c = l.texels[i];
        f.v[4 * i + 0] = lut[c & 0xffu];
        f.v[4 * i + 1] = lut[(c >> 8) & 0xffu];
        f.v[4 * i + 2] = lut[(c >> 16) & 0xffu];
        f.v[4 * i + 3] = float((c >> 24) & 0xffu) / 255.0f;
    }
    return f;
}

TextureLevel toLevel(const FloatLevel& f, ColorSpace space) {
    TextureLevel l{f.width, f.height, std::vector<Rgba8>(std::size_t(f.width) * std::size_t(f.height))};
    const bool srgb = space == ColorSpace::Srgb;
    for (std::size_t i = 0; i < l.texels.size(); ++i) {
        float c[3] = {f.v[4 * i], f.v[4 * i + 1], f.v[4 * i + 2]};
        if (srgb)
            for (float& x : c) x = linearToSrgb(std::clamp(x, 0.0f, 1.0f));
        l.texels[i] = packRgba8(quantize01(c[0]), quantize01(c[1]), quantize01(c[2]), quantize01(f.v[4 * i + 3]));
    }
    return l;
}

/// The box filter's taps along one axis, n source texels onto m destination texels: destination
/// i covers [i n/m, (i+1) n/m) in source units; each source texel weighs by its overlap.
struct Tap {
    int src;
    float weight;
};
std::vector<std::vector<Tap>> boxTaps(int n, int m) {
    std::vector<std::vector<Tap>> taps(static_cast<std::size_t>(m));
    const double ratio = double(n) / double(m);
    for (int i = 0; i < m; ++i) {
        const double lo = i * ratio, hi = (i + 1) * ratio;
        for (int j = int(std::floor(lo)); j < int(std::ceil(hi)) && j < n; ++j) {
            const double w = std::min(hi, double(j + 1)) - std::max(lo, double(j));
            if (w > 1e-9) taps[std::size_t(i)].push_back({j, float(w / ratio)});
        }
    }
    return taps;
}

FloatLevel downsample(const FloatLevel& src, int dw, int dh) {
    const auto tx = boxTaps(src.width, dw), ty = boxTaps(src.height, dh);
    // Horizontal pass: src.width x src.height -> dw x src.height.
    FloatLevel tmp{dw, src.height, std::vector<float>(std::size_t(dw) * std::size_t(src.height) * 4, 0.0f)};
    for (int y = 0; y < src.height; ++y)
        for (int x = 0; x < dw; ++x)
            for (const Tap& t : tx[std::size_t(x)])
                for (int c = 0; c < 4; ++c)
                    tmp.v[(std::size_t(y) * std::size_t(dw) + std::size_t(x)) * 4 + std::size_t(c)] +=
                        t.weight * src.v[(std::size_t(y) * std::size_t(src.width) + std::size_t(t.src)) * 4 + std::size_t(c)];
    // Vertical pass: dw x src.height -> dw x dh.
    FloatLevel dst{dw, dh, std::vector<float>(std::size_t(dw) * std::size_t(dh) * 4, 0.0f)};
    for (int y = 0; y < dh; ++y)
        for (const Tap& t : ty[std::size_t(y)])
            for (int x = 0; x < dw; ++x)
                for (int c = 0; c < 4; ++c)
                    dst.v[(std::size_t(y) * std::size_t(dw) + std::size_t(x)) * 4 + std::size_t(c)] +=
                        t.weight * tmp.v[(std::size_t(t.src) * std::size_t(dw) + std::size_t(x)) * 4 + std::size_t(c)];
    return dst;
}

Rgba8 packColor(const Vec4& c) { return packRgba8(quantize01(c.x), quantize01(c.y), quantize01(c.z), quantize01(c.w)); }

}  // namespace

// ---- the mip chain -------------------------------------------------------------------------------

std::vector<Vec2i> mipLevelSizes(int width, int height) {
    std::vector<Vec2i> sizes;
    if (width <= 0 || height <= 0) return sizes;
    for (int k = 0;; ++k) {
        const int w = std::max(1, width >> k), h = std::max(1, height >> k);
        sizes.push_back({w, h});
        if (w == 1 && h == 1) break;
    }
    return sizes;
}

TextureLevel boxDownsample(const TextureLevel& src, int dstWidth, int dstHeight, ColorSpace space) {
    PRISM_CHECK(dstWidth > 0 && dstHeight > 0 && dstWidth <= src.width && dstHeight <= src.height);
    return toLevel(downsample(toFloat(src, space), dstWidth, dstHeight), space);
}

Texture Texture::fromTexels(int width, int height, std::vector<Rgba8> bottomRowFirst, ColorSpace space) {
    if (width <= 0 || height <= 0)
        throw Error("texture size " + std::to_string(width) + "x" + std::to_string(height) + " is not positive");
    if (bottomRowFirst.size() != std::size_t(width) * std::size_t(height))
        throw Error("texture data has " + std::to_string(bottomRowFirst.size()) + " texels, not " +
                    std::to_string(width) + "x" + std::to_string(height));
    Texture t;
    t.space_ = space;
    t.lut_ = tableFor(space);
    const auto sizes = mipLevelSizes(width, height);
    t.levels_.reserve(sizes.size());
    t.levels_.push_back({width, height, std::move(bottomRowFirst)});
    // Each level is filtered from the previous one kept in float, so rounding does not accumulate.
    FloatLevel cur = toFloat(t.levels_[0], space);
    for (std::size_t k = 1; k < sizes.size(); ++k) {
        cur = downsample(cur, sizes[k].x, sizes[k].y);
        t.levels_.push_back(toLevel(cur, space));
    }
    return t;
}

Texture Texture::fromImage(const Image8& image, ColorSpace space) {
    std::vector<Rgba8> texels(image.pixels.size());
    const std::size_t w = std::size_t(std::max(image.width, 0));
    for (int j = 0; j < image.height; ++j) {
        const std::size_t srcRow = std::size_t(image.height - 1 - j);  // file row 0 is the top
        for (std::size_t i = 0; i < w; ++i) texels[std::size_t(j) * w + i] = image.pixels[srcRow * w + i];
    }
    return fromTexels(image.width, image.height, std::move(texels), space);
}

Texture Texture::load(const std::string& path, ColorSpace space, int maxSize, TextureBudget* budget) {
    Texture t = fromImage(readImage(path, maxSize, budget), space);
    t.name = path;
    return t;
}

// ---- procedural textures -------------------------------------------------------------------------

Texture checkerTexture(int width, int height, int cellsX, int cellsY, Vec4 a, Vec4 b) {
    if (cellsX <= 0 || cellsY <= 0) throw Error("checker texture needs at least one cell per axis");
    std::vector<Rgba8> texels(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)));
    const Rgba8 ca = packColor(a), cb = packColor(b);
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            // The cell of the texel centre.
            const int cx = int(std::floor((i + 0.5) * cellsX / width));
            const int cy = int(std::floor((j + 0.5) * cellsY / height));
            texels[std::size_t(j) * std::size_t(width) + std::size_t(i)] = ((cx + cy) % 2 == 0) ? ca : cb;
        }
    Texture t = Texture::fromTexels(width, height, std::move(texels));
    t.name = "checker";
    return t;
}

Texture gridTexture(int width, int height, int cellsX, int cellsY, int lineWidth, Vec4 line, Vec4 background) {
    if (cellsX <= 0 || cellsY <= 0) throw Error("grid texture needs at least one cell per axis");
    std::vector<Rgba8> texels(std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0)));
    const Rgba8 cl = packColor(line), cb = packColor(background);
    const double cellW = double(width) / cellsX, cellH = double(height) / cellsY;
    for (int j = 0; j < height; ++j)
        for (int i = 0; i < width; ++i) {
            // Texel offset from the left / bottom edge of its cell.
            const double fx = std::fmod(double(i), cellW), fy = std::fmod(double(j), cellH);
            const bool onLine = fx < lineWidth || fy < lineWidth;
            texels[std::size_t(j) * std::size_t(width) + std::size_t(i)] = onLine ? cl : cb;
        }
    Texture t = Texture::fromTexels(width, height, std::move(texels));
    t.name = "grid";
    return t;
}

Texture uvTestTexture(int size, int cells) {
    if (cells <= 0) throw Error("uv test texture needs at least one cell");
    // A 5x7 "F", row 0 at the bottom.
    static constexpr const char* kGlyph[7] = {"#....", "#....", "#....", "####.", "#....", "#....", "#####"};
    std::vector<Rgba8> texels(std::size_t(std::max(size, 0)) * std::size_t(std::max(size, 0)));
    const double cellPx = double(size) / cells;
    for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
            const int cx = std::min(cells - 1, int(i / cellPx)), cy = std::min(cells - 1, int(j / cellPx));
            const double px = i - cx * cellPx, py = j - cy * cellPx;  // texels into the cell
            const double fx = px / cellPx, fy = py / cellPx;
            Vec4 c{float((cx + 0.5) / cells), float((cy + 0.5) / cells), 0.5f, 1.0f};
            const bool edge = px < 1.0 || py < 1.0 || px >= cellPx - 1.0 || py >= cellPx - 1.0;
            if (edge) c = (cx == 0 && cy == 0) ? Vec4{1, 1, 1, 1} : Vec4{0.05f, 0.05f, 0.05f, 1};
            // The glyph occupies [0.3, 0.7) x [0.2, 0.8) of the cell.
            if (fx >= 0.3 && fx < 0.7 && fy >= 0.2 && fy < 0.8) {
                const int gx = std::min(4, int((fx - 0.3) / 0.4 * 5)), gy = std::min(6, int((fy - 0.2) / 0.6 * 7));
                if (kGlyph[gy][gx] == '#') c = {1, 1, 1, 1};
            }
            texels[std::size_t(j) * std::size_t(size) + std::size_t(i)] = packColor(c);
        }
    Texture t = Texture::fromTexels(size, size, std::move(texels));
    t.name = "uvtest";
    return t;
}

}  // namespace prism
