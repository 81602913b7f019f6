// docs/ALGORITHMS.md section 1 writes out T, S, Rx, Ry, Rz, Rodrigues' rotation, glOrtho and
// glFrustum symbolically; these are those formulas typed in from the document, entry by entry,
// compared with the library's functions at arbitrary arguments.
#include <gtest/gtest.h>

#include <cmath>

#include "prism/math/transform.h"

using namespace prism;

namespace {

Mat4d rows(std::initializer_list<double> v) {
    Mat4d m;
    auto it = v.begin();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = *it++;
    return m;
}

void expectNear(const Mat4d& a, const Mat4d& b) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) EXPECT_NEAR(a(r, c), b(r, c), 1e-12) << "row " << r << " column " << c;
}

}  // namespace

TEST(Transforms, SymbolicMatricesOfTheDocs) {
    const double tx = 1.5, ty = -2, tz = 0.25, sx = 2, sy = 3, sz = -0.5, deg = 37;
    const double a = deg * M_PI / 180, c = std::cos(a), s = std::sin(a);
    expectNear(translate(Vec3d(tx, ty, tz)), rows({1, 0, 0, tx, 0, 1, 0, ty, 0, 0, 1, tz, 0, 0, 0, 1}));
    expectNear(scale(Vec3d(sx, sy, sz)), rows({sx, 0, 0, 0, 0, sy, 0, 0, 0, 0, sz, 0, 0, 0, 0, 1}));
    expectNear(rotateX(deg), rows({1, 0, 0, 0, 0, c, -s, 0, 0, s, c, 0, 0, 0, 0, 1}));
    expectNear(rotateY(deg), rows({c, 0, s, 0, 0, 1, 0, 0, -s, 0, c, 0, 0, 0, 0, 1}));
    expectNear(rotateZ(deg), rows({c, -s, 0, 0, s, c, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}));
    // Rodrigues about a non-unit axis (normalized first).
    const Vec3d axis(1, -2, 2);
    const Vec3d k = axis / 3.0;
    const double kx = k.x, ky = k.y, kz = k.z, C = 1 - c;
    expectNear(rotate(deg, axis), rows({c + kx * kx * C, kx * ky * C - kz * s, kx * kz * C + ky * s, 0,
                                        ky * kx * C + kz * s, c + ky * ky * C, ky * kz * C - kx * s, 0,
                                        kz * kx * C - ky * s, kz * ky * C + kx * s, c + kz * kz * C, 0,
                                        0, 0, 0, 1}));
    const double l = -1.5, r = 2, b = -0.75, t = 1.25, n = 0.5, f = 40;
    expectNear(orthographic(l, r, b, t, n, f), rows({2 / (r - l), 0, 0, -(r + l) / (r - l),
                                                     0, 2 / (t - b), 0, -(t + b) / (t - b),
                                                     0, 0, -2 / (f - n), -(f + n) / (f - n),
                                                     0, 0, 0, 1}));
    expectNear(frustum(l, r, b, t, n, f), rows({2 * n / (r - l), 0, (r + l) / (r - l), 0,
                                                0, 2 * n / (t - b), (t + b) / (t - b), 0,
                                                0, 0, -(f + n) / (f - n), -2 * f * n / (f - n),
                                                0, 0, -1, 0}));
    const double fovy = 50, aspect = 1.6, top = n * std::tan(fovy * M_PI / 360), right = top * aspect;
    expectNear(perspective(fovy, aspect, n, f), frustum(-right, right, -top, top, n, f));
}
