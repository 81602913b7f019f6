// The implementations of Debian's header-only libraries, which the native build links from
// Debian's shared libraries (libstb, libtinyobjloader) and the wasm build compiles here.
#define STB_IMAGE_IMPLEMENTATION
#define STB_IMAGE_WRITE_IMPLEMENTATION
#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
