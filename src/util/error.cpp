#include "prism/util/error.h"

#include <cstdio>
#include <cstdlib>

namespace prism {

std::string Error::printableMessage(const std::string& message) {
    std::string out;
    out.reserve(message.size());
    for (const char c : message) {
        const auto u = static_cast<unsigned char>(c);
        if (u >= 32 || c == '\n' || c == '\t') {
            out += c;
        } else {
            static const char* hex = "0123456789abcdef";
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 15];
        }
    }
    return out;
}

void checkFailed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "prism: internal check failed: %s at %s:%d\n", expr, file, line);
    std::abort();
}

}  // namespace prism
