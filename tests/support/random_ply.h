// tests/support/random_ply.h -- random binary PLY files for the readers' tests: attributes in any
// order among other properties, colours of three types, int and uint indices, polygons, both
// byte orders, and one kind of damage at a time.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace prism::test {

struct Prop {
    std::string type, name;
};

/// Appends v as `type`, in the file's byte order.
inline void putValue(std::string& out, const std::string& type, double v, bool bigEndian) {
    char b[8];
    std::size_t n = 0;
    if (type == "float") { const float f = float(v); std::memcpy(b, &f, n = 4); }
    else if (type == "double") { std::memcpy(b, &v, n = 8); }
    else if (type == "uchar") { const auto u = std::uint8_t(v); std::memcpy(b, &u, n = 1); }
    else if (type == "ushort") { const auto u = std::uint16_t(v); std::memcpy(b, &u, n = 2); }
    else if (type == "int") { const auto u = std::int32_t(v); std::memcpy(b, &u, n = 4); }
    else if (type == "uint") { const auto u = std::uint32_t(v); std::memcpy(b, &u, n = 4); }
    if (bigEndian) std::reverse(b, b + n);
    out.append(b, n);
}

enum class Break { None, NanPosition, IndexOutOfRange, TwoCorners, Truncated, NegativeIndex };

inline std::string randomPly(std::mt19937& rng, Break brk, bool bigEndian) {
    std::uniform_real_distribution<float> u(-5, 5);
    std::vector<Prop> props = {{"float", "x"}, {"float", "y"}, {"float", "z"}};
    if (rng() % 2) props.insert(props.end(), {{"float", "nx"}, {"float", "ny"}, {"float", "nz"}});
    if (rng() % 2) {
        const bool st = rng() % 2;
        props.insert(props.end(), {{"float", st ? "s" : "u"}, {"float", st ? "t" : "v"}});
    }
    if (rng() % 2) {
        const char* types[] = {"uchar", "ushort", "float"};
        const std::string t = types[rng() % 3];
        props.insert(props.end(), {{t, "red"}, {t, "green"}, {t, "blue"}});
    }
    if (rng() % 3 == 0) props.insert(props.begin() + long(rng() % props.size()), {"double", "confidence"});
    if (rng() % 3 == 0) props.insert(props.begin() + long(rng() % props.size()), {"uchar", "flags"});
    if (rng() % 6 == 0) std::shuffle(props.begin(), props.end(), rng);
    const std::string indexType = rng() % 2 ? "int" : "uint";
    const bool extraFaceProp = rng() % 5 == 0;
    const int nv = 20 + int(rng() % 50), nf = 10 + int(rng() % 40);
    std::string h = std::string("ply\nformat ") + (bigEndian ? "binary_big_endian" : "binary_little_endian") +
                    " 1.0\nelement vertex " + std::to_string(nv) + "\n";
    for (const Prop& p : props) h += "property " + p.type + " " + p.name + "\n";
    h += "element face " + std::to_string(nf) + "\nproperty list uchar " + indexType + " vertex_indices\n";
    if (extraFaceProp) h += "property uchar material\n";
    h += "end_header\n";
    std::string body;
    for (int i = 0; i < nv; ++i)
        for (const Prop& p : props) {
            double v = p.type == "uchar" ? double(rng() % 256) : p.type == "ushort" ? double(rng() % 65536) : double(u(rng));
            if (brk == Break::NanPosition && i == nv / 2 && p.name == "y") v = std::nan("");
            putValue(body, p.type, v, bigEndian);
        }
    for (int f = 0; f < nf; ++f) {
        int corners = rng() % 4 ? 3 : 4 + int(rng() % 3);
        if (brk == Break::TwoCorners && f == nf / 2) corners = 2;
        putValue(body, "uchar", corners, bigEndian);
        for (int k = 0; k < corners; ++k) {
            double idx = double(rng() % unsigned(nv));
            if (brk == Break::IndexOutOfRange && f == nf / 2) idx = nv + 3;
            if (brk == Break::NegativeIndex && f == nf / 2 && indexType == "int") idx = -2;
            putValue(body, indexType, idx, bigEndian);
        }
        if (extraFaceProp) putValue(body, "uchar", 1, bigEndian);
    }
    if (brk == Break::Truncated) body.resize(body.size() - 7);
    return h + body;
}

}  // namespace prism::test
