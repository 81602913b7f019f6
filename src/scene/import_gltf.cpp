// src/scene/import_gltf.cpp -- glTF 2.0 (placeholder until the tinygltf importer lands).
#include "scene/import_common.h"

namespace prism {

Mesh loadGltf(const std::string& path, const ImportOptions& options) {
    (void)import_detail::readWholeFile(path, options);
    import_detail::fail(path, "glTF import is not implemented yet");
}

}  // namespace prism
