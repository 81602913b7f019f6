// prism/raster/limits.h -- every number the rasterizer depends on, with its reason, and the
// conventions it follows (as llvmpipe's lp_limits.h and MOC's header block do).
//
// Conventions:
//  - Window coordinates as OpenGL: x right, y UP, pixel (x, y) covers [x, x+1) x [y, y+1) and is
//    sampled at its centre (x + 0.5, y + 0.5). Framebuffer row y is window y.
//  - Window depth z_w = (z_ndc + 1) / 2 in [0, 1]; the depth test is GL_LESS; depth clears to 1.
//  - Front faces wind counter-clockwise in window space (glFrontFace(GL_CCW)).
//  - Fill rule: a sample exactly on an edge belongs to the triangle for which that edge is a
//    "top" edge (horizontal, interior below it, y up) or a "left" edge (interior to its right).
//    Two triangles sharing an edge therefore never both own, nor both miss, a sample on it.
#pragma once

#include <cstdint>

namespace prism::raster {

/// Sub-pixel precision of the snapped vertex positions: 1/256 pixel. Eight bits is what GPUs and
/// llvmpipe (FIXED_ORDER 8) use: it is fine enough that snapping moves an edge by < 0.002 px, and
/// small enough that the edge-function products fit comfortably in 64 bits (see kGuardBandPixels).
constexpr int kSubpixelBits = 8;
constexpr std::int64_t kSubpixelOne = std::int64_t(1) << kSubpixelBits;  ///< one pixel, fixed point
constexpr std::int64_t kSubpixelHalf = kSubpixelOne / 2;                  ///< the pixel centre offset

/// The largest framebuffer side. 8192 covers 8K output; keeps window coordinates inside the guard
/// band below with room to spare.
constexpr int kMaxFramebufferSize = 8192;

/// Guard band: triangles are clipped against the x and y planes only where they leave the
/// square of half side kGuardBandPixels around the viewport centre, not at the viewport's own
/// edges, because clipping is expensive and rasterization already stops at the screen. With the
/// viewport at most kMaxFramebufferSize wide, window coordinates stay below 8192 + 4096 < 2^14
/// pixels, i.e. 2^22 in fixed point: edge coefficients (differences) fit in int32 and an edge
/// function a X + b Y + c (products of 2^23 by 2^22, plus a sum) stays below 2^47: exact in int64.
constexpr int kGuardBandPixels = 8192;

/// Screen tiles: the unit of binning and of parallel work. 64x64 pixels as llvmpipe (TILE_ORDER
/// 6): a tile's colour + depth (32 KiB at one sample) stays in L1/L2 while its triangles are
/// drawn, and a 1080p frame has 510 tiles, plenty to balance 2..8 threads.
constexpr int kTileOrder = 6;
constexpr int kTileSize = 1 << kTileOrder;

/// Blocks inside a tile for hierarchical trivial reject / trivial accept: 8x8 pixels, so a tile
/// has 64 blocks and a block's edge test costs as much as 1/64 of its pixel tests.
constexpr int kBlockOrder = 3;
constexpr int kBlockSize = 1 << kBlockOrder;

/// Triangles are assembled, clipped and set up in fixed-size chunks (independent of the thread
/// count, so binning order, and therefore the output, never depends on it).
constexpr int kChunkTriangles = 2048;

/// Per-vertex attributes carried through clipping and interpolated per fragment ("varyings"):
/// colour (3) + normal (3) + world position (3) + texture coordinates (2) + tangent (4, normal
/// and bump maps) = 15.
constexpr int kMaxVaryings = 16;

/// Sutherland-Hodgman against 6 planes adds at most one vertex per plane to a triangle.
constexpr int kMaxClipVertices = 3 + 6;

/// Multisampling: the supported sample counts. Sample offsets are on a 1/16-pixel grid, exact in
/// the 1/256 fixed-point grid.
constexpr int kMaxSamples = 8;
inline bool supportedSampleCount(int n) { return n == 1 || n == 2 || n == 4 || n == 8; }

}  // namespace prism::raster
