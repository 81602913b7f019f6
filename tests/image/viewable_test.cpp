// Viewable buffers: depth linearised (the inverse of the projection's depth mapping) and
// stretched over the visible range, distance likewise, the heat map's ends.
#include <gtest/gtest.h>

#include "prism/image/viewable.h"
#include "prism/math/transform.h"

using namespace prism;

namespace {
int greyAt(const Image8& img, int x, int yTop) { return channel(img.pixels[std::size_t(yTop * img.width + x)], 0); }
}  // namespace

TEST(Viewable, LinearDepthInvertsTheProjection) {
    const double n = 0.5, f = 80;
    const Mat4d p = perspective(45.0, 1.5, n, f), o = orthographic(-2.0, 2.0, -1.0, 1.0, n, f);
    for (double d : {0.5, 0.7, 3.0, 17.0, 79.0}) {
        const Vec4d cp = p * Vec4d(0.1, 0.2, -d, 1), co = o * Vec4d(0.1, 0.2, -d, 1);
        const float zp = float((cp.z / cp.w + 1) / 2), zo = float((co.z / co.w + 1) / 2);
        EXPECT_NEAR(linearDepth(zp, n, f, false), d, 1e-5 * d * d) << d;  // float window depth: error grows as d^2
        EXPECT_NEAR(linearDepth(zo, n, f, true), d, 1e-4) << d;
    }
}

TEST(Viewable, DepthIsStretchedOverTheVisibleRange) {
    // Three drawn pixels at eye depths 2, 4 and 6 (window depth from the perspective mapping),
    // one empty (depth 1), bottom row first.
    const double n = 1, f = 100;
    auto window = [&](double d) {
        const Vec4d c = perspective(45.0, 1.0, n, f) * Vec4d(0, 0, -d, 1);
        return float((c.z / c.w + 1) / 2);
    };
    Framebuffer fb(4, 1, 0);
    fb.depth = {window(2), window(4), window(6), 1.0f};
    ViewableRange r;
    const Image8 img = viewableDepth(fb, n, f, false, &r);
    EXPECT_TRUE(r.any);
    EXPECT_NEAR(r.lo, 2, 1e-3);
    EXPECT_NEAR(r.hi, 6, 1e-3);
    EXPECT_EQ(greyAt(img, 0, 0), 255);  // nearest white
    EXPECT_EQ(greyAt(img, 2, 0), 40);   // farthest dark grey
    EXPECT_NEAR(greyAt(img, 1, 0), (255 + 40) / 2, 1);  // linear in eye depth, not in window depth
    EXPECT_EQ(greyAt(img, 3, 0), 0);    // nothing drawn: black
    // File order: a two-row buffer's bottom row is the image's last row.
    Framebuffer tall(1, 2, 0);
    tall.depth = {window(2), window(6)};
    const Image8 t = viewableDepth(tall, n, f, false);
    EXPECT_EQ(greyAt(t, 0, 1), 255);
    EXPECT_EQ(greyAt(t, 0, 0), 40);
}

TEST(Viewable, DistanceAndHeatMap) {
    Framebuffer fb(3, 1, 0);
    fb.enableDistance();
    fb.distance = {3.0f, 9.0f, std::numeric_limits<float>::infinity()};
    ViewableRange r;
    const Image8 img = viewableDistance(fb, &r);
    EXPECT_EQ(r.lo, 3);
    EXPECT_EQ(r.hi, 9);
    EXPECT_EQ(greyAt(img, 0, 0), 255);
    EXPECT_EQ(greyAt(img, 1, 0), 40);
    EXPECT_EQ(greyAt(img, 2, 0), 0);
    const Image8 h = heatMap({0, 1, 4, 7}, 4, 1, &r);
    EXPECT_EQ(r.hi, 7);
    EXPECT_EQ(h.pixels[0], packRgba8(0, 0, 0));
    EXPECT_EQ(h.pixels[3], packRgba8(255, 255, 255));
    EXPECT_LT(channel(h.pixels[1], 0) + channel(h.pixels[1], 1), channel(h.pixels[1], 2) + 40);  // dark blue
    EXPECT_NE(h.pixels[2], h.pixels[1]);
}
