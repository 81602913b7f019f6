// pointChainJson (prism/explain/point.h): the point chain of `prism explain` as JSON.
#include "prism/explain/point.h"

#include <nlohmann/json.hpp>

namespace prism {

namespace {
nlohmann::json matrixJson(const Mat4d& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    return rows;
}
template <typename V>
nlohmann::json vecJson(const V& v, int n) {
    nlohmann::json a = nlohmann::json::array();
    for (int i = 0; i < n; ++i) a.push_back(v[i]);
    return a;
}
}  // namespace

std::string pointChainJson(const PointChain& c, const std::vector<TransformFactor>& factors, int indent) {
    nlohmann::json j;
    j["matrices"] = {{"model", matrixJson(c.model)},
                     {"view", {{"u", vecJson(c.view.u, 3)}, {"v", vecJson(c.view.v, 3)}, {"w", vecJson(c.view.w, 3)},
                               {"R", matrixJson(c.view.rotation)}, {"T", matrixJson(c.view.translation)},
                               {"V", matrixJson(c.view.view)}}},
                     {"projection", matrixJson(c.projection)},
                     {"viewport", matrixJson(c.viewport)}};
    j["point"] = {{"object", vecJson(c.object, 4)}, {"world", vecJson(c.world, 4)}, {"camera", vecJson(c.camera, 4)},
                  {"clip", vecJson(c.clip, 4)}, {"ndc", vecJson(c.ndc, 3)}, {"window", vecJson(c.window, 3)},
                  {"pixel", {{"x", c.pixelX}, {"row_from_bottom", c.pixelRowFromBottom}, {"row_from_top", c.pixelRowFromTop}}}};
    j["clipped"] = c.clipped;
    j["clip_reasons"] = c.clipReasons;
    nlohmann::json jf = nlohmann::json::array();
    for (const TransformFactor& f : factors) jf.push_back({{"call", f.text}, {"matrix", matrixJson(f.matrix)}});
    j["model_factors"] = jf;
    return j.dump(indent);
}

}  // namespace prism
