// tests/sanitizer/leak_check.cpp -- the proof that tests/sanitizer/lsan.supp hides only Mesa's
// and LLVM's leaks (built and run under PRISM_SANITIZE only; CTest "sanitizer.*").
//
// Renders a cube with the OSMesa reference (Mesa's llvmpipe and LLVM keep allocations until
// exit: suppressed) and then:
//   leak_check          asks LeakSanitizer for a leak check now; nothing may be reported, and
//                       the normal check at exit must pass too (exit status 0);
//   leak_check leak     first leaks a prism Mesh (allocated by leakPrismMesh below, no Mesa
//                       frame on its stack); the check must report it, naming leakPrismMesh.
// The leaked Mesh is then freed, so the check at exit sees only Mesa's suppressed leaks.
#include <sanitizer/lsan_interface.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <thread>

#include "prism/scene/scene_file.h"
#include "support/osmesa_reference.h"

namespace prism::test {

// The pointer is kept only XOR-masked, so LeakSanitizer cannot see it while it checks.
constexpr std::uintptr_t kMask = 0x5a5a5a5a5a5a5a5aull;

__attribute__((noinline)) std::uintptr_t leakPrismMesh(const Mesh& like) {
    Mesh* m = new Mesh(like);
    std::printf("allocated a mesh of %zu vertices\n", m->positions.size());
    return reinterpret_cast<std::uintptr_t>(m) ^ kMask;
}

int run(bool leak) {
    SceneFile file = parseSceneFile(R"({"objects": [{"type": "cube"}]})", "leak_check.json");
    file.settings.width = 64;
    file.settings.height = 48;
    if (!osmesaAvailable()) {
        std::fprintf(stderr, "leak_check: no OSMesa context\n");
        return 1;
    }
    const Framebuffer fb = renderOsmesa(file.scene, file.settings);
    std::printf("OSMesa drew %d x %d\n", fb.width, fb.height);
    std::uintptr_t hidden = 0;
    // In a thread that ends before the check: no stale copy of the pointer on a live stack.
    if (leak) std::thread([&] { hidden = leakPrismMesh(*file.scene.meshes.at(0).mesh); }).join();
    const int found = __lsan_do_recoverable_leak_check();
    if (hidden) delete reinterpret_cast<Mesh*>(hidden ^ kMask);
    std::printf("leak check: %s\n", found ? "leaks reported" : "no leaks");
    return found == (leak ? 1 : 0) ? 0 : 1;
}

}  // namespace prism::test

int main(int argc, char** argv) { return prism::test::run(argc > 1 && std::strcmp(argv[1], "leak") == 0); }
