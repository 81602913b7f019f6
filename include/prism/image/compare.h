// prism/image/compare.h -- how different two images are (for `prism diff`, snapshot tests and
// the differential tests against OpenGL and Embree).
#pragma once

#include <cstddef>

#include "prism/image/image_io.h"

namespace prism {

struct ImageDifference {
    double psnr = 0;            ///< over R, G, B with peak 255; +inf for identical images
    double mse = 0;             ///< mean squared channel difference
    int maxDifference = 0;      ///< largest absolute channel difference, 0..255
    std::size_t differingPixels = 0;
    std::size_t pixels = 0;
};

/// Compares the RGB channels of two images of the same size. Throws prism::Error otherwise.
ImageDifference compareImages(const Image8& a, const Image8& b);

/// How different two PFM images are (depth, distance, AOVs): per value, NaN equals NaN and an
/// infinity equals the same infinity; any other mismatch with a NaN or an infinity is an infinite
/// difference.
struct FloatDifference {
    double maxDifference = 0;   ///< largest absolute difference of one value
    double psnr = 0;            ///< over every value, peak = the range of A's finite values; +inf if identical
    std::size_t differingPixels = 0;
    std::size_t pixels = 0;
};
/// Compares two PFM images of the same size and channel count. Throws prism::Error otherwise.
FloatDifference compareFloatImages(const FloatImage& a, const FloatImage& b);
/// Where two PFM images differ, as an 8-bit picture in file order (top row first): grey
/// |a - b| scaled so the largest finite difference is white; red where one is NaN or infinite.
Image8 differenceImage(const FloatImage& a, const FloatImage& b);

/// A picture of where two images differ: black where equal, brighter where the difference is
/// larger (|a - b| scaled so the largest difference is white), for eyes rather than numbers.
Image8 differenceImage(const Image8& a, const Image8& b);

}  // namespace prism
