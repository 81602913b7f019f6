// prism/shading/texture_explain.h -- one texture lookup taken apart: the wrap of each
// coordinate, the texels chosen, the bilinear weights, the level of detail and the mip levels,
// for `prism explain texture` and for tests. The steps are those of sample()/sampleLod()
// (texture_sample.cpp) and the result carries the sampler's own answer, so a caller can check
// that the parts add up to it.
#pragma once

#include <vector>

#include "prism/shading/texture.h"

namespace prism {

/// The continuous counterpart of wrapIndex for one coordinate in [0, 1] units: what GL_REPEAT,
/// GL_MIRRORED_REPEAT and the clamps do to s before it selects texels. Repeat: s - floor(s);
/// MirroredRepeat: the same on even periods, 1 - (s - floor(s)) on odd ones; ClampToEdge and
/// ClampToBorder: clamp(s, 0, 1) (the border's texels are chosen per texel, see wrapIndex).
float wrapCoordinate(Wrap mode, float s);

/// One axis of a lookup within a level.
struct AxisLookup {
    float texel = 0;   ///< the coordinate in texels: s * width (or t * height)
    int base = 0;      ///< nearest: floor(texel); linear: floor(texel - 1/2)
    float frac = 0;    ///< linear: texel - 1/2 - base (the weight of the second texel)
    int index0 = 0;    ///< wrap(base): the texel used, -1 for the border
    int index1 = 0;    ///< linear: wrap(base + 1)
};

/// A nearest or bilinear lookup within one mip level.
struct LevelLookup {
    int level = 0, width = 0, height = 0;
    bool linear = false;
    AxisLookup s, t;
    /// The texels in the order (i0, j0), (i1, j0), (i0, j1), (i1, j1) (nearest: only the first),
    /// their decoded values (the border colour for a border texel) and bilinear weights
    /// (1-a)(1-b), a(1-b), (1-a)b, ab.
    int count = 1;
    Vec2i texels[4] = {};
    bool border[4] = {};
    Vec4 values[4] = {};
    float weights[4] = {1, 0, 0, 0};
    Vec4 color;  ///< sampleLevel() for this level
};

struct SampleExplanation {
    bool fromDerivatives = false;  ///< lambda from dUVdx/dUVdy (else given)
    Vec2 dUVdx, dUVdy;             ///< the derivatives, per pixel step, in (s, t)
    float rho2 = 0;                ///< max(|d(u,v)/dx|^2, |d(u,v)/dy|^2), in texels
    float lambdaBase = 0;          ///< lodFromDerivatives, or the given lambda
    float lambda = 0;              ///< clamp(lambdaBase + bias, minLod, maxLod), NaN -> 0
    bool magnified = false;        ///< lambda <= 0: the magnification filter
    Filter filter = Filter::Linear;  ///< the filter that applies (mag or min)
    /// The levels filtered: one, or two blended by `levelBlend` (the second's weight).
    std::vector<LevelLookup> levels;
    float levelBlend = 0;
    Vec4 color;  ///< sample() / sampleLod() with the same arguments
};

/// explain sample(tex, sampler, uv, dUVdx, dUVdy) (isotropic: maxAnisotropy is ignored and the
/// result is sample() with maxAnisotropy = 1). Throws Error for an empty texture.
SampleExplanation explainSample(const Texture& tex, const Sampler& sampler, Vec2 uv, Vec2 dUVdx, Vec2 dUVdy);
/// explain sampleLod(tex, sampler, uv, lambdaBase).
SampleExplanation explainSampleLod(const Texture& tex, const Sampler& sampler, Vec2 uv, float lambdaBase);

}  // namespace prism
