// A build without MPI: the same interface, and a Session that cannot be made.
#include "prism/distributed/mpi.h"

namespace prism::distributed {

bool haveMpi() { return false; }

Session::Session() {
    throw Error("this build of prism has no MPI, so it cannot distribute a render (install Open MPI, "
                "libopenmpi-dev, and configure with -DPRISM_MPI=ON)");
}
Session::~Session() = default;

// Unreachable: no Session exists.
void Session::step(const std::function<void()>& work) { work(); }
std::vector<double> Session::gather(double value) { return {value}; }
std::int64_t Session::broadcast(std::int64_t value) { return value; }
void Session::barrier() {}
void Session::send(int, const std::vector<std::byte>&, int) { throw Error("no MPI"); }
std::vector<std::byte> Session::receive(int, int) { throw Error("no MPI"); }
std::vector<std::byte> Session::exchange(int, const std::vector<std::byte>&, int) { throw Error("no MPI"); }
void Session::exchange(int, const std::vector<std::byte>&, int, std::vector<std::byte>&) { throw Error("no MPI"); }

}  // namespace prism::distributed
