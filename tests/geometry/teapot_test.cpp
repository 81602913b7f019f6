// The Utah teapot: counts, bounds, normals at the poles, outward orientation of every patch.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "prism/geometry/teapot.h"
#include "prism/util/error.h"

using namespace prism;

namespace {

/// Moller-Trumbore: does o + t d (t > 1e-9) cross triangle abc?
bool rayHits(const Vec3d& o, const Vec3d& d, const Vec3d& a, const Vec3d& b, const Vec3d& c) {
    const Vec3d e1 = b - a, e2 = c - a, pv = cross(d, e2);
    const double det = dot(e1, pv);
    if (std::abs(det) < 1e-14) return false;
    const Vec3d tv = o - a;
    const double u = dot(tv, pv) / det;
    if (u < 0 || u > 1) return false;
    const Vec3d qv = cross(tv, e1);
    const double v = dot(d, qv) / det;
    if (v < 0 || u + v > 1) return false;
    return dot(e2, qv) / det > 1e-7;  // not the triangle the ray starts on
}

Vec3d d3(const Vec3& v) { return Vec3d(v); }

}  // namespace

TEST(Teapot, TriangleCountAndPatches) {
    const auto patches = teapotPatches();
    ASSERT_EQ(patches.size(), 32u);
    for (const auto& p : patches) EXPECT_EQ(p.points.size(), 16u);
    for (int n : {2, 4, 10}) EXPECT_EQ(teapot(n).triangleCount(), std::size_t(64 * n * n - 8 * n)) << n;
    // at n = 1 the spout's tip patches (18, 19) are flat lines between their corners: no area
    EXPECT_EQ(teapot(1).triangleCount(), 64u - 8u - 4u);
    EXPECT_EQ(teapotPartName(0), "rim");
    EXPECT_EQ(teapotPartName(31), "bottom");
    EXPECT_THROW(teapot(0), Error);
}

TEST(Teapot, BoundingBoxIsSane) {
    const Aabb b = teapot(16).bounds();
    EXPECT_NEAR(b.lo.y, 0.0, 1e-6);   // stands on y = 0
    EXPECT_NEAR(b.hi.y, 3.15, 1e-5);  // the knob's top
    EXPECT_NEAR(b.lo.z, -2.0, 0.01);  // the body's widest circle, radius 2
    EXPECT_NEAR(b.hi.z, 2.0, 0.01);
    EXPECT_NEAR(b.lo.x, -3.0, 0.05);  // the handle
    EXPECT_GT(b.hi.x, 3.2);           // the spout tip
    EXPECT_LT(b.hi.x, 3.53);
}

TEST(Teapot, NormalsAreUnitEverywhereIncludingThePoles) {
    const Mesh m = teapot(12);
    ASSERT_EQ(m.normals.size(), m.positions.size());
    ASSERT_EQ(m.uvs.size(), m.positions.size());
    for (std::size_t i = 0; i < m.normals.size(); ++i) {
        ASSERT_TRUE(isFinite(m.normals[i])) << i;
        EXPECT_NEAR(length(m.normals[i]), 1.0f, 1e-5f);
    }
    // the poles: the knob's top faces up, the bottom's centre faces down
    const auto patches = teapotPatches();
    for (int p = 20; p < 24; ++p) EXPECT_GT(evaluate(patches[std::size_t(p)], 0.5, 0.0).normal.y, 0.999) << p;
    for (int p = 28; p < 32; ++p) EXPECT_LT(evaluate(patches[std::size_t(p)], 0.5, 0.0).normal.y, -0.999) << p;
}

TEST(Teapot, FrontFacesWindCounterClockwiseAlongTheNormals) {
    const Mesh m = teapot(8);
    std::size_t agree = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const auto i0 = m.indices[3 * t], i1 = m.indices[3 * t + 1], i2 = m.indices[3 * t + 2];
        const Vec3 g = cross(m.positions[i1] - m.positions[i0], m.positions[i2] - m.positions[i0]);
        agree += dot(g, m.normals[i0] + m.normals[i1] + m.normals[i2]) > 0.0f;
    }
    EXPECT_EQ(agree, m.triangleCount());
}

namespace {
int crossings(const Mesh& m, const Vec3d& o, const Vec3d& d) {
    int hits = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t)
        hits += rayHits(o, d, d3(m.positions[m.indices[3 * t]]), d3(m.positions[m.indices[3 * t + 1]]),
                        d3(m.positions[m.indices[3 * t + 2]]));
    return hits;
}

/// Votes of a patch's triangles, cast against the whole teapot `all`: a ray from the triangle's
/// centroid along its front side crosses the surface an even number of times and one along its
/// back side an odd number when the front faces out ("out"), and the reverse when it faces in.
/// The teapot is not watertight (the lid gap, the spout's mouth), so some rays are undecided.
std::pair<int, int> orientationVotes(const Mesh& all, const BezierPatch& patch) {
    const Mesh mp = tessellate(patch, {8, 8});
    int out = 0, in = 0;
    for (std::size_t t = 0; t < mp.triangleCount(); t += 3) {
        const Vec3d a = d3(mp.positions[mp.indices[3 * t]]), b = d3(mp.positions[mp.indices[3 * t + 1]]),
                    c = d3(mp.positions[mp.indices[3 * t + 2]]);
        const Vec3d o = (a + b + c) / 3.0;
        // the CCW front side, tilted a little so rays do not graze shared edges
        const Vec3d d = normalize(normalize(cross(b - a, c - a)) + Vec3d(0.0013, 0.0007, -0.0011));
        const int front = crossings(all, o, d), back = crossings(all, o, -d);
        out += front % 2 == 0 && back % 2 == 1;
        in += front % 2 == 1 && back % 2 == 0;
    }
    return {out, in};
}
}  // namespace

TEST(Teapot, EveryPatchFacesOutwards) {
    const Mesh m = teapot(8);
    const auto patches = teapotPatches();
    for (int p = 0; p < 32; ++p) {
        const auto [out, in] = orientationVotes(m, patches[std::size_t(p)]);
        EXPECT_GE(out, 20) << "patch " << p << " (" << teapotPartName(p) << ")";
        EXPECT_LE(in, 4) << "patch " << p << " (" << teapotPartName(p) << ")";
    }
    // the test has teeth: a patch turned inside out is caught
    const auto [out, in] = orientationVotes(m, reversedU(patches[5]));
    EXPECT_LE(out, 4);
    EXPECT_GE(in, 20);
}

TEST(Teapot, MostNormalsPointAwayFromTheCentroid) {
    const Mesh m = teapot(8);
    Vec3 c(0.0f);
    for (const auto& p : m.positions) c += p;
    c = c / float(m.positions.size());
    std::size_t away = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) away += dot(m.normals[i], m.positions[i] - c) > 0.0f;
    EXPECT_GT(double(away), 0.8 * double(m.positions.size()));
}
