// libFuzzer target: glTF 2.0, as .glb when the input starts with the binary magic "glTF",
// otherwise as .gltf (JSON), through loadMesh.
#include <cstring>

#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    prism::fuzz::loadOne(glb ? "input.glb" : "input.gltf", data, size);
    return 0;
}
