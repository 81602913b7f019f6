// OpenGL's fog factor and blend (fog.h).
#include "prism/shading/fog.h"

#include <cmath>
#include <string>

#include "prism/util/error.h"

namespace prism {

float fogFactor(const Fog& fog, float c) {
    float f = 1.0f;
    switch (fog.mode) {
        case FogMode::Off: return 1.0f;
        case FogMode::Linear: f = (fog.end - c) / (fog.end - fog.start); break;
        case FogMode::Exp: f = std::exp(-(fog.density * c)); break;
        case FogMode::Exp2: {
            const float dc = fog.density * c;
            f = std::exp(-(dc * dc));
            break;
        }
    }
    return f > 0.0f ? (f < 1.0f ? f : 1.0f) : 0.0f;  // NaN -> 0
}

Vec3 applyFog(const Fog& fog, const Vec3& color, float c) {
    if (!fog.enabled()) return color;
    const float f = fogFactor(fog, c);
    return color * f + fog.color * (1.0f - f);
}

Rgba8 applyFog(const Fog& fog, Rgba8 color, float c) {
    if (!fog.enabled()) return color;
    const Vec3 in{float(channel(color, 0)) / 255.0f, float(channel(color, 1)) / 255.0f, float(channel(color, 2)) / 255.0f};
    return (toRgba8(applyFog(fog, in, c)) & 0x00ffffffu) | (color & 0xff000000u);
}

std::optional<FogMode> fogModeFromName(std::string_view name) {
    if (name == "off") return FogMode::Off;
    if (name == "linear") return FogMode::Linear;
    if (name == "exp") return FogMode::Exp;
    if (name == "exp2") return FogMode::Exp2;
    return std::nullopt;
}

const char* fogModeName(FogMode mode) {
    switch (mode) {
        case FogMode::Off: return "off";
        case FogMode::Linear: return "linear";
        case FogMode::Exp: return "exp";
        case FogMode::Exp2: return "exp2";
    }
    return "off";
}

const char* fogModeNames() { return "off, linear, exp, exp2"; }

void checkFog(const Fog& fog) {
    auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite(fog.color) || !std::isfinite(fog.start) || !std::isfinite(fog.end) || !std::isfinite(fog.density))
        throw Error("fog: the colour, start, end and density must be finite numbers");
    if (fog.density < 0) throw Error("fog: the density must not be negative (it is " + std::to_string(fog.density) + ")");
    if (fog.mode == FogMode::Linear && fog.start == fog.end)
        throw Error("fog: linear fog needs an end different from its start (both are " + std::to_string(fog.start) + ")");
}

}  // namespace prism
