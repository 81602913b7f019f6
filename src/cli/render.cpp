// prism render: a mesh file, a scene file or the built-in demo, to an image.
#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "cli/commands.h"
#include "prism/geometry/mesh_stats.h"
#include "prism/geometry/normals.h"
#include "prism/image/image_io.h"
#include "prism/image/viewable.h"
#include "prism/raster/renderer.h"
#include "prism/raster/views.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/demo.h"
#include "prism/scene/import.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/scene_file.h"
#include "prism/scene/tessellate.h"
#include "prism/scene/texturing.h"
#include "prism/util/error.h"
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
  --srgb-texture            decode image files as sRGB (default: linear, as fixed-function GL)
drawing:
  --renderer raster|raycast    the pipeline (default) or the ray caster
  --shade flat|gouraud|phong   (default gouraud; the ray caster always shades per pixel)
  --cull back|front|none       (default back; counter-clockwise faces are front faces)
  --wire                    draw the triangle edges only
  --background r,g,b        (default 0,0,0)
  --samples N               raster: multisampling, 1 (off), 2, 4 (rotated grid) or 8;
                            raycast: N stratified samples per pixel
  --shadows                 raycast: a shadow ray towards each light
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
  --orbit N                 a turntable: N frames around the target, written to OUT_0000.png ...
                            (and the --depth-out, ... --id-out files numbered likewise)
  --frames N --stats        render N times after one warm-up and print the frame times
  -q, --quiet               print nothing but errors (warnings included)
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
    std::optional<std::string> input;
    std::string output = "prism.png";
    std::optional<std::string> depthOut, distanceOut;
    /// The pipeline's pictures (prism/raster/views.h): fragments per pixel, the clip-space
    /// picture before and after clipping; --wire-over lays the wireframe over the image.
    std::optional<std::string> overdrawOut, clipOut, clippedOut;
    bool wireOver = false;
    std::optional<std::string> normalOut, uvOut, idOut;  ///< the AOV files (.pfm or .png)
    std::optional<Vec3> eye, target, up;
    std::optional<Vec3> gaze;  ///< --gaze: the viewing direction, target = eye + gaze
    std::optional<float> fovy, nearPlane, farPlane, ortho;
    bool fit = false;
    std::vector<Light> lights;
    std::optional<Vec3> ambient;
    bool twoSided = false;
    std::optional<Material> material;
    std::optional<Vec3> background;
    RenderSettings settings;
    std::optional<RendererKind> renderer;
    // Textures (all optional: only what was given overrides).
    std::optional<std::string> texture;
    std::optional<UvMapping> uv;
    std::optional<Wrap> wrapS, wrapT;
    std::optional<Vec4> border;
    std::optional<Filter> magFilter, minFilter;
    std::optional<float> anisotropy;
    std::optional<TexEnv> texEnv;
    bool srgbTexture = false;
    int frames = 0;
    int orbit = 0;
    bool gamma = false;
    bool stats = false;
    bool quiet = false;
    std::set<std::string> given;  ///< the flags on the command line
    // Limits (docs/RELIABILITY.md).
    std::size_t maxPixels = std::size_t(1) << 26;
    SceneLimits limits;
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

Light& lastLight(Options& o, const std::string& flag) {
    if (o.lights.empty()) throw UsageError(flag + " applies to the --light before it; give a --light first");
    return o.lights.back();
}
Material& material(Options& o) {
    if (!o.material) o.material = Material{};
    return *o.material;
}

/// The value of the current flag looked up by `fromName`, or a usage error listing `names`.
template <typename F>
auto named(ArgReader& r, F fromName, const char* names) {
    const std::string flag = r.current(), v = r.value();
    const auto e = fromName(v);
    if (!e) throw UsageError(flag + ": '" + v + "' is not one of " + names);
    return *e;
}

/// The texture flags: generated coordinates, the --texture map on every material (else the
/// meshes' own map_Kd textures), then the sampler and environment flags on every texture.
void applyTextureFlags(const Options& o, Scene& scene, std::vector<std::string>& warnings, TextureBudget& budget) {
    if (o.uv) applyUvMapping(scene, *o.uv);
    const ColorSpace space = o.srgbTexture ? ColorSpace::Srgb : ColorSpace::Linear;
    if (o.texture) {
        TextureSource src;
        if (isProceduralTextureName(*o.texture)) src.procedural = *o.texture;
        else src.file = *o.texture;
        src.space = space;
        src.maxSize = o.limits.maxTextureSize;
        src.budget = &budget;
        TextureMap map;
        map.texture = std::make_shared<const Texture>(makeTexture(src));
        textureEveryMaterial(scene, map);
    } else {
        loadMeshTextures(scene, Sampler{}, TexEnv::Modulate, space, &warnings, o.limits.maxTextureSize, &budget);
    }
    for (TextureMap& map : scene.textures) {
        Sampler& s = map.sampler;
        if (o.wrapS) s.wrapS = *o.wrapS;
        if (o.wrapT) s.wrapT = *o.wrapT;
        if (o.border) s.borderColor = *o.border;
        if (o.magFilter) s.magFilter = *o.magFilter;
        if (o.minFilter) s.minFilter = *o.minFilter;
        if (o.anisotropy) s.maxAnisotropy = *o.anisotropy;
        if (o.texEnv) map.env = *o.texEnv;
    }
}

Options parse(const std::vector<std::string>& args) {
    Options o;
    ArgReader r(args);
    while (r.next()) {
        const std::string f = r.current();
        if (r.isFlag()) o.given.insert(f);
        if (!r.isFlag()) {
            if (o.input) throw UsageError("more than one input file: '" + *o.input + "' and '" + f + "'");
            o.input = f;
        } else if (f == "--help" || f == "-h") {
            std::fputs(kRenderHelp, stdout);
            std::exit(0);
        } else if (f == "-o" || f == "--output") o.output = r.value();
        else if (f == "--width") o.settings.width = r.intValue(1, 16384);
        else if (f == "--height") o.settings.height = r.intValue(1, 16384);
        else if (f == "--eye") o.eye = r.vec3Value();
        else if (f == "--target") o.target = r.vec3Value();
        else if (f == "--gaze") {
            o.gaze = r.vec3Value();
            if (!(length(*o.gaze) > 0)) throw UsageError("--gaze must not be zero");
        }
        else if (f == "--up") o.up = r.vec3Value();
        else if (f == "--fovy") o.fovy = r.floatValue();
        else if (f == "--near") o.nearPlane = r.floatValue();
        else if (f == "--far") o.farPlane = r.floatValue();
        else if (f == "--ortho") {
            o.ortho = r.floatValue();
            if (!(*o.ortho > 0)) throw UsageError("--ortho: HALF_HEIGHT must be > 0");
        } else if (f == "--fit") o.fit = true;
        else if (f == "--light") {
            Light l;
            l.position = r.vec4Value();
            if (l.position.w != 0 && l.position.w != 1)
                throw UsageError("--light: w must be 0 (directional) or 1 (positional)");
            if (l.position.w == 0 && length(l.position.xyz()) == 0)
                throw UsageError("--light: a directional light needs a non-zero direction");
            o.lights.push_back(l);
        } else if (f == "--light-color") {
            Light& l = lastLight(o, f);
            l.diffuse = l.specular = rgb(r);
        } else if (f == "--light-specular") lastLight(o, f).specular = rgb(r);
        else if (f == "--light-ambient") lastLight(o, f).ambient = rgb(r);
        else if (f == "--atten") {
            Light& l = lastLight(o, f);
            const Vec3 a = r.vec3Value();
            if (a.x < 0 || a.y < 0 || a.z < 0 || (a.x == 0 && a.y == 0 && a.z == 0))
                throw UsageError("--atten: kc, kl, kq must be >= 0 and not all 0");
            l.constantAttenuation = a.x;
            l.linearAttenuation = a.y;
            l.quadraticAttenuation = a.z;
        } else if (f == "--spot") {
            Light& l = lastLight(o, f);
            const auto v = r.floatList(5);
            l.spotDirection = {v[0], v[1], v[2]};
            if (length(l.spotDirection) == 0) throw UsageError("--spot: the direction must be non-zero");
            if (!(v[3] >= 0 && v[3] <= 90)) throw UsageError("--spot: the cutoff must be in [0, 90] degrees");
            if (!(v[4] >= 0 && v[4] <= 128)) throw UsageError("--spot: the exponent must be in [0, 128]");
            l.spotCutoff = v[3];
            l.spotExponent = v[4];
        } else if (f == "--ambient") o.ambient = rgb(r);
        else if (f == "--two-sided") o.twoSided = true;
        else if (f == "--mat-ambient") material(o).ambient = rgb(r);
        else if (f == "--mat-diffuse") material(o).diffuse = rgb(r);
        else if (f == "--mat-specular") material(o).specular = rgb(r);
        else if (f == "--mat-emission") material(o).emission = rgb(r);
        else if (f == "--shininess") {
            const float s = r.floatValue();
            if (!(s >= 0 && s <= 128)) throw UsageError("--shininess: must be in [0, 128] (as OpenGL)");
            material(o).shininess = s;
        } else if (f == "--shade") {
            const std::string v = r.value();
            if (v == "flat") o.settings.shade = ShadeMode::Flat;
            else if (v == "gouraud") o.settings.shade = ShadeMode::Gouraud;
            else if (v == "phong") o.settings.shade = ShadeMode::Phong;
            else throw UsageError("--shade: '" + v + "' is not one of flat, gouraud, phong");
        } else if (f == "--cull") {
            const std::string v = r.value();
            if (v == "back") o.settings.cull = CullMode::Back;
            else if (v == "front") o.settings.cull = CullMode::Front;
            else if (v == "none") o.settings.cull = CullMode::None;
            else throw UsageError("--cull: '" + v + "' is not one of back, front, none");
        } else if (f == "--renderer") {
            const std::string v = r.value();
            if (v == "raster") o.renderer = RendererKind::Raster;
            else if (v == "raycast") o.renderer = RendererKind::Raycast;
            else throw UsageError("--renderer: '" + v + "' is not one of raster, raycast");
        } else if (f == "--texture") o.texture = r.value();
        else if (f == "--uv") o.uv = named(r, uvMappingFromName, "sphere, cylinder, mesh, sphere-course");
        else if (f == "--wrap") o.wrapS = o.wrapT = named(r, wrapFromName, wrapNames());
        else if (f == "--wrap-s") o.wrapS = named(r, wrapFromName, wrapNames());
        else if (f == "--wrap-t") o.wrapT = named(r, wrapFromName, wrapNames());
        else if (f == "--border") {
            const Vec4 c = r.vec4Value();
            if (!(c.x >= 0 && c.y >= 0 && c.z >= 0 && c.w >= 0 && c.x <= 1 && c.y <= 1 && c.z <= 1 && c.w <= 1))
                throw UsageError("--border: r, g, b, a must be in [0, 1]");
            o.border = c;
        } else if (f == "--filter") {
            const std::string v = r.value();
            Sampler preset;
            if (!applyFilterPreset(v, preset))
                throw UsageError("--filter: '" + v + "' is not one of " + filterPresetNames());
            o.magFilter = preset.magFilter;
            o.minFilter = preset.minFilter;
        } else if (f == "--mag-filter") {
            o.magFilter = named(r, filterFromName, "nearest, linear");
            if (*o.magFilter != Filter::Nearest && *o.magFilter != Filter::Linear)
                throw UsageError("--mag-filter: magnification is nearest or linear");
        } else if (f == "--min-filter") o.minFilter = named(r, filterFromName, filterNames());
        else if (f == "--anisotropy") o.anisotropy = float(r.intValue(1, 16));
        else if (f == "--tex-env") o.texEnv = named(r, texEnvFromName, texEnvNames());
        else if (f == "--srgb-texture") o.srgbTexture = true;
        else if (f == "--shadows") o.settings.shadows = true;
        else if (f == "--bounces") o.settings.bounces = r.intValue(0, 16);
        else if (f == "--wire") o.settings.wireframe = true;
        else if (f == "--background") o.background = rgb(r);
        else if (f == "--samples") o.settings.samples = r.intValue(1, 64);
        else if (f == "--threads") o.settings.threads = r.intValue(1, 256);
        else if (f == "--depth-out") o.depthOut = r.value();
        else if (f == "--distance-out") o.distanceOut = r.value();
        else if (f == "--overdraw-out") o.overdrawOut = r.value();
        else if (f == "--clip-out") o.clipOut = r.value();
        else if (f == "--clipped-out") o.clippedOut = r.value();
        else if (f == "--wire-over") o.wireOver = true;
        else if (f == "--normal-out") o.normalOut = r.value();
        else if (f == "--uv-out") o.uvOut = r.value();
        else if (f == "--id-out") o.idOut = r.value();
        else if (f == "--frames") o.frames = r.intValue(1, 100000);
        else if (f == "--orbit") o.orbit = r.intValue(1, 100000);
        else if (f == "--gamma") o.gamma = true;
        else if (f == "--stats") o.stats = true;
        else if (f == "--quiet" || f == "-q") o.quiet = true;
        else if (f == "--max-pixels") o.maxPixels = countValue(r);
        else if (f == "--max-triangles") o.limits.maxTriangles = countValue(r);
        else if (f == "--max-depth") o.limits.maxDepth = r.intValue(1, kMaxSceneDepth);
        else if (f == "--max-texture-size") o.limits.maxTextureSize = r.intValue(1, kMaxTextureSize);
        else if (f == "--allow-outside-paths") o.limits.allowOutsidePaths = true;
        else if (f == "--max-texture-bytes") o.limits.maxTextureBytes = countValue(r);
        else throw UsageError("unknown option '" + f + "' (see 'prism render --help')");
    }
    if (o.settings.bounces > o.limits.maxDepth)
        throw UsageError("--bounces " + std::to_string(o.settings.bounces) + " is over --max-depth " +
                         std::to_string(o.limits.maxDepth));
    return o;
}

/// Frames the bounding box: the eye on +z of the box centre, far enough back that the box's
/// bounding sphere fits the vertical field of view.
void frameBox(Camera& cam, const Aabb& box, const Options& o) {
    const Vec3 c = box.empty() ? Vec3(0, 0, 0) : box.center();
    // The diagonal's length in double: at coordinates near 1e30 its square overflows a float.
    const Vec3 dg = box.empty() ? Vec3(0, 0, 0) : box.diagonal();
    const double diag = std::sqrt(double(dg.x) * dg.x + double(dg.y) * dg.y + double(dg.z) * dg.z);
    const float radius = box.empty() ? 1.0f : std::max(float(0.5 * diag), 1e-6f);
    const float fovy = o.fovy.value_or(cam.fovy);
    const float dist = radius / std::sin(radians(fovy) * 0.5f) * 1.05f;
    cam.target = o.target.value_or(c);
    cam.eye = o.eye.value_or(c + Vec3(0, 0, dist));
    const float reach = distance(cam.eye, c) + radius;
    cam.near = o.nearPlane.value_or(std::max(reach * 1e-3f, distance(cam.eye, c) - radius * 1.5f));
    cam.far = o.farPlane.value_or(reach * 1.5f);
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

/// A glTF camera: the node's origin is the eye, it looks down its -z with +y up.
void useImportedCamera(Camera& cam, const ImportedCamera& c, const Aabb& box, const Options& o) {
    cam.eye = transformPoint(c.world, Vec3(0, 0, 0));
    cam.target = cam.eye + normalize(transformVector(c.world, Vec3(0, 0, -1)));
    cam.up = normalize(transformVector(c.world, Vec3(0, 1, 0)));
    if (c.orthographic) cam.orthoHalfHeight = c.yHalfHeight;
    else cam.fovy = c.yfovDegrees;
    cam.near = o.nearPlane.value_or(c.znear > 0 ? c.znear : cam.near);
    const float reach = box.empty() ? 100.0f : distance(cam.eye, box.center()) + length(box.diagonal());
    cam.far = o.farPlane.value_or(c.zfar > cam.near ? c.zfar : std::max(reach * 1.5f, cam.near * 2));
}

/// KHR_lights_punctual lights as OpenGL lights: the colour times the intensity, divided by the
/// largest intensity in the file (so the brightest light has its full colour; glTF's photometric
/// units have no fixed-function equivalent); point and spot lights unattenuated, as OpenGL's
/// default; a spot's cutoff is its outer cone angle.
std::vector<Light> importedLights(const std::vector<ImportedLight>& in) {
    float brightest = 0;
    for (const auto& l : in) brightest = std::max(brightest, l.intensity);
    std::vector<Light> out;
    for (const auto& l : in) {
        Light g;
        const Vec3 c = l.color * (brightest > 0 ? l.intensity / brightest : 1.0f);
        g.diffuse = g.specular = c;
        const Vec3 forward = normalize(transformVector(l.world, Vec3(0, 0, -1)));
        if (l.type == "directional") {
            g.position = {-forward, 0};
        } else {
            g.position = {transformPoint(l.world, Vec3(0, 0, 0)), 1};
            if (l.type == "spot") {
                g.spotDirection = forward;
                g.spotCutoff = std::clamp(l.outerConeDegrees, 0.0f, 90.0f);
            }
        }
        out.push_back(g);
    }
    return out;
}

bool isSceneFile(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".json";
}

/// The scene to draw and how: from the demo, a scene file or a mesh file, then the flags.
SceneFile buildScene(const Options& o) {
    SceneFile file;
    ImportedScene imported;  // a glTF file's cameras and lights
    TextureBudget textures;  // every texture of the render: the scene file's, the mesh's, --texture's
    textures.maxBytes = o.limits.maxTextureBytes;
    const bool meshInput = o.input && !isSceneFile(*o.input);
    if (!o.input) file = demoSceneFile();
    else if (!meshInput) file = loadSceneFile(*o.input, o.limits);
    else {
        ImportOptions importOptions;
        importOptions.scene = &imported;
        importOptions.maxTriangles = o.limits.maxTriangles;
        importOptions.allowOutsidePaths = o.limits.allowOutsidePaths;
        importOptions.warnings = &file.warnings;
        importOptions.textureBudget = &textures;
        importOptions.maxTextureSize = o.limits.maxTextureSize;
        auto mesh = std::make_shared<Mesh>(loadMesh(*o.input, importOptions));
        if (mesh->normals.empty()) computeVertexNormals(*mesh);
        MeshInstance inst;
        inst.mesh = mesh;
        inst.fromFile = true;
        file.scene.meshes.push_back(inst);
    }
    Scene& scene = file.scene;
    if (o.fit) {
        Aabb box;
        for (const auto& inst : scene.meshes)
            for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
        for (const auto& sp : scene.spheres) {
            box.extend(sp.center - Vec3(sp.radius));
            box.extend(sp.center + Vec3(sp.radius));
        }
        const Mat4 fit = fitTransform(box);
        for (auto& inst : scene.meshes) inst.model = fit * inst.model;
        const float s = fit(0, 0);
        for (auto& sp : scene.spheres) {
            sp.center = transformPoint(fit, sp.center);
            sp.radius *= s;
        }
    }
    Camera& cam = scene.camera;
    if (meshInput) {
        // A mesh file has no camera: frame its bounding box, unless the flags place the camera.
        Aabb box;
        for (const auto& inst : scene.meshes)
            for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
        frameBox(cam, box, o);
        if (!imported.cameras.empty() && !o.eye && !o.target) useImportedCamera(cam, imported.cameras.front(), box, o);
    } else {
        if (o.eye) cam.eye = *o.eye;
        if (o.target) cam.target = *o.target;
        if (o.nearPlane) cam.near = *o.nearPlane;
        if (o.farPlane) cam.far = *o.farPlane;
    }
    if (o.gaze) {
        if (o.target) throw UsageError("give --target or --gaze, not both");
        cam.target = cam.eye + *o.gaze;
    }
    if (o.up) cam.up = *o.up;
    if (o.fovy) cam.fovy = *o.fovy;
    if (o.ortho) cam.orthoHalfHeight = *o.ortho;
    if (o.lights.empty() && !imported.lights.empty()) scene.lights = importedLights(imported.lights);
    if (!o.lights.empty()) scene.lights = o.lights;
    else if (scene.lights.empty() && !file.hasLights) {
        // A default light: directional, from over the viewer's right shoulder.
        const auto frame = lookAtFrame(cam.eye, cam.target, cam.up);
        Light l;
        l.position = {normalize(frame.u * 0.5f + frame.v + frame.w), 0};
        scene.lights.push_back(l);
    }
    if (o.ambient) scene.lightModel.ambient = *o.ambient;
    if (o.twoSided) scene.lightModel.twoSided = true;
    if (o.background) scene.background = *o.background;
    if (o.material) {
        // The flags' material replaces every material, the file's own ones included.
        scene.materials = {*o.material};
        for (auto& sp : scene.spheres) sp.material = 0;
        for (auto& pl : scene.planes) pl.material = 0;
        for (auto& inst : scene.meshes) {
            inst.material = 0;
            if (!inst.mesh->materials.empty()) {
                auto plain = std::make_shared<Mesh>(*inst.mesh);
                plain->materials.clear();
                plain->materialIds.clear();
                plain->textureFiles.clear();
                inst.mesh = plain;
            }
        }
    }
    textures.used += file.textureBytes;  // one budget for the scene file's textures and the flags
    applyTextureFlags(o, scene, file.warnings, textures);
    // Settings: the file's, then the flags that were given.
    RenderSettings& s = file.settings;
    const RenderSettings& f = o.settings;
    if (o.given.count("--width")) s.width = f.width;
    if (o.given.count("--height")) s.height = f.height;
    if (!o.given.count("--width") && !o.given.count("--height") && !file.hasResolution && meshInput) {
        s.width = 800;
        s.height = 600;
    }
    if (o.given.count("--shade")) s.shade = f.shade;
    if (o.given.count("--cull")) s.cull = f.cull;
    if (o.given.count("--wire")) s.wireframe = true;
    if (o.given.count("--samples")) s.samples = f.samples;
    if (o.given.count("--shadows")) s.shadows = true;
    if (o.given.count("--bounces")) s.bounces = f.bounces;
    if (o.renderer) file.renderer = *o.renderer;
    s.threads = f.threads;
    // Validate the camera now, so a bad one is reported before any work.
    if (!(cam.near < cam.far))
        throw Error("the near plane (" + std::to_string(cam.near) + ") must be closer than the far plane (" +
                    std::to_string(cam.far) + ")");
    (void)cam.view();
    (void)cam.projection(float(s.width) / float(s.height));
    return file;
}

void refuseOverwritingInput(const Options& o, const std::string& out) {
    if (!o.input) return;
    std::error_code ec;
    if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(*o.input, out, ec))
        throw UsageError("the output '" + out + "' is the input file; refusing to overwrite it");
}

// ---- reliability: outputs checked before any work, limits, warnings (docs/RELIABILITY.md) ----

/// Width x height x samples against --max-pixels, before the framebuffer is allocated.
void checkPixels(const RenderSettings& s, std::size_t maxPixels) {
    const std::size_t n = std::size_t(s.width) * std::size_t(s.height) * std::size_t(std::max(s.samples, 1));
    if (n > maxPixels)
        throw Error(std::to_string(s.width) + " x " + std::to_string(s.height) + " pixels x " +
                    std::to_string(s.samples) + " samples = " + std::to_string(n) + " is over the limit of " +
                    std::to_string(maxPixels) + " (--max-pixels raises it)");
}

/// Vertices equal in every attribute to an earlier one (position, normal, uv, colour): pure
/// redundancy. (Equal positions alone are normal: a cube's corners, a sphere's seam.)
std::size_t exactDuplicates(const Mesh& m) {
    std::set<std::vector<float>> seen;
    std::size_t dup = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        std::vector<float> key{m.positions[i].x, m.positions[i].y, m.positions[i].z};
        if (i < m.normals.size()) key.insert(key.end(), {m.normals[i].x, m.normals[i].y, m.normals[i].z});
        if (i < m.uvs.size()) key.insert(key.end(), {m.uvs[i].x, m.uvs[i].y});
        if (i < m.colors.size()) key.insert(key.end(), {m.colors[i].x, m.colors[i].y, m.colors[i].z});
        if (!seen.insert(std::move(key)).second) ++dup;
    }
    return dup;
}

/// Legal but awkward input: counted, printed as one line ("prism: 5 warnings (3 degenerate
/// triangles, 2 duplicated vertices)"), and the image is still rendered.
std::string warningSummary(const Scene& scene, const std::vector<std::string>& importWarnings) {
    std::vector<std::pair<std::size_t, std::string>> items;
    std::size_t degenerate = 0, zeroNormals = 0, duplicates = 0, behind = 0, huge = 0;
    std::set<const Mesh*> seen;
    const Camera& cam = scene.camera;
    const Vec3 gaze = normalize(cam.target - cam.eye);
    bool inside = false;
    for (const auto& inst : scene.meshes) {
        if (seen.insert(inst.mesh.get()).second) {
            const MeshStats st = stats(*inst.mesh);
            degenerate += st.degenerateTriangles;
            zeroNormals += st.zeroLengthNormals;
            if (inst.fromFile) duplicates += exactDuplicates(*inst.mesh);
        }
        Aabb box;
        for (const Vec3& p : inst.mesh->positions) box.extend(transformPoint(inst.model, p));
        if (box.empty()) continue;
        const Vec3 lo = box.lo, hi = box.hi;
        if (std::max({std::fabs(lo.x), std::fabs(lo.y), std::fabs(lo.z), std::fabs(hi.x), std::fabs(hi.y), std::fabs(hi.z)}) > 1e15f)
            ++huge;
        if (cam.eye.x > lo.x && cam.eye.x < hi.x && cam.eye.y > lo.y && cam.eye.y < hi.y && cam.eye.z > lo.z && cam.eye.z < hi.z)
            inside = true;
        // Behind the camera: every corner of the box on the far side of the eye's plane.
        bool allBehind = true;
        for (int c = 0; c < 8 && allBehind; ++c) {
            const Vec3 corner{(c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z};
            allBehind = dot(corner - cam.eye, gaze) < 0;
        }
        if (allBehind) ++behind;
    }
    if (degenerate) items.push_back({degenerate, "degenerate triangle"});
    if (zeroNormals) items.push_back({zeroNormals, "zero-length normal"});
    if (duplicates) items.push_back({duplicates, "duplicated vertex"});
    if (behind) items.push_back({behind, "object behind the camera"});
    if (huge) items.push_back({huge, "object with coordinates beyond 1e15"});
    if (inside) items.push_back({1, "camera inside an object's bounds"});
    if (cam.orthoHalfHeight <= 0 && cam.near > 0 && cam.far / cam.near > 1e6f)
        items.push_back({1, "far / near ratio over 1e6 (depth precision is lost)"});
    if (!importWarnings.empty()) items.push_back({importWarnings.size(), "importer warning"});
    std::size_t total = 0;
    std::string list;
    for (const auto& [n, what] : items) {
        total += n;
        list += (list.empty() ? "" : ", ") + std::to_string(n) + " " + what;
        if (n != 1 && what == "duplicated vertex") list.replace(list.size() - 6, 6, "vertices");
        else if (n != 1) list += what.back() == 'x' ? "es" : "s";
    }
    if (!total) return "";
    return "prism: " + std::to_string(total) + (total == 1 ? " warning (" : " warnings (") + list + ")";
}

/// Fails early, before any rendering, on an output path that could not be written.
void checkOutputPath(const std::string& path, std::initializer_list<const char*> extensions, const char* flag) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    bool ok = false;
    std::string names;
    for (const char* e : extensions) {
        ok = ok || ext == e;
        names += std::string(names.empty() ? "" : " or ") + e;
    }
    if (!ok) throw UsageError(std::string(flag) + ": '" + path + "' must end in " + names);
    const auto dir = std::filesystem::path(path).parent_path();
    std::error_code ec;
    if (!dir.empty() && !std::filesystem::is_directory(dir, ec))
        throw Error(path + ": the folder '" + dir.string() + "' does not exist");
    if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
        throw Error(path + ": exists and is not a regular file; prism replaces only regular files");
}

bool isPfm(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".pfm";
}

/// Two outputs naming the same file would overwrite each other: refused before any work.
void refuseSharedOutputs(const Options& o) {
    std::vector<std::pair<const char*, std::string>> outs{{"--output", o.output}};
    if (o.depthOut) outs.emplace_back("--depth-out", *o.depthOut);
    if (o.distanceOut) outs.emplace_back("--distance-out", *o.distanceOut);
    if (o.normalOut) outs.emplace_back("--normal-out", *o.normalOut);
    if (o.uvOut) outs.emplace_back("--uv-out", *o.uvOut);
    if (o.idOut) outs.emplace_back("--id-out", *o.idOut);
    if (o.overdrawOut) outs.emplace_back("--overdraw-out", *o.overdrawOut);
    if (o.clipOut) outs.emplace_back("--clip-out", *o.clipOut);
    if (o.clippedOut) outs.emplace_back("--clipped-out", *o.clippedOut);
    for (std::size_t i = 0; i < outs.size(); ++i)
        for (std::size_t j = i + 1; j < outs.size(); ++j)
            if (std::filesystem::path(outs[i].second).lexically_normal() ==
                std::filesystem::path(outs[j].second).lexically_normal())
                throw UsageError(std::string(outs[i].first) + " and " + outs[j].first + " both write '" +
                                 outs[i].second + "'");
}

/// "out.png" -> "out_0007.png" for frame 7 of an orbit.
std::string numbered(const std::string& path, int frame) {
    const std::filesystem::path p(path);
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%04d", frame);
    return (p.parent_path() / (p.stem().string() + suffix + p.extension().string())).string();
}

/// The sRGB transfer function applied to 8-bit values (--gamma): for viewers that expect
/// sRGB-encoded files, where prism's colours (as OpenGL's) are linear.
Image8 encodeSrgb(Image8 img) {
    std::uint8_t lut[256];
    for (int i = 0; i < 256; ++i) {
        const float v = float(i) / 255.0f;
        const float e = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
        lut[i] = std::uint8_t(std::lround(std::clamp(e, 0.0f, 1.0f) * 255.0f));
    }
    for (Rgba8& px : img.pixels)
        px = packRgba8(lut[channel(px, 0)], lut[channel(px, 1)], lut[channel(px, 2)], channel(px, 3));
    return img;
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

int runRender(const std::vector<std::string>& args) {
    const Options o = parse(args);
    refuseOverwritingInput(o, o.output);
    if (o.depthOut) refuseOverwritingInput(o, *o.depthOut);
    if (o.distanceOut) refuseOverwritingInput(o, *o.distanceOut);
    if (o.normalOut) refuseOverwritingInput(o, *o.normalOut);
    if (o.uvOut) refuseOverwritingInput(o, *o.uvOut);
    if (o.idOut) refuseOverwritingInput(o, *o.idOut);
    checkOutputPath(o.output, {".png", ".ppm"}, "--output");
    if (o.depthOut) checkOutputPath(*o.depthOut, {".pfm", ".png"}, "--depth-out");
    if (o.distanceOut) checkOutputPath(*o.distanceOut, {".pfm", ".png"}, "--distance-out");
    for (const auto& [flag, path] : {std::pair{"--overdraw-out", o.overdrawOut}, std::pair{"--clip-out", o.clipOut},
                                     std::pair{"--clipped-out", o.clippedOut}})
        if (path) {
            refuseOverwritingInput(o, *path);
            checkOutputPath(*path, {".png"}, flag);
        }
    if (o.normalOut) checkOutputPath(*o.normalOut, {".pfm", ".png"}, "--normal-out");
    if (o.uvOut) checkOutputPath(*o.uvOut, {".pfm", ".png"}, "--uv-out");
    if (o.idOut) checkOutputPath(*o.idOut, {".pfm", ".png"}, "--id-out");
    refuseSharedOutputs(o);
    SceneFile file = buildScene(o);
    checkPixels(file.settings, o.maxPixels);
    if (file.settings.bounces > o.limits.maxDepth)
        throw Error("the scene asks for " + std::to_string(file.settings.bounces) + " bounces, over --max-depth " +
                    std::to_string(o.limits.maxDepth));
    if (!o.quiet) {
        // The importers' and texture loader's warnings, each on its line (as prism info prints
        // them), then the count of everything.
        for (const std::string& line : file.warnings) std::fprintf(stderr, "prism: %s\n", line.c_str());
        const std::string w = warningSummary(file.scene, file.warnings);
        if (!w.empty()) std::fprintf(stderr, "%s\n", w.c_str());
    }
    Scene& scene = file.scene;
    RenderSettings settings = file.settings;
    settings.wantDistance = o.distanceOut.has_value();
    settings.wantNormal = o.normalOut.has_value();
    settings.wantUv = o.uvOut.has_value();
    settings.wantTriangleId = o.idOut.has_value();
    if (o.idOut && isPfm(*o.idOut)) {
        // Refused before rendering: a float holds every id below 2^24 only.
        const std::int64_t ids = primitiveIds(scene).count;
        if (ids > Framebuffer::kAovMaxExactId)
            throw Error(*o.idOut + ": the scene has " + std::to_string(ids) + " primitives, over the 2^24 = 16777216 " +
                        "ids a PFM's floats hold exactly; write --id-out as .png");
    }
    // PRISM_SIMD=0 forces the scalar kernels (the SIMD ones give the same bytes; for comparisons).
    if (const char* simd = std::getenv("PRISM_SIMD"); simd && std::string(simd) == "0") settings.simd = false;
    ThreadPool pool(settings.threads);
    Progress progress;
    settings.progress = &progress;
    ProgressBar bar(progress, !o.quiet);

    // The ray caster's acceleration structure is built once and reused for every frame (it
    // refers to `scene`, whose camera may move for an orbit).
    std::optional<SceneAccel> accel;
    if (file.renderer == RendererKind::Raycast) accel.emplace(scene, pool);
    if (accel && (o.wireOver || o.overdrawOut || o.clipOut || o.clippedOut))
        throw UsageError(std::string(o.wireOver ? "--wire-over" : o.overdrawOut ? "--overdraw-out" : o.clipOut ? "--clip-out" : "--clipped-out") +
                         " shows the rasterizer's pipeline; it does not apply to --renderer raycast");
    auto renderOnce = [&] {
        if (accel) return renderRaycast(*accel, settings, pool);
        return o.wireOver ? renderRasterWireOver(scene, settings, pool) : renderRaster(scene, settings, pool);
    };
    auto writeOutputs = [&](const Framebuffer& fb, int frame) {
        auto name = [&](const std::string& path) { return frame < 0 ? path : numbered(path, frame); };
        const Image8 img = toImage(fb);
        writeImage(name(o.output), o.gamma ? encodeSrgb(img) : img);
        const Camera& cam = scene.camera;
        if (o.depthOut) {
            if (isPfm(*o.depthOut)) writePfm(name(*o.depthOut), fb.width, fb.height, fb.depth);
            else writeImage(name(*o.depthOut), viewableDepth(fb, cam.near, cam.far, cam.orthographic()));
        }
        if (o.distanceOut) {
            if (isPfm(*o.distanceOut)) writePfm(name(*o.distanceOut), fb.width, fb.height, fb.distance);
            else writeImage(name(*o.distanceOut), viewableDistance(fb));
        }
        if (o.overdrawOut)
            writeImage(name(*o.overdrawOut), heatMap(overdrawCounts(scene, settings, pool), fb.width, fb.height));
        if (o.clipOut) writeImage(name(*o.clipOut), clipSpacePicture(scene, settings, false));
        if (o.clippedOut) writeImage(name(*o.clippedOut), clipSpacePicture(scene, settings, true));
        if (o.normalOut) writeNormalAov(name(*o.normalOut), fb);
        if (o.uvOut) writeUvAov(name(*o.uvOut), fb);
        if (o.idOut) writeTriangleIdAov(name(*o.idOut), fb);
        if (!o.quiet && !o.stats)
            std::fprintf(stderr, "%sprism: wrote %s (%d x %d)\n", ::isatty(2) ? "\r\033[K" : "", name(o.output).c_str(),
                         fb.width, fb.height);
    };

    if (o.orbit > 0) {
        // A turntable: the eye circles the target about the up axis, one frame per step.
        const Camera start = scene.camera;
        const Vec3 axis = normalize(start.up);
        for (int i = 0; i < o.orbit; ++i) {
            const Mat4 turn = rotate(360.0f * float(i) / float(o.orbit), axis);
            scene.camera.eye = start.target + transformVector(turn, start.eye - start.target);
            writeOutputs(renderOnce(), i);
        }
        return 0;
    }

    Framebuffer fb = renderOnce();
    if (o.frames > 0) {
        std::vector<double> ms;
        for (int i = 0; i < o.frames; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            fb = renderOnce();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
        if (o.stats)
            std::printf("triangles=%zu pixels=%lld frame_ms_median=%.3f frame_ms_min=%.3f\n", triangleCount(scene, !accel),
                        static_cast<long long>(settings.width) * settings.height, median, ms.front());
    } else if (o.stats) {
        std::printf("triangles=%zu pixels=%lld\n", triangleCount(scene, !accel),
                    static_cast<long long>(settings.width) * settings.height);
    }
    writeOutputs(fb, -1);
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
    SceneFile file = buildScene(o);
    const Scene& scene = file.scene;
    const RenderSettings& settings = file.settings;
    ThreadPool pool(settings.threads);
    auto timeFrames = [&](const std::function<Framebuffer()>& render) {
        render();  // warm-up
        std::vector<double> ms;
        for (int i = 0; i < frames; ++i) {
            const auto t0 = std::chrono::steady_clock::now();
            render();
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        }
        std::sort(ms.begin(), ms.end());
        const double median = ms.size() % 2 ? ms[ms.size() / 2] : 0.5 * (ms[ms.size() / 2 - 1] + ms[ms.size() / 2]);
        return std::pair(median, ms.front());
    };
    const long long pixels = static_cast<long long>(settings.width) * settings.height;
    const auto [rm, rmin] = timeFrames([&] { return renderRaster(scene, settings, pool); });
    std::printf("renderer=raster triangles=%zu pixels=%lld threads=%d frame_ms_median=%.3f frame_ms_min=%.3f\n",
                triangleCount(scene, true), pixels, pool.size(), rm, rmin);
    const auto t0 = std::chrono::steady_clock::now();
    const SceneAccel accel(scene, pool);
    const double buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const auto [cm, cmin] = timeFrames([&] { return renderRaycast(accel, settings, pool); });
    std::printf("renderer=raycast triangles=%zu pixels=%lld threads=%d build_ms=%.3f frame_ms_median=%.3f "
                "frame_ms_min=%.3f mrays_per_s=%.2f\n",
                triangleCount(scene, false), pixels, pool.size(), buildMs, cm, cmin,
                double(pixels) * std::max(1, settings.samples) / (cm * 1e3));
    return 0;
}

PreparedScene prepareRenderScene(const std::vector<std::string>& args) {
    const Options o = parse(args);
    PreparedScene p{buildScene(o)};
    checkPixels(p.file.settings, o.maxPixels);
    if (const char* simd = std::getenv("PRISM_SIMD"); simd && std::string(simd) == "0") p.file.settings.simd = false;
    return p;
}

const char* renderHelp() { return kRenderHelp; }
const char* benchHelp() { return kBenchHelp; }

}  // namespace prism::cli
