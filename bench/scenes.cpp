// prism_bench_scenes -- prism against the references on the same scenes, in one run.
//
// Rasterizer: prism::renderRaster vs Mesa's llvmpipe through OSMesa (tests/support/
// osmesa_reference.h: fixed-function Gouraud, one attenuated point light, the same camera and
// mesh). The fill-bound scenes (`fill`: one screen-filling quad of 2 triangles; `fill-tex`: the
// same quad with a 1024^2 mipmapped RGBA texture repeating 4 x 4 times, trilinear, GL_MODULATE)
// also time per-pixel Phong, against llvmpipe running a GLSL per-pixel Blinn-Phong program
// that computes what prism's Phong computes (OsmesaOptions::glslPhong). Timed: prism's renderRaster into a kept framebuffer (each tile cleared, then all
// stages), as a GL context keeps its framebuffer between frames, against
// OsmesaRenderer::draw (glClear + glDrawElements + glFinish); medians over N frames after
// warm-up. Ray caster: primary rays (one per pixel centre, prism's RayCamera) through prism's
// Bvh::intersect vs Embree's rtcIntersect1, and 4x2 pixel packets through Bvh::intersect8 vs
// rtcIntersect8, the same rays, the same threads; and the BVH build (prism's Bvh::build vs
// rtcCommitScene).
//
// Mesa reads LP_NUM_THREADS once per process, so the parent runs one child process of itself
// per thread count (1: LP_NUM_THREADS=0, everything on the calling thread; 2: LP_NUM_THREADS=2,
// llvmpipe's normal set-up, where the calling thread runs the vertex stage and set-up and two
// threads rasterize) and gathers their rows into one table.
//
//   prism_bench_scenes [--quick | --full] [--frames N] [--csv FILE] [--only raster|raycast]
//                      [--scenes a,b,...] [--threads 1,2] [--scalar] [--no-reference]
//   (the ray caster's SIMD path: PRISM_SIMD=scalar|avx2|avx512|auto, as for the CLI)
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <malloc.h>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "prism/raster/renderer.h"
#include "prism/raycast/bvh.h"
#include "prism/raycast/raycaster.h"
#include "prism/shading/texture.h"
#include "prism/util/parallel.h"
#include "support/bench_meshes.h"
#include "support/osmesa_reference.h"
#include "support/raycast_embree.h"

namespace {

using namespace prism;
using Clock = std::chrono::steady_clock;

// ---- options -------------------------------------------------------------------------------

enum class Mode { Quick, Default, Full };

struct Options {
    Mode mode = Mode::Default;
    int frames = 0;  // 0: by mode
    std::string csv;
    std::string only;                 // "", "raster", "raycast"
    std::vector<std::string> scenes;  // empty: by mode
    std::vector<int> threads;         // empty: by mode
    int childThreads = 0;             // > 0: this process is a child measuring one thread count
    std::string rowsFile;             // child: where to append its rows
    bool noReference = false;         // prism only (for profiling under callgrind)
    bool scalar = false;              // RenderSettings::simd = false (compare the kernels)
};

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) if (!item.empty()) out.push_back(item);
    return out;
}

[[noreturn]] void usage(const char* why) {
    std::fprintf(stderr,
                 "prism_bench_scenes: %s\n"
                 "usage: prism_bench_scenes [--quick | --full] [--frames N] [--csv FILE]\n"
                 "                          [--only raster|raycast] [--scenes a,b] [--threads 1,2]\n"
                 "scenes: wuson bunny engine sphere100k sphere1M sphere4M fill fill-tex\n",
                 why);
    std::exit(2);
}

Options parseOptions(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage(("missing value after " + a).c_str());
            return argv[++i];
        };
        if (a == "--quick") o.mode = Mode::Quick;
        else if (a == "--full") o.mode = Mode::Full;
        else if (a == "--frames") o.frames = std::max(1, std::atoi(value().c_str()));
        else if (a == "--csv") o.csv = value();
        else if (a == "--only") o.only = value();
        else if (a == "--scenes") o.scenes = splitList(value());
        else if (a == "--threads") for (const auto& t : splitList(value())) o.threads.push_back(std::atoi(t.c_str()));
        else if (a == "--child-threads") o.childThreads = std::atoi(value().c_str());
        else if (a == "--rows-file") o.rowsFile = value();
        else if (a == "--no-reference") o.noReference = true;
        else if (a == "--scalar") o.scalar = true;
        else if (a == "--help" || a == "-h") usage("help");
        else usage(("unknown option " + a).c_str());
    }
    if (o.only != "" && o.only != "raster" && o.only != "raycast") usage("--only takes raster or raycast");
    return o;
}

// ---- measurements --------------------------------------------------------------------------

double msSince(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n == 0 ? 0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Median of `frames` timed calls after `warmup` untimed ones.
double timeMedian(int warmup, int frames, const std::function<void()>& f) {
    for (int i = 0; i < warmup; ++i) f();
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) {
        const auto t0 = Clock::now();
        f();
        ms.push_back(msSince(t0));
    }
    return median(ms);
}

/// /proc/self/status fields in bytes (VmRSS: now, VmHWM: peak since the last reset).
std::size_t procStatusBytes(const char* field) {
    std::ifstream f("/proc/self/status");
    std::string line;
    const std::size_t n = std::strlen(field);
    while (std::getline(f, line))
        if (line.compare(0, n, field) == 0) return std::size_t(std::atoll(line.c_str() + n + 1)) * 1024;
    return 0;
}

/// The resident memory a piece of work adds: returns the rise of the peak RSS above the RSS
/// when it started (freed heap memory is returned first, so the start is a true baseline).
struct PeakMeter {
    std::size_t base = 0;
    void start() {
        malloc_trim(0);
        std::ofstream("/proc/self/clear_refs") << "5";  // resets VmHWM to the current RSS
        base = procStatusBytes("VmRSS:");
    }
    std::size_t rise() const {
        const std::size_t hwm = procStatusBytes("VmHWM:");
        return hwm > base ? hwm - base : 0;
    }
};

struct Row {
    std::string scene, what;
    int width = 0, height = 0;
    std::size_t triangles = 0;
    int threads = 0;
    double prismMs = 0, refMs = 0;
    double prismMrays = 0, refMrays = 0;  // ray casting
    double memRatio = 0;                  // (mesh + work) / (mesh + framebuffer [+ BVH]) bytes
    double memMiB = 0;                    // mesh + the peak RSS rise while prism ran
    double diffPct = -1;                  // pixels whose colour differs by > 1 level, percent
    std::string note;
};

std::string csvHeader() {
    return "scene,what,width,height,triangles,threads,prism_ms,ref_ms,ratio,prism_mrays,ref_mrays,mem_mib,mem_ratio,"
           "diff_pct,note";
}

std::string csvLine(const Row& r) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "%s,%s,%d,%d,%zu,%d,%.3f,%.3f,%.4f,%.2f,%.2f,%.1f,%.3f,%.3f,%s", r.scene.c_str(),
                  r.what.c_str(), r.width, r.height, r.triangles, r.threads, r.prismMs, r.refMs,
                  r.refMs > 0 ? r.prismMs / r.refMs : 0.0, r.prismMrays, r.refMrays, r.memMiB, r.memRatio, r.diffPct,
                  r.note.c_str());
    return buf;
}

Row parseCsvLine(const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    f.resize(15);
    Row r;
    r.scene = f[0], r.what = f[1];
    r.width = std::atoi(f[2].c_str()), r.height = std::atoi(f[3].c_str());
    r.triangles = std::size_t(std::atoll(f[4].c_str()));
    r.threads = std::atoi(f[5].c_str());
    r.prismMs = std::atof(f[6].c_str()), r.refMs = std::atof(f[7].c_str());
    r.prismMrays = std::atof(f[9].c_str()), r.refMrays = std::atof(f[10].c_str());
    r.memMiB = std::atof(f[11].c_str()), r.memRatio = std::atof(f[12].c_str());
    r.diffPct = std::atof(f[13].c_str());
    r.note = f[14];
    return r;
}

// ---- the scenes ------------------------------------------------------------------------------

Mesh texturedFlatQuad();

struct SceneSpec {
    std::string name;
    std::function<std::optional<Mesh>(std::string*)> load;
};

std::vector<SceneSpec> catalogue() {
    const std::string models = PRISM_ASSIMP_MODELS;
    return {
        {"wuson", [=](std::string* why) { return bench::loadModel(models + "/PLY/Wuson.ply", why); }},
        {"bunny", [](std::string* why) { return bench::loadBunny(PRISM_BINARY_DIR, why); }},
        // PLY/pond.0.ply, the other example, is truncated in Debian's assimp-testmodels
        // (the importer reports it); the glTF 2-cylinder engine is the substitute real model.
        {"engine", [=](std::string* why) {
             return bench::loadModel(models + "/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb", why);
         }},
        {"sphere100k", [](std::string*) { return std::optional<Mesh>(bench::bumpySphere(100'000)); }},
        {"sphere1M", [](std::string*) { return std::optional<Mesh>(bench::bumpySphere(1'000'000)); }},
        {"sphere4M", [](std::string*) { return std::optional<Mesh>(bench::bumpySphere(4'000'000)); }},
        {"fill", [](std::string*) { return std::optional<Mesh>(bench::flatQuad(1)); }},
        {"fill-tex", [](std::string*) { return std::optional<Mesh>(texturedFlatQuad()); }},
    };
}

bool fillBound(const std::string& scene) { return scene == "fill" || scene == "fill-tex"; }

/// The texture of `fill-tex`: 1024 x 1024 RGBA, a 32 x 32 checker of two colours with per-texel
/// hash noise on top (so every mip level differs from a plain box-filtered checker), alpha 1;
/// prism's own mip chain (11 levels), which the reference uploads as it is.
std::shared_ptr<const Texture> fillTexture() {
    static const std::shared_ptr<const Texture> tex = [] {
        constexpr int n = 1024, cell = n / 32;
        std::vector<Rgba8> t(std::size_t(n) * n);
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u;
                h = (h ^ (h >> 13)) * 0x5bd1e995u;
                const std::uint32_t noise = (h >> 24) & 0x3fu;
                const bool odd = ((i / cell) + (j / cell)) % 2 != 0;
                const std::uint32_t r = (odd ? 190u : 50u) + noise, g = (odd ? 170u : 100u) + noise / 2,
                                    b = (odd ? 70u : 170u) + noise / 3;
                t[std::size_t(j) * n + std::size_t(i)] = r | g << 8 | b << 16 | 255u << 24;
            }
        auto out = std::make_shared<Texture>(Texture::fromTexels(n, n, std::move(t)));
        out->name = "fill-tex noisy checker";
        return std::shared_ptr<const Texture>(std::move(out));
    }();
    return tex;
}

/// The `fill` quad with uv = 4 (x + 1) / 2, 4 (y + 1) / 2: the texture repeats 4 x 4 times over
/// the quad, about 4096 texels across 1920 pixels, so trilinear filtering blends levels 1 and 2.
Mesh texturedFlatQuad() {
    Mesh m = bench::flatQuad(1);
    for (const Vec3& p : m.positions) m.uvs.push_back({2.0f * (p.x + 1.0f), 2.0f * (p.y + 1.0f)});
    return m;
}

/// The scene a raster row draws.
Scene rasterScene(const std::string& name, std::shared_ptr<const Mesh> mesh) {
    if (name == "fill") return bench::fillScene(1);
    if (name != "fill-tex") return bench::benchScene(std::move(mesh));
    Scene s = bench::fillScene(1);
    s.meshes[0].mesh = std::move(mesh);
    TextureMap map;
    map.texture = fillTexture();  // default sampler: GL_REPEAT, GL_LINEAR_MIPMAP_LINEAR; GL_MODULATE
    s.textures = {map};
    s.materials[0].texture = 0;
    return s;
}

struct Resolution {
    int w, h;
};
constexpr Resolution k720{1280, 720}, k1080{1920, 1080}, k2160{3840, 2160};

/// What one child measures: raster (scene x resolution) and raycast (scene x resolution) jobs.
struct Plan {
    std::vector<std::pair<std::string, Resolution>> raster, raycast;
    bool phongFill = true;
    int frames = 5;
};

Plan makePlan(const Options& o) {
    Plan p;
    std::vector<std::string> meshes;
    std::vector<Resolution> resolutions;
    switch (o.mode) {
        case Mode::Quick:
            meshes = {"wuson", "bunny", "sphere100k", "sphere1M", "fill", "fill-tex"};
            p.frames = 5;
            for (const auto& m : meshes) p.raster.push_back({m, k1080});
            p.raycast = {{"wuson", k1080}, {"sphere1M", k1080}};
            break;
        case Mode::Default:
            meshes = {"wuson", "bunny", "engine", "sphere100k", "sphere1M", "sphere4M", "fill", "fill-tex"};
            p.frames = 7;
            for (const auto& m : meshes) p.raster.push_back({m, k1080});
            for (const auto& m : {"sphere100k", "sphere1M", "fill"}) {
                p.raster.push_back({m, k720});
                p.raster.push_back({m, k2160});
            }
            p.raycast = {{"wuson", k1080}, {"sphere1M", k1080}};
            break;
        case Mode::Full:
            meshes = {"wuson", "bunny", "engine", "sphere100k", "sphere1M", "sphere4M", "fill", "fill-tex"};
            p.frames = 9;
            for (const auto& m : meshes)
                for (Resolution r : {k720, k1080, k2160}) p.raster.push_back({m, r});
            for (const auto& m : {"wuson", "bunny", "engine", "sphere100k", "sphere1M", "sphere4M"})
                p.raycast.push_back({m, k1080});
            break;
    }
    if (!o.scenes.empty()) {
        auto keep = [&](auto& list) {
            std::erase_if(list, [&](const auto& e) {
                return std::find(o.scenes.begin(), o.scenes.end(), e.first) == o.scenes.end();
            });
        };
        keep(p.raster);
        keep(p.raycast);
    }
    if (o.only == "raster") p.raycast.clear();
    if (o.only == "raycast") p.raster.clear();
    if (o.frames > 0) p.frames = o.frames;
    return p;
}

/// Percentage of pixels whose colours differ by more than one level in some channel.
double diffPercent(const Framebuffer& a, const Framebuffer& b) {
    if (a.color.size() != b.color.size() || a.color.empty()) return -1;
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.color.size(); ++i)
        for (int c = 0; c < 3; ++c)
            if (std::abs(int(channel(a.color[i], c)) - int(channel(b.color[i], c))) > 1) {
                ++n;
                break;
            }
    return 100.0 * double(n) / double(a.color.size());
}

// ---- the child: one thread count -----------------------------------------------------------

class Child {
public:
    Child(const Options& o, const Plan& p) : options_(o), plan_(p), pool_(o.childThreads) {}

    void run() {
        for (const auto& [name, res] : plan_.raster) raster(name, res);
        for (const auto& [name, res] : plan_.raycast) raycast(name, res);
    }

private:
    std::shared_ptr<const Mesh> mesh(const std::string& name, std::string* why) {
        auto it = meshes_.find(name);
        if (it != meshes_.end()) return it->second;
        std::shared_ptr<const Mesh> m;
        for (const SceneSpec& s : catalogue())
            if (s.name == name) {
                const auto t0 = Clock::now();
                std::optional<Mesh> loaded = s.load(why);
                if (loaded) {
                    m = std::make_shared<const Mesh>(std::move(*loaded));
                    std::fprintf(stderr, "  [%d thr] %s: %zu triangles (%.0f ms to load/generate)\n",
                                 options_.childThreads, name.c_str(), m->triangleCount(), msSince(t0));
                }
            }
        meshes_[name] = m;
        return m;
    }

    void emit(const Row& r) {
        std::ofstream f(options_.rowsFile, std::ios::app);
        f << csvLine(r) << '\n';
    }

    void raster(const std::string& name, Resolution res) {
        std::string why;
        const auto m = mesh(name, &why);
        Row base;
        base.scene = name, base.width = res.w, base.height = res.h, base.threads = options_.childThreads;
        if (!m) {
            base.what = "raster-gouraud";
            base.note = "skipped: " + why;
            for (char& c : base.note) if (c == ',') c = ';';
            emit(base);
            return;
        }
        base.triangles = m->triangleCount();
        const Scene scene = rasterScene(name, m);
        const int frames = plan_.frames, warmup = 2;
        const std::size_t fbBytes = std::size_t(res.w) * std::size_t(res.h) * (sizeof(Rgba8) + sizeof(float));

        RenderSettings rs;
        rs.width = res.w;
        rs.height = res.h;
        rs.threads = options_.childThreads;
        rs.shade = ShadeMode::Gouraud;
        rs.simd = !options_.scalar;

        // prism
        Framebuffer mine;
        PeakMeter meter;
        meter.start();
        const double prismMs = timeMedian(warmup, frames, [&] { raster::renderRasterInto(scene, rs, pool_, mine); });
        const std::size_t rise = meter.rise();

        if (options_.noReference) {
            std::fprintf(stderr, "  [%d thr] %-10s %4dx%-4d raster: prism %.2f ms\n", options_.childThreads,
                         name.c_str(), res.w, res.h, prismMs);
            if (fillBound(name) && plan_.phongFill) {
                rs.shade = ShadeMode::Phong;
                const double phongMs = timeMedian(warmup, frames, [&] { raster::renderRasterInto(scene, rs, pool_, mine); });
                std::fprintf(stderr, "  [%d thr] %-10s %4dx%-4d raster-phong: prism %.2f ms\n", options_.childThreads,
                             name.c_str(), res.w, res.h, phongMs);
            }
            return;
        }
        // llvmpipe
        if (!osmesa_) {
            test::OsmesaOptions oo;
            oo.readDepth = false;
            oo.glslPhong = true;  // Phong rows: llvmpipe's GLSL per-pixel twin
            osmesa_ = std::make_unique<test::OsmesaRenderer>(oo);
        }
        osmesa_->prepare(scene, rs);
        const double refMs = timeMedian(warmup, frames, [&] { osmesa_->draw(); });
        const Framebuffer ref = osmesa_->readBack();

        Row r = base;
        r.what = "raster-gouraud";
        r.prismMs = prismMs;
        r.refMs = refMs;
        const std::size_t mb = bench::meshBytes(*m);
        r.memMiB = double(mb + rise) / (1024.0 * 1024.0);
        r.memRatio = double(mb + rise) / double(mb + fbBytes);
        r.diffPct = diffPercent(mine, ref);
        emit(r);

        std::fprintf(stderr, "  [%d thr] %-10s %4dx%-4d raster: prism %.2f ms, llvmpipe %.2f ms\n",
                     options_.childThreads, name.c_str(), res.w, res.h, prismMs, refMs);

        // Per-pixel Phong (the fill-bound goal): fixed-function GL has no per-pixel lighting,
        // so the reference is llvmpipe running a GLSL program of the same per-pixel Blinn-Phong
        // (and the same texture after lighting), prepared (compiled) before timing.
        if (fillBound(name) && plan_.phongFill) {
            rs.shade = ShadeMode::Phong;
            Row p = base;
            p.what = "raster-phong";
            p.prismMs = timeMedian(warmup, frames, [&] { raster::renderRasterInto(scene, rs, pool_, mine); });
            osmesa_->prepare(scene, rs);
            p.refMs = timeMedian(warmup, frames, [&] { osmesa_->draw(); });
            p.diffPct = diffPercent(mine, osmesa_->readBack());
            p.note = "ref = llvmpipe GLSL per-pixel Blinn-Phong";
            emit(p);
            std::fprintf(stderr, "  [%d thr] %-10s %4dx%-4d raster-phong: prism %.2f ms, llvmpipe GLSL %.2f ms\n",
                         options_.childThreads, name.c_str(), res.w, res.h, p.prismMs, p.refMs);
        }
    }

    void raycast(const std::string& name, Resolution res) {
        std::string why;
        const auto m = mesh(name, &why);
        Row base;
        base.scene = name, base.width = res.w, base.height = res.h, base.threads = options_.childThreads;
        if (!m) {
            base.what = "raycast-1";
            base.note = "skipped: " + why;
            for (char& c : base.note) if (c == ',') c = ';';
            emit(base);
            return;
        }
        base.triangles = m->triangleCount();
        const Scene scene = bench::benchScene(m);
        const Mat4& model = scene.meshes[0].model;
        std::vector<Vec3> world(m->positions.size());
        for (std::size_t i = 0; i < world.size(); ++i) world[i] = transformPoint(model, m->positions[i]);
        std::vector<Vec3> corners(m->indices.size());
        for (std::size_t i = 0; i < corners.size(); ++i) corners[i] = world[m->indices[i]];

        // BVH builds: median of 3 each.
        const int threads = options_.childThreads;
        Bvh bvh;
        PeakMeter meter;
        meter.start();
        // The previous build's BVH is freed first (as before, inside the timing): the peak is
        // then one build's, not a BVH plus the next build.
        // The traversal's SIMD path: PRISM_SIMD as for the CLI (scalar|0|avx2|avx512|auto), --scalar.
        BvhBuildOptions bvhOptions;
        const char* simdEnv = std::getenv("PRISM_SIMD");
        bvhOptions.simd = options_.scalar ? SimdPath::Scalar : parseSimdPath(simdEnv ? simdEnv : "auto");
        const double prismBuild = timeMedian(0, 3, [&] {
            bvh = Bvh();
            bvh = Bvh::build(corners, pool_, bvhOptions);
        });
        const std::size_t buildRise = meter.rise();
        std::vector<double> embreeBuilds;
        std::unique_ptr<test::EmbreeMesh> embree;
        for (int i = 0; i < 3; ++i) {
            embree = std::make_unique<test::EmbreeMesh>(world, m->indices, threads);
            embreeBuilds.push_back(embree->buildSeconds() * 1e3);
        }
        const std::size_t bvhBytes = bvh.stats().bytes;

        // Primary rays, one per pixel centre, 16x16 tiles over the pool.
        const RayCamera cam(scene.camera, res.w, res.h);
        const int W = res.w, H = res.h, tilesX = (W + 15) / 16, tilesY = (H + 15) / 16;
        std::vector<float> depth(std::size_t(W) * std::size_t(H));
        std::vector<std::uint64_t> hitsPrism(std::size_t(tilesX * tilesY)), hitsRef(hitsPrism.size());
        auto forTiles = [&](const std::function<void(int, int, int, int)>& tileBody) {
            pool_.parallelFor(tilesX * tilesY, [&](int t, int) {
                const int x0 = (t % tilesX) * 16, y0 = (t / tilesX) * 16;
                tileBody(t, x0, y0, 0);
            });
        };
        const int frames = std::max(3, plan_.frames / 2);
        const double pixels = double(W) * double(H);
        const double prismMs = timeMedian(1, frames, [&] {
            forTiles([&](int t, int x0, int y0, int) {
                std::uint64_t n = 0;
                for (int y = y0; y < std::min(y0 + 16, H); ++y)
                    for (int x = x0; x < std::min(x0 + 16, W); ++x) {
                        Ray ray = cam.ray(float(x) + 0.5f, float(y) + 0.5f);
                        BvhHit h;
                        const bool hit = bvh.intersect(ray, h);
                        n += hit;
                        depth[std::size_t(y) * std::size_t(W) + std::size_t(x)] = hit ? h.t : 0.0f;
                    }
                hitsPrism[std::size_t(t)] = n;
            });
        });
        // The same rays in 4 x 2 pixel packets (Bvh::intersect8), as the Embree packets below.
        const double prism8Ms = timeMedian(1, frames, [&] {
            forTiles([&](int, int x0, int y0, int) {
                Ray rays[8];
                BvhHit hits[8];
                for (int y = y0; y < std::min(y0 + 16, H); y += 2)
                    for (int x = x0; x < std::min(x0 + 16, W); x += 4) {
                        int n = 0;
                        for (int dy = 0; dy < 2; ++dy)
                            for (int dx = 0; dx < 4; ++dx)
                                if (x + dx < W && y + dy < H)
                                    rays[n++] = cam.ray(float(x + dx) + 0.5f, float(y + dy) + 0.5f);
                        const unsigned hit = bvh.intersect8(rays, hits, n);
                        depth[std::size_t(y) * std::size_t(W) + std::size_t(x)] = hit & 1u ? hits[0].t : 0.0f;
                    }
            });
        });
        const double refMs = timeMedian(1, frames, [&] {
            forTiles([&](int t, int x0, int y0, int) {
                std::uint64_t n = 0;
                for (int y = y0; y < std::min(y0 + 16, H); ++y)
                    for (int x = x0; x < std::min(x0 + 16, W); ++x) {
                        const Ray ray = cam.ray(float(x) + 0.5f, float(y) + 0.5f);
                        BvhHit h;
                        const bool hit = embree->intersect(ray, h);
                        n += hit;
                        depth[std::size_t(y) * std::size_t(W) + std::size_t(x)] = hit ? h.t : 0.0f;
                    }
                hitsRef[std::size_t(t)] = n;
            });
        });
        const double ref8Ms = timeMedian(1, frames, [&] {
            forTiles([&](int, int x0, int y0, int) {
                Ray rays[8];
                BvhHit hits[8];
                for (int y = y0; y < std::min(y0 + 16, H); y += 2)
                    for (int x = x0; x < std::min(x0 + 16, W); x += 4) {
                        int n = 0;
                        for (int dy = 0; dy < 2; ++dy)
                            for (int dx = 0; dx < 4; ++dx)
                                if (x + dx < W && y + dy < H)
                                    rays[n++] = cam.ray(float(x + dx) + 0.5f, float(y + dy) + 0.5f);
                        embree->intersect8(rays, n, hits);
                        depth[std::size_t(y) * std::size_t(W) + std::size_t(x)] = hits[0].t;
                    }
            });
        });
        std::uint64_t np = 0, nr = 0;
        for (auto v : hitsPrism) np += v;
        for (auto v : hitsRef) nr += v;

        Row r = base;
        r.what = "raycast-1";
        r.prismMs = prismMs;
        r.refMs = refMs;
        r.prismMrays = pixels / (prismMs * 1e3);
        r.refMrays = pixels / (refMs * 1e3);
        r.note = "hits prism " + std::to_string(np) + " embree " + std::to_string(nr);
        emit(r);
        Row p = base;
        p.what = "raycast-8";
        p.prismMs = prism8Ms;
        p.refMs = ref8Ms;
        p.prismMrays = pixels / (prism8Ms * 1e3);
        p.refMrays = pixels / (ref8Ms * 1e3);
        p.note = "4x2 packets: Bvh::intersect8 vs rtcIntersect8";
        emit(p);
        Row b = base;
        b.what = "bvh-build";
        b.width = b.height = 0;
        b.prismMs = prismBuild;
        b.refMs = median(embreeBuilds);
        const std::size_t mb = bench::meshBytes(*m);
        b.memMiB = double(mb + buildRise) / (1024.0 * 1024.0);
        b.memRatio = double(mb + buildRise) / double(mb + bvhBytes);
        b.note = "BVH " + std::to_string(bvhBytes / 1024) + " KiB";
        emit(b);
        std::fprintf(stderr, "  [%d thr] %-10s %4dx%-4d raycast (%s): prism %.1f Mrays/s (x8 %.1f), embree %.1f (x8 %.1f); build %.1f vs %.1f ms\n",
                     threads, name.c_str(), W, H, simdPathName(bvh.simdPath()), r.prismMrays, p.prismMrays, r.refMrays, p.refMrays,
                     prismBuild, b.refMs);
    }

    const Options& options_;
    const Plan& plan_;
    ThreadPool pool_;
    std::map<std::string, std::shared_ptr<const Mesh>> meshes_;
    std::unique_ptr<test::OsmesaRenderer> osmesa_;
};

// ---- the parent: children per thread count, then the table ----------------------------------

std::string shellQuote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

void printTable(const std::vector<Row>& rows) {
    std::printf("\n| scene | resolution | triangles | threads | what | prism ms | reference ms | ratio | Mrays/s prism / ref | mem MiB (ratio) | diff %% |\n");
    std::printf("|---|---|---:|---:|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Row& r : rows) {
        if (r.note.rfind("skipped", 0) == 0) {
            std::printf("| %s | %dx%d | - | %d | %s | - | - | - | - | - | - | <!-- %s -->\n", r.scene.c_str(), r.width,
                        r.height, r.threads, r.what.c_str(), r.note.c_str());
            continue;
        }
        char res[32], rays[48] = "", mem[48] = "", diff[16] = "";
        if (r.width) std::snprintf(res, sizeof res, "%dx%d", r.width, r.height);
        else std::snprintf(res, sizeof res, "-");
        if (r.prismMrays > 0) std::snprintf(rays, sizeof rays, "%.1f / %.1f", r.prismMrays, r.refMrays);
        if (r.memMiB > 0) std::snprintf(mem, sizeof mem, "%.1f (%.2f)", r.memMiB, r.memRatio);
        if (r.diffPct >= 0) std::snprintf(diff, sizeof diff, "%.2f", r.diffPct);
        std::printf("| %s | %s | %zu | %d | %s | %.2f | %.2f | %.3f | %s | %s | %s |\n", r.scene.c_str(), res,
                    r.triangles, r.threads, r.what.c_str(), r.prismMs, r.refMs, r.refMs > 0 ? r.prismMs / r.refMs : 0.0,
                    rays, mem, diff);
    }
}

int runParent(const Options& o, const char* self) {
    std::vector<int> threads = o.threads;
    if (threads.empty()) threads = o.mode == Mode::Quick ? std::vector<int>{2} : std::vector<int>{1, 2};
    char tmpl[] = "/tmp/prism_bench_rowsXXXXXX";
    const int fd = mkstemp(tmpl);
    if (fd < 0) {
        std::perror("mkstemp");
        return 1;
    }
    close(fd);
    const std::string rowsFile = tmpl;
    std::string args;
    if (o.mode == Mode::Quick) args += " --quick";
    if (o.mode == Mode::Full) args += " --full";
    if (o.frames) args += " --frames " + std::to_string(o.frames);
    if (!o.only.empty()) args += " --only " + o.only;
    if (o.noReference) args += " --no-reference";
    if (o.scalar) args += " --scalar";
    if (!o.scenes.empty()) {
        std::string s;
        for (const auto& x : o.scenes) s += (s.empty() ? "" : ",") + x;
        args += " --scenes " + shellQuote(s);
    }
    std::printf("prism_bench_scenes: reference %s\n", test::osmesaRendererString().c_str());
    {
        // The issue names PLY/pond.0.ply; Debian's copy is truncated. Say so rather than skip quietly.
        std::string why;
        if (!bench::loadModel(std::string(PRISM_ASSIMP_MODELS) + "/PLY/pond.0.ply", &why))
            std::printf("prism_bench_scenes: PLY/pond.0.ply does not load (%s); the glTF2 2CylinderEngine replaces it\n",
                        why.c_str());
    }
    std::fflush(stdout);
    const auto t0 = Clock::now();
    for (int t : threads) {
        const std::string cmd = shellQuote(self) + " --child-threads " + std::to_string(t) + " --rows-file " +
                                shellQuote(rowsFile) + args;
        std::fprintf(stderr, "prism_bench_scenes: %d thread(s)\n", t);
        if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "prism_bench_scenes: the %d-thread run failed\n", t);
    }
    std::vector<Row> rows;
    std::ifstream in(rowsFile);
    std::string line;
    while (std::getline(in, line)) if (!line.empty()) rows.push_back(parseCsvLine(line));
    std::remove(rowsFile.c_str());
    std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
        if (a.what != b.what) return a.what < b.what;
        if (a.scene != b.scene) return a.scene < b.scene;
        if (a.width != b.width) return a.width < b.width;
        return a.threads < b.threads;
    });
    printTable(rows);
    for (const Row& r : rows)
        if (!r.note.empty()) std::printf("note: %s %s %dx%d %d thr: %s\n", r.scene.c_str(), r.what.c_str(), r.width, r.height, r.threads, r.note.c_str());
    struct rusage ru {};
    getrusage(RUSAGE_CHILDREN, &ru);
    std::printf("\npeak resident memory of the largest child (getrusage ru_maxrss): %.1f MiB; wall time %.0f s\n",
                double(ru.ru_maxrss) / 1024.0, msSince(t0) / 1e3);
    std::printf("mem: mesh bytes + the peak RSS rise while prism renders (or builds its BVH); ratio against mesh +\n"
                "framebuffer (colour + depth, 8 B/px) or mesh + BVH bytes. diff: pixels whose colour differs from\n"
                "llvmpipe's by more than one level.\n");
    if (!o.csv.empty()) {
        std::ofstream f(o.csv);
        f << csvHeader() << '\n';
        for (const Row& r : rows) f << csvLine(r) << '\n';
        std::printf("wrote %s\n", o.csv.c_str());
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parseOptions(argc, argv);
    try {
        if (o.childThreads > 0) {
            // Before any OSMesa context: Mesa reads these once.
            setenv("GALLIUM_DRIVER", "llvmpipe", 1);
            setenv("LP_NUM_THREADS", o.childThreads == 1 ? "0" : std::to_string(o.childThreads).c_str(), 1);
            const Plan plan = makePlan(o);
            Child(o, plan).run();
            return 0;
        }
        char self[4096];
        const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
        if (n <= 0) throw std::runtime_error("cannot read /proc/self/exe");
        self[n] = 0;
        return runParent(o, self);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "prism_bench_scenes: %s\n", e.what());
        return 1;
    }
}
