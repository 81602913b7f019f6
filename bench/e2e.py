#!/usr/bin/env python3
"""End-to-end benchmark (make bench's `e2e` table, docs/PERFORMANCE.md): what a user waits for.

For each model and size, the whole process of
  prism render FILE -o out.png --width W --height H
against the OpenGL fixed-function reference program on OSMesa/llvmpipe
(build/bench/prism_bench_osmesa_render: the same loader, GL draw, stb PNG) and `f3d --output`
(Mesa llvmpipe under one Xvfb server, started once), each run N times in turn; the medians of
wall time, of peak resident memory and of CPU time (user + system: what a loaded machine does
not inflate) of each child, the ratios prism / reference (wall, and CPU: "cpu" columns),
and prism's own per-stage breakdown (`--stats`: load = parse, prepare, render, encode, write, in
ms, medians) and its minor page faults (kfault: thousands, median; GNU time's %R), with prism's
peak memory against the issue's budget: 1.3 x (file bytes + framebuffer (colour and depth, 8
bytes a pixel) + the mesh in memory (positions, normals, uvs and colours as the file has them,
indices)), from `prism info --json`.

  bench/e2e.py BUILD_DIR [--runs N] [--csv FILE]

The models are written into BUILD_DIR/bench/e2e/ the first time (no download): Wuson.ply from
assimp's test models (256x256), a 96k-triangle OBJ (1920x1080) and a 1M-triangle binary PLY
(1920x1080), both generated here.
"""
import argparse, json, math, os, shutil, signal, statistics, struct, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))


def write_knot_obj(path, nu=400, nv=120):
    """A torus knot tube: nu * nv * 2 triangles, OBJ text with v and f (the loader computes normals)."""
    with open(path, "w") as f:
        f.write("# torus knot tube, %d triangles (bench/e2e.py)\n" % (nu * nv * 2))
        for i in range(nu):
            t = 2 * math.pi * i / nu
            r = 2 + math.cos(3 * t)
            c = (r * math.cos(2 * t), r * math.sin(2 * t), -math.sin(3 * t))
            t2 = t + 1e-3
            r2 = 2 + math.cos(3 * t2)
            c2 = (r2 * math.cos(2 * t2), r2 * math.sin(2 * t2), -math.sin(3 * t2))
            tan = [c2[k] - c[k] for k in range(3)]
            l = math.sqrt(sum(x * x for x in tan)); tan = [x / l for x in tan]
            up = (0.0, 0.0, 1.0)
            n = (tan[1] * up[2] - tan[2] * up[1], tan[2] * up[0] - tan[0] * up[2], tan[0] * up[1] - tan[1] * up[0])
            l = math.sqrt(sum(x * x for x in n)); n = [x / l for x in n]
            b = (tan[1] * n[2] - tan[2] * n[1], tan[2] * n[0] - tan[0] * n[2], tan[0] * n[1] - tan[1] * n[0])
            for j in range(nv):
                s = 2 * math.pi * j / nv
                rad = 0.35 + 0.03 * math.sin(9 * s + 5 * t)
                p = [c[k] + rad * (math.cos(s) * n[k] + math.sin(s) * b[k]) for k in range(3)]
                f.write("v %.6f %.6f %.6f\n" % tuple(p))
        for i in range(nu):
            for j in range(nv):
                a = i * nv + j + 1
                b_ = ((i + 1) % nu) * nv + j + 1
                c_ = ((i + 1) % nu) * nv + (j + 1) % nv + 1
                d = i * nv + (j + 1) % nv + 1
                f.write("f %d %d %d\nf %d %d %d\n" % (a, b_, c_, a, c_, d))


def write_sphere_ply(path, slices=1000, stacks=500):
    """A UV sphere of about slices * stacks * 2 triangles as a binary little-endian PLY."""
    verts = []
    for i in range(stacks + 1):
        th = math.pi * i / stacks
        for j in range(slices):
            ph = 2 * math.pi * j / slices
            verts.append((math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)))
    faces = []
    for i in range(stacks):
        for j in range(slices):
            a = i * slices + j
            b = i * slices + (j + 1) % slices
            c = (i + 1) * slices + (j + 1) % slices
            d = (i + 1) * slices + j
            if i > 0: faces.append((a, c, b))
            if i < stacks - 1: faces.append((a, d, c))
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\ncomment UV sphere (bench/e2e.py)\n"
                 "element vertex %d\nproperty float x\nproperty float y\nproperty float z\n"
                 "element face %d\nproperty list uchar int vertex_indices\nend_header\n"
                 % (len(verts), len(faces))).encode())
        f.write(b"".join(struct.pack("<fff", *v) for v in verts))
        f.write(b"".join(struct.pack("<Biii", 3, *t) for t in faces))
    return len(faces)


def budget_mib(prism, path, w, h):
    """1.3 x (file + colour and depth buffers + the mesh's arrays), MiB."""
    info = json.loads(subprocess.run([prism, "info", path, "--json"], capture_output=True, text=True, check=True).stdout)
    v, t, a = info["vertices"], info["triangles"], info["attributes"]
    per_vertex = 24 + (8 if a.get("uvs") else 0) + (12 if a.get("colors") else 0)
    total = os.path.getsize(path) + w * h * 8 + v * per_vertex + t * 12
    return 1.3 * total / (1024 * 1024), t


def run(cmd, env=None):
    """Wall time (s), peak RSS (MiB), minor page faults and CPU time (user + system, s) of one child
    process. All but the wall time come from GNU time, which measures its own child: a child forked from this Python
    process would carry the parent's resident set up to its exec (Linux counts it in the child's
    maximum)."""
    rss_file = os.path.join(os.environ.get("TMPDIR", "/tmp"), "prism-e2e-rss.%d" % os.getpid())
    full = ["/usr/bin/time", "-f", "%U %S %M %R", "-o", rss_file] + cmd
    t0 = time.perf_counter()
    p = subprocess.run(full, stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env)
    wall = time.perf_counter() - t0
    out = p.stdout.decode(errors="replace")
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s%s" % (" ".join(cmd), p.returncode, out, p.stderr.decode(errors="replace")))
    with open(rss_file) as f:
        user, system, kib, faults = f.read().split()[-4:]
    os.unlink(rss_file)
    return wall, int(kib) / 1024.0, int(faults), float(user) + float(system), out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--csv")
    a = ap.parse_args()
    build = os.path.abspath(a.build)
    prism = os.path.join(build, "prism")
    osm = os.path.join(build, "bench", "prism_bench_osmesa_render")
    work = os.path.join(build, "bench", "e2e")
    os.makedirs(work, exist_ok=True)
    knot = os.path.join(work, "knot96k.obj")
    if not os.path.exists(knot): write_knot_obj(knot)
    sphere = os.path.join(work, "sphere1M.ply")
    if not os.path.exists(sphere): write_sphere_ply(sphere)
    wuson = "/usr/share/assimp/models/PLY/Wuson.ply"
    cases = [("wuson", wuson, 256, 256), ("knot96k", knot, 1920, 1080), ("sphere1M", sphere, 1920, 1080)]

    # One X server for every f3d run (f3d needs a display; Mesa llvmpipe renders).
    xvfb, env = None, dict(os.environ)
    f3d = shutil.which("f3d")
    if f3d and shutil.which("Xvfb"):
        display = ":%d" % (90 + os.getpid() % 100)
        xvfb = subprocess.Popen(["Xvfb", display, "-screen", "0", "1920x1080x24", "-nolisten", "tcp"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        env["DISPLAY"] = display
    rows = []
    try:
        print("e2e: whole process, median of %d runs (wall ms, peak RSS MiB); ratio = prism / reference;"
              " budget = 1.3 x (file + framebuffer + mesh)" % a.runs)
        print("%-9s %-9s %5s | %7s %6s %6s %7s | %7s %6s %6s %7s %6s | %7s %6s %6s %7s %6s | %6s %6s %6s %6s %6s %6s" % (
            "model", "size", "ktri", "prism", "MiB", "budget", "cpu", "osmesa", "MiB", "ratio", "cpu", "ratio",
            "f3d", "MiB", "ratio", "cpu", "ratio",
            "load", "prep", "render", "encode", "write", "kfault"))
        for name, path, w, h in cases:
            budget, tris = budget_mib(prism, path, w, h)
            out = os.path.join(work, name + ".png")
            cmds = {"prism": [prism, "render", path, "-o", out, "--width", str(w), "--height", str(h), "-q", "--stats"]}
            if os.path.exists(osm):
                cmds["osmesa"] = [osm, path, os.path.join(work, name + "-osmesa.png"), str(w), str(h)]
            if xvfb:
                cmds["f3d"] = [f3d, path, "--output", os.path.join(work, name + "-f3d.png"), "--resolution", "%d,%d" % (w, h)]
            res = {k: [] for k in cmds}
            stages, prism_faults = [], []
            for r in range(a.runs):
                for k, cmd in cmds.items():
                    try:
                        wall, rss, faults, cpu, text = run(cmd, env if k == "f3d" else None)
                    except RuntimeError as e:
                        print("e2e: %s did not run: %s" % (k, e), file=sys.stderr)
                        res[k] = None
                        continue
                    if res[k] is None: continue
                    res[k].append((wall, rss, cpu))
                    if k == "prism":
                        prism_faults.append(faults)
                        kv = dict(t.split("=") for t in text.split() if "=" in t)
                        stages.append([float(kv.get(s + "_ms", "nan")) for s in ("load", "prepare", "render", "encode", "write")])
            med = {k: (statistics.median(x[0] for x in v) * 1e3, statistics.median(x[1] for x in v),
                       statistics.median(x[2] for x in v) * 1e3) if v else None
                   for k, v in res.items()}
            st = [statistics.median(s[i] for s in stages) for i in range(5)]
            p = med["prism"]
            def col(k):
                m = med.get(k)
                return ("%7.1f %6.1f %6.3f %7.1f %6.3f" % (m[0], m[1], p[0] / m[0], m[2], p[2] / m[2])) if m else \
                    "%7s %6s %6s %7s %6s" % ("-", "-", "-", "-", "-")
            print("%-9s %-9s %5.0f | %7.1f %6.1f %6.1f %7.1f | %s | %s | %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f" % (
                name, "%dx%d" % (w, h), tris / 1e3, p[0], p[1], budget, p[2], col("osmesa"), col("f3d"), *st,
                statistics.median(prism_faults) / 1e3), flush=True)
            rows.append((name, w, h, med, st))
    finally:
        if xvfb:
            xvfb.send_signal(signal.SIGTERM); xvfb.wait()
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("model,width,height,tool,wall_ms,peak_mib,cpu_ms\n")
            for name, w, h, med, st in rows:
                for k, m in med.items():
                    if m: f.write("%s,%d,%d,%s,%.2f,%.2f,%.2f\n" % (name, w, h, k, m[0], m[1], m[2]))


if __name__ == "__main__":
    main()
