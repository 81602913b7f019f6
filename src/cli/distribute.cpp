// prism render --distribute MODE over MPI (docs/DISTRIBUTED.md).
#include "cli/distribute.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "prism/distributed/mpi.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/tessellate.h"
#include "prism/util/parallel.h"

// GCC 12 at -O3 takes Scene's default materials ({Material{}}) for uninitialised where a Scene
// is default-constructed in a long function (a false -Wmaybe-uninitialized).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace prism::cli {

namespace {

using namespace prism::distributed;
using Clock = std::chrono::steady_clock;

/// The test hook: PRISM_TEST_FAIL_RANK=R[:STEP] makes process R fail in STEP (load, the
/// default; render; or exit, which ends the process at once, as a crash would). Used only by
/// the tests of failure handling (tests/distributed/mpi_render.sh).
void failOnPurpose(int rank, const char* step) {
    const char* v = std::getenv("PRISM_TEST_FAIL_RANK");
    if (!v) return;
    const std::string s(v);
    const std::size_t colon = s.find(':');
    const std::string who = s.substr(0, colon), what = colon == std::string::npos ? "load" : s.substr(colon + 1);
    if (who != std::to_string(rank)) return;
    if (what == "exit" && std::string(step) == "load") std::_Exit(3);
    if (what == step) throw Error(std::string("failing on purpose in step '") + step + "' (PRISM_TEST_FAIL_RANK)");
}

/// The bytes of the vertex and index arrays of the scene's meshes (each mesh once).
std::size_t meshBytes(const Scene& scene) {
    std::size_t n = 0;
    std::vector<const Mesh*> seen;
    for (const MeshInstance& inst : scene.meshes) {
        const Mesh* m = inst.mesh.get();
        if (!m || std::find(seen.begin(), seen.end(), m) != seen.end()) continue;
        seen.push_back(m);
        n += m->positions.size() * sizeof(Vec3) + m->normals.size() * sizeof(Vec3) + m->uvs.size() * sizeof(Vec2) +
             m->colors.size() * sizeof(Vec3) + m->indices.size() * sizeof(std::uint32_t) +
             m->materialIds.size() * sizeof(std::int32_t);
    }
    return n;
}

double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

/// The polylines and curves of `scene` alone (sort-last draws them over the composite when they
/// blend), and the scene without them.
Scene linesOnly(const Scene& scene) {
    Scene s = scene;
    s.meshes.clear();
    s.spheres.clear();
    s.planes.clear();
    return s;
}

}  // namespace

int runDistributed(const DistributedJob& job) {
    Session session;
    const int rank = session.rank(), N = session.size();
    try {
        SceneFile file;
        session.step([&] {
            failOnPurpose(rank, "load");
            job.load(file, rank, N);
            if (job.orbit > 0 && !file.cameras.empty())
                throw UsageError("--orbit: the scene file has a \"cameras\" list, which gives the frames; leave out --orbit");
            if (job.mode == Mode::Frames && job.orbit <= 0 && file.cameras.empty())
                throw Error("--distribute frames renders the frames of --orbit N or of the scene file's \"cameras\" "
                            "list; give --orbit");
            if (job.mode != Mode::Frames && !file.cameras.empty())
                throw Error(std::string("the scene file's \"cameras\" list makes one frame per camera: distribute them "
                                        "with --distribute frames (not ") + modeName(job.mode) + ")");
            if (job.mode == Mode::SortLast && file.renderer == RendererKind::Raycast &&
                (file.settings.shadows || file.settings.bounces > 0))
                throw Error(std::string("--distribute sort-last composites the ray caster's primary hits; ") +
                            (file.settings.shadows ? "shadow rays" : "reflection and refraction rays (--bounces)") +
                            " need the whole scene: use --distribute tiles or frames");
            if (job.mode == Mode::SortLast && file.renderer == RendererKind::Raster && file.settings.shadows)
                throw Error("--distribute sort-last gives each process a share of the geometry; shadow maps need "
                            "every occluder: use --distribute tiles or frames");
            if (job.mode == Mode::SortLast) {
                // Depth compositing keeps the nearest surface of each share: a blended one
                // (shading/blend.h) needs what is behind it, in another share.
                bool blended = false;
                for (const Material& m : file.scene.materials) blended = blended || m.alphaMode == AlphaMode::Blend;
                for (const MeshInstance& inst : file.scene.meshes)
                    if (inst.mesh)
                        for (const Material& m : inst.mesh->materials) blended = blended || m.alphaMode == AlphaMode::Blend;
                if (blended)
                    throw Error("--distribute sort-last composites by depth; blended materials (opacity below 1, "
                                "alpha_mode blend) need what is behind them: use --distribute tiles or frames");
            }
            if (job.mode != Mode::Frames && job.orbit > 0)
                throw Error(std::string("--orbit with --distribute ") + modeName(job.mode) +
                            ": distribute the frames of an orbit with --distribute frames");
        });
        const RenderSettings settings = file.settings;
        ThreadPool pool(settings.threads);
        std::optional<SceneAccel> accel;
        auto renderWhole = [&](const RenderSettings& st) {
            return accel ? renderRaycast(*accel, st, pool) : renderRaster(file.scene, st, pool);
        };
        std::size_t triangles = 0, geometryBytes = 0;
        double renderMs = 0;
        CompositeTimes times;
        std::size_t sent = 0;

        if (job.mode == Mode::Frames) {
            if (file.renderer == RendererKind::Raycast) session.step([&] { accel.emplace(file.scene, pool, bvhOptionsFor(settings)); });
            const Camera start = file.scene.camera;
            // The frames: of --orbit N, or one per camera of the scene file's list.
            const int frames = job.orbit > 0 ? job.orbit : int(file.cameras.size());
            auto cameraOf = [&](int i) { return job.orbit > 0 ? job.orbitCamera(start, i) : file.cameras[std::size_t(i)]; };
            // In rounds of one frame per process, each round agreed before the next, so that a
            // failure stops every process within a frame (the frames written stay, whole).
            for (int round = 0; round * N < frames; ++round) {
                const int frame = round * N + rank;
                Framebuffer fb;
                session.step([&] {
                    failOnPurpose(rank, "render");
                    if (frame >= frames) return;
                    file.scene.camera = cameraOf(frame);
                    const Clock::time_point t = Clock::now();
                    fb = renderWhole(settings);
                    renderMs += msSince(t);
                });
                session.step([&] {
                    if (frame < frames) job.write(fb, frame, file.scene.camera);
                });
            }
            for (const auto& m : file.scene.meshes) triangles += m.mesh ? m.mesh->triangleCount() : 0;
            geometryBytes = meshBytes(file.scene);
        } else if (job.mode == Mode::Tiles) {
            RenderSettings mine = settings;
            mine.tileMask = tileMaskOf(rank, N, settings.width, settings.height);
            Framebuffer part;
            session.step([&] {
                failOnPurpose(rank, "render");
                if (file.renderer == RendererKind::Raycast) accel.emplace(file.scene, pool, bvhOptionsFor(settings));
                const Clock::time_point t = Clock::now();
                part = renderWhole(mine);
                renderMs = msSince(t);
            });
            for (const auto& m : file.scene.meshes) triangles += m.mesh ? m.mesh->triangleCount() : 0;
            geometryBytes = meshBytes(file.scene);
            Framebuffer whole;
            session.resetBytesSent();
            session.barrier();
            session.step([&] {
                const Clock::time_point t = Clock::now();
                whole = gatherTiles(session, part, settings);
                times.gatherMs = msSince(t);
            });
            sent = session.bytesSent();
            session.step([&] {
                if (rank == 0) job.write(whole, -1, file.scene.camera);
            });
        } else {
            // Sort-last: this process's share of the drawing order; the rest is dropped.
            Scene share, overlay;
            bool hasOverlay = false;
            const bool raycast = file.renderer == RendererKind::Raycast;
            session.step([&] {
                Scene drawn = std::move(file.scene);  // dropped at the end of this step, but for the share
                // (The ray caster draws no lines: nothing to draw over its composite.)
                hasOverlay = !raycast && sortLastRefusal(drawn, settings).has_value();
                if (hasOverlay) {
                    overlay = linesOnly(drawn);
                    drawn.polylines.clear();
                    drawn.curves.clear();
                }
                // loadScene cut the meshes to this process's share and kept the rest whole.
                PRISM_CHECK(file.share);
                share = std::move(drawn);
                if (!file.share->analytic) {
                    share.spheres.clear();
                    share.planes.clear();
                    share.polylines.clear();
                    share.curves.clear();
                }
                for (const MeshInstance& m : share.meshes) triangles += m.mesh ? m.mesh->triangleCount() : 0;
                if (!raycast)  // the rasterizer's spheres and planes are triangles, the ray caster's exact
                    for (const MeshInstance& m : tessellateAnalytic(share)) triangles += m.mesh->triangleCount();
                geometryBytes = meshBytes(share);
                if (job.maxTriangles && triangles > job.maxTriangles)
                    throw Error("its share of " + std::to_string(triangles) + " triangles is over --max-triangles " +
                                std::to_string(job.maxTriangles) + " (more processes make the shares smaller)");
            });
            SampleBuffer samples;
            RaySampleBuffer raySamples;
            session.step([&] {
                failOnPurpose(rank, "render");
                const Clock::time_point t = Clock::now();
                if (raycast) raySamples = renderRaycastSamples(SceneAccel(share, pool, bvhOptionsFor(settings)), settings, pool);
                else samples = raster::renderRasterSamples(share, settings, pool);
                renderMs = msSince(t);
            });
            Framebuffer whole;
            session.resetBytesSent();
            session.barrier();  // the compositing starts when every share is drawn (and its time is its own)
            session.step([&] {
                const bool gather = std::getenv("PRISM_COMPOSITE") && std::string(std::getenv("PRISM_COMPOSITE")) == "gather";
                const Scene* over = hasOverlay ? &overlay : nullptr;
                if (raycast)
                    whole = gather ? compositeGather(session, raySamples, &times) : compositeBinarySwap(session, raySamples, &times);
                else
                    whole = gather ? compositeGather(session, samples, over, settings, pool, &times)
                                   : compositeBinarySwap(session, samples, over, settings, pool, &times);
            });
            sent = session.bytesSent();
            session.step([&] {
                if (rank == 0) job.write(whole, -1, share.camera);
            });
        }

        if (job.stats) {
            const std::vector<double> tri = session.gather(double(triangles));
            const std::vector<double> peak = session.gather(double(peakResidentBytes()));
            const std::vector<double> geometry = session.gather(double(geometryBytes));
            const std::vector<double> rms = session.gather(renderMs);
            const std::vector<double> cms = session.gather(times.compositeMs);
            const std::vector<double> gms = session.gather(times.gatherMs);
            const std::vector<double> wms = session.gather(times.workMs);
            const std::vector<double> bytes = session.gather(double(sent));
            const std::vector<double> ranges = session.gather(file.share && file.share->ranges ? 1.0 : 0.0);
            if (rank == 0)
                for (int r = 0; r < N; ++r)
                    std::printf("rank=%d mode=%s triangles=%.0f read=%s geometry_mib=%.1f peak_rss_mib=%.1f render_ms=%.3f "
                                "composite_ms=%.3f composite_cpu_ms=%.3f gather_ms=%.3f bytes_sent=%.0f\n",
                                r, modeName(job.mode), tri[std::size_t(r)], ranges[std::size_t(r)] > 0 ? "ranges" : "whole", geometry[std::size_t(r)] / (1024.0 * 1024.0),
                                peak[std::size_t(r)] / (1024.0 * 1024.0),
                                rms[std::size_t(r)], cms[std::size_t(r)], wms[std::size_t(r)], gms[std::size_t(r)],
                                bytes[std::size_t(r)]);
        }
        return 0;
    } catch (const RankError& e) {
        if (rank == 0) std::fprintf(stderr, "prism render: error: %s\n", e.what());
        return 1;
    }
}

}  // namespace prism::cli
