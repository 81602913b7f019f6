// libFuzzer target: texture images (PNG, JPEG, anything stb_image reads) through readImage,
// then Texture::fromImage, which builds the mipmap chain.
#include "fuzz_common.h"
#include "prism/image/image_io.h"
#include "prism/shading/texture.h"
#include "prism/util/error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace prism::fuzz;
    const std::string path = writeInput("input.img", data, size);
    try {
        const prism::Image8 img = prism::readImage(path);
        if (img.pixels.size() != std::size_t(img.width) * std::size_t(img.height)) std::abort();
        (void)prism::Texture::fromImage(img);
    } catch (const prism::Error&) {
    }
    return 0;
}
