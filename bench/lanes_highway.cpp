// prism_bench_lanes_highway -- the choice of the lane layer (docs/ARCHITECTURE.md, "SIMD
// paths"): one kernel, the ray-box slab test of a packet of 8 rays against a stream of boxes,
// written over prism's lane types (src/simd/lanes.h, raycast/ray_kernels.h) and over Google
// Highway (Debian libhwy-dev 1.0.3, static dispatch), both compiled for AVX2 (this file's
// flags), timed in the same run and checked to give the same bits.
//
//   prism_bench_lanes_highway [boxes]      (default 4096 boxes x 2000 passes)
#include <hwy/highway.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <vector>

#include "raycast/ray_kernels.h"

namespace hn = hwy::HWY_NAMESPACE;

namespace {

struct Boxes {
    std::vector<float> b[6];  // near x, y, z, far x, y, z per box
};
struct Rays {
    alignas(32) float o[3][8], inv[3][8], tMin[8], tMax[8];
};

/// prism's lane types: raykernels::slab, the kernel the BVH runs.
std::uint64_t slabPrism(const Boxes& bx, const Rays& r, float* tNearOut, unsigned* maskOut) {
    using F = prism::simd::Float<8>;
    F o[3], inv[3];
    for (int a = 0; a < 3; ++a) o[a] = F::load(r.o[a]), inv[a] = F::load(r.inv[a]);
    const F tMin = F::load(r.tMin), tMax = F::load(r.tMax);
    std::uint64_t hits = 0;
    const std::size_t n = bx.b[0].size();
    for (std::size_t i = 0; i < n; ++i) {
        const F near[3] = {F(bx.b[0][i]), F(bx.b[1][i]), F(bx.b[2][i])};
        const F far[3] = {F(bx.b[3][i]), F(bx.b[4][i]), F(bx.b[5][i])};
        const auto s = prism::raykernels::slab(near, far, o, inv, tMin);
        const unsigned m = prism::simd::bits(prism::raykernels::slabEnters(s, tMax));
        hits += unsigned(__builtin_popcount(m));
        if (tNearOut) s.tNear.store(tNearOut + 8 * i), maskOut[i] = m;
    }
    return hits;
}

/// The same operations over Highway's ops (FixedTag<float, 8>: one AVX2 register).
std::uint64_t slabHighway(const Boxes& bx, const Rays& r, float* tNearOut, unsigned* maskOut) {
    const hn::FixedTag<float, 8> d;
    using V = hn::Vec<decltype(d)>;
    V o[3], inv[3];
    for (int a = 0; a < 3; ++a) o[a] = hn::Load(d, r.o[a]), inv[a] = hn::Load(d, r.inv[a]);
    const V tMin = hn::Load(d, r.tMin), tMax = hn::Load(d, r.tMax), widen = hn::Set(d, prism::raykernels::kWiden);
    std::uint64_t hits = 0;
    const std::size_t n = bx.b[0].size();
    for (std::size_t i = 0; i < n; ++i) {
        const V nx = hn::Mul(hn::Sub(hn::Set(d, bx.b[0][i]), o[0]), inv[0]);
        const V ny = hn::Mul(hn::Sub(hn::Set(d, bx.b[1][i]), o[1]), inv[1]);
        const V nz = hn::Mul(hn::Sub(hn::Set(d, bx.b[2][i]), o[2]), inv[2]);
        const V fx = hn::Mul(hn::Sub(hn::Set(d, bx.b[3][i]), o[0]), inv[0]);
        const V fy = hn::Mul(hn::Sub(hn::Set(d, bx.b[4][i]), o[1]), inv[1]);
        const V fz = hn::Mul(hn::Sub(hn::Set(d, bx.b[5][i]), o[2]), inv[2]);
        // Highway's Min/Max leave NaN inputs implementation-defined; the lane layer's are x86's
        // on every path. With the finite inputs here both are minps/maxps.
        const V tn = hn::Max(hn::Max(nx, ny), hn::Max(nz, tMin));
        const V tf = hn::Mul(hn::Min(hn::Min(fx, fy), fz), widen);
        const auto enter = hn::Le(tn, hn::Min(tf, tMax));
        std::uint8_t bits = 0;
        hn::StoreMaskBits(d, enter, &bits);
        hits += unsigned(__builtin_popcount(bits));
        if (tNearOut) hn::StoreU(tn, d, tNearOut + 8 * i), maskOut[i] = bits;
    }
    return hits;
}

template <typename Kernel> double nsPerBox(Kernel k, const Boxes& bx, const Rays& r, int passes, std::uint64_t& hits) {
    double best = 1e30;
    for (int rep = 0; rep < 5; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        std::uint64_t h = 0;
        for (int p = 0; p < passes; ++p) h += k(bx, r, nullptr, nullptr);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        best = std::min(best, s);
        hits = h;
    }
    return best * 1e9 / (double(passes) * double(bx.b[0].size()));
}

}  // namespace

int main(int argc, char** argv) {
    const std::size_t n = argc > 1 ? std::size_t(std::atol(argv[1])) : 4096;
    const int passes = 2000;
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    Boxes bx;
    for (std::size_t i = 0; i < n; ++i) {
        float lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
            const float c = 10.0f * u(rng), e = 0.5f + std::abs(u(rng));
            lo[a] = c - e, hi[a] = c + e;
        }
        for (int a = 0; a < 3; ++a) bx.b[a].push_back(lo[a]), bx.b[3 + a].push_back(hi[a]);
    }
    Rays r;
    for (int l = 0; l < 8; ++l) {
        for (int a = 0; a < 3; ++a) {
            r.o[a][l] = -20.0f + 0.01f * float(l);
            r.inv[a][l] = 1.0f / (1.0f + 0.02f * float(l) + 0.1f * float(a));
        }
        r.tMin[l] = 0.0f, r.tMax[l] = 1e30f;
    }
    // The same bits: every entry distance and mask.
    std::vector<float> ta(8 * n), tb(8 * n);
    std::vector<unsigned> ma(n), mb(n);
    slabPrism(bx, r, ta.data(), ma.data());
    slabHighway(bx, r, tb.data(), mb.data());
    const bool same = std::memcmp(ta.data(), tb.data(), ta.size() * 4) == 0 && ma == mb;
    std::uint64_t hp = 0, hh = 0;
    const double prismNs = nsPerBox(slabPrism, bx, r, passes, hp);
    const double hwyNs = nsPerBox(slabHighway, bx, r, passes, hh);
    std::printf("slab test, 8 rays x %zu boxes x %d passes (AVX2), best of 5:\n", n, passes);
    std::printf("  prism lanes  %.3f ns/box (%llu hits)\n", prismNs, static_cast<unsigned long long>(hp));
    std::printf("  Highway      %.3f ns/box (%llu hits)\n", hwyNs, static_cast<unsigned long long>(hh));
    std::printf("  ratio prism / Highway = %.3f; same bits: %s\n", prismNs / hwyNs, same ? "yes" : "NO");
    return same ? 0 : 1;
}
