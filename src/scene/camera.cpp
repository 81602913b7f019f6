#include "prism/scene/scene.h"

namespace prism {

Mat4 Camera::projection(float aspect) const {
    if (orthographic())
        return prism::orthographic(-orthoHalfHeight * aspect, orthoHalfHeight * aspect, -orthoHalfHeight,
                                   orthoHalfHeight, near, far);
    if (frustumWindow) {
        const Vec4& w = *frustumWindow;
        return frustum(w.x, w.y, w.z, w.w, near, far);
    }
    return perspective(fovy, aspect, near, far);
}

}  // namespace prism
