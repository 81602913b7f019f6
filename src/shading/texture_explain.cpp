// One texture lookup taken apart (texture_explain.h). The steps repeat sampleLevel's and
// sampleAtLod's rules (texture_sample.cpp) with the public building blocks (wrapIndex,
// lodFromDerivatives, Texture::texel); the colours are the sampler's own results, and tests
// check that the parts recombine to them.
#include "prism/shading/texture_explain.h"

#include <algorithm>
#include <cmath>

#include "prism/util/error.h"

namespace prism {

namespace {

/// As texture_sample.cpp: a texel coordinate kept inside int range (NaN to the lower bound).
float tameCoordinate(float u) {
    constexpr float kLimit = 1.0e9f;
    if (!(u >= -kLimit)) u = -kLimit;
    if (u > kLimit) u = kLimit;
    return u;
}

int floorInt(float u) { return int(std::floor(u)); }

bool linearWithin(Filter f) {
    return f == Filter::Linear || f == Filter::LinearMipmapNearest || f == Filter::LinearMipmapLinear;
}

AxisLookup axis(Wrap mode, float coord, int size, bool linear) {
    AxisLookup a;
    a.texel = tameCoordinate(coord * float(size));
    if (!linear) {
        a.base = floorInt(a.texel);
        a.index0 = a.index1 = wrapIndex(mode, a.base, size);
        return a;
    }
    const float c = a.texel - 0.5f;
    a.base = floorInt(c);
    a.frac = c - float(a.base);
    a.index0 = wrapIndex(mode, a.base, size);
    a.index1 = wrapIndex(mode, a.base + 1, size);
    return a;
}

LevelLookup lookup(const Texture& tex, const Sampler& s, Vec2 uv, int k, bool linear) {
    LevelLookup L;
    const TextureLevel& level = tex.level(k);
    L.level = k;
    L.width = level.width;
    L.height = level.height;
    L.linear = linear;
    L.s = axis(s.wrapS, uv.x, level.width, linear);
    L.t = axis(s.wrapT, uv.y, level.height, linear);
    auto value = [&](int i, int j, int slot) {
        L.texels[slot] = {i, j};
        L.border[slot] = i < 0 || j < 0;
        L.values[slot] = L.border[slot] ? s.borderColor : tex.texel(k, i, j);
    };
    if (!linear) {
        L.count = 1;
        value(L.s.index0, L.t.index0, 0);
    } else {
        L.count = 4;
        const float a = L.s.frac, b = L.t.frac;
        value(L.s.index0, L.t.index0, 0);
        value(L.s.index1, L.t.index0, 1);
        value(L.s.index0, L.t.index1, 2);
        value(L.s.index1, L.t.index1, 3);
        L.weights[0] = (1 - a) * (1 - b);
        L.weights[1] = a * (1 - b);
        L.weights[2] = (1 - a) * b;
        L.weights[3] = a * b;
    }
    L.color = sampleLevel(tex, s, uv, k, linear);
    return L;
}

/// sampleAtLod's choice of levels for a final lambda.
void chooseLevels(const Texture& tex, const Sampler& s, Vec2 uv, SampleExplanation& e) {
    e.magnified = e.lambda <= 0.0f;
    if (e.magnified) {
        e.filter = s.magFilter;
        e.levels.push_back(lookup(tex, s, uv, 0, linearWithin(s.magFilter)));
        return;
    }
    e.filter = s.minFilter;
    const int q = std::max(0, std::min(tex.levelCount() - 1, s.maxLevel));
    switch (s.minFilter) {
        case Filter::Nearest:
        case Filter::Linear:
            e.levels.push_back(lookup(tex, s, uv, 0, s.minFilter == Filter::Linear));
            return;
        case Filter::NearestMipmapNearest:
        case Filter::LinearMipmapNearest: {
            const int d = e.lambda <= 0.5f ? 0 : std::min(q, int(std::ceil(e.lambda + 0.5f)) - 1);
            e.levels.push_back(lookup(tex, s, uv, d, s.minFilter == Filter::LinearMipmapNearest));
            return;
        }
        case Filter::NearestMipmapLinear:
        case Filter::LinearMipmapLinear: {
            const bool linear = s.minFilter == Filter::LinearMipmapLinear;
            if (e.lambda >= float(q)) {
                e.levels.push_back(lookup(tex, s, uv, q, linear));
                return;
            }
            const int d1 = int(std::floor(e.lambda));
            e.levelBlend = e.lambda - float(d1);
            e.levels.push_back(lookup(tex, s, uv, d1, linear));
            if (e.levelBlend != 0.0f) e.levels.push_back(lookup(tex, s, uv, d1 + 1, linear));
            return;
        }
    }
}

float finalLambda(const Sampler& s, float lambdaBase) {
    float lambda = lambdaBase + s.lodBias;
    if (std::isnan(lambda)) lambda = 0.0f;
    return std::clamp(lambda, s.minLod, s.maxLod);
}

}  // namespace

float wrapCoordinate(Wrap mode, float s) {
    const float f = s - std::floor(s);
    switch (mode) {
        case Wrap::Repeat: return f;
        case Wrap::MirroredRepeat: return std::fmod(std::floor(s), 2.0f) == 0.0f ? f : 1.0f - f;
        case Wrap::ClampToEdge:
        case Wrap::ClampToBorder: return std::clamp(s, 0.0f, 1.0f);
    }
    return f;
}

SampleExplanation explainSample(const Texture& tex, const Sampler& sampler, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy) {
    if (tex.empty()) throw Error("explain texture: the texture is empty");
    Sampler s = sampler;
    s.maxAnisotropy = 1;
    SampleExplanation e;
    e.fromDerivatives = true;
    e.dUVdx = dUVdx;
    e.dUVdy = dUVdy;
    const float w = float(tex.width()), h = float(tex.height());
    const float ux = dUVdx.x * w, vx = dUVdx.y * h, uy = dUVdy.x * w, vy = dUVdy.y * h;
    e.rho2 = std::max(ux * ux + vx * vx, uy * uy + vy * vy);
    if (!std::isfinite(e.rho2)) e.rho2 = 0.0f;
    e.lambdaBase = lodFromDerivatives(tex, dUVdx, dUVdy, s.lodMode);
    e.lambda = finalLambda(s, e.lambdaBase);
    chooseLevels(tex, s, uv, e);
    e.color = sample(tex, s, uv, dUVdx, dUVdy);
    return e;
}

SampleExplanation explainSampleLod(const Texture& tex, const Sampler& sampler, Vec2 uv, float lambdaBase) {
    if (tex.empty()) throw Error("explain texture: the texture is empty");
    SampleExplanation e;
    e.lambdaBase = lambdaBase;
    e.lambda = finalLambda(sampler, lambdaBase);
    chooseLevels(tex, sampler, uv, e);
    e.color = sampleLod(tex, sampler, uv, lambdaBase);
    return e;
}

}  // namespace prism
