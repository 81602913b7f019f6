#!/usr/bin/env python3
"""Writes a binary STL torus of 2 x SLICES x RINGS triangles with shared vertices (so prism
computes smooth vertex normals from the neighbouring triangles), for the sort-last figures of
docs/DISTRIBUTED.md:  bench/torus_stl.py OUT.stl SLICES RINGS"""
import math
import struct
import sys

out, slices, rings = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
ring = [(math.cos(2 * math.pi * j / rings), math.sin(2 * math.pi * j / rings)) for j in range(rings)]


def point(i, j):
    u = 2 * math.pi * (i % slices) / slices
    c, s = ring[j % rings]
    return ((1 + 0.4 * c) * math.cos(u), 0.4 * s, (1 + 0.4 * c) * math.sin(u))


rec = struct.Struct('<12fH')
with open(out, 'wb') as f:
    f.write(b'prism torus'.ljust(80, b' ') + struct.pack('<I', 2 * slices * rings))
    for i in range(slices):
        row, nxt = [point(i, j) for j in range(rings + 1)], [point(i + 1, j) for j in range(rings + 1)]
        f.write(b''.join(rec.pack(0, 0, 0, *row[j], *nxt[j + 1], *nxt[j], 0) +
                         rec.pack(0, 0, 0, *row[j], *row[j + 1], *nxt[j + 1], 0) for j in range(rings)))
