// libFuzzer target: PLY files read by triangle ranges (loadMeshRange, prism/scene/import_range.h)
// against loadMesh. Where rangeReadableTriangles takes the file, every range read must be
// triangleRange of the whole load, byte for byte, or fail with the whole load's message; any
// difference is a finding (abort).
#include <cstdlib>
#include <cstring>
#include <optional>

#include "fuzz_mesh.h"
#include "prism/scene/import_range.h"

namespace {

template <class T>
bool sameBits(const std::vector<T>& a, const std::vector<T>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace prism;
    const std::string path = fuzz::writeInput("input.ply", data, size);
    const ImportOptions options = fuzz::fuzzImportOptions();
    std::optional<std::size_t> n;
    try {
        n = rangeReadableTriangles(path, options);
    } catch (const Error&) {
        return 0;  // a bad header: loadMesh's message, reported before any range
    }
    if (!n) return 0;
    Mesh whole;
    std::string wholeError;
    try {
        whole = loadMesh(path, options);
    } catch (const Error& e) {
        wholeError = e.what();
    }
    const std::size_t ranges[][2] = {{0, *n}, {*n / 3, *n / 2}, {*n / 2, *n}};
    for (const auto& r : ranges) {
        try {
            const MeshFileRange part = loadMeshRange(path, r[0], r[1], options);
            if (!wholeError.empty()) std::abort();  // the whole load failed, the range did not
            const Mesh expected = triangleRange(whole, r[0], r[1]);
            if (!sameBits(part.mesh.positions, expected.positions) || !sameBits(part.mesh.normals, expected.normals) ||
                !sameBits(part.mesh.uvs, expected.uvs) || !sameBits(part.mesh.colors, expected.colors) ||
                part.mesh.indices != expected.indices || part.fileTriangles != whole.triangleCount())
                std::abort();
        } catch (const Error& e) {
            if (e.what() != wholeError) std::abort();  // another message than the whole load's
        }
    }
    return 0;
}
