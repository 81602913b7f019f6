// tests/support/raster_reference.h -- test oracles and scene builders for the rasterizer tests.
//
// The reference rasterizer is tinyrenderer-style: for every pixel of a triangle's bounding box,
// evaluate the three edge functions from scratch and test the centre. It shares nothing with
// src/raster/ except the conventions written in prism/raster/limits.h (1/256 snapping, pixel
// centres, the top-left rule), so agreement is evidence that the tiled, incremental,
// block-accelerated rasterizer implements them.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "prism/scene/scene.h"

namespace prism::test {

/// A screen triangle for the reference: window x, y (pixels), window depth z, a colour.
struct RefTriangle {
    Vec3 p[3];
    std::uint32_t color = 0xffffffffu;
};

/// How many triangles cover each pixel centre (index y * width + x), no depth test.
std::vector<int> referenceCoverage(const std::vector<RefTriangle>& tris, int width, int height);

/// A z-buffer (GL_LESS) render of the triangles with constant colours, both windings drawn.
struct RefImage {
    std::vector<std::uint32_t> color;
    std::vector<float> depth;
};
RefImage referenceRender(const std::vector<RefTriangle>& tris, int width, int height, std::uint32_t clear);

/// An orthographic camera for which world (x, y) is window (x, y) in pixels and world z = 0
/// has window depth 0.5 (eye at z = 1, near 0, far 2): tests place triangles in pixels.
Camera screenCamera(int width, int height);

/// A mesh of loose triangles (3 positions each), no normals.
std::shared_ptr<Mesh> meshOfTriangles(const std::vector<Vec3>& corners);

/// A UV sphere with `stacks` x `slices` quads (2 triangles each), unit normals, CCW outside.
std::shared_ptr<Mesh> uvSphere(int stacks, int slices, float radius = 1.0f);

/// One instance of the mesh with the identity model matrix and material 0.
MeshInstance instanceOf(std::shared_ptr<const Mesh> mesh);

}  // namespace prism::test
