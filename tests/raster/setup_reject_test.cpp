// Setup's centre-sample reject (one sample per pixel): a triangle it drops covers no pixel
// centre, and every triangle that covers one is kept, checked against the edge functions of the
// same triangle set up without the reject, sample by sample over its bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prism/raster/pipeline.h"

namespace prism::raster {
namespace {

WindowVertex at(float x, float y) {
    WindowVertex w;
    w.x = x;
    w.y = y;
    w.z = 0.5f;
    return w;
}

/// Pixel centres inside t (the rasterizer's test: all E_k >= 0 at (256 px + 128, 256 py + 128)).
int centresCovered(const TriangleSetup& t) {
    int n = 0;
    for (int py = t.minY; py <= t.maxY; ++py)
        for (int px = t.minX; px <= t.maxX; ++px) {
            const std::int64_t X = (std::int64_t(px) << kSubpixelBits) + kSubpixelHalf;
            const std::int64_t Y = (std::int64_t(py) << kSubpixelBits) + kSubpixelHalf;
            bool inside = true;
            for (std::size_t k = 0; k < 3; ++k)
                inside = inside && std::int64_t(t.a[k]) * X + std::int64_t(t.b[k]) * Y + t.c[k] >= 0;
            n += inside;
        }
    return n;
}

TEST(SetupReject, DropsExactlyTheTrianglesThatCoverNoPixelCentre) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> pos(2.0f, 60.0f), size(0.05f, 3.0f), unit(-1.0f, 1.0f);
    int dropped = 0, kept = 0, keptCovering = 0;
    for (int i = 0; i < 20000; ++i) {
        const float x = pos(rng), y = pos(rng), s = size(rng);
        // Some vertices exactly on pixel centres and edges, to exercise the fill rule.
        auto snapHalf = [&](float v) { return i % 7 == 0 ? std::floor(v) + 0.5f : v; };
        const WindowVertex a = at(snapHalf(x), snapHalf(y)), b = at(x + s * unit(rng), y + s * unit(rng)),
                           c = at(x + s * unit(rng), y + s * unit(rng));
        for (bool back : {false, true}) {
            const std::optional<TriangleSetup> full = setupTriangle(a, b, c, back, 64, 64);
            bool noSample = false;
            const std::optional<TriangleSetup> lean = setupTriangle(a, b, c, back, 64, 64, nullptr, nullptr, &noSample);
            if (!full) {
                ASSERT_FALSE(lean);
                ASSERT_FALSE(noSample) << "only triangles that would be set up are counted";
                continue;
            }
            const int covered = centresCovered(*full);
            if (!lean) {
                ASSERT_TRUE(noSample);
                ASSERT_EQ(covered, 0) << "triangle " << i << " was dropped but covers " << covered << " centres";
                ++dropped;
            } else {
                ASSERT_FALSE(noSample);
                ++kept;
                keptCovering += covered > 0;
            }
        }
    }
    // Both outcomes occur often, and the few-candidate test keeps few empty triangles.
    EXPECT_GT(dropped, 2000);
    EXPECT_GT(kept, 2000);
    EXPECT_GT(keptCovering, kept * 8 / 10);
}

}  // namespace
}  // namespace prism::raster
