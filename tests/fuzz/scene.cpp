// libFuzzer target: JSON scene files through parseSceneFile. The scene "lives" in the fuzz
// folder, so mesh and include paths resolve there (and mostly miss: that is an error too).
#include "fuzz_common.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace prism::fuzz;
    // Written too, so that a scene including "input.json" finds itself (the cycle check).
    const std::string path = writeInput("input.json", data, size);
    try {
        (void)prism::parseSceneFile(std::string(bytes(data, size)), path);
    } catch (const prism::Error&) {
    }
    return 0;
}
