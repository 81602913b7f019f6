// libFuzzer target: STL files through loadMesh.
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    prism::fuzz::loadOne("input.stl", data, size);
    return 0;
}
