// How every `prism explain` sub-command prints numbers: 6 significant digits (%g), -0 as 0.
#pragma once

#include <cstdio>
#include <string>

namespace prism::cli {

inline std::string num(double v) {
    char buf[64];
    if (v == 0) v = 0;  // print -0 as 0
    std::snprintf(buf, sizeof buf, "%.6g", v);  // glibc prints inf and -inf as such
    return buf;
}

/// "(a, b, c)" of the first n components.
template <typename V>
std::string vec(const V& v, int n) {
    std::string s = "(";
    for (int i = 0; i < n; ++i) s += (i ? ", " : "") + num(v[i]);
    return s + ")";
}

}  // namespace prism::cli
