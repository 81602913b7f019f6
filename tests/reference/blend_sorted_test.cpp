// Sorted blending (TransparencyMode::Sorted) against OpenGL: prism draws blendScene's panes,
// given out of order, back to front by itself; OSMesa is given them already in that order
// (blendSceneSorted) with glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA). The same picture
// (PSNR >= 40 dB), and not the picture of the scene order (which unsorted blending gives).
#include <gtest/gtest.h>

#include <cstdio>

#include "prism/raster/renderer.h"
#include "reference/blend_scenes.h"
#include "reference/differential_scenes.h"
#include "support/image_compare.h"
#include "support/osmesa_reference.h"

using namespace prism;
using namespace prism::test;

TEST(BlendSorted, RasterMatchesOpenGLDrawingTheSortedOrder) {
    if (!osmesaAvailable()) GTEST_SKIP() << "OSMesa is not available";
    for (int samples : {1, 4}) {
        RenderSettings rs = differentialSettings();
        rs.samples = samples;
        ThreadPool pool(rs.threads);
        const Framebuffer prismFb = renderRaster(blendScene(), rs, pool);
        const Framebuffer glSorted = renderOsmesa(blendSceneSorted(), rs);
        const Framebuffer glSceneOrder = renderOsmesa(blendScene(), rs);
        const Rgba8 background = toRgba8(blendScene().background);
        const ImageDiff sorted = compare(prismFb, glSorted, background, 1e-4);
        const ImageDiff unsorted = compare(prismFb, glSceneOrder, background, 1e-4);
        const std::string picture =
            writeComparison("diff_blend_sorted" + std::to_string(samples), prismFb, glSorted, background);
        std::printf("[ reference ] blend_sorted (%d sample%s)  %s\n", samples, samples > 1 ? "s" : "",
                    sorted.summary().c_str());
        std::printf("[ reference ]   against GL's scene order: psnr=%.1f dB\n", unsorted.psnr);
        EXPECT_GE(sorted.psnr, 40) << sorted.summary() << "\n  see " << picture;
        EXPECT_LE(double(sorted.coverageMismatches), 1e-3 * double(sorted.pixels()));
        // The order matters in this scene: the scene order is another picture.
        EXPECT_LT(unsorted.psnr, 35) << unsorted.summary();
    }
}
