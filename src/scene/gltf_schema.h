// src/scene/gltf_schema.h -- the JSON types of glTF 2.0's core properties, checked.
// Private to src/scene/.
#pragma once

#include <string>
#include <string_view>

namespace prism::import_detail {

/// Checks that the glTF JSON's core properties have the types the glTF 2.0 schema gives them
/// (an array where an array belongs, a non-negative integer for an index, a string for a name,
/// an object for each extension...). tinygltf skips a property of the wrong type silently, so
/// without this a broken file loads as a partial (often empty) mesh. Throws prism::Error:
/// "file: meshes[0].primitives: expected an array, got object".
void checkGltfSchema(const std::string& path, std::string_view jsonText);

/// The JSON chunk of a GLB container (empty if there is none).
std::string_view glbJsonChunk(std::string_view bytes);

}  // namespace prism::import_detail
