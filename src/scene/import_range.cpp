// src/scene/import_range.cpp -- a range of a mesh file's triangles (prism/scene/import_range.h):
// binary STL here, binary PLY in import_ply_range.cpp; the file window both read through.
#include "prism/scene/import_range.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <vector>

#include "geometry/normals_weld.h"
#include "prism/geometry/normals.h"
#include "prism/util/input_file.h"
#include "scene/import_common.h"
#include "scene/import_ply.h"
#include "scene/import_range_file.h"

namespace prism {
namespace {

using namespace import_detail;

constexpr std::size_t kHeaderBytes = 84, kRecordBytes = 50;
constexpr std::size_t kRecordsPerRead = 1 << 14;  ///< 800 KB a read

std::uint32_t u32le(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}
float f32le(const unsigned char* p) {
    const std::uint32_t u = u32le(p);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

/// A binary STL file opened for reading by records.
struct BinaryStl {
    std::ifstream in;
    std::size_t triangles = 0;
};

/// The size of `path`, checked as readInputFile checks a file (the same messages).
std::size_t checkedSize(const std::string& path, const ImportOptions& options) {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::file_status st = fs::status(path, ec);
    if (ec || !fs::exists(st)) fail(path, "no such file");
    if (fs::is_directory(st)) fail(path, "is a folder, not a file");
    if (!fs::is_regular_file(st)) fail(path, "not a regular file (" + fileKind(path) + ")");  // as readInputFile
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) fail(path, "cannot determine the file's size");
    if (size > options.maxFileBytes)
        fail(path, "the file is " + std::to_string(size) + " bytes, over the limit of " +
                       std::to_string(options.maxFileBytes) + " (ImportOptions::maxFileBytes)");
    return std::size_t(size);
}

/// Opens `path` as a binary STL (its size exactly 84 + 50 n, as loadStl decides); nullopt when
/// it is not one.
std::optional<BinaryStl> openBinaryStl(const std::string& path, const ImportOptions& options) {
    if (lowerExtension(path) != ".stl") return std::nullopt;
    const std::size_t size = checkedSize(path, options);
    if (size < kHeaderBytes) return std::nullopt;
    BinaryStl f;
    f.in.open(path, std::ios::binary);
    if (!f.in) fail(path, "cannot open the file for reading");
    unsigned char header[kHeaderBytes];
    if (!f.in.read(reinterpret_cast<char*>(header), kHeaderBytes)) fail(path, "cannot read the header");
    const std::uint32_t n = u32le(header + 80);
    if (kHeaderBytes + kRecordBytes * std::uint64_t(n) != size) return std::nullopt;  // ASCII (or broken): loadStl's
    f.triangles = n;
    return f;
}

/// Calls each(t, corners) for the records [begin, end) of `f`, in order, read in pieces.
template <typename Each>
void forEachRecord(BinaryStl& f, const std::string& path, std::size_t begin, std::size_t end, Each&& each) {
    std::vector<unsigned char> buffer(std::min(end - begin, kRecordsPerRead) * kRecordBytes);
    f.in.clear();
    f.in.seekg(std::streamoff(kHeaderBytes + begin * kRecordBytes));
    for (std::size_t first = begin; first < end; first += kRecordsPerRead) {
        const std::size_t count = std::min(kRecordsPerRead, end - first);
        if (!f.in.read(reinterpret_cast<char*>(buffer.data()), std::streamsize(count * kRecordBytes)))
            failAtByte(path, kHeaderBytes + first * kRecordBytes, "cannot read the triangle records");
        for (std::size_t i = 0; i < count; ++i) {
            const unsigned char* rec = buffer.data() + i * kRecordBytes;
            Vec3 corners[3];
            for (int k = 0; k < 3; ++k) {
                const unsigned char* p = rec + 12 + 12 * k;
                corners[k] = {f32le(p), f32le(p + 4), f32le(p + 8)};
            }
            each(first + i, corners);
        }
    }
}

}  // namespace

namespace import_detail {

FileWindow::FileWindow(const std::string& path, const ImportOptions& options) : path_(path) {
    size_ = checkedSize(path, options);
    in_.open(path, std::ios::binary);
    if (!in_) fail(path, "cannot open the file for reading");
}

const char* FileWindow::fill(std::size_t pos, std::size_t n) {
    if (pos > size_ || n > size_ - pos) throw Error(path_ + ": internal: a read past the end of the file");
    const std::size_t want = std::max(n, piece(pos));
    // Keep what the buffer holds of [pos, pos + want) (a value across the end of the last piece).
    std::size_t kept = 0;
    if (pos >= lo_ && pos < lo_ + held_) {
        kept = lo_ + held_ - pos;
        std::memmove(buffer_.data(), buffer_.data() + (pos - lo_), kept);
    }
    if (buffer_.size() < want) buffer_.resize(want);
    in_.clear();
    in_.seekg(std::streamoff(pos + kept));
    if (!in_.read(buffer_.data() + kept, std::streamsize(want - kept)))
        failAtByte(path_, pos + kept, "cannot read the file");
    bytesRead_ += want - kept;
    lo_ = pos;
    held_ = want;
    return buffer_.data();
}

}  // namespace import_detail

std::optional<std::size_t> rangeReadableTriangles(const std::string& path, const ImportOptions& options) {
    if (lowerExtension(path) == ".ply") return ply::rangeTriangles(path, options);
    std::optional<BinaryStl> f = openBinaryStl(path, options);
    if (!f) return std::nullopt;
    return f->triangles;
}

MeshFileRange loadMeshRange(const std::string& path, std::size_t begin, std::size_t end, const ImportOptions& options) {
    if (lowerExtension(path) == ".ply") return ply::loadRange(path, begin, end, options);
    if (options.readFiles) options.readFiles->push_back(path);
    std::optional<BinaryStl> f = openBinaryStl(path, options);
    if (!f) fail(path, "not a file that can be read by ranges (binary STL or binary PLY)");
    const std::size_t n = f->triangles;
    if (n > options.maxTriangles)
        failAtByte(path, 80, std::to_string(n) + " triangles, over the limit of " + std::to_string(options.maxTriangles));
    if (begin > end || end > n)
        throw Error(path + ": triangles [" + std::to_string(begin) + ", " + std::to_string(end) +
                    ") are outside the file's " + std::to_string(n));

    // The range's triangles, its vertices welded by position (numbered by appearance in the range).
    weld::PositionMap local;
    std::vector<std::uint32_t> indices;
    indices.reserve(3 * (end - begin));
    forEachRecord(*f, path, begin, end, [&](std::size_t, const Vec3* c) {
        for (int k = 0; k < 3; ++k)
            indices.push_back(local.try_emplace(weld::PositionKey(c[k]), std::uint32_t(local.size())).first);
    });
    const std::size_t vertices = local.size();

    // The whole file, streamed in order: the checks of loadStl, the bounds, and for each of the
    // range's vertices its first appearance (the whole mesh's vertex order and the position's
    // bits it keeps) and its normal's sum over every triangle of the file around it.
    constexpr std::size_t kUnseen = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> firstSeen(vertices, kUnseen);
    std::vector<Vec3> positions(vertices);
    std::vector<NormalSum> sums(vertices);
    MeshFileRange out;
    out.fileTriangles = n;
    out.bytesRead = kHeaderBytes + (end - begin + n) * kRecordBytes;  // the range, then the whole stream
    out.largestBuffer = std::min(n, kRecordsPerRead) * kRecordBytes;
    forEachRecord(*f, path, 0, n, [&](std::size_t t, const Vec3* c) {
        NormalSum* at[3] = {nullptr, nullptr, nullptr};
        bool ours = false;
        for (int k = 0; k < 3; ++k) {
            if (!isFinite(c[k]))
                failAtByte(path, kHeaderBytes + t * kRecordBytes + 12 + 12 * std::size_t(k),
                           "triangle " + std::to_string(t) + ": vertex " + std::to_string(k) +
                               " has a NaN or infinite coordinate");
            out.fileBounds.extend(transformPoint(Mat4(), c[k]));
            if (vertices == 0) continue;
            const std::uint32_t* id = local.find(weld::PositionKey(c[k]));
            if (!id) continue;
            const std::uint32_t v = *id;
            if (firstSeen[v] == kUnseen) {
                firstSeen[v] = 3 * t + std::size_t(k);
                positions[v] = c[k];
            }
            at[k] = &sums[v];
            ours = true;
        }
        if (ours && options.computeMissingNormals) {
            // The welded mesh's corners: each vertex at its first appearance's position.
            Vec3 corners[3];
            for (int k = 0; k < 3; ++k) corners[k] = at[k] ? positions[std::size_t(at[k] - sums.data())] : c[k];
            addToNormalSums(corners, options.weighting, at);
        }
    });

    // The vertices in the whole mesh's order, then the triangles' indices into them.
    std::vector<std::uint32_t> order(vertices), renumber(vertices);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return firstSeen[a] < firstSeen[b]; });
    Mesh& mesh = out.mesh;
    mesh.positions.reserve(vertices);
    for (std::size_t i = 0; i < vertices; ++i) {
        renumber[order[i]] = std::uint32_t(i);
        mesh.positions.push_back(positions[order[i]]);
        if (options.computeMissingNormals) mesh.normals.push_back(normalOfSum(sums[order[i]]));
    }
    mesh.indices.reserve(indices.size());
    for (std::uint32_t i : indices) mesh.indices.push_back(renumber[i]);
    return out;
}

}  // namespace prism
