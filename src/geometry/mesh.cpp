#include "prism/geometry/mesh.h"

namespace prism {

Aabb Mesh::bounds() const {
    Aabb b;
    for (const Vec3& p : positions) b.extend(p);
    return b;
}

}  // namespace prism
