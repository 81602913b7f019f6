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

}  // namespace prism
