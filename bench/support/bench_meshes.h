// bench/support/bench_meshes.h -- the meshes and scenes the benchmarks draw, shared by the
// micro-benchmarks and the scene benchmark so both measure the same inputs.
//
//  - bumpySphere(n): a closed UV sphere of about n triangles, radius 1 + 0.05 sin(7 theta)
//    sin(5 phi), with smooth vertex normals: the generated 100k / 1M / 4M meshes.
//  - the Stanford bunny from the npm package `bunny` (a JS module of positions and cells),
//    converted to build/assets/bunny.ply on first use and then read with prism's PLY importer.
//  - the assimp-testmodels files under /usr/share/assimp/models.
//  - benchScene(mesh): the mesh fitted to the view, one attenuated point light, one material
//    with a specular highlight: what both prism and the OSMesa reference draw.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "prism/geometry/mesh.h"
#include "prism/scene/scene.h"

namespace prism::bench {

/// A closed bumpy UV sphere with about `triangles` triangles (exactly 2 s (k - 1) for s slices,
/// k stacks, s = 2 k), unit-ish radius, counter-clockwise outside, smooth normals.
Mesh bumpySphere(std::size_t triangles);

/// A square of 2 triangles per quad in the z = 0 plane, [-1, 1]^2, normal +z: the fill-bound
/// scene's mesh (`quads` x `quads` quads).
Mesh flatQuad(int quads = 1);

/// The Stanford bunny, or nothing (with `why` set) when the npm package is not installed.
/// Looks for <binaryDir>/assets/node_modules/bunny/index.js; writes <binaryDir>/assets/bunny.ply.
std::optional<Mesh> loadBunny(const std::string& binaryDir, std::string* why = nullptr);

/// A model file through prism's importer (loadMesh), or nothing (with `why` set) on an error.
std::optional<Mesh> loadModel(const std::string& path, std::string* why = nullptr);

/// The scene the benchmarks draw: the mesh centred at the origin and scaled so the sphere around
/// its bounding box has radius 1, seen from +z so that sphere fills ~95% of the image height
/// (fovy 40; a round mesh itself covers less, ~12% of the pixels for the spheres), one point
/// light above-right of the camera with linear and quadratic attenuation, a grey material with
/// a white highlight (shininess 32), back-face culling.
Scene benchScene(std::shared_ptr<const Mesh> mesh);

/// The fill-bound scene: a few screen-filling triangles (flatQuad) in front of the camera, lit
/// by the same light, so per-pixel cost dominates.
Scene fillScene(int quads = 2);

/// Bytes the mesh's arrays hold (positions, normals, uvs, colours, indices).
std::size_t meshBytes(const Mesh& mesh);

}  // namespace prism::bench
