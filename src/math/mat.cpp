// Transpose, determinant and inverse of the small matrices.
#include "prism/math/mat.h"

#include <algorithm>
#include <cmath>

#include "prism/util/error.h"

namespace prism {

template <typename T>
TMat3<T> transpose(const TMat3<T>& m) {
    return TMat3<T>(m.row(0), m.row(1), m.row(2));
}

template <typename T>
TMat4<T> transpose(const TMat4<T>& m) {
    return TMat4<T>(m.row(0), m.row(1), m.row(2), m.row(3));
}

template <typename T>
T determinant(const TMat3<T>& m) {
    // det = c0 . (c1 x c2): the signed volume spanned by the columns.
    return dot(m.c[0], cross(m.c[1], m.c[2]));
}

template <typename T>
TMat3<T> inverse(const TMat3<T>& m) {
    // The rows of the inverse are the cross products of column pairs over the determinant.
    const TVec3<T> r0 = cross(m.c[1], m.c[2]);
    const TVec3<T> r1 = cross(m.c[2], m.c[0]);
    const TVec3<T> r2 = cross(m.c[0], m.c[1]);
    const T det = dot(m.c[0], r0);
    T scale = 0;
    for (const auto& col : m.c) scale = std::max({scale, std::abs(col.x), std::abs(col.y), std::abs(col.z)});
    if (!(std::abs(det) > scale * scale * scale * T(1e-12)) || !std::isfinite(det))
        throw Error("matrix is singular (determinant " + std::to_string(double(det)) + "), it has no inverse");
    return TMat3<T>::rows(r0 / det, r1 / det, r2 / det);
}

namespace {
// The 2x2 sub-determinants of rows (0,1) and rows (2,3), shared by det and inverse (Laplace
// expansion by complementary minors).
template <typename T>
struct Minors {
    T s0, s1, s2, s3, s4, s5, c5, c4, c3, c2, c1, c0;
    explicit Minors(const TMat4<T>& m) {
        auto a = [&](int r, int c) { return m(r, c); };
        s0 = a(0, 0) * a(1, 1) - a(1, 0) * a(0, 1);
        s1 = a(0, 0) * a(1, 2) - a(1, 0) * a(0, 2);
        s2 = a(0, 0) * a(1, 3) - a(1, 0) * a(0, 3);
        s3 = a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2);
        s4 = a(0, 1) * a(1, 3) - a(1, 1) * a(0, 3);
        s5 = a(0, 2) * a(1, 3) - a(1, 2) * a(0, 3);
        c5 = a(2, 2) * a(3, 3) - a(3, 2) * a(2, 3);
        c4 = a(2, 1) * a(3, 3) - a(3, 1) * a(2, 3);
        c3 = a(2, 1) * a(3, 2) - a(3, 1) * a(2, 2);
        c2 = a(2, 0) * a(3, 3) - a(3, 0) * a(2, 3);
        c1 = a(2, 0) * a(3, 2) - a(3, 0) * a(2, 2);
        c0 = a(2, 0) * a(3, 1) - a(3, 0) * a(2, 1);
    }
    T det() const { return s0 * c5 - s1 * c4 + s2 * c3 + s3 * c2 - s4 * c1 + s5 * c0; }
};
}  // namespace

template <typename T>
T determinant(const TMat4<T>& m) {
    return Minors<T>(m).det();
}

template <typename T>
TMat4<T> inverse(const TMat4<T>& m) {
    const Minors<T> k(m);
    const T det = k.det();
    T scale = 0;
    for (const auto& col : m.c)
        scale = std::max({scale, std::abs(col.x), std::abs(col.y), std::abs(col.z), std::abs(col.w)});
    const T s2 = scale * scale;
    if (!(std::abs(det) > s2 * s2 * T(1e-12)) || !std::isfinite(det))
        throw Error("matrix is singular (determinant " + std::to_string(double(det)) + "), it has no inverse");
    const T inv = T(1) / det;
    auto a = [&](int r, int c) { return m(r, c); };
    TMat4<T> r;
    // Adjugate (transpose of the cofactor matrix) over the determinant.
    r(0, 0) = (a(1, 1) * k.c5 - a(1, 2) * k.c4 + a(1, 3) * k.c3) * inv;
    r(0, 1) = (-a(0, 1) * k.c5 + a(0, 2) * k.c4 - a(0, 3) * k.c3) * inv;
    r(0, 2) = (a(3, 1) * k.s5 - a(3, 2) * k.s4 + a(3, 3) * k.s3) * inv;
    r(0, 3) = (-a(2, 1) * k.s5 + a(2, 2) * k.s4 - a(2, 3) * k.s3) * inv;
    r(1, 0) = (-a(1, 0) * k.c5 + a(1, 2) * k.c2 - a(1, 3) * k.c1) * inv;
    r(1, 1) = (a(0, 0) * k.c5 - a(0, 2) * k.c2 + a(0, 3) * k.c1) * inv;
    r(1, 2) = (-a(3, 0) * k.s5 + a(3, 2) * k.s2 - a(3, 3) * k.s1) * inv;
    r(1, 3) = (a(2, 0) * k.s5 - a(2, 2) * k.s2 + a(2, 3) * k.s1) * inv;
    r(2, 0) = (a(1, 0) * k.c4 - a(1, 1) * k.c2 + a(1, 3) * k.c0) * inv;
    r(2, 1) = (-a(0, 0) * k.c4 + a(0, 1) * k.c2 - a(0, 3) * k.c0) * inv;
    r(2, 2) = (a(3, 0) * k.s4 - a(3, 1) * k.s2 + a(3, 3) * k.s0) * inv;
    r(2, 3) = (-a(2, 0) * k.s4 + a(2, 1) * k.s2 - a(2, 3) * k.s0) * inv;
    r(3, 0) = (-a(1, 0) * k.c3 + a(1, 1) * k.c1 - a(1, 2) * k.c0) * inv;
    r(3, 1) = (a(0, 0) * k.c3 - a(0, 1) * k.c1 + a(0, 2) * k.c0) * inv;
    r(3, 2) = (-a(3, 0) * k.s3 + a(3, 1) * k.s1 - a(3, 2) * k.s0) * inv;
    r(3, 3) = (a(2, 0) * k.s3 - a(2, 1) * k.s1 + a(2, 2) * k.s0) * inv;
    return r;
}

#define PRISM_MAT_INSTANTIATE(T)                       \
    template TMat3<T> transpose(const TMat3<T>&);      \
    template TMat4<T> transpose(const TMat4<T>&);      \
    template T determinant(const TMat3<T>&);           \
    template T determinant(const TMat4<T>&);           \
    template TMat3<T> inverse(const TMat3<T>&);        \
    template TMat4<T> inverse(const TMat4<T>&);
PRISM_MAT_INSTANTIATE(float)
PRISM_MAT_INSTANTIATE(double)

}  // namespace prism
