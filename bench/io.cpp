// prism_bench_io -- the two ends of a render that are not the renderer (issue "End to end"):
// PNG encoding at every compression level, and model loading in MB/s, each against a reference
// measured in the same run.
//
//   build/bench/prism_bench_io [--runs N] [--only png|load]
//
// PNG: a 1920 x 1080 frame of the 100k-triangle bench sphere (bench/support/bench_meshes.h,
// what `make bench` draws) encoded by encodePng at levels 0..12, against stb_image_write (the
// encoder prism used before, at its default level 8) and libspng (zlib, its default level);
// every file decoded again and compared. Times are the encoding thread's CPU time (median of
// N), so other work on the machine moves them little.
//
// Loading: the same 100k-triangle mesh written as OBJ, binary and ASCII PLY, binary STL and
// binary glTF, each read by prism's loadMesh against references on the same bytes: for OBJ,
// tinyobjloader's parse (an independent parser, whose meshes prism's own reader reproduces:
// tests/scene/import_obj_reference_test.cpp); for glTF, tinygltf's parse; for every file,
// reading its bytes into memory (std::fread from the page cache, the least any parser does) --
// the memory speed a binary reader can approach.
// "no-normal" is prism's reader without computing vertex normals (ImportOptions::
// computeMissingNormals = false), the same work as the references; "x ref" = reference ms /
// no-normal ms (1 = as fast as the reference).
// Times are wall clock (loadMesh may use threads), median of N, files warm in the page cache.
#include <spng.h>
#include <stb/stb_image_write.h>
#include <tiny_obj_loader.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "prism/prism.h"
#include "support/bench_meshes.h"

using namespace prism;

namespace {

double threadCpuMs() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e3 + double(t.tv_nsec) * 1e-6;
}

double wallMs() {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// The median of `runs` timings of f (one untimed warm-up first).
double medianMs(int runs, const std::function<void()>& f, bool cpu) {
    f();
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) {
        const double a = cpu ? threadCpuMs() : wallMs();
        f();
        t.push_back((cpu ? threadCpuMs() : wallMs()) - a);
    }
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
}

void appendBytes(void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), std::size_t(size));
}

std::string stbPng(const Image8& img) {
    std::vector<unsigned char> rgb(img.pixels.size() * 3);
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = channel(img.pixels[i], c);
    std::string out;
    stbi_write_png_to_func(appendBytes, &out, img.width, img.height, 3, rgb.data(), img.width * 3);
    return out;
}

std::string spngPng(const Image8& img) {
    std::vector<unsigned char> rgb(img.pixels.size() * 3);
    for (std::size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = channel(img.pixels[i], c);
    spng_ctx* ctx = spng_ctx_new(SPNG_CTX_ENCODER);
    spng_set_option(ctx, SPNG_ENCODE_TO_BUFFER, 1);
    spng_ihdr ihdr{};
    ihdr.width = std::uint32_t(img.width);
    ihdr.height = std::uint32_t(img.height);
    ihdr.bit_depth = 8;
    ihdr.color_type = SPNG_COLOR_TYPE_TRUECOLOR;
    spng_set_ihdr(ctx, &ihdr);
    std::string out;
    if (spng_encode_image(ctx, rgb.data(), rgb.size(), SPNG_FMT_PNG, SPNG_ENCODE_FINALIZE) == 0) {
        std::size_t n = 0;
        int err = 0;
        void* buf = spng_get_png_buffer(ctx, &n, &err);
        if (buf) out.assign(static_cast<char*>(buf), n);
        std::free(buf);
    }
    spng_ctx_free(ctx);
    return out;
}

bool samePixels(const std::string& png, const Image8& img) {
    try {
        return decodeImage(png, "bench.png").pixels == img.pixels;
    } catch (const Error&) {
        return false;
    }
}

void benchPng(int runs) {
    auto mesh = std::make_shared<const Mesh>(bench::bumpySphere(100000));
    Scene scene = bench::benchScene(mesh);
    RenderSettings settings;
    settings.width = 1920;
    settings.height = 1080;
    Renderer renderer;
    Image frame;
    renderer.render(scene, settings, RendererKind::Raster, frame);
    const Image8 img = toImage(frame.framebuffer());
    const double raw = double(img.pixels.size()) * 3;
    std::printf("PNG encoding, 1920x1080 frame of the 100k-triangle bench sphere (%.1f MB of RGB), CPU ms, median of %d\n",
                raw / 1e6, runs);
    std::string ref;
    const double stbMs = medianMs(runs, [&] { ref = stbPng(img); }, true);
    std::string sp;
    const double spngMs = medianMs(runs, [&] { sp = spngPng(img); }, true);
    std::printf("%-22s %10s %8s %9s %9s %s\n", "encoder", "bytes", "ms", "x stb ms", "x stb KB", "pixels");
    std::printf("%-22s %10zu %8.2f %9.3f %9.3f %s\n", "stb_image_write (8)", ref.size(), stbMs, 1.0, 1.0,
                samePixels(ref, img) ? "same" : "DIFFER");
    std::printf("%-22s %10zu %8.2f %9.3f %9.3f %s\n", "libspng (zlib 6)", sp.size(), spngMs, spngMs / stbMs,
                double(sp.size()) / double(ref.size()), samePixels(sp, img) ? "same" : "DIFFER");
    for (int level = 0; level <= kMaxPngLevel; ++level) {
        std::string png;
        const double ms = medianMs(runs, [&] { png = encodePng(img, level); }, true);
        std::printf("prism encodePng %-6d %10zu %8.2f %9.3f %9.3f %s%s\n", level, png.size(), ms, ms / stbMs,
                    double(png.size()) / double(ref.size()), samePixels(png, img) ? "same" : "DIFFER",
                    level == kDefaultPngLevel ? "  (default)" : "");
    }
}

// ---- loading ------------------------------------------------------------------------------------

void put(std::string& s, const void* p, std::size_t n) { s.append(static_cast<const char*>(p), n); }

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

/// The mesh in each format (positions and triangles; normals are computed by the readers).
void writeFormats(const Mesh& m, const std::string& dir) {
    const std::size_t nv = m.positions.size(), nt = m.indices.size() / 3;
    std::string obj, plyb, plya, stl, glb;
    char line[128];
    for (const Vec3& p : m.positions) obj.append(line, std::size_t(std::snprintf(line, sizeof line, "v %.6f %.6f %.6f\n", p.x, p.y, p.z)));
    for (std::size_t t = 0; t < nt; ++t)
        obj.append(line, std::size_t(std::snprintf(line, sizeof line, "f %u %u %u\n", m.indices[3 * t] + 1, m.indices[3 * t + 1] + 1,
                                                   m.indices[3 * t + 2] + 1)));
    const std::string header = "ply\nformat %s 1.0\nelement vertex " + std::to_string(nv) +
                               "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(nt) +
                               "\nproperty list uchar int vertex_indices\nend_header\n";
    auto plyHeader = [&](const char* fmt) {
        std::string h = header;
        h.replace(h.find("%s"), 2, fmt);
        return h;
    };
    plyb = plyHeader("binary_little_endian");
    for (const Vec3& p : m.positions) put(plyb, &p.x, 12);
    for (std::size_t t = 0; t < nt; ++t) {
        const unsigned char three = 3;
        put(plyb, &three, 1);
        const std::int32_t v[3] = {std::int32_t(m.indices[3 * t]), std::int32_t(m.indices[3 * t + 1]), std::int32_t(m.indices[3 * t + 2])};
        put(plyb, v, 12);
    }
    plya = plyHeader("ascii");
    for (const Vec3& p : m.positions) plya.append(line, std::size_t(std::snprintf(line, sizeof line, "%.6f %.6f %.6f\n", p.x, p.y, p.z)));
    for (std::size_t t = 0; t < nt; ++t)
        plya.append(line, std::size_t(std::snprintf(line, sizeof line, "3 %u %u %u\n", m.indices[3 * t], m.indices[3 * t + 1], m.indices[3 * t + 2])));
    stl.assign(80, ' ');
    const std::uint32_t n32 = std::uint32_t(nt);
    put(stl, &n32, 4);
    for (std::size_t t = 0; t < nt; ++t) {
        const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        const Vec3 n = normalize(cross(b - a, c - a));
        put(stl, &n.x, 12);
        put(stl, &a.x, 12);
        put(stl, &b.x, 12);
        put(stl, &c.x, 12);
        stl.append(2, '\0');
    }
    // glTF binary: one buffer, positions then indices (uint32), one primitive.
    Vec3 lo = m.positions[0], hi = lo;
    for (const Vec3& p : m.positions) lo = min(lo, p), hi = max(hi, p);
    const std::size_t posBytes = nv * 12, idxBytes = nt * 12;
    char json[2048];
    const int jn = std::snprintf(json, sizeof json,
        R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],)"
        R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],)"
        R"("buffers":[{"byteLength":%zu}],"bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":%zu},)"
        R"({"buffer":0,"byteOffset":%zu,"byteLength":%zu}],"accessors":[{"bufferView":0,"componentType":5126,)"
        R"("count":%zu,"type":"VEC3","min":[%g,%g,%g],"max":[%g,%g,%g]},{"bufferView":1,"componentType":5125,"count":%zu,"type":"SCALAR"}]})",
        posBytes + idxBytes, posBytes, posBytes, idxBytes, nv, double(lo.x), double(lo.y), double(lo.z), double(hi.x),
        double(hi.y), double(hi.z), nt * 3);
    std::string js(json, std::size_t(jn));
    while (js.size() % 4) js.push_back(' ');
    const std::uint32_t binLen = std::uint32_t(posBytes + idxBytes);
    const std::uint32_t total = std::uint32_t(12 + 8 + js.size() + 8 + binLen);
    glb = "glTF";
    const std::uint32_t version = 2, jsLen = std::uint32_t(js.size()), jsonType = 0x4E4F534A, binType = 0x004E4942;
    put(glb, &version, 4);
    put(glb, &total, 4);
    put(glb, &jsLen, 4);
    put(glb, &jsonType, 4);
    glb += js;
    put(glb, &binLen, 4);
    put(glb, &binType, 4);
    for (const Vec3& p : m.positions) put(glb, &p.x, 12);
    put(glb, m.indices.data(), idxBytes);
    writeFile(dir + "/mesh.obj", obj);
    writeFile(dir + "/mesh_binary.ply", plyb);
    writeFile(dir + "/mesh_ascii.ply", plya);
    writeFile(dir + "/mesh.stl", stl);
    writeFile(dir + "/mesh.glb", glb);
}

std::string readAll(const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    std::string s(std::filesystem::file_size(path), '\0');
    if (f) {
        const std::size_t n = std::fread(s.data(), 1, s.size(), f);
        s.resize(n);
        std::fclose(f);
    }
    return s;
}

void benchLoad(int runs) {
    const Mesh m = bench::bumpySphere(100000);
    const std::string dir = std::string(PRISM_BINARY_DIR) + "/bench/io";
    std::filesystem::create_directories(dir);
    writeFormats(m, dir);
    std::printf("\nLoading the %zu-triangle mesh (positions and triangles; normals computed), wall ms, median of %d\n",
                m.indices.size() / 3, runs);
    std::printf("%-16s %6s %9s %7s %9s %7s | %-22s %7s %7s | %9s %7s\n", "file", "MB", "prism ms", "MB/s", "no-normal", "MB/s",
                "reference", "ms", "MB/s", "read MB/s", "x ref");
    struct Case {
        const char* file;
        const char* refName;
        std::function<void(const std::string&)> ref;  // empty: the read alone is the reference
    };
    const std::vector<Case> cases = {
        {"mesh.obj", "tinyobjloader LoadObj",
         [](const std::string& p) {
             tinyobj::attrib_t a;
             std::vector<tinyobj::shape_t> s;
             std::vector<tinyobj::material_t> mt;
             std::string w, e;
             tinyobj::LoadObj(&a, &s, &mt, &w, &e, p.c_str(), nullptr, true);
         }},
        {"mesh_binary.ply", "read into memory", {}},
        {"mesh_ascii.ply", "read into memory", {}},
        {"mesh.stl", "read into memory", {}},
        {"mesh.glb", "tinygltf LoadBinary",
         [](const std::string& p) {
             tinygltf::TinyGLTF loader;
             tinygltf::Model model;
             std::string e, w;
             if (!loader.LoadBinaryFromFile(&model, &e, &w, p)) throw Error(p + ": tinygltf: " + e);
         }},
    };
    for (const Case& c : cases) {
        const std::string path = dir + "/" + c.file;
        const double mb = double(std::filesystem::file_size(path)) / 1e6;
        std::size_t tris = 0;
        const double prismMs = medianMs(runs, [&] { tris = loadMesh(path).triangleCount(); }, false);
        ImportOptions parseOnly;
        parseOnly.computeMissingNormals = false;
        const double parseMs = medianMs(runs, [&] { (void)loadMesh(path, parseOnly); }, false);
        const double readMs = medianMs(runs, [&] { (void)readAll(path); }, false);
        const double refMs = c.ref ? medianMs(runs, [&] { c.ref(path); }, false) : readMs;
        std::printf("%-16s %6.2f %9.2f %7.1f %9.2f %7.1f | %-22s %7.2f %7.1f | %9.1f %7.3f%s\n", c.file, mb, prismMs,
                    mb / prismMs * 1e3, parseMs, mb / parseMs * 1e3, c.refName, refMs, mb / refMs * 1e3, mb / readMs * 1e3, refMs / parseMs,
                    tris * 3 == m.indices.size() ? "" : "  (triangle count differs)");
    }
}

}  // namespace

int main(int argc, char** argv) {
    int runs = 7;
    std::string only;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--runs" && i + 1 < argc) runs = std::max(1, std::atoi(argv[++i]));
        else if (a == "--only" && i + 1 < argc) only = argv[++i];
        else {
            std::fprintf(stderr, "usage: %s [--runs N] [--only png|load]\n", argv[0]);
            return 2;
        }
    }
    try {
        if (only.empty() || only == "png") benchPng(runs);
        if (only.empty() || only == "load") benchLoad(runs);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "prism_bench_io: %s\n", e.what());
        return 1;
    }
    return 0;
}
