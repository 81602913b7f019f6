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

/// A picture of where two images differ: black where equal, brighter where the difference is
/// larger (|a - b| scaled so the largest difference is white), for eyes rather than numbers.
Image8 differenceImage(const Image8& a, const Image8& b);

}  // namespace prism
