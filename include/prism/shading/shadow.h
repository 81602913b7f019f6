// prism/shading/shadow.h -- how the rasterizer's shadow maps are made and read
// (RenderSettings::shadowMap; the maps themselves: prism/raster/shadow_map.h). The ray caster
// casts shadow rays instead and ignores these settings.
//
// A point is in shadow from a light when its depth from the light, d, exceeds the depth the map
// stores at its texel, z, by more than the bias:
//   shadowed  <=>  d > z + bias + slopeBias * m * (1 + |ox| + |oy|)
// where m is the stored occluder's depth slope (its depth change per texel, the larger of the
// two directions: glPolygonOffset's factor term) and (ox, oy) the PCF tap's offset in texels
// (0 without filtering). Depths are distances along the light's axis in world units, so `bias`
// is in world units and `slopeBias` a multiple of the slope (docs/ALGORITHMS.md, "Shadow maps").
#pragma once

#include <optional>
#include <string_view>

namespace prism {

enum class ShadowFilter { None, Pcf };

struct ShadowMapSettings {
    ShadowFilter filter = ShadowFilter::None;
    int pcfSize = 3;          ///< PCF: an N x N block of texel comparisons (filter Pcf only)
    int resolution = 1024;    ///< texels per side of each map (a point light has six: a cube)
    float bias = 0.002f;      ///< constant depth bias, world units
    float slopeBias = 1.5f;   ///< multiple of the occluder's depth slope per texel
};

/// The limits checkShadowMapSettings enforces.
inline constexpr int kMaxShadowResolution = 4096;  // 128 MiB a map (depth and slope)
inline constexpr int kMaxPcfSize = 15;

/// "none", "pcf" (the CLI's and scene files' words).
std::optional<ShadowFilter> shadowFilterFromName(std::string_view name);
const char* shadowFilterName(ShadowFilter filter);
/// Throws prism::Error for a resolution outside [1, kMaxShadowResolution], a PCF size outside
/// [1, kMaxPcfSize], or a negative or non-finite bias.
void checkShadowMapSettings(const ShadowMapSettings& s);

}  // namespace prism
