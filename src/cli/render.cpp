// prism render: a mesh file, a scene file or the built-in demo, to an image.
#include <cstdlib>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <set>

#include "cli/commands.h"
#include "prism/geometry/normals.h"
#include "prism/image/image_io.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/demo.h"
#include "prism/scene/import.h"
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
drawing:
  --renderer raster|raycast    the pipeline (default) or the ray caster
  --shade flat|gouraud|phong   (default gouraud; the ray caster always shades per pixel)
  --cull back|front|none       (default back; counter-clockwise faces are front faces)
  --wire                    draw the triangle edges only
  --background r,g,b        (default 0,0,0)
  --samples N               raster: multisampling, 1 (off), 4 (rotated grid) or 8;
                            raycast: N stratified samples per pixel
  --shadows                 raycast: a shadow ray towards each light
  --bounces N               raycast: mirror reflection and refraction up to N bounces
  --threads N               worker threads (default: all cores)
output:
  -o, --output FILE         .png or .ppm (default prism.png)
  --depth-out FILE.pfm      window depth in [0, 1] (1 where nothing is drawn), rows bottom to top
  --distance-out FILE.pfm   distance from the eye to the visible point (+inf where nothing is drawn)
  --frames N --stats        render N times after one warm-up and print the frame times
  --quiet                   print nothing but errors

examples:
  prism render -o demo.png
  prism render /usr/share/assimp/models/PLY/Wuson.ply --fit --eye 0,1,4 -o wuson.png
  prism render bunny.ply --fit --light 1,1,1,0 --light-color 1,0.9,0.8 --shade phong \
      --mat-specular 0.5,0.5,0.5 --shininess 40 -o bunny.png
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
    std::optional<Vec3> eye, target, up;
    std::optional<float> fovy, nearPlane, farPlane, ortho;
    bool fit = false;
    std::vector<Light> lights;
    std::optional<Vec3> ambient;
    bool twoSided = false;
    std::optional<Material> material;
    std::optional<Vec3> background;
    RenderSettings settings;
    std::optional<RendererKind> renderer;
    int frames = 0;
    bool stats = false;
    bool quiet = false;
    std::set<std::string> given;  ///< the flags on the command line
};

Light& lastLight(Options& o, const std::string& flag) {
    if (o.lights.empty()) throw UsageError(flag + " applies to the --light before it; give a --light first");
    return o.lights.back();
}
Material& material(Options& o) {
    if (!o.material) o.material = Material{};
    return *o.material;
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
        } else if (f == "--shadows") o.settings.shadows = true;
        else if (f == "--bounces") o.settings.bounces = r.intValue(0, 16);
        else if (f == "--wire") o.settings.wireframe = true;
        else if (f == "--background") o.background = rgb(r);
        else if (f == "--samples") o.settings.samples = r.intValue(1, 64);
        else if (f == "--threads") o.settings.threads = r.intValue(1, 256);
        else if (f == "--depth-out") o.depthOut = r.value();
        else if (f == "--distance-out") o.distanceOut = r.value();
        else if (f == "--frames") o.frames = r.intValue(1, 100000);
        else if (f == "--stats") o.stats = true;
        else if (f == "--quiet" || f == "-q") o.quiet = true;
        else throw UsageError("unknown option '" + f + "' (see 'prism render --help')");
    }
    return o;
}

/// Frames the bounding box: the eye on +z of the box centre, far enough back that the box's
/// bounding sphere fits the vertical field of view.
void frameBox(Camera& cam, const Aabb& box, const Options& o) {
    const Vec3 c = box.empty() ? Vec3(0, 0, 0) : box.center();
    const float radius = box.empty() ? 1.0f : std::max(0.5f * length(box.diagonal()), 1e-6f);
    const float fovy = o.fovy.value_or(cam.fovy);
    const float dist = radius / std::sin(radians(fovy) * 0.5f) * 1.05f;
    cam.target = o.target.value_or(c);
    cam.eye = o.eye.value_or(c + Vec3(0, 0, dist));
    const float reach = distance(cam.eye, c) + radius;
    cam.near = o.nearPlane.value_or(std::max(reach * 1e-3f, distance(cam.eye, c) - radius * 1.5f));
    cam.far = o.farPlane.value_or(reach * 1.5f);
}

std::size_t triangleCount(const Scene& s) {
    std::size_t n = 0;
    for (const auto& m : s.meshes) n += m.mesh->triangleCount();
    return n;
}

bool isSceneFile(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
    return ext == ".json";
}

/// The scene to draw and how: from the demo, a scene file or a mesh file, then the flags.
SceneFile buildScene(const Options& o) {
    SceneFile file;
    const bool meshInput = o.input && !isSceneFile(*o.input);
    if (!o.input) file = demoSceneFile();
    else if (!meshInput) file = loadSceneFile(*o.input);
    else {
        auto mesh = std::make_shared<Mesh>(loadMesh(*o.input));
        if (mesh->normals.empty()) computeVertexNormals(*mesh);
        MeshInstance inst;
        inst.mesh = mesh;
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
    } else {
        if (o.eye) cam.eye = *o.eye;
        if (o.target) cam.target = *o.target;
        if (o.nearPlane) cam.near = *o.nearPlane;
        if (o.farPlane) cam.far = *o.farPlane;
    }
    if (o.up) cam.up = *o.up;
    if (o.fovy) cam.fovy = *o.fovy;
    if (o.ortho) cam.orthoHalfHeight = *o.ortho;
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

}  // namespace

int runRender(const std::vector<std::string>& args) {
    const Options o = parse(args);
    refuseOverwritingInput(o, o.output);
    if (o.depthOut) refuseOverwritingInput(o, *o.depthOut);
    if (o.distanceOut) refuseOverwritingInput(o, *o.distanceOut);
    const SceneFile file = buildScene(o);
    const Scene& scene = file.scene;
    RenderSettings settings = file.settings;
    settings.wantDistance = o.distanceOut.has_value();
    // PRISM_SIMD=0 forces the scalar kernels (the SIMD ones give the same bytes; for comparisons).
    if (const char* simd = std::getenv("PRISM_SIMD"); simd && std::string(simd) == "0") settings.simd = false;
    ThreadPool pool(settings.threads);

    // The ray caster's acceleration structure is built once and reused for every frame.
    std::optional<SceneAccel> accel;
    if (file.renderer == RendererKind::Raycast) accel.emplace(scene, pool);
    auto renderOnce = [&] {
        return accel ? renderRaycast(*accel, settings, pool) : renderRaster(scene, settings, pool);
    };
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
            std::printf("triangles=%zu pixels=%lld frame_ms_median=%.3f frame_ms_min=%.3f\n", triangleCount(scene),
                        static_cast<long long>(settings.width) * settings.height, median, ms.front());
    } else if (o.stats) {
        std::printf("triangles=%zu pixels=%lld\n", triangleCount(scene),
                    static_cast<long long>(settings.width) * settings.height);
    }
    writeImage(o.output, toImage(fb));
    if (o.depthOut) writePfm(*o.depthOut, fb.width, fb.height, fb.depth);
    if (o.distanceOut) writePfm(*o.distanceOut, fb.width, fb.height, fb.distance);
    if (!o.quiet && !o.stats) std::fprintf(stderr, "prism: wrote %s (%d x %d)\n", o.output.c_str(), fb.width, fb.height);
    return 0;
}

}  // namespace prism::cli
