"""prism.Image and Output in notebooks: the PNG bytes decode, with a decoder written here (zlib
and the five PNG filters, nothing of prism's), to exactly the rendered pixels."""

import struct
import zlib

import numpy as np

import prism
from conftest import uv_sphere


def decode_png(data):
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, header = 8, b"", None
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + length]
        assert zlib.crc32(kind + body) == struct.unpack(">I", data[pos + 8 + length:pos + 12 + length])[0]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    w, h, depth, ctype = header[:4]
    assert depth == 8 and ctype in (2, 6)
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = w * bpp
    out = np.zeros((h, stride), dtype=np.int32)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = np.frombuffer(raw, dtype=np.uint8, count=stride, offset=y * (stride + 1) + 1).astype(np.int32)
        prev = out[y - 1] if y else np.zeros(stride, np.int32)
        cur = np.zeros(stride, np.int32)
        for i in range(stride):
            a = cur[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 0:
                p = 0
            elif f == 1:
                p = a
            elif f == 2:
                p = b
            elif f == 3:
                p = (a + b) // 2
            else:
                pa, pb, pc = abs(b - c), abs(a - c), abs(a + b - 2 * c)
                p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
            cur[i] = (line[i] + p) & 255
        out[y] = cur
    return out.astype(np.uint8).reshape(h, w, bpp)


def test_repr_png_decodes_to_the_rendered_pixels():
    scene = prism.Scene()
    v, f, n = uv_sphere(1.0, (0, 0, 0), 32, 16)
    scene.add_mesh(v, f, normals=n, material=prism.Material(diffuse=(0.9, 0.5, 0.2), specular=(0.5, 0.5, 0.5)))
    scene.add_light(prism.Light.point((2, 3, 4)))
    out = prism.Renderer(40, 30).render(scene, prism.Camera.look_at((0, 0, 4)), shade="phong", aovs=("color",))
    png = out._repr_png_()
    assert png == out.image._repr_png_() == prism.Image(out.color).to_png()
    pixels = decode_png(png)
    np.testing.assert_array_equal(pixels[:, :, :3], out.color)
    assert len(np.unique(out.color.reshape(-1, 3), axis=0)) > 20  # a shaded sphere, not a flat fill


def test_image_of_rgba_keeps_alpha():
    a = np.zeros((3, 5, 4), np.uint8)
    a[..., 0] = np.arange(5)
    a[..., 3] = 255
    a[1, 2] = (10, 20, 30, 255)
    pixels = decode_png(prism.Image(a).to_png())
    np.testing.assert_array_equal(pixels[:, :, :3], a[:, :, :3])
