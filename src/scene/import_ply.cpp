// src/scene/import_ply.cpp -- PLY (Stanford polygon format), ASCII and binary, both endians,
// read whole (src/scene/import_ply.h has the format's reading; import_ply_range.cpp reads a
// range of a binary file's triangles with the same code).
#include <charconv>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "scene/import_common.h"
#include "scene/import_ply.h"
#include "util/huge_pages.h"

namespace prism {
namespace ply {

using namespace import_detail;

namespace {

/// Splits one header line into whitespace-separated words.
std::vector<std::string_view> words(std::string_view line) {
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        std::size_t j = i;
        while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

}  // namespace

std::optional<Header> parseHeader(const std::string& path, std::string_view all, std::size_t fileSize,
                                  const ImportOptions& options) {
    const bool partial = all.size() < fileSize;  // more of the file follows `all`
    if (all.size() < 4 && partial) return std::nullopt;
    if (all.substr(0, 3) != "ply" || all.size() < 4 || (all[3] != '\n' && all[3] != '\r'))
        failAtLine(path, 1, "not a PLY file: it must start with the line 'ply'");
    Header h;
    bool haveFormat = false;
    std::vector<std::string> warnings;  // given out once the header is complete
    std::size_t pos = 0, line = 0;
    bool ended = false;
    while (!ended) {
        if (pos >= all.size()) {
            if (partial) return std::nullopt;
            failAtLine(path, line, "unexpected end of file inside the header (no 'end_header')");
        }
        const std::size_t nl = all.find('\n', pos);
        if (nl == std::string_view::npos && partial) return std::nullopt;
        const std::size_t lineEnd = nl == std::string_view::npos ? all.size() : nl;
        const std::string_view text = all.substr(pos, lineEnd - pos);
        ++line;
        pos = nl == std::string_view::npos ? all.size() : nl + 1;
        const auto w = words(text);
        if (line == 1 || w.empty()) continue;
        if (w[0] == "comment" || w[0] == "obj_info") continue;
        if (w[0] == "end_header") {
            ended = true;
        } else if (w[0] == "format") {
            if (w.size() < 3) failAtLine(path, line, "expected 'format <ascii|binary_little_endian|binary_big_endian> 1.0'");
            if (w[1] == "ascii") h.format = Format::Ascii;
            else if (w[1] == "binary_little_endian") h.format = Format::BinaryLE;
            else if (w[1] == "binary_big_endian") h.format = Format::BinaryBE;
            else failAtLine(path, line, "unknown format " + quote(w[1]));
            if (w[2] != "1.0" && w[2] != "1") failAtLine(path, line, "unsupported PLY version " + quote(w[2]));
            haveFormat = true;
        } else if (w[0] == "element") {
            if (w.size() != 3) failAtLine(path, line, "expected 'element <name> <count>'");
            Element e;
            e.name = std::string(w[1]);
            e.headerLine = line;
            const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
            if (ec != std::errc() || p != w[2].data() + w[2].size())
                failAtLine(path, line, "element count " + quote(w[2]) + " is not a non-negative integer");
            h.elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (h.elements.empty()) failAtLine(path, line, "'property' before any 'element'");
            Property p;
            if (w.size() >= 2 && w[1] == "list") {
                if (w.size() != 5) failAtLine(path, line, "expected 'property list <count type> <value type> <name>'");
                const auto ct = parseType(w[2]);
                const auto vt = parseType(w[3]);
                if (!ct) failAtLine(path, line, "unknown type " + quote(w[2]));
                if (!vt) failAtLine(path, line, "unknown type " + quote(w[3]));
                if (!isInteger(*ct)) failAtLine(path, line, "a list's count type must be an integer type, not " + quote(w[2]));
                p.isList = true;
                p.countType = *ct;
                p.type = *vt;
                p.name = std::string(w[4]);
            } else {
                if (w.size() != 3) failAtLine(path, line, "expected 'property <type> <name>'");
                const auto t = parseType(w[1]);
                if (!t) failAtLine(path, line, "unknown type " + quote(w[1]));
                p.type = *t;
                p.name = std::string(w[2]);
            }
            h.elements.back().props.push_back(std::move(p));
        } else {
            // Not in the format, but some writers put free text here (Blender 2.4: "Created by").
            warnings.push_back("line " + std::to_string(line) + ": unknown header line skipped: " + quote(text));
        }
    }
    if (!haveFormat) failAtLine(path, line, "the header has no 'format' line");
    for (const std::string& w : warnings) warn(options, path, w);

    // ---- counts against the file size, before any allocation ------------------------------------
    // Every value takes at least one byte (ASCII: a digit; binary: its size), so an element
    // count times its minimum size cannot exceed what is left of the file.
    const std::size_t bodyBytes = fileSize - pos;
    std::uint64_t need = 0;
    for (const Element& e : h.elements) {
        std::uint64_t minSize = 0;
        for (const Property& p : e.props)
            minSize += h.format == Format::Ascii ? 1 : (p.isList ? typeSize(p.countType) : typeSize(p.type));
        if (e.count > 0 && minSize > 0 && e.count > (bodyBytes + 1) / minSize)
            failAtLine(path, e.headerLine,
                       "element '" + e.name + "' declares " + std::to_string(e.count) + " entries of at least " +
                           std::to_string(minSize) + " bytes, but only " + std::to_string(bodyBytes) +
                           " bytes of data follow the header (truncated file or absurd count)");
        if (e.count > 0 && minSize == 0 && e.count > bodyBytes + 1)
            failAtLine(path, e.headerLine, "element '" + e.name + "' has no properties and an absurd count");
        need += e.count * minSize;
    }
    if (h.format != Format::Ascii && need > bodyBytes)
        failAtByte(path, fileSize, "truncated data: the header's elements need at least " + std::to_string(need) +
                                       " bytes, the file has " + std::to_string(bodyBytes) + " after the header");
    h.bodyStart = pos;
    h.lines = line;
    return h;
}

VertexAttributes vertexAttributes(const std::string& path, const Element& e) {
    VertexAttributes a;
    bool has[12] = {};
    for (const Property& p : e.props) {
        a.slots.push_back(p.isList ? Slot::None : slotOf(p.name));
        has[static_cast<int>(a.slots.back())] = true;
    }
    if (!has[int(Slot::X)] || !has[int(Slot::Y)] || !has[int(Slot::Z)])
        failAtLine(path, e.headerLine, "element 'vertex' lacks one of the properties x, y, z");
    a.normals = has[int(Slot::NX)] && has[int(Slot::NY)] && has[int(Slot::NZ)];
    a.uvs = has[int(Slot::U)] && has[int(Slot::V)];
    a.colors = has[int(Slot::R)] && has[int(Slot::G)] && has[int(Slot::B)];
    if (e.count > std::numeric_limits<std::uint32_t>::max())
        failAtLine(path, e.headerLine, "too many vertices for 32-bit indices");
    return a;
}

std::optional<VertexLayout> vertexLayout(const Element& e, Format format) {
    if (format != Format::BinaryLE || std::endian::native != std::endian::little) return std::nullopt;
    VertexLayout l;
    std::fill(std::begin(l.at), std::end(l.at), -1);
    bool colorSet = false;
    for (const Property& p : e.props) {
        if (p.isList) return std::nullopt;
        const Slot slot = slotOf(p.name);
        if (slot >= Slot::R) {
            if (p.type != Type::Uint8 && p.type != Type::Uint16 && p.type != Type::Float32) return std::nullopt;
            if (colorSet && p.type != l.colorType) return std::nullopt;
            l.colorType = p.type;
            colorSet = true;
        } else if (slot != Slot::None && p.type != Type::Float32) {
            return std::nullopt;
        }
        l.lastValue = l.stride;
        if (slot != Slot::None) l.at[int(slot)] = int(l.stride);  // a repeated name: the last wins
        l.stride += typeSize(p.type);
    }
    return l;
}

int faceListIndex(const std::string& path, const Element& e) {
    int listIndex = -1;
    for (std::size_t k = 0; k < e.props.size(); ++k)
        if (e.props[k].isList && (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
            listIndex = static_cast<int>(k);
    if (listIndex < 0) failAtLine(path, e.headerLine, "element 'face' has no list property 'vertex_indices' or 'vertex_index'");
    if (!isInteger(e.props[std::size_t(listIndex)].type)) failAtLine(path, e.headerLine, "face indices must have an integer type");
    return listIndex;
}

bool fastFaces(const Element& e, Format format, std::size_t nv) {
    return format == Format::BinaryLE && std::endian::native == std::endian::little && e.props.size() == 1 &&
           e.props[0].isList && (e.props[0].type == Type::Int32 || e.props[0].type == Type::Uint32) &&
           (e.props[0].countType == Type::Uint8 || e.props[0].countType == Type::Int8) &&
           (e.props[0].type == Type::Uint32 || nv <= 0x7fffffffu);
}

}  // namespace ply

Mesh loadPly(const std::string& path, const ImportOptions& options) { return import_detail::loadPlyWith(path, options, true); }

Mesh import_detail::loadPlyWith(const std::string& path, const ImportOptions& options, bool fastPaths,
                                std::size_t* fastValues) {
    using namespace ply;
    const std::string data = readWholeFile(path, options);
    const std::string_view all(data);
    const Header header = *parseHeader(path, all, all.size(), options);
    const Format format = header.format;

    // ---- body -----------------------------------------------------------------------------------
    Mesh mesh;
    MemoryBytes bytes{all};
    BodyReader in(path, bytes, header.bodyStart, header.lines + 1, format);
    bool haveVertices = false;
    std::size_t faceLine = 0, triangles = 0;
    for (const Element& e : header.elements) {
        if (e.name == "vertex" && !haveVertices) {
            haveVertices = true;
            const VertexAttributes a = vertexAttributes(path, e);
            const std::size_t n = static_cast<std::size_t>(e.count);
            // (Large arrays on huge pages: reserved and advised before they are first written.)
            reserveAdvised(mesh.positions, n);
            mesh.positions.resize(n);
            if (a.normals) reserveAdvised(mesh.normals, n), mesh.normals.resize(n);
            if (a.uvs) reserveAdvised(mesh.uvs, n), mesh.uvs.resize(n);
            if (a.colors) reserveAdvised(mesh.colors, n), mesh.colors.resize(n);
            auto put = [&](std::size_t i, const VertexValues& v) {
                mesh.positions[i] = v.p;
                if (a.normals) mesh.normals[i] = v.normal;
                if (a.uvs) mesh.uvs[i] = v.uv;
                if (a.colors) mesh.colors[i] = v.color;
            };
            std::size_t i = 0;
            if (const auto layout = fastPaths ? vertexLayout(e, format) : std::nullopt;
                layout && in.remaining() / layout->stride >= n) {
                i = readVerticesFast(*layout, all.data() + in.offset(), n, a, put);
                in.seek(in.offset() + i * layout->stride);
                if (fastValues) *fastValues += i;
            }
            for (; i < n; ++i) put(i, readVertex(in, e, a, i));
        } else if (e.name == "face") {
            if (!haveVertices) failAtLine(path, e.headerLine, "element 'face' comes before element 'vertex'");
            faceLine = e.headerLine;
            const int listIndex = faceListIndex(path, e);
            const std::size_t nv = mesh.positions.size();
            reserveAdvised(mesh.indices, static_cast<std::size_t>(e.count) * 3);
            auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
                mesh.indices.push_back(a);
                mesh.indices.push_back(b);
                mesh.indices.push_back(c);
            };
            std::vector<std::uint32_t> poly;
            std::uint64_t i = 0;
            if (fastPaths && fastFaces(e, format, nv)) {
                std::size_t at = in.offset();
                i = readFacesFast(all.data(), all.size(), at, e.count, nv, options.maxTriangles, triangles, emit);
                in.seek(at);
                if (fastValues) *fastValues += i;
            }
            for (; i < e.count; ++i) readFace(in, e, listIndex, i, nv, options.maxTriangles, triangles, poly, emit);
        } else {
            for (std::uint64_t i = 0; i < e.count; ++i) skipEntry(in, e);
        }
    }
    if (!haveVertices) fail(path, "the file has no element 'vertex'");
    if (faceLine == 0) warn(options, path, "no faces: a point cloud of " + std::to_string(mesh.positions.size()) + " vertices");
    finishMesh(mesh, path, options);
    return mesh;
}

}  // namespace prism
