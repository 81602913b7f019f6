// prism/scene/warnings.h -- legal but awkward input, counted: what `prism render` prints as one
// line before it renders, and what the other shells over the library may show.
#pragma once

#include <string>
#include <vector>

#include "prism/scene/scene.h"

namespace prism {

/// Counts degenerate triangles, zero-length normals, exactly duplicated vertices (of meshes read
/// from files), objects behind the camera or beyond 1e15, a camera inside an object's bounds, a
/// far / near ratio over 1e6 and the importers' warnings (`importWarnings`), as one line:
/// "prism: 5 warnings (3 degenerate triangles, 2 duplicated vertices)"; "" when there are none.
std::string warningSummary(const Scene& scene, const std::vector<std::string>& importWarnings = {});

}  // namespace prism
