// prism/explain/point.h -- `prism explain --point`'s data as JSON, for every shell: the CLI
// prints it (--json), the Python package returns it as a dict (prism.explain_point).
#pragma once

#include <string>
#include <vector>

#include "prism/math/chain.h"
#include "prism/scene/transform_expr.h"

namespace prism {

/// The JSON document of `prism explain --point ... --json`: "matrices" (model; view with u, v,
/// w, R, T, V; projection; viewport, each a list of rows), "point" (object, world, camera,
/// clip, ndc, window, pixel {x, row_from_bottom, row_from_top}), "clipped", "clip_reasons",
/// "model_factors" (each call of the --model text with its matrix: `factors`, from
/// parseTransformFactors; [] without a model text). Indented by `indent` spaces (the CLI uses 2).
std::string pointChainJson(const PointChain& chain, const std::vector<TransformFactor>& factors = {}, int indent = 2);

}  // namespace prism
