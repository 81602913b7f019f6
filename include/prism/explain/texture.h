// prism/explain/texture.h -- `prism explain texture`'s data, for every shell: the CLI prints it
// (as text, or --json), the Python package returns the JSON as a dict (prism.explain_texture).
// A lookup's numbers come from explainSample / explainSampleLod (prism/shading/texture_explain.h),
// a mapping's from sphericalUV / cylindricalUV and generateSphericalUVs / generateCylindricalUVs
// (prism/shading/texcoords.h); this file gathers them and writes the JSON document.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "prism/shading/texcoords.h"
#include "prism/shading/texture.h"
#include "prism/shading/texture_explain.h"

namespace prism {

// ---- names both shells accept and print ----------------------------------------------------------

/// repeat | clamp (clamp-to-edge) | mirror (mirrored-repeat) | border (clamp-to-border).
std::optional<Wrap> wrapOfName(const std::string& name);
/// nearest | linear (bilinear) | nearest-mipmap-nearest | linear-mipmap-nearest |
/// nearest-mipmap-linear | trilinear (linear-mipmap-linear).
std::optional<Filter> filterOfName(const std::string& name);
/// "repeat", "clamp", "mirror", "border".
const char* wrapName(Wrap mode);
/// "nearest", ..., "trilinear (linear-mipmap-linear)".
const char* filterName(Filter filter);
/// The magnification filter a --filter value implies: its within-level part (Nearest for
/// nearest, nearest-mipmap-*; Linear otherwise).
Filter magFilterOf(Filter minFilter);

/// The default texture of `prism explain texture`: a width x height gradient, texel (i, j) =
/// (255 i / (w-1), 255 j / (h-1), 0, 255), in `space`.
Texture explainGradientTexture(int width, int height, ColorSpace space = ColorSpace::Linear);

// ---- a lookup ------------------------------------------------------------------------------------

/// One lookup as `--uv S,T [--lod L | --duv DSDX,DTDX,DSDY,DTDY]` asks for it: sampleLod with
/// `lod` when given, else sample with the derivatives (zero without `duv`).
struct TextureLookup {
    Vec2 uv;
    std::optional<float> lod;
    std::optional<std::array<float, 4>> duv;
};

/// explainSampleLod or explainSample for `lookup`. Throws prism::Error for an empty texture.
SampleExplanation explainTextureLookup(const Texture& tex, const Sampler& sampler, const TextureLookup& lookup);

/// The JSON document of `prism explain texture --uv ... --json`: "texture" {name, width, height,
/// levels}, "uv", "wrap" {s, t: {mode, wrapped}}, "lod" {lambda_base, lambda, magnified, filter,
/// level_blend, and with derivatives duv_dx, duv_dy, rho2, mode}, "levels" (each: level, width,
/// height, filter, s and t {texel, base, index0, frac, index1}, texels {i, j, border, value,
/// weight}, color) and "color". NaN and infinities are the strings "nan", "inf", "-inf".
/// `name` is what the texture is called (a file name, "a 4x4 checkerboard"...). Indented by
/// `indent` spaces (the CLI uses 2).
std::string explainTextureLookupJson(const Texture& tex, const std::string& name, const Sampler& sampler,
                                     const TextureLookup& lookup, int indent = 2);

// ---- a mapping -----------------------------------------------------------------------------------

/// The generated texture coordinates of a point (`--map sphere|cylinder --point X,Y,Z`), with
/// the frame and angles they come from, and of a triangle's corners through the mesh
/// generators' seam and pole handling (`--triangle`).
struct UvMappingExplanation {
    bool sphere = true;
    Vec3 point;
    UvFrame frame;         ///< as given (centre, axis, seam, clockwise)
    float height = 1;      ///< the cylinder's
    Vec3 axis;             ///< a: the unit axis (t grows towards it)
    Vec3 seam;             ///< r: the seam direction without its part along a (s = 0)
    Vec3 quarter;          ///< b = r x a (clockwise) or a x r (s = 1/4)
    Vec3 offset;           ///< d = p - centre
    float along = 0;       ///< d.a
    float perp = 0;        ///< the distance from the axis
    double theta = 0;      ///< atan2(d.b, d.r), in (-pi, pi]
    double theta2pi = 0;   ///< theta in [0, 2 pi)
    float len = 0;         ///< |d|
    double phi = 0;        ///< sphere: acos(d.a / |d|) (0 at the centre)
    bool onAxis = false;   ///< p is on the axis (a pole): theta undefined
    Vec2 uv;               ///< sphericalUV / cylindricalUV
    /// With a triangle: its corners, each corner's per-point (s, t) and the mesh generator's.
    std::optional<std::array<Vec3, 3>> triangle;
    std::array<Vec2, 3> rawUvs{};
    std::array<Vec2, 3> meshUvs{};
};

/// Explains the mapping of `point` (and of `triangle`'s corners). Throws prism::Error for a frame
/// the library refuses (axis and seam parallel, a zero axis).
UvMappingExplanation explainUvMapping(bool sphere, Vec3 point, const UvFrame& frame, float height,
                                      const std::optional<std::array<Vec3, 3>>& triangle = std::nullopt);

/// The JSON document of `prism explain texture --map ... --json`: "map", "point", "frame"
/// {center, axis, seam, quarter}, "height" (cylinder), "theta", "phi" (sphere), "on_axis", "uv"
/// and, with a triangle, "triangle" (each corner: point, raw_uv, uv).
std::string explainUvMappingJson(const UvMappingExplanation& e, int indent = 2);

}  // namespace prism
