// Modeling, viewing and projection matrices.
#include "prism/math/transform.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "prism/util/error.h"

namespace prism {

namespace {
template <typename T>
void requireFinite(T value, const char* what) {
    if (!std::isfinite(value)) throw Error(std::string(what) + " must be a finite number");
}
template <typename T>
void requireFinite(const TVec3<T>& v, const char* what) {
    if (!isFinite(v)) throw Error(std::string(what) + " must have finite coordinates");
}
}  // namespace

template <typename T>
TMat4<T> translate(const TVec3<T>& t) {
    requireFinite(t, "translation");
    TMat4<T> m;
    m.c[3] = {t, 1};
    return m;
}

template <typename T>
TMat4<T> scale(const TVec3<T>& s) {
    requireFinite(s, "scale");
    TMat4<T> m;
    m(0, 0) = s.x;
    m(1, 1) = s.y;
    m(2, 2) = s.z;
    return m;
}

template <typename T>
TMat4<T> rotateX(T deg) {
    return rotate(deg, TVec3<T>(1, 0, 0));
}
template <typename T>
TMat4<T> rotateY(T deg) {
    return rotate(deg, TVec3<T>(0, 1, 0));
}
template <typename T>
TMat4<T> rotateZ(T deg) {
    return rotate(deg, TVec3<T>(0, 0, 1));
}

template <typename T>
TMat4<T> rotate(T deg, const TVec3<T>& axis) {
    requireFinite(deg, "rotation angle");
    requireFinite(axis, "rotation axis");
    const T len = length(axis);
    if (!(len > T(0))) throw Error("rotation axis has zero length");
    const TVec3<T> k = axis / len;
    const T a = radians(deg), cs = std::cos(a), sn = std::sin(a), oc = T(1) - cs;
    // Rodrigues: R = cos(a) I + sin(a) [k]x + (1 - cos(a)) k k^T, written out by rows.
    return TMat4<T>::rows({cs + oc * k.x * k.x, oc * k.x * k.y - sn * k.z, oc * k.x * k.z + sn * k.y, 0},
                          {oc * k.y * k.x + sn * k.z, cs + oc * k.y * k.y, oc * k.y * k.z - sn * k.x, 0},
                          {oc * k.z * k.x - sn * k.y, oc * k.z * k.y + sn * k.x, cs + oc * k.z * k.z, 0},
                          {0, 0, 0, 1});
}

template <typename T>
TMat4<T> shear(T xy, T xz, T yx, T yz, T zx, T zy) {
    return TMat4<T>::rows({1, xy, xz, 0}, {yx, 1, yz, 0}, {zx, zy, 1, 0}, {0, 0, 0, 1});
}

namespace {
/// A power of two that brings `largest` near 1, or 1 when it is already in [2^-30, 2^30]. Scaling
/// by a power of two is exact, so a vector or matrix scaled by it keeps its direction bit for bit,
/// while products of its components no longer overflow or underflow (a model of extent 1e20
/// or 1e-30, coordinates near 1e30).
template <typename T>
T rescaleFactor(T largest) {
    if (!(largest > T(0)) || !std::isfinite(largest)) return T(1);
    int e = 0;
    (void)std::frexp(largest, &e);
    return e >= -30 && e <= 30 ? T(1) : std::ldexp(T(1), -e);
}

template <typename T>
T largestComponent(const TVec3<T>& v) {
    return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
}

/// v / |v|, computed so that |v| neither overflows nor underflows (0 for a zero or non-finite v).
template <typename T>
TVec3<T> unitOrZero(const TVec3<T>& v, T& lengthOut) {
    const T k = rescaleFactor(largestComponent(v));
    const TVec3<T> s = v * k;
    const T len = length(s);
    lengthOut = len / k;
    return len > T(0) && std::isfinite(len) ? s / len : TVec3<T>(0, 0, 0);
}
}  // namespace

template <typename T>
TMat3<T> normalMatrix(const TMat4<T>& m) {
    // The inverse transpose up to a positive power-of-two factor (normals are renormalised after
    // it): a matrix of scale 1e20 or 1e-30 would otherwise overflow or underflow its determinant.
    TMat3<T> a = m.upper3x3();
    T largest = 0;
    for (const auto& col : a.c) largest = std::max(largest, largestComponent(col));
    const T k = rescaleFactor(largest);
    if (k != T(1))
        for (auto& col : a.c) col = col * k;
    return transpose(inverse(a));
}

template <typename T>
TLookAt<T> lookAtFrame(const TVec3<T>& eye, const TVec3<T>& target, const TVec3<T>& up) {
    requireFinite(eye, "eye");
    requireFinite(target, "target");
    requireFinite(up, "up");
    // Directions are normalised with a power-of-two prescale when their length would overflow or
    // underflow (an eye 1e30 away from its target); otherwise exactly as v / |v|.
    const TVec3<T> gaze = eye - target;
    if (!isFinite(gaze)) throw Error("the eye and the target are too far apart for the camera's arithmetic");
    T gazeLen = 0, upLen = 0, sideLen = 0;
    TLookAt<T> f;
    f.w = unitOrZero(gaze, gazeLen);
    if (!(gazeLen > T(0))) throw Error("the eye and the target are the same point: there is no gaze direction");
    const TVec3<T> upUnit = unitOrZero(up, upLen);
    if (!(upLen > T(0))) throw Error("the up vector has zero length");
    const TVec3<T> side = cross(upUnit, f.w);
    sideLen = length(side);
    if (!(sideLen > T(1e-6))) throw Error("the up vector is parallel to the gaze direction: the camera's roll is undefined");
    f.u = side / sideLen;
    f.v = cross(f.w, f.u);
    f.rotation = TMat4<T>::rows({f.u, 0}, {f.v, 0}, {f.w, 0}, {0, 0, 0, 1});
    f.translation = translate(-eye);
    f.view = f.rotation * f.translation;
    return f;
}

template <typename T>
TMat4<T> lookAt(const TVec3<T>& eye, const TVec3<T>& target, const TVec3<T>& up) {
    return lookAtFrame(eye, target, up).view;
}

namespace {
template <typename T>
void checkVolume(T l, T r, T b, T t, T n, T f, bool perspectiveVolume) {
    for (T x : {l, r, b, t, n, f}) requireFinite(x, "a projection bound");
    if (l == r) throw Error("projection: left == right, the view volume has no width");
    if (b == t) throw Error("projection: bottom == top, the view volume has no height");
    if (n == f) throw Error("projection: near == far, the view volume has no depth");
    if (perspectiveVolume && !(n > T(0))) throw Error("perspective projection: near must be > 0");
    if (perspectiveVolume && !(f > T(0))) throw Error("perspective projection: far must be > 0");
}
}  // namespace

template <typename T>
TMat4<T> orthographic(T l, T r, T b, T t, T n, T f) {
    checkVolume(l, r, b, t, n, f, false);
    return TMat4<T>::rows({T(2) / (r - l), 0, 0, -(r + l) / (r - l)},
                          {0, T(2) / (t - b), 0, -(t + b) / (t - b)},
                          {0, 0, T(-2) / (f - n), -(f + n) / (f - n)},
                          {0, 0, 0, 1});
}

template <typename T>
TMat4<T> frustum(T l, T r, T b, T t, T n, T f) {
    checkVolume(l, r, b, t, n, f, true);
    return TMat4<T>::rows({T(2) * n / (r - l), 0, (r + l) / (r - l), 0},
                          {0, T(2) * n / (t - b), (t + b) / (t - b), 0},
                          {0, 0, -(f + n) / (f - n), T(-2) * f * n / (f - n)},
                          {0, 0, -1, 0});
}

namespace {
template <typename T>
T halfHeightAtNear(T fovyDegrees, T aspect, T n) {
    requireFinite(fovyDegrees, "fovy");
    requireFinite(aspect, "aspect");
    if (!(fovyDegrees > T(0) && fovyDegrees < T(180)))
        throw Error("perspective projection: fovy must be in (0, 180) degrees");
    if (!(aspect > T(0))) throw Error("perspective projection: aspect must be > 0");
    if (!(n > T(0))) throw Error("perspective projection: near must be > 0");
    return n * std::tan(radians(fovyDegrees) / T(2));
}
}  // namespace

template <typename T>
TMat4<T> perspective(T fovyDegrees, T aspect, T n, T f) {
    const T top = halfHeightAtNear(fovyDegrees, aspect, n);
    return frustum(-top * aspect, top * aspect, -top, top, n, f);
}

template <typename T>
TMat4<T> perspectiveToOrthographic(T n, T f) {
    if (!(n > T(0)) || !(f > T(0)) || n == f) throw Error("perspective projection: need 0 < near != far");
    // (x, y, z, 1) -> (n x, n y, (n + f) z + n f, -z): after the divide by w = -z, z = -n and
    // z = -f stay where they are and x, y shrink by n / -z.
    return TMat4<T>::rows({n, 0, 0, 0}, {0, n, 0, 0}, {0, 0, n + f, n * f}, {0, 0, -1, 0});
}

template <typename T>
TMat4<T> perspectiveAsSquish(T fovyDegrees, T aspect, T n, T f) {
    const T top = halfHeightAtNear(fovyDegrees, aspect, n);
    return orthographic(-top * aspect, top * aspect, -top, top, n, f) * perspectiveToOrthographic(n, f);
}

template <typename T>
TMat4<T> viewport(T width, T height) {
    if (!(width > T(0)) || !(height > T(0))) throw Error("viewport: width and height must be > 0");
    return TMat4<T>::rows({width / T(2), 0, 0, width / T(2)},
                          {0, height / T(2), 0, height / T(2)},
                          {0, 0, T(0.5), T(0.5)},
                          {0, 0, 0, 1});
}

#define PRISM_TRANSFORM_INSTANTIATE(T)                                                \
    template TMat4<T> translate(const TVec3<T>&);                                     \
    template TMat4<T> scale(const TVec3<T>&);                                         \
    template TMat4<T> rotateX(T);                                                     \
    template TMat4<T> rotateY(T);                                                     \
    template TMat4<T> rotateZ(T);                                                     \
    template TMat4<T> rotate(T, const TVec3<T>&);                                     \
    template TMat4<T> shear(T, T, T, T, T, T);                                        \
    template TMat3<T> normalMatrix(const TMat4<T>&);                                  \
    template TLookAt<T> lookAtFrame(const TVec3<T>&, const TVec3<T>&, const TVec3<T>&); \
    template TMat4<T> lookAt(const TVec3<T>&, const TVec3<T>&, const TVec3<T>&);      \
    template TMat4<T> orthographic(T, T, T, T, T, T);                                 \
    template TMat4<T> frustum(T, T, T, T, T, T);                                      \
    template TMat4<T> perspective(T, T, T, T);                                        \
    template TMat4<T> perspectiveToOrthographic(T, T);                                \
    template TMat4<T> perspectiveAsSquish(T, T, T, T);                                \
    template TMat4<T> viewport(T, T);
PRISM_TRANSFORM_INSTANTIATE(float)
PRISM_TRANSFORM_INSTANTIATE(double)

}  // namespace prism
