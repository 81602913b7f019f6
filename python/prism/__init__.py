"""prism: a CPU software renderer -- numpy in, numpy out, no GPU and no GL context.

    import numpy as np, prism
    scene = prism.Scene()
    oid = scene.add_mesh(vertices, faces, material=prism.Material(diffuse=(0.8, 0.2, 0.2)))
    scene.add_light(prism.Light.point((2, 3, 4)))
    cam = prism.Camera.look_at(eye=(0, 1, 4), target=(0, 0, 0))
    r = prism.Renderer(640, 480)
    out = r.render(scene, cam, aovs=("color", "depth", "object_id"))
    out.color      # (480, 640, 3) uint8, row 0 at the top
    out.depth      # (480, 640) float32, z along the optical axis, 0 where nothing was drawn

Everything is computed in the C++ library (the one the `prism` command uses), in one pass, with
the GIL released; docs/PYTHON.md describes every function, its conventions and its errors.
"""

import os as _os
import sys as _sys

try:
    import numpy as _numpy  # noqa: F401  (every array in and out is numpy's)
except ImportError as _e:
    raise ImportError(
        f"prism needs numpy, and this interpreter ({_sys.executable}) has none: run prism with one that has it "
        "(Debian: /usr/bin/python3 with python3-numpy, or a venv made with `/usr/bin/python3 -m venv "
        "--system-site-packages`), or install numpy for this one") from _e

from . import _prism
from ._prism import Camera, Light, Material, Scene, Texture

__version__ = _prism.__version__

__all__ = [
    "Camera", "Image", "Light", "Material", "Output", "Renderer", "Scene", "Texture",
    "load", "write_png", "write_pfm", "explain_point", "explain_pixel", "explain_shadow", "explain_ray", "explain_normals", "explain_curve",
    "explain_texture", "AOVS", "PNG_LEVELS", "DEFAULT_PNG_LEVEL",
]

#: Every AOV name render() accepts, in the order Output lists them.
AOVS = ("color", "depth", "distance", "normal", "uv", "triangle_id", "object_id")


def load(path):
    """Reads what `prism render PATH` reads: a scene file (.json) with its camera, lights and
    settings, or a mesh file (.obj, .ply, .stl, .gltf, .glb) framed by the camera with the
    default light. Returns a prism.Scene. OSError if the file cannot be opened; ValueError with
    the file, the place and the problem if its content is wrong."""
    return _prism.load(_os.fspath(path))


def explain_point(point, model=None, eye=(0, 0, 5), target=(0, 0, 0), up=(0, 1, 0), fovy=45.0,
                  near=0.1, far=100.0, ortho=None, width=640, height=480):
    """How `point` (object space) reaches a pixel: what `prism explain --point X,Y,Z --json`
    prints, as a dict ("matrices", "point", "clipped", "clip_reasons"). `model` is the CLI's
    --model text ("translate(1,0,0) rotate(30,0,1,0) scale(2)") or a 4x4 matrix."""
    import json

    return json.loads(_prism._explain_point_json(point, model, eye, target, up, fovy, near, far, ortho, width, height))



def explain_pixel(scene, at, camera=None, shade=None, renderer=None, cull=None, shadows=None, bounces=None,
                  samples=None, width=None, height=None):
    """Everything that reached pixel `at` = (x, y) (row 0 at the top, as in the arrays) of `scene`:
    what `prism explain pixel SCENE --at X,Y --json` prints, as a dict ("pixel", "fragments",
    "winner": None where nothing was drawn, ...). The scene's own settings are used (a loaded
    scene file's, as the CLI reads them); the keywords stand for the CLI's --shade, --renderer,
    --cull, --shadows, --bounces, --samples, --width and --height, and `camera` for the scene's
    camera. ValueError for a pixel outside the image."""
    import json

    return json.loads(_prism._explain_pixel_json(scene, at, camera, shade, renderer, cull, shadows, bounces,
                                                 samples, width, height))


def explain_shadow(scene, at, light=None, camera=None, shade=None, cull=None, samples=None, width=None, height=None):
    """The rasterizer's shadow-map test at pixel `at` = (x, y) (row 0 at the top) of `scene`:
    what `prism explain shadow SCENE --at X,Y [--light N] --json` prints, as a dict ("point": None
    where nothing was drawn; per light its map, face, light-space depth, map coordinates and
    filter taps with their stored depth, bias and verdict, and the visibility). Shadows are
    implied; the maps use the scene's shadow_filter, shadow_pcf_size, shadow_resolution,
    shadow_bias and shadow_slope_bias. `light` explains one light (default: every light); the
    other keywords stand for the CLI's --shade, --cull, --samples, --width and --height, and
    `camera` for the scene's camera. ValueError for a pixel outside the image, a light that does
    not exist or a scene without lights."""
    import json

    return json.loads(_prism._explain_shadow_json(scene, at, light, camera, shade, cull, samples, width, height))


def explain_ray(origin, dir, sphere=None, plane=None, triangle=None, tmin=None, tmax=None):
    """One ray against one primitive: what `prism explain ray --origin X,Y,Z --dir X,Y,Z
    (--sphere | --plane | --triangle) --json` prints, as a dict ("ray", "primitive", the algebra,
    "hit", "t", "point", "normal", "reason"). Give exactly one of sphere=(cx, cy, cz, r),
    plane=(nx, ny, nz, d) or (px, py, pz, nx, ny, nz), triangle=(x0, y0, z0, ..., z2) (or a
    3x3 array of the points); tmin/tmax as the CLI's --tmin/--tmax."""
    import json

    return json.loads(_prism._explain_ray_json(origin, dir, sphere, plane, triangle, tmin, tmax))


def explain_normals(mesh, vertex, weight="area", weld=True):
    """How vertex `vertex`'s normal is computed: what `prism explain normals --mesh MESH --vertex N
    [--weight angle] [--no-weld] --json` prints, as a dict ("faces" with each triangle's face
    normal, area, angle and weight, "sum", "normal", "computeVertexNormals"...). `mesh` is a
    built-in name (cube, sphere, cylinder, cone, torus, plane) or a mesh file's path.
    OSError for a file that cannot be opened, ValueError for a vertex the mesh does not have."""
    import json

    name = mesh if mesh in ("cube", "sphere", "cylinder", "cone", "torus", "plane") else _os.fspath(mesh)
    return json.loads(_prism._explain_normals_json(name, int(vertex), weight, bool(weld)))


def explain_curve(bezier=None, bspline=None, u=0.5, weights=None, degree=None, knots=None):
    """A curve point built step by step: what `prism explain curve (--bezier | --bspline) POINTS
    [--weights W] [--degree P] [--knots K] --u U --json` prints, as a dict (Bezier: "bernstein",
    the de Casteljau "pyramid", "point", "derivative", "left"/"right"; B-spline: "knots", "span",
    "basis", the "de_boor" steps, "point"). The control points are an (N, 2) or (N, 3) array;
    give exactly one of bezier= or bspline=. ValueError for bad input, with the CLI's message
    where the library checks it."""
    import json

    return json.loads(_prism._explain_curve_json(bezier, bspline, float(u), weights, degree, knots))

def explain_texture(uv=None, texture=None, size=(4, 4), checker=None, srgb=False, wrap="repeat", wrap_s=None,
                    wrap_t=None, border=(0, 0, 0, 0), filter="linear", lod=None, duv=None, bias=0.0,
                    lod_mode="llvmpipe", map=None, point=None, center=(0, 0, 0), axis=(0, 1, 0), seam=(0, 0, -1),
                    height=1.0, triangle=None):
    """One texture lookup, or the texture coordinates a mapping gives a point: what `prism explain
    texture --uv S,T ... --json` or `prism explain texture --map sphere|cylinder --point X,Y,Z ...
    --json` prints, as a dict. The keywords are the CLI's options (--size, --checker, --texture,
    --srgb, --wrap, --wrap-s, --wrap-t, --border, --filter, --lod, --duv, --bias, --lod-mode;
    --map, --point, --center, --axis, --seam, --height, --triangle).

    Lookup ("texture", "uv", "wrap", "lod", "levels" with each level's texels and weights,
    "color"): texture= is a file's path, an (H, W[, 3|4]) array as prism.Texture takes it, or a
    prism.Texture (its texels; the sampler is this call's); default a size= gradient, or a
    checker= N x N checkerboard of size=. Mapping ("map", "point", "frame", "theta", "phi" or
    "height", "on_axis", "uv", and "triangle" with each corner's per-point and mesh (s, t)):
    map="sphere", "cylinder" or "sphere-course"; triangle= a 3x3 array or nine numbers.
    ValueError for bad arguments, OSError for a file that cannot be read."""
    import json

    return json.loads(_prism._explain_texture_json(
        uv, texture, size, checker, bool(srgb), wrap, wrap_s, wrap_t, border, filter, lod, duv, float(bias),
        lod_mode, map, point, center, axis, seam, float(height), triangle))


#: PNG compression levels, as `prism render --png-level`: 0 (stored) to 12 (smallest, slowest).
PNG_LEVELS = range(0, 13)
#: The level used unless one is asked for (the CLI's default).
DEFAULT_PNG_LEVEL = 2


def write_png(path, array, level=DEFAULT_PNG_LEVEL):
    """Writes an (H, W, 3|4) uint8 array (row 0 at the top) as PNG, or PPM for a .ppm path, with
    the library's writer (the bytes `prism render -o` writes for the same pixels), atomically:
    a failed write leaves no file and keeps an existing one. `level` is the PNG compression
    level, as the CLI's --png-level: 0 (stored) to 12 (smallest, slowest), default 2; the
    pixels are the same at every level. OSError if it cannot be written, ValueError for a level
    outside 0..12."""
    _prism.write_png(_os.fspath(path), array, int(level))


def write_pfm(path, array):
    """Writes an (H, W) or (H, W, 3) float array (row 0 at the top, as render returns them) as a
    PFM file (rows bottom to top, as the format says): the bytes `prism render --distance-out`
    and the other .pfm outputs write for the same values. Atomic; OSError if it cannot be written."""
    _prism.write_pfm(_os.fspath(path), array)


class Image:
    """An 8-bit colour image (H, W, 3) or (H, W, 4), row 0 at the top. Notebooks show it
    (_repr_png_); save() writes PNG or PPM by the extension, atomically."""

    def __init__(self, array):
        import numpy as np

        a = np.asarray(array)
        if a.ndim != 3 or a.shape[2] not in (3, 4) or a.dtype != np.uint8:
            raise ValueError(
                f"Image: expected an (H, W, 3) or (H, W, 4) uint8 array, got shape {a.shape} dtype {a.dtype}")
        self.array = a

    @property
    def width(self):
        return self.array.shape[1]

    @property
    def height(self):
        return self.array.shape[0]

    def to_png(self, level=DEFAULT_PNG_LEVEL):
        """The PNG file's bytes, as `prism render -o x.png --png-level LEVEL` writes them."""
        return _prism._png_bytes(self.array, int(level))

    def _repr_png_(self):
        return self.to_png()

    def save(self, path, level=DEFAULT_PNG_LEVEL):
        """Writes PNG (at compression `level`, 0-12) or PPM, chosen by the extension, atomically."""
        write_png(_os.fspath(path), self.array, level)

    def __repr__(self):
        return f"prism.Image({self.width} x {self.height})"


class Output:
    """What Renderer.render returns: the AOVs asked for, as fresh numpy arrays (H rows, row 0 at
    the top) that no later render touches. Reading one that was not asked for raises
    AttributeError naming the aovs= entry that gives it."""

    __slots__ = ("_arrays", "width", "height")

    def __init__(self, arrays, width, height):
        self._arrays = arrays
        self.width = width
        self.height = height

    def _get(self, name):
        try:
            return self._arrays[name]
        except KeyError:
            raise AttributeError(
                f"out.{name} was not rendered: ask for it with render(..., aovs=(..., {name!r}))") from None

    color = property(lambda self: self._get("color"), doc="(H, W, 3) uint8")
    depth = property(lambda self: self._get("depth"),
                     doc="(H, W) float32: z along the optical axis in scene units, 0 where nothing")
    distance = property(lambda self: self._get("distance"),
                        doc="(H, W) float32: Euclidean distance from the eye, inf where nothing")
    normal = property(lambda self: self._get("normal"),
                      doc="(H, W, 3) float32 world-space unit normals, NaN where nothing")
    uv = property(lambda self: self._get("uv"), doc="(H, W, 2) float32 texture coordinates, NaN where none")
    triangle_id = property(lambda self: self._get("triangle_id"),
                           doc="(H, W) int32 scene triangle index, -1 background, -2 lines")
    object_id = property(lambda self: self._get("object_id"),
                         doc="(H, W) int32 add_mesh id, -1 background")

    @property
    def aovs(self):
        """The names rendered, in AOVS order."""
        return tuple(n for n in AOVS if n in self._arrays)

    @property
    def image(self):
        """The colour as a prism.Image (for notebooks and save())."""
        return Image(self.color)

    def _repr_png_(self):
        return self.image.to_png() if "color" in self._arrays else None

    def __repr__(self):
        return f"prism.Output({self.width} x {self.height}: {', '.join(self.aovs)})"


class Renderer(_prism.Renderer):
    """Renderer(width, height, threads=0, samples=1, max_pixels=2**26): a pool of `threads` worker
    threads (0: one per core) and the frame's buffers, kept and reused for every render. One Renderer renders
    one frame at a time; several Renderers render at once from Python threads (the GIL is
    released while they work). The pixels do not depend on `threads`."""

    def render(self, scene, camera=None, shade=None, renderer=None,
               aovs=("color", "depth"), cull=None, shadows=None, bounces=None):
        """Renders `scene` seen by `camera` (default: the scene's own camera) and returns an Output
        with the AOVs named in `aovs` (prism.AOVS lists them), all from one pass.

        shade: "flat", "gouraud" or "phong" (default: the scene file's, else "gouraud");
        renderer: "raster" (OpenGL's pipeline) or "raycast" (the ray caster: shadows, bounces);
        cull: "back", "front" or "none" (default "back")."""
        arrays = super().render(scene, camera, shade, renderer, tuple(aovs) if not isinstance(aovs, str) else aovs,
                                cull, shadows, bounces)
        return Output(arrays, self.width, self.height)

    def __repr__(self):
        return f"prism.Renderer({self.width}, {self.height}, threads={self.threads}, samples={self.samples})"
