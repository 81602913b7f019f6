// src/scene/import_ply.h -- what the two PLY readers share: import_ply.cpp reads a file whole,
// import_ply_range.cpp reads a range of its triangles (prism/scene/import_range.h). The header,
// the body's values, one vertex and one face are read by the same code in both, so the values
// and the error messages are the same. Private to src/scene/.
//
// The header declares elements ("element vertex 8") each with scalar properties ("property float
// x") or list properties ("property list uchar int vertex_indices"); the body stores the
// elements in header order. We read "vertex" and "face" and skip everything else, property by
// property, so an unknown element or property never desynchronises the reader.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "prism/geometry/mesh.h"
#include "prism/scene/import_range.h"
#include "scene/import_common.h"

namespace prism::ply {

enum class Type { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

inline std::optional<Type> parseType(std::string_view s) {
    if (s == "char" || s == "int8") return Type::Int8;
    if (s == "uchar" || s == "uint8") return Type::Uint8;
    if (s == "short" || s == "int16") return Type::Int16;
    if (s == "ushort" || s == "uint16") return Type::Uint16;
    if (s == "int" || s == "int32") return Type::Int32;
    if (s == "uint" || s == "uint32") return Type::Uint32;
    if (s == "float" || s == "float32") return Type::Float32;
    if (s == "double" || s == "float64") return Type::Float64;
    return std::nullopt;
}

inline std::size_t typeSize(Type t) {
    switch (t) {
        case Type::Int8: case Type::Uint8: return 1;
        case Type::Int16: case Type::Uint16: return 2;
        case Type::Int32: case Type::Uint32: case Type::Float32: return 4;
        case Type::Float64: return 8;
    }
    return 1;
}

inline bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

/// The value that an unsigned integer colour channel of this type maps to 1.0.
inline double colorScale(Type t) {
    switch (t) {
        case Type::Uint8: case Type::Int8: return 255.0;
        case Type::Uint16: case Type::Int16: return 65535.0;
        case Type::Uint32: case Type::Int32: return 4294967295.0;
        default: return 1.0;
    }
}

struct Property {
    std::string name;
    Type type = Type::Float32;
    bool isList = false;
    Type countType = Type::Uint8;
};

struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::vector<Property> props;
    std::size_t headerLine = 0;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

struct Header {
    Format format = Format::Ascii;
    std::vector<Element> elements;
    std::size_t bodyStart = 0;  ///< the byte after "end_header\n"
    std::size_t lines = 0;      ///< the header's lines (the body starts on line lines + 1)
};

/// Parses the header at the start of `head`, the first bytes of a file of `fileSize` bytes, and
/// checks the elements' counts against the file's size (before anything is allocated). nullopt
/// when `head` ends inside the header and the file goes on (read more of it). Warnings (unknown
/// header lines) go to options.warnings only when the header is complete.
std::optional<Header> parseHeader(const std::string& path, std::string_view head, std::size_t fileSize,
                                  const ImportOptions& options);

/// A whole file in memory, as BodyReader reads it.
struct MemoryBytes {
    std::string_view data;
    std::size_t size() const { return data.size(); }
    const char* bytes(std::size_t pos, std::size_t /*n*/) const { return data.data() + pos; }
};

/// Reads values of the body, ASCII or binary, and knows where it is for error messages.
/// Source: MemoryBytes, or anything with size() and bytes(pos, n) (pos + n <= size(), valid
/// until the next call) for binary files read in pieces.
template <class Source>
class BodyReader {
public:
    BodyReader(const std::string& path, Source& src, std::size_t start, std::size_t line, Format f)
        : path_(path), src_(src), pos_(start), valueStart_(start), line_(line), format_(f) {}

    /// Reads one value of type t; `what` says what it is for the error message.
    double read(Type t, const char* what) {
        if constexpr (std::is_same_v<Source, MemoryBytes>)
            if (format_ == Format::Ascii) return readAscii(t, what);
        return readBinary(t, what);
    }

    /// Fails at the start of the value read last (or at the current position before any).
    [[noreturn]] void failHere(const std::string& what) const {
        if (format_ == Format::Ascii) import_detail::failAtLine(path_, line_, what);
        import_detail::failAtByte(path_, valueStart_, what);
    }
    std::size_t remaining() const { return src_.size() - pos_; }
    /// Where the next value starts, and a jump there (the fast paths below read in between).
    std::size_t offset() const { return pos_; }
    void seek(std::size_t pos) { pos_ = valueStart_ = pos; }

private:
    double readAscii(Type t, const char* what) {
        const std::string_view data = src_.data;
        // Skip whitespace, counting lines.
        while (pos_ < data.size()) {
            const char c = data[pos_];
            if (c == '\n') ++line_;
            else if (c != ' ' && c != '\t' && c != '\r') break;
            ++pos_;
        }
        if (pos_ >= data.size()) failHere(std::string("unexpected end of file: expected ") + what);
        std::size_t end = pos_;
        while (end < data.size() && data[end] != ' ' && data[end] != '\t' && data[end] != '\r' && data[end] != '\n')
            ++end;
        const std::string_view tok = data.substr(pos_, end - pos_);
        double v = 0;
        const char* first = tok.data();
        if (!tok.empty() && tok[0] == '+') ++first;
        const auto [ptr, ec] = import_detail::parseDouble(first, tok.data() + tok.size(), v);
        if (ec != std::errc() || ptr != tok.data() + tok.size())
            failHere(std::string("expected a number for ") + what + ", found " + import_detail::quote(tok));
        if (isInteger(t) && (!std::isfinite(v) || v != std::floor(v)))
            failHere(std::string("expected an integer for ") + what + ", found " + import_detail::quote(tok));
        pos_ = end;
        return v;
    }

    double readBinary(Type t, const char* what) {
        const std::size_t n = typeSize(t);
        valueStart_ = pos_;
        if (remaining() < n)
            failHere(std::string("truncated data: the file ends inside ") + what + " (" + std::to_string(n) +
                     "-byte value, " + std::to_string(remaining()) + " bytes left)");
        unsigned char b[8];
        std::memcpy(b, src_.bytes(pos_, n), n);
        const bool swap = (format_ == Format::BinaryBE) != (std::endian::native == std::endian::big);
        if (swap)
            for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
        pos_ += n;
        switch (t) {
            case Type::Int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
            case Type::Uint8: return b[0];
            case Type::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
            case Type::Uint16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
            case Type::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
            case Type::Uint32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
            case Type::Float32: { float v; std::memcpy(&v, b, 4); return v; }
            case Type::Float64: { double v; std::memcpy(&v, b, 8); return v; }
        }
        return 0;
    }

    const std::string& path_;
    Source& src_;
    std::size_t pos_;
    std::size_t valueStart_;
    std::size_t line_;
    Format format_;
};

/// Which vertex attribute a property feeds, if any.
enum class Slot { None, X, Y, Z, NX, NY, NZ, U, V, R, G, B };

inline Slot slotOf(std::string_view n) {
    if (n == "x") return Slot::X;
    if (n == "y") return Slot::Y;
    if (n == "z") return Slot::Z;
    if (n == "nx") return Slot::NX;
    if (n == "ny") return Slot::NY;
    if (n == "nz") return Slot::NZ;
    if (n == "u" || n == "s" || n == "texture_u" || n == "texture_s") return Slot::U;
    if (n == "v" || n == "t" || n == "texture_v" || n == "texture_t") return Slot::V;
    if (n == "red" || n == "diffuse_red" || n == "r") return Slot::R;
    if (n == "green" || n == "diffuse_green" || n == "g") return Slot::G;
    if (n == "blue" || n == "diffuse_blue" || n == "b") return Slot::B;
    return Slot::None;
}

// ---- one vertex -----------------------------------------------------------------------------

/// What the vertex element holds: each property's slot, and which attributes are complete.
struct VertexAttributes {
    std::vector<Slot> slots;
    bool normals = false, uvs = false, colors = false;
};
/// Fails (naming the header line) if the element lacks x, y or z or has too many vertices.
VertexAttributes vertexAttributes(const std::string& path, const Element& e);

/// One vertex's values, as the Mesh stores them.
struct VertexValues {
    Vec3 p, normal, color;
    Vec2 uv;
};

/// Reads vertex i with the general reader; fails on a non-finite position.
template <class Source>
VertexValues readVertex(BodyReader<Source>& in, const Element& e, const VertexAttributes& a, std::size_t i) {
    VertexValues v;
    for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& pr = e.props[k];
        if (pr.isList) {
            const double c = in.read(pr.countType, "a list count");
            if (c < 0 || c > double(in.remaining()))
                in.failHere("list '" + pr.name + "' has an impossible length " + std::to_string(c));
            for (std::uint64_t j = 0; j < std::uint64_t(c); ++j) in.read(pr.type, "a list entry");
            continue;
        }
        const double x = in.read(pr.type, pr.name.c_str());
        const float f = static_cast<float>(x);
        switch (a.slots[k]) {
            case Slot::X: v.p.x = f; break;
            case Slot::Y: v.p.y = f; break;
            case Slot::Z: v.p.z = f; break;
            case Slot::NX: v.normal.x = f; break;
            case Slot::NY: v.normal.y = f; break;
            case Slot::NZ: v.normal.z = f; break;
            case Slot::U: v.uv.x = f; break;
            case Slot::V: v.uv.y = f; break;
            case Slot::R: v.color.x = float(x / colorScale(pr.type)); break;
            case Slot::G: v.color.y = float(x / colorScale(pr.type)); break;
            case Slot::B: v.color.z = float(x / colorScale(pr.type)); break;
            case Slot::None: break;
        }
    }
    if (!isFinite(v.p)) in.failHere("vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
    return v;
}

// ---- fast paths for the common binary layouts ------------------------------------------------
// A little-endian file whose vertex element is all scalars, with float x y z (and float normals
// and texture coordinates, colours of one type) has a fixed stride: each vertex is read at
// fixed offsets, without a type dispatch per value. A face element that is only its index list
// with int or uint indices is read the same way. Each gives the values the general reader
// gives (each float through double, as BodyReader::read returns them; colours divided in
// double); at the first vertex or face that would be an error, the general reader takes over
// from there, so the messages are its own.

/// Offsets of the slots in one vertex, if the element has the fast layout.
struct VertexLayout {
    std::size_t stride = 0;
    std::size_t lastValue = 0;  // offset of the last property (BodyReader's place for errors)
    int at[12];                 // byte offset of each Slot's property, -1 if absent
    Type colorType = Type::Uint8;
};

std::optional<VertexLayout> vertexLayout(const Element& e, Format format);

inline float floatAt(const char* p) {
    float f;
    std::memcpy(&f, p, 4);
    return static_cast<float>(static_cast<double>(f));  // as the general reader: through double
}

/// Reads vertices [0, n) of the fast layout from `data` while they are valid, calling
/// put(i, values) for each (the attributes `a` says are complete); returns how many it read.
template <class Put>
std::size_t readVerticesFast(const VertexLayout& l, const char* data, std::size_t n, const VertexAttributes& a, Put&& put) {
    float lut[256];  // uchar colours: c / 255 in double, as colorScale does
    for (int c = 0; c < 256; ++c) lut[c] = float(double(c) / colorScale(Type::Uint8));
    const int* at = l.at;
    for (std::size_t i = 0; i < n; ++i) {
        const char* p = data + i * l.stride;
        VertexValues v;
        v.p = {floatAt(p + at[int(Slot::X)]), floatAt(p + at[int(Slot::Y)]), floatAt(p + at[int(Slot::Z)])};
        if (!isFinite(v.p)) return i;
        if (a.normals) v.normal = {floatAt(p + at[int(Slot::NX)]), floatAt(p + at[int(Slot::NY)]), floatAt(p + at[int(Slot::NZ)])};
        if (a.uvs) v.uv = {floatAt(p + at[int(Slot::U)]), floatAt(p + at[int(Slot::V)])};
        if (a.colors) {
            float c[3];
            for (int k = 0; k < 3; ++k) {
                const char* q = p + at[int(Slot::R) + k];
                if (l.colorType == Type::Uint8) {
                    c[k] = lut[static_cast<unsigned char>(*q)];
                } else if (l.colorType == Type::Uint16) {
                    std::uint16_t u;
                    std::memcpy(&u, q, 2);
                    c[k] = float(double(u) / colorScale(Type::Uint16));
                } else {
                    c[k] = floatAt(q);
                }
            }
            v.color = {c[0], c[1], c[2]};
        }
        put(i, v);
    }
    return n;
}

// ---- one face -------------------------------------------------------------------------------

/// The index of the face element's vertex list; fails (naming the header line) if it has none
/// or its type is not an integer type.
int faceListIndex(const std::string& path, const Element& e);

/// Whether a face element is only its index list, little endian, with int or uint indices
/// (and int indices can address every one of nv vertices).
bool fastFaces(const Element& e, Format format, std::size_t nv);

/// Reads faces from data[pos..size) while they are valid (a count of 3 or more, in the data,
/// every index below nv, `triangles` staying within maxTriangles), fanned into triangles:
/// emit(a, b, c) for each, `triangles` counting them; moves pos past them and returns how many
/// faces it read (at most count).
template <class Emit>
std::uint64_t readFacesFast(const char* data, std::size_t size, std::size_t& pos, std::uint64_t count, std::size_t nv,
                            std::size_t maxTriangles, std::size_t& triangles, Emit&& emit) {
    for (std::uint64_t f = 0; f < count; ++f) {
        if (pos >= size) return f;
        const unsigned char c = static_cast<unsigned char>(data[pos]);
        if (c < 3 || c > 127 || size - pos - 1 < std::size_t(c) * 4) return f;
        std::uint32_t idx[127];
        std::memcpy(idx, data + pos + 1, std::size_t(c) * 4);
        bool ok = true;
        for (unsigned k = 0; k < c; ++k) ok &= idx[k] < nv;  // an int index < 0 is >= nv as uint32
        if (!ok || (triangles + c - 2) > maxTriangles) return f;
        for (unsigned k = 1; k + 1 < c; ++k) emit(idx[0], idx[k], idx[k + 1]);
        triangles += c - 2;
        pos += 1 + std::size_t(c) * 4;
    }
    return count;
}

/// Reads face i with the general reader, fanned into triangles: emit(a, b, c) for each,
/// `triangles` counting them. Fails on a bad count, an index out of range, fewer than 3 corners
/// or more than maxTriangles triangles.
template <class Source, class Emit>
void readFace(BodyReader<Source>& in, const Element& e, int listIndex, std::uint64_t i, std::size_t nv,
              std::size_t maxTriangles, std::size_t& triangles, std::vector<std::uint32_t>& poly, Emit&& emit) {
    for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& pr = e.props[k];
        if (!pr.isList) {
            in.read(pr.type, pr.name.c_str());
            continue;
        }
        const double c = in.read(pr.countType, "a list count");
        if (c < 0 || c > double(in.remaining()))
            in.failHere("face " + std::to_string(i) + ": list '" + pr.name + "' has an impossible length " +
                        std::to_string(c));
        const std::size_t count = static_cast<std::size_t>(c);
        if (static_cast<int>(k) != listIndex) {
            for (std::size_t j = 0; j < count; ++j) in.read(pr.type, "a list entry");
            continue;
        }
        poly.clear();
        for (std::size_t j = 0; j < count; ++j) {
            const double idx = in.read(pr.type, "a vertex index");
            // Written so that NaN fails too; the message prints the value as read
            // (a float index such as 4e25 has no integer to convert to).
            if (!(idx >= 0 && idx < double(nv)) || idx != std::floor(idx)) {
                std::ostringstream v;
                v << idx;
                in.failHere("face " + std::to_string(i) + ": vertex index " + v.str() + " out of range (" +
                            std::to_string(nv) + " vertices)");
            }
            poly.push_back(static_cast<std::uint32_t>(idx));
        }
        if (poly.size() < 3)  // an error, as in OBJ: a silent skip would draw nothing, exit 0
            in.failHere("face " + std::to_string(i) + ": a face needs at least 3 vertices, found " +
                        std::to_string(poly.size()));
        // Fan triangulation: exact for convex polygons, which is what PLY writers emit.
        for (std::size_t j = 1; j + 1 < poly.size(); ++j) emit(poly[0], poly[j], poly[j + 1]);
        triangles += poly.size() - 2;
        if (triangles > maxTriangles)
            in.failHere("more than " + std::to_string(maxTriangles) + " triangles (ImportOptions::maxTriangles)");
    }
}

/// Skips one entry of an element prism does not read (edge, material, a second vertex
/// element...), value by value.
template <class Source>
void skipEntry(BodyReader<Source>& in, const Element& e) {
    for (const Property& pr : e.props) {
        if (!pr.isList) {
            in.read(pr.type, pr.name.c_str());
            continue;
        }
        const double c = in.read(pr.countType, "a list count");
        if (c < 0 || c > double(in.remaining()))
            in.failHere("element '" + e.name + "': list '" + pr.name + "' has an impossible length");
        for (std::uint64_t j = 0; j < std::uint64_t(c); ++j) in.read(pr.type, "a list entry");
    }
}

// ---- ranges of a binary file (import_ply_range.cpp) -------------------------------------------

/// The triangle count of a binary PLY whose layout loadRange reads (one fixed-stride vertex
/// element with x, y, z, then one face element with a vertex list), from its header and a scan
/// of the face section's list counts (no vertex data, no indices); nullopt for an ASCII file or
/// another layout, which loadPly reads whole. A body that breaks off (a count under 3 or past
/// the end) ends the count there: loadRange then fails at that place as loadPly does. Throws
/// prism::Error for a file that cannot be opened or a bad header (loadPly's messages).
std::optional<std::size_t> rangeTriangles(const std::string& path, const ImportOptions& options);

/// Triangles [begin, end) of a file rangeTriangles accepts: triangleRange(loadPly(path), begin,
/// end) byte for byte, its vertices and their attributes, the fan triangulation of polygons,
/// the vertex normals loadPly computes (welded by position) for files without them. Checks the
/// whole file as loadPly does, with its messages. Throws prism::Error.
MeshFileRange loadRange(const std::string& path, std::size_t begin, std::size_t end, const ImportOptions& options);

}  // namespace prism::ply
