// Cameras from intrinsics and poses (prism/scene/intrinsics.h).
#include "prism/scene/intrinsics.h"

#include <cmath>
#include <limits>
#include <cstdio>
#include <string>
#include <vector>

#include "prism/util/error.h"
#include "prism/util/simd.h"

#if defined(__x86_64__) && !defined(PRISM_NO_SIMD)
#include <immintrin.h>
#define PRISM_DEPTH_SIMD 1
#endif

namespace prism {

namespace {

// depth = float(double(distance) / sqrt(px^2 + py^2 + 1)), 0 where the distance is infinite,
// for as many pixels of a row as whole vectors cover; returns how many (the caller does the
// rest with the scalar formula). The packed sqrt and division are the same correctly rounded
// operations as the scalar ones, so the bytes do not depend on the path (std::sqrt's errno
// check keeps the compiler from vectorizing the scalar loop itself).
#if PRISM_DEPTH_SIMD
__attribute__((target("avx2"))) std::size_t depthRowAvx2(const float* d, const double* pxx, double pyy, float* out,
                                                         std::size_t w) {
    const __m256d one = _mm256_set1_pd(1.0), yy = _mm256_set1_pd(pyy);
    const __m256 inf = _mm256_set1_ps(std::numeric_limits<float>::infinity()), sign = _mm256_set1_ps(-0.0f);
    std::size_t x = 0;
    for (; x + 8 <= w; x += 8) {
        const __m256 dist = _mm256_loadu_ps(d + x);
        const __m256 isInf = _mm256_cmp_ps(_mm256_andnot_ps(sign, dist), inf, _CMP_EQ_OQ);
        if (_mm256_movemask_ps(isInf) == 0xff) {  // nothing drawn in these 8 pixels (the background)
            _mm256_storeu_ps(out + x, _mm256_setzero_ps());
            continue;
        }
        const __m256d lo = _mm256_cvtps_pd(_mm256_castps256_ps128(dist)), hi = _mm256_cvtps_pd(_mm256_extractf128_ps(dist, 1));
        const __m256d slo = _mm256_sqrt_pd(_mm256_add_pd(_mm256_add_pd(_mm256_loadu_pd(pxx + x), yy), one));
        const __m256d shi = _mm256_sqrt_pd(_mm256_add_pd(_mm256_add_pd(_mm256_loadu_pd(pxx + x + 4), yy), one));
        const __m256 z = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_div_pd(hi, shi)), _mm256_cvtpd_ps(_mm256_div_pd(lo, slo)));
        _mm256_storeu_ps(out + x, _mm256_andnot_ps(isInf, z));
    }
    return x;
}

std::size_t depthRowSse2(const float* d, const double* pxx, double pyy, float* out, std::size_t w) {
    const __m128d one = _mm_set1_pd(1.0), yy = _mm_set1_pd(pyy);
    const __m128 inf = _mm_set1_ps(std::numeric_limits<float>::infinity()), sign = _mm_set1_ps(-0.0f);
    std::size_t x = 0;
    for (; x + 4 <= w; x += 4) {
        const __m128 dist = _mm_loadu_ps(d + x);
        const __m128 isInf = _mm_cmpeq_ps(_mm_andnot_ps(sign, dist), inf);
        if (_mm_movemask_ps(isInf) == 0xf) {  // nothing drawn in these 4 pixels
            _mm_storeu_ps(out + x, _mm_setzero_ps());
            continue;
        }
        const __m128d lo = _mm_cvtps_pd(dist), hi = _mm_cvtps_pd(_mm_movehl_ps(dist, dist));
        const __m128d slo = _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_loadu_pd(pxx + x), yy), one));
        const __m128d shi = _mm_sqrt_pd(_mm_add_pd(_mm_add_pd(_mm_loadu_pd(pxx + x + 2), yy), one));
        const __m128 z = _mm_movelh_ps(_mm_cvtpd_ps(_mm_div_pd(lo, slo)), _mm_cvtpd_ps(_mm_div_pd(hi, shi)));
        _mm_storeu_ps(out + x, _mm_andnot_ps(isInf, z));
    }
    return x;
}
#endif

std::size_t depthRowSimd(const float* d, const double* pxx, double pyy, float* out, std::size_t w) {
#if PRISM_DEPTH_SIMD
    return simdPathAvailable(SimdPath::Avx2) ? depthRowAvx2(d, pxx, pyy, out, w) : depthRowSse2(d, pxx, pyy, out, w);
#else
    (void)d, (void)pxx, (void)pyy, (void)out, (void)w;
    return 0;
#endif
}

}  // namespace

namespace {
std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}
}  // namespace

Intrinsics intrinsicsFromMatrix(const Mat3d& K, int width, int height) {
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (!std::isfinite(K(r, c)))
                throw Error("K[" + std::to_string(r) + "][" + std::to_string(c) + "] is not finite");
    if (!(K(0, 0) > 0) || !(K(1, 1) > 0))
        throw Error("K: fx = K[0][0] and fy = K[1][1] must be > 0 (got " + num(K(0, 0)) + ", " + num(K(1, 1)) + ")");
    if (K(0, 1) != 0) throw Error("K: skew K[0][1] = " + num(K(0, 1)) + " is not supported (must be 0)");
    if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
        throw Error("K: must be [[fx, 0, cx], [0, fy, cy], [0, 0, 1]]");
    if (width < 1 || height < 1)
        throw Error("intrinsics: the image size must be at least 1 x 1 (got " + std::to_string(width) + " x " +
                    std::to_string(height) + ")");
    return {K(0, 0), K(1, 1), K(0, 2), K(1, 2), width, height};
}

Vec4 frustumWindowOf(const Intrinsics& k, float near) {
    // Window x = u + 0.5 and x_near = (x - cx - 0.5) near / fx over x in [0, W]; y from the
    // bottom: y = H - (v + 0.5), y_near = (cy + 0.5 - (H - y)) near / fy.
    const double n = near;
    const double left = -(k.cx + 0.5) * n / k.fx, right = (double(k.width) - k.cx - 0.5) * n / k.fx;
    const double bottom = -(double(k.height) - k.cy - 0.5) * n / k.fy, top = (k.cy + 0.5) * n / k.fy;
    return {float(left), float(right), float(bottom), float(top)};
}

Camera cameraFromIntrinsics(const Intrinsics& k, const Mat4d& pose, CameraAxes axes, float near, float far) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c)
            if (!std::isfinite(pose(r, c)))
                throw Error("pose[" + std::to_string(r) + "][" + std::to_string(c) + "] is not finite");
    if (pose(3, 0) != 0 || pose(3, 1) != 0 || pose(3, 2) != 0 || pose(3, 3) != 1)
        throw Error("pose: the last row must be (0, 0, 0, 1)");
    const Vec3d x{pose(0, 0), pose(1, 0), pose(2, 0)}, y{pose(0, 1), pose(1, 1), pose(2, 1)},
        z{pose(0, 2), pose(1, 2), pose(2, 2)};
    const double det = dot(x, cross(y, z));
    if (std::abs(det) < 1e-12) throw Error("pose: the rotation is singular (the pose is not invertible)");
    constexpr double tol = 1e-4;
    if (std::abs(dot(x, x) - 1) > tol || std::abs(dot(y, y) - 1) > tol || std::abs(dot(z, z) - 1) > tol ||
        std::abs(dot(x, y)) > tol || std::abs(dot(y, z)) > tol || std::abs(dot(x, z)) > tol)
        throw Error("pose: the rotation (upper-left 3x3) must be orthonormal (no scale or shear)");
    if (det < 0) throw Error("pose: the rotation has determinant -1 (a mirror); it must be +1");
    if (!(near > 0) || !std::isfinite(near)) throw Error("near must be > 0 (got " + num(near) + ")");
    if (!(far > near) || !std::isfinite(far))
        throw Error("far must be finite and > near (got near " + num(near) + ", far " + num(far) + ")");
    // The camera's gaze and up in world space: OpenCV looks along +z with y down, OpenGL along
    // -z with y up.
    const Vec3d forward = axes == CameraAxes::OpenCv ? z : -z;
    const Vec3d up = axes == CameraAxes::OpenCv ? -y : y;
    const Vec3d eye{pose(0, 3), pose(1, 3), pose(2, 3)};
    Camera cam;
    cam.eye = Vec3(float(eye.x), float(eye.y), float(eye.z));
    const Vec3d target = eye + forward;
    cam.target = Vec3(float(target.x), float(target.y), float(target.z));
    cam.up = Vec3(float(up.x), float(up.y), float(up.z));
    cam.near = near;
    cam.far = far;
    cam.frustumWindow = frustumWindowOf(k, near);
    return cam;
}

void depthAlongAxis(const Camera& camera, int width, int height, const std::vector<float>& distance,
                    std::vector<float>& depth) {
    const std::size_t n = std::size_t(width) * std::size_t(height);
    if (distance.size() != n) throw Error("depthAlongAxis: the distance plane is not width x height");
    depth.resize(n);
    depthAlongAxis(camera, width, height, distance.data(), depth.data(), 0, height, false);
}

void depthAlongAxis(const Camera& camera, int width, int height, const float* distance, float* depth, int rowBegin,
                    int rowEnd, bool flipRows) {
    const std::size_t w = std::size_t(width);
    auto outRow = [&](int y) { return depth + std::size_t(flipRows ? height - 1 - y : y) * w; };
    if (camera.orthographic()) {
        for (int y = rowBegin; y < rowEnd; ++y) {
            const float* d = distance + std::size_t(y) * w;
            float* out = outRow(y);
            for (std::size_t x = 0; x < w; ++x) out[x] = std::isinf(d[x]) ? 0.0f : d[x];
        }
        return;
    }
    // The pixel centre's ray on the z = -1 plane is (cx + nx hw, cy + ny hh, -1); cos = 1 / |ray|.
    float hw, hh, cx = 0, cy = 0;
    if (camera.frustumWindow) {
        const Vec4& win = *camera.frustumWindow;
        hw = (win.y - win.x) * 0.5f / camera.near;
        hh = (win.w - win.z) * 0.5f / camera.near;
        cx = (win.y + win.x) * 0.5f / camera.near;
        cy = (win.w + win.z) * 0.5f / camera.near;
    } else {
        hh = std::tan(radians(camera.fovy) * 0.5f);
        hw = hh * float(width) / float(height);
    }
    // px^2 of each column, once a call (the same double values as per pixel).
    std::vector<double> pxx(w);
    for (std::size_t x = 0; x < w; ++x) {
        const double px = cx + (2.0 * (double(x) + 0.5) / width - 1.0) * hw;
        pxx[x] = px * px;
    }
    for (int y = rowBegin; y < rowEnd; ++y) {
        const double py = cy + (2.0 * (y + 0.5) / height - 1.0) * hh;
        const double pyy = py * py;
        const float* d = distance + std::size_t(y) * w;
        float* out = outRow(y);
        std::size_t x = depthRowSimd(d, pxx.data(), pyy, out, w);
        for (; x < w; ++x) out[x] = std::isinf(d[x]) ? 0.0f : float(double(d[x]) / std::sqrt(pxx[x] + pyy + 1.0));
    }
}

}  // namespace prism
