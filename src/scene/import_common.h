// src/scene/import_common.h -- what the importers share: reading a file whole, error messages
// with a place, and the final checks every imported mesh passes. Private to src/scene/.
#pragma once

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>

#include "prism/scene/import.h"
#include "prism/util/error.h"
#include "prism/util/path.h"

namespace prism::import_detail {

/// The whole file in memory. Throws (naming the file) if it is missing, unreadable, a folder,
/// empty, or larger than options.maxFileBytes.
std::string readWholeFile(const std::string& path, const ImportOptions& options);

/// "path:line: what" -- for text formats.
[[noreturn]] void failAtLine(const std::string& path, std::size_t line, const std::string& what);
/// "path: byte offset: what" -- for binary formats.
[[noreturn]] void failAtByte(const std::string& path, std::size_t offset, const std::string& what);
/// "path: what" -- when there is no better place.
[[noreturn]] void fail(const std::string& path, const std::string& what);

void warn(const ImportOptions& options, const std::string& path, const std::string& what);

/// Checks that every index is in range, the arrays have matching lengths, the positions are
/// finite and the triangle count is within limits (a failure is a bug in an importer, or a
/// problem the importer could not place, so the message names only the file); then computes
/// missing normals as the options ask and normalises the stored ones (zero-length normals are
/// replaced by computed ones).
void finishMesh(Mesh& mesh, const std::string& path, const ImportOptions& options);

/// loadPly, with its fast paths for the common binary layouts (fastPaths) or with the general
/// reader alone (the tests compare the two); *fastValues (if given) counts the vertices and
/// faces the fast paths read.
Mesh loadPlyWith(const std::string& path, const ImportOptions& options, bool fastPaths,
                 std::size_t* fastValues = nullptr);

/// std::from_chars for a double (the C++17 general format: no leading '+' or blanks, no hex), with
/// strtod where the standard library has no floating-point from_chars (libc++ 14, which the
/// WebAssembly build of web/ uses). Both round correctly, so they give the same doubles.
std::from_chars_result parseDouble(const char* first, const char* last, double& value);

/// std::from_chars for a float: correctly rounded, as strtof. Where the standard library has no
/// floating-point from_chars, the double of parseDouble rounded to float (out of float's range:
/// result_out_of_range, as from_chars).
inline std::from_chars_result parseFloat(const char* first, const char* last, float& value) {
#if defined(__cpp_lib_to_chars) && __cpp_lib_to_chars >= 201611L
    return std::from_chars(first, last, value);
#else
    double d = 0;
    std::from_chars_result r = parseDouble(first, last, d);
    if (r.ec == std::errc()) {
        if (d > 3.4028235677973366e38 || d < -3.4028235677973366e38) r.ec = std::errc::result_out_of_range;
        else value = static_cast<float>(d);
    }
    return r;
#endif
}

/// The folder part of a path ("" for a bare file name), with a trailing '/'.
std::string folderOf(const std::string& path);

/// A short printable rendering of a token for error messages (at most 40 characters).
std::string quote(std::string_view token);

}  // namespace prism::import_detail
