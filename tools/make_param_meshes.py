#!/usr/bin/env python3
"""Procedural meshes for `moire param` (docs/techniques/parameterizations.md), written to
scenes/param/ as single-file glTFs (buffers as data: URIs). Standard library only; output is
deterministic, and `tools/make_param_meshes.py --check` regenerates into a temporary folder and compares.

  bumpy_patch.gltf  a Gaussian bump on a 24x24 grid over [-1,1]^2, planar UVs (x, y): a disk
                    whose planar mapping stretches on the bump's flanks
  hemisphere.gltf   a latitude-longitude hemisphere, spherical UVs; the seam at longitude 0 and
                    the pole ring duplicate vertices (welding makes it a disk)
  sphere.gltf       the full latitude-longitude sphere: closed, so not a disk; its spherical
                    mapping shows that a sphere cannot be mapped without distortion
  annulus.gltf      a flat ring: two boundary loops, not a disk
"""
import argparse
import base64
import filecmp
import json
import math
import os
import struct
import sys
import tempfile


def normalize(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v) if n > 0 else (0.0, 0.0, 1.0)


def grid_indices(cols, rows):
    """Two counter-clockwise triangles per cell of a (cols+1) x (rows+1) vertex grid."""
    idx = []
    for j in range(rows):
        for i in range(cols):
            a = j * (cols + 1) + i
            b, c, d = a + 1, a + cols + 1, a + cols + 2
            idx += [a, b, d, a, d, c]
    return idx


def bumpy_patch(n=24):
    pos, nrm, uv = [], [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x, y = -1 + 2 * i / n, -1 + 2 * j / n
            z = 0.6 * math.exp(-5 * (x * x + y * y))
            dz = -10 * z  # d z / d(x or y) = -10 x z, -10 y z
            pos.append((x, y, z))
            nrm.append(normalize((-dz * x, -dz * y, 1.0)))
            # Planar mapping: u along x, v down the image as y rises (glTF's top-left origin).
            uv.append(((x + 1) / 2, (1 - y) / 2))
    return pos, nrm, uv, grid_indices(n, n)


def lat_long(rings, segments, theta_max, v_scale):
    """Latitude-longitude sphere rows from the north pole (theta 0) to theta_max; row 0 is a ring
    of `segments + 1` copies of the pole, and column `segments` repeats column 0 (the UV seam)."""
    pos, nrm, uv = [], [], []
    for j in range(rings + 1):
        theta = theta_max * j / rings
        for i in range(segments + 1):
            phi = 2 * math.pi * i / segments
            p = (math.sin(theta) * math.cos(phi), math.sin(theta) * math.sin(phi), math.cos(theta))
            pos.append(p)
            nrm.append(normalize(p))
            uv.append((i / segments, theta / v_scale))
    # Grid rows run from the pole outward, columns eastward: a, a+1 east, c south. Seen from
    # outside, (a, c, d) and (a, d, b) are counter-clockwise.
    idx = []
    for j in range(rings):
        for i in range(segments):
            a = j * (segments + 1) + i
            b, c, d = a + 1, a + segments + 1, a + segments + 2
            idx += [a, c, d, a, d, b]
    return pos, nrm, uv, idx


def annulus(rings=4, segments=32, r0=0.5, r1=1.0):
    pos, nrm, uv = [], [], []
    for j in range(rings + 1):
        r = r0 + (r1 - r0) * j / rings
        for i in range(segments):
            phi = 2 * math.pi * i / segments
            pos.append((r * math.cos(phi), r * math.sin(phi), 0.0))
            nrm.append((0.0, 0.0, 1.0))
            uv.append((0.5 + 0.5 * r * math.cos(phi), 0.5 - 0.5 * r * math.sin(phi)))
    idx = []
    for j in range(rings):
        for i in range(segments):
            a, b = j * segments + i, j * segments + (i + 1) % segments
            c, d = a + segments, b + segments
            idx += [a, b, d, a, d, c]
    return pos, nrm, uv, idx


def gltf(name, mesh):
    pos, nrm, uv, idx = mesh
    blob = b"".join(struct.pack("<3f", *p) for p in pos)
    blob += b"".join(struct.pack("<3f", *n) for n in nrm)
    blob += b"".join(struct.pack("<2f", *t) for t in uv)
    blob += struct.pack("<%dI" % len(idx), *idx)
    n = len(pos)
    # Round min/max through float32 so they equal the stored components exactly.
    f32 = [struct.unpack("<3f", struct.pack("<3f", *p)) for p in pos]
    lo = [min(p[k] for p in f32) for k in range(3)]
    hi = [max(p[k] for p in f32) for k in range(3)]
    views = [(0, 12 * n, 34962), (12 * n, 12 * n, 34962), (24 * n, 8 * n, 34962),
             (32 * n, 4 * len(idx), 34963)]
    doc = {
        "asset": {"version": "2.0", "generator": "tools/make_param_meshes.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": name}],
        "meshes": [{"name": name, "primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}, "indices": 3,
            "mode": 4}]}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3", "min": lo,
             "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5125, "count": len(idx), "type": "SCALAR"}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": l, "target": t}
                        for o, l, t in views],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," +
                     base64.b64encode(blob).decode("ascii")}],
    }
    return json.dumps(doc, indent=1) + "\n"


def generate(out):
    os.makedirs(out, exist_ok=True)
    meshes = {
        "bumpy_patch": bumpy_patch(),
        "hemisphere": lat_long(12, 32, math.pi / 2, math.pi / 2),
        "sphere": lat_long(16, 32, math.pi, math.pi),
        "annulus": annulus(),
    }
    for name, mesh in meshes.items():
        with open(os.path.join(out, name + ".gltf"), "w") as f:
            f.write(gltf(name, mesh))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "scenes",
                                                  "param"))
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder and compare with --out")
    args = ap.parse_args()
    if not args.check:
        generate(args.out)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        generate(tmp)
        bad = [n for n in sorted(os.listdir(tmp))
               if not os.path.exists(os.path.join(args.out, n)) or
               not filecmp.cmp(os.path.join(tmp, n), os.path.join(args.out, n), shallow=False)]
        if bad:
            print("scenes/param differs from tools/make_param_meshes.py output: " + ", ".join(bad))
            return 1
        print("scenes/param matches tools/make_param_meshes.py")
        return 0


if __name__ == "__main__":
    sys.exit(main())
