// tests/support/image_compare.h -- comparing two framebuffers: the figures the differential
// tests assert on (PSNR, channel and depth differences, coverage agreement) and a picture of
// the difference for a human to look at when a test fails.
//
// Used by the OpenGL reference tests (tests/reference/) and the ray caster tests alike; it knows
// nothing about either renderer.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <string>

#include "prism/image/framebuffer.h"

namespace prism::test {

/// The largest difference of two colours over R, G and B, in 8-bit levels.
inline int maxChannelDistance(Rgba8 a, Rgba8 b) {
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(channel(a, c)) - int(channel(b, c))));
    return d;
}

/// The figures of one comparison of framebuffer `a` against framebuffer `b`.
struct ImageDiff {
    int width = 0, height = 0;
    /// 10 log10(255^2 / MSE) over the R, G and B channels of all pixels; +inf when identical.
    double psnr = 0;
    /// The largest |a - b| of any R, G or B channel, in 8-bit steps.
    int maxChannelDiff = 0;
    /// Pixels whose R, G or B differ at all.
    std::size_t differingPixels = 0;
    /// Pixels covered in exactly one of the two (see covered()).
    std::size_t coverageMismatches = 0;
    /// Pixels covered in both; the depth figures are over these only.
    std::size_t coveredBoth = 0;
    /// max and mean |depth_a - depth_b| over pixels covered in both (0 when there are none).
    double maxDepthDiff = 0;
    double meanDepthDiff = 0;
    /// Pixels covered in both whose depths differ by more than the tolerance given to compare().
    std::size_t depthOutliers = 0;
    /// Where the largest depth difference is (-1 when no pixel is covered in both).
    int maxDepthX = -1, maxDepthY = -1;

    std::size_t pixels() const { return std::size_t(width) * std::size_t(height); }
    /// One line with every figure, for test output and failure messages.
    std::string summary() const;
};

/// True where something was drawn: the colour differs from `background` or the depth is < 1.
bool covered(const Framebuffer& fb, int x, int y, Rgba8 background);

/// PSNR in dB over RGB (8-bit, peak 255) of two framebuffers of the same size; +inf if identical.
double psnr(const Framebuffer& a, const Framebuffer& b);

/// Every figure of ImageDiff at once. `background` decides coverage; depth differences above
/// `depthTolerance` are counted as outliers. Throws prism::Error when the sizes differ or a
/// framebuffer has no depth.
ImageDiff compare(const Framebuffer& a, const Framebuffer& b, Rgba8 background, double depthTolerance = 1e-4);

/// Writes `<build dir>/test-output/<name>.png`: a on the left, b in the middle, and on the right
/// |a - b| per channel multiplied by `gain` (so a one-step rounding difference is visible), with
/// pixels covered in only one image marked magenta. Returns the path written.
std::string writeComparison(const std::string& name, const Framebuffer& a, const Framebuffer& b,
                            Rgba8 background, int gain = 16);

/// Writes `<build dir>/test-output/<name>.png` of one framebuffer; returns the path.
std::string writeFramebuffer(const std::string& name, const Framebuffer& fb);

/// The directory the two writers above use (created on demand).
std::string testOutputDir();

}  // namespace prism::test
