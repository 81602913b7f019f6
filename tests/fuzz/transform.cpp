// libFuzzer target: the transform expression parser ("translate(1,0,0) rotate(30,0,1,0)").
#include <string>

#include "fuzz_common.h"
#include "prism/scene/transform_expr.h"
#include "prism/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        (void)prism::parseTransform(std::string(prism::fuzz::bytes(data, size)));
    } catch (const prism::Error&) {
    }
    return 0;
}
