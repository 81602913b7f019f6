// The MPI process group: MPI_COMM_WORLD, failures agreed after each step, messages of any size.
#include <mpi.h>

#include <algorithm>
#include <climits>
#include <cstring>
#include <exception>

#include "prism/distributed/mpi.h"

namespace prism::distributed {

namespace {

/// The largest piece of one MPI message (its count is an int).
constexpr std::size_t kPiece = std::size_t(1) << 30;

void check(int code, const char* what) {
    if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed");
}

}  // namespace

bool haveMpi() { return true; }

Session::Session() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised) throw Error("MPI is initialised already: one prism::distributed::Session per program");
    // Only this thread makes MPI calls (the renderers' worker threads never do).
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

Session::~Session() { MPI_Finalize(); }

void Session::step(const std::function<void()>& work) {
    std::string message;
    bool failed = false;
    try {
        work();
    } catch (const std::exception& e) {
        failed = true;
        message = e.what();
    } catch (...) {
        failed = true;
        message = "an unknown error";
    }
    // The lowest failing rank, then its message from it to everyone.
    int mine = failed ? rank_ : INT_MAX, first = INT_MAX;
    check(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD), "MPI_Allreduce");
    if (first == INT_MAX) return;
    long long length = rank_ == first ? (long long)message.size() : 0;
    check(MPI_Bcast(&length, 1, MPI_LONG_LONG, first, MPI_COMM_WORLD), "MPI_Bcast");
    message.resize(std::size_t(std::min<long long>(length, 4096)));
    check(MPI_Bcast(message.data(), int(message.size()), MPI_CHAR, first, MPI_COMM_WORLD), "MPI_Bcast");
    throw RankError(first, message);
}

std::vector<double> Session::gather(double value) {
    std::vector<double> all(rank_ == 0 ? std::size_t(size_) : 0);
    check(MPI_Gather(&value, 1, MPI_DOUBLE, all.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD), "MPI_Gather");
    return all;
}

std::int64_t Session::broadcast(std::int64_t value) {
    long long v = value;
    check(MPI_Bcast(&v, 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
    return std::int64_t(v);
}

void Session::barrier() { check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier"); }

void Session::send(int to, const std::vector<std::byte>& data, int tag) {
    unsigned long long n = data.size();
    check(MPI_Send(&n, 1, MPI_UNSIGNED_LONG_LONG, to, tag, MPI_COMM_WORLD), "MPI_Send");
    for (std::size_t at = 0; at < data.size(); at += kPiece) {
        const int len = int(std::min(kPiece, data.size() - at));
        check(MPI_Send(data.data() + at, len, MPI_BYTE, to, tag, MPI_COMM_WORLD), "MPI_Send");
    }
    bytesSent_ += data.size();
}

std::vector<std::byte> Session::receive(int from, int tag) {
    unsigned long long n = 0;
    check(MPI_Recv(&n, 1, MPI_UNSIGNED_LONG_LONG, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    std::vector<std::byte> data(n);
    for (std::size_t at = 0; at < data.size(); at += kPiece) {
        const int len = int(std::min(kPiece, data.size() - at));
        check(MPI_Recv(data.data() + at, len, MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
    }
    return data;
}

std::vector<std::byte> Session::exchange(int partner, const std::vector<std::byte>& data, int tag) {
    std::vector<std::byte> in;
    exchange(partner, data, tag, in);
    return in;
}

void Session::exchange(int partner, const std::vector<std::byte>& data, int tag, std::vector<std::byte>& in) {
    unsigned long long n = data.size(), m = 0;
    check(MPI_Sendrecv(&n, 1, MPI_UNSIGNED_LONG_LONG, partner, tag, &m, 1, MPI_UNSIGNED_LONG_LONG, partner, tag,
                       MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Sendrecv");
    in.resize(m);
    for (std::size_t at = 0; at < std::max<std::size_t>(n, m); at += kPiece) {
        const int sendLen = at < n ? int(std::min<std::size_t>(kPiece, n - at)) : 0;
        const int recvLen = at < m ? int(std::min<std::size_t>(kPiece, m - at)) : 0;
        check(MPI_Sendrecv(sendLen ? data.data() + at : nullptr, sendLen, MPI_BYTE, partner, tag,
                           recvLen ? in.data() + at : nullptr, recvLen, MPI_BYTE, partner, tag, MPI_COMM_WORLD,
                           MPI_STATUS_IGNORE),
              "MPI_Sendrecv");
    }
    bytesSent_ += data.size();
}

}  // namespace prism::distributed
