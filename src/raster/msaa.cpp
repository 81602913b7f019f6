// Multisampling: the sample patterns (offsets inside a pixel) and the resolve.
//
// Coverage and depth are evaluated per sample; the fragment colour is computed once per pixel
// (at the pixel centre, as OpenGL's multisampling without per-sample shading) and stored in every
// covered sample that passes the depth test. The resolve averages the samples (a box filter).
#include <string>

#include "prism/raster/pipeline.h"
#include "prism/util/error.h"

namespace prism::raster {

namespace {
// Offsets from the pixel's lower-left corner in 1/256 pixel, on a 1/16 grid: the standard
// Direct3D/Vulkan patterns (y flipped does not matter, the patterns are point-symmetric enough
// for a box filter). 4 samples: the rotated grid, four distinct rows and columns, so near
// horizontal and near vertical edges get 5 coverage levels instead of 3 with an ordered grid.
constexpr std::array<int, 2> kPattern1[] = {{128, 128}};
constexpr std::array<int, 2> kPattern2[] = {{192, 192}, {64, 64}};
constexpr std::array<int, 2> kPattern4[] = {{96, 32}, {224, 96}, {32, 160}, {160, 224}};
constexpr std::array<int, 2> kPattern8[] = {{144, 80}, {112, 176}, {208, 144}, {80, 48},
                                            {48, 208}, {16, 112}, {176, 240}, {240, 16}};
}  // namespace

std::span<const std::array<int, 2>> samplePattern(int samples) {
    switch (samples) {
        case 1: return kPattern1;
        case 2: return kPattern2;
        case 4: return kPattern4;
        case 8: return kPattern8;
        default:
            throw Error("unsupported sample count " + std::to_string(samples) +
                        " (the rasterizer supports 1, 2, 4 or 8 samples per pixel)");
    }
}

}  // namespace prism::raster
