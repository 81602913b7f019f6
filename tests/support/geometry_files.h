// tests/support/geometry_files.h -- temporary folders and files for the importer tests.
#pragma once

#include <initializer_list>
#include <string>
#include <string_view>

#include "prism/util/error.h"

namespace prism::test {

/// A fresh folder under the system temp dir, removed with everything in it on destruction.
class TempDir {
public:
    TempDir();
    ~TempDir();
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const std::string& path() const { return path_; }
    /// Writes `bytes` to path()/name and returns the full path.
    std::string write(const std::string& name, std::string_view bytes) const;

private:
    std::string path_;
};

/// The whole file, bytes as they are.
std::string readBytes(const std::string& path);

/// `bytes` in base64 (RFC 4648, with '=' padding), for data: URIs in generated glTF files.
std::string base64(std::string_view bytes);

/// The little-endian bytes of `fs` (float32 each), for buffers of generated glTF files.
std::string floatBytes(std::initializer_list<float> fs);

/// The message of the prism::Error that f() throws, or "" if it throws none.
template <typename F>
std::string errorOf(F&& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

/// The path of a file in Debian's assimp-testmodels.
std::string assimpModel(const std::string& relative);

}  // namespace prism::test
