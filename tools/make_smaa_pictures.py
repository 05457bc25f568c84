#!/usr/bin/env python3
"""Regenerates docs/images/smaa-*.png (docs/techniques/smaa.md, "Pictures"): the post_aa and
aa_foliage scenes without AA, with FXAA 12, SMAA high, MSAA 4x and the CPU ground truth, each
cropped to the same region and magnified side by side, plus SMAA's edge view.

Usage: tools/make_smaa_pictures.py [path/to/moire]   (default build/release/moire)
Standard library only: moire writes 8-bit non-interlaced PNGs, decoded and encoded here.
"""
import os
import struct
import subprocess
import sys
import tempfile
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MOIRE = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "build/release/moire")
OUT = os.path.join(ROOT, "docs/images")


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA non-interlaced PNG."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, w = 8, b"", 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and ctype in (2, 6) and interlace == 0, (path, depth, ctype)
            bpp = 3 if ctype == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    stride = w * bpp
    rows, prev = [], bytearray(stride)
    for y in range(h):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):  # PNG spec 9.2 filter types
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pr = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pr) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(w)])
        prev = line
    return w, h, rows


def write_png(path, rows):
    h, w = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(v for px in row for v in px) for row in rows)
    chunk = lambda k, b: struct.pack(">I", len(b)) + k + b + struct.pack(">I", zlib.crc32(k + b))
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
                + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))
    os.replace(tmp, path)


def montage(tiles, crop, zoom, gap=4):
    """The crop (x, y, w, h) of each tile, magnified `zoom` times (nearest), side by side."""
    x0, y0, cw, ch = crop
    out = []
    for y in range(ch * zoom):
        row = []
        for i, t in enumerate(tiles):
            if i:
                row += [(20, 20, 20)] * gap
            row += [t[y0 + y // zoom][x0 + x // zoom] for x in range(cw * zoom)]
        out.append(row)
    return out


def render(scene, sets, path, backend="gpu"):
    cmd = [MOIRE, "render", scene, "-o", path, "--backend", backend]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)


METHODS = [
    ("none", ["render.post.method=none", "render.aa.method=none"], "gpu"),
    ("fxaa12", ["render.post.method=fxaa", "render.aa.method=none"], "gpu"),
    ("smaa-high", ["render.post.method=smaa", "render.aa.method=none"], "gpu"),
    ("msaa4", ["render.post.method=none", "render.aa.samples=4"], "gpu"),
    # The ground truth picture: CPU reference, FSAA 8 x MSAA 4 (256 samples per pixel).
    ("truth", ["render.post.method=none", "render.aa.method=fsaa", "render.aa.fsaa_factor=8",
               "render.aa.samples=4"], "cpu"),
]
# (scene, crop x, y, w, h in pixels of the scene's own size, zoom)
SCENES = [
    ("post_aa", (440, 255, 150, 110), 2),  # the fence over the cube and the sphere
    ("aa_foliage", (24, 16, 72, 64), 4),
]

os.makedirs(OUT, exist_ok=True)
with tempfile.TemporaryDirectory() as tmp:
    for scene, crop, zoom in SCENES:
        path = os.path.join(ROOT, "scenes", scene + ".json")
        tiles = []
        for name, sets, backend in METHODS:
            png = os.path.join(tmp, f"{scene}-{name}.png")
            render(path, sets, png, backend)
            tiles.append(read_png(png)[2])
        write_png(os.path.join(OUT, f"smaa-{scene}.png"), montage(tiles, crop, zoom))
        edges = os.path.join(tmp, f"{scene}-edges.png")
        render(path, ["render.post.method=smaa", "render.aa.method=none",
                      "render.post.smaa.debug_edges=true"], edges)
        write_png(os.path.join(OUT, f"smaa-{scene}-edges.png"),
                  montage([read_png(edges)[2]], crop, zoom))
        print(os.path.join("docs/images", f"smaa-{scene}.png"))
