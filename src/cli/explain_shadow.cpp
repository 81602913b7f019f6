// prism explain shadow: the rasterizer's shadow-map test at one pixel. The library
// (prism/explain/shadow.h) renders, probes, builds the maps and formats; this file reads the
// command line and prints.
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "cli/commands.h"
#include "prism/explain/shadow.h"
#include "prism/util/parallel.h"

namespace prism::cli {

namespace {

const char* kShadowHelp = R"HELP(usage: prism explain shadow [SCENE] --at X,Y [--light N] [render options] [--json]

The shadow-map test the rasterizer makes at pixel (X, Y) of the image `prism render SCENE
--shadows` with the same options would show (row 0 at the top, as in the PNG; SCENE a scene
file, a mesh file, or nothing for the built-in demo), for each light (or light N):
  the visible point p (the world position the fragment stage interpolates), the light's map
  (orthographic for a directional light, perspective for a spot, a cube face for a point
  light), p's light-space depth d and map coordinates (u, v) in texels, then per filter tap
  the texel read, the depth z it stores (the nearest surface the light sees there), that
  surface's slope m (depth change per texel), the bias = B + S * m * (1 + |ox| + |oy|), and
  the verdict: in shadow iff d - z > bias. The light's visibility is the fraction of lit taps;
  it scales the light's diffuse and specular. With no bias a surface shadows itself where
  d - z is a fraction of m (shadow acne); a large bias detaches shadows from their casters
  (peter-panning). See docs/ALGORITHMS.md, "Shadow maps".

options:
  --at X,Y        the pixel (required): column X from the left, row Y from the top
  --light N       explain light N only (default: every light)
  --json          print JSON: {"pixel": [x, y], "settings": {...}, "point": [x, y, z] or null,
                  "lights": [{"light": i, "map", "face", "depth", "uv", "taps": [{"texel",
                  "stored", "slope", "bias", "shadowed"}], "visibility"}]}
  any `prism render` option (--shadow-filter, --shadow-resolution, --shadow-bias,
  --shadow-slope-bias, camera, lights, --shade ...); --shadows is implied

examples:
  prism explain shadow --at 560,420
  prism explain shadow scenes/shadows.json --at 300,330 --shadow-bias 0 --shadow-slope-bias 0
  prism explain shadow scenes/shadows.json --at 300,330 --shadow-filter pcf 3 --light 0 --json
)HELP";

}  // namespace

int runExplainShadow(const std::vector<std::string>& args) {
    std::vector<std::string> rest;
    std::optional<std::array<int, 2>> at;
    int light = -1;
    bool json = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            std::fputs(kShadowHelp, stdout);
            return 0;
        }
        if (a == "--json") {
            json = true;
            continue;
        }
        if (a == "--at" || a == "--light") {
            if (i + 1 >= args.size()) throw UsageError(a + (a == "--at" ? " needs a value X,Y" : " needs a light index"));
            const std::string v = args[++i];
            if (a == "--light") {
                const std::vector<double> n = parseDoubles(v, 1, "--light");
                if (n[0] != std::floor(n[0]) || n[0] < 0 || n[0] > 1e6)
                    throw UsageError("--light: expected a light index >= 0, got '" + v + "'");
                light = int(n[0]);
                continue;
            }
            at = parsePixel(v);
            continue;
        }
        refuseOutputFlag(a, "explain shadow");
        if (a == "--renderer") throw UsageError("--renderer: explain shadow explains the rasterizer's shadow maps");
        rest.push_back(a);
    }
    if (!at) throw UsageError("--at X,Y is required (see 'prism explain shadow --help')");
    const PreparedScene prepared = prepareRenderScene(rest);
    ThreadPool pool(prepared.file.settings.threads);
    const ShadowExplanation e =
        explainShadow(prepared.file.scene, prepared.file.settings, (*at)[0], (*at)[1], light, pool);
    std::cout << (json ? e.json + "\n" : e.text);
    return 0;
}

const char* explainShadowHelp() { return kShadowHelp; }

}  // namespace prism::cli
