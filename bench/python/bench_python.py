#!/usr/bin/env python3
"""prism's Python package against what Python users render with today, in one run.

The same 100k-triangle mesh at 640x480, colour (H, W, 3) uint8 and depth (H, W) float32 along the
optical axis into numpy, over the same 200 camera poses, with each renderer that runs headless here:
  prism           prism.Renderer (CPU, no GL)
  moderngl        moderngl standalone context (EGL, Mesa llvmpipe)
  vtk             VTK offscreen render window (GLX on Mesa llvmpipe, under Xvfb)
  open3d          Open3D's Visualizer with an invisible window (GLX on llvmpipe, under Xvfb)
  open3d-offscreen  Open3D's OffscreenRenderer (Filament, EGL headless), the one users are told
                  to use; tried every run, and reported as not running when it does not start
                  (Debian's build has no headless EGL)
Each runs in its own process. First frame: the issue's first-frame latency, the renderer's import,
set-up and first frame's arrays in that fresh process, after what every renderer pays alike (the
interpreter, numpy, the mesh arrays from an .npz); the whole time from the process start is printed
beside it. Per frame: the median and mean of the next `--frames` poses. Peak memory: the process's
maximum resident set (getrusage), and the same after the first frame. With --rounds N each
renderer runs N times, round-robin, and its best round counts (the smallest median frame and
first frame, the largest peak), so a machine whose load drifts during the run disturbs every
renderer alike; the load average is printed at the start and the end.

    /usr/bin/python3 bench/python/bench_python.py [--build build] [--frames 200] [--rounds 1] [--only prism,vtk]

prints a Markdown table (docs/PERFORMANCE.md, "Python") and writes BUILD/bench/python.csv.
"""

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time

W, H = 640, 480
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


# ---- the workload (the same for every renderer) ---------------------------------------------------

def bumpy_sphere(np, slices=224, stacks=224):
    """A sphere with a deterministic bump pattern: (slices x stacks x 2) = 100,352 triangles."""
    theta = np.linspace(0, np.pi, stacks + 1)
    phi = np.linspace(0, 2 * np.pi, slices + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    r = 1.0 + 0.04 * np.sin(7 * t) * np.cos(9 * p)
    v = np.stack([r * np.sin(t) * np.cos(p), r * np.cos(t), -r * np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    i = np.arange(stacks)[:, None] * (slices + 1) + np.arange(slices)[None, :]
    a, b = i.ravel(), (i + slices + 1).ravel()
    f = np.concatenate([np.stack([a, b, a + 1], 1), np.stack([a + 1, b, b + 1], 1)])
    # Counter-clockwise seen from outside.
    e = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    inward = np.einsum("ij,ij->i", e, v[f].mean(axis=1)) < 0
    f[inward] = f[inward][:, ::-1]
    # Area-weighted vertex normals, for the renderers that want them given.
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, f[:, k], e)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return v.astype(np.float32), f.astype(np.int32), n.astype(np.float32)


def poses(np, count):
    """Eyes on a turntable at distance 3.2, slightly above, looking at the origin."""
    out = []
    for k in range(count + 1):
        a = 2 * np.pi * k / max(count, 1)
        out.append((3.2 * np.sin(a), 0.8 + 0.3 * np.sin(3 * a), 3.2 * np.cos(a)))
    return out


FOVY, NEAR, FAR = 45.0, 0.5, 20.0


def look_at(np, eye, target=(0, 0, 0), up=(0, 1, 0)):
    eye, target, up = (np.asarray(x, dtype=np.float64) for x in (eye, target, up))
    w = eye - target
    w /= np.linalg.norm(w)
    u = np.cross(up, w)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = u, v, w
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(np, fovy, aspect, n, f):
    t = 1 / np.tan(np.radians(fovy) / 2)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = t / aspect, t
    m[2, 2], m[2, 3] = -(f + n) / (f - n), -2 * f * n / (f - n)
    m[3, 2] = -1
    return m


def window_to_z(np, d):
    """OpenGL window depth in [0, 1] -> z along the optical axis (0 where nothing: d == 1)."""
    zn = d.astype(np.float64) * 2 - 1
    z = 2 * NEAR * FAR / (FAR + NEAR - zn * (FAR - NEAR))
    return np.where(d >= 1, 0, z).astype(np.float32)


# ---- one renderer per process ---------------------------------------------------------------------

def run_prism(np, v, f, n, eyes, frames):
    t0 = time.perf_counter()
    import prism
    t1 = time.perf_counter()
    scene = prism.Scene()
    scene.add_mesh(v, f, normals=n, material=prism.Material(diffuse=(0.8, 0.7, 0.6)))
    scene.add_light(prism.Light.directional((-0.3, -0.5, -1)))
    t2 = time.perf_counter()
    r = prism.Renderer(W, H, threads=0)
    # Where the first frame's time goes: the import, the scene (add_mesh), the Renderer, and the
    # first frame's render and arrays (from Renderer.last_times).
    info = {"threads": r.threads, "render_ms": [], "arrays_ms": [],
            "first": {"import_ms": 1e3 * (t1 - t0), "scene_ms": 1e3 * (t2 - t1), "renderer_ms": 1e3 * (time.perf_counter() - t2)}}

    def frame(eye):
        out = r.render(scene, prism.Camera.look_at(eye, (0, 0, 0), fovy=FOVY, near=NEAR, far=FAR),
                       aovs=("color", "depth"))
        info["render_ms"].append(r.last_times["render_ms"])
        info["arrays_ms"].append(r.last_times["arrays_ms"])
        if len(info["render_ms"]) == 1:
            info["first"]["render_ms"] = r.last_times["render_ms"]
            info["first"]["arrays_ms"] = r.last_times["arrays_ms"]
        return out.color, out.depth
    return frame, info


VERT = """
#version 330
uniform mat4 mvp;
in vec3 in_pos; in vec3 in_norm;
out vec3 color;
void main() {
    vec3 l = normalize(vec3(0.3, 0.5, 1.0));
    color = vec3(0.8, 0.7, 0.6) * max(dot(in_norm, l), 0.0) + vec3(0.04);
    gl_Position = mvp * vec4(in_pos, 1.0);
}"""
FRAG = """
#version 330
in vec3 color; out vec4 frag;
void main() { frag = vec4(color, 1.0); }"""


def run_moderngl(np, v, f, n, eyes, frames):
    import moderngl
    ctx = moderngl.create_standalone_context(backend="egl")
    prog = ctx.program(vertex_shader=VERT, fragment_shader=FRAG)
    vbo = ctx.buffer(np.hstack([v, n]).astype("f4").tobytes())
    ibo = ctx.buffer(f.astype("i4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "3f 3f", "in_pos", "in_norm")], ibo)
    fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((W, H), 4)], depth_attachment=ctx.depth_renderbuffer((W, H)))
    fbo.use()
    ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
    proj = perspective(np, FOVY, W / H, NEAR, FAR)

    def frame(eye):
        mvp = (proj @ look_at(np, eye)).astype("f4")
        prog["mvp"].write(mvp.T.tobytes())  # column-major
        fbo.clear(0, 0, 0, 1, depth=1.0)
        vao.render()
        color = np.frombuffer(fbo.read(components=3), dtype=np.uint8).reshape(H, W, 3)[::-1].copy()
        depth = np.frombuffer(fbo.read(attachment=-1, dtype="f4"), dtype=np.float32).reshape(H, W)[::-1]
        return color, window_to_z(np, depth)
    return frame, {"GL_RENDERER": ctx.info["GL_RENDERER"]}


def run_vtk(np, v, f, n, eyes, frames):
    import vtk
    from vtk.util import numpy_support as ns
    pts = vtk.vtkPoints()
    pts.SetData(ns.numpy_to_vtk(v, deep=True))
    cells = vtk.vtkCellArray()
    cells.SetData(ns.numpy_to_vtk(np.arange(0, 3 * len(f) + 1, 3, dtype=np.int64), deep=True),
                  ns.numpy_to_vtk(f.astype(np.int64).ravel(), deep=True))
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    poly.SetPolys(cells)
    poly.GetPointData().SetNormals(ns.numpy_to_vtk(n, deep=True))
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(poly)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(0.8, 0.7, 0.6)
    ren = vtk.vtkRenderer()
    ren.AddActor(actor)
    rw = vtk.vtkRenderWindow()
    rw.SetOffScreenRendering(1)
    rw.SetSize(W, H)
    rw.AddRenderer(ren)
    cam = ren.GetActiveCamera()
    cam.SetViewAngle(FOVY)
    cam.SetFocalPoint(0, 0, 0)
    cam.SetViewUp(0, 1, 0)

    grab_rgb, grab_z = vtk.vtkWindowToImageFilter(), vtk.vtkWindowToImageFilter()
    for g in (grab_rgb, grab_z):
        g.SetInput(rw)
        g.ReadFrontBufferOff()
    grab_rgb.SetInputBufferTypeToRGB()
    grab_z.SetInputBufferTypeToZBuffer()

    def frame(eye):
        cam.SetPosition(*eye)
        cam.SetClippingRange(NEAR, FAR)
        rw.Render()
        grab_rgb.Modified()
        grab_rgb.Update()
        grab_z.Modified()
        grab_z.Update()
        rgb = grab_rgb.GetOutput().GetPointData().GetScalars()
        color = ns.vtk_to_numpy(rgb).reshape(H, W, 3)[::-1].copy()
        z = grab_z.GetOutput().GetPointData().GetScalars()
        depth = ns.vtk_to_numpy(z).reshape(H, W)[::-1]
        return color, window_to_z(np, depth)
    return frame, {"window": rw.GetClassName()}


def run_open3d(np, v, f, n, eyes, frames):
    import open3d as o3d
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v.astype(np.float64)),
                                     o3d.utility.Vector3iVector(f))
    mesh.vertex_normals = o3d.utility.Vector3dVector(n.astype(np.float64))
    mesh.paint_uniform_color((0.8, 0.7, 0.6))
    vis = o3d.visualization.Visualizer()
    vis.create_window(width=W, height=H, visible=False)
    vis.add_geometry(mesh)
    opt = vis.get_render_option()
    opt.background_color = np.zeros(3)
    ctl = vis.get_view_control()
    ctl.set_constant_z_near(NEAR)
    ctl.set_constant_z_far(FAR)
    fy = H / 2 / np.tan(np.radians(FOVY) / 2)
    params = ctl.convert_to_pinhole_camera_parameters()
    params.intrinsic = o3d.camera.PinholeCameraIntrinsic(W, H, fy, fy, W / 2 - 0.5, H / 2 - 0.5)

    def frame(eye):
        # Open3D's extrinsic is world-to-camera in OpenCV axes (y down, z forward).
        params.extrinsic = np.diag([1, -1, -1, 1]) @ look_at(np, eye)
        ctl.convert_from_pinhole_camera_parameters(params, allow_arbitrary=True)
        vis.poll_events()
        vis.update_renderer()
        color = (np.asarray(vis.capture_screen_float_buffer(do_render=True)) * 255 + 0.5).astype(np.uint8)
        depth = np.asarray(vis.capture_depth_float_buffer(do_render=True), dtype=np.float32)
        return color, depth
    return frame, {"path": "Visualizer(visible=False)"}


def run_open3d_offscreen(np, v, f, n, eyes, frames):
    import open3d as o3d
    rendering = o3d.visualization.rendering
    r = rendering.OffscreenRenderer(W, H)
    mesh = o3d.geometry.TriangleMesh(o3d.utility.Vector3dVector(v.astype(np.float64)),
                                     o3d.utility.Vector3iVector(f))
    mesh.vertex_normals = o3d.utility.Vector3dVector(n.astype(np.float64))
    mat = rendering.MaterialRecord()
    mat.shader = "defaultLit"
    mat.base_color = (0.8, 0.7, 0.6, 1.0)
    r.scene.add_geometry("mesh", mesh, mat)
    r.scene.set_background((0, 0, 0, 1))

    def frame(eye):
        r.setup_camera(FOVY, (0, 0, 0), eye, (0, 1, 0))
        color = np.asarray(r.render_to_image())
        depth = np.asarray(r.render_to_depth_image(z_in_view_space=True), dtype=np.float32)
        return color, np.where(np.isfinite(depth), depth, 0).astype(np.float32)
    return frame, {"path": "OffscreenRenderer"}


RUNNERS = {"prism": run_prism, "moderngl": run_moderngl, "vtk": run_vtk, "open3d": run_open3d,
           "open3d-offscreen": run_open3d_offscreen}
VERSIONS = {"moderngl": "import moderngl; print(moderngl.__version__)",
            "vtk": "import vtk; print(vtk.vtkVersion.GetVTKVersion())",
            "open3d": "import open3d; print(open3d.__version__)"}
NEEDS_DISPLAY = {"vtk", "open3d", "open3d-offscreen"}


def child(name, frames):
    """Runs in the benchmark's child process; prints one JSON line."""
    import resource
    start = float(os.environ["PRISM_BENCH_T0"])
    import numpy as np
    with np.load(os.environ["PRISM_BENCH_MESH"]) as m:
        v, f, n = m["v"], m["f"], m["n"]
    before_renderer = time.time() - start
    eyes = poses(np, frames)
    frame, info = RUNNERS[name](np, v, f, n, eyes, frames)
    color, depth = frame(eyes[0])
    first = time.time() - start
    assert color.shape == (H, W, 3) and color.dtype == np.uint8 and depth.shape == (H, W)
    covered = float((depth > 0).mean())
    rss_first = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    times = []
    for eye in eyes[1:]:
        t0 = time.perf_counter()
        color, depth = frame(eye)
        times.append(time.perf_counter() - t0)
    times.sort()
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for key in ("render_ms", "arrays_ms"):
        if key in info:
            values = sorted(info[key][1:])
            info[key] = values[len(values) // 2]
    print(json.dumps({"name": name, "triangles": int(len(f)), "first_s": first, "before_renderer_s": before_renderer,
                      "frame_ms_median": 1e3 * times[len(times) // 2], "frame_ms_mean": 1e3 * sum(times) / len(times),
                      "peak_mb": peak / 1024, "rss_after_first_mb": rss_first / 1024, "covered": covered,
                      "info": info}))


def run_child(name, args, env):
    """One run of one renderer in a fresh process: its JSON line, or (None, why it did not run)."""
    cmd = [sys.executable, os.path.abspath(__file__), "--child", name, "--frames", str(args.frames)]
    if name in NEEDS_DISPLAY and not env.get("DISPLAY"):
        if not shutil.which("xvfb-run"):
            return None, "needs a display and xvfb-run is not installed"
        cmd = ["xvfb-run", "-a", "-s", f"-screen 0 {W}x{H}x24"] + cmd
    env = dict(env, PRISM_BENCH_T0=repr(time.time()))
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    line = [l for l in p.stdout.splitlines() if l.startswith("{")]
    if p.returncode != 0 or not line:
        clean = [l.replace("\x1b[1;31m", "").replace("\x1b[0;m", "").strip() for l in p.stderr.splitlines()]
        lines = [l for l in clean if l and not l.startswith(("File ", "Traceback", "^"))]
        return None, f"did not run: {(lines or ['no output'])[-1][:240]}"
    return json.loads(line[-1]), None


def version_of(name, env):
    code = VERSIONS.get(name.split("-")[0])
    if not code:
        return ""
    p = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    return p.stdout.strip() if p.returncode == 0 else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"), help="the CMake build with python/prism")
    ap.add_argument("--frames", type=int, default=200)
    ap.add_argument("--rounds", type=int, default=1, help="runs of each renderer, round-robin; the best counts")
    ap.add_argument("--only", default=",".join(RUNNERS), help="comma-separated: " + ",".join(RUNNERS))
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child, args.frames)

    import numpy as np
    mesh = os.path.join(args.build, "bench", "python-mesh.npz")
    os.makedirs(os.path.dirname(mesh), exist_ok=True)
    v, f, n = bumpy_sphere(np)
    np.savez(mesh, v=v, f=f, n=n)
    env = dict(os.environ)
    env["PRISM_BENCH_MESH"] = mesh
    env["PYTHONPATH"] = os.path.join(os.path.abspath(args.build), "python") + os.pathsep + env.get("PYTHONPATH", "")
    names = args.only.split(",")
    load_start = os.getloadavg()
    runs, missing = {name: [] for name in names}, {}
    for _ in range(max(args.rounds, 1)):
        for name in names:
            if name in missing:
                continue
            row, why = run_child(name, args, env)
            if row:
                runs[name].append(row)
            elif not runs[name]:
                missing[name] = why
    load_end = os.getloadavg()
    rows = []
    for name in names:
        if not runs[name]:
            continue
        best = dict(min(runs[name], key=lambda r: r["frame_ms_median"]))
        first = min(runs[name], key=lambda r: r["first_s"])
        best["first_s"], best["before_renderer_s"] = first["first_s"], first["before_renderer_s"]
        # The first-frame latency: the renderer's import, set-up and first frame, in a
        # fresh process (the interpreter, numpy and the mesh arrays before it are the same for all).
        best["own_first_s"] = min(r["first_s"] - r["before_renderer_s"] for r in runs[name])
        best["peak_mb"] = max(r["peak_mb"] for r in runs[name])
        best["rss_after_first_mb"] = max(r["rss_after_first_mb"] for r in runs[name])
        best["version"] = version_of(name, env)
        rows.append(best)

    if not rows:
        print("no renderer ran", file=sys.stderr)
        return 1
    others = [r for r in rows if r["name"] != "prism"]
    fastest_frame = min((r["frame_ms_median"] for r in others), default=None)
    fastest_first = min((r["own_first_s"] for r in others), default=None)
    prism_row = next((r for r in rows if r["name"] == "prism"), None)
    print(f"640x480, {rows[0]['triangles']} triangles, colour + depth into numpy, {args.frames} poses, "
          f"best of {max(args.rounds, 1)} round(s) (prism threads: {prism_row['info'].get('threads') if prism_row else '-'}); "
          f"load average {load_start[0]:.2f} at the start, {load_end[0]:.2f} at the end\n")
    print("| renderer | per frame, median (ms) | mean (ms) | x fastest other | first frame: import + set-up + first frame (s) | x fastest other | process start to first frame (s) | peak memory (MB) | after first frame (MB) |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        rf = f"{r['frame_ms_median'] / fastest_frame:.2f}" if fastest_frame else "-"
        rl = f"{r['own_first_s'] / fastest_first:.2f}" if fastest_first else "-"
        label = r["name"] + (f" {r['version']}" if r.get("version") else "")
        print(f"| {label} | {r['frame_ms_median']:.2f} | {r['frame_ms_mean']:.2f} | {rf} | {r['own_first_s']:.3f} | {rl} | "
              f"{r['first_s']:.3f} | {r['peak_mb']:.0f} | {r['rss_after_first_mb']:.0f} |")
    for r in rows:
        if "arrays_ms" in r["info"]:
            a, fr = r["info"]["arrays_ms"], r["info"]["render_ms"]
            print(f"\n{r['name']}: of a frame's median, {fr:.2f} ms render and {a:.2f} ms making the fresh numpy arrays "
                  f"(allocate, flip rows, RGBA -> RGB, depth from distance): {100 * a / (a + fr):.1f} %")
    if prism_row and "first" in prism_row["info"]:
        ff = prism_row["info"]["first"]
        print("\nprism's first frame (its best round): " + ", ".join(f"{k[:-3]} {v:.1f} ms" for k, v in ff.items()))
    if prism_row and fastest_frame:
        pf, pl = prism_row["frame_ms_median"] / fastest_frame, prism_row["own_first_s"] / fastest_first
        growth = prism_row["peak_mb"] - prism_row["rss_after_first_mb"]
        print(f"\ngoals: per frame {pf:.2f} x the fastest other ({'met' if pf <= 0.3 else 'not met'}, <= 0.3); "
              f"first frame {pl:.2f} x ({'met' if pl <= 0.1 else 'not met'}, <= 0.1); "
              f"memory after the first frame +{growth:.0f} MB over {args.frames} frames")
    for name, why in missing.items():
        print(f"\n{name}: {why}")
    out = os.path.join(args.build, "bench", "python.csv")
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["renderer", "triangles", "frame_ms_median", "frame_ms_mean", "own_first_s", "first_s", "peak_mb",
                    "covered"])
        for r in rows:
            w.writerow([r["name"], r["triangles"], f"{r['frame_ms_median']:.3f}", f"{r['frame_ms_mean']:.3f}",
                        f"{r['own_first_s']:.4f}", f"{r['first_s']:.4f}", f"{r['peak_mb']:.1f}", f"{r['covered']:.4f}"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
