// prism diff A B: how different two images are; exit status 1 over a threshold, so it can gate
// snapshot tests (0: within the threshold, 1: over it, 2: trouble).
#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "prism/image/compare.h"
#include "prism/util/error.h"
#include "prism/util/input_file.h"

namespace prism::cli {

namespace {
const char* kDiffHelp = R"HELP(usage: prism diff A.png B.png [--max-diff N] [--min-psnr DB] [--out diff.png]

Compares two images of the same size and prints the PSNR (dB, over R, G, B, peak 255; inf when
identical), the largest channel difference (0-255) and how many pixels differ. Two PFM files
(prism render's --depth-out, --distance-out, --normal-out/--uv-out/--id-out .pfm, one or three
channels) are compared value by value: the largest difference is in the files' own units, the
PSNR's peak is the range of A's finite values, and NaN equals NaN, inf equals inf.

Exit status: 0 when the images are within the threshold, 1 when they are not, 2 on trouble
(a missing file, different sizes, a bad option). The threshold: by default any difference
fails; --max-diff N allows channel differences up to N; --min-psnr DB requires PSNR >= DB.

options:
  --max-diff N     the largest channel difference allowed (0-255, default 0; for PFM files a
                   value difference, e.g. 1e-6)
  --min-psnr DB    the smallest PSNR allowed (instead of --max-diff)
  --out FILE.png   write a picture of where the images differ
  -q, --quiet      print nothing; only the exit status tells

examples:
  prism diff expected.png actual.png
  prism diff golden.png new.png --min-psnr 40 --out where.png
)HELP";
}  // namespace

int runDiff(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    double maxDiff = 0;
    double minPsnr = -1;
    std::string out;
    bool quiet = false;
    try {
        ArgReader r(args);
        while (r.next()) {
            const std::string f = r.current();
            if (!r.isFlag()) files.push_back(f);
            else if (f == "--help" || f == "-h") { std::fputs(kDiffHelp, stdout); return 0; }
            else if (f == "--max-diff") {
                maxDiff = r.doubleValue();
                if (!(maxDiff >= 0) || !std::isfinite(maxDiff))
                    throw UsageError("--max-diff: expected a number >= 0");
            }
            else if (f == "--min-psnr") minPsnr = r.floatValue();
            else if (f == "--out") out = r.value();
            else if (f == "--quiet" || f == "-q") quiet = true;
            else throw UsageError("unknown option '" + f + "' (see 'prism diff --help')");
        }
        if (files.size() != 2) throw UsageError("expected two images, got " + std::to_string(files.size()) + " (see 'prism diff --help')");
        // Both files are read whole first (readInputFile: no FIFO, no device, no folder), then
        // decoded by their content: two PFM files, or two 8-bit images.
        const std::string bytesA = readInputFile(files[0], kDefaultMaxInputBytes, "");
        const std::string bytesB = readInputFile(files[1], kDefaultMaxInputBytes, "");
        const bool pfmA = looksLikePfm(bytesA), pfmB = looksLikePfm(bytesB);
        if (pfmA != pfmB)
            throw Error((pfmA ? files[0] : files[1]) + " is a PFM file and " + (pfmA ? files[1] : files[0]) +
                        " is not: prism diff compares two PFM files or two 8-bit images");
        double psnr = 0, largest = 0;
        std::size_t differing = 0, pixels = 0;
        std::string largestText;
        if (pfmA) {
            const FloatImage a = decodePfm(bytesA, files[0]), b = decodePfm(bytesB, files[1]);
            const FloatDifference d = compareFloatImages(a, b);
            psnr = d.psnr;
            largest = d.maxDifference;
            differing = d.differingPixels;
            pixels = d.pixels;
            char buf[64];
            std::snprintf(buf, sizeof buf, "%.9g", largest);
            largestText = buf;
            if (!out.empty()) writeImage(out, differenceImage(a, b));
        } else {
            const Image8 a = decodeImage(bytesA, files[0]), b = decodeImage(bytesB, files[1]);
            const ImageDifference d = compareImages(a, b);
            psnr = d.psnr;
            largest = d.maxDifference;
            differing = d.differingPixels;
            pixels = d.pixels;
            largestText = std::to_string(d.maxDifference);
            if (!out.empty()) writeImage(out, differenceImage(a, b));
        }
        const bool pass = minPsnr >= 0 ? psnr >= minPsnr : largest <= maxDiff;
        if (!quiet) {
            std::printf("psnr=%s max_diff=%s differing_pixels=%zu pixels=%zu\n",
                        std::isinf(psnr) ? "inf" : std::to_string(psnr).c_str(), largestText.c_str(), differing, pixels);
            std::printf("%s\n", pass ? "within the threshold" : "over the threshold");
        }
        return pass ? 0 : 1;
    } catch (const UsageError& e) {
        std::fprintf(stderr, "prism diff: %s\n", e.what());
        return 2;
    } catch (const Error& e) {
        std::fprintf(stderr, "prism diff: error: %s\n", e.what());
        return 2;
    }
}

const char* diffHelp() { return kDiffHelp; }

}  // namespace prism::cli
