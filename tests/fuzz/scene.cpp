// libFuzzer target: JSON scene files through parseSceneFile, with the files a scene names. The
// input is up to three parts separated by a line "--8<--": the scene, then "include.json" and
// then "texture.png", both written beside it, so the fuzzer reaches the include and texture
// paths (the include reader, readImage and the texture build with its budget) with bytes of its
// own. The scene "lives" in the fuzz folder, so other paths resolve there (and mostly miss: that
// is an error too; paths outside the folder are refused before anything is opened).
#include "fuzz_common.h"
#include "prism/scene/scene_file.h"
#include "prism/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace prism::fuzz;
    const std::string_view all = bytes(data, size);
    static constexpr std::string_view kCut = "\n--8<--\n";
    std::string_view parts[3];
    std::size_t n = 0, at = 0;
    while (n < 2) {
        const std::size_t cut = all.find(kCut, at);
        if (cut == std::string_view::npos) break;
        parts[n++] = all.substr(at, cut - at);
        at = cut + kCut.size();
    }
    parts[n++] = all.substr(at);
    const auto* base = reinterpret_cast<const std::uint8_t*>(all.data());
    // Written too, so that a scene including "input.json" finds itself (the cycle check).
    const std::string path = writeInput("input.json", base + (parts[0].data() - all.data()), parts[0].size());
    (void)writeInput("include.json", n > 1 ? base + (parts[1].data() - all.data()) : base, n > 1 ? parts[1].size() : 0);
    (void)writeInput("texture.png", n > 2 ? base + (parts[2].data() - all.data()) : base, n > 2 ? parts[2].size() : 0);
    prism::SceneLimits limits;
    limits.maxTextureBytes = std::uint64_t(64) << 20;  // the fuzzer's memory, not a server's
    try {
        (void)prism::parseSceneFile(std::string(parts[0]), path, limits);
    } catch (const prism::Error&) {
    }
    return 0;
}
