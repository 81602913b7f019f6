// prism/util/parallel.h -- a small pool of worker threads, owned by whoever renders (never
// global). Work is split into numbered items; which thread runs an item never changes the
// result, because every item writes only its own output (a tile, a block of rays).
#pragma once

#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace prism {

class ThreadPool {
public:
    /// `threads` <= 0 means one per hardware thread.
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return int(workers_.size()) + 1; }
    /// Runs body(item, thread) for item in [0, count), on all threads including the caller's;
    /// returns when all are done. thread is in [0, size()). The first exception thrown by a
    /// body is rethrown here.
    void parallelFor(int count, const std::function<void(int item, int thread)>& body);

private:
    void workerLoop(int thread);
    void runItems(int thread);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const std::function<void(int, int)>* body_ = nullptr;
    int count_ = 0;
    int next_ = 0;
    int busy_ = 0;
    unsigned generation_ = 0;
    bool stop_ = false;
    std::exception_ptr error_;
};

}  // namespace prism
