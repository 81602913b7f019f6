#include "prism/math/chain.h"

#include <cmath>

#include "prism/util/error.h"

namespace prism {

PointChain traceChain(const Vec3d& point, const ChainSetup& s) {
    if (s.width <= 0 || s.height <= 0) throw Error("width and height must be > 0");
    PointChain c;
    c.model = s.model;
    c.view = lookAtFrame(s.eye, s.target, s.up);
    const double aspect = double(s.width) / double(s.height);
    if (s.orthoHalfHeight > 0) {
        const double t = s.orthoHalfHeight, r = t * aspect;
        c.projection = orthographic(-r, r, -t, t, s.near, s.far);
    } else {
        c.projection = perspective(s.fovy, aspect, s.near, s.far);
    }
    c.viewport = prism::viewport(double(s.width), double(s.height));

    // object -> world -> camera -> clip: one matrix product each.
    c.object = {point, 1.0};
    c.world = c.model * c.object;
    c.camera = c.view.view * c.world;
    c.clip = c.projection * c.camera;

    // The clip volume of OpenGL: -w <= x, y, z <= w.
    const double w = c.clip.w;
    if (!(w > 0)) {
        c.clipReasons.push_back("w = " + std::to_string(w) + " <= 0: the point is behind the camera (not in front of the eye plane)");
    } else {
        const char* axis[3] = {"x", "y", "z"};
        const char* lowName[3] = {"left", "bottom", "near"};
        const char* highName[3] = {"right", "top", "far"};
        for (int i = 0; i < 3; ++i) {
            if (c.clip[i] < -w) c.clipReasons.push_back(std::string(axis[i]) + " < -w: outside the " + lowName[i] + " plane");
            if (c.clip[i] > w) c.clipReasons.push_back(std::string(axis[i]) + " > w: outside the " + highName[i] + " plane");
        }
    }
    c.clipped = !c.clipReasons.empty();

    // The perspective divide and the viewport.
    c.ndc = w != 0 ? c.clip.xyz() / w : Vec3d(0, 0, 0);
    c.window = (c.viewport * Vec4d(c.ndc, 1.0)).xyz();
    c.pixelX = int(std::floor(c.window.x));
    c.pixelRowFromBottom = int(std::floor(c.window.y));
    c.pixelRowFromTop = s.height - 1 - c.pixelRowFromBottom;
    return c;
}

}  // namespace prism
