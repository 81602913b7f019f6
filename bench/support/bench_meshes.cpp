#include "support/bench_meshes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "prism/geometry/normals.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"

namespace prism::bench {

namespace {

constexpr float kPiF = 3.14159265358979f;

/// The numbers of a JS array literal of arrays, "[[1.3,0.1,2.5],[...]...]", flattened.
std::vector<double> parseNumberArray(const std::string& text, std::size_t begin, std::size_t end) {
    std::vector<double> out;
    const char* p = text.c_str() + begin;
    const char* stop = text.c_str() + end;
    while (p < stop) {
        if ((*p >= '0' && *p <= '9') || *p == '-' || *p == '.') {
            char* next = nullptr;
            const double v = std::strtod(p, &next);
            if (next == p) {  // a lone '-' or '.', e.g. "exports."
                ++p;
                continue;
            }
            out.push_back(v);
            p = next;
        } else {
            ++p;
        }
    }
    return out;
}

void writePly(const std::string& path, const Mesh& m) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp);
        f << "ply\nformat ascii 1.0\ncomment Stanford bunny, from the npm package bunny\n";
        f << "element vertex " << m.positions.size() << "\nproperty float x\nproperty float y\nproperty float z\n";
        f << "element face " << m.triangleCount() << "\nproperty list uchar int vertex_indices\nend_header\n";
        for (const Vec3& p : m.positions) f << p.x << ' ' << p.y << ' ' << p.z << '\n';
        for (std::size_t t = 0; t < m.triangleCount(); ++t)
            f << "3 " << m.indices[3 * t] << ' ' << m.indices[3 * t + 1] << ' ' << m.indices[3 * t + 2] << '\n';
        if (!f) throw Error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, path);
}

/// Six times the signed volume: > 0 when the triangles wind counter-clockwise seen from outside.
double signedVolume6(const Mesh& m) {
    double v = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const Vec3& a = m.positions[m.indices[3 * t]];
        const Vec3& b = m.positions[m.indices[3 * t + 1]];
        const Vec3& c = m.positions[m.indices[3 * t + 2]];
        v += double(dot(a, cross(b, c)));
    }
    return v;
}

}  // namespace

Mesh bumpySphere(std::size_t triangles) {
    // 2 s (k - 1) triangles with s = 2 k: k ~ sqrt(n / 4).
    const int stacks = std::max(3, int(std::lround(std::sqrt(double(triangles) / 4.0))) + 1);
    const int slices = 2 * (stacks - 1);
    Mesh m;
    auto radius = [](float theta, float phi) { return 1.0f + 0.05f * std::sin(7 * theta) * std::sin(5 * phi); };
    m.positions.push_back({0, 1, 0});  // north pole
    for (int k = 1; k < stacks; ++k) {
        const float phi = kPiF * float(k) / float(stacks);
        for (int s = 0; s < slices; ++s) {
            const float theta = 2 * kPiF * float(s) / float(slices);
            const float r = radius(theta, phi);
            m.positions.push_back({r * std::sin(phi) * std::sin(theta), r * std::cos(phi), r * std::sin(phi) * std::cos(theta)});
        }
    }
    m.positions.push_back({0, -1, 0});  // south pole
    const auto ring = [&](int k, int s) { return std::uint32_t(1 + (k - 1) * slices + (s % slices)); };
    const std::uint32_t south = std::uint32_t(m.positions.size() - 1);
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) { m.indices.insert(m.indices.end(), {a, b, c}); };
    for (int s = 0; s < slices; ++s) tri(0, ring(1, s), ring(1, s + 1));
    for (int k = 1; k + 1 < stacks; ++k)
        for (int s = 0; s < slices; ++s) {
            tri(ring(k, s), ring(k + 1, s), ring(k + 1, s + 1));
            tri(ring(k, s), ring(k + 1, s + 1), ring(k, s + 1));
        }
    for (int s = 0; s < slices; ++s) tri(ring(stacks - 1, s), south, ring(stacks - 1, s + 1));
    computeVertexNormals(m, NormalWeighting::Area, false);
    return m;
}

Mesh flatQuad(int quads) {
    Mesh m;
    for (int j = 0; j <= quads; ++j)
        for (int i = 0; i <= quads; ++i) {
            m.positions.push_back({-1 + 2 * float(i) / float(quads), -1 + 2 * float(j) / float(quads), 0});
            m.normals.push_back({0, 0, 1});
        }
    for (int j = 0; j < quads; ++j)
        for (int i = 0; i < quads; ++i) {
            const std::uint32_t a = std::uint32_t(j * (quads + 1) + i), b = a + 1, c = a + std::uint32_t(quads + 1), d = c + 1;
            m.indices.insert(m.indices.end(), {a, b, d, a, d, c});
        }
    return m;
}

std::optional<Mesh> loadBunny(const std::string& binaryDir, std::string* why) {
    const std::string dir = binaryDir + "/assets";
    const std::string ply = dir + "/bunny.ply";
    const std::string js = dir + "/node_modules/bunny/index.js";
    try {
        if (!std::filesystem::exists(ply)) {
            std::ifstream f(js);
            if (!f) {
                if (why) *why = js + " not found (scripts/install-deps.sh --bench installs it)";
                return std::nullopt;
            }
            std::stringstream ss;
            ss << f.rdbuf();
            const std::string text = ss.str();
            const std::size_t pos = text.find("positions"), cells = text.find("cells");
            if (pos == std::string::npos || cells == std::string::npos) {
                if (why) *why = js + ": no positions/cells exports";
                return std::nullopt;
            }
            const std::vector<double> p =
                parseNumberArray(text, text.find('=', pos) + 1, pos < cells ? cells : text.size());
            const std::vector<double> c =
                parseNumberArray(text, text.find('=', cells) + 1, cells < pos ? pos : text.size());
            Mesh m;
            for (std::size_t i = 0; i + 2 < p.size(); i += 3) m.positions.push_back({float(p[i]), float(p[i + 1]), float(p[i + 2])});
            for (double v : c) m.indices.push_back(std::uint32_t(v));
            // The package's winding: make it counter-clockwise seen from outside.
            if (signedVolume6(m) < 0)
                for (std::size_t t = 0; t < m.triangleCount(); ++t) std::swap(m.indices[3 * t + 1], m.indices[3 * t + 2]);
            writePly(ply, m);
        }
        return loadMesh(ply);
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return std::nullopt;
    }
}

std::optional<Mesh> loadModel(const std::string& path, std::string* why) {
    try {
        return loadMesh(path);
    } catch (const std::exception& e) {
        if (why) *why = e.what();
        return std::nullopt;
    }
}

Scene benchScene(std::shared_ptr<const Mesh> mesh) {
    Scene s;
    const Aabb box = mesh->bounds();
    const Vec3 centre = (box.lo + box.hi) * 0.5f;
    const float radius = 0.5f * length(box.hi - box.lo);
    MeshInstance inst;
    inst.mesh = std::move(mesh);
    // Centre at the origin, bounding sphere radius 1.
    inst.model = scale(Vec3(1.0f / radius)) * translate(-centre);
    s.meshes.push_back(inst);
    s.camera.fovy = 40;
    s.camera.eye = {0, 0, 1.0f / std::sin(20.0f * kPiF / 180.0f) * 1.05f};
    s.camera.target = {0, 0, 0};
    s.camera.near = 0.5f;
    s.camera.far = 10;
    Light l;
    l.position = {2, 2, 4, 1};
    l.constantAttenuation = 0.5f;
    l.linearAttenuation = 0.1f;
    l.quadraticAttenuation = 0.02f;
    s.lights = {l};
    s.materials[0].diffuse = {0.7f, 0.6f, 0.5f};
    s.materials[0].specular = {0.6f, 0.6f, 0.6f};
    s.materials[0].shininess = 32;
    s.background = {0.1f, 0.1f, 0.15f};
    return s;
}

Scene fillScene(int quads) {
    Scene s = benchScene(std::make_shared<const Mesh>(flatQuad(quads)));
    // A screen-filling square: the camera close enough that [-1, 1]^2 overfills the view.
    s.meshes[0].model = scale(Vec3(1.0f));
    s.camera.eye = {0, 0, 1.2f};
    return s;
}

std::size_t meshBytes(const Mesh& m) {
    return m.positions.size() * sizeof(Vec3) + m.normals.size() * sizeof(Vec3) + m.uvs.size() * sizeof(Vec2) +
           m.colors.size() * sizeof(Vec3) + m.indices.size() * sizeof(std::uint32_t) +
           m.materialIds.size() * sizeof(std::int32_t);
}

}  // namespace prism::bench
