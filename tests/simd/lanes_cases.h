// The lane types' operations (src/simd/lanes.h) at every width, against the same operation done
// one float at a time in plain C++ here: bit for bit, NaN, infinities, signed zeros and
// subnormals included. Included by one test file per SIMD path, each compiled with that path's
// flags (tests/CMakeLists.txt), so every path's implementation is checked on its own.
//
// Expects PRISM_LANES_TEST_PATH (the SimdPath the file is compiled for) and
// PRISM_LANES_TEST_SUITE (the test suite's name).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "prism/util/simd.h"
#include "simd/lanes.h"

namespace {

using namespace prism;

std::uint32_t bitsOf(float f) {
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

/// Floats worth comparing: ordinary ones of several magnitudes and the special values.
std::vector<float> inputs(std::size_t n, unsigned seed) {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> v{0.0f, -0.0f, 1.0f, -1.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(), 1e-40f, -3e-39f,
                         1e38f, 0x1p-126f, 3.0f, 0.1f};
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    std::uniform_int_distribution<int> e(-30, 30);
    while (v.size() < n) v.push_back(std::ldexp(u(rng), e(rng)));
    return v;
}

float refMin(float a, float b) { return a < b ? a : b; }
float refMax(float a, float b) { return a > b ? a : b; }

template <int N> void checkWidth() {
    using F = simd::Float<N>;
    using I = simd::Int<N>;
    SCOPED_TRACE("width " + std::to_string(N));
    const std::vector<float> xa = inputs(64 * N, 1), xb = inputs(64 * N, 2), xc = inputs(64 * N, 3);
    const std::vector<float> ya(xa.rbegin(), xa.rend());  // the special values against ordinary ones too
    for (const std::vector<float>* second : {&xb, &ya}) {
        for (std::size_t base = 0; base + N <= xa.size(); base += N) {
            const F a = F::load(&xa[base]), b = F::load(&(*second)[base]), c = F::load(&xc[base]);
            float out[7][N];
            (a + b).store(out[0]);
            (a - b).store(out[1]);
            (a * b).store(out[2]);
            (a / b).store(out[3]);
            simd::min(a, b).store(out[4]);
            simd::max(a, b).store(out[5]);
            simd::fma(a, b, c).store(out[6]);
            const float* sb = &(*second)[base];
            for (int i = 0; i < N; ++i) {
                const float x = xa[base + i], y = sb[i], z = xc[base + i];
                SCOPED_TRACE(::testing::Message() << "lane " << i << ": " << x << ", " << y << ", " << z);
                EXPECT_EQ(bitsOf(out[0][i]), bitsOf(x + y));
                EXPECT_EQ(bitsOf(out[1][i]), bitsOf(x - y));
                EXPECT_EQ(bitsOf(out[2][i]), bitsOf(x * y));
                EXPECT_EQ(bitsOf(out[3][i]), bitsOf(x / y));
                EXPECT_EQ(bitsOf(out[4][i]), bitsOf(refMin(x, y)));
                EXPECT_EQ(bitsOf(out[5][i]), bitsOf(refMax(x, y)));
                EXPECT_EQ(bitsOf(out[6][i]), bitsOf(std::fma(x, y, z)));
            }
            // Comparisons, movemask, select, any.
            unsigned lt = 0, le = 0, eq = 0, ne = 0;
            for (int i = 0; i < N; ++i) {
                lt |= unsigned(xa[base + i] < sb[i]) << i;
                le |= unsigned(xa[base + i] <= sb[i]) << i;
                eq |= unsigned(xa[base + i] == sb[i]) << i;
                ne |= unsigned(xa[base + i] != sb[i]) << i;
            }
            EXPECT_EQ(simd::bits(a < b), lt);
            EXPECT_EQ(simd::bits(a <= b), le);
            EXPECT_EQ(simd::bits(a == b), eq);
            EXPECT_EQ(simd::bits(a != b), ne);
            EXPECT_EQ(simd::bits(b > a), lt);
            EXPECT_EQ(simd::bits(b >= a), le);
            EXPECT_EQ(simd::bits((a < b) & (a != b)), lt & ne);
            EXPECT_EQ(simd::bits((a < b) | (a == b)), lt | eq);
            EXPECT_EQ(simd::bits(~(a < b)), ~lt & ((1u << N) - 1));
            EXPECT_EQ(simd::any(a < b), lt != 0);
            float sel[N];
            simd::select(a < b, a, b).store(sel);
            for (int i = 0; i < N; ++i) EXPECT_EQ(bitsOf(sel[i]), bitsOf(lt >> i & 1 ? xa[base + i] : sb[i]));
            // sqrt, abs, copysign.
            float sq[N], ab[N], cs[N];
            simd::sqrt(a).store(sq);
            simd::abs(a).store(ab);
            simd::copysign(a, b).store(cs);
            for (int i = 0; i < N; ++i) {
                EXPECT_EQ(bitsOf(sq[i]), bitsOf(std::sqrt(xa[base + i]))) << xa[base + i];
                EXPECT_EQ(bitsOf(ab[i]), bitsOf(std::fabs(xa[base + i])));
                EXPECT_EQ(bitsOf(cs[i]), bitsOf(std::copysign(xa[base + i], sb[i])));
            }
        }
    }
    // Ints: arithmetic, comparisons, select; gather; lane access; hmin.
    std::mt19937 rng(9);
    std::uniform_int_distribution<std::int32_t> ui(-1000000, 1000000);
    std::vector<float> table(1000);
    for (std::size_t i = 0; i < table.size(); ++i) table[i] = float(i) * 0.5f - 7.0f;
    for (int round = 0; round < 50; ++round) {
        std::int32_t ia[N], ib[N], idx[N];
        for (int i = 0; i < N; ++i) ia[i] = ui(rng), ib[i] = i % 3 ? ui(rng) : ia[i], idx[i] = std::abs(ui(rng)) % 1000;
        const I a = I::load(ia), b = I::load(ib);
        std::int32_t sum[N], dif[N], an[N], sel[N];
        (a + b).store(sum);
        (a - b).store(dif);
        (a & b).store(an);
        simd::select(a > b, a, b).store(sel);
        unsigned gt = 0, eq = 0;
        for (int i = 0; i < N; ++i) {
            EXPECT_EQ(sum[i], ia[i] + ib[i]);
            EXPECT_EQ(dif[i], ia[i] - ib[i]);
            EXPECT_EQ(an[i], ia[i] & ib[i]);
            EXPECT_EQ(sel[i], ia[i] > ib[i] ? ia[i] : ib[i]);
            gt |= unsigned(ia[i] > ib[i]) << i;
            eq |= unsigned(ia[i] == ib[i]) << i;
        }
        EXPECT_EQ(simd::bits(a > b), gt);
        EXPECT_EQ(simd::bits(a == b), eq);
        float g[N];
        simd::gather(table.data(), I::load(idx)).store(g);
        for (int i = 0; i < N; ++i) EXPECT_EQ(g[i], table[std::size_t(idx[i])]);
        F f = F::load(g);
        float smallest = g[0];
        for (int i = 1; i < N; ++i) smallest = std::min(smallest, g[i]);
        EXPECT_EQ(simd::hmin(f), smallest);
        f.set(N - 1, -1e9f);
        EXPECT_EQ(f[N - 1], -1e9f);
        EXPECT_EQ(simd::hmin(f), -1e9f);
    }
}

TEST(PRISM_LANES_TEST_SUITE, EveryOperationMatchesScalarCodeBitForBit) {
    if (!simdPathAvailable(PRISM_LANES_TEST_PATH)) GTEST_SKIP() << "this CPU has no " << simdPathName(PRISM_LANES_TEST_PATH);
    // The unit is compiled for the path it names (its flags reached it).
    EXPECT_STREQ(simd::kPathName, simdPathName(PRISM_LANES_TEST_PATH));
    checkWidth<1>();
    checkWidth<4>();
    checkWidth<8>();
    checkWidth<16>();
}

}  // namespace
