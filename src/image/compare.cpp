#include "prism/image/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "prism/util/error.h"

namespace prism {

namespace {
void requireSameSize(const Image8& a, const Image8& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("the images differ in size: " + std::to_string(a.width) + " x " + std::to_string(a.height) +
                    " and " + std::to_string(b.width) + " x " + std::to_string(b.height));
}
}  // namespace

ImageDifference compareImages(const Image8& a, const Image8& b) {
    requireSameSize(a, b);
    ImageDifference d;
    d.pixels = a.pixels.size();
    double sum = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        int worst = 0;
        for (int c = 0; c < 3; ++c) {
            const int e = std::abs(int(channel(a.pixels[i], c)) - int(channel(b.pixels[i], c)));
            sum += double(e) * double(e);
            worst = std::max(worst, e);
        }
        d.maxDifference = std::max(d.maxDifference, worst);
        if (worst) ++d.differingPixels;
    }
    d.mse = d.pixels ? sum / (3.0 * double(d.pixels)) : 0.0;
    d.psnr = d.mse == 0 ? std::numeric_limits<double>::infinity() : 10.0 * std::log10(255.0 * 255.0 / d.mse);
    return d;
}

Image8 differenceImage(const Image8& a, const Image8& b) {
    requireSameSize(a, b);
    int peak = 1;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c)
            peak = std::max(peak, std::abs(int(channel(a.pixels[i], c)) - int(channel(b.pixels[i], c))));
    Image8 out{a.width, a.height, std::vector<Rgba8>(a.pixels.size())};
    for (std::size_t i = 0; i < a.pixels.size(); ++i) {
        std::uint8_t v[3];
        for (int c = 0; c < 3; ++c)
            v[c] = std::uint8_t(255 * std::abs(int(channel(a.pixels[i], c)) - int(channel(b.pixels[i], c))) / peak);
        out.pixels[i] = packRgba8(v[0], v[1], v[2]);
    }
    return out;
}

namespace {
void requireSameShape(const FloatImage& a, const FloatImage& b) {
    if (a.width != b.width || a.height != b.height || a.channels != b.channels)
        throw Error("the images differ in size: " + std::to_string(a.width) + " x " + std::to_string(a.height) + " x " +
                    std::to_string(a.channels) + " and " + std::to_string(b.width) + " x " + std::to_string(b.height) +
                    " x " + std::to_string(b.channels) + " (width x height x channels)");
}

/// |a - b| with NaN == NaN and inf == inf; +inf for any other mismatch involving a non-finite value.
double valueDifference(float a, float b) {
    if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0.0 : INFINITY;
    if (!std::isfinite(a) || !std::isfinite(b)) return a == b ? 0.0 : INFINITY;
    return std::abs(double(a) - double(b));
}
}  // namespace

FloatDifference compareFloatImages(const FloatImage& a, const FloatImage& b) {
    requireSameShape(a, b);
    FloatDifference d;
    d.pixels = std::size_t(a.width) * std::size_t(a.height);
    double lo = INFINITY, hi = -INFINITY, sum = 0;
    for (float v : a.values)
        if (std::isfinite(v)) {
            lo = std::min(lo, double(v));
            hi = std::max(hi, double(v));
        }
    const std::size_t c = std::size_t(a.channels);
    for (std::size_t i = 0; i < d.pixels; ++i) {
        bool differs = false;
        for (std::size_t k = 0; k < c; ++k) {
            const double e = valueDifference(a.values[i * c + k], b.values[i * c + k]);
            d.maxDifference = std::max(d.maxDifference, e);
            sum += e * e;
            differs |= e != 0;
        }
        d.differingPixels += differs ? 1 : 0;
    }
    const double mse = sum / double(std::max<std::size_t>(a.values.size(), 1));
    const double peak = hi > lo ? hi - lo : 1.0;
    d.psnr = mse == 0 ? INFINITY : 10 * std::log10(peak * peak / mse);
    return d;
}

Image8 differenceImage(const FloatImage& a, const FloatImage& b) {
    requireSameShape(a, b);
    const std::size_t c = std::size_t(a.channels), w = std::size_t(a.width), h = std::size_t(a.height);
    double peak = 0;
    for (std::size_t i = 0; i < a.values.size(); ++i) {
        const double e = valueDifference(a.values[i], b.values[i]);
        if (std::isfinite(e)) peak = std::max(peak, e);
    }
    Image8 out{a.width, a.height, std::vector<Rgba8>(w * h)};
    for (std::size_t y = 0; y < h; ++y)
        for (std::size_t x = 0; x < w; ++x) {
            const std::size_t i = y * w + x;  // PFM rows run bottom to top; the picture's top to bottom
            double e = 0;
            for (std::size_t k = 0; k < c; ++k) e = std::max(e, valueDifference(a.values[i * c + k], b.values[i * c + k]));
            const std::uint8_t v = std::isfinite(e) ? std::uint8_t(peak > 0 ? 255.0 * e / peak : 0) : 0;
            out.pixels[(h - 1 - y) * w + x] = std::isfinite(e) ? packRgba8(v, v, v) : packRgba8(255, 0, 0);
        }
    return out;
}

}  // namespace prism
