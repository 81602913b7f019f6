// Golden images and determinism.
//
// Golden: the demo and every gallery scene (scenes/*.json), by both renderers, at 160 x 120,
// compared pixel for pixel with tests/golden/<scene>-<renderer>.png (exact: both renderers are
// deterministic by design, so any difference is a change to review). To accept a change:
//     PRISM_UPDATE_GOLDEN=1 ctest -R golden        (from the build folder)
// then review and commit tests/golden/. A mismatch writes the new picture to
// <build>/test-scratch/golden/ for a look.
//
// Determinism: the same scenes give the same output bytes (colour PNG and depth PFM) at 1, 2,
// 3 and 8 threads, and with every SIMD path compiled out (prism_scalar, built with
// PRISM_NO_SIMD: no AVX2 rasterizer rows, no SSE2 texel decode, the BVH's scalar kernels only),
// and with each SIMD path the CPU has forced by PRISM_SIMD.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "prism/image/image_io.h"
#include "prism/util/simd.h"
#include "reliability/cli.h"
#include "support/cli_run.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

struct Case {
    std::string name;   ///< "demo" or the scene file's stem
    std::string input;  ///< "" for the built-in demo
};

std::vector<Case> scenes() {
    std::vector<Case> out{{"demo", ""}};
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(std::string(PRISM_SOURCE_DIR) + "/scenes"))
        if (e.path().extension() == ".json" && e.path().stem() != "demo") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) out.push_back({fs::path(f).stem().string(), f});
    return out;
}

std::vector<std::string> renderArgs(const Case& c, const std::string& renderer, const std::string& out, int threads) {
    std::vector<std::string> a{"render"};
    if (!c.input.empty()) a.push_back(c.input);
    a.insert(a.end(), {"--renderer", renderer, "--width", "160", "--height", "120", "--threads", std::to_string(threads),
                       "--quiet", "-o", out});
    return a;
}

bool updating() {
    const char* v = std::getenv("PRISM_UPDATE_GOLDEN");
    return v && std::string(v) == "1";
}

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, MatchesCheckedInImages) {
    const std::string renderer = GetParam();
    const std::string goldenDir = std::string(PRISM_SOURCE_DIR) + "/tests/golden";
    const std::string scratch = scratchDir("golden-" + renderer);
    for (const Case& c : scenes()) {
        SCOPED_TRACE(c.name + " / " + renderer);
        const std::string file = c.name + "-" + renderer + ".png";
        const std::string actual = scratch + "/" + file;
        const Outcome r = runPrism(renderArgs(c, renderer, actual, 2), 300);
        ASSERT_EQ(r.status, 0) << r.err;
        const std::string golden = goldenDir + "/" + file;
        if (updating()) {
            fs::copy_file(actual, golden, fs::copy_options::overwrite_existing);
            continue;
        }
        ASSERT_TRUE(fs::exists(golden)) << "no golden image " << golden
                                        << "; create it with PRISM_UPDATE_GOLDEN=1 ctest -R golden";
        const Image8 want = readImage(golden), got = readImage(actual);
        ASSERT_EQ(got.width, want.width);
        ASSERT_EQ(got.height, want.height);
        std::size_t differing = 0;
        int maxDiff = 0;
        for (std::size_t i = 0; i < got.pixels.size(); ++i) {
            if (got.pixels[i] == want.pixels[i]) continue;
            ++differing;
            for (int k = 0; k < 4; ++k)
                maxDiff = std::max(maxDiff, std::abs(int((got.pixels[i] >> (8 * k)) & 255) - int((want.pixels[i] >> (8 * k)) & 255)));
        }
        EXPECT_EQ(differing, 0u) << differing << " pixels differ (max " << maxDiff << "/255) from " << golden
                                 << "; the new picture is " << actual
                                 << ". If the change is intended: PRISM_UPDATE_GOLDEN=1 ctest -R golden";
    }
}

INSTANTIATE_TEST_SUITE_P(Renderers, Golden, ::testing::Values("raster", "raycast"));

class Determinism : public ::testing::TestWithParam<std::string> {};

TEST_P(Determinism, SameBytesAtAnyThreadCount) {
    const std::string renderer = GetParam();
    const std::string scratch = scratchDir("determinism-" + renderer);
    for (const Case& c : scenes()) {
        SCOPED_TRACE(c.name + " / " + renderer);
        std::string firstPng, firstPfm;
        for (int threads : {1, 2, 3, 8}) {
            const std::string png = scratch + "/" + c.name + "-" + std::to_string(threads) + ".png";
            const std::string pfm = scratch + "/" + c.name + "-" + std::to_string(threads) + ".pfm";
            std::vector<std::string> args = renderArgs(c, renderer, png, threads);
            args.insert(args.end(), {"--depth-out", pfm});
            const Outcome r = runPrism(args, 300);
            ASSERT_EQ(r.status, 0) << r.err;
            const std::string a = readBytes(png), b = readBytes(pfm);
            if (threads == 1) {
                firstPng = a;
                firstPfm = b;
                continue;
            }
            EXPECT_TRUE(a == firstPng) << threads << " threads: the colour image differs from 1 thread";
            EXPECT_TRUE(b == firstPfm) << threads << " threads: the depth image differs from 1 thread";
        }
    }
}

TEST_P(Determinism, SameBytesWithTheSimdPathsCompiledOut) {
    const std::string renderer = GetParam();
    const std::string scratch = scratchDir("determinism-scalar-" + renderer);
    std::vector<Case> cases = scenes();
    // A mesh with a file texture, sampled bilinearly and trilinearly (the SSE2 texel decode is
    // for linear textures; the demo's procedural ones are linear too) and anisotropically.
    TempDir d;
    Image8 img{37, 23, {}};
    for (int j = 0; j < img.height; ++j)
        for (int i = 0; i < img.width; ++i)
            img.pixels.push_back(packRgba8(std::uint8_t(i * 7), std::uint8_t(j * 11), std::uint8_t((i * j) & 255), 255));
    writeImage(d.path() + "/tex.png", img);
    for (const char* filter : {"linear", "mipmap"}) {
        const std::string scene = d.write(
            std::string("textured-") + filter + ".json",
            std::string(R"({"camera": {"eye": [0, 1.2, 3], "target": [0, 0, 0]},
                            "materials": {"t": {"texture": {"file": "tex.png", "wrap": "repeat", "anisotropy": 4,
                                                            "filter": ")") + filter + R"("}}},
                            "objects": [{"type": "sphere", "material": "t", "uv": "sphere"},
                                        {"type": "plane", "material": "t", "size": 20, "repeat": 12,
                                         "transform": {"translate": [0, -1, 0]}}]})");
        cases.push_back({std::string("textured-") + filter, scene});
    }
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name + " / " + renderer);
        std::string bytes[2][2];
        for (int k = 0; k < 2; ++k) {
            const std::string png = scratch + "/" + c.name + (k ? "-scalar" : "") + ".png";
            const std::string pfm = scratch + "/" + c.name + (k ? "-scalar" : "") + ".pfm";
            std::vector<std::string> args = renderArgs(c, renderer, png, 3);
            args.insert(args.end(), {"--depth-out", pfm});
            const Outcome r = runProgram(k ? PRISM_CLI_SCALAR_PATH : PRISM_CLI_PATH, args, 300);
            ASSERT_EQ(r.status, 0) << r.err;
            bytes[k][0] = readBytes(png);
            bytes[k][1] = readBytes(pfm);
            ASSERT_GT(bytes[k][0].size(), 100u);
        }
        EXPECT_TRUE(bytes[0][0] == bytes[1][0]) << "the colour image differs with the SIMD paths compiled out";
        EXPECT_TRUE(bytes[0][1] == bytes[1][1]) << "the depth image differs with the SIMD paths compiled out";
    }
}

/// PRISM_SIMD set for the programs a test runs, restored after.
class SimdEnvironment {
public:
    explicit SimdEnvironment(const char* value) {
        if (const char* v = std::getenv("PRISM_SIMD")) saved_ = v, had_ = true;
        ::setenv("PRISM_SIMD", value, 1);
    }
    ~SimdEnvironment() {
        if (had_) ::setenv("PRISM_SIMD", saved_.c_str(), 1);
        else ::unsetenv("PRISM_SIMD");
    }
    SimdEnvironment(const SimdEnvironment&) = delete;
    SimdEnvironment& operator=(const SimdEnvironment&) = delete;

private:
    std::string saved_;
    bool had_ = false;
};

TEST_P(Determinism, SameBytesOnEverySimdPath) {
    // PRISM_SIMD=scalar, avx2, avx512 (those this CPU has): the same colour and depth bytes, and
    // --stats names the path that ran.
    const std::string renderer = GetParam();
    const std::string scratch = scratchDir("determinism-paths-" + renderer);
    int paths = 0;
    for (const Case& c : scenes()) {
        SCOPED_TRACE(c.name + " / " + renderer);
        std::string first[2];
        for (SimdPath path : {SimdPath::Scalar, SimdPath::Avx2, SimdPath::Avx512}) {
            if (!simdPathAvailable(path)) continue;
            const std::string name = simdPathName(path);
            const std::string png = scratch + "/" + c.name + "-" + name + ".png";
            const std::string pfm = scratch + "/" + c.name + "-" + name + ".pfm";
            std::vector<std::string> args = renderArgs(c, renderer, png, 2);
            args.insert(args.end(), {"--depth-out", pfm, "--stats"});
            const SimdEnvironment env(name.c_str());
            const Outcome r = runPrism(args, 300);
            ASSERT_EQ(r.status, 0) << r.err;
            // The last line of --stats: the ray caster runs the path asked for; the rasterizer
            // runs AVX2 for avx2 and avx512 (it has no AVX-512 kernels yet).
            const std::string ran = renderer == "raster" && path == SimdPath::Avx512 ? "avx2" : name;
            const std::string last = r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1);
            EXPECT_NE(last.find(" simd=" + ran + "\n"), std::string::npos) << last;
            const std::string bytes[2] = {readBytes(png), readBytes(pfm)};
            ASSERT_GT(bytes[0].size(), 100u);
            if (path == SimdPath::Scalar) {
                first[0] = bytes[0], first[1] = bytes[1];
                continue;
            }
            ++paths;
            EXPECT_TRUE(bytes[0] == first[0]) << name << ": the colour image differs from the scalar path's";
            EXPECT_TRUE(bytes[1] == first[1]) << name << ": the depth image differs from the scalar path's";
        }
    }
    if (paths == 0) GTEST_SKIP() << "this CPU has the scalar path only";
}

TEST(SimdEnvironmentValues, BadOrMissingPathIsAnError) {
    {
        const SimdEnvironment env("sse4");
        const Outcome r = runPrism({"render", "--width", "8", "--height", "8", "--quiet", "-o", scratchDir("simd-env") + "/x.png"});
        EXPECT_NE(r.status, 0);
        EXPECT_NE(r.err.find("PRISM_SIMD: 'sse4' is not a SIMD path"), std::string::npos) << r.err;
    }
    for (SimdPath path : {SimdPath::Avx2, SimdPath::Avx512}) {
        if (simdPathAvailable(path)) continue;
        const SimdEnvironment env(simdPathName(path));
        const std::string out = scratchDir("simd-env-missing") + "/x.png";
        const Outcome r = runPrism({"render", "--renderer", "raycast", "--width", "8", "--height", "8", "--quiet", "-o", out});
        EXPECT_NE(r.status, 0);
        EXPECT_NE(r.err.find("this CPU does not have it"), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out));
    }
}

INSTANTIATE_TEST_SUITE_P(Renderers, Determinism, ::testing::Values("raster", "raycast"));

}  // namespace
}  // namespace prism::test
