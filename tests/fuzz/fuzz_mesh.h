// tests/fuzz/fuzz_mesh.h -- one fuzz target per mesh format: the input becomes a file with
// the format's extension and goes through loadMesh. prism::Error is the expected outcome for
// bad input; anything else (a crash, a sanitizer report, another exception) is a finding.
#pragma once

#include "fuzz_common.h"
#include "prism/geometry/mesh_stats.h"
#include "prism/scene/import.h"
#include "prism/util/error.h"

namespace prism::fuzz {

/// Limits that keep one input fast: a fuzzer must not spend seconds on a legal huge mesh.
inline ImportOptions fuzzImportOptions() {
    ImportOptions o;
    o.maxFileBytes = 1 << 20;
    o.maxTriangles = 1 << 20;
    return o;
}

inline void loadOne(const std::string& name, const std::uint8_t* data, std::size_t size) {
    const std::string path = writeInput(name, data, size);
    try {
        const Mesh mesh = loadMesh(path, fuzzImportOptions());
        // The mesh a loader returns must be consistent: stats() checks it and must not fail.
        const MeshStats s = stats(mesh);
        if (s.outOfRangeIndices || s.indexCountNotMultipleOf3 || s.badArraySizes || s.badMaterialIds ||
            s.nonFinitePositions)
            std::abort();  // a loader returned a mesh the renderers could not trust
    } catch (const Error&) {
        // bad input, reported: fine
    }
}

}  // namespace prism::fuzz
