#include "prism/scene/transform_expr.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "prism/math/transform.h"
#include "prism/util/error.h"

namespace prism {

namespace {
struct Parser {
    const std::string& s;
    std::size_t i = 0;

    [[noreturn]] void fail(const std::string& what) const {
        throw Error("transform \"" + s + "\", at character " + std::to_string(i + 1) + ": " + what);
    }
    void skipSpace() {
        while (i < s.size() && (std::isspace(static_cast<unsigned char>(s[i])) || s[i] == '*')) ++i;
    }
    std::string name() {
        const std::size_t b = i;
        while (i < s.size() && std::isalpha(static_cast<unsigned char>(s[i]))) ++i;
        if (b == i) fail("expected a transform name such as translate, rotate or scale");
        return s.substr(b, i - b);
    }
    std::vector<double> args() {
        skipSpace();
        if (i >= s.size() || s[i] != '(') fail("expected '('");
        ++i;
        std::vector<double> out;
        for (;;) {
            skipSpace();
            const char* begin = s.c_str() + i;
            char* end = nullptr;
            const double v = std::strtod(begin, &end);
            if (end == begin) fail("expected a number");
            if (!std::isfinite(v)) fail("numbers must be finite");
            out.push_back(v);
            i += std::size_t(end - begin);
            skipSpace();
            if (i < s.size() && s[i] == ',') { ++i; continue; }
            if (i < s.size() && s[i] == ')') { ++i; return out; }
            fail("expected ',' or ')'");
        }
    }
};

Mat4d build(const std::string& fn, const std::vector<double>& a, Parser& p) {
    auto need = [&](std::size_t n) {
        if (a.size() != n) p.fail(fn + " takes " + std::to_string(n) + " numbers, got " + std::to_string(a.size()));
    };
    if (fn == "translate") { need(3); return translate(Vec3d(a[0], a[1], a[2])); }
    if (fn == "scale") {
        if (a.size() == 1) return scale(Vec3d(a[0]));
        need(3);
        return scale(Vec3d(a[0], a[1], a[2]));
    }
    if (fn == "rotate") { need(4); return rotate(a[0], Vec3d(a[1], a[2], a[3])); }
    if (fn == "rotateX") { need(1); return rotateX(a[0]); }
    if (fn == "rotateY") { need(1); return rotateY(a[0]); }
    if (fn == "rotateZ") { need(1); return rotateZ(a[0]); }
    if (fn == "shear") { need(6); return shear(a[0], a[1], a[2], a[3], a[4], a[5]); }
    if (fn == "matrix") {
        need(16);
        Mat4d m;
        for (int k = 0; k < 16; ++k) m(k / 4, k % 4) = a[std::size_t(k)];  // reading order, row by row
        return m;
    }
    p.fail("unknown transform '" + fn + "' (use translate, scale, rotate, rotateX, rotateY, rotateZ, shear, matrix)");
}
}  // namespace

std::vector<TransformFactor> parseTransformFactors(const std::string& text) {
    Parser p{text};
    std::vector<TransformFactor> out;
    p.skipSpace();
    while (p.i < text.size()) {
        const std::size_t at = p.i;
        const std::string fn = p.name();
        const auto a = p.args();
        try {
            out.push_back({text.substr(at, p.i - at), build(fn, a, p)});
        } catch (const Error& e) {
            p.i = at;
            if (std::string(e.what()).rfind("transform \"", 0) == 0) throw;
            p.fail(fn + ": " + e.what());
        }
        p.skipSpace();
    }
    return out;
}

Mat4d parseTransform(const std::string& text) {
    Mat4d m;
    for (const TransformFactor& f : parseTransformFactors(text)) m = m * f.matrix;
    return m;
}

}  // namespace prism
