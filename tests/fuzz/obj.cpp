// libFuzzer target: OBJ files through loadMesh.
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    prism::fuzz::loadOne("input.obj", data, size);
    return 0;
}
