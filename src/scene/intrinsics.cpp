// Cameras from intrinsics and poses (prism/scene/intrinsics.h).
#include "prism/scene/intrinsics.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "prism/util/error.h"

namespace prism {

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
    if (camera.orthographic()) {
        for (std::size_t i = 0; i < n; ++i) depth[i] = std::isinf(distance[i]) ? 0.0f : distance[i];
        return;
    }
    // The pixel centre's ray on the z = -1 plane is (cx + nx hw, cy + ny hh, -1); cos = 1 / |ray|.
    float hw, hh, cx = 0, cy = 0;
    if (camera.frustumWindow) {
        const Vec4& w = *camera.frustumWindow;
        hw = (w.y - w.x) * 0.5f / camera.near;
        hh = (w.w - w.z) * 0.5f / camera.near;
        cx = (w.y + w.x) * 0.5f / camera.near;
        cy = (w.w + w.z) * 0.5f / camera.near;
    } else {
        hh = std::tan(radians(camera.fovy) * 0.5f);
        hw = hh * float(width) / float(height);
    }
    for (int y = 0; y < height; ++y) {
        const double py = cy + (2.0 * (y + 0.5) / height - 1.0) * hh;
        for (int x = 0; x < width; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
            const double px = cx + (2.0 * (x + 0.5) / width - 1.0) * hw;
            depth[i] = std::isinf(distance[i]) ? 0.0f : float(double(distance[i]) / std::sqrt(px * px + py * py + 1.0));
        }
    }
}

}  // namespace prism
