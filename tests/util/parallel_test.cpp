#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <stdexcept>

#include "prism/util/error.h"
#include "prism/util/parallel.h"

using namespace prism;

TEST(ThreadPool, RunsEveryItemExactlyOnce) {
    for (int threads : {1, 2, 3, 8}) {
        ThreadPool pool(threads);
        EXPECT_EQ(pool.size(), threads);
        for (int round = 0; round < 20; ++round) {
            const int count = 1 + round * 37;
            std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
            std::atomic<int> badThread{0};
            pool.parallelFor(count, [&](int item, int thread) {
                hits[std::size_t(item)]++;
                if (thread < 0 || thread >= threads) badThread++;
            });
            for (auto& h : hits) EXPECT_EQ(h.load(), 1);
            EXPECT_EQ(badThread.load(), 0);
        }
    }
}

TEST(ThreadPool, RethrowsTheFirstErrorAndStaysUsable) {
    ThreadPool pool(4);
    EXPECT_THROW(pool.parallelFor(100, [](int item, int) {
        if (item == 42) throw Error("item 42 failed");
    }), Error);
    std::atomic<int> n{0};
    pool.parallelFor(10, [&](int, int) { n++; });
    EXPECT_EQ(n.load(), 10);
}

TEST(ThreadPool, ZeroItemsAndDefaultSize) {
    ThreadPool pool;
    EXPECT_GE(pool.size(), 1);
    bool ran = false;
    pool.parallelFor(0, [&](int, int) { ran = true; });
    EXPECT_FALSE(ran);
}

TEST(Error, CarriesTheMessage) {
    const Error e("scene.json: /objects/0: bad");
    EXPECT_STREQ(e.what(), "scene.json: /objects/0: bad");
}
