// src/scene/import_stl.cpp -- STL, binary and ASCII.
//
// Binary: an 80-byte header, a uint32 triangle count n, then n records of 50 bytes (normal,
// three vertices as 3 x float32 little endian, a uint16 attribute). A file is binary exactly
// when its size is 84 + 50 n: many binary files start with "solid" too, so the prefix decides
// nothing. ASCII: "solid name / facet normal nx ny nz / outer loop / vertex x y z (x3) /
// endloop / endfacet / endsolid name", possibly several solids.
#include <charconv>
#include <cstdint>
#include <cstring>
#include <string_view>

#include "geometry/normals_weld.h"
#include "scene/import_common.h"

namespace prism {
namespace {

using namespace import_detail;

/// Adds a triangle soup vertex, welding it with an earlier one at exactly the same position.
class Welder {
public:
    explicit Welder(Mesh& m) : mesh_(m) {}
    std::uint32_t add(const Vec3& p) {
        const auto [id, inserted] = map_.try_emplace(weld::PositionKey(p), std::uint32_t(mesh_.positions.size()));
        if (inserted) mesh_.positions.push_back(p);
        return id;
    }

private:
    Mesh& mesh_;
    weld::PositionMap map_;
};

std::uint32_t readU32LE(const unsigned char* p) {
    return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 | std::uint32_t(p[3]) << 24;
}

float readF32LE(const unsigned char* p) {
    const std::uint32_t u = readU32LE(p);
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

Mesh loadBinary(const std::string& path, std::string_view data, std::uint32_t n, const ImportOptions& options) {
    if (n > options.maxTriangles)
        failAtByte(path, 80, std::to_string(n) + " triangles, over the limit of " + std::to_string(options.maxTriangles));
    Mesh mesh;
    Welder welder(mesh);
    mesh.indices.reserve(std::size_t(n) * 3);  // n is checked against the file size by the caller
    const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
    for (std::uint32_t t = 0; t < n; ++t) {
        const std::size_t rec = 84 + std::size_t(t) * 50;
        for (int k = 0; k < 3; ++k) {
            const std::size_t at = rec + 12 + std::size_t(k) * 12;
            const Vec3 p{readF32LE(bytes + at), readF32LE(bytes + at + 4), readF32LE(bytes + at + 8)};
            if (!isFinite(p))
                failAtByte(path, at, "triangle " + std::to_string(t) + ": vertex " + std::to_string(k) +
                                         " has a NaN or infinite coordinate");
            mesh.indices.push_back(welder.add(p));
        }
    }
    return mesh;
}

/// A whitespace tokenizer that counts lines.
class Tokens {
public:
    Tokens(const std::string& path, std::string_view data) : path_(path), data_(data) {}
    /// The next word, or empty at the end of the file.
    std::string_view next() {
        while (pos_ < data_.size() && isSpace(data_[pos_])) {
            if (data_[pos_] == '\n') ++line_;
            ++pos_;
        }
        const std::size_t start = pos_;
        while (pos_ < data_.size() && !isSpace(data_[pos_])) ++pos_;
        tokLine_ = line_;
        return data_.substr(start, pos_ - start);
    }
    /// The rest of the current line (a solid's name), consumed.
    void skipLine() {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    }
    void expect(std::string_view word) {
        const std::string_view t = next();
        if (t != word)
            failAtLine(path_, tokLine_, "expected '" + std::string(word) + "', found " +
                                            (t.empty() ? std::string("the end of the file") : quote(t)));
    }
    float number(const char* what) {
        const std::string_view t = next();
        if (t.empty()) failAtLine(path_, tokLine_, std::string("unexpected end of file: expected ") + what);
        double v = 0;
        const char* first = t.data() + (t[0] == '+' ? 1 : 0);
        const auto [p, ec] = import_detail::parseDouble(first, t.data() + t.size(), v);
        if (ec != std::errc() || p != t.data() + t.size())
            failAtLine(path_, tokLine_, std::string("expected a number for ") + what + ", found " + quote(t));
        return static_cast<float>(v);
    }
    std::size_t line() const { return tokLine_; }

private:
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }
    const std::string& path_;
    std::string_view data_;
    std::size_t pos_ = 0;
    std::size_t line_ = 1;
    std::size_t tokLine_ = 1;
};

Mesh loadAscii(const std::string& path, std::string_view data, const ImportOptions& options) {
    Mesh mesh;
    Welder welder(mesh);
    Tokens tok(path, data);
    std::vector<std::uint32_t> loop;
    std::size_t solids = 0, skipped = 0;
    for (std::string_view t = tok.next(); !t.empty(); t = tok.next()) {
        if (t != "solid") failAtLine(path, tok.line(), "expected 'solid', found " + quote(t));
        ++solids;
        tok.skipLine();  // the solid's name
        for (;;) {
            t = tok.next();
            if (t == "endsolid") {
                tok.skipLine();
                break;
            }
            if (t != "facet")
                failAtLine(path, tok.line(), "expected 'facet' or 'endsolid', found " +
                                                 (t.empty() ? std::string("the end of the file") : quote(t)));
            tok.expect("normal");
            for (int k = 0; k < 3; ++k) tok.number("a facet normal component");  // ignored: winding rules
            tok.expect("outer");
            tok.expect("loop");
            loop.clear();
            for (t = tok.next(); t == "vertex"; t = tok.next()) {
                const float x = tok.number("x"), y = tok.number("y"), z = tok.number("z");
                const Vec3 p{x, y, z};
                if (!isFinite(p)) failAtLine(path, tok.line(), "vertex has a NaN or infinite coordinate");
                loop.push_back(welder.add(p));
            }
            if (t != "endloop")
                failAtLine(path, tok.line(), "expected 'vertex' or 'endloop', found " +
                                                 (t.empty() ? std::string("the end of the file") : quote(t)));
            tok.expect("endfacet");
            if (loop.size() < 3) {
                ++skipped;
                continue;
            }
            for (std::size_t j = 1; j + 1 < loop.size(); ++j) {
                mesh.indices.push_back(loop[0]);
                mesh.indices.push_back(loop[j]);
                mesh.indices.push_back(loop[j + 1]);
            }
            if (mesh.triangleCount() > options.maxTriangles)
                failAtLine(path, tok.line(), "more than " + std::to_string(options.maxTriangles) + " triangles");
        }
    }
    if (solids == 0) fail(path, "no 'solid' in the file");
    if (skipped) warn(options, path, std::to_string(skipped) + " facets with fewer than 3 vertices skipped");
    return mesh;
}

}  // namespace

Mesh loadStl(const std::string& path, const ImportOptions& options) {
    const std::string data = readWholeFile(path, options);
    Mesh mesh;
    bool binary = false;
    std::uint32_t n = 0;
    if (data.size() >= 84) {
        n = readU32LE(reinterpret_cast<const unsigned char*>(data.data()) + 80);
        binary = 84 + 50 * std::uint64_t(n) == data.size();
    }
    if (binary) {
        mesh = loadBinary(path, data, n, options);
    } else {
        // Not the size of a binary STL: ASCII if it starts (after blanks) with "solid".
        std::size_t i = 0;
        while (i < data.size() && (data[i] == ' ' || data[i] == '\t' || data[i] == '\r' || data[i] == '\n')) ++i;
        if (data.compare(i, 5, "solid") != 0) {
            if (data.size() < 84)
                fail(path, "not an STL file: " + std::to_string(data.size()) +
                               " bytes is too short for a binary STL and the text does not start with 'solid'");
            failAtByte(path, 80, "binary STL size mismatch: the header says " + std::to_string(n) +
                                     " triangles, which needs " + std::to_string(84 + 50 * std::uint64_t(n)) +
                                     " bytes, but the file has " + std::to_string(data.size()) +
                                     " (truncated file or not an STL)");
        }
        for (char c : data)
            if (c == '\0')
                fail(path, "starts with 'solid' but holds binary data and its size is not 84 + 50 n: "
                           "a truncated binary STL?");
        mesh = loadAscii(path, data, options);
    }
    finishMesh(mesh, path, options);
    return mesh;
}

}  // namespace prism
