// The BVH's SIMD paths (scalar, AVX2, AVX-512: raycast/kernels.h compiled three times) give the
// same hits, bit for bit: closest hits, any hits and packets, on triangle soups and on a closed
// mesh hit through its shared edges and vertices (where the watertight test falls back to double).
// The paths the CPU lacks are skipped; choosing one is an error, not a fallback.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "prism/raycast/bvh.h"
#include "prism/raycast/intersect.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"
#include "support/raycast_models.h"

using namespace prism;

namespace {

const SimdPath kPaths[] = {SimdPath::Scalar, SimdPath::Avx2, SimdPath::Avx512};

std::vector<Vec3> soup(std::mt19937& rng, int count, float spread, float size) {
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<Vec3> c;
    for (int i = 0; i < count; ++i) {
        const Vec3 centre(u(rng) * spread, u(rng) * spread, u(rng) * spread);
        const float s = size * (0.05f + std::abs(u(rng)));
        for (int k = 0; k < 3; ++k) c.push_back(centre + Vec3(u(rng), u(rng), u(rng)) * s);
    }
    return c;
}

std::vector<Vec3> cornersOf(const Mesh& m) {
    std::vector<Vec3> c;
    for (std::uint32_t i : m.indices) c.push_back(m.positions[i]);
    return c;
}

/// Everything a path answers for `rays`: closest hits one by one, any hits, and packets of 8
/// (coherent runs of the list), as bytes.
std::vector<unsigned char> answers(const Bvh& bvh, const std::vector<Ray>& rays) {
    std::vector<unsigned char> out;
    auto put = [&](const void* p, std::size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        out.insert(out.end(), b, b + n);
    };
    for (const Ray& r : rays) {
        Ray one = r;
        BvhHit h;
        const bool hit = bvh.intersect(one, h);
        put(&hit, 1);
        if (hit) put(&h, sizeof h);
        put(&one.tMax, 4);
        const bool occluded = bvh.occluded(r);
        put(&occluded, 1);
    }
    for (std::size_t b = 0; b < rays.size(); b += 8) {
        const int n = int(std::min<std::size_t>(8, rays.size() - b));
        Ray many[8];
        BvhHit hits[8];
        for (int i = 0; i < n; ++i) many[i] = rays[b + std::size_t(i)];
        const unsigned mask = bvh.intersect8(many, hits, n);
        put(&mask, 4);
        for (int i = 0; i < n; ++i) {
            put(&many[i].tMax, 4);
            if (mask >> i & 1u) put(&hits[i], sizeof hits[i]);
        }
    }
    return out;
}

void expectSameOnEveryPath(const std::vector<Vec3>& corners, const std::vector<Ray>& rays, int minHits) {
    ThreadPool pool(2);
    BvhBuildOptions scalarOptions;
    scalarOptions.simd = SimdPath::Scalar;
    const Bvh scalar = Bvh::build(corners, pool, scalarOptions);
    ASSERT_EQ(scalar.simdPath(), SimdPath::Scalar);
    const std::vector<unsigned char> want = answers(scalar, rays);
    int hits = 0;
    for (const Ray& r : rays) {
        Ray one = r;
        BvhHit h;
        hits += scalar.intersect(one, h);
    }
    EXPECT_GE(hits, minHits);  // the rays do hit: the comparison is not of empty answers
    int compared = 0;
    for (SimdPath path : kPaths) {
        if (!simdPathAvailable(path)) continue;
        SCOPED_TRACE(simdPathName(path));
        BvhBuildOptions o;
        o.simd = path;
        const Bvh bvh = Bvh::build(corners, pool, o);
        EXPECT_EQ(bvh.simdPath(), path);
        EXPECT_TRUE(answers(bvh, rays) == want) << "the " << simdPathName(path) << " path's hits differ from the scalar path's";
        ++compared;
    }
    EXPECT_GE(compared, 1);
}

}  // namespace

TEST(SimdPaths, SameHitsOnTriangleSoups) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int scene = 0; scene < 3; ++scene) {
        const std::vector<Vec3> c = soup(rng, 400 + 1500 * scene, 10.0f, scene == 1 ? 0.3f : 2.0f);
        std::vector<Ray> rays;
        for (int p = 0; p < 150; ++p) {
            // Packets of coherent rays (one origin, a narrow cone), then random ones.
            const Vec3 o = Vec3(u(rng), u(rng), u(rng)) * 15.0f;
            const Vec3 d = Vec3(u(rng), u(rng), u(rng)) * 3.0f - o * 0.1f;
            for (int i = 0; i < 8; ++i) {
                Ray r;
                r.origin = o;
                r.dir = d + Vec3(u(rng), u(rng), u(rng)) * 0.02f;
                if (p % 3 == 0) r.tMax = 4.0f + 4.0f * std::abs(u(rng));
                if (p % 5 == 0) r.tMin = 1.0f;
                rays.push_back(r);
            }
        }
        for (int i = 0; i < 400; ++i) {
            Ray r;
            r.origin = Vec3(u(rng), u(rng), u(rng)) * 15.0f;
            r.dir = Vec3(u(rng), u(rng), u(rng));
            if (i % 4 == 0) r.dir.x = 0.0f;  // a zero component: the slab test's +-1e-18
            rays.push_back(r);
        }
        expectSameOnEveryPath(c, rays, 30);
    }
}

TEST(SimdPaths, SameHitsThroughSharedEdgesAndVertices) {
    // A cube of 12 triangles hit by axis-aligned rays on a grid that lands on its edges, its
    // diagonals and its corners: edge functions of exactly 0, decided in double on every path.
    const std::vector<Vec3> c = cornersOf(test::closedCube());
    std::vector<Ray> rays;
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.0f, -1.0f})
            for (int i = -4; i <= 4; ++i)
                for (int j = -4; j <= 4; ++j) {
                    Ray r;
                    Vec3 o(0.0f), d(0.0f);
                    o[axis] = -5.0f * sign;
                    d[axis] = sign;
                    o[(axis + 1) % 3] = 0.25f * float(i);
                    o[(axis + 2) % 3] = 0.25f * float(j);
                    r.origin = o;
                    r.dir = d;
                    rays.push_back(r);
                }
    expectSameOnEveryPath(c, rays, 100);
}

TEST(SimdPaths, AMissingPathIsAnErrorNotAFallback) {
    ThreadPool pool(1);
    const std::vector<Vec3> c = cornersOf(test::closedCube());
    for (SimdPath path : kPaths) {
        BvhBuildOptions o;
        o.simd = path;
        if (simdPathAvailable(path)) {
            Bvh bvh = Bvh::build(c, pool, o);
            EXPECT_EQ(bvh.simdPath(), path);
            bvh.selectSimd(SimdPath::Scalar);
            EXPECT_EQ(bvh.simdPath(), SimdPath::Scalar);
        } else {
            EXPECT_THROW(Bvh::build(c, pool, o), Error) << simdPathName(path);
            EXPECT_THROW(resolveSimdPath(path), Error);
        }
    }
    EXPECT_EQ(resolveSimdPath(SimdPath::Auto), bestSimdPath());
    EXPECT_EQ(Bvh::build(c, pool).simdPath(), bestSimdPath());
    EXPECT_EQ(parseSimdPath("0"), SimdPath::Scalar);
    EXPECT_EQ(parseSimdPath("scalar"), SimdPath::Scalar);
    EXPECT_EQ(parseSimdPath("avx2"), SimdPath::Avx2);
    EXPECT_EQ(parseSimdPath("avx512"), SimdPath::Avx512);
    EXPECT_EQ(parseSimdPath("auto"), SimdPath::Auto);
    EXPECT_THROW(parseSimdPath("sse"), Error);
    EXPECT_THROW(parseSimdPath("AVX2"), Error);
}
