// src/scene/import_ply.cpp -- PLY (Stanford polygon format), ASCII and binary, both endians.
//
// The header declares elements ("element vertex 8") each with scalar properties ("property float
// x") or list properties ("property list uchar int vertex_indices"); the body stores the
// elements in header order. We read "vertex" and "face" and skip everything else, property by
// property, so an unknown element or property never desynchronises the reader.
#include <bit>
#include <charconv>
#include <cmath>
#include <sstream>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include "scene/import_common.h"
#include "util/huge_pages.h"

namespace prism {
namespace {

using namespace import_detail;

enum class Type { Int8, Uint8, Int16, Uint16, Int32, Uint32, Float32, Float64 };

std::optional<Type> parseType(std::string_view s) {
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

std::size_t typeSize(Type t) {
    switch (t) {
        case Type::Int8: case Type::Uint8: return 1;
        case Type::Int16: case Type::Uint16: return 2;
        case Type::Int32: case Type::Uint32: case Type::Float32: return 4;
        case Type::Float64: return 8;
    }
    return 1;
}

bool isInteger(Type t) { return t != Type::Float32 && t != Type::Float64; }

/// The value that an unsigned integer colour channel of this type maps to 1.0.
double colorScale(Type t) {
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

/// Reads values of the body, ASCII or binary, and knows where it is for error messages.
class BodyReader {
public:
    BodyReader(const std::string& path, std::string_view data, std::size_t start, std::size_t line, Format f)
        : path_(path), data_(data), pos_(start), valueStart_(start), line_(line), format_(f) {}

    /// Reads one value of type t; `what` says what it is for the error message.
    double read(Type t, const char* what) {
        return format_ == Format::Ascii ? readAscii(t, what) : readBinary(t, what);
    }

    /// Fails at the start of the value read last (or at the current position before any).
    [[noreturn]] void failHere(const std::string& what) const {
        if (format_ == Format::Ascii) failAtLine(path_, line_, what);
        failAtByte(path_, valueStart_, what);
    }
    std::size_t remaining() const { return data_.size() - pos_; }
    /// Where the next value starts, and a jump there (the fast paths below read in between).
    std::size_t offset() const { return pos_; }
    void seek(std::size_t pos) { pos_ = valueStart_ = pos; }

private:
    double readAscii(Type t, const char* what) {
        // Skip whitespace, counting lines.
        while (pos_ < data_.size()) {
            const char c = data_[pos_];
            if (c == '\n') ++line_;
            else if (c != ' ' && c != '\t' && c != '\r') break;
            ++pos_;
        }
        if (pos_ >= data_.size()) failHere(std::string("unexpected end of file: expected ") + what);
        std::size_t end = pos_;
        while (end < data_.size() && data_[end] != ' ' && data_[end] != '\t' && data_[end] != '\r' &&
               data_[end] != '\n')
            ++end;
        const std::string_view tok = data_.substr(pos_, end - pos_);
        double v = 0;
        const char* first = tok.data();
        if (!tok.empty() && tok[0] == '+') ++first;
        const auto [ptr, ec] = import_detail::parseDouble(first, tok.data() + tok.size(), v);
        if (ec != std::errc() || ptr != tok.data() + tok.size())
            failHere(std::string("expected a number for ") + what + ", found " + quote(tok));
        if (isInteger(t) && (!std::isfinite(v) || v != std::floor(v)))
            failHere(std::string("expected an integer for ") + what + ", found " + quote(tok));
        pos_ = end;
        return v;
    }

    double readBinary(Type t, const char* what) {
        const std::size_t n = typeSize(t);
        valueStart_ = pos_;
        if (remaining() < n)
            failHere(std::string("truncated data: the file ends inside ") + what + " (" +
                     std::to_string(n) + "-byte value, " + std::to_string(remaining()) + " bytes left)");
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, n);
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
    std::string_view data_;
    std::size_t pos_;
    std::size_t valueStart_;
    std::size_t line_;
    Format format_;
};

/// Which vertex attribute a property feeds, if any.
enum class Slot { None, X, Y, Z, NX, NY, NZ, U, V, R, G, B };

Slot slotOf(std::string_view n) {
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

float floatAt(const char* p) {
    float f;
    std::memcpy(&f, p, 4);
    return static_cast<float>(static_cast<double>(f));  // as the general reader: through double
}

/// Reads vertices [0, n) of the fast layout from `data` at `start` while they are valid;
/// returns how many it read.
std::size_t readVerticesFast(const VertexLayout& l, const char* data, std::size_t n, Mesh& mesh, bool normals,
                             bool uvs, bool colors) {
    float lut[256];  // uchar colours: c / 255 in double, as colorScale does
    for (int c = 0; c < 256; ++c) lut[c] = float(double(c) / colorScale(Type::Uint8));
    const int* at = l.at;
    for (std::size_t i = 0; i < n; ++i) {
        const char* v = data + i * l.stride;
        const Vec3 p{floatAt(v + at[int(Slot::X)]), floatAt(v + at[int(Slot::Y)]), floatAt(v + at[int(Slot::Z)])};
        if (!isFinite(p)) return i;
        mesh.positions[i] = p;
        if (normals) mesh.normals[i] = {floatAt(v + at[int(Slot::NX)]), floatAt(v + at[int(Slot::NY)]), floatAt(v + at[int(Slot::NZ)])};
        if (uvs) mesh.uvs[i] = {floatAt(v + at[int(Slot::U)]), floatAt(v + at[int(Slot::V)])};
        if (colors) {
            float c[3];
            for (int k = 0; k < 3; ++k) {
                const char* q = v + at[int(Slot::R) + k];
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
            mesh.colors[i] = {c[0], c[1], c[2]};
        }
    }
    return n;
}

/// Whether a face element is only its index list, little endian, with int or uint indices.
bool fastFaces(const Element& e, Format format) {
    return format == Format::BinaryLE && std::endian::native == std::endian::little && e.props.size() == 1 &&
           e.props[0].isList && (e.props[0].type == Type::Int32 || e.props[0].type == Type::Uint32) &&
           (e.props[0].countType == Type::Uint8 || e.props[0].countType == Type::Int8);
}

/// Reads faces from `data[pos..]` while they are valid (a count of 3 or more, in the file,
/// every index in range), fanned into triangles; returns how many, and moves pos past them.
std::uint64_t readFacesFast(const std::string_view data, std::size_t& pos, std::uint64_t count, std::size_t nv,
                            std::size_t maxTriangles, std::vector<std::uint32_t>& indices) {
    const char* base = data.data();
    const std::size_t size = data.size();
    for (std::uint64_t f = 0; f < count; ++f) {
        if (pos >= size) return f;
        const unsigned char c = static_cast<unsigned char>(base[pos]);
        if (c < 3 || c > 127 || size - pos - 1 < std::size_t(c) * 4) return f;
        std::uint32_t idx[127];
        std::memcpy(idx, base + pos + 1, std::size_t(c) * 4);
        bool ok = true;
        for (unsigned k = 0; k < c; ++k) ok &= idx[k] < nv;  // an int index < 0 is >= nv as uint32
        if (!ok || (indices.size() / 3 + c - 2) > maxTriangles) return f;
        for (unsigned k = 1; k + 1 < c; ++k) {
            indices.push_back(idx[0]);
            indices.push_back(idx[k]);
            indices.push_back(idx[k + 1]);
        }
        pos += 1 + std::size_t(c) * 4;
    }
    return count;
}

}  // namespace

Mesh loadPly(const std::string& path, const ImportOptions& options) { return import_detail::loadPlyWith(path, options, true); }

Mesh import_detail::loadPlyWith(const std::string& path, const ImportOptions& options, bool fastPaths,
                                std::size_t* fastValues) {
    const std::string data = readWholeFile(path, options);
    const std::string_view all(data);

    // ---- header -------------------------------------------------------------------------------
    if (all.substr(0, 3) != "ply" || all.size() < 4 || (all[3] != '\n' && all[3] != '\r'))
        failAtLine(path, 1, "not a PLY file: it must start with the line 'ply'");
    Format format = Format::Ascii;
    bool haveFormat = false;
    std::vector<Element> elements;
    std::size_t pos = 0, line = 0;
    bool ended = false;
    while (!ended) {
        if (pos >= all.size()) failAtLine(path, line, "unexpected end of file inside the header (no 'end_header')");
        const std::size_t nl = all.find('\n', pos);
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
            if (w[1] == "ascii") format = Format::Ascii;
            else if (w[1] == "binary_little_endian") format = Format::BinaryLE;
            else if (w[1] == "binary_big_endian") format = Format::BinaryBE;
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
            elements.push_back(std::move(e));
        } else if (w[0] == "property") {
            if (elements.empty()) failAtLine(path, line, "'property' before any 'element'");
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
            elements.back().props.push_back(std::move(p));
        } else {
            // Not in the format, but some writers put free text here (Blender 2.4: "Created by").
            warn(options, path, "line " + std::to_string(line) + ": unknown header line skipped: " + quote(text));
        }
    }
    if (!haveFormat) failAtLine(path, line, "the header has no 'format' line");

    // ---- counts against the file size, before any allocation ------------------------------------
    // Every value takes at least one byte (ASCII: a digit; binary: its size), so an element
    // count times its minimum size cannot exceed what is left of the file.
    {
        const std::size_t bodyBytes = all.size() - pos;
        std::uint64_t need = 0;
        for (const Element& e : elements) {
            std::uint64_t minSize = 0;
            for (const Property& p : e.props)
                minSize += format == Format::Ascii ? 1 : (p.isList ? typeSize(p.countType) : typeSize(p.type));
            if (e.count > 0 && minSize > 0 && e.count > (bodyBytes + 1) / minSize)
                failAtLine(path, e.headerLine,
                           "element '" + e.name + "' declares " + std::to_string(e.count) + " entries of at least " +
                               std::to_string(minSize) + " bytes, but only " + std::to_string(bodyBytes) +
                               " bytes of data follow the header (truncated file or absurd count)");
            if (e.count > 0 && minSize == 0 && e.count > bodyBytes + 1)
                failAtLine(path, e.headerLine, "element '" + e.name + "' has no properties and an absurd count");
            need += e.count * minSize;
        }
        if (format != Format::Ascii && need > bodyBytes)
            failAtByte(path, all.size(), "truncated data: the header's elements need at least " + std::to_string(need) +
                                             " bytes, the file has " + std::to_string(bodyBytes) + " after the header");
    }

    // ---- body -----------------------------------------------------------------------------------
    Mesh mesh;
    BodyReader in(path, all, pos, line + 1, format);
    bool haveVertices = false;
    std::size_t faceLine = 0;
    for (const Element& e : elements) {
        if (e.name == "vertex" && !haveVertices) {
            haveVertices = true;
            std::vector<Slot> slots;
            bool has[12] = {};
            for (const Property& p : e.props) {
                slots.push_back(p.isList ? Slot::None : slotOf(p.name));
                has[static_cast<int>(slots.back())] = true;
            }
            if (!has[int(Slot::X)] || !has[int(Slot::Y)] || !has[int(Slot::Z)])
                failAtLine(path, e.headerLine, "element 'vertex' lacks one of the properties x, y, z");
            const bool normals = has[int(Slot::NX)] && has[int(Slot::NY)] && has[int(Slot::NZ)];
            const bool uvs = has[int(Slot::U)] && has[int(Slot::V)];
            const bool colors = has[int(Slot::R)] && has[int(Slot::G)] && has[int(Slot::B)];
            if (e.count > std::numeric_limits<std::uint32_t>::max())
                failAtLine(path, e.headerLine, "too many vertices for 32-bit indices");
            const std::size_t n = static_cast<std::size_t>(e.count);
            // (Large arrays on huge pages: reserved and advised before they are first written.)
            reserveAdvised(mesh.positions, n);
            mesh.positions.resize(n);
            if (normals) reserveAdvised(mesh.normals, n), mesh.normals.resize(n);
            if (uvs) reserveAdvised(mesh.uvs, n), mesh.uvs.resize(n);
            if (colors) reserveAdvised(mesh.colors, n), mesh.colors.resize(n);
            std::size_t i = 0;
            if (const auto layout = fastPaths ? vertexLayout(e, format) : std::nullopt;
                layout && in.remaining() / layout->stride >= n) {
                i = readVerticesFast(*layout, all.data() + in.offset(), n, mesh, normals, uvs, colors);
                in.seek(in.offset() + i * layout->stride);
                if (fastValues) *fastValues += i;
            }
            for (; i < n; ++i) {
                Vec3 p, nrm, col;
                Vec2 uv;
                for (std::size_t k = 0; k < e.props.size(); ++k) {
                    const Property& pr = e.props[k];
                    if (pr.isList) {
                        const double c = in.read(pr.countType, "a list count");
                        if (c < 0 || c > double(in.remaining()))
                            in.failHere("list '" + pr.name + "' has an impossible length " + std::to_string(c));
                        for (std::uint64_t j = 0; j < std::uint64_t(c); ++j) in.read(pr.type, "a list entry");
                        continue;
                    }
                    const double v = in.read(pr.type, pr.name.c_str());
                    const float f = static_cast<float>(v);
                    switch (slots[k]) {
                        case Slot::X: p.x = f; break;
                        case Slot::Y: p.y = f; break;
                        case Slot::Z: p.z = f; break;
                        case Slot::NX: nrm.x = f; break;
                        case Slot::NY: nrm.y = f; break;
                        case Slot::NZ: nrm.z = f; break;
                        case Slot::U: uv.x = f; break;
                        case Slot::V: uv.y = f; break;
                        case Slot::R: col.x = float(v / colorScale(pr.type)); break;
                        case Slot::G: col.y = float(v / colorScale(pr.type)); break;
                        case Slot::B: col.z = float(v / colorScale(pr.type)); break;
                        case Slot::None: break;
                    }
                }
                if (!isFinite(p))
                    in.failHere("vertex " + std::to_string(i) + " has a NaN or infinite coordinate");
                mesh.positions[i] = p;
                if (normals) mesh.normals[i] = nrm;
                if (uvs) mesh.uvs[i] = uv;
                if (colors) mesh.colors[i] = col;
            }
        } else if (e.name == "face") {
            if (!haveVertices) failAtLine(path, e.headerLine, "element 'face' comes before element 'vertex'");
            faceLine = e.headerLine;
            int listIndex = -1;
            for (std::size_t k = 0; k < e.props.size(); ++k)
                if (e.props[k].isList && (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
                    listIndex = static_cast<int>(k);
            if (listIndex < 0)
                failAtLine(path, e.headerLine, "element 'face' has no list property 'vertex_indices' or 'vertex_index'");
            if (!isInteger(e.props[listIndex].type))
                failAtLine(path, e.headerLine, "face indices must have an integer type");
            const std::size_t nv = mesh.positions.size();
            reserveAdvised(mesh.indices, static_cast<std::size_t>(e.count) * 3);
            std::vector<std::uint32_t> poly;
            std::uint64_t i = 0;
            if (fastPaths && fastFaces(e, format) && (e.props[0].type == Type::Uint32 || nv <= 0x7fffffffu)) {
                std::size_t at = in.offset();
                i = readFacesFast(all, at, e.count, nv, options.maxTriangles, mesh.indices);
                in.seek(at);
                if (fastValues) *fastValues += i;
            }
            for (; i < e.count; ++i) {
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
                            in.failHere("face " + std::to_string(i) + ": vertex index " + v.str() +
                                        " out of range (" + std::to_string(nv) + " vertices)");
                        }
                        poly.push_back(static_cast<std::uint32_t>(idx));
                    }
                    if (poly.size() < 3)  // an error, as in OBJ: a silent skip would draw nothing, exit 0
                        in.failHere("face " + std::to_string(i) + ": a face needs at least 3 vertices, found " +
                                    std::to_string(poly.size()));
                    // Fan triangulation: exact for convex polygons, which is what PLY writers emit.
                    for (std::size_t j = 1; j + 1 < poly.size(); ++j) {
                        mesh.indices.push_back(poly[0]);
                        mesh.indices.push_back(poly[j]);
                        mesh.indices.push_back(poly[j + 1]);
                    }
                    if (mesh.indices.size() / 3 > options.maxTriangles)
                        in.failHere("more than " + std::to_string(options.maxTriangles) +
                                    " triangles (ImportOptions::maxTriangles)");
                }
            }
        } else {
            // Unknown element (edge, material, a second vertex element...): skip it value by value.
            for (std::uint64_t i = 0; i < e.count; ++i)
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
    }
    if (!haveVertices) fail(path, "the file has no element 'vertex'");
    if (faceLine == 0) warn(options, path, "no faces: a point cloud of " + std::to_string(mesh.positions.size()) + " vertices");
    finishMesh(mesh, path, options);
    return mesh;
}

}  // namespace prism
