#include "prism/util/parallel.h"

#include <algorithm>

namespace prism {

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = std::max(1, int(std::thread::hardware_concurrency()));
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { workerLoop(t); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
}

void ThreadPool::runItems(int thread) {
    for (;;) {
        int item;
        {
            std::lock_guard lock(mutex_);
            if (next_ >= count_ || error_) return;
            item = next_++;
        }
        try {
            (*body_)(item, thread);
        } catch (...) {
            std::lock_guard lock(mutex_);
            if (!error_) error_ = std::current_exception();
        }
    }
}

void ThreadPool::workerLoop(int thread) {
    unsigned seen = 0;
    for (;;) {
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
            if (stop_) return;
            seen = generation_;
            ++busy_;
        }
        runItems(thread);
        {
            std::lock_guard lock(mutex_);
            --busy_;
        }
        done_.notify_all();
    }
}

void ThreadPool::parallelFor(int count, const std::function<void(int, int)>& body) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i) body(i, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        body_ = &body;
        count_ = count;
        next_ = 0;
        error_ = nullptr;
        ++generation_;
    }
    wake_.notify_all();
    runItems(0);
    std::exception_ptr error;
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return busy_ == 0 && (next_ >= count_ || error_); });
        error = error_;
        body_ = nullptr;
        count_ = 0;
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace prism
