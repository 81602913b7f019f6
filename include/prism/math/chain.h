// prism/math/chain.h -- the transformation chain of one point, stage by stage: the answer to
// "how does a point in the world end up at a pixel?". Computed in double so that what
// `prism explain` prints is the exact algebra; the renderers run the same matrices in float.
#pragma once

#include <string>
#include <vector>

#include "prism/math/transform.h"

namespace prism {

/// The camera and window set-up the chain runs through (gluLookAt, gluPerspective or glOrtho,
/// glViewport).
struct ChainSetup {
    Mat4d model;
    Vec3d eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
    double fovy = 45, near = 0.1, far = 100;
    double orthoHalfHeight = 0;  ///< > 0: orthographic with top = this, right = this * aspect
    int width = 640, height = 480;
};

struct PointChain {
    // The matrices.
    Mat4d model;
    TLookAt<double> view;  ///< u, v, w, R, T and V = R * T
    Mat4d projection;
    Mat4d viewport;
    // The point at every stage.
    Vec4d object, world, camera, clip;
    Vec3d ndc;     ///< clip.xyz / clip.w (only meaningful when clip.w > 0)
    Vec3d window;  ///< viewport * ndc: pixel x, y (y up from the bottom) and depth in [0, 1]
    int pixelX = 0, pixelRowFromBottom = 0, pixelRowFromTop = 0;
    // Clipping against -w <= x, y, z <= w.
    bool clipped = false;
    std::vector<std::string> clipReasons;  ///< each violated plane, in words
};

/// Runs `point` (object space) through M, V, P, the divide and the viewport. Throws
/// prism::Error for a degenerate set-up (see transform.h).
PointChain traceChain(const Vec3d& point, const ChainSetup& setup);

}  // namespace prism
