// prism/scene/intrinsics.h -- cameras as computer vision describes them (a 3x3 intrinsic
// matrix K in pixels and a camera-to-world pose), and the depth a depth camera reports.
//
// Pixel coordinates are OpenCV's: (u, v) with u to the right, v down, and the centre of the
// image's top-left pixel at (0, 0), so pixel column i covers u in [i - 0.5, i + 0.5). A camera
// point (X, Y, Z) in OpenCV's camera axes (x right, y down, z forward) lands at
//     u = fx X / Z + cx,   v = fy Y / Z + cy.
// prism's own window coordinates (OpenGL's: x right, y up from the bottom edge, pixel centres
// at i + 0.5) are then x = u + 0.5 and y = height - (v + 0.5).
#pragma once

#include <vector>

#include "prism/math/mat.h"
#include "prism/scene/scene.h"

namespace prism {

/// The axes of the camera frame a pose's columns give: OpenCV's (x right, y down, looking along
/// +z) or OpenGL's (x right, y up, looking along -z). The pixel convention above is the same for
/// both: K maps the camera frame's (x, y) to (u, v) after the flip OpenGL's axes need.
enum class CameraAxes { OpenCv, OpenGl };

struct Intrinsics {
    double fx = 0, fy = 0;  ///< focal lengths in pixels, > 0
    double cx = 0, cy = 0;  ///< the principal point, in OpenCV's pixel coordinates
    int width = 0, height = 0;  ///< the image size K is for
};

/// The intrinsics of a 3x3 K (row-major: K(0,0) = fx, K(0,2) = cx, K(1,1) = fy, K(1,2) = cy,
/// K(2,2) = 1; the rest 0). Throws prism::Error naming what is wrong: a non-finite entry, fx or
/// fy <= 0, a skew K(0,1) != 0 (unsupported), a third row other than (0, 0, 1), a size < 1.
Intrinsics intrinsicsFromMatrix(const Mat3d& K, int width, int height);

/// The Camera that sees what a pinhole camera with intrinsics `k` at pose `cameraToWorld` sees
/// in a width x height image: eye, target and up from the pose, a frustum window
/// (Camera::frustumWindow) at `near` from K. The pose's rotation must be orthonormal with
/// determinant +1 (to 1e-4) and its last row (0, 0, 0, 1); otherwise, or for near <= 0,
/// far <= near or non-finite values, throws prism::Error (a singular pose says "not invertible").
Camera cameraFromIntrinsics(const Intrinsics& k, const Mat4d& cameraToWorld, CameraAxes axes, float near, float far);

/// The near-plane window (left, right, bottom, top) that places pixel centres as K says.
Vec4 frustumWindowOf(const Intrinsics& k, float near);

/// Depth along the optical axis (the camera's -w), what depth cameras report, from the distance
/// AOV (Framebuffer::distance, rows bottom to top): depth = distance x cos(angle between the
/// pixel centre's ray and the axis); orthographic: the distance itself. 0 where the distance is
/// +inf (nothing drawn). `depth` is resized to width * height, in the same row order.
void depthAlongAxis(const Camera& camera, int width, int height, const std::vector<float>& distance,
                    std::vector<float>& depth);
/// The same for the distance plane's rows [rowBegin, rowEnd) only, between raw planes of width *
/// height values each; with `flipRows`, distance row y is written to depth row height - 1 - y
/// (row 0 at the top, as image arrays). The values do not depend on how the rows are split, so
/// callers may fill bands in parallel.
void depthAlongAxis(const Camera& camera, int width, int height, const float* distance, float* depth, int rowBegin,
                    int rowEnd, bool flipRows);

}  // namespace prism
