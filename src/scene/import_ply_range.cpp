// src/scene/import_ply_range.cpp -- a range of a binary PLY file's triangles
// (prism/scene/import_range.h, ply::loadRange), read through a FileWindow with the whole
// reader's code for the header, the vertices and the faces (src/scene/import_ply.h), so the
// values and the messages are loadPly's.
//
// A process reading triangles [begin, end) of a file:
//  1. streams the body once, in file order, as loadPly reads it: every vertex's position (the
//     checks and the file's bounds) and stored normal (whether any is broken), every face (the
//     checks, the fan triangulation, the triangle count), keeping only the range's triangles;
//  2. reads the vertex records its triangles use (a fixed stride: one seek each, in order);
//  3. only if it must compute vertex normals (none stored, or broken ones among its vertices):
//     the welded group of each such vertex (every vertex of the file at the same position, as
//     computeVertexNormals welds) is found by streaming the positions again; the corners of
//     the triangles touching a group by streaming the faces again, their positions by reading
//     those records; then the faces once more, adding each triangle touching a group to the
//     sums in triangle order, as computeVertexNormals adds them, so the normals are the same
//     bits.
// What it holds: its triangles and vertices, one read buffer (FileWindow), and in case 3 two
// bits per vertex of the file, the groups' keys and sums and the corners' positions; never the
// whole mesh.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "geometry/normals_weld.h"
#include "prism/geometry/normals.h"
#include "prism/math/mat.h"
#include "scene/import_common.h"
#include "scene/import_ply.h"
#include "scene/import_range_file.h"

namespace prism::ply {
namespace {

using import_detail::fail;
using import_detail::FileWindow;
using Reader = BodyReader<FileWindow>;

/// Where a binary PLY readable by ranges keeps its vertices and faces.
struct RangeLayout {
    Header header;
    std::size_t vertex = 0, face = 0;  ///< the elements' indices in the header
    VertexAttributes attributes;
    std::size_t stride = 0;            ///< of one vertex record
    std::optional<VertexLayout> fast;  ///< the fast path's layout, when it applies
    int listIndex = -1;
    std::size_t vertices() const { return std::size_t(header.elements[vertex].count); }
};

/// The header, read from as much of the file's start as it needs.
Header readHeader(FileWindow& file, const std::string& path, const ImportOptions& options) {
    for (std::size_t want = std::size_t(1) << 16;; want *= 2) {
        const std::size_t n = std::min(want, file.size());
        if (std::optional<Header> h = parseHeader(path, std::string_view(file.bytes(0, n), n), file.size(), options))
            return std::move(*h);
    }
}

/// The layout, if the file has one loadRange reads: binary, a first vertex element of scalars
/// with x, y, z, one face element after it with a vertex list. Anything else (and a header
/// loadPly refuses at these elements) is left to loadPly.
std::optional<RangeLayout> rangeLayout(Header h, const std::string& path) {
    if (h.format == Format::Ascii) return std::nullopt;
    RangeLayout l;
    bool haveVertex = false, haveFace = false;
    for (std::size_t k = 0; k < h.elements.size(); ++k) {
        const Element& e = h.elements[k];
        if (e.name == "vertex" && !haveVertex) {
            haveVertex = true;
            l.vertex = k;
        } else if (e.name == "face") {
            if (!haveVertex || haveFace) return std::nullopt;
            haveFace = true;
            l.face = k;
        }
    }
    if (!haveFace) return std::nullopt;
    const Element& v = h.elements[l.vertex];
    for (const Property& p : v.props) {
        if (p.isList) return std::nullopt;
        l.stride += typeSize(p.type);
    }
    try {
        l.attributes = vertexAttributes(path, v);
        l.listIndex = faceListIndex(path, h.elements[l.face]);
    } catch (const Error&) {
        return std::nullopt;  // loadPly's message, in loadPly's order
    }
    l.fast = vertexLayout(v, h.format);
    l.header = std::move(h);
    return l;
}

/// Skips an element loadRange does not read: a jump when its entries have a fixed size and
/// the file holds them all, else entry by entry with loadPly's checks.
void skipElement(Reader& in, const Element& e) {
    std::size_t size = 0;
    bool fixed = true;
    for (const Property& p : e.props) {
        fixed = fixed && !p.isList;
        size += typeSize(p.type);
    }
    if (fixed && (size == 0 || e.count <= in.remaining() / size)) {
        in.seek(in.offset() + std::size_t(e.count) * size);
        return;
    }
    for (std::uint64_t i = 0; i < e.count; ++i) skipEntry(in, e);
}

/// Calls fn(i, values) for every vertex, in order, from the reader's place (the vertex
/// section's start), with loadPly's checks; `a` says which attributes the fast path decodes.
template <class Fn>
void forEachVertex(FileWindow& file, Reader& in, const RangeLayout& l, const VertexAttributes& a, Fn&& fn) {
    const Element& e = l.header.elements[l.vertex];
    const std::size_t n = l.vertices();
    for (std::size_t i = 0; i < n;) {
        if (l.fast) {
            const std::size_t pos = in.offset();
            const std::size_t k = std::min({n - i, std::max<std::size_t>(1, FileWindow::kPieceBytes / l.stride),
                                            in.remaining() / l.stride});
            const std::size_t got =
                k == 0 ? 0 : readVerticesFast(*l.fast, file.bytes(pos, k * l.stride), k, a,
                                              [&](std::size_t j, const VertexValues& v) { fn(i + j, v); });
            in.seek(pos + got * l.stride);
            i += got;
            if (got == k && k > 0) continue;
        }
        fn(i, readVertex(in, e, l.attributes, i));  // (where the fast path stopped: its error)
        ++i;
    }
}

/// Calls fn(j, values) for the vertices ids[j] (ascending), each read at its record.
template <class Fn>
void forVerticesAt(FileWindow& file, Reader& in, const RangeLayout& l, std::size_t vertexStart,
                   const VertexAttributes& a, const std::vector<std::uint32_t>& ids, Fn&& fn) {
    const Element& e = l.header.elements[l.vertex];
    for (std::size_t j = 0; j < ids.size(); ++j) {
        const std::size_t pos = vertexStart + std::size_t(ids[j]) * l.stride;
        if (l.fast && readVerticesFast(*l.fast, file.bytes(pos, l.stride), 1, a,
                                       [&](std::size_t, const VertexValues& v) { fn(j, v); }) == 1)
            continue;
        in.seek(pos);
        fn(j, readVertex(in, e, l.attributes, ids[j]));
    }
}

/// Calls emit(a, b, c) for every triangle of the face section, in order (the fan of each
/// face), from the reader's place (the face section's start), with loadPly's checks;
/// `triangles` counts them.
template <class Emit>
void forEachTriangle(FileWindow& file, Reader& in, const RangeLayout& l, std::size_t maxTriangles,
                     std::size_t& triangles, Emit&& emit) {
    const Element& e = l.header.elements[l.face];
    const std::size_t nv = l.vertices();
    const bool fast = fastFaces(e, l.header.format, nv);
    std::vector<std::uint32_t> poly;
    for (std::uint64_t i = 0; i < e.count;) {
        if (fast) {
            const std::size_t pos = in.offset();
            const std::size_t avail = file.piece(pos);
            std::size_t used = 0;
            if (avail > 0) i += readFacesFast(file.bytes(pos, avail), avail, used, e.count - i, nv, maxTriangles, triangles, emit);
            in.seek(pos + used);
            if (i == e.count) break;
        }
        // The face the fast path stopped at (across the end of its piece, or its error).
        readFace(in, e, l.listIndex, i, nv, maxTriangles, triangles, poly, emit);
        ++i;
    }
}

/// Sorted, without repeats.
std::vector<std::uint32_t> sortedUnique(std::vector<std::uint32_t> v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
    return v;
}

std::size_t indexIn(const std::vector<std::uint32_t>& sorted, std::uint32_t id) {
    return std::size_t(std::lower_bound(sorted.begin(), sorted.end(), id) - sorted.begin());
}

/// The welded groups of some positions: one per distinct PositionKey, found by binary search
/// (16 bytes a position, where a hash table at most half full takes 40).
class Groups {
public:
    explicit Groups(const std::vector<Vec3>& positions) : of_(positions.size()) {
        std::vector<std::pair<Key, std::uint32_t>> sorted;
        sorted.reserve(positions.size());
        for (std::size_t k = 0; k < positions.size(); ++k) sorted.emplace_back(keyOf(positions[k]), std::uint32_t(k));
        std::sort(sorted.begin(), sorted.end());
        for (const auto& [key, k] : sorted) {
            if (keys_.empty() || keys_.back() != key) keys_.push_back(key);
            of_[k] = std::uint32_t(keys_.size() - 1);
        }
    }
    std::size_t size() const { return keys_.size(); }
    /// The group of positions[k].
    std::uint32_t of(std::size_t k) const { return of_[k]; }
    /// The group of a position, or -1 if none.
    std::int64_t find(const Vec3& p) const {
        const Key key = keyOf(p);
        const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
        return it != keys_.end() && *it == key ? std::int64_t(it - keys_.begin()) : -1;
    }

private:
    using Key = std::array<std::uint32_t, 3>;
    static Key keyOf(const Vec3& p) {
        const weld::PositionKey k(p);  // (-0 folded into +0, as computeVertexNormals welds)
        return {k.b[0], k.b[1], k.b[2]};
    }
    std::vector<Key> keys_;
    std::vector<std::uint32_t> of_;
};

/// The vertex normals computeVertexNormals gives the range's vertices `need` (indices into
/// the range's vertices, whose positions `positions` holds), into normals[j] for j in need:
/// step 3 above.
void computeNormals(FileWindow& file, Reader& in, const RangeLayout& l, std::size_t vertexStart, std::size_t faceStart,
                    const std::vector<Vec3>& positions, const std::vector<std::size_t>& need, NormalWeighting weighting,
                    std::vector<Vec3>& normals) {
    std::vector<Vec3> needed;
    needed.reserve(need.size());
    for (std::size_t j : need) needed.push_back(positions[j]);
    const Groups groups(needed);
    needed = {};

    // Every vertex of the file in one of the groups.
    const std::size_t nv = l.vertices();
    std::vector<bool> welded(nv, false);
    VertexAttributes positionsOnly = l.attributes;
    positionsOnly.normals = positionsOnly.uvs = positionsOnly.colors = false;
    in.seek(vertexStart);
    forEachVertex(file, in, l, positionsOnly, [&](std::size_t i, const VertexValues& v) {
        if (groups.find(v.p) >= 0) welded[i] = true;
    });

    // The corners of the triangles with a corner in a group, and their positions.
    std::vector<bool> isCorner(nv, false);
    std::size_t triangles = 0;
    in.seek(faceStart);
    forEachTriangle(file, in, l, std::numeric_limits<std::size_t>::max(), triangles,
                    [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                        if (welded[a] || welded[b] || welded[c]) isCorner[a] = isCorner[b] = isCorner[c] = true;
                    });
    std::vector<std::uint32_t> corners;
    for (std::size_t v = 0; v < nv; ++v)
        if (isCorner[v]) corners.push_back(std::uint32_t(v));
    isCorner = {};
    std::vector<Vec3> at(corners.size());
    forVerticesAt(file, in, l, vertexStart, positionsOnly, corners,
                  [&](std::size_t j, const VertexValues& v) { at[j] = v.p; });

    // The faces once more: the sums in triangle order, as computeVertexNormals adds them.
    std::vector<NormalSum> sums(groups.size());
    triangles = 0;
    in.seek(faceStart);
    forEachTriangle(file, in, l, std::numeric_limits<std::size_t>::max(), triangles,
                    [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                        if (!(welded[a] || welded[b] || welded[c])) return;
                        const std::uint32_t id[3] = {a, b, c};
                        Vec3 p[3];
                        NormalSum* s[3] = {nullptr, nullptr, nullptr};
                        for (int k = 0; k < 3; ++k) {
                            p[k] = at[indexIn(corners, id[k])];
                            if (welded[id[k]]) s[k] = &sums[std::size_t(groups.find(p[k]))];
                        }
                        addToNormalSums(p, weighting, s);
                    });
    for (std::size_t k = 0; k < need.size(); ++k) normals[need[k]] = normalOfSum(sums[groups.of(k)]);
}

bool goodNormal(const Vec3& v) {
    const float len = length(v);
    return len > 1e-12f && std::isfinite(len);
}

}  // namespace

std::optional<std::size_t> rangeTriangles(const std::string& path, const ImportOptions& options) {
    ImportOptions quiet = options;
    quiet.warnings = nullptr;  // (loadRange gives the header's warnings)
    FileWindow file(path, quiet);
    if (file.size() == 0) return std::nullopt;  // loadPly: "the file is empty"
    std::optional<RangeLayout> l = rangeLayout(readHeader(file, path, quiet), path);
    if (!l) return std::nullopt;
    Reader in(path, file, l->header.bodyStart, 0, l->header.format);
    std::size_t triangles = 0;
    try {
        for (std::size_t k = 0; k < l->face; ++k) skipElement(in, l->header.elements[k]);
        // The face section's counts: each list's count read, its entries jumped over.
        const Element& e = l->header.elements[l->face];
        for (std::uint64_t i = 0; i < e.count; ++i)
            for (std::size_t k = 0; k < e.props.size(); ++k) {
                const Property& p = e.props[k];
                std::size_t skip = typeSize(p.type);
                if (p.isList) {
                    const double c = in.read(p.countType, "a list count");
                    if (!(c >= 0 && c * double(typeSize(p.type)) <= double(in.remaining()))) return triangles;
                    if (int(k) == l->listIndex) {
                        if (c < 3) return triangles;
                        triangles += std::size_t(c) - 2;
                    }
                    skip = std::size_t(c) * typeSize(p.type);
                }
                if (skip > in.remaining()) return triangles;
                in.seek(in.offset() + skip);
            }
    } catch (const Error&) {
        // The body breaks off: counted up to there (loadRange reports the break).
    }
    return triangles;
}

MeshFileRange loadRange(const std::string& path, std::size_t begin, std::size_t end, const ImportOptions& options) {
    if (options.readFiles) options.readFiles->push_back(path);
    FileWindow file(path, options);
    if (file.size() == 0) fail(path, "the file is empty");
    std::optional<RangeLayout> layout = rangeLayout(readHeader(file, path, options), path);
    if (!layout) fail(path, "not a file that can be read by ranges (binary STL or binary PLY)");
    const RangeLayout& l = *layout;
    const std::size_t nv = l.vertices();

    // 1. The body in file order: loadPly's checks, the bounds, the range's triangles.
    MeshFileRange out;
    Reader in(path, file, l.header.bodyStart, 0, l.header.format);
    std::size_t vertexStart = 0, faceStart = 0, triangles = 0, t = 0;
    bool broken = false;  // a stored normal of the file is zero or not finite
    std::vector<std::uint32_t> corners;  // the range's triangles (the file's vertex ids)
    if (begin <= end && end - begin <= file.size()) corners.reserve(3 * (end - begin));
    VertexAttributes checked = l.attributes;
    checked.uvs = checked.colors = false;
    for (std::size_t k = 0; k < l.header.elements.size(); ++k) {
        if (k == l.vertex) {
            vertexStart = in.offset();
            forEachVertex(file, in, l, checked, [&](std::size_t, const VertexValues& v) {
                out.fileBounds.extend(transformPoint(Mat4(), v.p));
                if (l.attributes.normals && !goodNormal(v.normal)) broken = true;
            });
        } else if (k == l.face) {
            faceStart = in.offset();
            forEachTriangle(file, in, l, options.maxTriangles, triangles, [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                if (t >= begin && t < end) corners.insert(corners.end(), {a, b, c});
                ++t;
            });
        } else {
            skipElement(in, l.header.elements[k]);
        }
    }
    out.fileTriangles = triangles;
    if (begin > end || end > triangles)
        throw Error(path + ": triangles [" + std::to_string(begin) + ", " + std::to_string(end) +
                    ") are outside the file's " + std::to_string(triangles));

    // 2. The vertices the range uses, in the file's order, with their attributes.
    const std::vector<std::uint32_t> used = sortedUnique(corners);
    const std::size_t m = used.size();
    const VertexAttributes& a = l.attributes;
    Mesh& mesh = out.mesh;
    mesh.positions.resize(m);
    if (a.normals) mesh.normals.resize(m);
    if (a.uvs) mesh.uvs.resize(m);
    if (a.colors) mesh.colors.resize(m);
    forVerticesAt(file, in, l, vertexStart, a, used, [&](std::size_t j, const VertexValues& v) {
        mesh.positions[j] = v.p;
        if (a.normals) mesh.normals[j] = v.normal;
        if (a.uvs) mesh.uvs[j] = v.uv;
        if (a.colors) mesh.colors[j] = v.color;
    });
    mesh.indices.reserve(corners.size());
    for (std::uint32_t id : corners) mesh.indices.push_back(std::uint32_t(indexIn(used, id)));
    corners = {};  // (released before the normals' passes)

    // 3. The normals as finishMesh leaves them: stored ones normalised, missing or broken ones
    // computed (if asked; else broken ones (0, 0, 1)).
    for (Vec3& v : mesh.normals)
        if (goodNormal(v)) v = v / length(v);
    if (broken) import_detail::warn(options, path, "some stored normals are zero or not finite; replaced by computed ones");
    if (options.computeMissingNormals && (!a.normals || broken) && nv > 0) {
        std::vector<std::size_t> need;
        for (std::size_t j = 0; j < m; ++j)
            if (!a.normals || !goodNormal(mesh.normals[j])) need.push_back(j);
        if (!a.normals) mesh.normals.resize(m);
        if (!need.empty())
            computeNormals(file, in, l, vertexStart, faceStart, mesh.positions, need, options.weighting, mesh.normals);
    } else if (broken) {
        for (Vec3& v : mesh.normals)
            if (!(length(v) > 1e-12f) || !isFinite(v)) v = Vec3{0, 0, 1};
    }
    out.bytesRead = file.bytesRead();
    out.largestBuffer = file.largestBuffer();
    return out;
}

}  // namespace prism::ply
