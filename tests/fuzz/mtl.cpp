// libFuzzer target: MTL material libraries. The input is the MTL; a fixed OBJ names it and
// uses two of its materials, so prism's MTL reader parses it exactly as for a real model.
#include "fuzz_mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace prism::fuzz;
    static const std::string obj =
        "mtllib input.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
        "usemtl a\nf 1/1 2/2 3/3\nusemtl b\nf 1 3 2\n";
    writeInput("input.mtl", data, size);
    loadOne("model.obj", reinterpret_cast<const std::uint8_t*>(obj.data()), obj.size());
    return 0;
}
