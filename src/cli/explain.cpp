// prism explain: the pipeline's algebra with numbers.
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/commands.h"
#include "cli/explain_format.h"
#include "prism/explain/point.h"
#include "prism/math/chain.h"
#include "prism/scene/transform_expr.h"

namespace prism::cli {

namespace {

const char* kExplainHelp = R"HELP(usage: prism explain [point] --point X,Y,Z [options]
       prism explain ray --origin X,Y,Z --dir X,Y,Z (--sphere ... | --plane ... | --triangle ...)
       prism explain curve (--bezier "x,y;..." | --bspline "x,y;..." --degree P --knots ...) --u U
       prism explain line --from X0,Y0 --to X1,Y1          (Bresenham, step by step)
       prism explain clip --v0 X,Y,Z,W --v1 ... --v2 ...   (Sutherland-Hodgman in clip space)
       prism explain triangle --v0 X,Y --v1 ... --v2 ... [--pixel PX,PY]   (edge functions, fill rule)
       prism explain shade --point X,Y,Z --normal X,Y,Z [--light ...]      (Blinn-Phong, term by term)
       prism explain shade --triangle "P0;P1;P2" --normals "N0;N1;N2" --bary L0,L1,L2  (flat vs Gouraud vs Phong)
       prism explain texture --uv S,T [--wrap ...] [--filter ...] [--lod L | --duv ...]  (wrap, texels, weights, mip)
       prism explain texture --map sphere|cylinder --point X,Y,Z     (generated texture coordinates)
       prism explain normals --mesh FILE|cube|sphere --vertex N [--weight area|angle]  (vertex normals)
       prism explain pixel [SCENE] --at X,Y [render options] [--json]   (everything that reached one pixel)
       prism explain shadow [SCENE] --at X,Y [--light N] [render options] [--json]   (the shadow-map test)

Shows, with numbers, how a point in object space reaches a pixel: every matrix (M, V = R * T,
P, viewport) and the point at every stage (object, world, camera, clip, NDC, window), and
whether it is clipped and why.

options:
  --point x,y,z        the point, in object space (required)
  --model "EXPR"       the modeling transform, e.g. "translate(1,0,0) rotate(30,0,1,0) scale(2)"
                       (read left to right like the OpenGL calls: M = T * R * S)
  --eye x,y,z          camera position            (default 0,0,5)
  --target x,y,z       the point looked at        (default 0,0,0)
  --gaze x,y,z         the viewing direction instead of --target (target = eye + gaze, the
                       course's gaze vector g; w = -normalize(g))
  --up x,y,z           up direction               (default 0,1,0)
  --fovy DEG           vertical field of view     (default 45)
  --near N --far F     clipping planes            (default 0.1, 100)
  --ortho HALF_HEIGHT  orthographic projection instead, top = HALF_HEIGHT
  --width W --height H the window in pixels       (default 640 x 480)
  --json               print the same as JSON

examples:
  prism explain --point 1,2,3
  prism explain --point 1,2,3 --model "translate(1,0,0) rotate(30,0,1,0) scale(2)" --eye 0,0,5 \
      --target 0,0,0 --up 0,1,0 --fovy 45 --width 640 --height 480 --near 0.1 --far 100
  prism explain --point 0,0,-200 --json
)HELP";

void printMatrix(std::ostream& out, const Mat4d& m, const char* indent = "    ") {
    for (int r = 0; r < 4; ++r) {
        out << indent << "[";
        for (int c = 0; c < 4; ++c) {
            char buf[32];
            std::snprintf(buf, sizeof buf, "%12.6g", m(r, c) == 0 ? 0.0 : m(r, c));
            out << buf;
        }
        out << " ]\n";
    }
}
int explainPoint(const std::vector<std::string>& args) {
    ChainSetup setup;
    std::optional<Vec3d> point, gaze;
    bool targetGiven = false;
    std::string modelText;
    bool json = false;
    ArgReader r(args);
    while (r.next()) {
        const std::string& f = r.current();
        if (f == "--help" || f == "-h") { std::fputs(kExplainHelp, stdout); return 0; }
        else if (f == "--point") point = r.vec3dValue();
        else if (f == "--model") modelText = r.value();
        else if (f == "--eye") setup.eye = r.vec3dValue();
        else if (f == "--target") { setup.target = r.vec3dValue(); targetGiven = true; }
        else if (f == "--gaze") gaze = r.vec3dValue();
        else if (f == "--up") setup.up = r.vec3dValue();
        else if (f == "--fovy") setup.fovy = r.doubleValue();
        else if (f == "--near") setup.near = r.doubleValue();
        else if (f == "--far") setup.far = r.doubleValue();
        else if (f == "--ortho") {
            setup.orthoHalfHeight = r.doubleValue();
            if (!(setup.orthoHalfHeight > 0)) throw UsageError("--ortho: the half height must be > 0");
        }
        else if (f == "--width") setup.width = r.intValue(1, 65536);
        else if (f == "--height") setup.height = r.intValue(1, 65536);
        else if (f == "--json") json = true;
        else throw UsageError("unknown option '" + f + "' (see 'prism explain --help')");
    }
    if (!point) throw UsageError("--point x,y,z is required (see 'prism explain --help')");
    if (gaze) {
        if (targetGiven) throw UsageError("give --target or --gaze, not both");
        if (!(length(*gaze) > 0)) throw UsageError("--gaze must not be zero");
        setup.target = setup.eye + *gaze;
    }
    std::vector<TransformFactor> factors;
    if (!modelText.empty()) {
        factors = parseTransformFactors(modelText);
        setup.model = parseTransform(modelText);
    }
    const PointChain c = traceChain(*point, setup);
    const double aspect = double(setup.width) / double(setup.height);

    if (json) {
        std::cout << pointChainJson(c, factors) << "\n";
        return 0;
    }

    std::ostream& out = std::cout;
    out << "How the point " << vec(*point, 3) << " reaches a pixel\n\n";
    out << "1. Model matrix M" << (modelText.empty() ? " (identity)" : " = " + modelText) << "\n";
    if (factors.size() > 1) {
        std::string names;
        for (std::size_t i = 0; i < factors.size(); ++i) names += (i ? " * " : "") + std::string(1, char('A' + i));
        out << "   the product of its factors, left to right (the last one acts on the point first): M = " << names << "\n";
        for (std::size_t i = 0; i < factors.size(); ++i) {
            out << "   " << char('A' + i) << " = " << factors[i].text << "\n";
            printMatrix(out, factors[i].matrix, "      ");
        }
        out << "   M =\n";
    }
    printMatrix(out, c.model);
    out << "\n2. View matrix V = R * T (look-at: eye " << vec(setup.eye, 3) << ", target " << vec(setup.target, 3)
        << ", up " << vec(setup.up, 3) << ")\n"
        << "   camera frame: w = normalize(eye - target) = " << vec(c.view.w, 3) << "\n"
        << "                 u = normalize(up x w)       = " << vec(c.view.u, 3) << "\n"
        << "                 v = w x u                   = " << vec(c.view.v, 3) << "\n"
        << "   R (rows u, v, w: rotates the camera frame onto x, y, z):\n";
    printMatrix(out, c.view.rotation);
    out << "   T (translates by -eye, so the eye goes to the origin):\n";
    printMatrix(out, c.view.translation);
    out << "   V = R * T:\n";
    printMatrix(out, c.view.view);
    if (setup.orthoHalfHeight > 0)
        out << "\n3. Projection P = orthographic(l = " << num(-setup.orthoHalfHeight * aspect) << ", r = "
            << num(setup.orthoHalfHeight * aspect) << ", b = " << num(-setup.orthoHalfHeight) << ", t = "
            << num(setup.orthoHalfHeight) << ", n = " << num(setup.near) << ", f = " << num(setup.far) << ")\n";
    else
        out << "\n3. Projection P = perspective(fovy = " << num(setup.fovy) << " deg, aspect = " << num(aspect)
            << ", near = " << num(setup.near) << ", far = " << num(setup.far) << ")\n";
    printMatrix(out, c.projection);
    out << "\n4. Viewport (" << setup.width << " x " << setup.height
        << "): x_w = (x + 1) W / 2, y_w = (y + 1) H / 2, depth = (z + 1) / 2\n";
    printMatrix(out, c.viewport);
    out << "\nThe point at every stage:\n"
        << "  object  p                 = " << vec(c.object, 4) << "\n"
        << "  world   M * p             = " << vec(c.world, 4) << "\n"
        << "  camera  V * world         = " << vec(c.camera, 4) << "   (the camera looks down -z)\n"
        << "  clip    P * camera        = " << vec(c.clip, 4) << "   (x, y, z, w)\n";
    if (c.clip.w > 0) {
        out << "  NDC     clip.xyz / w      = " << vec(c.ndc, 3) << "\n"
            << "  window  viewport * NDC    = x " << num(c.window.x) << ", y " << num(c.window.y) << ", depth "
            << num(c.window.z) << "\n"
            << "  pixel   column " << c.pixelX << ", row " << c.pixelRowFromBottom << " from the bottom (row "
            << c.pixelRowFromTop << " from the top of the image file)\n";
    } else {
        out << "  NDC     undefined: w <= 0, the divide would mirror the point through the eye\n";
    }
    out << "\nClipping (inside when -w <= x, y, z <= w): ";
    if (!c.clipped) out << "inside the view volume, drawn\n";
    else {
        out << "clipped\n";
        for (const auto& why : c.clipReasons) out << "  - " << why << "\n";
    }
    return 0;
}

}  // namespace

int runExplain(const std::vector<std::string>& args) {
    if (!args.empty() && args[0] == "point") return explainPoint({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "ray") return runExplainRay({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "curve") return runExplainCurve({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "texture") return runExplainTexture({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "normals") return runExplainNormals({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "pixel") return runExplainPixel({args.begin() + 1, args.end()});
    if (!args.empty() && args[0] == "shadow") return runExplainShadow({args.begin() + 1, args.end()});
    for (const char* topic : {"line", "clip", "triangle", "shade"})
        if (!args.empty() && args[0] == topic) return runExplainPipeline(topic, {args.begin() + 1, args.end()});
    if (args.empty()) {
        std::fputs(kExplainHelp, stderr);
        return 2;
    }
    return explainPoint(args);
}

const char* explainHelp() { return kExplainHelp; }

}  // namespace prism::cli
