// src/scene/gltf_schema.h -- the JSON types of glTF 2.0's core properties, checked.
// Private to src/scene/.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace prism::import_detail {

/// Checks that the glTF JSON's core properties have the types the glTF 2.0 schema gives them
/// (an array where an array belongs, a non-negative integer for an index, a string for a name,
/// an object for each extension...). tinygltf skips a property of the wrong type silently, so
/// without this a broken file loads as a partial (often empty) mesh. Throws prism::Error:
/// "file: meshes[0].primitives: expected an array, got object".
void checkGltfSchema(const std::string& path, std::string_view jsonText);

/// Where one glTF image's bytes come from, as its JSON says.
struct GltfImageSource {
    bool embedded = false;  ///< a data: URI or a bufferView (not an external file)
    std::string mimeType;   ///< the data: URI's type or the "mimeType" property ("" if neither)
    std::string where;      ///< the JSON path of the bytes: "images[0].uri", "images[0].bufferView"
};

/// Checks the embedded images of the glTF JSON before tinygltf reads them (tinygltf does not
/// check that an image's bufferView lies inside its buffer, and gives vague messages for bad
/// data: URIs): every bufferView image's view exists, is not empty and fits in its buffer's
/// declared byteLength; every data: URI is base64 of a type tinygltf decodes, non-empty and
/// well-formed (complete groups of four, '=' only as padding). Returns one entry per image
/// (none if the JSON does not parse: tinygltf reports that). Throws prism::Error:
/// "file: images[0].uri: the base64 data is truncated (...)".
std::vector<GltfImageSource> checkGltfImages(const std::string& path, std::string_view jsonText);

/// A file outside the glTF that its JSON names: a buffer's or an image's "uri" that is not a
/// data: URI.
struct GltfExternalFile {
    std::string where;  ///< "buffers[0].uri", "images[2].uri"
    std::string uri;    ///< as written (percent-encoded)
    bool image = false;
};
/// Every external file of the glTF JSON (none if it does not parse: tinygltf reports that).
std::vector<GltfExternalFile> gltfExternalFiles(std::string_view jsonText);

/// A relative URI reference's percent escapes decoded as RFC 3986 defines them ("%20" -> ' ',
/// "%2B" -> '+'); every other character, '+' included, stands for itself. A '%' not followed by
/// two hexadecimal digits (an invalid URI), or an escape of the NUL byte, throws prism::Error
/// naming the file (`path`), the JSON place (`where`) and the URI.
std::string uriDecode(std::string_view uri, const std::string& path, const std::string& where);

/// The decoding tinygltf applies before it asks its file callbacks for an external buffer or
/// image (its copy of dlib's urldecode: '+' -> ' ', and a bad escape's digits read as 0): the
/// key under which prism answers those requests with the file uriDecode names.
std::string tinygltfRequestPath(std::string_view uri);

/// The JSON chunk of a GLB container (empty if there is none).
std::string_view glbJsonChunk(std::string_view bytes);

}  // namespace prism::import_detail
