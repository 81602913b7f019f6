// tests/support/same_bytes.h -- exact comparison of arrays and framebuffers, byte for byte (NaN
// payloads and signed zeros included), for the tests that require two paths to give the same
// output bytes (SIMD and scalar, batches, windows, tiny triangles).
#pragma once

#include <gtest/gtest.h>

#include <cstring>

#include "prism/image/framebuffer.h"

namespace prism::test {

/// Whether two contiguous arrays (std::vector or alike) hold the same elements, byte for byte.
template <typename Array>
bool sameBytes(const Array& a, const Array& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

/// Expects colour, depth, distance and every AOV plane of two framebuffers to be byte-identical.
inline void expectSameFramebuffer(const Framebuffer& a, const Framebuffer& b) {
    EXPECT_TRUE(sameBytes(a.color, b.color));
    EXPECT_TRUE(sameBytes(a.depth, b.depth));
    EXPECT_TRUE(sameBytes(a.distance, b.distance));
    EXPECT_TRUE(sameBytes(a.normal, b.normal));
    EXPECT_TRUE(sameBytes(a.uv, b.uv));
    EXPECT_TRUE(sameBytes(a.triangleId, b.triangleId));
}

}  // namespace prism::test
