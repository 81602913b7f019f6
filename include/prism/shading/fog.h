// prism/shading/fog.h -- OpenGL's fog (glFog; OpenGL 2.1, section 3.10 "Fog"): the fragment's
// colour blended towards the fog colour by a factor of its eye-plane depth. The one formula both
// renderers use: the rasterizer on each visible sample (from its window depth), the ray caster on
// each primary sample (from its hit point), `prism explain pixel` to print the factor.
//
//   C' = f C + (1 - f) C_fog,  f clamped to [0, 1], c the fog coordinate:
//     GL_LINEAR:  f = (end - c) / (end - start)
//     GL_EXP:     f = exp(-density c)
//     GL_EXP2:    f = exp(-(density c)^2)
//
// The fog coordinate is Mesa's default (GL_FOG_COORDINATE_SOURCE = GL_FRAGMENT_DEPTH): the
// absolute eye-space z of the fragment, |z_eye| (the "eye-plane" distance the specification
// allows in place of the Euclidean one). Mesa computes |z_eye| per vertex, interpolates it
// perspective-correctly and evaluates f per fragment; |z_eye| is affine over a triangle in eye
// space, so that is |z_eye| of the fragment's own point, which prism computes directly.
// Alpha is not changed.
#pragma once

#include <optional>
#include <string_view>

#include "prism/image/framebuffer.h"
#include "prism/math/vec.h"

namespace prism {

enum class FogMode { Off, Linear, Exp, Exp2 };

/// GL_FOG_MODE, GL_FOG_COLOR, GL_FOG_START, GL_FOG_END, GL_FOG_DENSITY, with OpenGL's defaults
/// (colour black, start 0, end 1, density 1); mode Off is glDisable(GL_FOG).
struct Fog {
    FogMode mode = FogMode::Off;
    Vec3 color{0, 0, 0};
    float start = 0, end = 1;
    float density = 1;
    bool enabled() const { return mode != FogMode::Off; }
};

/// The fog factor f in [0, 1] at fog coordinate c (1: no fog, 0: only fog colour); 1 when off.
float fogFactor(const Fog& fog, float c);
/// f C + (1 - f) C_fog at fog coordinate c; C unchanged when fog is off.
Vec3 applyFog(const Fog& fog, const Vec3& color, float c);
/// The same on a stored 8-bit colour (decoded, fogged, rounded as every colour is); alpha kept.
Rgba8 applyFog(const Fog& fog, Rgba8 color, float c);

/// "off", "linear", "exp", "exp2" (the CLI's and scene files' words).
std::optional<FogMode> fogModeFromName(std::string_view name);
const char* fogModeName(FogMode mode);
/// The names, comma separated, for messages.
const char* fogModeNames();
/// Throws prism::Error for what OpenGL refuses (a negative density: GL_INVALID_VALUE) or leaves
/// undefined (linear fog with start == end, a division by zero), or non-finite values.
void checkFog(const Fog& fog);

}  // namespace prism
