"""Bad input: a Python exception with the message the library (and so the CLI) gives, never a
crash. ValueError for shapes, dtypes, values; OSError for files."""

import numpy as np
import pytest

import prism
from conftest import quad

V, F = quad(-1, 1, -1, 1, 0)
K = np.array([[100.0, 0, 32], [0, 100, 24], [0, 0, 1]])


def add(**kw):
    args = dict(vertices=V, faces=F)
    args.update(kw)
    prism.Scene().add_mesh(**args)


def render(**kw):
    scene = prism.Scene()
    scene.add_mesh(V, F)
    prism.Renderer(16, 16).render(scene, **kw)


def render_scene_camera(camera):
    scene = prism.Scene()
    scene.add_mesh(V, F)
    scene.camera = camera
    prism.Renderer(16, 16).render(scene)


CASES = [
    # meshes
    ("vertices of 2 columns", lambda: add(vertices=V[:, :2]), ValueError, "vertices: expected shape (N, 3)"),
    ("vertices of 1 dimension", lambda: add(vertices=V.ravel()), ValueError, "vertices: expected shape (N, 3)"),
    ("integer vertices", lambda: add(vertices=V.astype(np.int32)), ValueError, "float32 or float64"),
    ("string vertices", lambda: add(vertices=[["a", "b", "c"]] * 4), ValueError, "got dtype"),
    ("NaN coordinate", lambda: add(vertices=np.where(np.arange(12).reshape(4, 3) == 7, np.nan, V)), ValueError,
     "vertices: row 2 has a NaN or infinite coordinate"),
    ("infinite coordinate", lambda: add(vertices=np.where(np.arange(12).reshape(4, 3) == 0, np.inf, V)),
     ValueError, "row 0 has a NaN"),
    ("faces of 4 columns", lambda: add(faces=np.zeros((2, 4), int)), ValueError, "faces: expected shape (M, 3)"),
    ("float faces", lambda: add(faces=F.astype(float)), ValueError, "faces: expected an integer array"),
    ("face index past the end", lambda: add(faces=np.array([[0, 1, 4]])), ValueError,
     "faces: row 0 refers to vertex 4, but there are 4 vertices"),
    ("negative face index", lambda: add(faces=np.array([[0, 1, 2], [0, -1, 2]])), ValueError,
     "faces: row 1 refers to vertex -1"),
    # float32 vertices and normals and int32 faces are read in place, without a converted copy:
    # the same checks on that path.
    ("NaN float32 coordinate", lambda: add(vertices=np.where(np.arange(12).reshape(4, 3) == 4, np.nan, V).astype(np.float32)),
     ValueError, "vertices: row 1 has a NaN or infinite coordinate"),
    ("int32 face index past the end", lambda: add(faces=np.array([[0, 1, 2], [3, 2, 9]], np.int32)), ValueError,
     "faces: row 1 refers to vertex 9, but there are 4 vertices"),
    ("negative int32 face index", lambda: add(faces=np.array([[-3, 1, 2]], np.int32)), ValueError,
     "faces: row 0 refers to vertex -3"),
    ("float32 normals of another count", lambda: add(normals=np.zeros((5, 3), np.float32)), ValueError,
     "normals: 5 rows for 4 vertices"),
    ("infinite float32 normal", lambda: add(normals=np.full((4, 3), np.inf, np.float32)), ValueError,
     "normals: row 0 is not finite"),
    ("float32 vertices of 2 columns", lambda: add(vertices=np.zeros((4, 2), np.float32)), ValueError,
     "vertices: expected shape (N, 3), got (4, 2)"),
    ("normals of another count", lambda: add(normals=np.zeros((3, 3))), ValueError, "normals: 3 rows for 4 vertices"),
    ("NaN normal", lambda: add(normals=np.full((4, 3), np.nan)), ValueError, "normals: row 0 is not finite"),
    ("uvs of 3 columns", lambda: add(uvs=np.zeros((4, 3))), ValueError, "uvs: expected shape (N, 2)"),
    ("colors of 2 columns", lambda: add(colors=np.zeros((4, 2))), ValueError, "colors: expected shape (N, 3 or 4)"),
    ("colors above 1", lambda: add(colors=np.full((4, 3), 2.0)), ValueError, "colors: row 0 is outside [0, 1]"),
    ("transform 3x3", lambda: add(transform=np.eye(3)), ValueError, "transform: expected a 4x4 matrix"),
    ("singular transform", lambda: add(transform=np.diag([1, 1, 0, 1.0])), ValueError, "singular"),
    ("NaN transform", lambda: add(transform=np.full((4, 4), np.nan)), ValueError, "transform[0][0] is not finite"),
    ("unknown per-mesh shade", lambda: add(shade="toon"), ValueError, "shade: 'toon' is not one of flat, gouraud, phong"),
    # materials, textures, lights
    ("negative diffuse", lambda: prism.Material(diffuse=(-1, 0, 0)), ValueError,
     "diffuse: colour components must be >= 0"),
    ("diffuse of 2 numbers", lambda: prism.Material(diffuse=(1, 0)), ValueError, "diffuse: expected 3 numbers"),
    ("shininess over 128", lambda: prism.Material(shininess=200), ValueError, "shininess: must be in [0, 128]"),
    ("texture of 2 channels", lambda: prism.Texture(np.zeros((4, 4, 2), np.uint8)), ValueError,
     "Texture: expected shape (H, W), (H, W, 3) or (H, W, 4)"),
    ("empty texture", lambda: prism.Texture(np.zeros((0, 4, 3), np.uint8)), ValueError, "the image is empty"),
    ("float texture above 1", lambda: prism.Texture(np.full((2, 2, 3), 3.0)), ValueError, "float values must be in [0, 1]"),
    ("texture of int64", lambda: prism.Texture(np.zeros((2, 2, 3), np.int64)), ValueError, "expected uint8"),
    ("unknown wrap", lambda: prism.Texture(np.zeros((2, 2, 3), np.uint8), wrap="tile"), ValueError,
     "wrap: 'tile' is not one of"),
    ("unknown filter", lambda: prism.Texture(np.zeros((2, 2, 3), np.uint8), filter="cubic"), ValueError,
     "filter: 'cubic' is not one of"),
    ("zero attenuation", lambda: prism.Light.point((0, 0, 0), attenuation=(0, 0, 0)), ValueError,
     "attenuation (kc, kl, kq) must be >= 0 and not all 0"),
    ("zero light direction", lambda: prism.Light.directional((0, 0, 0)), ValueError, "the direction must be non-zero"),
    ("spot cutoff over 90", lambda: prism.Light.spot((0, 0, 0), (0, 0, -1), cutoff=120), ValueError,
     "the cutoff must be in [0, 90] degrees"),
    ("negative light colour", lambda: prism.Light.point((0, 0, 0), color=(1, -1, 1)), ValueError,
     "color: colour components must be >= 0"),
    # cameras
    ("up parallel to the gaze", lambda: prism.Camera.look_at((0, 0, 5), (0, 0, 0), up=(0, 0, 1)), ValueError, "up"),
    ("eye on the target", lambda: prism.Camera.look_at((1, 1, 1), (1, 1, 1)), ValueError, "eye"),
    ("near <= 0", lambda: prism.Camera.look_at((0, 0, 5), near=0), ValueError, "near"),
    ("far = near", lambda: prism.Camera.look_at((0, 0, 5), near=1, far=1), ValueError, "near == far, the view volume has no depth"),
    ("fovy 180", lambda: prism.Camera.look_at((0, 0, 5), fovy=180), ValueError, "fovy: must be in (0, 180)"),
    ("negative ortho", lambda: prism.Camera.look_at((0, 0, 5), ortho=-1), ValueError, "ortho: HALF_HEIGHT must be > 0"),
    ("K 2x3", lambda: prism.Camera.from_intrinsics(K[:2], 64, 48), ValueError, "K: expected a 3x3 matrix"),
    ("K with fx 0", lambda: prism.Camera.from_intrinsics(np.diag([0, 100, 1.0]), 64, 48), ValueError,
     "fx = K[0][0] and fy = K[1][1] must be > 0"),
    ("K with skew", lambda: prism.Camera.from_intrinsics(K + [[0, 1, 0], [0, 0, 0], [0, 0, 0]], 64, 48),
     ValueError, "skew"),
    ("K NaN", lambda: prism.Camera.from_intrinsics(np.full((3, 3), np.nan), 64, 48), ValueError, "is not finite"),
    ("non-invertible pose", lambda: prism.Camera.from_intrinsics(K, 64, 48, pose=np.diag([1, 1, 0, 1.0])),
     ValueError, "not invertible"),
    ("scaled pose", lambda: prism.Camera.from_intrinsics(K, 64, 48, pose=np.diag([2, 2, 2, 1.0])), ValueError,
     "orthonormal"),
    ("pose last row", lambda: prism.Camera.from_intrinsics(K, 64, 48, pose=np.eye(4) + np.outer([0, 0, 0, 1], [1, 0, 0, 0])),
     ValueError, "last row must be (0, 0, 0, 1)"),
    ("unknown convention", lambda: prism.Camera.from_intrinsics(K, 64, 48, convention="directx"), ValueError,
     "convention: 'directx' is not one of opencv, opengl"),
    ("intrinsics image size 0", lambda: prism.Camera.from_intrinsics(K, 0, 48), ValueError, "size"),
    # renderers and render()
    ("width 0", lambda: prism.Renderer(0, 10), ValueError, "width: 0 is out of range [1, 16384]"),
    ("height too large", lambda: prism.Renderer(10, 100000), ValueError, "height: 100000 is out of range"),
    ("negative threads", lambda: prism.Renderer(10, 10, threads=-1), ValueError, "threads: must be >= 0"),
    ("over the pixel limit", lambda: prism.Renderer(16384, 16384, samples=8), ValueError,
     "16384 x 16384 pixels x 8 samples = 2147483648 is over the limit of 67108864"),
    ("samples 0", lambda: prism.Renderer(10, 10, samples=0), ValueError, "samples: 0 is out of range [1, 64]"),
    ("samples 3 for the rasterizer", lambda: prism.Renderer(16, 16, samples=3).render(
        prism.Scene(), prism.Camera.look_at((0, 0, 5))), ValueError, "samples"),
    ("unknown AOV", lambda: render(aovs=("color", "albedo")), ValueError, "aovs: 'albedo' is not one of"),
    ("AOVs as one string", lambda: render(aovs="color"), ValueError, "aovs: expected a sequence of names"),
    ("no AOVs", lambda: render(aovs=()), ValueError, "aovs: ask for at least one"),
    ("unknown shade", lambda: render(shade="toon"), ValueError, "shade: 'toon' is not one of flat, gouraud, phong"),
    ("unknown renderer", lambda: render(renderer="pathtrace"), ValueError,
     "renderer: 'pathtrace' is not one of raster, raycast"),
    ("unknown cull", lambda: render(cull="both"), ValueError, "cull: 'both' is not one of back, front, none"),
    ("too many bounces", lambda: render(bounces=100), ValueError, "bounces: 100 is out of range [0, 16]"),
    ("intrinsics of another size", lambda: render(camera=prism.Camera.from_intrinsics(K, 64, 48)), ValueError,
     "made from intrinsics for 64 x 48 pixels, but the renderer is 16 x 16"),
    ("scene camera from intrinsics of another size", lambda: render_scene_camera(prism.Camera.from_intrinsics(K, 64, 48)),
     ValueError, "made from intrinsics for 64 x 48 pixels, but the renderer is 16 x 16"),
    ("camera of the wrong type", lambda: render(camera="front"), TypeError, "camera"),
    ("set_transform of a missing object", lambda: prism.Scene().set_transform(3, np.eye(4)), ValueError,
     "set_transform: object 3 is not one of the scene's 0 meshes"),
    # images and files
    ("Image of floats", lambda: prism.Image(np.zeros((4, 4, 3))), ValueError, "uint8"),
    ("write_pfm of ints", lambda: prism.write_pfm("/tmp/x.pfm", np.zeros((4, 4), np.int32)), ValueError,
     "write_pfm: expected a float array"),
    ("write_png into a missing folder", lambda: prism.write_png("/nonexistent-prism-dir/x.png", np.zeros((2, 2, 3), np.uint8)),
     OSError, "/nonexistent-prism-dir/x.png"),
    ("write_png with an unknown extension", lambda: prism.write_png("/tmp/prism-test.gif", np.zeros((2, 2, 3), np.uint8)),
     OSError, "unknown image format '.gif'"),
]


def test_there_are_at_least_30_kinds():
    assert len(CASES) >= 30


@pytest.mark.parametrize("what,call,error,message", CASES, ids=[c[0] for c in CASES])
def test_bad_input_raises_with_a_clear_message(what, call, error, message):
    with pytest.raises(error) as info:
        call()
    assert message in str(info.value), str(info.value)


def test_missing_file_is_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError) as info:
        prism.load(tmp_path / "missing.ply")
    assert "missing.ply" in str(info.value)


def test_folder_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        prism.load(tmp_path)


def test_malformed_files_name_the_file_and_the_place(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"camera": {"eye": [0, 0]}}')
    with pytest.raises(ValueError) as info:
        prism.load(bad)
    assert "bad.json" in str(info.value)
    ply = tmp_path / "bad.ply"
    ply.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n")
    with pytest.raises(ValueError) as info:
        prism.load(ply)
    assert "bad.ply" in str(info.value)
    unknown = tmp_path / "model.xyz"
    unknown.write_text("1 2 3\n")
    with pytest.raises(ValueError) as info:
        prism.load(unknown)
    assert "model.xyz" in str(info.value)


def test_nothing_is_written_when_a_write_fails(tmp_path):
    target = tmp_path / "keep.png"
    prism.write_png(target, np.full((2, 2, 3), 7, np.uint8))
    before = target.read_bytes()
    with pytest.raises(ValueError):
        prism.write_png(target, np.zeros((2, 2, 2), np.uint8))
    assert target.read_bytes() == before


def test_an_interpreter_without_numpy_is_told_so():
    """A python3 without numpy (a pyenv or conda one found first on PATH) gets an ImportError that
    names numpy and the interpreter at `import prism`, not a confusing error on the first call."""
    import subprocess
    import sys

    blocked = "import sys; sys.modules['numpy'] = None; "
    # The package, and the extension module loaded on its own (its own check).
    ext = prism._prism.__file__
    direct = ("import importlib.util as u; s = u.spec_from_file_location('_prism', %r); "
              "u.module_from_spec(s)" % ext)
    for code in ("import prism", direct):
        p = subprocess.run([sys.executable, "-c", blocked + code], capture_output=True, text=True)
        assert p.returncode != 0
        last = p.stderr.strip().splitlines()[-1]
        assert last.startswith("ImportError: prism needs numpy"), p.stderr
        assert sys.executable in last, last
