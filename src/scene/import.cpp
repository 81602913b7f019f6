// src/scene/import.cpp -- loadMesh (choice by extension) and the helpers all importers share.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "prism/util/input_file.h"
#include "scene/import_common.h"

namespace prism {
namespace import_detail {

std::string readWholeFile(const std::string& path, const ImportOptions& options) {
    if (options.readFiles) options.readFiles->push_back(path);
    std::string data = readInputFile(path, options.maxFileBytes, "ImportOptions::maxFileBytes");
    if (data.empty()) fail(path, "the file is empty");
    return data;
}

void failAtLine(const std::string& path, std::size_t line, const std::string& what) {
    throw Error(path + ":" + std::to_string(line) + ": " + what);
}

void failAtByte(const std::string& path, std::size_t offset, const std::string& what) {
    throw Error(path + ": byte " + std::to_string(offset) + ": " + what);
}

void fail(const std::string& path, const std::string& what) { throw Error(path + ": " + what); }

void warn(const ImportOptions& options, const std::string& path, const std::string& what) {
    if (options.warnings) options.warnings->push_back(path + ": warning: " + what);
}

void finishMesh(Mesh& mesh, const std::string& path, const ImportOptions& options) {
    const std::size_t n = mesh.positions.size();
    if (mesh.indices.size() % 3 != 0) fail(path, "internal: index count is not a multiple of 3");
    if (mesh.triangleCount() > options.maxTriangles)
        fail(path, std::to_string(mesh.triangleCount()) + " triangles, over the limit of " +
                       std::to_string(options.maxTriangles) + " (ImportOptions::maxTriangles)");
    for (std::uint32_t i : mesh.indices)
        if (i >= n) fail(path, "vertex index " + std::to_string(i) + " out of range (" +
                                   std::to_string(n) + " vertices)");
    auto checkSize = [&](std::size_t size, const char* what) {
        if (size != 0 && size != n) fail(path, std::string("internal: ") + what + " array has the wrong length");
    };
    checkSize(mesh.normals.size(), "normal");
    checkSize(mesh.uvs.size(), "texture coordinate");
    checkSize(mesh.colors.size(), "colour");
    checkSize(mesh.tangents.size(), "tangent");
    if (!mesh.materialIds.empty() && mesh.materialIds.size() != mesh.triangleCount())
        fail(path, "internal: material id array has the wrong length");
    for (std::int32_t id : mesh.materialIds)
        if (id < 0 || static_cast<std::size_t>(id) >= std::max<std::size_t>(mesh.materials.size(), 1))
            fail(path, "internal: material id " + std::to_string(id) + " out of range");
    for (std::size_t i = 0; i < n; ++i)
        if (!isFinite(mesh.positions[i]))
            fail(path, "vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
    if (mesh.textureFiles.size() < mesh.materials.size()) mesh.textureFiles.resize(mesh.materials.size());

    // Normals: keep good stored ones (normalised); replace missing or broken ones by computed ones.
    bool broken = false;
    for (Vec3& v : mesh.normals) {
        const float len = length(v);
        if (!(len > 1e-12f) || !std::isfinite(len)) { broken = true; continue; }
        v = v / len;
    }
    if (broken) warn(options, path, "some stored normals are zero or not finite; replaced by computed ones");
    if (options.computeMissingNormals && (mesh.normals.empty() || broken) && n > 0) {
        std::vector<Vec3> stored = std::move(mesh.normals);
        computeVertexNormals(mesh, options.weighting);
        for (std::size_t i = 0; i < stored.size(); ++i) {
            const float len = length(stored[i]);
            if (len > 1e-12f && std::isfinite(len)) mesh.normals[i] = stored[i];
        }
    } else if (broken) {
        for (Vec3& v : mesh.normals)
            if (!(length(v) > 1e-12f) || !isFinite(v)) v = Vec3{0, 0, 1};
    }
}

std::from_chars_result parseDouble(const char* first, const char* last, double& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    return std::from_chars(first, last, value);
#else
    // strtod reads more than from_chars: leading blanks and signs, hexadecimal; refused here.
    if (first == last || *first == '+' || std::isspace(static_cast<unsigned char>(*first)) ||
        std::find_if(first, last, [](char c) { return c == 'x' || c == 'X'; }) != last)
        return {first, std::errc::invalid_argument};
    const std::string text(first, last);  // strtod needs a terminated string
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(text.c_str(), &end);
    if (end == text.c_str()) return {first, std::errc::invalid_argument};
    const char* stop = first + (end - text.c_str());
    if (errno == ERANGE && (v == HUGE_VAL || v == -HUGE_VAL)) return {stop, std::errc::result_out_of_range};
    value = v;
    return {stop, std::errc()};
#endif
}

std::string folderOf(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

std::string quote(std::string_view token) {
    std::string out = "'";
    for (char c : token.substr(0, 40)) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 32 && u < 127) {
            out += c;
        } else {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 15];
        }
    }
    if (token.size() > 40) out += "...";
    return out + "'";
}

}  // namespace import_detail

Mesh loadMesh(const std::string& path, const ImportOptions& options) {
    const std::string ext = lowerExtension(path);
    if (ext == ".obj") return loadObj(path, options);
    if (ext == ".ply") return loadPly(path, options);
    if (ext == ".stl") return loadStl(path, options);
    if (ext == ".gltf" || ext == ".glb") return loadGltf(path, options);
    import_detail::fail(path, ext.empty() ? "no file extension; expected .obj, .ply, .stl, .gltf or .glb"
                                          : "unknown mesh format " + import_detail::quote(ext) +
                                                "; expected .obj, .ply, .stl, .gltf or .glb");
}

}  // namespace prism
