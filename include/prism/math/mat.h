// prism/math/mat.h -- 3x3 and 4x4 matrices.
//
// Column-major storage as OpenGL: c[j] is column j, m(i, j) is row i, column j. Column vectors:
// p' = M * p, so a composition reads right to left (MVP = P * V * M).
#pragma once

#include "prism/math/vec.h"

namespace prism {

template <typename T>
struct TMat3 {
    TVec3<T> c[3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};  // identity by default

    constexpr TMat3() = default;
    /// From columns.
    constexpr TMat3(const TVec3<T>& c0, const TVec3<T>& c1, const TVec3<T>& c2) : c{c0, c1, c2} {}
    template <typename U>
    constexpr explicit TMat3(const TMat3<U>& m) : c{TVec3<T>(m.c[0]), TVec3<T>(m.c[1]), TVec3<T>(m.c[2])} {}
    /// From rows, in reading order.
    static constexpr TMat3 rows(const TVec3<T>& r0, const TVec3<T>& r1, const TVec3<T>& r2) {
        return TMat3({r0.x, r1.x, r2.x}, {r0.y, r1.y, r2.y}, {r0.z, r1.z, r2.z});
    }
    constexpr T& operator()(int row, int col) { return c[col][row]; }
    constexpr const T& operator()(int row, int col) const { return c[col][row]; }
    constexpr TVec3<T> row(int i) const { return {c[0][i], c[1][i], c[2][i]}; }
};

template <typename T>
struct TMat4 {
    TVec4<T> c[4]{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};  // identity by default

    constexpr TMat4() = default;
    /// From columns.
    constexpr TMat4(const TVec4<T>& c0, const TVec4<T>& c1, const TVec4<T>& c2, const TVec4<T>& c3)
        : c{c0, c1, c2, c3} {}
    template <typename U>
    constexpr explicit TMat4(const TMat4<U>& m)
        : c{TVec4<T>(m.c[0]), TVec4<T>(m.c[1]), TVec4<T>(m.c[2]), TVec4<T>(m.c[3])} {}
    /// From rows, in reading order (how the textbooks print matrices).
    static constexpr TMat4 rows(const TVec4<T>& r0, const TVec4<T>& r1, const TVec4<T>& r2, const TVec4<T>& r3) {
        return TMat4({r0.x, r1.x, r2.x, r3.x}, {r0.y, r1.y, r2.y, r3.y}, {r0.z, r1.z, r2.z, r3.z},
                     {r0.w, r1.w, r2.w, r3.w});
    }
    /// The upper-left 3x3 block as a 4x4 with no translation.
    static constexpr TMat4 fromMat3(const TMat3<T>& m) {
        return TMat4({m.c[0], 0}, {m.c[1], 0}, {m.c[2], 0}, {0, 0, 0, 1});
    }
    constexpr T& operator()(int row, int col) { return c[col][row]; }
    constexpr const T& operator()(int row, int col) const { return c[col][row]; }
    constexpr TVec4<T> row(int i) const { return {c[0][i], c[1][i], c[2][i], c[3][i]}; }
    constexpr TMat3<T> upper3x3() const { return TMat3<T>(c[0].xyz(), c[1].xyz(), c[2].xyz()); }
    /// Column-major element pointer, as glLoadMatrix expects.
    const T* data() const { return &c[0].x; }
};

using Mat3 = TMat3<float>;
using Mat4 = TMat4<float>;
using Mat3d = TMat3<double>;
using Mat4d = TMat4<double>;

// ---- products --------------------------------------------------------------------------------
template <typename T>
constexpr TVec3<T> operator*(const TMat3<T>& m, const TVec3<T>& v) {
    return m.c[0] * v.x + m.c[1] * v.y + m.c[2] * v.z;
}
template <typename T>
constexpr TVec4<T> operator*(const TMat4<T>& m, const TVec4<T>& v) {
    return m.c[0] * v.x + m.c[1] * v.y + m.c[2] * v.z + m.c[3] * v.w;
}
template <typename T>
constexpr TMat3<T> operator*(const TMat3<T>& a, const TMat3<T>& b) {
    return TMat3<T>(a * b.c[0], a * b.c[1], a * b.c[2]);
}
template <typename T>
constexpr TMat4<T> operator*(const TMat4<T>& a, const TMat4<T>& b) {
    return TMat4<T>(a * b.c[0], a * b.c[1], a * b.c[2], a * b.c[3]);
}
template <typename T>
constexpr bool operator==(const TMat4<T>& a, const TMat4<T>& b) {
    return a.c[0] == b.c[0] && a.c[1] == b.c[1] && a.c[2] == b.c[2] && a.c[3] == b.c[3];
}

/// M * (p, 1), without the perspective divide: for affine M the result's w is 1.
template <typename T>
constexpr TVec3<T> transformPoint(const TMat4<T>& m, const TVec3<T>& p) {
    return (m.c[0] * p.x + m.c[1] * p.y + m.c[2] * p.z + m.c[3]).xyz();
}
/// M * (v, 0): directions ignore translation.
template <typename T>
constexpr TVec3<T> transformVector(const TMat4<T>& m, const TVec3<T>& v) {
    return (m.c[0] * v.x + m.c[1] * v.y + m.c[2] * v.z).xyz();
}

// ---- transpose, determinant, inverse (defined in src/math/mat.cpp) ----------------------------
template <typename T> TMat3<T> transpose(const TMat3<T>& m);
template <typename T> TMat4<T> transpose(const TMat4<T>& m);
template <typename T> T determinant(const TMat3<T>& m);
template <typename T> T determinant(const TMat4<T>& m);
/// The inverse by cofactors. Throws prism::Error when the matrix is singular (|det| tiny
/// relative to the size of its entries), so a degenerate transform never turns into NaN.
template <typename T> TMat3<T> inverse(const TMat3<T>& m);
template <typename T> TMat4<T> inverse(const TMat4<T>& m);

#define PRISM_MAT_EXTERN(T)                                   \
    extern template TMat3<T> transpose(const TMat3<T>&);      \
    extern template TMat4<T> transpose(const TMat4<T>&);      \
    extern template T determinant(const TMat3<T>&);           \
    extern template T determinant(const TMat4<T>&);           \
    extern template TMat3<T> inverse(const TMat3<T>&);        \
    extern template TMat4<T> inverse(const TMat4<T>&);
PRISM_MAT_EXTERN(float)
PRISM_MAT_EXTERN(double)
#undef PRISM_MAT_EXTERN

}  // namespace prism
