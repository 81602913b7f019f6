#!/usr/bin/env python3
"""Writes a binary little-endian PLY torus of SLICES x RINGS quads (2 x SLICES x RINGS
triangles once fanned) on SLICES x RINGS shared vertices, without normals (prism computes them
from the neighbouring faces), for the sort-last figures of docs/DISTRIBUTED.md:
  bench/torus_ply.py OUT.ply SLICES RINGS"""
import math
import struct
import sys

out, slices, rings = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
ring = [(math.cos(2 * math.pi * j / rings), math.sin(2 * math.pi * j / rings)) for j in range(rings)]

with open(out, 'wb') as f:
    f.write(('ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty float x\nproperty float y\n'
             'property float z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n'
             % (slices * rings, slices * rings)).encode())
    vertex = struct.Struct('<3f')
    for i in range(slices):
        u = 2 * math.pi * i / slices
        cu, su = math.cos(u), math.sin(u)
        f.write(b''.join(vertex.pack((1 + 0.4 * c) * cu, 0.4 * s, (1 + 0.4 * c) * su) for c, s in ring))
    quad = struct.Struct('<B4i')
    for i in range(slices):
        a, b = i * rings, ((i + 1) % slices) * rings
        f.write(b''.join(quad.pack(4, a + j, a + (j + 1) % rings, b + (j + 1) % rings, b + j) for j in range(rings)))
