// prism/util/progress.h -- how far a render has got, for a progress display. A renderer adds
// its number of work items (tiles) to `total` when it starts and counts `done` as it takes them;
// another thread (the CLI's progress bar) only reads. It never changes what is rendered.
#pragma once

#include <atomic>

namespace prism {

struct Progress {
    std::atomic<long long> done{0};
    std::atomic<long long> total{0};
};

}  // namespace prism
