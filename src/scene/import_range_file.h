// src/scene/import_range_file.h -- a mesh file read in bounded pieces, for the readers of
// triangle ranges (import_range.cpp for binary STL, import_ply_range.cpp for binary PLY).
// Private to src/scene/.
#pragma once

#include <cstddef>
#include <fstream>
#include <string>
#include <vector>

#include "prism/scene/import.h"

namespace prism::import_detail {

/// A file read through one buffer: bytes(pos, n) gives any n bytes of it, reading a piece of
/// kPieceBytes (or n, if larger) from pos when the buffer does not hold them. What it holds
/// is that buffer, never the file.
class FileWindow {
public:
    static constexpr std::size_t kPieceBytes = std::size_t(1) << 20;

    /// Opens `path` with readInputFile's checks and messages (no such file, a folder, not a
    /// regular file, over options.maxFileBytes). Throws prism::Error.
    FileWindow(const std::string& path, const ImportOptions& options);

    std::size_t size() const { return size_; }
    /// Bytes [pos, pos + n) of the file (pos + n <= size()), valid until the next call.
    const char* bytes(std::size_t pos, std::size_t n) {
        if (pos >= lo_ && pos + n <= lo_ + held_) return buffer_.data() + (pos - lo_);
        return fill(pos, n);
    }
    /// How many bytes the buffer holds at most after a bytes(pos, n) call: min(want, size - pos),
    /// so bytes(pos, piece(pos)) needs at most one read.
    std::size_t piece(std::size_t pos, std::size_t want = kPieceBytes) const {
        return pos >= size_ ? 0 : std::min(want, size_ - pos);
    }
    /// What has been read from the file, and the largest buffer held (tests, --stats).
    std::size_t bytesRead() const { return bytesRead_; }
    std::size_t largestBuffer() const { return buffer_.capacity(); }

private:
    const char* fill(std::size_t pos, std::size_t n);

    std::string path_;
    std::ifstream in_;
    std::size_t size_ = 0;
    std::vector<char> buffer_;
    std::size_t lo_ = 0, held_ = 0;  ///< the buffer holds [lo_, lo_ + held_)
    std::size_t bytesRead_ = 0;
};

}  // namespace prism::import_detail
