"""prism.explain_point, explain_pixel, explain_ray, explain_normals, explain_curve and explain_texture return what `prism explain ... --json` prints."""

import json
import subprocess

import numpy as np
import pytest

import prism
from conftest import ROOT


def cli_json(cli, *args):
    return json.loads(subprocess.run([cli, "explain", *args, "--json"], check=True, capture_output=True, text=True).stdout)


def test_explain_point_equals_the_clis_json(cli):
    assert prism.explain_point((1, 2, 3)) == cli_json(cli, "--point", "1,2,3")
    got = prism.explain_point((0.5, -1, 2), model="translate(1,0,0) rotate(30,0,1,0) scale(2)", eye=(1, 2, 6),
                              target=(0, 0.5, 0), fovy=60, near=0.5, far=50, width=320, height=200)
    want = cli_json(cli, "--point", "0.5,-1,2", "--model", "translate(1,0,0) rotate(30,0,1,0) scale(2)",
                    "--eye", "1,2,6", "--target", "0,0.5,0", "--fovy", "60", "--near", "0.5", "--far", "50",
                    "--width", "320", "--height", "200")
    assert got == want
    clipped = prism.explain_point((0, 0, -200), ortho=2)
    assert clipped == cli_json(cli, "--point", "0,0,-200", "--ortho", "2")
    assert clipped["clipped"] and clipped["clip_reasons"]


def test_explain_point_takes_a_matrix_for_the_model():
    m = np.eye(4)
    m[:3, 3] = (1, 0, 0)
    a = prism.explain_point((1, 2, 3), model=m)
    b = prism.explain_point((1, 2, 3), model="translate(1,0,0)")
    assert a["matrices"] == b["matrices"] and a["point"] == b["point"] and a["point"]["world"] == [2, 2, 3, 1]
    # A matrix has no calls to list; the text has one.
    assert a["model_factors"] == [] and b["model_factors"][0]["call"] == "translate(1,0,0)"


def test_explain_pixel_equals_the_clis_json(cli, root):
    demo = root / "scenes" / "demo.json"
    scene = prism.load(demo)
    got = prism.explain_pixel(scene, (480, 270))
    assert got == cli_json(cli, "pixel", str(demo), "--at", "480,270")
    assert got["winner"] is not None and got["fragments"]
    # The render options in place of the CLI's flags.
    got = prism.explain_pixel(scene, (470, 280), shade="phong", samples=4, cull="none")
    assert got == cli_json(cli, "pixel", str(demo), "--at", "470,280", "--shade", "phong", "--samples", "4",
                           "--cull", "none")
    got = prism.explain_pixel(scene, (480, 270), renderer="raycast", shadows=True)
    assert got == cli_json(cli, "pixel", str(demo), "--at", "480,270", "--renderer", "raycast", "--shadows")
    # A background pixel: nothing won.
    corner = prism.explain_pixel(scene, (0, 0), width=320, height=180)
    assert corner == cli_json(cli, "pixel", str(demo), "--at", "0,0", "--width", "320", "--height", "180")
    assert corner["winner"] is None


def test_explain_shadow_equals_the_clis_json(cli, root):
    path = root / "scenes" / "shadows.json"
    scene = prism.load(path)
    got = prism.explain_shadow(scene, (300, 330))
    assert got == cli_json(cli, "shadow", str(path), "--at", "300,330")
    assert got["point"] is not None and got["lights"]
    # One light, the scene's shadow settings changed as the CLI's flags change them.
    scene.shadow_filter = "pcf"
    scene.shadow_pcf_size = 3
    scene.shadow_bias = 0.0
    got = prism.explain_shadow(scene, (300, 330), light=0)
    assert got == cli_json(cli, "shadow", str(path), "--at", "300,330", "--light", "0", "--shadow-filter", "pcf", "3",
                           "--shadow-bias", "0")
    assert [l["light"] for l in got["lights"]] == [0]


def test_explain_shadow_bad_input(root):
    scene = prism.load(root / "scenes" / "shadows.json")
    with pytest.raises(ValueError, match="light"):
        prism.explain_shadow(scene, (300, 330), light=scene.light_count + 3)
    with pytest.raises(ValueError, match="light"):
        prism.explain_shadow(scene, (300, 330), light=-1)
    with pytest.raises(ValueError):
        prism.explain_shadow(scene, (100000, 5))  # outside the image
    with pytest.raises(ValueError, match="at"):
        prism.explain_shadow(scene, (1.5, 2))
    with pytest.raises(ValueError, match="light"):
        prism.explain_shadow(prism.Scene(), (1, 1), width=8, height=8)  # no lights


def test_explain_pixel_winner_is_the_renderers_triangle():
    from conftest import uv_sphere

    v, f, n = uv_sphere(center=(0.0, 0.0, 0.0))
    scene = prism.Scene()
    scene.add_mesh(v, f, normals=n)
    scene.add_light(prism.Light.point((2, 3, 4)))
    cam = prism.Camera.look_at((0.2, 0.1, 4), (0, 0, 0))
    out = prism.Renderer(64, 48).render(scene, cam, aovs=("triangle_id", "color"))
    for x, y in ((32, 24), (20, 30), (1, 1)):
        e = prism.explain_pixel(scene, (x, y), camera=cam, width=64, height=48)
        want = int(out.triangle_id[y, x])
        if want < 0:
            assert e["winner"] is None
        else:
            assert e["winner"]["triangle"] == want
            assert e["winner"]["color"] == [int(c) for c in out.color[y, x]]


def test_explain_pixel_outside_the_image_raises():
    scene = prism.load(ROOT / "scenes" / "demo.json")
    with pytest.raises(ValueError):
        prism.explain_pixel(scene, (960, 10))
    with pytest.raises(ValueError):
        prism.explain_pixel(scene, (1.5, 2))


def test_explain_ray_equals_the_clis_json(cli):
    o = ["--origin", "0,0,5", "--dir", "0,0,-1"]
    hit = prism.explain_ray((0, 0, 5), (0, 0, -1), sphere=(0, 0, 0, 1))
    assert hit == cli_json(cli, "ray", *o, "--sphere", "0,0,0,1")
    assert hit["hit"] and hit["t"] == 4 and hit["point"] == [0, 0, 1]
    assert prism.explain_ray((0, 0, 5), (0, 0.5, -1), sphere=(0, 0, 0, 1)) == cli_json(
        cli, "ray", "--origin", "0,0,5", "--dir", "0,0.5,-1", "--sphere", "0,0,0,1")
    # Both plane forms, the 4-number equation and point + normal.
    plane = prism.explain_ray((0, 0, 5), (0, 0.25, -1), plane=(0, 1, 0, -1))
    assert plane == cli_json(cli, "ray", "--origin", "0,0,5", "--dir", "0,0.25,-1", "--plane", "0,1,0,-1")
    assert plane["primitive"]["type"] == "plane" and not plane["hit"]
    assert prism.explain_ray((0, 1, 0), (0, -1, 0), plane=(0, -1, 0, 0, 1, 0)) == cli_json(
        cli, "ray", "--origin", "0,1,0", "--dir", "0,-1,0", "--plane", "0,-1,0,0,1,0")
    tri = [[-1, -1, 0], [1, -1, 0], [0, 1, 0]]
    got = prism.explain_ray((0.25, 0.125, 5), (0, 0, -1), triangle=np.array(tri))
    assert got == cli_json(cli, "ray", "--origin", "0.25,0.125,5", "--dir", "0,0,-1", "--triangle",
                           "-1,-1,0,1,-1,0,0,1,0")
    assert got["hit"] and got["front_facing"]
    # A parallel ray (det = 0: u and v are null) and the t range.
    par = prism.explain_ray((0, 0, 5), (1, 0, 0), triangle=np.ravel(tri), tmin=0.5, tmax=9)
    assert par == cli_json(cli, "ray", *o[:2], "--dir", "1,0,0", "--triangle", "-1,-1,0,1,-1,0,0,1,0",
                           "--tmin", "0.5", "--tmax", "9")
    assert par["u"] is None and par["ray"]["tmin"] == 0.5 and par["ray"]["tmax"] == 9


def test_explain_ray_wants_one_primitive():
    with pytest.raises(ValueError):
        prism.explain_ray((0, 0, 5), (0, 0, -1))
    with pytest.raises(ValueError):
        prism.explain_ray((0, 0, 5), (0, 0, -1), sphere=(0, 0, 0, 1), plane=(0, 1, 0, 0))
    with pytest.raises(ValueError):
        prism.explain_ray((0, 0, 5), (0, 0, -1), triangle=(1, 2, 3))
    with pytest.raises(ValueError):
        prism.explain_ray((0, 0, 5), (0, 0, -1), plane=(0, 1, 0))


def test_explain_normals_equals_the_clis_json(cli, root):
    got = prism.explain_normals("sphere", 40)
    assert got == cli_json(cli, "normals", "--mesh", "sphere", "--vertex", "40")
    assert got["normal"] == got["computeVertexNormals"] and got["faces"]
    cube = prism.explain_normals("cube", 3, weight="angle", weld=False)
    assert cube == cli_json(cli, "normals", "--mesh", "cube", "--vertex", "3", "--weight", "angle", "--no-weld")
    assert cube["weighting"] == "angle" and cube["weld"] is False
    tetra = root / "tests" / "api" / "data" / "tetra.obj"
    assert prism.explain_normals(tetra, 2) == cli_json(cli, "normals", "--mesh", str(tetra), "--vertex", "2")


def test_explain_normals_bad_input():
    with pytest.raises(ValueError, match="559 vertices"):
        prism.explain_normals("sphere", 559)
    with pytest.raises(ValueError, match="weighting"):
        prism.explain_normals("sphere", 1, weight="volume")
    with pytest.raises(OSError):
        prism.explain_normals("/nonexistent/mesh.obj", 0)


def test_explain_curve_equals_the_clis_json(cli):
    pts = [[0, 0], [1, 2], [3, 3], [4, 0]]
    bez = prism.explain_curve(bezier=pts, u=0.3)
    assert bez == cli_json(cli, "curve", "--bezier", "0,0;1,2;3,3;4,0", "--u", "0.3")
    assert bez["kind"] == "bezier" and len(bez["point"]) == 2 and abs(sum(bez["bernstein"]) - 1) < 1e-12
    rat = prism.explain_curve(bezier=np.array([[0, 0, 1], [1, 2, 0], [3, 3, 2]], dtype=np.float32), weights=(1, 2, 1),
                              u=0.7)
    assert rat == cli_json(cli, "curve", "--bezier", "0,0,1;1,2,0;3,3,2", "--weights", "1,2,1", "--u", "0.7")
    assert rat["kind"] == "rational-bezier" and len(rat["point"]) == 3
    spline = [[0, 0], [1, 2], [3, 3], [4, 0], [5, 2]]
    got = prism.explain_curve(bspline=spline, degree=3, knots=(0, 0, 0, 0, 1, 2, 2, 2, 2), u=0.5)
    assert got == cli_json(cli, "curve", "--bspline", "0,0;1,2;3,3;4,0;5,2", "--degree", "3", "--knots",
                           "0,0,0,0,1,2,2,2,2", "--u", "0.5")
    # The defaults: degree min(3, points - 1), clamped uniform knots, u = 0.5.
    assert prism.explain_curve(bspline=spline) == cli_json(cli, "curve", "--bspline", "0,0;1,2;3,3;4,0;5,2")


def test_explain_curve_bad_input():
    with pytest.raises(ValueError, match="u in \\[0, 1\\]"):
        prism.explain_curve(bezier=[[0, 0], [1, 2]], u=2)
    with pytest.raises(ValueError, match="at least 4 control points"):
        prism.explain_curve(bspline=[[0, 0], [1, 2]], degree=3)
    with pytest.raises(ValueError):
        prism.explain_curve(bezier=[[0, 0], [1, 2]], bspline=[[0, 0], [1, 2]])
    with pytest.raises(ValueError):
        prism.explain_curve(bezier=[[0, 0, 0, 0]])
    with pytest.raises(ValueError):
        prism.explain_curve(bezier=[[0, 0], [1, 2]], knots=(0, 1))


def test_explain_texture_lookup_equals_the_clis_json(cli, root, tmp_path):
    t = lambda *a: cli_json(cli, "texture", *a)
    got = prism.explain_texture(uv=(1.3, -0.2))
    assert got == t("--uv", "1.3,-0.2")
    # A texel centre under bilinear filtering is that texel: (i, j) = (1, 2) of the 4x4 gradient.
    centre = prism.explain_texture(uv=(0.375, 0.625))
    assert centre == t("--uv", "0.375,0.625")
    assert centre["color"] == pytest.approx([85 / 255, 170 / 255, 0, 1], abs=1e-6)
    assert prism.explain_texture(uv=(1.3, 0.5), wrap="mirror", filter="nearest") == \
        t("--uv", "1.3,0.5", "--wrap", "mirror", "--filter", "nearest")
    tri = prism.explain_texture(uv=(0.4, 0.3), size=(8, 8), filter="trilinear", duv=(0.3, 0, 0, 0.3),
                                lod_mode="exact", bias=0.5)
    assert tri == t("--uv", "0.4,0.3", "--size", "8x8", "--filter", "trilinear", "--duv", "0.3,0,0,0.3",
                    "--lod-mode", "exact", "--bias", "0.5")
    assert len(tri["levels"]) == 2 and tri["lod"]["mode"] == "exact"
    assert prism.explain_texture(uv=(0.5, 0.5), checker=4, size=(16, 16), filter="nearest-mipmap-nearest",
                                 lod=2.2, srgb=True) == \
        t("--uv", "0.5,0.5", "--checker", "4", "--size", "16x16", "--filter", "nearest-mipmap-nearest",
          "--lod", "2.2", "--srgb")
    border = prism.explain_texture(uv=(-0.1, 1.2), wrap_s="border", wrap_t="clamp", border=(1, 0, 0.5, 1))
    assert border == t("--uv", "-0.1,1.2", "--wrap-s", "border", "--wrap-t", "clamp", "--border", "1,0,0.5,1")
    assert border["wrap"]["s"]["mode"] == "border" and border["wrap"]["t"]["mode"] == "clamp"
    # A file: the same path, the same document.
    png = str(root / "tests" / "golden" / "curves-raster.png")
    assert prism.explain_texture(uv=(0.2, 0.7), texture=png, filter="nearest-mipmap-linear",
                                 duv=(0.01, 0.02, 0.03, 0.001)) == \
        t("--uv", "0.2,0.7", "--texture", png, "--filter", "nearest-mipmap-linear", "--duv", "0.01,0.02,0.03,0.001")


def test_explain_texture_of_an_array_is_the_same_lookup_as_its_png_file(tmp_path):
    rng = np.random.default_rng(7)
    img = rng.integers(0, 256, size=(5, 7, 3), dtype=np.uint8)
    path = tmp_path / "t.png"
    prism.write_png(path, img)
    kw = dict(uv=(0.31, 0.77), filter="trilinear", duv=(0.2, 0.0, 0.0, 0.25))
    from_file = prism.explain_texture(texture=path, **kw)
    from_array = prism.explain_texture(texture=img, **kw)
    from_texture = prism.explain_texture(texture=prism.Texture(img), **kw)
    # Everything but the texture's name agrees.
    for d in (from_array, from_texture):
        assert d["texture"]["width"] == 7 and d["texture"]["height"] == 5
        assert {k: v for k, v in d.items() if k != "texture"} == {k: v for k, v in from_file.items() if k != "texture"}
    assert from_file["texture"]["name"] == str(path)


def test_explain_texture_mapping_equals_the_clis_json(cli):
    t = lambda *a: cli_json(cli, "texture", *a)
    north = prism.explain_texture(map="sphere", point=(0, 2, 0))
    assert north == t("--map", "sphere", "--point", "0,2,0")
    assert north["on_axis"] and north["uv"][1] == pytest.approx(1.0)
    seam = prism.explain_texture(map="sphere", point=(1, 0, 0), triangle=[[-0.1, 0, -1], [0.1, 0, -1], [0, 0.5, -0.8]])
    assert seam == t("--map", "sphere", "--point", "1,0,0", "--triangle", "-0.1,0,-1;0.1,0,-1;0,0.5,-0.8")
    # One corner crosses the seam: the mesh's s is the per-point s + 1.
    assert any(c["uv"][0] == pytest.approx(c["raw_uv"][0] + 1) for c in seam["triangle"])
    cyl = prism.explain_texture(map="cylinder", point=(1, 0.5, 1), height=2, center=(0, -1, 0), axis=(0, 0, 1),
                                seam=(1, 0, 0), triangle=np.array([0, 1, 0, -1, 0, 0, 0, -1, 0.5]))
    assert cyl == t("--map", "cylinder", "--point", "1,0.5,1", "--height", "2", "--center", "0,-1,0", "--axis", "0,0,1",
                    "--seam", "1,0,0", "--triangle", "0,1,0;-1,0,0;0,-1,0.5")
    assert cyl["height"] == 2 and "phi" not in cyl
    assert prism.explain_texture(map="sphere-course", point=(1, 0.3, 0.2), center=(0.1, 0, 0)) == \
        t("--map", "sphere-course", "--point", "1,0.3,0.2", "--center", "0.1,0,0")


@pytest.mark.parametrize("kwargs, message", [
    (dict(), "uv=(s, t) is required"),
    (dict(uv=(0.5,)), "uv: expected 2 numbers"),
    (dict(uv=(0.5, 0.5), wrap="tile"), "wrap: 'tile' is not a wrap mode"),
    (dict(uv=(0.5, 0.5), filter="cubic"), "filter: 'cubic' is not a filter"),
    (dict(uv=(0.5, 0.5), lod=1, duv=(0, 0, 0, 0)), "give lod= or duv=, not both"),
    (dict(uv=(0.5, 0.5), size=(0, 4)), "size: each side must be an integer in [1, 4096]"),
    (dict(uv=(0.5, 0.5), lod_mode="fast"), "lod_mode: 'fast' is not a mode"),
    (dict(uv=(0.5, 0.5), texture=np.zeros((2, 2, 3), np.uint8), checker=2), "give texture= or checker=, not both"),
    (dict(map="sphere"), "map= needs point="),
    (dict(map="disc", point=(0, 0, 1)), "map: 'disc' is not a mapping"),
    (dict(map="sphere", point=(0, 0, 1), uv=(0.5, 0.5)), "uv=, lod= and duv= belong to a lookup"),
    (dict(map="sphere", point=(0, 0, 1), axis=(0, 0, 1), seam=(0, 0, 2)), "seam direction is parallel to the axis"),
    (dict(map="cylinder", point=(0, 0, 1), height=0), "height: the cylinder's height must be > 0"),
    (dict(map="sphere", point=(0, 0, 1), triangle=(1, 2, 3)), "triangle: expected 3 points"),
    (dict(uv=(0.5, 0.5), point=(1, 2, 3)), "point= and triangle= need map="),
])
def test_explain_texture_bad_arguments_are_value_errors(kwargs, message):
    with pytest.raises(ValueError, match=__import__("re").escape(message)):
        prism.explain_texture(**kwargs)


def test_explain_texture_missing_file_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError, match="cannot open"):
        prism.explain_texture(uv=(0.5, 0.5), texture=tmp_path / "none.png")
