// prism explain pixel: everything that reached one pixel. The library (prism/explain/pixel.h)
// renders, probes and formats; this file reads the command line and prints.
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <iostream>

#include "cli/commands.h"
#include "prism/explain/pixel.h"
#include "prism/util/parallel.h"

namespace prism::cli {

namespace {

const char* kPixelHelp = R"HELP(usage: prism explain pixel [SCENE] --at X,Y [render options] [--json]

Everything that reached pixel (X, Y) of the image `prism render SCENE` with the same options
would write (row 0 at the top, as in the PNG; SCENE a scene file, a mesh file, or nothing for
the built-in demo), in drawing order:
  rasterizer: each fragment's object and triangle (numbered as --id-out numbers them), its
    three vertices through model, view, projection, clip, NDC and window, the screen-space and
    the perspective-correct barycentrics (b_i = (l_i / w_i) / sum(l_j / w_j)) with an attribute
    interpolated both ways, its depth and the depth test against the buffer at that moment
    (GL_LESS); for the winner, the lighting term by term (flat, Gouraud or Phong), the texture
    lookup and the final 8-bit colour. With --samples N the sample explained is the one the
    resolve keeps (the nearest); the colour is the average of the samples.
  --renderer raycast: the primary ray, every object tested with its t, the nearest hit, the
    shadow rays and the lighting.
The fragments come from the renderer itself (each primitive of the pixel's tile drawn once more
into a one-pixel target), so the winner's triangle, depth and colour are what --id-out,
--depth-out and the image hold at that pixel.

options:
  --at X,Y        the pixel (required): column X from the left, row Y from the top
  --json          print JSON: {"pixel": [x, y], "fragments": [...], "winner": {"triangle": id,
                  "depth": window_depth, "color": [r, g, b]}} (winner null where nothing was drawn)
  any `prism render` option (camera, lights, material, --shade, --samples, --renderer ...)

examples:
  prism explain pixel --at 320,240
  prism explain pixel scenes/teapot.json --at 400,300 --shade phong
  prism explain pixel scenes/demo.json --at 100,200 --samples 4 --json
  prism explain pixel --renderer raycast --shadows --at 320,240
)HELP";

}  // namespace

int runExplainPixel(const std::vector<std::string>& args) {
    std::vector<std::string> rest;
    std::optional<std::array<int, 2>> at;
    bool json = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kPixelHelp, stdout);
            return 0;
        }
        if (a == "--json") {
            json = true;
            continue;
        }
        if (a == "--at" || a.rfind("--at=", 0) == 0) {
            std::string v;
            if (a == "--at") {
                if (i + 1 >= args.size()) throw UsageError("--at needs a value X,Y");
                v = args[++i];
            } else {
                v = a.substr(5);
            }
            at = parsePixel(v);
            continue;
        }
        refuseOutputFlag(a, "explain pixel");
        rest.push_back(a);
    }
    if (!at) throw UsageError("--at X,Y is required (see 'prism explain pixel --help')");
    const PreparedScene prepared = prepareRenderScene(rest);
    ThreadPool pool(prepared.file.settings.threads);
    const PixelExplanation e =
        explainPixel(prepared.file.scene, prepared.file.settings, prepared.file.renderer, (*at)[0], (*at)[1], pool);
    std::cout << (json ? e.json + "\n" : e.text);
    return 0;
}

const char* explainPixelHelp() { return kPixelHelp; }

}  // namespace prism::cli
