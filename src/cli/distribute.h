// prism render --distribute: the tool's side of a distributed render (its vocabulary: flags,
// messages, --stats lines, the test hook); the work split and the compositing are
// prism::distributed's (prism/distributed/mpi.h).
#pragma once

#include <cstddef>
#include <functional>

#include "prism/distributed/share.h"
#include "prism/image/framebuffer.h"
#include "prism/scene/scene.h"
#include "prism/scene/scene_file.h"

namespace prism::cli {

struct DistributedJob {
    distributed::Mode mode = distributed::Mode::SortLast;
    /// Builds the scene, its settings and the renderer kind; run by every process (may throw).
    /// For sort-last it loads this process's share (SceneRequest::share: SceneFile::share set,
    /// the triangles of the share only, ids global, the analytic objects and lines whole);
    /// otherwise the whole scene.
    std::function<void(SceneFile& file, int rank, int processes)> load;
    /// Writes the outputs of one image (frame -1) or of frame i (of --orbit or of the scene
    /// file's camera list), made with `camera`, atomically: on rank 0, or (frames) on the
    /// process that rendered the frame.
    std::function<void(const Framebuffer& fb, int frame, const Camera& camera)> write;
    /// The camera of orbit frame i (of `orbit`), from the scene's camera.
    std::function<Camera(const Camera& start, int frame)> orbitCamera;
    int orbit = 0;
    /// Sort-last: the most triangles one process may hold (its share); tiles and frames hold
    /// the whole scene, which the loader's own limit checks.
    std::size_t maxTriangles = 0;
    bool stats = false;
};

/// Runs the job on every process of the MPI job; returns the exit status. A failure on any
/// process ends every process with status 1 and one message, printed by rank 0 ("rank R: ...").
/// Throws prism::Error when the build has no MPI.
int runDistributed(const DistributedJob& job);

}  // namespace prism::cli
