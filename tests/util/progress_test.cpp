#include <gtest/gtest.h>

#include "prism/raster/renderer.h"
#include "prism/raycast/raycaster.h"
#include "prism/scene/demo.h"

using namespace prism;

TEST(Progress, BothRenderersCountEveryTileAndTheImageIsUnchanged) {
    const SceneFile demo = demoSceneFile();
    RenderSettings s = demo.settings;
    s.width = 200;
    s.height = 120;
    ThreadPool pool(2);
    const Framebuffer plain = renderRaster(demo.scene, s, pool);
    Progress p;
    s.progress = &p;
    const Framebuffer counted = renderRaster(demo.scene, s, pool);
    EXPECT_GT(p.total.load(), 0);
    EXPECT_EQ(p.done.load(), p.total.load());
    EXPECT_EQ(plain.color, counted.color);
    const long long afterRaster = p.total;
    renderRaycast(demo.scene, s, pool);
    EXPECT_GT(p.total.load(), afterRaster);
    EXPECT_EQ(p.done.load(), p.total.load());
}
