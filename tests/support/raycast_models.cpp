#include "support/raycast_models.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace prism::test {

Mesh loadAsciiPly(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    std::string line;
    std::getline(in, line);
    if (line.rfind("ply", 0) != 0) throw std::runtime_error(path + ": not a PLY file");
    std::size_t vertexCount = 0, faceCount = 0;
    std::vector<std::string> vprops;
    std::string element;
    while (std::getline(in, line)) {
        std::istringstream s(line);
        std::string word;
        s >> word;
        if (word == "format") {
            std::string f;
            s >> f;
            if (f != "ascii") throw std::runtime_error(path + ": only ASCII PLY is supported here");
        } else if (word == "element") {
            s >> element;
            std::size_t n = 0;
            s >> n;
            if (element == "vertex") vertexCount = n;
            else if (element == "face") faceCount = n;
        } else if (word == "property" && element == "vertex") {
            std::string type, name;
            s >> type >> name;
            vprops.push_back(name);
        } else if (word == "end_header") {
            break;
        }
    }
    auto col = [&](const char* name) {
        for (std::size_t i = 0; i < vprops.size(); ++i)
            if (vprops[i] == name) return int(i);
        return -1;
    };
    const int ix = col("x"), iy = col("y"), iz = col("z"), inx = col("nx"), iny = col("ny"), inz = col("nz");
    const int is = col("s") >= 0 ? col("s") : col("u"), it = col("t") >= 0 ? col("t") : col("v");
    if (ix < 0 || iy < 0 || iz < 0) throw std::runtime_error(path + ": no vertex positions");
    Mesh m;
    std::vector<float> row(vprops.size());
    for (std::size_t v = 0; v < vertexCount; ++v) {
        for (float& f : row)
            if (!(in >> f)) throw std::runtime_error(path + ": truncated vertex list");
        m.positions.push_back({row[std::size_t(ix)], row[std::size_t(iy)], row[std::size_t(iz)]});
        if (inx >= 0 && iny >= 0 && inz >= 0) m.normals.push_back({row[std::size_t(inx)], row[std::size_t(iny)], row[std::size_t(inz)]});
        if (is >= 0 && it >= 0) m.uvs.push_back({row[std::size_t(is)], row[std::size_t(it)]});
    }
    for (std::size_t f = 0; f < faceCount; ++f) {
        std::size_t n = 0;
        if (!(in >> n)) throw std::runtime_error(path + ": truncated face list");
        std::vector<std::uint32_t> idx(n);
        for (auto& i : idx) in >> i;
        for (std::size_t k = 1; k + 1 < n; ++k) {
            m.indices.push_back(idx[0]);
            m.indices.push_back(idx[k]);
            m.indices.push_back(idx[k + 1]);
        }
    }
    return m;
}

Mesh closedCube() {
    Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : -1.0f});
    // Each face as a quad a, b, c, d counter-clockwise from outside.
    const std::uint32_t quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& q : quads)
        for (std::uint32_t t : {q[0], q[1], q[2], q[0], q[2], q[3]}) m.indices.push_back(t);
    return m;
}

Mesh closedSphere(int slices, int stacks, float bump) {
    Mesh m;
    auto radius = [&](double theta, double phi) { return 1.0 + bump * std::sin(7.0 * theta) * std::sin(5.0 * phi); };
    m.positions.push_back({0, 1, 0});  // north pole
    for (int j = 1; j < stacks; ++j) {
        const double phi = kPi * j / stacks;
        for (int i = 0; i < slices; ++i) {
            const double theta = 2.0 * kPi * i / slices;
            const double r = radius(theta, phi);
            m.positions.push_back({float(r * std::sin(phi) * std::cos(theta)), float(r * std::cos(phi)),
                                   float(-r * std::sin(phi) * std::sin(theta))});
        }
    }
    m.positions.push_back({0, -1, 0});  // south pole
    const auto ring = [&](int j, int i) { return std::uint32_t(1 + (j - 1) * slices + (i % slices)); };
    const auto south = std::uint32_t(m.positions.size() - 1);
    for (int i = 0; i < slices; ++i) {
        for (std::uint32_t t : {0u, ring(1, i), ring(1, i + 1)}) m.indices.push_back(t);
        for (int j = 1; j + 1 < stacks; ++j)
            for (std::uint32_t t : {ring(j, i), ring(j + 1, i), ring(j + 1, i + 1), ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)})
                m.indices.push_back(t);
        for (std::uint32_t t : {ring(stacks - 1, i), south, ring(stacks - 1, i + 1)}) m.indices.push_back(t);
    }
    return m;
}

std::vector<Vec3> corners(const Mesh& mesh) {
    std::vector<Vec3> c;
    c.reserve(mesh.indices.size());
    for (std::uint32_t i : mesh.indices) c.push_back(mesh.positions[i]);
    return c;
}

}  // namespace prism::test
