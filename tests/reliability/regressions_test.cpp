// Replays every input in tests/reliability/regressions/ -- inputs that once crashed, hung or
// misbehaved (fuzzer findings, bug reports) -- through the parser its extension names. Each must
// load or fail with prism::Error; under the sanitizer build any memory error fails the suite.
// docs/RELIABILITY.md: how a finding becomes a file here.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "prism/image/image_io.h"
#include "prism/scene/import.h"
#include "prism/scene/scene_file.h"
#include "prism/scene/transform_expr.h"
#include "prism/shading/texture.h"
#include "prism/util/error.h"
#include "support/geometry_files.h"

namespace prism::test {
namespace {

namespace fs = std::filesystem;

TEST(RegressionInputs, EachLoadsOrFailsCleanly) {
    const fs::path dir = fs::path(PRISM_SOURCE_DIR) / "tests/reliability/regressions";
    int replayed = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (!e.is_regular_file()) continue;
        const std::string path = e.path().string();
        std::string ext = e.path().extension().string();
        std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        SCOPED_TRACE(path);
        try {
            if (ext == ".obj" || ext == ".ply" || ext == ".stl" || ext == ".gltf" || ext == ".glb") {
                ImportOptions o;
                o.maxTriangles = 1 << 20;
                (void)loadMesh(path, o);
            } else if (ext == ".json") {
                (void)parseSceneFile(readBytes(path), path);
            } else if (ext == ".png" || ext == ".jpg") {
                (void)Texture::fromImage(readImage(path));
            } else if (ext == ".transform") {
                (void)parseTransform(readBytes(path));
            } else {
                continue;  // README, MTL companions
            }
        } catch (const Error&) {
        }
        ++replayed;
    }
    RecordProperty("replayed", replayed);
}

}  // namespace
}  // namespace prism::test
