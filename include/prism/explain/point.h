// prism/explain/point.h -- `prism explain --point`'s data as JSON, for every shell: the CLI
// prints it (--json), the Python package returns it as a dict (prism.explain_point).
#pragma once

#include <string>

#include "prism/math/chain.h"

namespace prism {

/// The JSON document of `prism explain --point ... --json`: "matrices" (model; view with u, v,
/// w, R, T, V; projection; viewport, each a list of rows), "point" (object, world, camera,
/// clip, ndc, window, pixel {x, row_from_bottom, row_from_top}), "clipped", "clip_reasons".
/// Indented by `indent` spaces (the CLI uses 2).
std::string pointChainJson(const PointChain& chain, int indent = 2);

}  // namespace prism
