#!/usr/bin/env python3
"""Plots the scene benchmark's CSV (prism_bench_scenes --csv): frame time against triangle count
(1920x1080, Gouraud) and against pixel count (fixed meshes, three resolutions), prism and
llvmpipe, per thread count, on log-log axes.

    bench/plot.py build/bench/scenes.csv build/bench   ->  build/bench/perf-triangles.png, perf-pixels.png
    (make bench does this; make bench-docs copies the two plots into docs/)
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if not r["note"].startswith("skipped")]
    for r in rows:
        for k in ("width", "height", "triangles", "threads"):
            r[k] = int(r[k])
        for k in ("prism_ms", "ref_ms"):
            r[k] = float(r[k])
    return [r for r in rows if r["what"] == "raster-gouraud"]


def style(threads):
    return {"marker": "o" if threads == 1 else "s", "linestyle": "-" if threads == 1 else "--"}


def triangles_plot(rows, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    sel = [r for r in rows if r["width"] == 1920 and r["height"] == 1080 and not r["scene"].startswith("fill")]
    for threads in sorted({r["threads"] for r in sel}):
        pts = sorted((r["triangles"], r["prism_ms"], r["ref_ms"]) for r in sel if r["threads"] == threads)
        if not pts:
            continue
        x = [p[0] for p in pts]
        ax.plot(x, [p[1] for p in pts], color="tab:blue", label=f"prism, {threads} thr", **style(threads))
        ax.plot(x, [p[2] for p in pts], color="tab:red", label=f"llvmpipe, {threads} thr", **style(threads))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("triangles")
    ax.set_ylabel("frame time, ms (median)")
    ax.set_title("1920x1080, Gouraud, one point light")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def pixels_plot(rows, out):
    fig, ax = plt.subplots(figsize=(7, 4.5))
    scenes = sorted({r["scene"] for r in rows if len({(q["width"], q["height"]) for q in rows if q["scene"] == r["scene"]}) > 1})
    colors = ["tab:blue", "tab:green", "tab:purple", "tab:orange"]
    for i, scene in enumerate(scenes):
        for threads in sorted({r["threads"] for r in rows}):
            pts = sorted((r["width"] * r["height"], r["prism_ms"], r["ref_ms"])
                         for r in rows if r["scene"] == scene and r["threads"] == threads)
            if len(pts) < 2:
                continue
            x = [p[0] / 1e6 for p in pts]
            c = colors[i % len(colors)]
            ax.plot(x, [p[1] for p in pts], color=c, label=f"prism {scene}, {threads} thr", **style(threads))
            ax.plot(x, [p[2] for p in pts], color=c, alpha=0.45, label=f"llvmpipe {scene}, {threads} thr",
                    marker="x", linestyle=":")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("pixels, millions (1280x720, 1920x1080, 3840x2160)")
    ax.set_ylabel("frame time, ms (median)")
    ax.set_title("Cost against resolution, Gouraud")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot.py scenes.csv out-dir")
    rows = load(sys.argv[1])
    os.makedirs(sys.argv[2], exist_ok=True)
    triangles_plot(rows, os.path.join(sys.argv[2], "perf-triangles.png"))
    pixels_plot(rows, os.path.join(sys.argv[2], "perf-pixels.png"))
    print(f"wrote {sys.argv[2]}/perf-triangles.png and {sys.argv[2]}/perf-pixels.png")


if __name__ == "__main__":
    main()
