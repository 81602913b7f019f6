#include "prism/util/error.h"

#include <cstdio>
#include <cstdlib>

namespace prism {

void checkFailed(const char* expr, const char* file, int line) {
    std::fprintf(stderr, "prism: internal check failed: %s at %s:%d\n", expr, file, line);
    std::abort();
}

}  // namespace prism
