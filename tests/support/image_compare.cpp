#include "support/image_compare.h"

#include "prism/image/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include "prism/image/image_io.h"
#include "prism/util/error.h"

namespace prism::test {

namespace {

void requireSameSize(const Framebuffer& a, const Framebuffer& b) {
    if (a.width != b.width || a.height != b.height)
        throw Error("image_compare: sizes differ (" + std::to_string(a.width) + "x" + std::to_string(a.height) +
                    " vs " + std::to_string(b.width) + "x" + std::to_string(b.height) + ")");
}

int channelDiff(Rgba8 p, Rgba8 q, int c) { return std::abs(int(channel(p, c)) - int(channel(q, c))); }

}  // namespace

std::string ImageDiff::summary() const {
    std::ostringstream s;
    s << width << "x" << height << " psnr=" << psnr << "dB maxChannelDiff=" << maxChannelDiff
      << " differingPixels=" << differingPixels << " coverageMismatches=" << coverageMismatches
      << " coveredBoth=" << coveredBoth << " maxDepthDiff=" << maxDepthDiff << " meanDepthDiff=" << meanDepthDiff
      << " depthOutliers=" << depthOutliers;
    if (maxDepthX >= 0) s << " maxDepthAt=(" << maxDepthX << "," << maxDepthY << ")";
    return s.str();
}

bool covered(const Framebuffer& fb, int x, int y, Rgba8 background) {
    const std::size_t i = fb.index(x, y);
    // Alpha is not part of the picture: compare RGB only.
    const bool colored = (fb.color[i] & 0x00ffffffu) != (background & 0x00ffffffu);
    return colored || (!fb.depth.empty() && fb.depth[i] < 1.0f);
}

double psnr(const Framebuffer& a, const Framebuffer& b) {
    requireSameSize(a, b);
    // The library's measure (prism diff uses it too); row order does not change it.
    return compareImages(toImage(a), toImage(b)).psnr;
}

ImageDiff compare(const Framebuffer& a, const Framebuffer& b, Rgba8 background, double depthTolerance) {
    requireSameSize(a, b);
    if (a.depth.size() != a.color.size() || b.depth.size() != b.color.size())
        throw Error("image_compare: a framebuffer has no depth buffer");
    ImageDiff d;
    d.width = a.width;
    d.height = a.height;
    d.psnr = psnr(a, b);
    double depthSum = 0;
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) {
            const std::size_t i = a.index(x, y);
            int pixelMax = 0;
            for (int c = 0; c < 3; ++c) pixelMax = std::max(pixelMax, channelDiff(a.color[i], b.color[i], c));
            d.maxChannelDiff = std::max(d.maxChannelDiff, pixelMax);
            if (pixelMax > 0) ++d.differingPixels;
            const bool ca = covered(a, x, y, background), cb = covered(b, x, y, background);
            if (ca != cb) ++d.coverageMismatches;
            if (!(ca && cb)) continue;
            ++d.coveredBoth;
            const double dz = std::abs(double(a.depth[i]) - double(b.depth[i]));
            depthSum += dz;
            if (dz > depthTolerance) ++d.depthOutliers;
            if (dz > d.maxDepthDiff || d.maxDepthX < 0) {
                d.maxDepthDiff = dz;
                d.maxDepthX = x;
                d.maxDepthY = y;
            }
        }
    d.meanDepthDiff = d.coveredBoth ? depthSum / double(d.coveredBoth) : 0.0;
    return d;
}

std::string testOutputDir() {
#ifdef PRISM_BINARY_DIR
    const std::filesystem::path dir = std::filesystem::path(PRISM_BINARY_DIR) / "test-output";
#else
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "prism-test-output";
#endif
    std::filesystem::create_directories(dir);
    return dir.string();
}

std::string writeFramebuffer(const std::string& name, const Framebuffer& fb) {
    const std::string path = testOutputDir() + "/" + name + ".png";
    writeImage(path, toImage(fb));
    return path;
}

std::string writeComparison(const std::string& name, const Framebuffer& a, const Framebuffer& b, Rgba8 background,
                            int gain) {
    requireSameSize(a, b);
    const int w = a.width, h = a.height;
    // Three panels side by side, built bottom row first like a Framebuffer, then flipped once.
    Framebuffer out(3 * w, h, packRgba8(0, 0, 0));
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t i = a.index(x, y);
            out.color[out.index(x, y)] = a.color[i] | 0xff000000u;
            out.color[out.index(w + x, y)] = b.color[i] | 0xff000000u;
            Rgba8 diff;
            if (covered(a, x, y, background) != covered(b, x, y, background)) {
                diff = packRgba8(255, 0, 255);
            } else {
                std::uint8_t c[3];
                for (int k = 0; k < 3; ++k) c[k] = std::uint8_t(std::min(255, channelDiff(a.color[i], b.color[i], k) * gain));
                diff = packRgba8(c[0], c[1], c[2]);
            }
            out.color[out.index(2 * w + x, y)] = diff;
        }
    return writeFramebuffer(name, out);
}

}  // namespace prism::test
