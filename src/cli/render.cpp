// prism render: a mesh file, a scene file or the built-in demo, to an image. A thin shell over
// the library: the flags become a SceneRequest and an OutputFiles (prism/api/request.h), and
// loadScene, Renderer::render and writeOutputs do the work.
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/commands.h"
#include "cli/distribute.h"
#include "prism/prism.h"
#include "prism/raster/renderer.h"
#include "prism/raster/views.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/tessellate.h"
#include "prism/scene/warnings.h"
#include "prism/util/parallel.h"

namespace prism::cli {

namespace {

const char* kRenderHelp = R"HELP(usage: prism render [INPUT] [-o OUT.png] [options]

Renders INPUT (a scene file: .json; a mesh: .obj, .ply, .stl, .gltf, .glb) or, with no INPUT,
the built-in demo scene. Flags override what a scene file says.

camera:
  --width W --height H      image size in pixels (default 800 x 600 for a mesh)
  --eye x,y,z               camera position (default: framed to the model's bounding box)
  --target x,y,z            the point looked at (default: the bounding box centre)
  --gaze x,y,z              the viewing direction instead (the course's g: target = eye + g)
  --up x,y,z                up direction (default 0,1,0)
  --fovy DEG                vertical field of view (default 45)
  --near N --far F          clipping planes (default: from the bounding box)
  --ortho HALF_HEIGHT       orthographic projection, top = HALF_HEIGHT, right = HALF_HEIGHT * aspect
  --fit                     move the bounding-box centre to the origin and scale the largest extent to 2
lights (world space; each of the --light-* flags and --atten applies to the --light before it):
  --light x,y,z,w           add a light; w = 0 directional (from x,y,z), w = 1 positional (at x,y,z)
  --light-color r,g,b       its diffuse and specular colour (default 1,1,1)
  --light-specular r,g,b    its specular colour, where it differs
  --light-ambient r,g,b     its ambient colour (default 0,0,0)
  --atten kc,kl,kq          attenuation 1 / (kc + kl d + kq d^2) (default 1,0,0)
  --spot dx,dy,dz,cutoff,exponent   make it a spot light (cutoff in degrees, <= 90)
  --ambient r,g,b           global ambient light (default 0.2,0.2,0.2)
  --two-sided               light back faces too, with the normal flipped
material (replaces the file's own materials):
  --mat-ambient r,g,b --mat-diffuse r,g,b --mat-specular r,g,b --mat-emission r,g,b --shininess S
  --mat-opacity A           alpha in [0, 1] (OpenGL's diffuse alpha; times the texture's alpha);
                            below 1 the material blends unless --alpha-mode says otherwise
  --alpha-mode opaque|mask|blend   glTF's alphaMode: ignore alpha; keep fragments with alpha >=
                            --alpha-cutoff (the alpha test), drawn opaque; or blend them over what
                            is behind, C = a Cs + (1 - a) Cd (glBlendFunc(GL_SRC_ALPHA,
                            GL_ONE_MINUS_SRC_ALPHA)), depth tested, not written
  --alpha-cutoff C          mask's cutoff (default 0.5)
textures (a mesh's own map_Kd textures load by themselves; these flags override):
  --texture FILE|checker|grid|uvtest   texture every material with an image or a pattern
                            (a mesh without texture coordinates needs --uv as well)
  --uv sphere|cylinder|mesh|sphere-course  generate texture coordinates (about each mesh's box
                            centre, +y axis; sphere-course: the textbook's theta = atan2(z, x))
                            or keep the mesh's own (default)
  --wrap repeat|clamp|mirror|border    both axes; --wrap-s, --wrap-t for one
  --border r,g,b,a          the border colour of --wrap border (default 0,0,0,0)
  --filter nearest|linear|mipmap       mipmap = trilinear minification, linear magnification (default)
  --mag-filter nearest|linear
  --min-filter nearest|linear|nearest_mipmap_nearest|linear_mipmap_nearest|
               nearest_mipmap_linear|linear_mipmap_linear
  --anisotropy N            anisotropic filtering with up to N probes (default 1: off)
  --tex-env modulate|replace|decal|blend|add   how the texel meets the lit colour (default modulate)
  --srgb-texture            decode image files as sRGB (default: linear, as fixed-function GL,
                            except glTF base colour textures, which glTF defines as sRGB)
  --linear-texture          decode every image file as linear values, glTF's included
drawing:
  --renderer raster|raycast    the pipeline (default) or the ray caster
  --shade flat|gouraud|phong   (default gouraud; the ray caster always shades per pixel)
  --cull back|front|none       (default back; counter-clockwise faces are front faces)
  --wire                    draw the triangle edges only
  --background r,g,b        (default 0,0,0)
  --fog linear|exp|exp2|off  OpenGL's fog (glFog) on the visible surfaces, by eye-plane depth
                            |z_eye| as Mesa: linear (end - z) / (end - start), exp e^(-density z),
                            exp2 e^(-(density z)^2); off by default
  --fog-color r,g,b         the fog colour (default 0,0,0)
  --fog-start S --fog-end E linear fog's range (default 0, 1)
  --fog-density D           exp and exp2 fog's density (default 1)
  --transparency sorted|unsorted|oit   raster: how blended surfaces are drawn, after the opaque
                            ones: sorted back to front object by object (default), in scene order,
                            or weighted blended order-independent transparency (McGuire-Bavoil);
                            the ray caster passes them with transmission rays (the sorted answer)
  --samples N               raster: multisampling, 1 (off), 2, 4 (rotated grid) or 8;
                            raycast: N stratified samples per pixel
  --shadows                 shadows: raycast: a shadow ray towards each light; raster: a shadow
                            map per light (orthographic for directional lights, perspective for
                            spots, a cube of six for point lights)
  --shadow-filter none|pcf N  raster: one depth comparison per pixel (default), or percentage-closer
                            filtering of N x N comparisons (N in 1..15): soft-edged shadows
  --shadow-resolution N     raster: texels per side of each shadow map (default 1024, at most 4096)
  --shadow-bias B           raster: constant depth bias, world units (default 0.002)
  --shadow-slope-bias S     raster: bias per unit of the occluder's depth slope per texel (default
                            1.5); zero biases show shadow acne, large ones peter-panning
  --bounces N               raycast: mirror reflection and refraction up to N bounces
  --threads N               worker threads (default: all cores)
output:
  -o, --output FILE         .png or .ppm (default prism.png)
  --depth-out FILE          .pfm: window depth in [0, 1] (1 where nothing is drawn), rows bottom to
                            top. .png: viewable: each pixel's depth linearised back to eye space
                            (z_e = 2 f n / ((f + n) - z_ndc (f - n)); orthographic n + z_w (f - n))
                            and stretched over the nearest..farthest drawn pixel: nearest white,
                            farthest dark grey (40), black where nothing is drawn
  --distance-out FILE       .pfm: distance from the eye to the visible point (+inf where nothing is
                            drawn); .png: stretched over the visible range as --depth-out's .png
  --overdraw-out FILE.png   how many fragments each pixel received (primitives covering its centre,
                            no depth test) as a heat map: black 0, dark blue 1, through cyan, green,
                            yellow and red to white at the largest count (raster)
  --wire-over               lay the visible triangle edges over the shaded image, in yellow (raster)
  --clip-out FILE.png       the clip-space picture: every triangle's edges in NDC x, y over [-2, 2]^2,
                            the view volume's square outlined, front faces green, back faces red
  --clipped-out FILE.png    the same after clipping against the view volume (raster)
  --normal-out FILE         the visible point's shading normal (world space, unit; flipped towards the
                            viewer on back faces with --two-sided): .pfm 3 floats (0,0,0 where nothing
                            is drawn) or .png 0.5 + 0.5 n (black where nothing is drawn)
  --uv-out FILE             its texture coordinates, perspective-correct: .pfm (u, v, 0) (NaN where
                            there are none) or .png (fract u, fract v, 0) (black where none)
  --id-out FILE             which primitive is visible: .pfm one float per pixel, the global triangle
                            index (meshes in scene order, then one id per sphere, then per plane; -1
                            nothing, -2 a line; ids of 2^24 and more are refused) or .png a false
                            colour per id (black nothing, white lines)
  --gamma                   encode the image with the sRGB curve (prism's colours, as OpenGL's, are linear)
  --png-level N             PNG compression, 0 (stored, largest) to 12 (smallest, slowest); default 2,
                            the fastest (docs/PERFORMANCE.md, "PNG encoding"); the pixels are the same
  --orbit N                 a turntable: N frames around the target, written to OUT_0000.png ...
                            (and the --depth-out, ... --id-out files numbered likewise); a scene
                            file's "cameras" list is rendered the same way, one frame per camera
  --frames N --stats        render N times after one warm-up and print the frame times
  --stats                   print triangles and pixels, then where the process's time went:
                            load_ms (parse) prepare_ms render_ms encode_ms write_ms outputs_ms,
                            and simd= the SIMD path that ran (scalar, avx2, avx512; PRISM_SIMD=
                            scalar|0|avx2|avx512|auto chooses one, a path the CPU lacks is an error)
  -q, --quiet               print nothing but errors (warnings included)
distributed (under mpirun; docs/DISTRIBUTED.md):
  --distribute sort-last|tiles|frames   share the render between the MPI job's processes:
                            sort-last: each holds a part of the geometry, the images composited
                            by depth (the rasterizer, or the ray caster without --shadows and
                            --bounces; --max-triangles then limits each part);
                            tiles: the image in tiles; frames: the frames of --orbit N or of
                            the scene file's "cameras" list. Rank 0
                            writes the image (frames: each frame's renderer). The same bytes as
                            one process.
limits (a file over a limit is an error, not an out-of-memory; docs/RELIABILITY.md):
  --max-pixels N            width x height x samples at most N (default 67108864 = 8192^2)
  --max-triangles N         triangles in the scene at most N (default 20000000)
  --max-depth N             groups and includes nest at most N levels, and --bounces is at
                            most N (default 64, at most 1000)
  --max-texture-size N      texture images at most N texels wide and high, checked from the
                            file's header before decoding (default 8192, at most 65536)
  --max-texture-bytes N     texture memory at most N bytes (decoded images with their mipmaps,
                            counted from each image's header before decoding; default 268435456)
  --allow-outside-paths     let files name files outside their own folder (absolute paths,
                            ".." escapes: a scene's meshes and textures, an OBJ's mtllib and
                            map_Kd, a glTF's buffers and images); refused by default

examples:
  prism render -o demo.png
  prism render /usr/share/assimp/models/PLY/Wuson.ply --fit --eye 4,1,0 -o wuson.png
  prism render bunny.ply --fit --light 1,1,1,0 --light-color 1,0.9,0.8 --shade phong \
      --mat-specular 0.5,0.5,0.5 --shininess 40 -o bunny.png
  prism render bunny.ply --fit --texture uvtest --uv sphere --filter mipmap -o bunny-uv.png
  prism render scene.json --normal-out normals.png --id-out ids.png --uv-out uv.pfm
  prism render bunny.ply --fit --orbit 8 -o turn.png --normal-out turn-n.pfm
)HELP";

Vec3 rgb(ArgReader& r) {
    const Vec3 c = r.vec3Value();
    if (c.x < 0 || c.y < 0 || c.z < 0) throw UsageError(r.current() + ": colour components must be >= 0");
    return c;
}

struct Options {
    SceneRequest request;  ///< what to render (the input, the flags that change the scene)
    OutputFiles outputs;   ///< what to write
    bool wireOver = false;  ///< lay the visible triangle edges over the image (prism/raster/views.h)
    int frames = 0;
    int orbit = 0;
    bool stats = false;
    bool quiet = false;
    bool help = false;
    std::optional<distributed::Mode> distribute;  ///< --distribute MODE (under mpirun)
};

/// A positive count up to 2^48, for the --max-* flags.
std::size_t countValue(ArgReader& r) {
    const std::string flag = r.current(), v = r.value();
    std::size_t used = 0;
    unsigned long long n = 0;
    try {
        n = std::stoull(v, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != v.size() || v.empty() || v[0] == '-' || n == 0 || n > (1ull << 48))
        throw UsageError(flag + ": expected a positive whole number, got '" + v + "'");
    return std::size_t(n);
}

Light& lastLight(SceneRequest& q, const std::string& flag) {
    if (q.lights.empty()) throw UsageError(flag + " applies to the --light before it; give a --light first");
    return q.lights.back();
}
Material& material(SceneRequest& q) {
    if (!q.material) q.material = Material{};
    return *q.material;
}

/// The value of the current flag looked up by `fromName`, or a usage error listing `names`.
template <typename F>
auto named(ArgReader& r, F fromName, const char* names) {
    const std::string flag = r.current(), v = r.value();
    const auto e = fromName(v);
    if (!e) throw UsageError(flag + ": '" + v + "' is not one of " + names);
    return *e;
}

/// The command line as a request. `--help` stops the reading (Options::help).
Options parse(const std::vector<std::string>& args) {
    Options o;
    SceneRequest& q = o.request;
    bool alphaModeGiven = false;  // --mat-opacity below 1 blends unless --alpha-mode is given
    TextureRequest& t = q.textures;
    OutputFiles& out = o.outputs;
    bool haveInput = false;
    ArgReader r(args);
    while (r.next()) {
        const std::string f = r.current();
        if (!r.isFlag()) {
            if (haveInput) throw UsageError("more than one input file: '" + q.input + "' and '" + f + "'");
            if (f.empty()) throw Error("the input file name is empty");
            q.input = f;
            haveInput = true;
        } else if (f == "--help" || f == "-h") {
            o.help = true;
            return o;
        } else if (f == "-o" || f == "--output") out.color = r.value();
        else if (f == "--width") q.width = r.intValue(1, 16384);
        else if (f == "--height") q.height = r.intValue(1, 16384);
        else if (f == "--eye") q.eye = r.vec3Value();
        else if (f == "--target") q.target = r.vec3Value();
        else if (f == "--gaze") {
            q.gaze = r.vec3Value();
            if (!(length(*q.gaze) > 0)) throw UsageError("--gaze must not be zero");
        }
        else if (f == "--up") q.up = r.vec3Value();
        else if (f == "--fovy") q.fovy = r.floatValue();
        else if (f == "--near") q.nearPlane = r.floatValue();
        else if (f == "--far") q.farPlane = r.floatValue();
        else if (f == "--ortho") {
            q.ortho = r.floatValue();
            if (!(*q.ortho > 0)) throw UsageError("--ortho: HALF_HEIGHT must be > 0");
        } else if (f == "--fit") q.fit = true;
        else if (f == "--light") {
            Light l;
            l.position = r.vec4Value();
            if (l.position.w != 0 && l.position.w != 1)
                throw UsageError("--light: w must be 0 (directional) or 1 (positional)");
            if (l.position.w == 0 && length(l.position.xyz()) == 0)
                throw UsageError("--light: a directional light needs a non-zero direction");
            q.lights.push_back(l);
        } else if (f == "--light-color") {
            Light& l = lastLight(q, f);
            l.diffuse = l.specular = rgb(r);
        } else if (f == "--light-specular") lastLight(q, f).specular = rgb(r);
        else if (f == "--light-ambient") lastLight(q, f).ambient = rgb(r);
        else if (f == "--atten") {
            Light& l = lastLight(q, f);
            const Vec3 a = r.vec3Value();
            if (a.x < 0 || a.y < 0 || a.z < 0 || (a.x == 0 && a.y == 0 && a.z == 0))
                throw UsageError("--atten: kc, kl, kq must be >= 0 and not all 0");
            l.constantAttenuation = a.x;
            l.linearAttenuation = a.y;
            l.quadraticAttenuation = a.z;
        } else if (f == "--spot") {
            Light& l = lastLight(q, f);
            const auto v = r.floatList(5);
            l.spotDirection = {v[0], v[1], v[2]};
            if (length(l.spotDirection) == 0) throw UsageError("--spot: the direction must be non-zero");
            if (!(v[3] >= 0 && v[3] <= 90)) throw UsageError("--spot: the cutoff must be in [0, 90] degrees");
            if (!(v[4] >= 0 && v[4] <= 128)) throw UsageError("--spot: the exponent must be in [0, 128]");
            l.spotCutoff = v[3];
            l.spotExponent = v[4];
        } else if (f == "--ambient") q.ambient = rgb(r);
        else if (f == "--two-sided") q.twoSided = true;
        else if (f == "--mat-ambient") material(q).ambient = rgb(r);
        else if (f == "--mat-diffuse") material(q).diffuse = rgb(r);
        else if (f == "--mat-specular") material(q).specular = rgb(r);
        else if (f == "--mat-emission") material(q).emission = rgb(r);
        else if (f == "--mat-opacity") {
            const float a = r.floatValue();
            if (!(a >= 0 && a <= 1)) throw UsageError("--mat-opacity: must be in [0, 1]");
            material(q).opacity = a;
            if (!alphaModeGiven && a < 1) material(q).alphaMode = AlphaMode::Blend;
        } else if (f == "--alpha-mode") {
            material(q).alphaMode = named(r, alphaModeFromName, alphaModeNames());
            alphaModeGiven = true;
        } else if (f == "--alpha-cutoff") {
            const float c = r.floatValue();
            if (!(c >= 0 && c <= 1)) throw UsageError("--alpha-cutoff: must be in [0, 1]");
            material(q).alphaCutoff = c;
        } else if (f == "--transparency") q.transparency = named(r, transparencyModeFromName, transparencyModeNames());
        else if (f == "--shininess") {
            const float s = r.floatValue();
            if (!(s >= 0 && s <= 128)) throw UsageError("--shininess: must be in [0, 128] (as OpenGL)");
            material(q).shininess = s;
        } else if (f == "--shade") {
            const std::string v = r.value();
            if (v == "flat") q.shade = ShadeMode::Flat;
            else if (v == "gouraud") q.shade = ShadeMode::Gouraud;
            else if (v == "phong") q.shade = ShadeMode::Phong;
            else throw UsageError("--shade: '" + v + "' is not one of flat, gouraud, phong");
        } else if (f == "--cull") {
            const std::string v = r.value();
            if (v == "back") q.cull = CullMode::Back;
            else if (v == "front") q.cull = CullMode::Front;
            else if (v == "none") q.cull = CullMode::None;
            else throw UsageError("--cull: '" + v + "' is not one of back, front, none");
        } else if (f == "--renderer") {
            const std::string v = r.value();
            if (v == "raster") q.renderer = RendererKind::Raster;
            else if (v == "raycast") q.renderer = RendererKind::Raycast;
            else throw UsageError("--renderer: '" + v + "' is not one of raster, raycast");
        } else if (f == "--texture") t.texture = r.value();
        else if (f == "--uv") t.uv = named(r, uvMappingFromName, "sphere, cylinder, mesh, sphere-course");
        else if (f == "--wrap") t.wrapS = t.wrapT = named(r, wrapFromName, wrapNames());
        else if (f == "--wrap-s") t.wrapS = named(r, wrapFromName, wrapNames());
        else if (f == "--wrap-t") t.wrapT = named(r, wrapFromName, wrapNames());
        else if (f == "--border") {
            const Vec4 c = r.vec4Value();
            if (!(c.x >= 0 && c.y >= 0 && c.z >= 0 && c.w >= 0 && c.x <= 1 && c.y <= 1 && c.z <= 1 && c.w <= 1))
                throw UsageError("--border: r, g, b, a must be in [0, 1]");
            t.border = c;
        } else if (f == "--filter") {
            const std::string v = r.value();
            Sampler preset;
            if (!applyFilterPreset(v, preset))
                throw UsageError("--filter: '" + v + "' is not one of " + filterPresetNames());
            t.magFilter = preset.magFilter;
            t.minFilter = preset.minFilter;
        } else if (f == "--mag-filter") {
            t.magFilter = named(r, filterFromName, "nearest, linear");
            if (*t.magFilter != Filter::Nearest && *t.magFilter != Filter::Linear)
                throw UsageError("--mag-filter: magnification is nearest or linear");
        } else if (f == "--min-filter") t.minFilter = named(r, filterFromName, filterNames());
        else if (f == "--anisotropy") t.anisotropy = float(r.intValue(1, 16));
        else if (f == "--tex-env") t.texEnv = named(r, texEnvFromName, texEnvNames());
        else if (f == "--srgb-texture") t.space = ColorSpace::Srgb;
        else if (f == "--linear-texture") t.space = ColorSpace::Linear;
        else if (f == "--shadows") q.shadows = true;
        else if (f == "--shadow-filter") {
            q.shadowFilter = named(r, shadowFilterFromName, "none, pcf N");
            if (*q.shadowFilter == ShadowFilter::Pcf) q.shadowPcfSize = r.intValue(1, kMaxPcfSize);
        } else if (f == "--shadow-resolution") q.shadowResolution = r.intValue(1, kMaxShadowResolution);
        else if (f == "--shadow-bias") q.shadowBias = r.floatValue();
        else if (f == "--shadow-slope-bias") q.shadowSlopeBias = r.floatValue();
        else if (f == "--bounces") q.bounces = r.intValue(0, 16);
        else if (f == "--wire") q.wireframe = true;
        else if (f == "--background") q.background = rgb(r);
        else if (f == "--fog") q.fog = named(r, fogModeFromName, fogModeNames());
        else if (f == "--fog-color") q.fogColor = rgb(r);
        else if (f == "--fog-start") q.fogStart = r.floatValue();
        else if (f == "--fog-end") q.fogEnd = r.floatValue();
        else if (f == "--fog-density") q.fogDensity = r.floatValue();
        else if (f == "--samples") q.samples = r.intValue(1, 64);
        else if (f == "--threads") q.threads = r.intValue(1, 256);
        else if (f == "--depth-out") out.depth = r.value();
        else if (f == "--overdraw-out") out.overdraw = r.value();
        else if (f == "--clip-out") out.clip = r.value();
        else if (f == "--clipped-out") out.clipped = r.value();
        else if (f == "--wire-over") o.wireOver = true;
        else if (f == "--distance-out") out.distance = r.value();
        else if (f == "--normal-out") out.normal = r.value();
        else if (f == "--uv-out") out.uv = r.value();
        else if (f == "--id-out") out.id = r.value();
        else if (f == "--frames") o.frames = r.intValue(1, 100000);
        else if (f == "--orbit") o.orbit = r.intValue(1, 100000);
        else if (f == "--gamma") out.srgb = true;
        else if (f == "--png-level") out.pngLevel = r.intValue(0, kMaxPngLevel);
        else if (f == "--stats") o.stats = true;
        else if (f == "--quiet" || f == "-q") o.quiet = true;
        else if (f == "--distribute") o.distribute = named(r, distributed::modeFromName, "sort-last, tiles, frames");
        else if (f == "--max-pixels") q.maxPixels = countValue(r);
        else if (f == "--max-triangles") q.limits.maxTriangles = countValue(r);
        else if (f == "--max-depth") q.limits.maxDepth = r.intValue(1, kMaxSceneDepth);
        else if (f == "--max-texture-size") q.limits.maxTextureSize = r.intValue(1, kMaxTextureSize);
        else if (f == "--allow-outside-paths") q.limits.allowOutsidePaths = true;
        else if (f == "--max-texture-bytes") q.limits.maxTextureBytes = countValue(r);
        else throw UsageError("unknown option '" + f + "' (see 'prism render --help')");
    }
    if (q.bounces && *q.bounces > q.limits.maxDepth)
        throw UsageError("--bounces " + std::to_string(*q.bounces) + " is over --max-depth " +
                         std::to_string(q.limits.maxDepth));
    return o;
}

/// The triangles drawn: the meshes' and, for the rasterizer, those of the tessellated analytic
/// spheres and planes (the ray caster intersects those exactly).
std::size_t triangleCount(const Scene& s, bool tessellated) {
    std::size_t n = 0;
    for (const auto& m : s.meshes) n += m.mesh->triangleCount();
    if (tessellated)
        for (const auto& m : tessellateAnalytic(s)) n += m.mesh->triangleCount();
    return n;
}

/// PRISM_SIMD (scalar or 0, avx2, avx512, auto; unset: auto) into the settings: scalar turns the
/// SIMD kernels off, the others choose the path (a path the CPU lacks is an error at render time).
void applySimdEnvironment(RenderSettings& settings) {
    const char* value = std::getenv("PRISM_SIMD");
    if (!value) return;
    settings.simdPath = parseSimdPath(value);
    if (settings.simdPath == SimdPath::Scalar) settings.simd = false;
    resolveSimdPath(settings.simdPath);  // a path this CPU lacks: the error now, before any work
}

/// The SIMD path the frame ran: the ray caster's BVH kernels' path, or the rasterizer's (AVX2 or
/// scalar: it has no AVX-512 kernels yet).
const char* simdPathRun(const RenderSettings& settings, bool raster) {
    if (!settings.simd) return simdPathName(SimdPath::Scalar);
    const SimdPath path = resolveSimdPath(settings.simdPath);
    if (raster) return simdPathName(path == SimdPath::Scalar || !simdPathAvailable(SimdPath::Avx2) ? SimdPath::Scalar : SimdPath::Avx2);
    return simdPathName(path);
}

/// The median of frame times (sorted in place).
double median(std::vector<double>& ms) {
    std::sort(ms.begin(), ms.end());
    return ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
}

}  // namespace

/// A progress bar on standard error, only when it is a terminal and only once a render has
/// taken half a second; erased when done.
class ProgressBar {
public:
    ProgressBar(Progress& p, bool enabled) : progress_(p) {
        if (enabled && ::isatty(2)) thread_ = std::thread([this] { loop(); });
    }
    ~ProgressBar() {
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
        }
        wake_.notify_all();
        if (thread_.joinable()) thread_.join();
        if (shown_) std::fputs("\r\033[K", stderr);
    }

private:
    void loop() {
        std::unique_lock lock(mutex_);
        if (wake_.wait_for(lock, std::chrono::milliseconds(500), [&] { return stop_; })) return;
        while (!stop_) {
            const long long total = progress_.total, done = std::min<long long>(progress_.done, total);
            const int width = 30, filled = total > 0 ? int(width * done / total) : 0;
            std::fprintf(stderr, "\rprism: [%s%s] %3d%%", std::string(std::size_t(filled), '#').c_str(),
                         std::string(std::size_t(width - filled), '.').c_str(), total > 0 ? int(100 * done / total) : 0);
            std::fflush(stderr);
            shown_ = true;
            wake_.wait_for(lock, std::chrono::milliseconds(100), [&] { return stop_; });
        }
    }
    Progress& progress_;
    std::thread thread_;
    std::mutex mutex_;
    std::condition_variable wake_;
    bool stop_ = false, shown_ = false;
};

/// `prism render --distribute MODE` under mpirun (cli/distribute.cpp): every process loads the
/// scene through loadScene as below (sort-last: --max-triangles limits each process's share, the
/// processes together may hold that many times their count) and writes through writeOutputs.
static int runRenderDistributed(const Options& o) {
    if (o.wireOver || o.outputs.overdraw || o.outputs.clip || o.outputs.clipped)
        throw UsageError("--distribute: the pipeline pictures (--wire-over, --overdraw-out, --clip-out, "
                         "--clipped-out) are one process's; leave them out");
    DistributedJob job;
    job.mode = *o.distribute;
    Scene cameraOnly;  // what the viewable depth file is drawn from (the camera's near and far)
    RenderSettings settings;
    job.load = [&](SceneFile& file, int rank, int processes) {
        SceneRequest mine = o.request;
        if (job.mode == distributed::Mode::SortLast) {
            // This process loads only its share (the mesh files that can be read by ranges, only
            // their part of the file).
            mine.limits.maxTriangles = o.request.limits.maxTriangles * std::size_t(processes);
            mine.share = SceneRequest::ShareOf{rank, processes};
        }
        file = loadScene(mine);
        checkOutputsAgainstInputs(o.outputs, file.inputFiles, file.cameras.empty() ? o.orbit : int(file.cameras.size()));
        if (!o.quiet && rank == 0) {
            for (const std::string& line : file.warnings) std::fprintf(stderr, "prism: %s\n", line.c_str());
            const std::string w = warningSummary(file.scene, file.warnings);
            if (!w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
        }
        requestOutputs(o.outputs, file.scene, file.settings);
        applySimdEnvironment(file.settings);
        cameraOnly.camera = file.scene.camera;
        settings = file.settings;
    };
    job.write = [&](const Framebuffer& fb, int frame, const Camera& camera) {
        cameraOnly.camera = camera;
        writeOutputs(fb, o.outputs, {&cameraOnly, &settings, nullptr}, frame);
        if (!o.quiet && !o.stats)
            std::fprintf(stderr, "prism: wrote %s (%d x %d)\n", outputPaths(o.outputs, frame).front().c_str(), fb.width, fb.height);
    };
    job.orbitCamera = [n = o.orbit](const Camera& start, int i) {
        // Frame i of --orbit: the eye circles the target about the up axis, as runRender does.
        Camera c = start;
        const Mat4 turn = rotate(360.0f * float(i) / float(n), normalize(start.up));
        c.eye = start.target + transformVector(turn, start.eye - start.target);
        return c;
    };
    job.orbit = o.orbit;
    job.maxTriangles = o.request.limits.maxTriangles;
    job.stats = o.stats;
    return runDistributed(job);
}

int runRender(const std::vector<std::string>& args) {
    const Options o = parse(args);
    if (o.help) {
        std::fputs(kRenderHelp, stdout);
        return 0;
    }
    checkOutputFiles(o.outputs, o.request.input);
    if (o.distribute) return runRenderDistributed(o);
    LoadTimes loadTimes;
    OutputTimes outputTimes;
    SceneFile file = loadScene(o.request, &loadTimes);
    checkOutputsAgainstInputs(o.outputs, file.inputFiles, file.cameras.empty() ? o.orbit : int(file.cameras.size()));
    if (!o.quiet) {
        // The importers' and texture loader's warnings, each on its line (as prism info prints
        // them), then the count of everything.
        for (const std::string& line : file.warnings) std::fprintf(stderr, "prism: %s\n", line.c_str());
        const std::string w = warningSummary(file.scene, file.warnings);
        if (!w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
    }
    Scene& scene = file.scene;
    RenderSettings settings = file.settings;
    requestOutputs(o.outputs, scene, settings);
    applySimdEnvironment(settings);
    Renderer renderer({.threads = settings.threads});
    Progress progress;
    settings.progress = &progress;
    ProgressBar bar(progress, !o.quiet);

    if (file.renderer == RendererKind::Raycast && (o.wireOver || o.outputs.overdraw || o.outputs.clip || o.outputs.clipped))
        throw UsageError(std::string(o.wireOver ? "--wire-over" : o.outputs.overdraw ? "--overdraw-out" : o.outputs.clip ? "--clip-out" : "--clipped-out") +
                         " shows the rasterizer's pipeline; it does not apply to --renderer raycast");

    // One Image for every frame: its buffers and the Renderer's storage (and the ray caster's
    // BVH) are reused from frame to frame.
    Image image;
    auto renderOnce = [&] {
        if (o.wireOver) image = Image(renderRasterWireOver(scene, settings, renderer.pool()));
        else renderer.render(scene, settings, file.renderer, image);
    };
    auto write = [&](int frame) {
        writeOutputs(image.framebuffer(), o.outputs, {&scene, &settings, &renderer.pool(), &outputTimes}, frame);
        if (!o.quiet && !o.stats)
            std::fprintf(stderr, "%sprism: wrote %s (%d x %d)\n", ::isatty(2) ? "\r\033[K" : "",
                         outputPaths(o.outputs, frame).front().c_str(), image.width(), image.height());
    };

    // Numbered frames (a camera list, an orbit): frame i's files are all written or none, and a
    // failure says which frames are on disk and which are not.
    auto writeFrame = [&](int i, int count) {
        try {
            write(i);
        } catch (const Error& e) {
            const std::vector<std::string> first = outputPaths(o.outputs, 0);
            std::string done = i == 0 ? "no frame was written"
                                      : (i == 1 ? "frame 0 was written (" + first.front() + ")"
                                                : "frames 0-" + std::to_string(i - 1) + " were written (" + first.front() + " to " +
                                                      outputPaths(o.outputs, i - 1).front() + ")");
            const std::string notDone = i == count - 1 ? "frame " + std::to_string(i) + " was not"
                                                       : "frames " + std::to_string(i) + "-" + std::to_string(count - 1) + " were not";
            throw Error(std::string(e.what()) + "; of " + std::to_string(count) + " frames, " + done + ", " + notDone);
        }
    };
    if (!file.cameras.empty()) {
        // The scene file's camera list: one frame per camera, numbered as an orbit's.
        if (o.orbit > 0)
            throw UsageError("--orbit: " + o.request.input + " has a \"cameras\" list, which gives the frames; leave out --orbit");
        for (std::size_t i = 0; i < file.cameras.size(); ++i) {
            scene.camera = file.cameras[i];
            renderOnce();
            writeFrame(int(i), int(file.cameras.size()));
        }
        return 0;
    }
    if (o.orbit > 0) {
        // A turntable: the eye circles the target about the up axis, one frame per step.
        const Camera start = scene.camera;
        const Vec3 axis = normalize(start.up);
        for (int i = 0; i < o.orbit; ++i) {
            const Mat4 turn = rotate(360.0f * float(i) / float(o.orbit), axis);
            scene.camera.eye = start.target + transformVector(turn, start.eye - start.target);
            renderOnce();
            writeFrame(i, o.orbit);
        }
        return 0;
    }

    const auto renderStart = std::chrono::steady_clock::now();
    renderOnce();
    const double renderMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - renderStart).count();
    const bool raster = file.renderer == RendererKind::Raster;
    if (o.frames > 0) {
        std::vector<double> ms;
        for (int i = 0; i < o.frames; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            renderOnce();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        const double mid = median(ms);
        if (o.stats)
            std::printf("triangles=%zu pixels=%lld frame_ms_median=%.3f frame_ms_min=%.3f\n", triangleCount(scene, raster),
                        static_cast<long long>(settings.width) * settings.height, mid, ms.front());
    } else if (o.stats) {
        std::printf("triangles=%zu pixels=%lld\n", triangleCount(scene, raster),
                    static_cast<long long>(settings.width) * settings.height);
    }
    // The one frame is rendered: the Renderer's storage for a next frame goes before the
    // encoder's buffers come (the process's peak memory: 37.7 -> 33.5 MiB for a 96k-triangle OBJ
    // at 1080p).
    renderer.releaseFrameStorage();
#if defined(__GLIBC__)
    ::malloc_trim(0);  // and its pages go back to the system (glibc keeps freed heap pages)
#endif
    write(-1);
    if (o.stats)  // the one frame written: where the process's time went
        std::printf("load_ms=%.3f prepare_ms=%.3f render_ms=%.3f encode_ms=%.3f write_ms=%.3f outputs_ms=%.3f simd=%s\n",
                    loadTimes.readMs, loadTimes.prepareMs, renderMs, outputTimes.encodeMs, outputTimes.writeMs,
                    outputTimes.otherOutputsMs, simdPathRun(settings, raster));
    return 0;
}

const char* kBenchHelp = R"HELP(usage: prism bench [INPUT] [--frames N] [render options]

Times both renderers on INPUT (a scene or mesh file; the built-in demo when none): one warm-up
frame, then N frames (default 10) each, and prints one line per renderer:
  renderer=raster triangles=... pixels=... threads=... frame_ms_median=... frame_ms_min=...
The ray caster's BVH build is timed separately (build_ms). Any `prism render` option applies
(--width, --height, --threads, --shade, --samples...). For the side-by-side comparison with
Mesa's llvmpipe and Embree, run `make bench`.

examples:
  prism bench
  prism bench /usr/share/assimp/models/PLY/Wuson.ply --width 1920 --height 1080 --threads 2
)HELP";

int runBench(const std::vector<std::string>& args) {
    std::vector<std::string> rest;
    int frames = 10;
    for (std::size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "--help" || args[i] == "-h") {
            std::fputs(kBenchHelp, stdout);
            return 0;
        }
        if (args[i] == "--frames") {
            const std::vector<std::string> pair{args[i], i + 1 < args.size() ? args[i + 1] : std::string()};
            ArgReader r(pair);
            r.next();
            frames = r.intValue(1, 100000);
            ++i;
            continue;
        }
        rest.push_back(args[i]);
    }
    const Options o = parse(rest);
    if (o.help) {
        std::fputs(kRenderHelp, stdout);
        return 0;
    }
    const SceneFile file = loadScene(o.request);
    const Scene& scene = file.scene;
    const RenderSettings& settings = file.settings;
    Renderer renderer({.threads = settings.threads});
    ThreadPool& pool = renderer.pool();
    Image image;
    auto timeFrames = [&](const std::function<void()>& render) {
        render();  // warm-up
        std::vector<double> ms;
        for (int i = 0; i < frames; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            render();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        const double mid = median(ms);
        return std::pair(mid, ms.front());
    };
    const long long pixels = static_cast<long long>(settings.width) * settings.height;
    const auto [rm, rmin] = timeFrames([&] { renderer.render(scene, settings, RendererKind::Raster, image); });
    std::printf("renderer=raster triangles=%zu pixels=%lld threads=%d frame_ms_median=%.3f frame_ms_min=%.3f\n",
                triangleCount(scene, true), pixels, pool.size(), rm, rmin);
    const auto t0 = std::chrono::steady_clock::now();
    const SceneAccel accel(scene, pool, bvhOptionsFor(settings));
    const double buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Framebuffer fb;
    const auto [cm, cmin] = timeFrames([&] { renderRaycastInto(accel, settings, pool, fb); });
    std::printf("renderer=raycast triangles=%zu pixels=%lld threads=%d build_ms=%.3f frame_ms_median=%.3f "
                "frame_ms_min=%.3f mrays_per_s=%.2f\n",
                triangleCount(scene, false), pixels, pool.size(), buildMs, cm, cmin,
                double(pixels) * std::max(1, settings.samples) / (cm * 1e3));
    return 0;
}

PreparedScene prepareRenderScene(const std::vector<std::string>& args) {
    const Options o = parse(args);
    if (o.help) throw UsageError("--help is not a render option here (see 'prism render --help')");
    PreparedScene p{loadScene(o.request)};
    applySimdEnvironment(p.file.settings);
    return p;
}

const char* renderHelp() { return kRenderHelp; }
const char* benchHelp() { return kBenchHelp; }

}  // namespace prism::cli
