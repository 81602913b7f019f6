// Alpha blending and transparency (prism/shading/blend.h).
#include "prism/shading/blend.h"

#include <algorithm>
#include <cmath>

#include "prism/shading/texenv.h"

namespace prism {

namespace {
float clampAlpha(float a) { return a > 0.0f ? (a < 1.0f ? a : 1.0f) : 0.0f; }  // NaN -> 0
std::uint32_t blendByte(float v) {
    const float x = (v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f) * 255.0f;
    return std::uint32_t(double(x) + 0.5);
}
}  // namespace

std::optional<TransparencyMode> transparencyModeFromName(std::string_view name) {
    if (name == "sorted") return TransparencyMode::Sorted;
    if (name == "unsorted") return TransparencyMode::Unsorted;
    if (name == "oit") return TransparencyMode::Oit;
    return std::nullopt;
}
const char* transparencyModeName(TransparencyMode mode) {
    switch (mode) {
        case TransparencyMode::Sorted: return "sorted";
        case TransparencyMode::Unsorted: return "unsorted";
        case TransparencyMode::Oit: return "oit";
    }
    return "sorted";
}
const char* transparencyModeNames() { return "sorted, unsorted, oit"; }

std::optional<AlphaMode> alphaModeFromName(std::string_view name) {
    if (name == "opaque") return AlphaMode::Opaque;
    if (name == "mask") return AlphaMode::Mask;
    if (name == "blend") return AlphaMode::Blend;
    return std::nullopt;
}
const char* alphaModeName(AlphaMode mode) {
    switch (mode) {
        case AlphaMode::Opaque: return "opaque";
        case AlphaMode::Mask: return "mask";
        case AlphaMode::Blend: return "blend";
    }
    return "opaque";
}
const char* alphaModeNames() { return "opaque, mask, blend"; }

float fragmentAlpha(const Material& material, const Vec4* texel, TexEnv env) {
    const float af = clampAlpha(material.opacity);
    if (!texel) return af;
    return clampAlpha(texEnvCombine(Vec4(0, 0, 0, af), *texel, env).w);
}

Vec3 blendOver(const Vec3& dst, const Vec3& src, float alpha) {
    const float a = clampAlpha(alpha);
    return clamp01(src) * a + dst * (1.0f - a);
}

Rgba8 blendOver(Rgba8 dst, const Vec3& src, float alpha) {
    const float a = clampAlpha(alpha);
    const Vec3 s = clamp01(src);
    std::uint32_t out = dst & 0xff000000u;
    for (int c = 0; c < 3; ++c) {
        const float d = float(channel(dst, c)) * (1.0f / 255.0f);
        out |= blendByte(s[c] * a + d * (1.0f - a)) << (8 * c);
    }
    return out;
}

float oitWeight(float alpha, float eyeDepth) {
    const float z = std::abs(eyeDepth);
    const float a = z / 5.0f, b = z / 200.0f;
    const float b2 = b * b;
    const float w = 10.0f / (1e-5f + a * a + b2 * b2 * b2);
    return clampAlpha(alpha) * std::clamp(w, 1e-2f, 3e3f);
}

void oitAccumulate(Vec4& accum, float& reveal, const Vec3& color, float alpha, float eyeDepth) {
    const float a = clampAlpha(alpha);
    const float w = oitWeight(a, eyeDepth);
    const Vec3 c = clamp01(color);
    accum += Vec4(c * w, w);  // w carries alpha: Cs alpha w', alpha w'
    reveal *= 1.0f - a;
}

Vec3 oitComposite(const Vec3& dst, const Vec4& accum, float reveal) {
    if (!(accum.w > 0.0f)) return dst;
    const Vec3 average = accum.xyz() / std::max(accum.w, 1e-5f);
    return clamp01(average) * (1.0f - reveal) + dst * reveal;
}

Rgba8 oitComposite(Rgba8 dst, const Vec4& accum, float reveal) {
    if (!(accum.w > 0.0f)) return dst;
    const Vec3 d(float(channel(dst, 0)) * (1.0f / 255.0f), float(channel(dst, 1)) * (1.0f / 255.0f),
                 float(channel(dst, 2)) * (1.0f / 255.0f));
    const Vec3 c = oitComposite(d, accum, reveal);
    return (dst & 0xff000000u) | blendByte(c.x) | (blendByte(c.y) << 8) | (blendByte(c.z) << 16);
}

}  // namespace prism
