// libFuzzer target: PLY files through loadMesh.
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    prism::fuzz::loadOne("input.ply", data, size);
    return 0;
}
