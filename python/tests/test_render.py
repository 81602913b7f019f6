"""Values, not shapes: what prism.Renderer returns against analytic results, the pinhole
model, the CLI's own files and itself at other thread counts."""

import subprocess
import threading

import numpy as np
import pytest

import prism
from conftest import quad, rss_bytes, uv_sphere

W, H = 96, 72


def k_matrix(fx, fy, cx, cy):
    return np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], dtype=np.float64)


def pose_yaw(deg, t):
    a = np.radians(deg)
    m = np.eye(4)
    m[0, 0], m[0, 2], m[2, 0], m[2, 2] = np.cos(a), np.sin(a), -np.sin(a), np.cos(a)
    m[:3, 3] = t
    return m


def sphere_scene(center=(0.0, 0.0, 5.0), radius=1.0):
    scene = prism.Scene()
    v, f, n = uv_sphere(radius, center, slices=192, stacks=96)
    scene.add_mesh(v, f, normals=n)
    scene.add_light(prism.Light.directional((0, 0, 1)))
    return scene


@pytest.mark.parametrize("kind", ["raster", "raycast"])
def test_distance_of_a_sphere_is_the_analytic_one(kind):
    # Camera at the origin looking along +z (OpenCV axes, identity pose): pixel (i, j) sees along
    # d = ((i - cx) / fx, (j - cy) / fy, 1).
    fx, fy, cx, cy = 150.0, 150.0, (W - 1) / 2, (H - 1) / 2
    cam = prism.Camera.from_intrinsics(k_matrix(fx, fy, cx, cy), W, H, near=0.5, far=20)
    out = prism.Renderer(W, H, threads=2).render(sphere_scene(), cam, renderer=kind, aovs=("distance", "depth"))
    i, j = np.meshgrid(np.arange(W), np.arange(H))
    d = np.stack([(i - cx) / fx, (j - cy) / fy, np.ones_like(i, dtype=float)], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    c = np.array([0.0, 0.0, 5.0])
    b = d @ c
    disc = b * b - (c @ c - 1.0)
    hit = disc > 0.05  # away from the silhouette, where the tessellation decides
    t = b - np.sqrt(np.where(disc > 0, disc, 0))
    assert hit.sum() > 1000
    # 192 x 96 facets of a unit sphere lie within 3e-4 of it; the rasterizer also snaps vertices
    # to 1/256 pixel (about 1.3e-4 here, sideways). Along a ray that meets the surface at
    # incidence a both are stretched by 1 / cos(a) (cos(a) = sqrt(disc) / r).
    cos_incidence = np.sqrt(np.where(disc > 0, disc, 0))
    err = np.abs(out.distance - t)
    assert np.all(err[hit] <= 4.5e-4 / cos_incidence[hit]), err[hit].max()
    assert err[disc > 0.5].max() < 4.5e-4
    assert np.all(np.isinf(out.distance[disc < -0.05]))
    assert np.all(out.depth[disc < -0.05] == 0)


def test_depth_is_distance_times_cos_of_the_angle_to_the_axis():
    fx, fy, cx, cy = 90.0, 70.0, 40.25, 30.5
    pose = pose_yaw(20, (0.3, -0.2, 0.0))
    cam = prism.Camera.from_intrinsics(k_matrix(fx, fy, cx, cy), W, H, pose=pose, near=0.5, far=20)
    scene = sphere_scene(center=tuple(pose[:3, :3] @ [0, 0, 4] + pose[:3, 3]))
    out = prism.Renderer(W, H).render(scene, cam, aovs=("distance", "depth"))
    i, j = np.meshgrid(np.arange(W), np.arange(H))
    cos = 1 / np.sqrt(((i - cx) / fx) ** 2 + ((j - cy) / fy) ** 2 + 1)
    hit = np.isfinite(out.distance)
    assert 500 < hit.sum() < W * H
    np.testing.assert_allclose(out.depth[hit], out.distance[hit] * cos[hit], rtol=2e-6)
    assert np.all(out.depth[~hit] == 0)
    # A look-at camera: the same relation with the symmetric frustum of fovy.
    cam2 = prism.Camera.look_at((0, 0, 0), (0, 0, -1), fovy=50, near=0.5, far=20)
    out2 = prism.Renderer(W, H).render(sphere_scene(center=(0.5, 0.2, -4)), cam2, aovs=("distance", "depth"))
    th = np.tan(np.radians(25))
    x = (2 * (i + 0.5) / W - 1) * th * W / H
    y = (1 - 2 * (j + 0.5) / H) * th
    hit = np.isfinite(out2.distance)
    np.testing.assert_allclose(out2.depth[hit], out2.distance[hit] / np.sqrt(x * x + y * y + 1)[hit], rtol=2e-6)


@pytest.mark.parametrize("convention", ["opencv", "opengl"])
def test_a_point_projected_with_k_lands_on_its_pixel(convention):
    fx, fy, cx, cy = 110.0, 95.0, 41.3, 37.8
    pose = pose_yaw(-25, (0.4, 0.1, -0.3))
    cam = prism.Camera.from_intrinsics(k_matrix(fx, fy, cx, cy), W, H, pose=pose, near=0.1, far=50,
                                       convention=convention)
    r = prism.Renderer(W, H, threads=1)
    rng = np.random.default_rng(7)
    for _ in range(12):
        # A point in OpenCV camera coordinates, in view.
        z = rng.uniform(1.5, 6)
        u, v = rng.uniform(5, W - 6), rng.uniform(5, H - 6)
        pc = np.array([(u - cx) * z / fx, (v - cy) * z / fy, z])
        # A square facing the camera, 2.5 pixels each side of the point.
        a = 2.5 * z / fx
        corners = pc + np.array([[-a, -a, 0], [a, -a, 0], [a, a, 0], [-a, a, 0]])
        local = corners if convention == "opencv" else corners * [1, -1, -1]
        scene = prism.Scene()
        scene.add_mesh(local @ pose[:3, :3].T + pose[:3, 3], np.array([[0, 1, 2], [0, 2, 3]]))
        out = r.render(scene, cam, aovs=("object_id",), cull="none")
        rows, cols = np.nonzero(out.object_id == 0)
        assert len(rows) >= 1, (u, v)
        # OpenCV's pixel i covers u in [i - 0.5, i + 0.5).
        assert abs(cols.mean() - u) <= 0.5 and abs(rows.mean() - v) <= 0.5, (u, v, cols, rows)


def test_opengl_convention_is_the_opencv_pose_with_y_and_z_flipped():
    K = k_matrix(100, 100, 47.5, 35.5)
    pose = pose_yaw(15, (0.2, 0.0, -1.0))
    scene = sphere_scene(center=tuple(pose[:3, :3] @ [0.3, 0.1, 4] + pose[:3, 3]))
    r = prism.Renderer(W, H)
    cv = r.render(scene, prism.Camera.from_intrinsics(K, W, H, pose=pose, convention="opencv"), aovs=prism.AOVS)
    gl = r.render(scene, prism.Camera.from_intrinsics(K, W, H, pose=pose @ np.diag([1, -1, -1, 1]),
                                                      convention="opengl"), aovs=prism.AOVS)
    for name in prism.AOVS:
        assert getattr(cv, name).tobytes() == getattr(gl, name).tobytes(), name
    # The same pose matrix read with OpenGL's axes looks the other way: the sphere is behind it.
    back = r.render(scene, prism.Camera.from_intrinsics(K, W, H, pose=pose, convention="opengl"), aovs=("depth",))
    assert np.isfinite(cv.distance).sum() > 500 and np.all(back.depth == 0)
    # And y: a sphere above the axis (-y in OpenCV, +y in OpenGL's frame) is in the top half.
    up = sphere_scene(center=(0, -1.0, 4), radius=0.3)
    top = r.render(up, prism.Camera.from_intrinsics(K, W, H), aovs=("object_id",)).object_id
    assert (top[: H // 2] == 0).sum() > 50 and (top[H // 2:] == 0).sum() == 0


def test_object_id_masks_of_two_overlapping_meshes():
    # Orthographic, 64 x 64 pixels over [-1, 1]^2: pixel edges every 1/32, the squares' edges on
    # them, so the expected masks are exact.
    n = 64
    scene = prism.Scene()
    back = scene.add_mesh(*quad(-0.75, 0.25, -0.5, 0.5, -1.0))
    front = scene.add_mesh(*quad(-0.25, 0.75, -0.25, 0.75, 0.0), material=prism.Material(emission=(1, 0, 0)))
    assert (back, front) == (0, 1)
    cam = prism.Camera.look_at((0, 0, 5), (0, 0, 0), ortho=1.0, near=1, far=10)
    out = prism.Renderer(n, n).render(scene, cam, aovs=("object_id", "triangle_id", "color"))
    x = (np.arange(n) + 0.5) / n * 2 - 1
    X, Y = np.meshgrid(x, -x)  # row 0 at the top: y = +1
    in_back = (X > -0.75) & (X < 0.25) & (Y > -0.5) & (Y < 0.5)
    in_front = (X > -0.25) & (X < 0.75) & (Y > -0.25) & (Y < 0.75)
    expect = np.where(in_front, front, np.where(in_back, back, -1))
    np.testing.assert_array_equal(out.object_id, expect)
    # triangle ids: the back square's are 0-1, the front's 2-3; the mask is what they say.
    np.testing.assert_array_equal(out.triangle_id >= 2, expect == front)
    red = out.color[expect == front].astype(int)
    assert np.all(red[:, 0] > red[:, 1]) and np.all(red[:, 1] == red[:, 2])


def test_normals_and_uvs_are_nan_where_nothing_was_drawn():
    scene = prism.Scene()
    v, f = quad(-0.5, 0.5, -0.5, 0.5, 0)
    uvs = np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32)
    scene.add_mesh(v, f, uvs=uvs)
    cam = prism.Camera.look_at((0, 0, 3), (0, 0, 0), ortho=1.0)
    out = prism.Renderer(32, 32).render(scene, cam, aovs=("normal", "uv", "distance"))
    hit = np.isfinite(out.distance)
    assert np.all(np.isnan(out.normal[~hit])) and np.all(np.isnan(out.uv[~hit]))
    np.testing.assert_allclose(out.normal[hit], [[0, 0, 1]] * int(hit.sum()), atol=1e-6)
    # u grows to the right, v upwards (t = 0 at the bottom, OpenGL's convention).
    rows, cols = np.nonzero(hit)
    assert out.uv[rows.min(), cols.max(), 0] > 0.9 and out.uv[rows.min(), cols.max(), 1] > 0.9
    assert out.uv[rows.max(), cols.min(), 0] < 0.1 and out.uv[rows.max(), cols.min(), 1] < 0.1


def test_texture_from_numpy_keeps_its_top_row_at_the_top():
    tex = np.zeros((2, 2, 3), dtype=np.uint8)
    tex[0, 0] = (255, 0, 0)      # top left: red
    tex[0, 1] = (0, 255, 0)      # top right: green
    tex[1, 0] = (0, 0, 255)      # bottom left: blue
    tex[1, 1] = (255, 255, 255)  # bottom right: white
    mat = prism.Material(diffuse=(1, 1, 1), ambient=(0, 0, 0), emission=(0, 0, 0),
                         texture=prism.Texture(tex, wrap="clamp", filter="nearest"))
    scene = prism.Scene()
    v, f = quad(-1, 1, -1, 1, 0)
    scene.add_mesh(v, f, uvs=np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=np.float32), material=mat)
    scene.add_light(prism.Light.directional((0, 0, -1)))
    scene.ambient = (0, 0, 0)
    out = prism.Renderer(40, 40).render(scene, prism.Camera.look_at((0, 0, 3), ortho=1.0), aovs=("color",))
    c = out.color
    assert tuple(c[10, 10]) == (255, 0, 0) and tuple(c[10, 30]) == (0, 255, 0)
    assert tuple(c[30, 10]) == (0, 0, 255) and tuple(c[30, 30]) == (255, 255, 255)


def scene_file_args(path):
    import json
    with open(path) as f:
        return json.load(f).get("render", {})


@pytest.mark.parametrize("name,kind", [("lights.json", "raster"), ("teapot.json", "raster"), ("mirrors.json", "raycast")])
def test_bytes_equal_the_clis_png_and_pfm(cli, root, tmp_path, name, kind):
    path = root / "scenes" / name
    w, h = 161, 100  # an odd width: the vector and scalar paths of the RGBA -> RGB packing both run
    subprocess.run([cli, "render", str(path), "--width", str(w), "--height", str(h), "--renderer", kind, "-q",
                    "-o", str(tmp_path / "cli.png"), "--distance-out", str(tmp_path / "cli-dist.pfm"),
                    "--normal-out", str(tmp_path / "cli-n.pfm"), "--uv-out", str(tmp_path / "cli-uv.pfm")],
                   check=True)
    scene = prism.load(path)
    samples = scene_file_args(path).get("samples", 1)
    out = prism.Renderer(w, h, samples=samples).render(scene, renderer=kind, aovs=("color", "distance", "normal", "uv"))
    prism.write_png(tmp_path / "py.png", out.color)
    prism.write_pfm(tmp_path / "py-dist.pfm", out.distance)
    prism.write_pfm(tmp_path / "py-n.pfm", np.nan_to_num(out.normal, nan=0.0))
    uv3 = np.concatenate([out.uv, np.zeros((h, w, 1), np.float32)], axis=-1)
    prism.write_pfm(tmp_path / "py-uv.pfm", uv3)
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cli.png").read_bytes()
    assert (tmp_path / "py-dist.pfm").read_bytes() == (tmp_path / "cli-dist.pfm").read_bytes()
    assert (tmp_path / "py-n.pfm").read_bytes() == (tmp_path / "cli-n.pfm").read_bytes()
    assert (tmp_path / "py-uv.pfm").read_bytes() == (tmp_path / "cli-uv.pfm").read_bytes()
    assert prism.Image(out.color).to_png() == (tmp_path / "cli.png").read_bytes()


def test_depth_is_the_distance_over_the_ray_length_rounded_once():
    """The exact value: float32(distance / sqrt(px^2 + py^2 + 1)) computed in double, for every
    pixel of an odd width (the vector and scalar paths of the conversion both run) at 1 to 3
    threads (the arrays are filled in bands of rows); orthographic depth is the distance."""
    w, h = 101, 37
    scene = sphere_scene(center=(0.2, -0.1, -3))
    cam = prism.Camera.look_at((0, 0, 0), (0, 0, -1), fovy=50, near=0.5, far=20)
    hh = np.float32(np.tan(np.float32(np.radians(np.float32(50))) * np.float32(0.5)))
    hw = np.float32(hh * np.float32(w) / np.float32(h))
    px = (2.0 * (np.arange(w) + 0.5) / w - 1.0) * np.float64(hw)
    py = (2.0 * (np.arange(h)[::-1] + 0.5) / h - 1.0) * np.float64(hh)  # row 0 is the top
    for threads in (1, 2, 3):
        out = prism.Renderer(w, h, threads=threads).render(scene, cam, aovs=("distance", "depth"))
        d = out.distance.astype(np.float64)
        want = np.where(np.isinf(d), 0, d / np.sqrt(px[None, :] ** 2 + py[:, None] ** 2 + 1.0)).astype(np.float32)
        assert 500 < np.isfinite(d).sum() < w * h
        assert out.depth.tobytes() == want.tobytes(), threads
    ortho = prism.Renderer(w, h).render(scene, prism.Camera.look_at((0, 0, 0), (0, 0, -1), ortho=1.5),
                                        aovs=("distance", "depth"))
    assert ortho.depth.tobytes() == np.where(np.isinf(ortho.distance), 0, ortho.distance).astype(np.float32).tobytes()


def test_same_bytes_at_any_thread_count():
    scene = sphere_scene()
    v, f = quad(-3, 3, -3, 3, 3.5)
    scene.add_mesh(v, f)
    cam = prism.Camera.look_at((0.5, 0.5, -1), (0, 0, 5), near=0.1, far=20)
    for kind in ("raster", "raycast"):
        ref = prism.Renderer(W, H, threads=1).render(scene, cam, renderer=kind, aovs=prism.AOVS)
        for threads in (2, 3, 0):
            out = prism.Renderer(W, H, threads=threads).render(scene, cam, renderer=kind, aovs=prism.AOVS)
            for name in prism.AOVS:
                assert getattr(out, name).tobytes() == getattr(ref, name).tobytes(), (kind, threads, name)


def test_arrays_are_fresh_each_frame():
    scene = sphere_scene()
    r = prism.Renderer(W, H)
    a = r.render(scene, prism.Camera.look_at((0, 0, 0), (0, 0, 5)), aovs=("color", "depth"))
    keep = a.depth.copy()
    r.render(scene, prism.Camera.look_at((0, 0, 0), (0, 3, 5)), aovs=("color", "depth"))
    np.testing.assert_array_equal(a.depth, keep)
    assert a.color.flags.owndata or a.color.base is not None
    assert a.color.flags.writeable
    # Plain C-ordered arrays (what OpenCV and PIL take as they are), not views of the renderer's.
    for name in ("color", "depth"):
        arr = getattr(a, name)
        assert arr.flags.c_contiguous and arr.flags.owndata, name


def test_renderers_in_python_threads_release_the_gil_and_agree():
    scene = sphere_scene()
    cams = [prism.Camera.look_at((0.3 * k, 0, 0), (0, 0, 5)) for k in range(4)]
    serial = [prism.Renderer(W, H, threads=1).render(scene, c, aovs=("color", "depth")) for c in cams]
    results = [None] * 4

    def work(k):
        r = prism.Renderer(W, H, threads=1)
        for _ in range(3):
            results[k] = r.render(scene, cams[k], aovs=("color", "depth"))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(4):
        assert results[k].color.tobytes() == serial[k].color.tobytes()
        assert results[k].depth.tobytes() == serial[k].depth.tobytes()
    # While one long render runs, another Python thread keeps running (the GIL is released).
    big = prism.Renderer(640, 480, threads=1)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)

    counter = threading.Thread(target=count)
    counter.start()
    try:
        before = len(ticks)
        big.render(scene, cams[0], renderer="raycast", shadows=True, aovs=prism.AOVS)
        during = len(ticks) - before
    finally:
        stop.set()
        counter.join()
    assert during > 1000


def test_memory_is_flat_over_2000_frames():
    scene = prism.Scene()
    v, f, n = uv_sphere(1.0, (0, 0, 5), slices=24, stacks=12)
    scene.add_mesh(v, f, normals=n, uvs=v[:, :2])
    scene.add_light(prism.Light.point((1, 2, 0)))
    r = prism.Renderer(48, 32, threads=1)
    cams = [prism.Camera.look_at((np.sin(a), 0, 5 - 5 * np.cos(a)), (0, 0, 5)) for a in np.linspace(0, 6, 7)]
    for i in range(100):
        r.render(scene, cams[i % 7], aovs=prism.AOVS)
    start = rss_bytes()
    for i in range(1900):
        out = r.render(scene, cams[i % 7], aovs=prism.AOVS)
    growth = rss_bytes() - start
    assert out.color.shape == (32, 48, 3)
    assert growth < 2 * 1024 * 1024, growth


def test_loaded_scene_keeps_its_camera_and_lights(root):
    scene = prism.load(root / "scenes" / "lights.json")
    assert scene.light_count >= 3 and scene.camera.eye == pytest.approx((0, 5, 9))
    assert scene.size == (800, 500)


def test_only_the_aovs_asked_for_are_returned():
    out = prism.Renderer(W, H).render(sphere_scene(), prism.Camera.look_at((0, 0, 0), (0, 0, 5)), aovs=("depth",))
    assert out.aovs == ("depth",)
    with pytest.raises(AttributeError, match=r"out.color was not rendered: ask for it with render\(\.\.\., aovs="):
        out.color
    assert out.depth.dtype == np.float32 and out.depth.shape == (H, W)


def test_one_renderer_shared_by_threads_renders_one_frame_at_a_time():
    scene = sphere_scene()
    cams = [prism.Camera.look_at((0.4 * k, 0.1, 0), (0, 0, 5)) for k in range(3)]
    r = prism.Renderer(W, H, threads=2)
    serial = [r.render(scene, c, aovs=("color", "object_id")) for c in cams]
    results = {}

    def work(k):
        for _ in range(4):
            results[k] = r.render(scene, cams[k], aovs=("color", "object_id"))

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in range(3):
        assert results[k].color.tobytes() == serial[k].color.tobytes()
        assert results[k].object_id.tobytes() == serial[k].object_id.tobytes()


def test_float32_and_int32_inputs_give_the_float64_and_int64_scene():
    """add_mesh reads float32 and int32 arrays in place: the same pixels as the same mesh given
    as float64 and int64 (and as a non-contiguous float32 view, which is converted)."""
    v, f, n = uv_sphere(1.0, (0.0, 0.0, 5.0), slices=48, stacks=24)
    cam = prism.Camera.look_at((0.2, 0.3, 0), (0, 0, 5))
    outs = []
    for vv, ff, nn in [(v.astype(np.float64), f.astype(np.int64), n.astype(np.float64)),
                       (v.astype(np.float32), f.astype(np.int32), n.astype(np.float32)),
                       (np.asfortranarray(v.astype(np.float32)), f.astype(np.uint16), n.astype(np.float32)[::1])]:
        scene = prism.Scene()
        scene.add_mesh(vv, ff, normals=nn)
        scene.add_light(prism.Light.directional((0, 0, 1)))
        outs.append(prism.Renderer(W, H).render(scene, cam, aovs=("color", "distance", "triangle_id")))
    assert (outs[0].triangle_id >= 0).sum() > 500
    for o in outs[1:]:
        for name in ("color", "distance", "triangle_id"):
            assert getattr(o, name).tobytes() == getattr(outs[0], name).tobytes(), name


@pytest.mark.parametrize("kind", ["raster", "raycast"])
def test_fog_blends_by_eye_plane_depth(kind):
    # OpenGL's GL_LINEAR fog: f = (end - z) / (end - start) with z the eye-plane depth, which is
    # the depth AOV here; the colour becomes f c + (1 - f) fog_color, the background untouched.
    cam = prism.Camera.from_intrinsics(k_matrix(150.0, 150.0, (W - 1) / 2, (H - 1) / 2), W, H, near=0.5, far=20)
    r = prism.Renderer(W, H, threads=2)
    scene = sphere_scene()
    plain = r.render(scene, cam, renderer=kind, aovs=("color", "depth"))
    assert scene.fog == "off"
    scene.fog = "linear"
    scene.fog_start, scene.fog_end, scene.fog_color = 3.5, 6.0, (1, 1, 1)
    assert (scene.fog, scene.fog_start, scene.fog_end, scene.fog_color) == ("linear", 3.5, 6.0, (1.0, 1.0, 1.0))
    fogged = r.render(scene, cam, renderer=kind, aovs=("color",))
    hit = plain.depth > 0
    assert hit.sum() > 1000
    f = np.clip((6.0 - plain.depth) / 2.5, 0, 1)[..., None]
    want = f * plain.color.astype(float) + (1 - f) * 255
    err = np.abs(fogged.color.astype(float) - want)[hit]
    assert err.max() <= 1.01, err.max()
    assert np.array_equal(fogged.color[~hit], plain.color[~hit])
    with pytest.raises(ValueError):
        scene.fog = "fast"
    with pytest.raises(ValueError):
        scene.fog_end = 3.5  # linear fog with end == start
    with pytest.raises(ValueError):
        scene.fog_density = -1


@pytest.mark.parametrize("kind", ["raster", "raycast"])
def test_translucent_quad_blends_over_the_sphere(kind):
    # A quad of opacity 0.4, emission only (its colour is its emission), in front of the sphere:
    # each covered pixel is 0.4 e + 0.6 c, c the picture without it; the depth stays the sphere's
    # (a blended surface writes no depth). The mode names are prism render --transparency's.
    cam = prism.Camera.from_intrinsics(k_matrix(150.0, 150.0, (W - 1) / 2, (H - 1) / 2), W, H, near=0.5, far=20)
    r = prism.Renderer(W, H, threads=2)
    scene = sphere_scene()
    plain = r.render(scene, cam, renderer=kind, aovs=("color", "depth"))
    v, f = quad(-0.5, 0.5, -0.4, 0.4, 3.0)
    glass = prism.Material(diffuse=(0, 0, 0), ambient=(0, 0, 0), emission=(1.0, 0.5, 0.0), opacity=0.4)
    assert (glass.opacity, glass.alpha_mode, glass.alpha_cutoff) == (pytest.approx(0.4), "blend", 0.5)
    scene.add_mesh(v, f[:, ::-1], material=glass)  # facing the camera (-z)
    assert scene.transparency == "sorted"
    for mode in ("sorted", "unsorted", "oit"):
        scene.transparency = mode
        out = r.render(scene, cam, renderer=kind, aovs=("color", "depth"))
        want = 0.4 * np.array([255.0, 127.5, 0.0]) + 0.6 * plain.color.astype(float)
        inside = np.zeros((H, W), bool)
        inside[H // 2 - 15:H // 2 + 15, W // 2 - 20:W // 2 + 20] = True  # well inside the quad (50 x 40 px)
        err = np.abs(out.color.astype(float) - want)[inside]
        assert err.max() <= 1.51, (mode, err.max())
        assert np.array_equal(out.depth, plain.depth), mode
    with pytest.raises(ValueError):
        scene.transparency = "peeling"
    with pytest.raises(ValueError):
        prism.Material(opacity=1.5)
    with pytest.raises(ValueError):
        prism.Material(alpha_mode="glass")
    assert prism.Material(opacity=0.5, alpha_mode="mask").alpha_mode == "mask"
