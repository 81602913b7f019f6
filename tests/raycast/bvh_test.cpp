// The BVH against brute force, watertightness on closed meshes, determinism.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "prism/raycast/bvh.h"
#include "prism/raycast/intersect.h"
#include "prism/util/parallel.h"
#include "support/raycast_models.h"

using namespace prism;

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();

/// The closest hit by testing every triangle with the same watertight kernel.
bool bruteForce(std::span<const Vec3> c, Ray ray, BvhHit& hit) {
    bool found = false;
    for (std::size_t i = 0; i < c.size() / 3; ++i)
        if (const auto h = intersectWatertight(ray, c[3 * i], c[3 * i + 1], c[3 * i + 2])) {
            ray.tMax = h->t;
            hit = {h->t, h->u, h->v, std::uint32_t(i)};
            found = true;
        }
    return found;
}

std::vector<Vec3> randomSoup(std::mt19937& rng, int count, float spread, float size) {
    std::uniform_real_distribution<float> u(-1, 1);
    std::vector<Vec3> c;
    for (int i = 0; i < count; ++i) {
        const Vec3 centre(u(rng) * spread, u(rng) * spread, u(rng) * spread);
        const float s = size * (0.05f + std::abs(u(rng)));
        for (int k = 0; k < 3; ++k) c.push_back(centre + Vec3(u(rng), u(rng), u(rng)) * s);
    }
    return c;
}

Ray randomRay(std::mt19937& rng, float spread) {
    std::uniform_real_distribution<float> u(-1, 1);
    Ray r;
    r.origin = Vec3(u(rng), u(rng), u(rng)) * (spread * 1.5f);
    r.dir = Vec3(u(rng), u(rng), u(rng));
    if (u(rng) > 0.5f) r.tMax = std::abs(u(rng)) * spread;  // some bounded rays
    return r;
}
}  // namespace

TEST(Bvh, EmptyAndInvalidInput) {
    ThreadPool pool(1);
    const Bvh empty = Bvh::build({}, pool);
    Ray r;
    r.dir = {0, 0, -1};
    BvhHit h;
    EXPECT_FALSE(empty.intersect(r, h));
    EXPECT_FALSE(empty.occluded(r));
    // A non-finite triangle is left out; the finite one is still hit.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Vec3> c = {{nan, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, -1, -2}, {1, -1, -2}, {0, 1, -2}};
    const Bvh bvh = Bvh::build(c, pool);
    EXPECT_EQ(bvh.triangleCount(), 1u);
    ASSERT_TRUE(bvh.intersect(r, h));
    EXPECT_EQ(h.prim, 1u);
    EXPECT_FLOAT_EQ(h.t, 2.0f);
    Ray bad = r;
    bad.dir = {0, 0, 0};
    EXPECT_FALSE(bvh.intersect(bad, h));
    EXPECT_FALSE(bvh.occluded(bad));
}

TEST(Bvh, MatchesBruteForceOnRandomScenes) {
    ThreadPool pool(2);
    std::mt19937 rng(1234);
    int hits = 0, rays = 0;
    for (int scene = 0; scene < 6; ++scene) {
        const std::vector<Vec3> c = randomSoup(rng, 300 + scene * 700, 10.0f, scene % 2 ? 0.3f : 2.0f);
        BvhBuildOptions opt;
        opt.maxLeafSize = 1 + scene;
        opt.bins = scene % 2 ? 8 : 32;
        const Bvh bvh = Bvh::build(c, pool, opt);
        EXPECT_EQ(bvh.triangleCount(), c.size() / 3);
        for (int i = 0; i < 1500; ++i) {
            const Ray r = randomRay(rng, 10.0f);
            BvhHit a, b;
            Ray ra = r;
            const bool ha = bvh.intersect(ra, a);
            const bool hb = bruteForce(c, r, b);
            ASSERT_EQ(ha, hb) << "scene " << scene << " ray " << i;
            EXPECT_EQ(bvh.occluded(r), hb);
            ++rays;
            if (!ha) continue;
            ++hits;
            EXPECT_EQ(a.t, b.t);  // same kernel, same bits
            if (a.prim != b.prim) {
                // Only a tie may pick another triangle.
                Ray check = r;
                check.tMin = check.tMax = a.t;
                EXPECT_TRUE(intersectWatertight(check, c[3 * a.prim], c[3 * a.prim + 1], c[3 * a.prim + 2]));
            } else {
                EXPECT_EQ(a.u, b.u);
                EXPECT_EQ(a.v, b.v);
            }
            EXPECT_EQ(ra.tMax, a.t);
        }
    }
    EXPECT_GT(hits, rays / 20);
}

namespace {
/// A closed sphere's triangles in a shuffled order: the top splits then move many refs (a
/// sorted mesh's halves are mostly in place already), in several blocks of the parallel
/// partition.
std::vector<Vec3> shuffledSphere(int slices, int stacks, unsigned seed) {
    const std::vector<Vec3> c = prism::test::corners(prism::test::closedSphere(slices, stacks, 0.1f));
    std::vector<std::size_t> order(c.size() / 3);
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937 rng(seed);
    for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
    std::vector<Vec3> out;
    for (std::size_t t : order) out.insert(out.end(), {c[3 * t], c[3 * t + 1], c[3 * t + 2]});
    return out;
}

template <typename T> bool sameBytes(std::span<const T> a, std::span<const T> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size_bytes()) == 0;
}
}  // namespace

TEST(Bvh, IdenticalForAnyThreadCount) {
    // Large enough for the parallel top phase (nodes over 65536 triangles partitioned in chunks,
    // more than one block of swaps), a small mesh (subtrees of 512), one of a single subtree.
    std::mt19937 rng(99);
    const std::vector<std::vector<Vec3>> meshes = {shuffledSphere(400, 200, 7),
                                                   prism::test::corners(prism::test::closedSphere(48, 24, 0.1f)),
                                                   randomSoup(rng, 300, 10.0f, 1.0f)};
    ASSERT_GT(meshes[0].size() / 3, 150000u);
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        ThreadPool one(1);
        const Bvh ref = Bvh::build(meshes[m], one);
        for (int threads : {2, 3, 4}) {
            ThreadPool pool(threads);
            const Bvh bvh = Bvh::build(meshes[m], pool);
            EXPECT_TRUE(sameBytes(bvh.nodes(), ref.nodes())) << "mesh " << m << ", " << threads << " threads";
            EXPECT_TRUE(sameBytes(bvh.packets(), ref.packets())) << "mesh " << m << ", " << threads << " threads";
            EXPECT_TRUE(sameBytes(bvh.primIds(), ref.primIds())) << "mesh " << m << ", " << threads << " threads";
        }
    }
}

TEST(Bvh, EveryTriangleInOneLeafInsideNestedBoxes) {
    // Shuffled (parallel partition with several swap blocks), with non-finite triangles left out.
    std::vector<Vec3> c = shuffledSphere(400, 200, 11);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (std::size_t t = 5; t < c.size() / 3; t += 50000) c[3 * t + 1].y = nan;
    ThreadPool pool(2);
    const Bvh bvh = Bvh::build(c, pool);
    const auto nodes = bvh.nodes();
    const auto packets = bvh.packets();
    const auto ids = bvh.primIds();
    ASSERT_EQ(ids.size(), 4 * packets.size());
    std::vector<int> seen(c.size() / 3, 0);
    std::vector<int> packetSeen(packets.size(), 0);
    std::size_t leafTriangles = 0;
    auto box = [](const Bvh::Node& n, int i) {
        return Aabb{{n.bounds[0][i], n.bounds[2][i], n.bounds[4][i]}, {n.bounds[1][i], n.bounds[3][i], n.bounds[5][i]}};
    };
    auto inside = [](const Aabb& inner, const Aabb& outer) {
        return inner.lo.x >= outer.lo.x && inner.lo.y >= outer.lo.y && inner.lo.z >= outer.lo.z &&
               inner.hi.x <= outer.hi.x && inner.hi.y <= outer.hi.y && inner.hi.z <= outer.hi.z;
    };
    // Depth first from the root: every child's box lies in its parent's slot box, every leaf's
    // triangles (the packets' corners, bit for bit the input's) in the leaf's box.
    struct Item {
        std::uint32_t node;
        Aabb box;
    };
    std::vector<Item> stack{{0, bvh.bounds()}};
    std::size_t visited = 0;
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        ASSERT_LT(it.node, nodes.size());
        ++visited;
        const Bvh::Node& n = nodes[it.node];
        for (int i = 0; i < 4; ++i) {
            const std::uint32_t ref = n.child[i];
            if (ref == Bvh::kEmpty) continue;
            const Aabb b = box(n, i);
            ASSERT_TRUE(inside(b, it.box)) << "node " << it.node << " child " << i;
            if (!(ref & Bvh::kLeafBit)) {
                stack.push_back({ref, b});
                continue;
            }
            const std::uint32_t first = (ref & ~Bvh::kLeafBit) >> Bvh::kCountBits, count = ref & 15u;
            leafTriangles += count;
            for (std::uint32_t p = first; p < first + (count + 3) / 4; ++p) ++packetSeen.at(p);
            for (std::uint32_t j = 0; j < 4 * ((count + 3) / 4); ++j) {
                const std::uint32_t id = ids[4 * first + j];
                if (j >= count) {
                    EXPECT_EQ(id, ~0u);
                    continue;
                }
                ASSERT_LT(id, seen.size());
                ++seen[id];
                const Bvh::Packet& pk = packets[first + j / 4];
                for (int corner = 0; corner < 3; ++corner) {
                    const Vec3 p(pk.corner[3 * corner][j % 4], pk.corner[3 * corner + 1][j % 4], pk.corner[3 * corner + 2][j % 4]);
                    EXPECT_EQ(std::memcmp(&p, &c[3 * id + std::size_t(corner)], sizeof p), 0);
                    EXPECT_TRUE(inside(Aabb{p, p}, b));
                }
            }
        }
    }
    EXPECT_EQ(visited, nodes.size());  // every node reached once
    for (int p : packetSeen) ASSERT_EQ(p, 1);
    for (std::size_t t = 0; t < seen.size(); ++t) {
        const bool finite = !(t >= 5 && (t - 5) % 50000 == 0);
        ASSERT_EQ(seen[t], finite ? 1 : 0) << "triangle " << t;
    }
    EXPECT_EQ(leafTriangles, bvh.triangleCount());
}

TEST(Bvh, StatsAreSane) {
    ThreadPool pool(2);
    const std::vector<Vec3> c = prism::test::corners(prism::test::closedSphere(64, 32));
    const Bvh bvh = Bvh::build(c, pool);
    const BvhStats s = bvh.stats();
    EXPECT_EQ(s.triangles, c.size() / 3);
    EXPECT_LT(s.nodes, s.leaves);  // 4-wide: about a third as many nodes as leaves
    EXPECT_GE(s.leaves, s.triangles / 8);
    EXPECT_LT(s.maxDepth, 64);
    EXPECT_GT(s.sahCost, 1.0);
    EXPECT_LT(s.sahCost, 100.0);
    // The leaves hold every triangle once, in packets of their own; every node but a lone root
    // has 2 to 4 children, each node is referenced once; empty slots have empty boxes.
    std::vector<int> seen, parents(bvh.nodes().size(), 0);
    std::size_t inLeaves = 0;
    for (const Bvh::Node& n : bvh.nodes()) {
        int children = 0;
        for (int i = 0; i < 4; ++i) {
            const std::uint32_t ref = n.child[i];
            if (ref == Bvh::kEmpty) {
                EXPECT_GT(n.bounds[0][i], n.bounds[1][i]);
                continue;
            }
            ++children;
            EXPECT_LE(n.bounds[0][i], n.bounds[1][i]);
            if (ref & Bvh::kLeafBit) {
                const std::uint32_t first = (ref & ~Bvh::kLeafBit) >> Bvh::kCountBits, count = ref & 15u;
                EXPECT_GE(count, 1u);
                EXPECT_LE(count, 8u);
                inLeaves += count;
                for (std::uint32_t p = first; p < first + (count + 3) / 4; ++p) {
                    if (p >= seen.size()) seen.resize(p + 1, 0);
                    ++seen[p];
                }
            } else {
                ++parents.at(ref);
            }
        }
        EXPECT_GE(children, bvh.nodes().size() == 1 ? 1 : 2);
    }
    EXPECT_EQ(inLeaves, s.triangles);
    for (std::size_t p = 0; p < seen.size(); ++p) ASSERT_EQ(seen[p], 1) << "packet " << p;
    EXPECT_EQ(parents[0], 0);
    for (std::size_t i = 1; i < parents.size(); ++i) ASSERT_EQ(parents[i], 1) << "node " << i;
}

namespace {
/// Rays from random outside (or inside) points aimed exactly at points on the mesh's edges and
/// at its vertices: a closed mesh must never let one through.
void expectWatertight(const Mesh& mesh, float outsideRadius, int raysPerKind, unsigned seed) {
    ThreadPool pool(2);
    const std::vector<Vec3> c = prism::test::corners(mesh);
    const Bvh bvh = Bvh::build(c, pool);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1, 1), t01(0, 1);
    std::uniform_int_distribution<std::size_t> tri(0, mesh.triangleCount() - 1);
    int misses = 0, total = 0;
    for (int i = 0; i < raysPerKind * 3; ++i) {
        const std::size_t t = tri(rng);
        const int e = int(rng() % 3);
        const Vec3 a = c[3 * t + std::size_t(e)], b = c[3 * t + std::size_t((e + 1) % 3)];
        const Vec3 target = i % 2 ? a : lerp(a, b, t01(rng));  // a vertex or an edge point
        // An interior point q: the segment from o through the target to q crosses the surface
        // exactly at the target (the meshes are star-shaped around the origin), so the ray is
        // never a silhouette graze that may legitimately miss.
        const Vec3 q = Vec3(u(rng), u(rng), u(rng)) * 0.05f;
        Ray r;
        if (i < 2 * raysPerKind) {
            r.origin = target + normalize(target - q) * (outsideRadius * (0.5f + t01(rng)));
            r.dir = q - r.origin;
            r.tMax = 1.0f;  // q is at t = 1
        } else {
            r.origin = q;  // from inside
            r.dir = target - q;
            r.tMax = 2.0f;  // the target is at t = 1
        }
        BvhHit h;
        ++total;
        if (!bvh.occluded(r)) ++misses;  // before intersect(), which shortens r
        if (!bvh.intersect(r, h)) ++misses;
    }
    EXPECT_EQ(misses, 0) << "of " << total << " rays through edges and vertices";
}
}  // namespace

TEST(Bvh, WatertightClosedCube) { expectWatertight(prism::test::closedCube(), 6.0f, 3000, 7); }
TEST(Bvh, WatertightClosedSphere) { expectWatertight(prism::test::closedSphere(40, 20, 0.05f), 5.0f, 3000, 8); }
TEST(Bvh, WatertightFineSphereAxisAlignedRays) {
    // Axis-aligned rays through the vertices of a fine sphere: zero direction components
    // exercise the box test's 1/0 handling.
    ThreadPool pool(2);
    const Mesh m = prism::test::closedSphere(64, 32);
    const Bvh bvh = Bvh::build(prism::test::corners(m), pool);
    int misses = 0;
    for (const Vec3& p : m.positions)
        for (int axis = 0; axis < 3; ++axis) {
            if (std::abs(p[axis]) < 0.3f) continue;  // near the silhouette: a graze may miss
            Ray r;
            r.origin = p;
            r.origin[axis] = p[axis] >= 0 ? 5.0f : -5.0f;
            r.dir = Vec3(0.0f);
            r.dir[axis] = p[axis] >= 0 ? -1.0f : 1.0f;
            BvhHit h;
            misses += !bvh.intersect(r, h);
        }
    EXPECT_EQ(misses, 0);
}

TEST(Bvh, OriginOnTheSurfaceWithOffsetDoesNotSelfIntersect) {
    ThreadPool pool(1);
    const Mesh m = prism::test::closedSphere(64, 32);
    const std::vector<Vec3> c = prism::test::corners(m);
    const Bvh bvh = Bvh::build(c, pool);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1, 1);
    for (float scale : {1e-6f, 1.0f, 1e6f}) {
        std::vector<Vec3> sc = c;
        for (Vec3& p : sc) p = p * scale;
        const Bvh b = Bvh::build(sc, pool);
        int selfHits = 0;
        for (int i = 0; i < 2000; ++i) {
            Ray r;
            r.origin = Vec3(u(rng), u(rng), u(rng)) * (5 * scale);
            r.dir = -r.origin;
            BvhHit h;
            if (!b.intersect(r, h)) continue;
            const Vec3 p = r.at(h.t);
            const Vec3 n = normalize(p);  // outwards on a sphere-like mesh
            // Leave outwards from the hit point, offset relative to its magnitude.
            Ray out;
            out.origin = p + n * (1e-4f * std::max(std::abs(p.x), std::max(std::abs(p.y), std::abs(p.z))));
            out.dir = normalize(n + Vec3(u(rng), u(rng), u(rng)) * 0.3f);
            selfHits += b.occluded(out);
        }
        EXPECT_EQ(selfHits, 0) << "scale " << scale;
    }
    (void)bvh;
}

namespace {
/// intersect8 on `rays` in packets of `packet` (the last one may be shorter) against intersect
/// on each ray: the same hit bits, the same triangle, the same shortened ray. Returns the number
/// of hits.
int expectPacketsMatch(const Bvh& bvh, const std::vector<Ray>& rays, int packet) {
    int hitCount = 0;
    for (std::size_t b = 0; b < rays.size(); b += std::size_t(packet)) {
        const int n = int(std::min<std::size_t>(std::size_t(packet), rays.size() - b));
        Ray many[8];
        BvhHit manyHits[8];
        for (int i = 0; i < n; ++i) many[i] = rays[b + std::size_t(i)];
        const unsigned mask = bvh.intersect8(many, manyHits, n);
        EXPECT_EQ(mask >> n, 0u);
        for (int i = 0; i < n; ++i) {
            Ray one = rays[b + std::size_t(i)];
            BvhHit h;
            const bool hit = bvh.intersect(one, h);
            EXPECT_EQ(hit, bool(mask & (1u << i))) << "ray " << b + std::size_t(i);
            EXPECT_EQ(std::memcmp(&one, &many[i], sizeof(Ray)), 0) << "ray " << b + std::size_t(i);
            if (!hit || !(mask & (1u << i))) continue;
            ++hitCount;
            EXPECT_EQ(h.prim, manyHits[i].prim) << "ray " << b + std::size_t(i);
            EXPECT_EQ(std::memcmp(&h, &manyHits[i], sizeof(BvhHit)), 0) << "ray " << b + std::size_t(i);
        }
    }
    return hitCount;
}
}  // namespace

TEST(Bvh, PacketsGiveTheSameHitsAsSingleRays) {
    ThreadPool pool(2);
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> u(-1, 1);
    // Triangle soups: coherent packets (one origin, directions within a small cone; bounded and
    // unbounded), and incoherent ones (random rays: cast one by one), of 1 to 8 rays.
    for (int scene = 0; scene < 4; ++scene) {
        const std::vector<Vec3> c = randomSoup(rng, 500 + scene * 900, 10.0f, scene % 2 ? 0.3f : 2.0f);
        const Bvh bvh = Bvh::build(c, pool);
        std::vector<Ray> coherent, random;
        for (int p = 0; p < 300; ++p) {
            const Vec3 o = Vec3(u(rng), u(rng), u(rng)) * 15.0f;
            const Vec3 d = Vec3(u(rng), u(rng), u(rng)) * 3.0f - o * 0.1f;
            for (int i = 0; i < 8; ++i) {
                Ray r;
                r.origin = o;
                r.dir = d + Vec3(u(rng), u(rng), u(rng)) * 0.02f;
                if (p % 3 == 0) r.tMax = 4.0f + 4.0f * std::abs(u(rng));
                coherent.push_back(r);
                random.push_back(randomRay(rng, 10.0f));
            }
        }
        int hits = 0;
        for (int packet : {8, 5, 1}) hits += expectPacketsMatch(bvh, coherent, packet);
        for (SimdPath path : {SimdPath::Scalar, SimdPath::Avx2, SimdPath::Avx512}) {
            if (!simdPathAvailable(path)) continue;
            Bvh other = bvh;  // each path's packets against its own single rays
            other.selectSimd(path);
            expectPacketsMatch(other, coherent, 8);
        }
        EXPECT_GT(hits, 50) << "scene " << scene;
        expectPacketsMatch(bvh, random, 8);
    }
    // A closed sphere: camera rays in 4 x 2 pixel blocks, and rays aimed exactly at its vertices
    // (each is a tie between the triangles around the vertex: the same one must win).
    const Mesh m = prism::test::closedSphere(200, 100, 0.05f);
    const Bvh bvh = Bvh::build(prism::test::corners(m), pool);
    std::vector<Ray> camera, vertices;
    const Vec3 eye(0.3f, 0.4f, 3.2f);
    for (int by = 0; by < 120; by += 2)
        for (int bx = 0; bx < 160; bx += 4)
            for (int y = by; y < by + 2; ++y)
                for (int x = bx; x < bx + 4; ++x) {
                    Ray r;
                    r.origin = eye;
                    r.dir = Vec3((float(x) + 0.5f) / 80.0f - 1.0f, 1.0f - (float(y) + 0.5f) / 60.0f, -2.5f);
                    camera.push_back(r);
                }
    for (const Vec3& p : m.positions) {
        Ray r;
        r.origin = eye;
        r.dir = p - eye;
        vertices.push_back(r);
    }
    EXPECT_GT(expectPacketsMatch(bvh, camera, 8), 5000);
    EXPECT_GT(expectPacketsMatch(bvh, vertices, 8), 5000);
    Bvh scalar = bvh;  // the scalar path's packets against its single rays
    scalar.selectSimd(SimdPath::Scalar);
    EXPECT_GT(expectPacketsMatch(scalar, camera, 8), 5000);
    EXPECT_GT(expectPacketsMatch(scalar, vertices, 8), 5000);
}
