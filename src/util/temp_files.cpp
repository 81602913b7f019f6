// src/util/temp_files.cpp -- temporary files removed on SIGINT/SIGTERM (prism/util/temp_files.h).
#include "prism/util/temp_files.h"

#include <atomic>
#include <csignal>
#include <cstring>
#include <initializer_list>
#include <unistd.h>

namespace prism {

namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;

/// A slot is free (0), being filled (1) or holds a path the handler may remove (2).
struct Slot {
    std::atomic<int> state{0};
    char path[kPathMax];
};

// The one process-wide table (see the header): a signal handler can reach nothing else.
Slot gSlots[kSlots];

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

extern "C" void removeTrackedAndReraise(int sig) {
    for (Slot& s : gSlots)
        if (s.state.load(std::memory_order_acquire) == 2) ::unlink(s.path);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
}

}  // namespace

int trackTempFile(const char* path) {
    const std::size_t n = std::strlen(path);
    if (n >= kPathMax) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (gSlots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
            std::memcpy(gSlots[i].path, path, n + 1);
            gSlots[i].state.store(2, std::memory_order_release);
            return i;
        }
    }
    return -1;
}

void untrackTempFile(int slot) {
    if (slot >= 0 && slot < kSlots) gSlots[slot].state.store(0, std::memory_order_release);
}

void removeTempFilesOnSignals() {
    struct sigaction sa {};
    sa.sa_handler = removeTrackedAndReraise;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sa.sa_flags = 0;
    for (int sig : {SIGINT, SIGTERM}) {
        struct sigaction old {};
        // A signal ignored by the parent (nohup, a background job's SIGINT) stays ignored.
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        ::sigaction(sig, &sa, nullptr);
    }
}

}  // namespace prism
