// prism/shading/texture.h -- image textures, their mip chains, and OpenGL's texture sampling
// (wrap modes, nearest/linear filters, mipmaps, level of detail, anisotropic filtering).
//
// Shared by both renderers: the rasterizer calls sample() with the derivatives of (s, t) over
// its 2x2 pixel quads; the ray caster calls sample() with derivatives from ray differentials, or
// sampleLod() with a level of detail from its pixel footprint. The rules are those of the OpenGL
// specification (3.x/4.x, "Texture Minification", "Texture Magnification", "Mipmapping"), so the
// result matches OpenGL for the same image, levels and parameters.
//
// Conventions: texel (i, j) covers [i, i+1) x [j, j+1) in texel units u = s * width,
// v = t * height; row j = 0 is t = 0, the BOTTOM row of the image (OpenGL, OBJ). Images read
// from files (row 0 at the top) are flipped on load.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "prism/image/framebuffer.h"
#include "prism/image/image_io.h"
#include "prism/math/vec.h"

namespace prism {

/// How the 8-bit values of an image are turned into the numbers that are filtered and shaded.
/// Linear is OpenGL's fixed-function behaviour (GL_RGBA8: value / 255, no conversion) and the
/// default; Srgb decodes with the sRGB curve, as a GL_SRGB8_ALPHA8 texture does (decode per texel
/// before filtering; alpha stays linear; mip levels are averaged in linear light).
enum class ColorSpace { Linear, Srgb };

/// One mip level: width * height packed RGBA8 texels, row j = 0 first (t = 0, the bottom).
struct TextureLevel {
    int width = 0, height = 0;
    std::vector<Rgba8> texels;
    Rgba8 at(int i, int j) const { return texels[std::size_t(j) * std::size_t(width) + std::size_t(i)]; }
};

/// An RGBA8 image texture with its complete box-filtered mip chain (levels 0..levelCount()-1,
/// level k is max(1, floor(w / 2^k)) x max(1, floor(h / 2^k)), down to 1x1). Immutable after
/// construction, so any number of threads may sample it at once.
class Texture {
public:
    Texture() = default;
    /// Level 0 from texels given bottom row first (t = 0 first). Throws Error on a bad size.
    static Texture fromTexels(int width, int height, std::vector<Rgba8> bottomRowFirst,
                              ColorSpace space = ColorSpace::Linear);
    /// Level 0 from an image in file order (row 0 = top); the rows are flipped so t = 0 is the
    /// image's bottom row.
    static Texture fromImage(const Image8& image, ColorSpace space = ColorSpace::Linear);
    /// Reads a PNG or JPEG (anything stb_image reads) through readImage. Throws Error, also for
    /// an image wider or taller than maxSize (read from the header, before decoding) or, with a
    /// budget, one whose memory would exceed it (also from the header).
    static Texture load(const std::string& path, ColorSpace space = ColorSpace::Linear,
                        int maxSize = kDefaultMaxImageSize, TextureBudget* budget = nullptr);

    bool empty() const { return levels_.empty(); }
    int width() const { return levels_.empty() ? 0 : levels_[0].width; }
    int height() const { return levels_.empty() ? 0 : levels_[0].height; }
    int levelCount() const { return int(levels_.size()); }
    const TextureLevel& level(int k) const { return levels_[std::size_t(k)]; }
    ColorSpace colorSpace() const { return space_; }

    /// Texel (i, j) of level k decoded to floats (sRGB decoded if the texture is sRGB). The
    /// indices must be in range.
    Vec4 texel(int k, int i, int j) const { return decode(levels_[std::size_t(k)].at(i, j)); }
    /// One packed texel decoded with this texture's colour space.
    Vec4 decode(Rgba8 c) const {
        const float* lut = lut_;
        return {lut[c & 0xffu], lut[(c >> 8) & 0xffu], lut[(c >> 16) & 0xffu], float((c >> 24) & 0xffu) * (1.0f / 255.0f)};
    }

    /// A name for messages and debugging (the file, or "checker", ...).
    std::string name;

private:
    std::vector<TextureLevel> levels_;
    ColorSpace space_ = ColorSpace::Linear;
    const float* lut_ = nullptr;  ///< 256 entries: 8-bit value -> float in this colour space
};

/// The mip level sizes OpenGL expects for a w x h image: max(1, floor(w / 2^k)) by
/// max(1, floor(h / 2^k)) for k = 0 .. floor(log2(max(w, h))).
std::vector<Vec2i> mipLevelSizes(int width, int height);

/// One box-filtered reduction of `src` to `dstWidth` x `dstHeight`: every destination texel is
/// the area-weighted mean of the source texels its footprint covers (for an odd source size the
/// footprint is 2.5 texels or so wide, and the shared middle texel is split between its two
/// neighbours). Works in linear light: sRGB values are decoded first and re-encoded after.
TextureLevel boxDownsample(const TextureLevel& src, int dstWidth, int dstHeight, ColorSpace space);

// ---- procedural textures (generated into images, then treated like any other texture) --------

/// A checkerboard of cellsX x cellsY cells on a width x height image; cell (0, 0), at s = t = 0,
/// is colour `a`.
Texture checkerTexture(int width = 256, int height = 256, int cellsX = 8, int cellsY = 8,
                       Vec4 a = {1, 1, 1, 1}, Vec4 b = {0, 0, 0, 1});
/// Grid lines `lineWidth` texels wide on a background: cellsX x cellsY cells, a line at the left
/// and bottom edge of every cell (so the pattern tiles seamlessly under GL_REPEAT).
Texture gridTexture(int width = 256, int height = 256, int cellsX = 8, int cellsY = 8, int lineWidth = 2,
                    Vec4 line = {1, 1, 1, 1}, Vec4 background = {0.1f, 0.1f, 0.1f, 1});
/// A UV test pattern that makes orientation and seams visible: cells x cells cells whose red
/// grows with s and green with t (blue 0.5), dark lines between cells, and in every cell an
/// upright letter "F" (which reads wrong under any mirror or rotation: its stem is on the -s
/// side, its arms point to +s, its top is at +t). Cell (0, 0) at s = t = 0 is white-bordered.
Texture uvTestTexture(int size = 256, int cells = 8);

// ---- sampler parameters ------------------------------------------------------------------------

/// GL_TEXTURE_WRAP_S / _T.
enum class Wrap { Repeat, ClampToEdge, MirroredRepeat, ClampToBorder };

/// GL_TEXTURE_MIN_FILTER / _MAG_FILTER values. Magnification uses only Nearest and Linear (a
/// mipmap value there acts as its within-level part: *MipmapNearest/Linear's first word).
/// Magnification happens for lambda <= 0 (c = 0, the GL 3.1+ rule that llvmpipe follows; GL
/// 1.x-3.0 used c = 1/2 for LINEAR mag with NEAREST_MIPMAP_* min).
enum class Filter { Nearest, Linear, NearestMipmapNearest, LinearMipmapNearest, NearestMipmapLinear, LinearMipmapLinear };

/// How lambda = log2(rho) is computed from the derivatives (u = s * width, v = t * height).
enum class LodMode {
    /// The specification's formula: rho = max(|d(u,v)/dx|, |d(u,v)/dy|), lambda = log2(rho).
    Exact,
    /// What llvmpipe (and so OSMesa) computes by default, an approximation the specification
    /// allows: rho^2 = max(|d(u,v)/dx|^2, |d(u,v)/dy|^2) as the spec's, but lambda =
    /// fastLog2(rho^2) / 2 with the piecewise-linear fastLog2(m 2^e) = e + m - 1 (m in [1, 2)).
    /// The default, because prism is checked against OSMesa.
    Llvmpipe,
};

/// The piecewise-linear log2 of LodMode::Llvmpipe: exact at powers of two, e + (m - 1) between.
float fastLog2(float x);

/// The texture parameters of glTexParameter plus EXT_texture_filter_anisotropic. The defaults
/// are OpenGL's, except minFilter (GL's default is NEAREST_MIPMAP_LINEAR; prism defaults to
/// trilinear) and lodMode (llvmpipe's approximation, to match OSMesa).
struct Sampler {
    Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
    Filter magFilter = Filter::Linear;
    Filter minFilter = Filter::LinearMipmapLinear;
    Vec4 borderColor{0, 0, 0, 0};  ///< GL_TEXTURE_BORDER_COLOR, used by ClampToBorder (not decoded)
    float lodBias = 0;             ///< GL_TEXTURE_LOD_BIAS
    float minLod = -1000, maxLod = 1000;  ///< GL_TEXTURE_MIN_LOD / _MAX_LOD
    int maxLevel = 1000;           ///< GL_TEXTURE_MAX_LEVEL (the base level is always 0)
    float maxAnisotropy = 1;       ///< GL_TEXTURE_MAX_ANISOTROPY_EXT; 1 = isotropic
    LodMode lodMode = LodMode::Llvmpipe;

    bool usesMipmaps() const { return minFilter != Filter::Nearest && minFilter != Filter::Linear; }
};

/// OpenGL's wrap() of an integer texel coordinate for one axis: the index in [0, size), or -1
/// for a border texel (only ClampToBorder produces it).
///   Repeat:         i mod size                   (the mathematical, non-negative mod)
///   ClampToEdge:    clamp(i, 0, size - 1)
///   ClampToBorder:  i if 0 <= i < size, else border
///   MirroredRepeat: (size - 1) - mirror((i mod 2 size) - size), mirror(a) = a >= 0 ? a : -(1 + a)
int wrapIndex(Wrap mode, int i, int size);

/// lambda = log2(rho) for the derivatives of (s, t) with respect to window x and y, with rho
/// computed on the texture's level 0 and the logarithm taken as `mode` says. -infinity for zero derivatives (pure magnification).
/// This is lambda_base; the sampler's bias and clamp are applied by sample()/sampleLod().
float lodFromDerivatives(const Texture& tex, Vec2 dUVdx, Vec2 dUVdy, LodMode mode = LodMode::Llvmpipe);

/// The filtered colour at (s, t) = uv for a fragment whose texture coordinates change by dUVdx
/// and dUVdy per pixel step in window x and y (from the 2x2 quad in the rasterizer, from ray
/// differentials in the ray caster). Computes lambda, chooses magnification or minification,
/// mip levels and (with maxAnisotropy > 1) the anisotropic probes. Allocation-free. An empty
/// texture samples as opaque white.
Vec4 sample(const Texture& tex, const Sampler& sampler, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy);

/// The same with lambda_base given directly (the ray caster's footprint estimate; lambda <= 0
/// magnifies). Isotropic: ignores maxAnisotropy.
Vec4 sampleLod(const Texture& tex, const Sampler& sampler, Vec2 uv, float lambdaBase);

/// Nearest (linear = false) or bilinear (linear = true) filtering within one mip level, with the
/// sampler's wrap modes and border colour. The building block of the above; public for tests.
Vec4 sampleLevel(const Texture& tex, const Sampler& sampler, Vec2 uv, int level, bool linear);

/// sample() for 8 points at once, in the 8 float lanes of an AVX2 CPU (the rasterizer's row
/// kernel textures 8 pixels per call): lane i gets the bits of sample(tex, sampler, uv_i,
/// dUVdx_i, dUVdy_i), each lane doing the scalar code's operations in its order (lambda, bias
/// and clamp, mip level choice, wrap, nearest or bilinear per level, the trilinear blend; texel
/// fetches as gathers). Covers every filter, wrap mode and LodMode of a linear-colour-space
/// texture with isotropic filtering (maxAnisotropy <= 1); supported() is false for anything else
/// (an sRGB or empty texture, anisotropy, LOD limits beyond +-1e6) and on a CPU or build without
/// AVX2; then call sample(). Built once per texture and sampler (a few level tables), then
/// read-only: any number of threads may call sample8 on one object.
class LaneSampler {
public:
    static constexpr int kMaxLevels = 32;
    LaneSampler() = default;
    /// Keeps references to both: they must outlive this object.
    LaneSampler(const Texture& tex, const Sampler& sampler);
    bool supported() const { return supported_; }
    /// rgba[c][i] = channel c of the sample at lane i; the alpha row rgba[3] only when
    /// wantAlpha (otherwise left as is).
    void sample8(const float s[8], const float t[8], const float dsdx[8], const float dtdx[8], const float dsdy[8],
                 const float dtdy[8], float rgba[4][8], bool wantAlpha = true) const;

private:
    const Texture* tex_ = nullptr;
    const Sampler* sampler_ = nullptr;
    bool supported_ = false;
    /// GL_LINEAR magnification, GL_LINEAR_MIPMAP_LINEAR minification, GL_REPEAT on both axes and
    /// power-of-two levels: sample8's short path (masks for the wrap, no nearest or border lanes).
    bool trilinearPow2_ = false;
    int lastLevel_ = 0;  ///< q of the specification: the last level minification uses
    const Rgba8* base_ = nullptr;  ///< level 0's texels; offset_[k] is level k's, in bytes from it
    std::int64_t offset_[kMaxLevels] = {};
    std::int32_t width_[kMaxLevels] = {}, height_[kMaxLevels] = {};
    float fwidth_[kMaxLevels] = {}, fheight_[kMaxLevels] = {};
};

/// GL_TEXTURE_ENV_MODE: how the texel combines with the fragment (see texenv.h).
enum class TexEnv { Modulate, Replace, Decal, Blend, Add };

/// What Material::texture indexes in Scene::textures: an image (shared, so one image can be
/// mapped with several parameter sets) with its parameters -- what an OpenGL texture object
/// holds -- and the texture environment it is applied with.
struct TextureMap {
    std::shared_ptr<const Texture> texture;
    Sampler sampler;
    TexEnv env = TexEnv::Modulate;
    Vec3 envColor{0, 0, 0};  ///< GL_TEXTURE_ENV_COLOR, for TexEnv::Blend
};

/// sample() with the map's own texture and sampler; opaque white if it has no texture.
inline Vec4 sample(const TextureMap& map, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy) {
    return map.texture ? sample(*map.texture, map.sampler, uv, dUVdx, dUVdy) : Vec4{1, 1, 1, 1};
}

}  // namespace prism
