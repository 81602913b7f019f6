// prism_bench_osmesa_render FILE OUT.png WIDTH HEIGHT -- the OpenGL reference of the e2e
// benchmark (bench/e2e.py): a whole process that loads a model, draws it with Mesa's llvmpipe
// through OSMesa and legacy fixed-function GL (tests/support/osmesa_reference.h: the same
// camera, light and material as `prism render FILE`), reads the pixels back and writes a PNG
// with stb_image_write, as a minimal headless OpenGL program would. It reads the model with
// prism's loader (prism::loadScene), so the comparison is of everything after the parse.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <stb/stb_image_write.h>

#include "prism/prism.h"
#include "support/osmesa_reference.h"

int main(int argc, char** argv) {
    if (argc != 5) {
        std::fprintf(stderr, "usage: %s FILE OUT.png WIDTH HEIGHT\n", argv[0]);
        return 2;
    }
    try {
        prism::SceneRequest request;
        request.input = argv[1];
        request.width = std::atoi(argv[3]);
        request.height = std::atoi(argv[4]);
        const prism::SceneFile file = prism::loadScene(request);
        prism::test::OsmesaOptions options;
        options.readDepth = false;
        const prism::Framebuffer fb = prism::test::renderOsmesa(file.scene, file.settings, options);
        const prism::Image8 img = prism::toImage(fb);
        std::vector<unsigned char> rgb(img.pixels.size() * 3);
        for (std::size_t i = 0; i < img.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) rgb[3 * i + std::size_t(c)] = prism::channel(img.pixels[i], c);
        if (!stbi_write_png(argv[2], img.width, img.height, 3, rgb.data(), img.width * 3)) {
            std::fprintf(stderr, "%s: could not write\n", argv[2]);
            return 1;
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
