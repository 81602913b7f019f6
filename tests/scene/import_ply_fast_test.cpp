// The PLY reader's fast paths (fixed-stride binary vertices, index-list-only faces) against
// its general reader, value by value: random layouts (attributes in any order among other
// properties, colours of three types, int and uint indices, polygons, both endians) give the
// same Mesh bit for bit, and broken files (a NaN position, an index out of range, a face of
// two corners, a truncated file, the triangle limit) the same error message.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "scene/import_common.h"
#include "support/random_ply.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

bool sameBits(const void* a, const void* b, std::size_t n) { return std::memcmp(a, b, n) == 0; }

template <class T>
bool sameArray(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || sameBits(a.data(), b.data(), a.size() * sizeof(T)));
}

TEST(ImportPlyFast, TheFastPathsGiveTheGeneralReadersMeshesAndErrors) {
    TempDir d;
    std::mt19937 rng(2);
    std::size_t fast = 0, files = 0, errors = 0;
    for (int i = 0; i < 120; ++i) {
        const Break brk = i < 60 ? Break::None : Break(1 + i % 5);
        const bool bigEndian = i % 10 == 9;
        const std::string path = d.write("p" + std::to_string(i) + ".ply", randomPly(rng, brk, bigEndian));
        ImportOptions options;
        if (i % 17 == 0) options.maxTriangles = 15;
        std::string fastError, generalError;
        Mesh a, b;
        fastError = errorOf([&] { a = import_detail::loadPlyWith(path, options, true, &fast); });
        generalError = errorOf([&] { b = import_detail::loadPlyWith(path, options, false); });
        EXPECT_EQ(fastError, generalError) << path;
        if (!fastError.empty()) {
            ++errors;
            continue;
        }
        ++files;
        EXPECT_TRUE(sameArray(a.positions, b.positions)) << path;
        EXPECT_TRUE(sameArray(a.normals, b.normals)) << path;
        EXPECT_TRUE(sameArray(a.uvs, b.uvs)) << path;
        EXPECT_TRUE(sameArray(a.colors, b.colors)) << path;
        EXPECT_EQ(a.indices, b.indices) << path;
    }
    EXPECT_GT(files, 50u);
    EXPECT_GT(errors, 40u);
    EXPECT_GT(fast, 3000u);  // the fast paths did read most of the vertices and faces
}

}  // namespace
}  // namespace prism::test
