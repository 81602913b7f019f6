// src/util/temp_files.cpp -- temporary files removed on SIGINT/SIGTERM (prism/util/temp_files.h).
#include "prism/util/temp_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <random>

#include "prism/util/error.h"
#include "prism/util/path.h"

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

StagedFiles::~StagedFiles() {
    for (const Entry& e : entries_) {
        ::unlink(e.temp.c_str());
        untrackTempFile(e.slot);
    }
}

int createTempFileBeside(const std::string& target, const std::string& suffix, std::string& name, int& slot) {
    namespace fs = std::filesystem;
    const fs::path t(target);
    const fs::path dir = t.has_parent_path() ? t.parent_path() : fs::path(".");
    std::string hidden = ".";  // (built step by step: GCC 12 warns falsely on "." + string)
    hidden += t.filename().string();
    hidden += ".tmp.XXXXXX";
    const std::string head = (dir / hidden).string();
    static constexpr char kChars[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789";
    std::random_device entropy;
    for (int attempt = 0; attempt < 100; ++attempt) {
        name = head;
        std::uint64_t r = (std::uint64_t(entropy()) << 32) ^ entropy();
        for (std::size_t k = name.size() - 6; k < name.size(); ++k, r /= 62) name[k] = kChars[r % 62];
        name += suffix;
        untrackTempFile(slot);
        slot = trackTempFile(name.c_str());
        const int fd = ::open(name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
        if (fd >= 0) return fd;
        if (errno != EEXIST) break;
    }
    const std::string why = std::strerror(errno);
    untrackTempFile(slot);
    slot = -1;
    throw Error(target + ": cannot create a temporary file: " + why);
}

std::string StagedFiles::stage(const std::string& target) {
    Entry e;
    e.target = target;
    ::close(createTempFileBeside(target, lowerExtension(target), e.temp, e.slot));
    entries_.push_back(e);
    return entries_.back().temp;
}

std::string StagedFiles::namingTargets(std::string message) const {
    for (const Entry& e : entries_)
        for (std::size_t at = message.find(e.temp); at != std::string::npos; at = message.find(e.temp, at + e.target.size()))
            message.replace(at, e.temp.size(), e.target);
    return message;
}

void StagedFiles::commit() {
    // What would make a rename fail is looked for first, so that no target is replaced when one
    // cannot be (a folder has taken a target's name).
    for (const Entry& e : entries_) {
        std::error_code ec;
        if (std::filesystem::is_directory(e.target, ec))
            throw Error(e.target + ": is a folder, not a file; no output of this render was written");
    }
    while (!entries_.empty()) {
        Entry& e = entries_.front();
        if (std::rename(e.temp.c_str(), e.target.c_str()) != 0)
            throw Error(e.target + ": cannot move the finished file into place: " + std::strerror(errno));
        untrackTempFile(e.slot);
        entries_.erase(entries_.begin());
    }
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
