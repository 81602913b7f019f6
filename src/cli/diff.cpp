// prism diff A B: how different two images are; exit status 1 over a threshold, so it can gate
// snapshot tests (0: within the threshold, 1: over it, 2: trouble).
#include <cmath>
#include <cstdio>

#include "cli/commands.h"
#include "prism/image/compare.h"
#include "prism/util/error.h"

namespace prism::cli {

namespace {
const char* kDiffHelp = R"HELP(usage: prism diff A.png B.png [--max-diff N] [--min-psnr DB] [--out diff.png]

Compares two images of the same size and prints the PSNR (dB, over R, G, B, peak 255; inf when
identical), the largest channel difference (0-255) and how many pixels differ.

Exit status: 0 when the images are within the threshold, 1 when they are not, 2 on trouble
(a missing file, different sizes, a bad option). The threshold: by default any difference
fails; --max-diff N allows channel differences up to N; --min-psnr DB requires PSNR >= DB.

options:
  --max-diff N     the largest channel difference allowed (0-255, default 0)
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
    int maxDiff = 0;
    double minPsnr = -1;
    std::string out;
    bool quiet = false;
    try {
        ArgReader r(args);
        while (r.next()) {
            const std::string f = r.current();
            if (!r.isFlag()) files.push_back(f);
            else if (f == "--help" || f == "-h") { std::fputs(kDiffHelp, stdout); return 0; }
            else if (f == "--max-diff") maxDiff = r.intValue(0, 255);
            else if (f == "--min-psnr") minPsnr = r.floatValue();
            else if (f == "--out") out = r.value();
            else if (f == "--quiet" || f == "-q") quiet = true;
            else throw UsageError("unknown option '" + f + "' (see 'prism diff --help')");
        }
        if (files.size() != 2) throw UsageError("expected two images, got " + std::to_string(files.size()) + " (see 'prism diff --help')");
        const Image8 a = readImage(files[0]), b = readImage(files[1]);
        const ImageDifference d = compareImages(a, b);
        const bool pass = minPsnr >= 0 ? d.psnr >= minPsnr : d.maxDifference <= maxDiff;
        if (!out.empty()) writeImage(out, differenceImage(a, b));
        if (!quiet) {
            std::printf("psnr=%s max_diff=%d differing_pixels=%zu pixels=%zu\n",
                        std::isinf(d.psnr) ? "inf" : std::to_string(d.psnr).c_str(), d.maxDifference,
                        d.differingPixels, d.pixels);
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
