// prism/math/vec.h -- small fixed-size vectors.
//
// Conventions (shared by all of prism, the OpenGL ones): column vectors, right-handed world,
// the camera looks down -Z. TVec<T> is templated so the math core can be checked in double
// against references while the renderers run in float (Vec3 = TVec3<float>).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace prism {

template <typename T>
struct TVec2 {
    T x{}, y{};
    constexpr TVec2() = default;
    constexpr TVec2(T x_, T y_) : x(x_), y(y_) {}
    template <typename U>
    constexpr explicit TVec2(const TVec2<U>& v) : x(T(v.x)), y(T(v.y)) {}
    constexpr T& operator[](int i) { return i == 0 ? x : y; }
    constexpr const T& operator[](int i) const { return i == 0 ? x : y; }
};

template <typename T>
struct TVec3 {
    T x{}, y{}, z{};
    constexpr TVec3() = default;
    constexpr TVec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit TVec3(T s) : x(s), y(s), z(s) {}
    template <typename U>
    constexpr explicit TVec3(const TVec3<U>& v) : x(T(v.x)), y(T(v.y)), z(T(v.z)) {}
    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

template <typename T>
struct TVec4 {
    T x{}, y{}, z{}, w{};
    constexpr TVec4() = default;
    constexpr TVec4(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}
    constexpr TVec4(const TVec3<T>& v, T w_) : x(v.x), y(v.y), z(v.z), w(w_) {}
    template <typename U>
    constexpr explicit TVec4(const TVec4<U>& v) : x(T(v.x)), y(T(v.y)), z(T(v.z)), w(T(v.w)) {}
    constexpr TVec3<T> xyz() const { return {x, y, z}; }
    constexpr T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
    constexpr const T& operator[](int i) const { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
};

using Vec2 = TVec2<float>;
using Vec3 = TVec3<float>;
using Vec4 = TVec4<float>;
using Vec2d = TVec2<double>;
using Vec3d = TVec3<double>;
using Vec4d = TVec4<double>;
using Vec2i = TVec2<int>;

// ---- component-wise arithmetic --------------------------------------------------------------
#define PRISM_VEC_OPS(V, ...)                                                                              \
    template <typename T> constexpr V<T> operator+(const V<T>& a, const V<T>& b) { return {__VA_ARGS__(+)}; } \
    template <typename T> constexpr V<T> operator-(const V<T>& a, const V<T>& b) { return {__VA_ARGS__(-)}; } \
    template <typename T> constexpr V<T> operator*(const V<T>& a, const V<T>& b) { return {__VA_ARGS__(*)}; } \
    template <typename T> constexpr V<T> operator/(const V<T>& a, const V<T>& b) { return {__VA_ARGS__(/)}; }

#define PRISM_V2(op) a.x op b.x, a.y op b.y
#define PRISM_V3(op) a.x op b.x, a.y op b.y, a.z op b.z
#define PRISM_V4(op) a.x op b.x, a.y op b.y, a.z op b.z, a.w op b.w
PRISM_VEC_OPS(TVec2, PRISM_V2)
PRISM_VEC_OPS(TVec3, PRISM_V3)
PRISM_VEC_OPS(TVec4, PRISM_V4)
#undef PRISM_V2
#undef PRISM_V3
#undef PRISM_V4
#undef PRISM_VEC_OPS

template <typename T> constexpr TVec2<T> operator*(const TVec2<T>& a, T s) { return {a.x * s, a.y * s}; }
template <typename T> constexpr TVec3<T> operator*(const TVec3<T>& a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T> constexpr TVec4<T> operator*(const TVec4<T>& a, T s) { return {a.x * s, a.y * s, a.z * s, a.w * s}; }
template <typename T> constexpr TVec2<T> operator*(T s, const TVec2<T>& a) { return a * s; }
template <typename T> constexpr TVec3<T> operator*(T s, const TVec3<T>& a) { return a * s; }
template <typename T> constexpr TVec4<T> operator*(T s, const TVec4<T>& a) { return a * s; }
template <typename T> constexpr TVec2<T> operator/(const TVec2<T>& a, T s) { return {a.x / s, a.y / s}; }
template <typename T> constexpr TVec3<T> operator/(const TVec3<T>& a, T s) { return {a.x / s, a.y / s, a.z / s}; }
template <typename T> constexpr TVec4<T> operator/(const TVec4<T>& a, T s) { return {a.x / s, a.y / s, a.z / s, a.w / s}; }
template <typename T> constexpr TVec2<T> operator-(const TVec2<T>& a) { return {-a.x, -a.y}; }
template <typename T> constexpr TVec3<T> operator-(const TVec3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <typename T> constexpr TVec4<T> operator-(const TVec4<T>& a) { return {-a.x, -a.y, -a.z, -a.w}; }

template <typename T> constexpr TVec2<T>& operator+=(TVec2<T>& a, const TVec2<T>& b) { return a = a + b; }
template <typename T> constexpr TVec3<T>& operator+=(TVec3<T>& a, const TVec3<T>& b) { return a = a + b; }
template <typename T> constexpr TVec4<T>& operator+=(TVec4<T>& a, const TVec4<T>& b) { return a = a + b; }
template <typename T> constexpr TVec2<T>& operator-=(TVec2<T>& a, const TVec2<T>& b) { return a = a - b; }
template <typename T> constexpr TVec3<T>& operator-=(TVec3<T>& a, const TVec3<T>& b) { return a = a - b; }
template <typename T> constexpr TVec4<T>& operator-=(TVec4<T>& a, const TVec4<T>& b) { return a = a - b; }
template <typename T> constexpr TVec3<T>& operator*=(TVec3<T>& a, T s) { return a = a * s; }
template <typename T> constexpr TVec4<T>& operator*=(TVec4<T>& a, T s) { return a = a * s; }

template <typename T> constexpr bool operator==(const TVec2<T>& a, const TVec2<T>& b) { return a.x == b.x && a.y == b.y; }
template <typename T> constexpr bool operator==(const TVec3<T>& a, const TVec3<T>& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
template <typename T> constexpr bool operator==(const TVec4<T>& a, const TVec4<T>& b) { return a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w; }

// ---- geometric operations --------------------------------------------------------------------
template <typename T> constexpr T dot(const TVec2<T>& a, const TVec2<T>& b) { return a.x * b.x + a.y * b.y; }
template <typename T> constexpr T dot(const TVec3<T>& a, const TVec3<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <typename T> constexpr T dot(const TVec4<T>& a, const TVec4<T>& b) { return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w; }

/// The right-handed cross product: cross(x, y) = z.
template <typename T>
constexpr TVec3<T> cross(const TVec3<T>& a, const TVec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
/// The z component of the 2D cross product: twice the signed area of (0, a, b).
template <typename T> constexpr T cross(const TVec2<T>& a, const TVec2<T>& b) { return a.x * b.y - a.y * b.x; }

template <typename V> inline auto length(const V& v) { return std::sqrt(dot(v, v)); }
template <typename V> constexpr auto lengthSquared(const V& v) { return dot(v, v); }
/// v / |v|. The caller guarantees |v| > 0; a zero vector gives NaN, as the math says.
template <typename V> inline V normalize(const V& v) { return v / length(v); }
template <typename V> inline auto distance(const V& a, const V& b) { return length(a - b); }

template <typename T> constexpr TVec3<T> min(const TVec3<T>& a, const TVec3<T>& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
template <typename T> constexpr TVec3<T> max(const TVec3<T>& a, const TVec3<T>& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
template <typename T> constexpr T maxComponent(const TVec3<T>& a) { return std::max(a.x, std::max(a.y, a.z)); }
template <typename T> constexpr TVec3<T> lerp(const TVec3<T>& a, const TVec3<T>& b, T t) { return a + (b - a) * t; }
template <typename T> constexpr TVec3<T> clamp01(const TVec3<T>& a) {
    return {std::clamp(a.x, T(0), T(1)), std::clamp(a.y, T(0), T(1)), std::clamp(a.z, T(0), T(1))};
}
template <typename T> inline bool isFinite(const TVec3<T>& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
/// The mirror reflection of incident direction d about unit normal n.
template <typename T> constexpr TVec3<T> reflect(const TVec3<T>& d, const TVec3<T>& n) { return d - n * (T(2) * dot(d, n)); }

constexpr double kPi = 3.14159265358979323846;
template <typename T> constexpr T radians(T degrees) { return degrees * T(kPi / 180.0); }
template <typename T> constexpr T degrees(T radians_) { return radians_ * T(180.0 / kPi); }

}  // namespace prism
