// Single-primitive intersections against closed-form answers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "prism/raycast/intersect.h"

using namespace prism;

namespace {
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

Ray makeRay(Vec3 o, Vec3 d, float tMin = 0.0f, float tMax = kInf) {
    Ray r;
    r.origin = o;
    r.dir = d;
    r.tMin = tMin;
    r.tMax = tMax;
    return r;
}
void expectNear(const Vec3& a, const Vec3& b, float tol) {
    EXPECT_NEAR(a.x, b.x, tol);
    EXPECT_NEAR(a.y, b.y, tol);
    EXPECT_NEAR(a.z, b.z, tol);
}
}  // namespace

TEST(RayValidity, RejectsNaNInfAndZeroDirection) {
    EXPECT_TRUE(validRay(makeRay({0, 0, 0}, {0, 0, -1})));
    EXPECT_FALSE(validRay(makeRay({0, 0, 0}, {0, 0, 0})));
    EXPECT_FALSE(validRay(makeRay({kNaN, 0, 0}, {0, 0, -1})));
    EXPECT_FALSE(validRay(makeRay({0, 0, 0}, {0, kNaN, -1})));
    EXPECT_FALSE(validRay(makeRay({0, kInf, 0}, {0, 0, -1})));
    EXPECT_FALSE(validRay(makeRay({0, 0, 0}, {0, 0, -1}, 2.0f, 1.0f)));
    EXPECT_FALSE(validRay(makeRay({0, 0, 0}, {0, 0, -1}, 0.0f, kNaN)));
    // Every primitive rejects them.
    for (const Ray& r : {makeRay({0, 0, 5}, {0, 0, 0}), makeRay({0, 0, 5}, {kNaN, 0, -1}), makeRay({kNaN, 0, 5}, {0, 0, -1})}) {
        EXPECT_FALSE(intersectSphere(r, {0, 0, 0}, 1));
        EXPECT_FALSE(intersectPlane(r, {0, 0, 0}, {0, 0, 1}));
        EXPECT_FALSE(intersectDisk(r, {0, 0, 0}, {0, 0, 1}, 2));
        EXPECT_FALSE(intersectSquare(r, {0, 0, 0}, {0, 0, 1}, 2));
        EXPECT_FALSE(intersectTriangle(r, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
        EXPECT_FALSE(mollerTrumbore(r, {-1, -1, 0}, {1, -1, 0}, {0, 1, 0}));
        EXPECT_FALSE(intersectBox(r, Aabb{{-1, -1, -1}, {1, 1, 1}}));
    }
}

TEST(Sphere, HeadOnFromOutside) {
    const auto h = intersectSphere(makeRay({0, 0, 5}, {0, 0, -1}), {0, 0, 0}, 1);
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 4.0f);
    expectNear(h->point, {0, 0, 1}, 1e-6f);
    expectNear(h->geometricNormal, {0, 0, 1}, 1e-6f);
    expectNear(h->shadingNormal, {0, 0, 1}, 1e-6f);
    // (0,0,1): theta = pi + atan2(0, 1) = pi -> s = 0.5 (uvSphere faces +z there); equator -> t = 0.5.
    EXPECT_NEAR(h->uv.x, 0.5f, 1e-6f);
    EXPECT_NEAR(h->uv.y, 0.5f, 1e-6f);
}

TEST(Sphere, RootsAndStableFormula) {
    const SphereRoots r = sphereRoots(makeRay({0, 0, 5}, {0, 0, -2}), {0, 0, 0}, 1);
    EXPECT_DOUBLE_EQ(r.a, 4.0);
    EXPECT_DOUBLE_EQ(r.b, -20.0);
    EXPECT_DOUBLE_EQ(r.c, 24.0);
    EXPECT_DOUBLE_EQ(r.discriminant, 400.0 - 4.0 * 4.0 * 24.0);
    EXPECT_DOUBLE_EQ(r.t0, 2.0);
    EXPECT_DOUBLE_EQ(r.t1, 3.0);
    // Far away: b^2 - 4ac in float would cancel catastrophically; t stays accurate.
    const auto h = intersectSphere(makeRay({0, 0, 1e6f}, {0, 0, -1}), {0, 0, 0}, 1);
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 1e6f - 1.0f);
}

TEST(Sphere, OriginInsideTakesFarRoot) {
    const auto h = intersectSphere(makeRay({0, 0, 0.5f}, {0, 0, 1}), {0, 0, 0}, 2);
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 1.5f);
    expectNear(h->geometricNormal, {0, 0, 1}, 1e-6f);  // outwards, even seen from inside
}

TEST(Sphere, BehindMissesAndTRangeRespected) {
    EXPECT_FALSE(intersectSphere(makeRay({0, 0, 5}, {0, 0, 1}), {0, 0, 0}, 1));
    EXPECT_FALSE(intersectSphere(makeRay({0, 0, 5}, {0, 0, -1}, 0, 3.9f), {0, 0, 0}, 1));
    const auto far = intersectSphere(makeRay({0, 0, 5}, {0, 0, -1}, 4.5f), {0, 0, 0}, 1);
    ASSERT_TRUE(far);
    EXPECT_FLOAT_EQ(far->t, 6.0f);
    EXPECT_FALSE(intersectSphere(makeRay({0, 2, 5}, {0, 0, -1}), {0, 0, 0}, 1));  // misses
}

TEST(Sphere, GrazingRayTouches) {
    // Tangent at (0, 1, 0): a double root.
    const auto h = intersectSphere(makeRay({0, 1, 5}, {0, 0, -1}), {0, 0, 0}, 1);
    ASSERT_TRUE(h);
    EXPECT_NEAR(h->t, 5.0f, 1e-4f);
    EXPECT_FALSE(intersectSphere(makeRay({0, 1.0001f, 5}, {0, 0, -1}), {0, 0, 0}, 1));
}

TEST(Sphere, HugeAndTinyScales) {
    for (float s : {1e-6f, 1e-3f, 1.0f, 1e3f, 1e6f}) {
        const auto h = intersectSphere(makeRay({0.3f * s, 0.2f * s, 10 * s}, {0, 0, -1}), {0, 0, 0}, s);
        ASSERT_TRUE(h) << s;
        const float z = std::sqrt(1.0f - 0.09f - 0.04f) * s;
        EXPECT_NEAR(h->t, 10 * s - z, 1e-6f * 10 * s) << s;
        EXPECT_NEAR(length(h->point), s, 1e-6f * s) << s;
    }
}

TEST(Sphere, UvPoles) {
    const auto north = intersectSphere(makeRay({0, 5, 0}, {0, -1, 0}), {0, 0, 0}, 1);
    ASSERT_TRUE(north);
    EXPECT_NEAR(north->uv.y, 1.0f, 1e-6f);
    const auto east = intersectSphere(makeRay({5, 0, 0}, {-1, 0, 0}), {0, 0, 0}, 1);
    ASSERT_TRUE(east);
    EXPECT_NEAR(east->uv.x, 0.75f, 1e-6f);  // +x: theta = pi + atan2(1, 0) = 3pi/2
    EXPECT_NEAR(east->uv.y, 0.5f, 1e-6f);
    // -z is the seam, s = 0 (uvSphere's first column).
    const auto back = intersectSphere(makeRay({0, 0, -5}, {0, 0, 1}), {0, 0, 0}, 1);
    ASSERT_TRUE(back);
    EXPECT_NEAR(back->uv.x, 0.0f, 1e-6f);
}

TEST(Plane, InfinitePlane) {
    const auto h = intersectPlane(makeRay({1, 5, 2}, {0, -2, 0}), {0, 1, 0}, {0, 3, 0});
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->t, 2.0f);
    expectNear(h->point, {1, 1, 2}, 1e-6f);
    expectNear(h->geometricNormal, {0, 1, 0}, 1e-6f);
    // Parallel rays miss, even inside the plane; behind misses.
    EXPECT_FALSE(intersectPlane(makeRay({0, 5, 0}, {1, 0, 0}), {0, 1, 0}, {0, 1, 0}));
    EXPECT_FALSE(intersectPlane(makeRay({0, 1, 0}, {1, 0, 0}), {0, 1, 0}, {0, 1, 0}));
    EXPECT_FALSE(intersectPlane(makeRay({0, 5, 0}, {0, 1, 0}), {0, 1, 0}, {0, 1, 0}));
    // From below too (two-sided), normal unchanged.
    const auto below = intersectPlane(makeRay({0, -3, 0}, {0, 1, 0}), {0, 1, 0}, {0, 1, 0});
    ASSERT_TRUE(below);
    expectNear(below->geometricNormal, {0, 1, 0}, 1e-6f);
}

TEST(Plane, FrameIsOrthonormalAndRightHanded) {
    std::mt19937 rng(3);
    std::normal_distribution<float> g;
    for (int i = 0; i < 100; ++i) {
        const Vec3 n = normalize(Vec3(g(rng), g(rng), g(rng)));
        const PlaneFrame f = planeFrame(n);
        EXPECT_NEAR(dot(f.tangent, f.bitangent), 0.0f, 1e-6f);
        EXPECT_NEAR(dot(f.tangent, n), 0.0f, 1e-6f);
        EXPECT_NEAR(length(f.tangent), 1.0f, 1e-6f);
        expectNear(cross(f.tangent, f.bitangent), n, 1e-5f);
    }
}

TEST(Plane, DiskSquareRectangle) {
    const Ray down = makeRay({0.5f, 5, 0.5f}, {0, -1, 0});
    EXPECT_TRUE(intersectDisk(down, {0, 0, 0}, {0, 1, 0}, 1));
    EXPECT_FALSE(intersectDisk(down, {0, 0, 0}, {0, 1, 0}, 0.7f));  // |(0.5, 0.5)| = 0.707
    EXPECT_TRUE(intersectSquare(down, {0, 0, 0}, {0, 1, 0}, 0.6f));
    EXPECT_FALSE(intersectSquare(down, {0, 0, 0}, {0, 1, 0}, 0.4f));
    const auto r = intersectRectangle(down, {0, 0, 0}, {1, 0, 0}, {0, 0, -2});
    ASSERT_TRUE(r);
    EXPECT_FLOAT_EQ(r->t, 5.0f);
    EXPECT_NEAR(r->uv.x, 0.75f, 1e-6f);   // s = 0.5
    EXPECT_NEAR(r->uv.y, 0.375f, 1e-6f);  // r = 0.5 / -2 = -0.25
    expectNear(r->geometricNormal, normalize(cross(Vec3(1, 0, 0), Vec3(0, 0, -2))), 1e-6f);
    EXPECT_FALSE(intersectRectangle(makeRay({1.5f, 5, 0}, {0, -1, 0}), {0, 0, 0}, {1, 0, 0}, {0, 0, -2}));
    // The square's uv covers [0, 1]^2: its centre is (0.5, 0.5).
    const auto c = intersectSquare(makeRay({0, 5, 0}, {0, -1, 0}), {0, 0, 0}, {0, 1, 0}, 3);
    ASSERT_TRUE(c);
    EXPECT_NEAR(c->uv.x, 0.5f, 1e-6f);
    EXPECT_NEAR(c->uv.y, 0.5f, 1e-6f);
}

TEST(Triangle, ClosedFormHitBarycentricsUvNormals) {
    const Vec3 p0{0, 0, 0}, p1{2, 0, 0}, p2{0, 2, 0};
    const Vec3 normals[3] = {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
    const Vec2 uvs[3] = {{0, 0}, {1, 0}, {0, 1}};
    for (TriangleTest test : {TriangleTest::Watertight, TriangleTest::MollerTrumbore}) {
        const auto h = intersectTriangle(makeRay({0.5f, 0.5f, 3}, {0, 0, -1}), p0, p1, p2, normals, uvs, test);
        ASSERT_TRUE(h);
        EXPECT_FLOAT_EQ(h->t, 3.0f);
        EXPECT_NEAR(h->b1, 0.25f, 1e-6f);
        EXPECT_NEAR(h->b2, 0.25f, 1e-6f);
        expectNear(h->point, {0.5f, 0.5f, 0}, 1e-6f);
        expectNear(h->geometricNormal, {0, 0, 1}, 1e-6f);
        expectNear(h->shadingNormal, normalize(Vec3(0.25f, 0.25f, 1)), 1e-6f);
        EXPECT_NEAR(h->uv.x, 0.25f, 1e-6f);
        EXPECT_NEAR(h->uv.y, 0.25f, 1e-6f);
        // From behind: still hit (no culling), geometric normal unchanged.
        const auto b = intersectTriangle(makeRay({0.5f, 0.5f, -3}, {0, 0, 1}), p0, p1, p2, nullptr, nullptr, test);
        ASSERT_TRUE(b);
        expectNear(b->geometricNormal, {0, 0, 1}, 1e-6f);
        // Outside, parallel, behind, beyond tMax.
        EXPECT_FALSE(intersectTriangle(makeRay({1.5f, 1.5f, 3}, {0, 0, -1}), p0, p1, p2, nullptr, nullptr, test));
        EXPECT_FALSE(intersectTriangle(makeRay({0.5f, 0.5f, 0}, {1, 0, 0}), p0, p1, p2, nullptr, nullptr, test));
        EXPECT_FALSE(intersectTriangle(makeRay({0.5f, 0.5f, 3}, {0, 0, 1}), p0, p1, p2, nullptr, nullptr, test));
        EXPECT_FALSE(intersectTriangle(makeRay({0.5f, 0.5f, 3}, {0, 0, -1}, 0, 2.9f), p0, p1, p2, nullptr, nullptr, test));
    }
}

TEST(Triangle, DegenerateTrianglesMiss) {
    EXPECT_FALSE(intersectTriangle(makeRay({0.5f, 0, 3}, {0, 0, -1}), {0, 0, 0}, {1, 0, 0}, {2, 0, 0}));
    EXPECT_FALSE(intersectTriangle(makeRay({0, 0, 3}, {0, 0, -1}), {0, 0, 0}, {0, 0, 0}, {0, 0, 0}));
}

TEST(Triangle, WatertightAgreesWithMollerTrumboreAwayFromEdges) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(-1, 1);
    int agree = 0, total = 0, hits = 0;
    for (int i = 0; i < 20000; ++i) {
        const Vec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng)), p2(u(rng), u(rng), u(rng));
        const Ray r = makeRay({u(rng) * 3, u(rng) * 3, 4}, {u(rng) * 0.3f, u(rng) * 0.3f, -1});
        const auto a = intersectWatertight(r, p0, p1, p2);
        const auto b = mollerTrumbore(r, p0, p1, p2);
        ++total;
        if (a.has_value() == b.has_value()) ++agree;
        if (a && b) {
            ++hits;
            EXPECT_NEAR(a->t, b->t, 1e-4f * std::abs(b->t));
            EXPECT_NEAR(a->u, b->u, 1e-3f);
            EXPECT_NEAR(a->v, b->v, 1e-3f);
        }
    }
    EXPECT_GE(agree, total - 5);
    EXPECT_GT(hits, 100);
}

TEST(Triangle, SharedEdgeAndVertexNeverSlipThrough) {
    // A quad split along its diagonal, and a fan of 8 triangles around a vertex: rays exactly
    // through the shared diagonal / centre vertex hit at least one triangle.
    const Vec3 a{-1, -1, 0}, b{1, -1, 0}, c{1, 1, 0}, d{-1, 1, 0};
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-0.999f, 0.999f);
    for (int i = 0; i < 5000; ++i) {
        const float s = u(rng);
        const Vec3 onEdge(s, s, 0);
        const Vec3 o(u(rng) * 5, u(rng) * 5, 3 + u(rng));
        const Ray r = makeRay(o, onEdge - o);
        const bool h1 = intersectWatertight(r, a, b, c).has_value();
        const bool h2 = intersectWatertight(r, a, c, d).has_value();
        EXPECT_TRUE(h1 || h2) << i;
    }
    std::vector<Vec3> ring;
    for (int k = 0; k < 8; ++k) ring.push_back({std::cos(float(k) * 0.785398f), std::sin(float(k) * 0.785398f), 0.1f * float(k % 3)});
    const Vec3 centre{0.013f, -0.021f, 0.05f};
    for (int i = 0; i < 2000; ++i) {
        const Vec3 o(u(rng) * 5, u(rng) * 5, 3);
        const Ray r = makeRay(o, centre - o);
        int count = 0;
        for (int k = 0; k < 8; ++k) count += intersectWatertight(r, centre, ring[std::size_t(k)], ring[std::size_t((k + 1) % 8)]).has_value();
        EXPECT_GE(count, 1) << i;
    }
}

TEST(Triangle, HugeAndTinyScales) {
    for (float s : {1e-6f, 1e-3f, 1.0f, 1e3f, 1e6f}) {
        const Vec3 p0 = Vec3(-1, -1, -5) * s, p1 = Vec3(1, -1, -5) * s, p2 = Vec3(0, 1, -5) * s;
        const auto h = intersectTriangle(makeRay({0.1f * s, 0.2f * s, 0}, {0, 0, -1}), p0, p1, p2);
        ASSERT_TRUE(h) << s;
        EXPECT_NEAR(h->t, 5 * s, 1e-6f * 5 * s);
        EXPECT_NEAR(h->point.x, 0.1f * s, 1e-6f * s);
    }
}

TEST(Box, SlabsClosedFormAndEdgeCases) {
    const Aabb box{{-1, -1, -1}, {1, 1, 1}};
    const auto h = intersectBox(makeRay({0, 0, 5}, {0, 0, -1}), box);
    ASSERT_TRUE(h);
    EXPECT_FLOAT_EQ(h->x, 4.0f);
    EXPECT_NEAR(h->y, 6.0f, 1e-5f);
    // Inside: enters at tMin.
    const auto in = intersectBox(makeRay({0, 0, 0}, {1, 0, 0}), box);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->x, 0.0f);
    EXPECT_FALSE(intersectBox(makeRay({0, 2, 5}, {0, 0, -1}), box));
    EXPECT_FALSE(intersectBox(makeRay({0, 0, 5}, {0, 0, 1}), box));
    // Parallel to a slab, origin on its plane: touching counts.
    EXPECT_TRUE(intersectBox(makeRay({1, 0, 5}, {0, 0, -1}), box));
    // Grazing along an edge.
    EXPECT_TRUE(intersectBox(makeRay({1, 1, 5}, {0, 0, -1}), box));
    // A flat box (a plane-aligned triangle's) is still hit.
    EXPECT_TRUE(intersectBox(makeRay({0.5f, 0.5f, 5}, {0, 0, -1}), Aabb{{0, 0, 0}, {1, 1, 0}}));
}
