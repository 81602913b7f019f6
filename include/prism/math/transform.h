// prism/math/transform.h -- modeling, viewing and projection transforms in homogeneous
// coordinates, each the matrix the OpenGL 1.x call of the same name builds (glTranslate,
// glRotate, gluLookAt, glOrtho, gluPerspective, glFrustum, glViewport).
//
// Angles are in degrees, as in OpenGL. Degenerate input (a zero-length axis, up parallel to the
// gaze, near <= 0, near == far...) throws prism::Error with a message; it never yields NaN.
#pragma once

#include "prism/math/mat.h"

namespace prism {

// ---- modeling transforms ---------------------------------------------------------------------
template <typename T> TMat4<T> translate(const TVec3<T>& t);
template <typename T> TMat4<T> scale(const TVec3<T>& s);
template <typename T> TMat4<T> rotateX(T degrees);
template <typename T> TMat4<T> rotateY(T degrees);
template <typename T> TMat4<T> rotateZ(T degrees);
/// Rotation by `degrees` about `axis` (any length > 0), counter-clockwise looking down the axis
/// towards the origin: Rodrigues' formula R = cos(a) I + sin(a) [k]x + (1 - cos(a)) k k^T.
template <typename T> TMat4<T> rotate(T degrees, const TVec3<T>& axis);
/// Shear: x' = x + xy*y + xz*z, y' = y + yx*x + yz*z, z' = z + zx*x + zy*y.
template <typename T> TMat4<T> shear(T xy, T xz, T yx, T yz, T zx, T zy);
/// The normal matrix: the inverse transpose of M's upper 3x3, which keeps normals
/// perpendicular to surfaces under non-uniform scale and shear.
template <typename T> TMat3<T> normalMatrix(const TMat4<T>& m);

// ---- the viewing transform -------------------------------------------------------------------
/// The camera frame and the two factors of the viewing transform V = R * T.
template <typename T>
struct TLookAt {
    TVec3<T> u, v, w;  ///< camera axes in world space: right, up, backwards (gaze = -w)
    TMat4<T> rotation;     ///< R: rows u, v, w
    TMat4<T> translation;  ///< T: translation by -eye
    TMat4<T> view;         ///< V = R * T
};
/// w = normalize(eye - target), u = normalize(up x w), v = w x u; R's rows are u, v, w and
/// T translates by -eye, so V maps the eye to the origin and the target onto the -Z axis.
template <typename T> TLookAt<T> lookAtFrame(const TVec3<T>& eye, const TVec3<T>& target, const TVec3<T>& up);
template <typename T> TMat4<T> lookAt(const TVec3<T>& eye, const TVec3<T>& target, const TVec3<T>& up);

// ---- projections to clip space ---------------------------------------------------------------
/// glOrtho: maps [l,r] x [b,t] x [-n,-f] (camera space) to the NDC cube [-1,1]^3.
template <typename T> TMat4<T> orthographic(T l, T r, T b, T t, T n, T f);
/// glFrustum: the perspective frustum with near-plane window [l,r] x [b,t] at distance n.
template <typename T> TMat4<T> frustum(T l, T r, T b, T t, T n, T f);
/// gluPerspective: vertical field of view fovy (degrees), aspect = width / height.
template <typename T> TMat4<T> perspective(T fovyDegrees, T aspect, T n, T f);
/// The "squish" matrix of the perspective-to-orthographic construction: it maps the frustum
/// to the box [l,r] x [b,t] x [-f,-n] (in homogeneous coordinates, w = -z), keeping points on
/// the near and far planes on them.
template <typename T> TMat4<T> perspectiveToOrthographic(T n, T f);
/// gluPerspective written as M_ortho * M_persp->ortho; equal to perspective() (tested).
template <typename T> TMat4<T> perspectiveAsSquish(T fovyDegrees, T aspect, T n, T f);
/// glViewport(0, 0, width, height) with glDepthRange(0, 1): NDC to window coordinates,
/// x_w = (x + 1) width / 2, y_w = (y + 1) height / 2, z_w = (z + 1) / 2. Window y grows upwards.
template <typename T> TMat4<T> viewport(T width, T height);

#define PRISM_TRANSFORM_EXTERN(T)                                                            \
    extern template TMat4<T> translate(const TVec3<T>&);                                     \
    extern template TMat4<T> scale(const TVec3<T>&);                                         \
    extern template TMat4<T> rotateX(T);                                                     \
    extern template TMat4<T> rotateY(T);                                                     \
    extern template TMat4<T> rotateZ(T);                                                     \
    extern template TMat4<T> rotate(T, const TVec3<T>&);                                     \
    extern template TMat4<T> shear(T, T, T, T, T, T);                                        \
    extern template TMat3<T> normalMatrix(const TMat4<T>&);                                  \
    extern template TLookAt<T> lookAtFrame(const TVec3<T>&, const TVec3<T>&, const TVec3<T>&); \
    extern template TMat4<T> lookAt(const TVec3<T>&, const TVec3<T>&, const TVec3<T>&);      \
    extern template TMat4<T> orthographic(T, T, T, T, T, T);                                 \
    extern template TMat4<T> frustum(T, T, T, T, T, T);                                      \
    extern template TMat4<T> perspective(T, T, T, T);                                        \
    extern template TMat4<T> perspectiveToOrthographic(T, T);                                \
    extern template TMat4<T> perspectiveAsSquish(T, T, T, T);                                \
    extern template TMat4<T> viewport(T, T);
PRISM_TRANSFORM_EXTERN(float)
PRISM_TRANSFORM_EXTERN(double)
#undef PRISM_TRANSFORM_EXTERN

}  // namespace prism
