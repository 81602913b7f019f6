// Sort-last compositing (binary swap, and the gather-to-rank-0 baseline) and the tile farm's
// gather, over a Session's messages.
#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <type_traits>

#include "prism/distributed/mpi.h"

namespace prism::distributed {

namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
/// This thread's CPU time, ms (the work of compositing, whatever the scheduling).
double cpuMs() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

constexpr int kTagFold = 1, kTagGather = 2, kTagRound = 16;

Framebuffer resolve(const SampleBuffer& b) { return raster::resolveSamples(b); }
Framebuffer resolve(const RaySampleBuffer& b) { return resolveRaySamples(b); }

/// Pixels [begin, end) of `b` resolved (resolveSamples on that run of pixels).
template <typename Buffer>
Framebuffer resolveRun(const Buffer& b, std::size_t begin, std::size_t end) {
    Buffer run;
    run.width = int(end - begin);
    run.height = 1;
    run.samples = b.samples;
    const std::size_t S = std::size_t(b.samples), n = (end - begin) * S;
    std::vector<std::byte> bytes;
    packSamples(b, begin * S, end * S, bytes);
    if constexpr (std::is_same_v<Buffer, RaySampleBuffer>) run.t.resize(n);
    run.color.resize(n);
    run.depth.resize(n);
    if (!b.distance.empty()) run.distance.resize(n);
    if (!b.normal.empty()) run.normal.resize(n);
    if (!b.uv.empty()) run.uv.resize(n);
    if (!b.id.empty()) run.id.resize(n);
    unpackSamples(run, 0, n, bytes.data());
    return run.width > 0 ? resolve(run) : Framebuffer();
}

/// A framebuffer of the settings' size with the planes a sample buffer has (for the gather).
template <typename Buffer>
Framebuffer framebufferLike(const Buffer& b) {
    Framebuffer fb(b.width, b.height, 0);
    if (!b.distance.empty()) fb.enableDistance();
    if (!b.normal.empty()) fb.enableNormal();
    if (!b.uv.empty()) fb.enableUv();
    if (!b.id.empty()) fb.enableTriangleId();
    return fb;
}

/// Rank 0 draws the overlay over the whole composited samples and resolves them.
Framebuffer finish(SampleBuffer& whole, const Scene* overlay, const RenderSettings* settings, ThreadPool* pool) {
    if (overlay) raster::renderRasterSamplesOver(*overlay, *settings, *pool, whole);
    return raster::resolveSamples(whole);
}
Framebuffer finish(RaySampleBuffer& whole, const Scene*, const RenderSettings*, ThreadPool*) {
    return resolveRaySamples(whole);
}

template <typename Buffer>
Framebuffer binarySwap(Session& session, Buffer& mine, const Scene* overlay, const RenderSettings* settings,
                       ThreadPool* pool, CompositeTimes* times) {
    const Clock::time_point t0 = Clock::now();
    const int rank = session.rank(), N = session.size();
    const std::size_t pixels = std::size_t(mine.width) * std::size_t(mine.height), S = std::size_t(mine.samples);
    const SwapPlan plan = binarySwapPlan(rank, N, pixels);
    std::vector<std::byte> out;
    const double cpu0 = cpuMs();
    double messageCpuMs = 0;  // CPU time in the message calls (the rest is packing and compositing)
    auto timed = [&](auto&& call) {
        const double c = cpuMs();
        auto r = call();
        messageCpuMs += cpuMs() - c;
        return r;
    };
    if (plan.fold >= 0 && plan.fold < rank) {
        packSamples(mine, 0, pixels * S, out);
        timed([&] { session.send(plan.fold, out, kTagFold); return 0; });
    } else if (plan.fold > rank) {
        const std::vector<std::byte> in = timed([&] { return session.receive(plan.fold, kTagFold); });
        compositePacked(mine, 0, pixels * S, in.data(), false);
    }
    // The first round's halves are the largest: both buffers sized once, their pages reused.
    std::vector<std::byte> in;
    if (!plan.steps.empty()) {
        const std::size_t bytes = (plan.steps[0].sendEnd - plan.steps[0].sendBegin + 1) * S * SampleLayout::of(mine).bytesPerSample();
        out.reserve(bytes);
        in.reserve(bytes);
    }
    for (std::size_t k = 0; k < plan.steps.size(); ++k) {
        const SwapStep& st = plan.steps[k];
        out.clear();
        packSamples(mine, st.sendBegin * S, st.sendEnd * S, out);
        timed([&] { session.exchange(st.partner, out, kTagRound + int(k), in); return 0; });
        compositePacked(mine, st.keepBegin * S, st.keepEnd * S, in.data(), st.partnerIsEarlier);
    }
    std::vector<std::byte>().swap(out);
    const double workMs = cpuMs() - cpu0 - messageCpuMs;
    const Clock::time_point t1 = Clock::now();
    Framebuffer result;
    if (overlay) {
        // The samples of each region to rank 0, which draws the overlay over them.
        if (rank == 0) {
            for (int r = 1; r < N; ++r) {
                const SwapPlan p = binarySwapPlan(r, N, pixels);
                if (p.ownEnd == p.ownBegin) continue;
                const std::vector<std::byte> in = session.receive(r, kTagGather);
                unpackSamples(mine, p.ownBegin * S, p.ownEnd * S, in.data());
            }
            result = finish(mine, overlay, settings, pool);
        } else if (plan.ownEnd > plan.ownBegin) {
            std::vector<std::byte> bytes;
            packSamples(mine, plan.ownBegin * S, plan.ownEnd * S, bytes);
            session.send(0, bytes, kTagGather);
        }
    } else {
        // Each region resolved where it is, the pixels to rank 0.
        const Framebuffer part = resolveRun(mine, plan.ownBegin, plan.ownEnd);
        if (rank == 0) {
            result = framebufferLike(mine);
            if (plan.ownEnd > plan.ownBegin) {
                std::vector<std::byte> bytes;
                packPixels(part, 0, plan.ownEnd - plan.ownBegin, bytes);
                unpackPixels(result, plan.ownBegin, plan.ownEnd, bytes.data());
            }
            for (int r = 1; r < N; ++r) {
                const SwapPlan p = binarySwapPlan(r, N, pixels);
                if (p.ownEnd == p.ownBegin) continue;
                const std::vector<std::byte> in = session.receive(r, kTagGather);
                unpackPixels(result, p.ownBegin, p.ownEnd, in.data());
            }
        } else if (plan.ownEnd > plan.ownBegin) {
            std::vector<std::byte> bytes;
            packPixels(part, 0, plan.ownEnd - plan.ownBegin, bytes);
            session.send(0, bytes, kTagGather);
        }
    }
    if (times) {
        const double all = std::chrono::duration<double, std::milli>(t1 - t0).count();
        *times = {all, msSince(t1), workMs};
    }
    return result;
}

template <typename Buffer>
Framebuffer gather(Session& session, Buffer& mine, const Scene* overlay, const RenderSettings* settings, ThreadPool* pool,
                   CompositeTimes* times) {
    const Clock::time_point t0 = Clock::now();
    const std::size_t n = mine.size();
    Framebuffer result;
    const double cpu0 = cpuMs();
    double messageCpuMs = 0;  // CPU time in the message calls
    if (session.rank() == 0) {
        for (int r = 1; r < session.size(); ++r) {
            const double c = cpuMs();
            const std::vector<std::byte> in = session.receive(r, kTagGather);
            messageCpuMs += cpuMs() - c;
            compositePacked(mine, 0, n, in.data(), false);
        }
    } else {
        std::vector<std::byte> bytes;
        packSamples(mine, 0, n, bytes);
        const double c = cpuMs();
        session.send(0, bytes, kTagGather);
        messageCpuMs += cpuMs() - c;
    }
    const double workMs = cpuMs() - cpu0 - messageCpuMs;
    const Clock::time_point t1 = Clock::now();
    if (session.rank() == 0) result = finish(mine, overlay, settings, pool);
    if (times) {
        const double all = std::chrono::duration<double, std::milli>(t1 - t0).count();
        *times = {all, msSince(t1), workMs};
    }
    return result;
}

}  // namespace

Framebuffer compositeBinarySwap(Session& session, SampleBuffer& mine, const Scene* overlay, const RenderSettings& settings,
                                ThreadPool& pool, CompositeTimes* times) {
    return binarySwap(session, mine, overlay, &settings, &pool, times);
}
Framebuffer compositeGather(Session& session, SampleBuffer& mine, const Scene* overlay, const RenderSettings& settings,
                            ThreadPool& pool, CompositeTimes* times) {
    return gather(session, mine, overlay, &settings, &pool, times);
}
Framebuffer compositeBinarySwap(Session& session, RaySampleBuffer& mine, CompositeTimes* times) {
    return binarySwap(session, mine, nullptr, nullptr, nullptr, times);
}
Framebuffer compositeGather(Session& session, RaySampleBuffer& mine, CompositeTimes* times) {
    return gather(session, mine, nullptr, nullptr, nullptr, times);
}

Framebuffer gatherTiles(Session& session, const Framebuffer& mine, const RenderSettings& settings) {
    const int W = settings.width, H = settings.height;
    auto rowsOf = [&](int rank, auto&& each) {
        for (const PixelRect& t : tilesOf(tileMaskOf(rank, session.size(), W, H), W, H))
            for (int y = t.y0; y < t.y1; ++y) each(mine.index(t.x0, y), mine.index(t.x1, y));
    };
    if (session.rank() != 0) {
        std::vector<std::byte> bytes;
        rowsOf(session.rank(), [&](std::size_t b, std::size_t e) { packPixels(mine, b, e, bytes); });
        session.send(0, bytes, kTagGather);
        return {};
    }
    Framebuffer result = mine;
    for (int r = 1; r < session.size(); ++r) {
        const std::vector<std::byte> in = session.receive(r, kTagGather);
        const std::byte* p = in.data();
        rowsOf(r, [&](std::size_t b, std::size_t e) { p += unpackPixels(result, b, e, p); });
        if (p != in.data() + in.size()) throw Error("the tiles of rank " + std::to_string(r) + " do not fit the image");
    }
    return result;
}

std::size_t peakResidentBytes() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return std::size_t(u.ru_maxrss) * 1024;  // Linux: kilobytes
}

}  // namespace prism::distributed
