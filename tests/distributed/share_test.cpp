// The work split and compositing of distributed rendering, with the processes simulated in one
// program: each share rendered alone, the images composited as the MPI driver composites them
// (binary swap by its plan, or in order), the result compared byte for byte with the
// single-process render. (tests/distributed/mpi_render.sh runs the real thing under mpirun.)
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <type_traits>

#include "prism/distributed/share.h"
#include "prism/geometry/primitives.h"
#include "prism/prism.h"
#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/demo.h"
#include "prism/scene/primitive_ids.h"
#include "prism/scene/scene_file.h"
#include "support/same_bytes.h"

namespace prism {
namespace {

using namespace distributed;

/// Two spheres, a mesh with a duplicated (equally deep) run of triangles of another colour, a
/// quad of the same depth as that run in a later mesh, a plane, an analytic sphere and an
/// aliased polyline: ties between shares and inside one mesh, objects of every kind.
Scene tieScene() {
    Scene s;
    s.camera.eye = {0, 1, 6};
    s.camera.target = {0, 0, 0};
    s.lights.push_back(pointLight({3, 4, 5}));
    s.materials = {Material{}, Material{.diffuse = {0.9f, 0.2f, 0.1f}}, Material{.diffuse = {0.1f, 0.3f, 0.9f}}};
    auto sphere = std::make_shared<Mesh>(uvSphere(1.0f, 24, 12));
    MeshInstance a;
    a.mesh = sphere;
    a.model = translate(Vec3(-1.2f, 0, 0));
    a.material = 1;
    s.meshes.push_back(a);
    // A grid of quads, then the same quads again (same depths, later in the order).
    Mesh grid = plane(1.0f, 1, 8);
    const std::size_t nv = grid.positions.size(), ni = grid.indices.size();
    grid.positions.insert(grid.positions.end(), grid.positions.begin(), grid.positions.begin() + std::ptrdiff_t(nv));
    grid.normals.insert(grid.normals.end(), grid.normals.begin(), grid.normals.begin() + std::ptrdiff_t(nv));
    if (!grid.uvs.empty()) grid.uvs.insert(grid.uvs.end(), grid.uvs.begin(), grid.uvs.begin() + std::ptrdiff_t(nv));
    for (std::size_t k = 0; k < ni; ++k) grid.indices.push_back(grid.indices[k] + std::uint32_t(nv));
    grid.materialIds.assign(grid.triangleCount(), 0);
    grid.materials = {Material{.diffuse = {0.2f, 0.9f, 0.2f}}, Material{.diffuse = {0.9f, 0.9f, 0.2f}}};
    std::fill(grid.materialIds.begin() + std::ptrdiff_t(ni / 3), grid.materialIds.end(), 1);
    MeshInstance g;
    g.mesh = std::make_shared<Mesh>(grid);
    g.model = translate(Vec3(0.8f, 0.2f, 0.5f)) * rotate(70.0f, Vec3(1, 0, 0));
    s.meshes.push_back(g);
    MeshInstance again = g;  // the same grid once more: ties with the whole of the first
    again.mesh = std::make_shared<Mesh>(plane(1.0f, 1, 8));
    again.material = 2;
    s.meshes.push_back(again);
    MeshInstance b = a;
    b.model = translate(Vec3(1.5f, -0.3f, -1.0f));
    b.material = 2;
    s.meshes.push_back(b);
    s.spheres.push_back({{0, -0.5f, -2}, 0.8f, 1});
    s.planes.push_back({{0, -1.2f, 0}, {0, 1, 0}, 4.0f, 0});
    s.polylines.push_back({{{-2, -1, 0.5f}, {2, 1.5f, 0.5f}}, {1, 1, 0}, 2});
    return s;
}

RenderSettings settingsOf(int samples, bool aovs) {
    RenderSettings st;
    st.width = 150;
    st.height = 110;  // not whole tiles
    st.samples = samples;
    st.threads = 2;
    st.wantDistance = st.wantNormal = st.wantUv = st.wantTriangleId = aovs;
    return st;
}

/// Binary swap over the shares' sample buffers (the rasterizer's or the ray caster's), as the
/// MPI driver runs it (binarySwapPlan), the owners' regions resolved and assembled; `overlay`
/// drawn over the composite first.
template <typename Buffer>
Framebuffer binarySwap(std::vector<Buffer> buf, const Scene* overlay, const RenderSettings& st, ThreadPool& pool) {
    const int N = int(buf.size());
    const std::size_t pixels = std::size_t(buf[0].width) * std::size_t(buf[0].height), S = std::size_t(buf[0].samples);
    std::vector<SwapPlan> plans;
    for (int r = 0; r < N; ++r) plans.push_back(binarySwapPlan(r, N, pixels));
    for (int r = 0; r < N; ++r)
        if (plans[std::size_t(r)].fold >= 0 && plans[std::size_t(r)].fold < r) {
            std::vector<std::byte> msg;
            packSamples(buf[std::size_t(r)], 0, pixels * S, msg);
            const std::size_t used = compositePacked(buf[std::size_t(plans[std::size_t(r)].fold)], 0, pixels * S, msg.data(), false);
            EXPECT_EQ(used, msg.size());
        }
    const std::size_t rounds = plans[0].steps.size();
    for (std::size_t k = 0; k < rounds; ++k) {
        std::vector<std::vector<std::byte>> sent{std::size_t(N)};
        for (int r = 0; r < N; ++r)
            if (plans[std::size_t(r)].active) {
                const SwapStep& s = plans[std::size_t(r)].steps[k];
                packSamples(buf[std::size_t(r)], s.sendBegin * S, s.sendEnd * S, sent[std::size_t(r)]);
            }
        for (int r = 0; r < N; ++r)
            if (plans[std::size_t(r)].active) {
                const SwapStep& s = plans[std::size_t(r)].steps[k];
                const SwapStep& back = plans[std::size_t(s.partner)].steps[k];
                EXPECT_EQ(back.partner, r);
                EXPECT_EQ(back.sendBegin, s.keepBegin);
                EXPECT_EQ(back.sendEnd, s.keepEnd);
                compositePacked(buf[std::size_t(r)], s.keepBegin * S, s.keepEnd * S, sent[std::size_t(s.partner)].data(),
                                s.partnerIsEarlier);
            }
    }
    // The regions cover the image once.
    Buffer whole = buf[0];
    std::size_t covered = 0;
    for (int r = 0; r < N; ++r) {
        const SwapPlan& p = plans[std::size_t(r)];
        if (p.ownEnd == p.ownBegin) continue;
        std::vector<std::byte> msg;
        packSamples(buf[std::size_t(r)], p.ownBegin * S, p.ownEnd * S, msg);
        EXPECT_EQ(unpackSamples(whole, p.ownBegin * S, p.ownEnd * S, msg.data()), msg.size());
        covered += p.ownEnd - p.ownBegin;
    }
    EXPECT_EQ(covered, pixels);
    if constexpr (std::is_same_v<Buffer, RaySampleBuffer>) {
        EXPECT_EQ(overlay, nullptr);
        return resolveRaySamples(whole);
    } else {
        if (overlay) raster::renderRasterSamplesOver(*overlay, st, pool, whole);
        return raster::resolveSamples(whole);
    }
}

/// The scene without its polylines and curves, and a scene of them alone (the overlay).
std::pair<Scene, Scene> splitOverlay(const Scene& scene) {
    Scene base = scene, lines = scene;
    base.polylines.clear();
    base.curves.clear();
    lines.meshes.clear();
    lines.spheres.clear();
    lines.planes.clear();
    return {base, lines};
}

void expectSortLastSame(const Scene& scene, const RenderSettings& st, int ranks, std::size_t minSplit, bool overlay) {
    ThreadPool pool(2);
    const Framebuffer single = renderRaster(scene, st, pool);
    const auto [base, lines] = splitOverlay(scene);
    const Scene& drawn = overlay ? base : scene;
    std::vector<SampleBuffer> buf;
    for (const Share& sh : splitShares(meshTriangleCounts(drawn), ranks, minSplit))
        buf.push_back(raster::renderRasterSamples(shareScene(drawn, sh), st, pool));
    SCOPED_TRACE("ranks " + std::to_string(ranks) + " samples " + std::to_string(st.samples));
    test::expectSameFramebuffer(binarySwap(std::move(buf), overlay ? &lines : nullptr, st, pool), single);
}

TEST(SortLast, BinarySwapGivesTheSingleProcessBytesAtAnyRankCount) {
    const Scene scene = tieScene();
    for (int ranks : {1, 2, 3, 4, 5, 7, 8}) expectSortLastSame(scene, settingsOf(1, true), ranks, 1, false);
}

TEST(SortLast, MultisampledSamplesAreCompositedBeforeTheResolve) {
    const Scene scene = tieScene();
    for (int samples : {2, 4, 8})
        for (int ranks : {2, 3}) expectSortLastSame(scene, settingsOf(samples, true), ranks, 1, false);
}

TEST(SortLast, WholeObjectSharesAndEmptyShares) {
    const Scene scene = tieScene();  // 4 meshes; 6 ranks: some shares are empty
    const auto shares = splitShares(meshTriangleCounts(scene), 6, kMinSplitTriangles);
    EXPECT_TRUE(std::any_of(shares.begin(), shares.end(), [](const Share& s) { return s.triangles() == 0; }));
    expectSortLastSame(scene, settingsOf(4, true), 6, kMinSplitTriangles, false);
}

TEST(SortLast, AntialiasedCurvesOfTheDemoAreDrawnOverTheComposite) {
    SceneFile demo = demoSceneFile();
    EXPECT_TRUE(sortLastRefusal(demo.scene, demo.settings).has_value());  // composited alone, they would differ
    RenderSettings st = settingsOf(1, true);
    st.width = 200;
    st.height = 150;
    expectSortLastSame(demo.scene, st, 3, 1, true);
    st.samples = 4;
    expectSortLastSame(demo.scene, st, 4, 1000, true);
}

void expectRaySortLastSame(const Scene& scene, const RenderSettings& st, int ranks, std::size_t minSplit) {
    ThreadPool pool(2);
    const Framebuffer single = renderRaycast(scene, st, pool);
    std::vector<RaySampleBuffer> buf;
    for (const Share& sh : splitShares(meshTriangleCounts(scene), ranks, minSplit)) {
        const Scene part = shareScene(scene, sh);
        buf.push_back(renderRaycastSamples(SceneAccel(part, pool), st, pool));
    }
    SCOPED_TRACE("ray caster, ranks " + std::to_string(ranks) + " samples " + std::to_string(st.samples));
    test::expectSameFramebuffer(binarySwap(std::move(buf), nullptr, st, pool), single);
}

TEST(SortLast, RayCasterSharesCompositeToTheSingleProcessBytes) {
    // The tie scene's duplicated grids hit at equal t inside one share and across shares; the
    // ray caster keeps the later triangle of the drawing order in any BVH, so does the composite.
    const Scene scene = tieScene();
    for (int ranks : {2, 3, 5, 8}) expectRaySortLastSame(scene, settingsOf(1, true), ranks, 1);
    expectRaySortLastSame(scene, settingsOf(4, true), 3, 1);
    expectRaySortLastSame(scene, settingsOf(1, false), 6, kMinSplitTriangles);  // whole meshes, empty shares
}

TEST(SortLast, RayCasterTiesGoToTheLaterRange) {
    RaySampleBuffer b;
    b.width = 2;
    b.height = 1;
    b.t = {2.0f, 2.0f};
    b.color = {Vec3(1, 0, 0), Vec3(1, 0, 0)};
    b.depth = {0.5f, 0.5f};
    RaySampleBuffer other = b;
    other.t = {2.0f, 1.0f};
    other.color = {Vec3(0, 1, 0), Vec3(0, 0, 1)};
    std::vector<std::byte> msg;
    packSamples(other, 0, 2, msg);
    EXPECT_EQ(msg.size(), 2 * SampleLayout::of(other).bytesPerSample());
    RaySampleBuffer later = b, earlier = b;
    EXPECT_EQ(compositePacked(later, 0, 2, msg.data(), false), msg.size());
    compositePacked(earlier, 0, 2, msg.data(), true);
    EXPECT_EQ(later.color, (std::vector<Vec3>{Vec3(0, 1, 0), Vec3(0, 0, 1)}));
    EXPECT_EQ(earlier.color, (std::vector<Vec3>{Vec3(1, 0, 0), Vec3(0, 0, 1)}));
    EXPECT_EQ(earlier.t, (std::vector<float>{2.0f, 1.0f}));
}

TEST(SortLast, TiesGoToTheEarlierRange) {
    // Packed samples equally near: taken only from an earlier range.
    SampleBuffer b;
    b.width = 2;
    b.height = 1;
    b.color = {1, 2};
    b.depth = {0.5f, 0.5f};
    SampleBuffer other = b;
    other.color = {7, 8};
    other.depth = {0.5f, 0.25f};
    std::vector<std::byte> msg;
    packSamples(other, 0, 2, msg);
    SampleBuffer later = b, earlier = b;
    compositePacked(later, 0, 2, msg.data(), false);
    compositePacked(earlier, 0, 2, msg.data(), true);
    EXPECT_EQ(later.color, (std::vector<Rgba8>{1, 8}));
    EXPECT_EQ(earlier.color, (std::vector<Rgba8>{7, 8}));
    EXPECT_EQ(later.depth, (std::vector<float>{0.5f, 0.25f}));
}

TEST(Split, SharesCoverTheOrderOnceAndKeepSmallMeshesWhole) {
    const std::vector<std::size_t> counts{100, 5000, 10, 20000, 0, 7};
    const std::size_t total = std::accumulate(counts.begin(), counts.end(), std::size_t(0));
    for (int ranks = 1; ranks <= 9; ++ranks) {
        const auto shares = splitShares(counts, ranks, 1000);
        ASSERT_EQ(int(shares.size()), ranks);
        EXPECT_EQ(shares.front().begin, 0u);
        EXPECT_EQ(shares.back().end, total);
        for (int r = 0; r < ranks; ++r) {
            EXPECT_EQ(shares[std::size_t(r)].analytic, r == ranks - 1);
            if (r) {
                EXPECT_EQ(shares[std::size_t(r)].begin, shares[std::size_t(r) - 1].end);
            }
            // No cut inside the meshes of 100, 10 and 7 triangles.
            for (std::size_t cut : {shares[std::size_t(r)].begin})
                EXPECT_TRUE(!(cut > 0 && cut < 100) && !(cut > 5100 && cut < 5110) && !(cut > total - 7 && cut < total));
        }
    }
    // The large meshes are cut near the even split.
    const auto four = splitShares(counts, 4, 1000);
    EXPECT_EQ(four[2].begin, total / 2);
    EXPECT_EQ(splitShares(counts, 100, 1000).size(), 100u);
}

TEST(Split, ShareScenesKeepTheGlobalIds) {
    const Scene scene = tieScene();
    const PrimitiveIds whole = primitiveIds(scene);
    const auto shares = splitShares(meshTriangleCounts(scene), 3, 1);
    std::int64_t next = 0;
    for (const Share& sh : shares) {
        const Scene part = shareScene(scene, sh);
        const PrimitiveIds ids = primitiveIds(part);
        if (!part.meshes.empty()) {
            EXPECT_EQ(ids.firstOfMesh.front(), std::int64_t(sh.begin));
        }
        std::size_t n = 0;
        for (const MeshInstance& m : part.meshes) n += m.mesh->triangleCount();
        EXPECT_EQ(n, sh.triangles());
        next += std::int64_t(n);
        if (sh.analytic) {
            EXPECT_EQ(ids.firstSphere, whole.firstSphere);
            EXPECT_EQ(ids.firstPlane, whole.firstPlane);
            EXPECT_EQ(part.polylines.size(), 1u);
        } else {
            EXPECT_TRUE(part.spheres.empty() && part.planes.empty() && part.polylines.empty());
        }
    }
    EXPECT_EQ(next, whole.firstSphere);
}

TEST(Samples, ResolvedSamplesAreTheRenderersFramebuffer) {
    const Scene scene = tieScene();
    ThreadPool pool(2);
    for (int samples : {1, 2, 4, 8}) {
        const RenderSettings st = settingsOf(samples, true);
        const raster::SampleBuffer sb = raster::renderRasterSamples(scene, st, pool);
        EXPECT_EQ(sb.size(), std::size_t(st.width) * std::size_t(st.height) * std::size_t(samples));
        test::expectSameFramebuffer(raster::resolveSamples(sb), renderRaster(scene, st, pool));
    }
}

TEST(Samples, ResolvedRaySamplesAreTheRayCastersFramebuffer) {
    const Scene scene = tieScene();
    ThreadPool pool(3);
    const SceneAccel accel(scene, pool);
    for (const auto& [samples, aovs] : {std::pair{1, true}, std::pair{4, true}, std::pair{5, false}}) {
        SCOPED_TRACE("samples " + std::to_string(samples) + (aovs ? " with AOVs" : ""));
        const RenderSettings st = settingsOf(samples, aovs);
        test::expectSameFramebuffer(resolveRaySamples(renderRaycastSamples(accel, st, pool)), renderRaycast(accel, st, pool));
    }
}

TEST(Samples, DrawingOverSamplesOfTheWrongShapeIsAnError) {
    const Scene scene = tieScene();
    ThreadPool pool(1);
    RenderSettings st = settingsOf(4, false);
    raster::SampleBuffer sb = raster::renderRasterSamples(scene, st, pool);
    st.wantNormal = true;
    EXPECT_THROW(raster::renderRasterSamplesOver(scene, st, pool, sb), Error);
}

/// The tiles of each rank rendered with its mask, gathered into one image.
template <typename Render>
void expectTilesSame(const RenderSettings& st, int ranks, Render render, const Rgba8 background) {
    const Framebuffer single = render(st);
    Framebuffer gathered = single;
    std::fill(gathered.color.begin(), gathered.color.end(), 0u);
    std::size_t pixels = 0;
    for (int r = 0; r < ranks; ++r) {
        RenderSettings mine = st;
        mine.tileMask = tileMaskOf(r, ranks, st.width, st.height);
        const Framebuffer part = render(mine);
        std::vector<std::uint8_t> drawn(single.color.size(), 0);
        for (const PixelRect& t : tilesOf(mine.tileMask, st.width, st.height))
            for (int y = t.y0; y < t.y1; ++y) {
                std::vector<std::byte> row;
                packPixels(part, part.index(t.x0, y), part.index(t.x1, y), row);
                EXPECT_EQ(unpackPixels(gathered, gathered.index(t.x0, y), gathered.index(t.x1, y), row.data()), row.size());
                for (int x = t.x0; x < t.x1; ++x) drawn[part.index(x, y)] = 1;
                pixels += std::size_t(t.x1 - t.x0);
            }
        // Outside its tiles a rank's image is cleared.
        for (std::size_t i = 0; i < drawn.size(); ++i)
            if (!drawn[i]) {
                ASSERT_EQ(part.color[i], background);
                ASSERT_EQ(part.depth[i], 1.0f);
            }
    }
    EXPECT_EQ(pixels, single.color.size());
    test::expectSameFramebuffer(gathered, single);
}

TEST(Tiles, MaskedRendersGatherToTheSingleProcessBytes) {
    const Scene scene = tieScene();
    ThreadPool pool(2);
    const Rgba8 bg = toRgba8(scene.background);
    for (int samples : {1, 4})
        for (int ranks : {1, 2, 3, 5}) {
            SCOPED_TRACE("raster ranks " + std::to_string(ranks));
            expectTilesSame(settingsOf(samples, true), ranks, [&](const RenderSettings& s) { return renderRaster(scene, s, pool); }, bg);
        }
    const SceneAccel accel(scene, pool);
    RenderSettings st = settingsOf(1, true);
    st.shadows = true;
    st.bounces = 2;
    for (int ranks : {2, 3}) {
        SCOPED_TRACE("raycast ranks " + std::to_string(ranks));
        expectTilesSame(st, ranks, [&](const RenderSettings& s) { return renderRaycast(accel, s, pool); }, bg);
    }
}

TEST(Tiles, AMaskOfTheWrongSizeIsAnError) {
    const Scene scene = tieScene();
    ThreadPool pool(1);
    RenderSettings st = settingsOf(1, false);
    st.tileMask.assign(3, 1);  // 150 x 110 has 3 x 2 tiles
    EXPECT_THROW(renderRaster(scene, st, pool), Error);
    EXPECT_THROW(renderRaycast(scene, st, pool), Error);
    EXPECT_EQ(regionTileCount(150, 110), 6u);
}

TEST(Frames, EveryFrameToOneRank) {
    for (int ranks = 1; ranks <= 5; ++ranks) {
        std::vector<int> seen;
        for (int r = 0; r < ranks; ++r)
            for (int f : framesOf(r, ranks, 7)) seen.push_back(f);
        std::sort(seen.begin(), seen.end());
        EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3, 4, 5, 6}));
    }
    EXPECT_EQ(modeFromName("sort-last"), Mode::SortLast);
    EXPECT_EQ(modeFromName("frames"), Mode::Frames);
    EXPECT_FALSE(modeFromName("sortlast").has_value());
}

}  // namespace
}  // namespace prism
