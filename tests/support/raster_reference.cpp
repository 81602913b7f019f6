#include "support/raster_reference.h"

#include <algorithm>
#include <cmath>

namespace prism::test {

namespace {

struct Snapped {
    long long x[3], y[3];
    long long area2;
};

Snapped snapTriangle(const RefTriangle& t) {
    Snapped s;
    for (int k = 0; k < 3; ++k) {
        s.x[k] = std::llround(double(t.p[k].x) * 256.0);
        s.y[k] = std::llround(double(t.p[k].y) * 256.0);
    }
    s.area2 = (s.x[1] - s.x[0]) * (s.y[2] - s.y[0]) - (s.x[2] - s.x[0]) * (s.y[1] - s.y[0]);
    return s;
}

/// Whether the sample (sx, sy) (fixed point) is inside the counter-clockwise triangle, edges
/// owned by the top-left rule: an edge is "top" if horizontal with the inside below it (y up),
/// "left" if the inside is to its right, i.e. it goes downwards.
bool insideCcw(const long long x[3], const long long y[3], long long sx, long long sy) {
    for (int k = 0; k < 3; ++k) {
        const long long ax = x[k], ay = y[k], bx = x[(k + 1) % 3], by = y[(k + 1) % 3];
        const long long e = (bx - ax) * (sy - ay) - (by - ay) * (sx - ax);  // > 0: left of a->b
        if (e > 0) continue;
        if (e < 0) return false;
        const bool top = by == ay && bx < ax;
        const bool left = by < ay;
        if (!(top || left)) return false;
    }
    return true;
}

template <typename F>
void forEachCovered(const RefTriangle& t, int width, int height, F&& f) {
    Snapped s = snapTriangle(t);
    if (s.area2 == 0) return;
    int order[3] = {0, 1, 2};
    if (s.area2 < 0) {
        std::swap(s.x[1], s.x[2]);
        std::swap(s.y[1], s.y[2]);
        std::swap(order[1], order[2]);
    }
    const long long minX = std::min({s.x[0], s.x[1], s.x[2]}) / 256 - 1, maxX = std::max({s.x[0], s.x[1], s.x[2]}) / 256 + 1;
    const long long minY = std::min({s.y[0], s.y[1], s.y[2]}) / 256 - 1, maxY = std::max({s.y[0], s.y[1], s.y[2]}) / 256 + 1;
    for (long long py = std::max(0LL, minY); py <= std::min<long long>(height - 1, maxY); ++py)
        for (long long px = std::max(0LL, minX); px <= std::min<long long>(width - 1, maxX); ++px) {
            const long long sx = px * 256 + 128, sy = py * 256 + 128;
            if (!insideCcw(s.x, s.y, sx, sy)) continue;
            // Barycentrics by areas, in double, for the depth.
            auto area = [](double ax, double ay, double bx, double by, double cx, double cy) {
                return (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
            };
            const double A = area(double(s.x[0]), double(s.y[0]), double(s.x[1]), double(s.y[1]), double(s.x[2]), double(s.y[2]));
            double l[3];
            for (int k = 0; k < 3; ++k) {
                const int i = (k + 1) % 3, j = (k + 2) % 3;
                l[k] = area(double(sx), double(sy), double(s.x[i]), double(s.y[i]), double(s.x[j]), double(s.y[j])) / A;
            }
            const double z = l[0] * t.p[order[0]].z + l[1] * t.p[order[1]].z + l[2] * t.p[order[2]].z;
            f(int(px), int(py), float(z));
        }
}

}  // namespace

std::vector<int> referenceCoverage(const std::vector<RefTriangle>& tris, int width, int height) {
    std::vector<int> count(std::size_t(width) * std::size_t(height), 0);
    for (const RefTriangle& t : tris)
        forEachCovered(t, width, height, [&](int x, int y, float) { ++count[std::size_t(y) * std::size_t(width) + std::size_t(x)]; });
    return count;
}

RefImage referenceRender(const std::vector<RefTriangle>& tris, int width, int height, std::uint32_t clear) {
    RefImage img;
    img.color.assign(std::size_t(width) * std::size_t(height), clear);
    img.depth.assign(img.color.size(), 1.0f);
    for (const RefTriangle& t : tris)
        forEachCovered(t, width, height, [&](int x, int y, float z) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            if (z < img.depth[i]) {
                img.depth[i] = z;
                img.color[i] = t.color;
            }
        });
    return img;
}

Camera screenCamera(int width, int height) {
    Camera c;
    c.eye = {float(width) / 2, float(height) / 2, 1};
    c.target = {float(width) / 2, float(height) / 2, 0};
    c.up = {0, 1, 0};
    c.near = 0;
    c.far = 2;
    c.orthoHalfHeight = float(height) / 2;
    return c;
}

std::shared_ptr<Mesh> meshOfTriangles(const std::vector<Vec3>& corners) {
    auto m = std::make_shared<Mesh>();
    m->positions = corners;
    for (std::uint32_t i = 0; i < corners.size(); ++i) m->indices.push_back(i);
    return m;
}

std::shared_ptr<Mesh> uvSphere(int stacks, int slices, float radius) {
    auto m = std::make_shared<Mesh>();
    for (int i = 0; i <= stacks; ++i) {
        const double theta = kPi * double(i) / stacks;  // from the north pole
        for (int j = 0; j <= slices; ++j) {
            const double phi = 2 * kPi * double(j) / slices;
            const Vec3 n{float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)), float(-std::sin(theta) * std::sin(phi))};
            m->positions.push_back(n * radius);
            m->normals.push_back(n);
            m->uvs.push_back({float(j) / float(slices), 1.0f - float(i) / float(stacks)});
        }
    }
    auto at = [&](int i, int j) { return std::uint32_t(i * (slices + 1) + j); };
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            // Counter-clockwise seen from outside.
            const std::uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
            if (i != 0) m->indices.insert(m->indices.end(), {a, b, d});
            if (i != stacks - 1) m->indices.insert(m->indices.end(), {d, b, c});
        }
    return m;
}

MeshInstance instanceOf(std::shared_ptr<const Mesh> mesh) {
    MeshInstance inst;
    inst.mesh = std::move(mesh);
    return inst;
}

}  // namespace prism::test
