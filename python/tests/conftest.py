"""Shared pieces of the pytest suite: the package under test (CTest puts the build tree's
python/ folder first on PYTHONPATH; an installed prism works too), the prism command for the
byte comparisons (PRISM_CLI, else build/prism of the checkout), and small meshes made in numpy."""

import os
import pathlib

import numpy as np
import pytest

import prism

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli():
    path = os.environ.get("PRISM_CLI") or str(ROOT / "build" / "prism")
    if not os.path.exists(path):
        pytest.skip(f"the prism command is not built ({path}); set PRISM_CLI")
    return path


@pytest.fixture(scope="session")
def root():
    return ROOT


def uv_sphere(radius=1.0, center=(0.0, 0.0, 0.0), slices=96, stacks=48):
    """A UV sphere: (vertices, faces, normals), counter-clockwise seen from outside."""
    theta = np.linspace(0, np.pi, stacks + 1)
    phi = np.linspace(0, 2 * np.pi, slices + 1)
    t, p = np.meshgrid(theta, phi, indexing="ij")
    n = np.stack([np.sin(t) * np.cos(p), np.cos(t), -np.sin(t) * np.sin(p)], axis=-1).reshape(-1, 3)
    v = n * radius + np.asarray(center)
    faces = []
    for i in range(stacks):
        for j in range(slices):
            a = i * (slices + 1) + j
            b = a + slices + 1
            faces.append((a, b, a + 1))
            faces.append((a + 1, b, b + 1))
    faces = np.asarray(faces, dtype=np.int32)
    # Wind every face counter-clockwise seen from outside (its normal along the radius).
    e = np.cross(v[faces[:, 1]] - v[faces[:, 0]], v[faces[:, 2]] - v[faces[:, 0]])
    outward = np.einsum("ij,ij->i", e, v[faces].mean(axis=1) - np.asarray(center)) < 0
    faces[outward] = faces[outward][:, ::-1]
    return v, faces, n


def quad(x0, x1, y0, y1, z):
    """An axis-aligned rectangle facing +z."""
    v = np.array([[x0, y0, z], [x1, y0, z], [x1, y1, z], [x0, y1, z]], dtype=np.float64)
    f = np.array([[0, 1, 2], [0, 2, 3]], dtype=np.int64)
    return v, f


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
