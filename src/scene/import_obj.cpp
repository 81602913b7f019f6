// src/scene/import_obj.cpp -- Wavefront OBJ with its MTL: one pass over the bytes.
//
// Each line is checked as it is read (encoding, numbers, index ranges; the message names the
// line), its numbers are parsed once (std::from_chars: correctly rounded, as strtof), and each
// face is triangulated and its corners welded into the mesh's vertices at once: a corner is
// the triple (position, texture coordinate, normal) and becomes one mesh vertex the first time
// it appears. The result is what the reader gave when it went through tinyobjloader (the same
// quad split and ear clipping, the same vertex order, materials and warnings):
// tests/scene/import_obj_reference_test.cpp compares the two on every OBJ of the test corpus.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <vector>

#include "prism/util/input_file.h"
#include "scene/import_common.h"
#include "util/huge_pages.h"

namespace prism {
namespace {

using namespace import_detail;

bool isBlank(char c) { return c == ' ' || c == '\t'; }
/// What ends a line: a line break, or the NUL after the last byte (a NUL inside is an error).
bool isLineEnd(char c) { return c == '\n' || c == '\r' || c == '\0'; }
/// What ends a word of a line.
bool isWordEnd(char c) { return isBlank(c) || isLineEnd(c); }

const char* skipBlanks(const char* p) {
    while (isBlank(*p)) ++p;
    return p;
}
const char* wordEnd(const char* p) {
    while (!isWordEnd(*p)) ++p;
    return p;
}
const char* lineEnd(const char* p) {
    while (!isLineEnd(*p)) ++p;
    return p;
}

// ---- MTL ----------------------------------------------------------------------------------

/// A number as tinyobjloader's MTL reader takes it: the longest prefix of the word of the form
/// [sign] (digits [. digits] | . digits) [e [sign] digits] (a bad exponent fails the whole
/// word); `fallback` if the word does not start with one. The value is correctly rounded.
float mtlNumber(const char*& p, float fallback) {
    p = skipBlanks(p);
    const char* end = wordEnd(p);
    const char* s = p;
    p = end;
    const char* q = s;
    bool negative = false;
    if (q < end && (*q == '+' || *q == '-')) negative = *q++ == '-';
    const char* digits = q;
    while (q < end && *q >= '0' && *q <= '9') ++q;
    bool anyDigit = q > digits;
    if (!anyDigit && !(q < end && *q == '.')) return fallback;
    if (q < end && *q == '.') {
        const char* f = ++q;
        while (q < end && *q >= '0' && *q <= '9') ++q;
        anyDigit = anyDigit || q > f;
    }
    const char* mantissaEnd = q;
    if (q < end && (*q == 'e' || *q == 'E')) {
        ++q;
        if (q < end && (*q == '+' || *q == '-')) ++q;
        const char* e = q;
        while (q < end && *q >= '0' && *q <= '9') ++q;
        if (q == e || q - e > 9) return fallback;
    } else {
        q = mantissaEnd;
    }
    if (!anyDigit) return negative ? -0.0f : 0.0f;
    const char* first = (*s == '+') ? s + 1 : s;
    float v = 0;
    const auto [ptr, ec] = parseFloat(first, q, v);
    if (ec == std::errc::result_out_of_range) {
        double d = 0;
        parseDouble(first, q, d);
        return static_cast<float>(d);
    }
    return ec == std::errc() ? v : fallback;
}

/// The MTL fields prism uses (the rest of the file is read over).
struct MtlMaterial {
    std::string name;
    float ambient[3] = {0, 0, 0}, diffuse[3] = {0, 0, 0}, specular[3] = {0, 0, 0}, emission[3] = {0, 0, 0};
    float shininess = 1;
    float dissolve = 1;  ///< `d`, or 1 - `Tr` (`d` wins when both are given)
    std::string diffuseTexture;
};

bool startsWord(const char* p, const char* keyword) {
    const std::size_t n = std::strlen(keyword);
    return std::strncmp(p, keyword, n) == 0 && isBlank(p[n]);
}

/// The file name after map_Kd's options (-o u v w, -s u v w, -clamp on, ...): the rest of the line.
bool textureName(const char* p, std::string& name) {
    struct Option { const char* name; int args; };
    static constexpr Option kOptions[] = {{"-blendu", 1}, {"-blendv", 1}, {"-clamp", 1}, {"-boost", 1}, {"-bm", 1},
                                          {"-o", 3},      {"-s", 3},      {"-t", 3},     {"-type", 1},  {"-texres", 1},
                                          {"-imfchan", 1}, {"-mm", 2},     {"-colorspace", 1}};
    while (!isLineEnd(*p)) {
        p = skipBlanks(p);
        const Option* option = nullptr;
        for (const Option& o : kOptions)
            if (startsWord(p, o.name)) option = &o;
        if (!option) {
            name = std::string(p, lineEnd(p));
            return true;
        }
        p += std::strlen(option->name);
        for (int k = 0; k < option->args; ++k) p = wordEnd(skipBlanks(p));
    }
    return false;
}

/// Reads an MTL's materials into `materials` and `byName` (a name defined twice keeps its
/// first material), as tinyobjloader's LoadMtl did; its warnings go to `warnings`.
void parseMtl(const std::string& text, std::vector<MtlMaterial>& materials, std::map<std::string, int>& byName,
              std::vector<std::string>& warnings) {
    MtlMaterial m;
    bool hasD = false, hasTr = false, hasKd = false;
    auto flush = [&] {
        byName.emplace(m.name, int(materials.size()));
        materials.push_back(std::move(m));
        m = MtlMaterial{};
    };
    const char* p = text.c_str();
    const char* end = p + text.size();
    for (std::size_t lineNo = 1; p < end; ++lineNo) {
        const char* le = lineEnd(p);
        std::string line(p, le);  // trailing blanks trimmed, as LoadMtl did
        line.erase(line.find_last_not_of(" \t") + 1);
        p = le;
        if (p < end && *p == '\r') ++p;
        if (p < end && *p == '\n') ++p;
        const char* t = skipBlanks(line.c_str());
        auto three = [&](float out[3]) {
            t += 2;
            for (int k = 0; k < 3; ++k) out[k] = mtlNumber(t, 0.0f);
        };
        if (*t == '\0' || *t == '#') continue;
        if (startsWord(t, "newmtl")) {
            if (!m.name.empty()) flush();
            m = MtlMaterial{};
            hasD = hasTr = false;
            m.name = t + 7;
        } else if (t[0] == 'K' && t[1] == 'a' && isBlank(t[2])) {
            three(m.ambient);
        } else if (t[0] == 'K' && t[1] == 'd' && isBlank(t[2])) {
            three(m.diffuse);
            hasKd = true;  // (not reset by newmtl, as in LoadMtl)
        } else if (t[0] == 'K' && t[1] == 's' && isBlank(t[2])) {
            three(m.specular);
        } else if (t[0] == 'K' && t[1] == 'e' && isBlank(t[2])) {
            three(m.emission);
        } else if (t[0] == 'N' && t[1] == 's' && isBlank(t[2])) {
            t += 2;
            m.shininess = mtlNumber(t, 0.0f);
        } else if ((t[0] == 'd' && isBlank(t[1])) || (t[0] == 'T' && t[1] == 'r' && isBlank(t[2]))) {
            const bool isD = t[0] == 'd';
            if (isD ? hasTr : hasD)
                warnings.push_back("Both `d` and `Tr` parameters defined for \"" + m.name +
                                   "\". Use the value of `d` for dissolve (line " + std::to_string(lineNo) +
                                   " in .mtl.)");
            (isD ? hasD : hasTr) = true;
            t += isD ? 1 : 2;
            const float v = mtlNumber(t, isD ? 1.0f : 0.0f);
            if (isD) m.dissolve = v;
            else if (!hasD) m.dissolve = 1.0f - v;
        } else if (startsWord(t, "map_Kd")) {
            textureName(t + 7, m.diffuseTexture);
            if (!hasKd) m.diffuse[0] = m.diffuse[1] = m.diffuse[2] = 0.6f;
        }
    }
    flush();
}

bool hasNewmtl(const std::string& text) {
    for (std::size_t at = text.find("newmtl"); at != std::string::npos; at = text.find("newmtl", at + 1)) {
        std::size_t k = at;
        while (k > 0 && (text[k - 1] == ' ' || text[k - 1] == '\t')) --k;
        if (k == 0 || text[k - 1] == '\n' || text[k - 1] == '\r') return true;
    }
    return false;
}

/// The materials of every mtllib line: each file read like every other input (readInputFile:
/// no FIFO, no device, a size limit), resolved inside the OBJ's folder; a missing file, a
/// folder or a file that is not an MTL is a warning with its reason.
class MaterialLibrary {
public:
    MaterialLibrary(const std::string& objPath, const ImportOptions& options) : objPath_(objPath), options_(options) {}

    /// An "mtllib" line's file names (space separated, '\' escapes the next character): the
    /// first that loads is used.
    void load(const char* list, std::size_t line) {
        std::vector<std::string> names;
        std::string token;
        bool escaping = false;
        for (const char* c = list; !isLineEnd(*c); ++c) {
            if (escaping) {
                escaping = false;
            } else if (*c == '\\') {
                escaping = true;
                continue;
            } else if (*c == ' ') {
                if (!token.empty()) names.push_back(token);
                token.clear();
                continue;
            }
            token += *c;
        }
        names.push_back(token);
        bool found = false;
        for (const std::string& name : names) {
            if (loaded_.count(name)) {
                found = true;
                continue;
            }
            if (loadFile(name)) {
                found = true;
                loaded_.insert(name);
                break;
            }
        }
        if (!found) warn(options_, objPath_, "line " + std::to_string(line) + ": failed to load the material file(s); the default material is used");
    }

    /// The material of a usemtl name, -1 if there is none.
    int find(const std::string& name) const {
        const auto it = byName_.find(name);
        return it == byName_.end() ? -1 : it->second;
    }
    const std::vector<MtlMaterial>& materials() const { return materials_; }

private:
    bool loadFile(const std::string& reference) {
        std::string name = reference;
        std::replace(name.begin(), name.end(), '\\', '/');
        const std::string file = resolveReference(objPath_, name, options_.allowOutsidePaths, "mtllib " + quote(reference));
        auto skip = [&](const std::string& what) {
            warn(options_, objPath_, "mtllib " + quote(reference) + ": " + what + "; its materials are left out");
            return false;
        };
        const std::string kind = fileKind(file);
        if (kind == "missing") return skip(file + " not found");
        if (kind == "a folder") return skip(file + " is a folder, not an MTL file");
        if (options_.readFiles) options_.readFiles->push_back(file);
        const std::string text = readInputFile(file, options_.maxFileBytes, "ImportOptions::maxFileBytes");
        if (text.find('\0') != std::string::npos) return skip(file + " is not an MTL file (binary data)");
        if (!hasNewmtl(text)) return skip(file + " is not an MTL file (no newmtl line)");
        std::vector<std::string> warnings;
        parseMtl(text, materials_, byName_, warnings);
        for (const std::string& w : warnings) warn(options_, objPath_, w);
        return true;
    }

    const std::string& objPath_;
    const ImportOptions& options_;
    std::vector<MtlMaterial> materials_;
    std::map<std::string, int> byName_;
    std::set<std::string> loaded_;
};

// ---- triangulation --------------------------------------------------------------------------

/// One face corner: 0-based indices, -1 where the corner has no texture coordinate or normal.
struct Corner {
    int v, t, n;
};

/// Point in triangle by crossing count (W. R. Franklin's pnpoly), as tinyobjloader tests ears.
bool insideTriangle(const float* x, const float* y, float px, float py) {
    bool c = false;
    for (int i = 0, j = 2; i < 3; j = i++)
        if (((y[i] > py) != (y[j] > py)) && (px < (x[j] - x[i]) * (py - y[i]) / (y[j] - y[i]) + x[i])) c = !c;
    return c;
}

/// Splits a polygon into triangles exactly as tinyobjloader (2.0.0rc10) did, so that meshes do
/// not change: a quad along its shorter diagonal, a larger polygon by ear clipping in the plane
/// of the two axes its first corner does not face. `emit` gets each triangle's three corners.
template <class Emit>
void triangulate(const std::vector<Corner>& face, const std::vector<float>& pos, Emit&& emit) {
    const std::size_t n = face.size();
    if (n == 3) {
        emit(face[0], face[1], face[2]);
        return;
    }
    auto at = [&](int v, int axis) { return pos[3 * std::size_t(v) + std::size_t(axis)]; };
    if (n == 4) {
        float d02[3], d13[3];
        for (int a = 0; a < 3; ++a) {
            d02[a] = at(face[2].v, a) - at(face[0].v, a);
            d13[a] = at(face[3].v, a) - at(face[1].v, a);
        }
        const float sq02 = d02[0] * d02[0] + d02[1] * d02[1] + d02[2] * d02[2];
        const float sq13 = d13[0] * d13[0] + d13[1] * d13[1] + d13[2] * d13[2];
        if (sq02 < sq13) {
            emit(face[0], face[1], face[2]);
            emit(face[0], face[2], face[3]);
        } else {
            emit(face[0], face[1], face[3]);
            emit(face[1], face[2], face[3]);
        }
        return;
    }
    // The two axes to work in: those of the first corner's largest cross-product component.
    int axes[2] = {1, 2};
    for (std::size_t k = 0; k < n; ++k) {
        const int i0 = face[k].v, i1 = face[(k + 1) % n].v, i2 = face[(k + 2) % n].v;
        const float e0x = at(i1, 0) - at(i0, 0), e0y = at(i1, 1) - at(i0, 1), e0z = at(i1, 2) - at(i0, 2);
        const float e1x = at(i2, 0) - at(i1, 0), e1y = at(i2, 1) - at(i1, 1), e1z = at(i2, 2) - at(i1, 2);
        const float cx = std::fabs(e0y * e1z - e0z * e1y);
        const float cy = std::fabs(e0z * e1x - e0x * e1z);
        const float cz = std::fabs(e0x * e1y - e0y * e1x);
        const float eps = std::numeric_limits<float>::epsilon();
        if (cx > eps || cy > eps || cz > eps) {
            if (!(cx > cy && cx > cz)) {
                axes[0] = 0;
                if (cz > cx && cz > cy) axes[1] = 1;
            }
            break;
        }
    }
    std::vector<Corner> rest = face;
    std::size_t guess = 0, iterations = n, previous = n;
    while (rest.size() > 3 && iterations > 0) {
        const std::size_t m = rest.size();
        if (guess >= m) guess -= m;
        if (previous != m) {
            previous = m;
            iterations = m;
        } else {
            --iterations;
        }
        Corner c[3];
        float vx[3], vy[3];
        for (std::size_t k = 0; k < 3; ++k) {
            c[k] = rest[(guess + k) % m];
            vx[k] = at(c[k].v, axes[0]);
            vy[k] = at(c[k].v, axes[1]);
        }
        const float e0x = vx[1] - vx[0], e0y = vy[1] - vy[0], e1x = vx[2] - vx[1], e1y = vy[2] - vy[1];
        const float cross = e0x * e1y - e0y * e1x;
        const float area = (vx[0] * vy[1] - vy[0] * vx[1]) * 0.5f;
        if (cross * area < 0.0f) {  // an inner angle: not an ear
            ++guess;
            continue;
        }
        bool overlap = false;  // another corner inside the candidate ear
        for (std::size_t other = 3; other < m && !overlap; ++other) {
            const int ov = rest[(guess + other) % m].v;
            overlap = insideTriangle(vx, vy, at(ov, axes[0]), at(ov, axes[1]));
        }
        if (overlap) {
            ++guess;
            continue;
        }
        emit(c[0], c[1], c[2]);
        rest.erase(rest.begin() + std::ptrdiff_t((guess + 1) % m));
    }
    if (rest.size() == 3) emit(rest[0], rest[1], rest[2]);
}

// ---- the OBJ --------------------------------------------------------------------------------

/// Reads one OBJ file into a Mesh. Positions, texture coordinates and normals are kept as
/// parsed; each distinct corner is a vertex, numbered in order of first appearance (a list of
/// the corners of each position, so no hashing).
class ObjReader {
public:
    ObjReader(const std::string& path, const ImportOptions& options, const std::string& data)
        : path_(path), options_(options), data_(data), materials_(path, options) {
        reserveArrays();
    }

    Mesh read();

private:
    [[noreturn]] void failHere(const std::string& what) const { failAtLine(path_, line_, what); }

    void reserveArrays();
    void vertexLine(const char*& p);
    void attributeLine(const char*& p, bool normal);
    void faceLine(const char*& p);
    void otherLine(const char* p);
    /// What a number is, for its checks: a vertex's x y z (finite, |x| <= 3.4e38), its colour
    /// (finite) or another value (finite).
    enum class Value { Position, Colour, Other };
    float number(const char*& p, Value kind);
    Mesh finish();
    int index(const char* first, const char* last, std::size_t count, const char* what, const char* plural) const;
    std::uint32_t weld(const Corner& c);
    void addTriangle(const Corner& a, const Corner& b, const Corner& c);

    const std::string& path_;
    const ImportOptions& options_;
    const std::string& data_;
    std::size_t line_ = 0;

    std::vector<float> positions_, colors_, texcoords_, normals_;
    bool allColors_ = true;

    // Welding: the mesh vertex of each distinct corner; firstOf_[v] is the first vertex made
    // from position v, nextOf_[i] the next vertex with the same position (-1 ends the list).
    std::vector<Corner> vertices_;
    std::vector<std::int32_t> firstOf_, nextOf_;
    std::vector<std::uint32_t> indices_;
    std::vector<std::int32_t> materialIds_;  // per triangle, -1 = no material; all -1 until anyMaterial_
    bool anyMaterial_ = false;
    std::vector<Corner> face_;

    MaterialLibrary materials_;
    int material_ = -1;
};

void ObjReader::reserveArrays() {
    // The arrays at their final sizes from a count of the lines by kind (one memchr pass), so
    // that none grows by copying, and large ones on huge pages. (Lines ended by a lone CR are
    // counted as one: their arrays then grow as usual.)
    std::size_t v = 0, vt = 0, vn = 0, f = 0;
    const char* p = data_.c_str();
    const char* const end = p + data_.size();
    while (p < end) {
        p = skipBlanks(p);
        if (p[0] == 'v') {
            if (isBlank(p[1])) ++v;
            else if (p[1] == 't' && isBlank(p[2])) ++vt;
            else if (p[1] == 'n' && isBlank(p[2])) ++vn;
        } else if (p[0] == 'f' && isBlank(p[1])) {
            ++f;
        }
        const void* nl = std::memchr(p, '\n', std::size_t(end - p));
        p = nl ? static_cast<const char*>(nl) + 1 : end;
    }
    reserveAdvised(positions_, 3 * v);
    reserveAdvised(firstOf_, v);
    reserveAdvised(texcoords_, 2 * vt);
    reserveAdvised(normals_, 3 * vn);
    reserveAdvised(indices_, 3 * f);  // triangles: one per face, more for polygons
    const std::size_t corners = std::max({v, vt, vn});  // distinct corners: as many, typically
    reserveAdvised(vertices_, corners);
    reserveAdvised(nextOf_, corners);
}

float ObjReader::number(const char*& p, Value kind) {
    const char* s = p;
    const char* first = *s == '+' ? s + 1 : s;
    float v = 0;
    const auto [ptr, ec] = parseFloat(first, wordEnd(first), v);
    const bool whole = isWordEnd(*ptr);
    if (ec == std::errc() && whole && std::isfinite(v) && (kind != Value::Position || std::fabs(v) < 3.4e38f)) {
        p = ptr;
        return v;
    }
    // Out of float's range, NaN, infinite or near the position limit: decided in double, as
    // the rules are written (|x| <= 3.4e38 for positions, finite for the rest).
    const char* end = wordEnd(s);
    const std::string_view text(s, std::size_t(end - s));
    double d = 0;
    const auto r = parseDouble(first, end, d);
    if ((ec != std::errc() && ec != std::errc::result_out_of_range) || !whole || r.ec != std::errc() || r.ptr != end)
        failHere("expected a number, found " + quote(text));
    if (!std::isfinite(d) || (kind == Value::Position && std::fabs(d) > 3.4e38))
        failHere((kind == Value::Other ? "value " : "vertex coordinate ") + quote(text) + " is NaN or infinite");
    p = end;
    return static_cast<float>(d);
}

void ObjReader::vertexLine(const char*& p) {
    // v x y z [r g b]: colours only if every vertex has them; words after the sixth are ignored.
    float c[6];
    std::size_t count = 0;
    for (; count < 6; ++count) {
        p = skipBlanks(p);
        if (isLineEnd(*p)) break;
        c[count] = number(p, count < 3 ? Value::Position : Value::Colour);
    }
    if (count < 3) failHere("a vertex needs 3 coordinates");
    positions_.insert(positions_.end(), c, c + 3);
    firstOf_.push_back(-1);
    if (count < 6) {
        allColors_ = false;
        colors_.clear();
    } else if (allColors_) {
        colors_.insert(colors_.end(), c + 3, c + 6);
    }
    p = lineEnd(p);
}

void ObjReader::attributeLine(const char*& p, bool normal) {
    // vn x y z / vt u [v [w]]: the first three words are checked, the rest ignored.
    const std::size_t need = normal ? 3 : 1;
    float c[3] = {0, 0, 0};
    std::size_t count = 0;
    for (; count < 3; ++count) {
        p = skipBlanks(p);
        if (isLineEnd(*p)) break;
        c[count] = number(p, Value::Other);
    }
    if (count < need)
        failHere(std::string("'") + (normal ? "vn" : "vt") + "' needs " + std::to_string(need) + " numbers");
    if (normal) normals_.insert(normals_.end(), c, c + 3);
    else texcoords_.insert(texcoords_.end(), c, c + 2);
    p = lineEnd(p);
}

int ObjReader::index(const char* first, const char* last, std::size_t count, const char* what,
                     const char* plural) const {
    // 1-based, or negative = counted back from the last one defined so far.
    const char* q = first + (first < last && *first == '-');
    long long idx = 0;
    bool ok = q < last && last - q <= 18;
    for (; ok && q < last; ++q) {
        ok = *q >= '0' && *q <= '9';
        if (ok) idx = idx * 10 + (*q - '0');
    }
    if (ok && *first == '-') idx = -idx;
    const std::string_view text(first, std::size_t(last - first));
    if (!ok) {  // not a plain number of at most 18 digits: as std::from_chars takes it
        const auto [ptr, ec] = std::from_chars(first, last, idx);
        if (ec != std::errc() || ptr != last) failHere(std::string("bad ") + what + " index " + quote(text));
    }
    if (idx == 0) failHere(std::string(what) + " index 0 is invalid (OBJ indices start at 1)");
    const long long n = static_cast<long long>(count);
    if (idx > n || idx < -n)
        failHere(std::string(what) + " index " + std::to_string(idx) + " out of range (" + std::to_string(count) + " " +
                 plural + " defined so far)");
    return static_cast<int>(idx > 0 ? idx - 1 : n + idx);
}

void ObjReader::faceLine(const char*& p) {
    // f v[/t[/n]] ...: v, v/t, v//n or v/t/n, at least three.
    const std::size_t nv = positions_.size() / 3, nt = texcoords_.size() / 2, nn = normals_.size() / 3;
    face_.clear();
    const char* lineStart = p;
    try {
        while (true) {
            p = skipBlanks(p);
            if (isLineEnd(*p)) break;
            const char* end = wordEnd(p);
            const char* s1 = static_cast<const char*>(std::memchr(p, '/', std::size_t(end - p)));
            Corner c{index(p, s1 ? s1 : end, nv, "vertex", "vertices"), -1, -1};
            if (s1) {
                const char* tStart = s1 + 1;
                const char* s2 = static_cast<const char*>(std::memchr(tStart, '/', std::size_t(end - tStart)));
                const char* tEnd = s2 ? s2 : end;
                if (tEnd > tStart) c.t = index(tStart, tEnd, nt, "texture coordinate", "texture coordinates");
                if (s2 && end > s2 + 1) c.n = index(s2 + 1, end, nn, "normal", "normals");
            }
            face_.push_back(c);
            p = end;
        }
    } catch (const Error&) {
        // A face of fewer than three corners is reported first, as the checks were ordered.
        std::size_t words = 0;
        for (const char* q = skipBlanks(lineStart); !isLineEnd(*q); q = skipBlanks(wordEnd(q))) ++words;
        if (words < 3) failHere("a face needs at least 3 vertices, found " + std::to_string(words));
        throw;
    }
    if (face_.size() < 3) failHere("a face needs at least 3 vertices, found " + std::to_string(face_.size()));
    triangulate(face_, positions_, [&](const Corner& a, const Corner& b, const Corner& c) { addTriangle(a, b, c); });
}

std::uint32_t ObjReader::weld(const Corner& c) {
    for (std::int32_t i = firstOf_[std::size_t(c.v)]; i >= 0; i = nextOf_[std::size_t(i)])
        if (vertices_[std::size_t(i)].t == c.t && vertices_[std::size_t(i)].n == c.n) return std::uint32_t(i);
    const auto id = static_cast<std::int32_t>(vertices_.size());
    vertices_.push_back(c);
    nextOf_.push_back(firstOf_[std::size_t(c.v)]);
    firstOf_[std::size_t(c.v)] = id;
    return std::uint32_t(id);
}

void ObjReader::addTriangle(const Corner& a, const Corner& b, const Corner& c) {
    indices_.push_back(weld(a));
    indices_.push_back(weld(b));
    indices_.push_back(weld(c));
    // Material ids are kept from the first face with a material on (before it, all are -1).
    if (material_ >= 0 && !anyMaterial_) {
        materialIds_.assign(indices_.size() / 3 - 1, -1);
        anyMaterial_ = true;
    }
    if (anyMaterial_) materialIds_.push_back(material_);
    if (indices_.size() / 3 > options_.maxTriangles)
        failHere("more than " + std::to_string(options_.maxTriangles) + " triangles (ImportOptions::maxTriangles)");
}

void ObjReader::otherLine(const char* p) {
    if (std::strncmp(p, "usemtl", 6) == 0) {
        const char* s = skipBlanks(p + 6);
        const std::string name(s, wordEnd(s));
        material_ = materials_.find(name);
        if (material_ < 0)
            warn(options_, path_, "line " + std::to_string(line_) + ": material [ '" + name + "' ] not found in .mtl");
    } else if (startsWord(p, "mtllib")) {
        materials_.load(p + 7, line_);
    } else if (p[0] == 'g' && isBlank(p[1])) {
        if (isLineEnd(*skipBlanks(p + 1))) warn(options_, path_, "line " + std::to_string(line_) + ": empty group name");
    }
    // o, s, l, p and the rest name or draw nothing a triangle mesh keeps.
}

Mesh ObjReader::read() {
    const char* const begin = data_.c_str();
    const char* const end = begin + data_.size();
    const char* p = begin;
    // The line of the first NUL byte, if any, is refused when it is reached (the lines before
    // it are checked first, so the first problem in the file is the one reported).
    std::size_t nulLine = 0;
    if (const void* nul = std::memchr(begin, '\0', data_.size())) {
        nulLine = 1;
        for (const char* q = begin; q < static_cast<const char*>(nul); ++q)
            if (*q == '\n' || (*q == '\r' && q[1] != '\n')) ++nulLine;
    }
    while (p < end) {
        ++line_;
        if (line_ == nulLine) failHere("binary data (a NUL byte) in a text format");
        p = skipBlanks(p);
        const char c0 = p[0];
        if (c0 == 'v' && isBlank(p[1])) {
            vertexLine(++p);
        } else if (c0 == 'f' && isBlank(p[1])) {
            faceLine(++p);
        } else if (c0 == 'v' && (p[1] == 'n' || p[1] == 't') && isBlank(p[2])) {
            const bool normal = p[1] == 'n';
            attributeLine(p += 2, normal);
        } else if (!isLineEnd(c0) && c0 != '#') {
            // A word that is not a keyword here still counts as one for the checks: "v" or
            // "f" alone on a line lack their numbers.
            const char* e = wordEnd(p);
            if (e - p == 1 && c0 == 'v') failHere("a vertex needs 3 coordinates");
            if (e - p == 1 && c0 == 'f') failHere("a face needs at least 3 vertices, found 0");
            if (e - p == 2 && c0 == 'v' && (p[1] == 'n' || p[1] == 't'))
                failHere(std::string("'v") + p[1] + "' needs " + (p[1] == 'n' ? "3" : "1") + " numbers");
            otherLine(p);
            p = lineEnd(p);
        } else {
            p = lineEnd(p);
        }
        if (*p == '\r') ++p;
        if (*p == '\n') ++p;
    }
    return finish();
}

Mesh ObjReader::finish() {
    Mesh mesh;
    const std::vector<MtlMaterial>& mats = materials_.materials();
    for (const MtlMaterial& m : mats) {
        Material out;
        out.ambient = {m.ambient[0], m.ambient[1], m.ambient[2]};
        out.diffuse = {m.diffuse[0], m.diffuse[1], m.diffuse[2]};
        out.specular = {m.specular[0], m.specular[1], m.specular[2]};
        out.emission = {m.emission[0], m.emission[1], m.emission[2]};
        out.shininess = std::clamp(m.shininess, 0.0f, 128.0f);
        if (m.shininess > 128)
            warn(options_, path_, "material '" + m.name + "': Ns " + std::to_string(m.shininess) +
                                      " clamped to OpenGL's maximum shininess 128");
        // Dissolve is alpha (shading/blend.h): below 1 the material blends.
        out.opacity = std::clamp(m.dissolve, 0.0f, 1.0f);
        if (out.opacity < 1) out.alphaMode = AlphaMode::Blend;
        if (!(m.dissolve >= 0 && m.dissolve <= 1))
            warn(options_, path_, "material '" + m.name + "': dissolve " + std::to_string(m.dissolve) +
                                      " clamped to [0, 1]");
        mesh.materials.push_back(out);
        // Resolve map_Kd inside the OBJ's folder; MTLs written on Windows use '\\' separators.
        std::string tex = m.diffuseTexture;
        std::replace(tex.begin(), tex.end(), '\\', '/');
        if (!tex.empty())
            tex = resolveReference(path_, tex, options_.allowOutsidePaths, "material '" + m.name + "': map_Kd");
        mesh.textureFiles.push_back(tex);
    }

    // The vertices: each distinct corner's position, and its texture coordinate and normal if
    // the file has any (zero where a corner has none; a zero normal is computed by finishMesh).
    const std::size_t n = vertices_.size();
    const bool hasColors = allColors_ && !positions_.empty() && colors_.size() == positions_.size();
    reserveAdvised(mesh.positions, n);
    mesh.positions.resize(n);
    if (hasColors) reserveAdvised(mesh.colors, n), mesh.colors.resize(n);
    if (!texcoords_.empty()) reserveAdvised(mesh.uvs, n), mesh.uvs.resize(n);
    if (!normals_.empty()) reserveAdvised(mesh.normals, n), mesh.normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Corner& c = vertices_[i];
        const float* pv = &positions_[3 * std::size_t(c.v)];
        mesh.positions[i] = {pv[0], pv[1], pv[2]};
        if (hasColors) {
            const float* cv = &colors_[3 * std::size_t(c.v)];
            mesh.colors[i] = {cv[0], cv[1], cv[2]};
        }
        if (!texcoords_.empty() && c.t >= 0) mesh.uvs[i] = {texcoords_[2 * std::size_t(c.t)], texcoords_[2 * std::size_t(c.t) + 1]};
        if (!normals_.empty() && c.n >= 0) {
            const float* nv = &normals_[3 * std::size_t(c.n)];
            mesh.normals[i] = {nv[0], nv[1], nv[2]};
        }
    }
    mesh.indices = std::move(indices_);

    // A file without an MTL gets no materials (the scene's material applies); faces without a
    // material (none named, or an unknown name) share a default one at the end of the list.
    if (!mats.empty()) {
        const auto fallback = static_cast<std::int32_t>(mesh.materials.size());
        if (!anyMaterial_) materialIds_.assign(mesh.indices.size() / 3, -1);
        bool used = false;
        for (std::int32_t& id : materialIds_)
            if (id < 0) {
                id = fallback;
                used = true;
            }
        if (used) {
            mesh.materials.push_back(Material{});
            mesh.textureFiles.push_back("");
        }
        mesh.materialIds = std::move(materialIds_);
    }
    if (mesh.indices.empty()) warn(options_, path_, "no faces: nothing to draw");
    finishMesh(mesh, path_, options_);
    return mesh;
}

}  // namespace

Mesh loadObj(const std::string& path, const ImportOptions& options) {
    std::string data = readWholeFile(path, options);
    if (data.size() >= 3 && data.compare(0, 3, "\xEF\xBB\xBF") == 0) data.erase(0, 3);  // UTF-8 BOM
    if (data.size() >= 2 && ((unsigned char)data[0] == 0xFE && (unsigned char)data[1] == 0xFF))
        failAtLine(path, 1, "the file is UTF-16 (big endian) encoded; OBJ must be ASCII or UTF-8");
    if (data.size() >= 2 && ((unsigned char)data[0] == 0xFF && (unsigned char)data[1] == 0xFE))
        failAtLine(path, 1, "the file is UTF-16 (little endian) encoded; OBJ must be ASCII or UTF-8");
    try {
        ObjReader reader(path, options, data);
        return reader.read();
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {  // exceptions never leave an importer as anything but Error
        fail(path, e.what());
    }
}

}  // namespace prism
