// prism/util/input_file.h -- how every input file is read: without blocking, within a size
// limit, and only from where the naming file may point.
//
// Every reader in prism (mesh files and their MTL, glTF buffers and images, scene files and their
// includes, textures, `prism diff`'s images) reads its file through readInputFile, so a FIFO, a
// device (/dev/zero, /dev/urandom), a socket or a folder given as an input is a clear error
// instead of a hang or a read without end: the file is opened with O_NONBLOCK (opening a FIFO
// with no writer would block), checked with fstat to be a regular file, and read up to its size,
// which must be within the caller's limit.
//
// References inside a file (an OBJ's mtllib and map_Kd, a glTF's buffer and image URIs, a scene's
// mesh files, textures and includes) resolve with resolveReference: inside the folder of the
// file that names them, unless the caller allows outside paths (`prism render
// --allow-outside-paths`, a scene file's "allow_outside_paths"), so a server rendering uploaded
// models reads no other file.
#pragma once

#include <cstdint>
#include <string>

namespace prism {

/// Reads the whole of `path`. Throws prism::Error naming the file when it does not exist, is a
/// folder, is not a regular file ("not a regular file (a FIFO)"), cannot be opened or read, or
/// is larger than `maxBytes` ("larger than the limit of N bytes"); `limitName` names what raises
/// the limit in that message (e.g. "ImportOptions::maxFileBytes"). Never blocks on a FIFO and
/// never reads more than maxBytes + 1 bytes, even from a file that grows while it is read. An
/// empty file gives an empty string (the caller says what it expected).
std::string readInputFile(const std::string& path, std::uint64_t maxBytes, const std::string& limitName);

/// The default limit of readers that have no limit of their own (scene files, images, PFM).
inline constexpr std::uint64_t kDefaultMaxInputBytes = std::uint64_t(1) << 30;  // 1 GiB

/// What a file system object is, for messages: "a FIFO", "a character device", "a folder", ...;
/// "" for a regular file, "missing" when it does not exist.
std::string fileKind(const std::string& path);

/// Resolves `reference`, a path written inside the file `namingFile`: a relative reference
/// against namingFile's folder. Unless allowOutside, the result must lie inside that folder:
/// absolute references, references whose ".." lead out of it and symbolic links that point out
/// of it are refused with an Error naming the naming file, the reference and `where` (e.g.
/// "buffers[0].uri", "line 3: mtllib"), and saying that --allow-outside-paths lifts the rule.
/// The returned path is lexically normalised.
std::string resolveReference(const std::string& namingFile, const std::string& reference, bool allowOutside,
                             const std::string& where);

}  // namespace prism
