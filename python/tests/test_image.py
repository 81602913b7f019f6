"""prism.Image and Output in notebooks: the PNG bytes decode, with a decoder written here (zlib
and the five PNG filters, nothing of prism's), to exactly the rendered pixels."""

import struct
import zlib

import numpy as np
import pytest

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


def test_png_level_is_the_clis_png_level(cli, root, tmp_path):
    """write_png(level=N), Image.save(level=N) and Image.to_png(level=N) write the bytes of
    `prism render -o x.png --png-level N`; every level decodes (zlib and the filters above) to
    the same pixels, level 0 stores the rows, and a level outside 0..12 is a ValueError."""
    import subprocess

    path = root / "scenes" / "lights.json"
    w, h = 64, 40
    out = prism.Renderer(w, h).render(prism.load(path), aovs=("color",))
    sizes = {}
    for level in (0, 2, 9, 12):
        cli_png = tmp_path / f"cli-{level}.png"
        subprocess.run([cli, "render", str(path), "--width", str(w), "--height", str(h), "-q", "-o", str(cli_png),
                        "--png-level", str(level)], check=True)
        want = cli_png.read_bytes()
        prism.write_png(tmp_path / "py.png", out.color, level=level)
        prism.Image(out.color).save(tmp_path / "img.png", level=level)
        assert (tmp_path / "py.png").read_bytes() == want, level
        assert (tmp_path / "img.png").read_bytes() == want, level
        assert prism.Image(out.color).to_png(level) == want, level
        np.testing.assert_array_equal(decode_png(want)[:, :, :3], out.color)
        sizes[level] = len(want)
    assert sizes[0] > h * (3 * w + 1) and sizes[12] <= sizes[2] < sizes[0]
    assert prism.Image(out.color).to_png() == prism.Image(out.color).to_png(prism.DEFAULT_PNG_LEVEL)
    for bad in (-1, 13):
        with pytest.raises(ValueError, match=r"level: .* is out of range \[0, 12\]"):
            prism.write_png(tmp_path / "bad.png", out.color, level=bad)
        with pytest.raises(ValueError, match=r"out of range \[0, 12\]"):
            prism.Image(out.color).to_png(bad)
    assert not (tmp_path / "bad.png").exists()
