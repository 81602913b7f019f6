// prism/distributed/mpi.h -- distributed rendering over MPI (Open MPI): the process group, the
// agreement on failures, and the three ways of sharing a render (docs/DISTRIBUTED.md).
//
// Built when CMake finds MPI (-DPRISM_MPI=ON, the default then); without it these functions
// exist too and Session's constructor throws prism::Error saying that the build has no MPI.
// The renderers know nothing of processes: this layer gives each process its share (a scene,
// a tile mask, frames), runs the library's renderers on it, and moves images between processes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "prism/distributed/share.h"
#include "prism/image/framebuffer.h"
#include "prism/raster/renderer.h"
#include "prism/scene/scene.h"
#include "prism/util/error.h"
#include "prism/util/parallel.h"

namespace prism::distributed {

/// Whether this build has MPI.
bool haveMpi();

/// One process's failure, agreed by every process (Session::step): each of them throws it with
/// the same message, naming the first process that failed and why.
struct RankError : Error {
    /// The failure of process `rank`, agreed by all.
    RankError(int rank, const std::string& what) : Error("rank " + std::to_string(rank) + ": " + what), rank(rank) {}
    int rank;
};

/// The processes of the MPI job (MPI_COMM_WORLD). One per program: MPI is initialised by the
/// constructor and finalised by the destructor. All calls are collective (every process makes
/// them in the same order) and come from the thread that made the Session.
class Session {
public:
    Session();
    ~Session();
    Session(const Session&) = delete;
    Session& operator=(const Session&) = delete;

    int rank() const { return rank_; }
    int size() const { return size_; }

    /// Runs `work` on this process, then agrees with the others: when it threw on any
    /// process, every process throws RankError for the lowest failing rank, with its message.
    /// A process that failed thus never leaves the others waiting in a later collective.
    void step(const std::function<void()>& work);

    /// Every process's `value` on rank 0 (in rank order); empty elsewhere.
    std::vector<double> gather(double value);
    /// Rank 0's `value` on every process.
    std::int64_t broadcast(std::int64_t value);
    /// Waits until every process gets here.
    void barrier();

    /// Bytes this process has sent since the last reset (compositing and gathers).
    std::size_t bytesSent() const { return bytesSent_; }
    void resetBytesSent() { bytesSent_ = 0; }

    // Point to point, any size (sent in pieces under MPI's int counts).
    void send(int to, const std::vector<std::byte>& data, int tag);
    std::vector<std::byte> receive(int from, int tag);
    std::vector<std::byte> exchange(int partner, const std::vector<std::byte>& data, int tag);
    /// exchange() into `in`, whose storage is reused (the rounds of binary swap: no fresh pages).
    void exchange(int partner, const std::vector<std::byte>& data, int tag, std::vector<std::byte>& in);

private:
    int rank_ = 0, size_ = 1;
    std::size_t bytesSent_ = 0;
};

/// Compositing timings of one frame on this process (not deterministic).
struct CompositeTimes {
    double compositeMs = 0;  ///< from its image to its part composited (binary swap: all rounds)
    double gatherMs = 0;     ///< the gather of the parts on rank 0 (and the overlay, the resolve)
    /// The CPU time of packing and compositing samples (this thread's, outside the message
    /// calls): the work of compositeMs, without the transfers and the waiting for a partner,
    /// which oversubscription inflates.
    double workMs = 0;
};

/// Sort-last: every process holds the sample buffer of its range of the drawing order (ranks
/// in that order, the same size and planes everywhere). Binary swap (binarySwapPlan) leaves each
/// process a composited region, resolved there, then gathered to rank 0, which returns the
/// framebuffer (others: an empty one). `overlay` (rank 0 only, may be null): drawn over the
/// composited samples before the resolve (the polylines and curves that blend); the regions
/// are then gathered as samples. `mine` is consumed.
Framebuffer compositeBinarySwap(Session& session, SampleBuffer& mine, const Scene* overlay, const RenderSettings& settings,
                                ThreadPool& pool, CompositeTimes* times = nullptr);
/// The baseline: every process sends its whole sample buffer to rank 0, which composites them
/// in rank order. Same result as compositeBinarySwap.
Framebuffer compositeGather(Session& session, SampleBuffer& mine, const Scene* overlay, const RenderSettings& settings,
                            ThreadPool& pool, CompositeTimes* times = nullptr);

/// The same for the ray caster's samples (sort-last ray casting without secondary rays): the
/// composite keeps the nearest hit of each sample, the later share's of equally near ones.
Framebuffer compositeBinarySwap(Session& session, RaySampleBuffer& mine, CompositeTimes* times = nullptr);
Framebuffer compositeGather(Session& session, RaySampleBuffer& mine, CompositeTimes* times = nullptr);

/// A tile farm's gather: each process drew the tiles of tileMaskOf(rank, size) into `mine`;
/// rank 0 returns the whole image (others: an empty framebuffer).
Framebuffer gatherTiles(Session& session, const Framebuffer& mine, const RenderSettings& settings);

/// This process's peak resident memory (the high-water mark of its RSS), bytes.
std::size_t peakResidentBytes();

}  // namespace prism::distributed
