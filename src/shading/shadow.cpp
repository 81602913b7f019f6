// The shadow-map settings' names and checks (shadow.h).
#include "prism/shading/shadow.h"

#include <cmath>
#include <string>

#include "prism/util/error.h"

namespace prism {

std::optional<ShadowFilter> shadowFilterFromName(std::string_view name) {
    if (name == "none") return ShadowFilter::None;
    if (name == "pcf") return ShadowFilter::Pcf;
    return std::nullopt;
}

const char* shadowFilterName(ShadowFilter filter) { return filter == ShadowFilter::Pcf ? "pcf" : "none"; }

void checkShadowMapSettings(const ShadowMapSettings& s) {
    if (s.resolution < 1 || s.resolution > kMaxShadowResolution)
        throw Error("shadow map resolution " + std::to_string(s.resolution) + " is outside [1, " +
                    std::to_string(kMaxShadowResolution) + "]");
    if (s.pcfSize < 1 || s.pcfSize > kMaxPcfSize)
        throw Error("PCF size " + std::to_string(s.pcfSize) + " is outside [1, " + std::to_string(kMaxPcfSize) + "]");
    if (!std::isfinite(s.bias) || s.bias < 0)
        throw Error("shadow bias must be a finite number >= 0 (it is " + std::to_string(s.bias) + ")");
    if (!std::isfinite(s.slopeBias) || s.slopeBias < 0)
        throw Error("shadow slope bias must be a finite number >= 0 (it is " + std::to_string(s.slopeBias) + ")");
}

}  // namespace prism
