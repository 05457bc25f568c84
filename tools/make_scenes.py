#!/usr/bin/env python3
"""Generates the scenes moire ships (scenes/*.json and the glTF files they use).

Everything here is made by this script, so the shipped scenes carry no third-party license.
Output is deterministic: `tools/make_scenes.py --check` regenerates into a temporary folder and
fails if anything differs from what is committed (a ctest runs it).

Standard library only (json, struct, zlib, math).
"""
import argparse
import filecmp
import json
import math
import os
import struct
import sys
import tempfile
import zlib

# --------------------------------------------------------------------------------------------
# PNG (RGBA8, no interlace), written by hand: PNG spec (ISO/IEC 15948) chunks IHDR, IDAT, IEND.


def png_bytes(width, height, pixels):
    """pixels: bytes of width*height*4 RGBA8, row 0 at the top."""
    raw = bytearray()
    stride = width * 4
    for y in range(height):
        raw.append(0)  # filter type None
        raw += pixels[y * stride:(y + 1) * stride]

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) +
            chunk(b"IDAT", zlib.compress(bytes(raw), 9)) + chunk(b"IEND", b""))


def srgb8(linear):
    """Exact sRGB encoding (IEC 61966-2-1) of a linear value, rounded to 8 bits."""
    l = min(max(linear, 0.0), 1.0)
    s = l * 12.92 if l <= 0.0031308 else 1.055 * l ** (1 / 2.4) - 0.055
    return int(round(s * 255))


def image(width, height, fn):
    """fn(x, y) -> (r, g, b, a) in linear [0, 1]; stored sRGB-encoded (alpha linear)."""
    px = bytearray()
    for y in range(height):
        for x in range(width):
            r, g, b, a = fn(x, y)
            px += bytes((srgb8(r), srgb8(g), srgb8(b), int(round(min(max(a, 0), 1) * 255))))
    return png_bytes(width, height, bytes(px))


def checker_texture(size=128, checks=8):
    cell = size // checks
    light, dark = 0.8, 0.04

    def fn(x, y):
        v = light if ((x // cell) + (y // cell)) % 2 == 0 else dark
        return (v, v, v, 1.0)
    return image(size, size, fn)


def zone_plate_texture(size=256):
    """A zone plate, cos(k r^2): its spatial frequency grows with the radius, so every filter's
    aliasing shows as moire rings."""
    k = math.pi / size

    def fn(x, y):
        dx, dy = x + 0.5 - size / 2, y + 0.5 - size / 2
        v = 0.5 + 0.5 * math.cos(k * (dx * dx + dy * dy))
        return (0.9 * v + 0.05, 0.6 * v + 0.05, 0.15 + 0.2 * v, 1.0)
    return image(size, size, fn)


def uv_grid_texture(size=256, cells=8):
    """Coloured cells with dark grid lines: shows orientation, seams and texel density."""
    cell = size // cells

    def fn(x, y):
        cx, cy = x // cell, y // cell
        if x % cell in (0, cell - 1) or y % cell in (0, cell - 1):
            return (0.02, 0.02, 0.02, 1.0)
        hue = (cx + cells * cy) / (cells * cells)
        r = 0.5 + 0.5 * math.cos(2 * math.pi * (hue + 0.0))
        g = 0.5 + 0.5 * math.cos(2 * math.pi * (hue + 1 / 3))
        b = 0.5 + 0.5 * math.cos(2 * math.pi * (hue + 2 / 3))
        return (0.1 + 0.8 * r * r, 0.1 + 0.8 * g * g, 0.1 + 0.8 * b * b, 1.0)
    return image(size, size, fn)

# --------------------------------------------------------------------------------------------
# Geometry


def plane(half, uv_repeat):
    """A square in y = 0, normal +y, counter-clockwise seen from above."""
    p = [(-half, 0, -half), (half, 0, -half), (half, 0, half), (-half, 0, half)]
    n = [(0, 1, 0)] * 4
    t = [(0, 0), (uv_repeat, 0), (uv_repeat, uv_repeat), (0, uv_repeat)]
    # Seen from +y with x right and z towards the viewer, 0-3-2 and 0-2-1 wind counter-clockwise.
    idx = [0, 3, 2, 0, 2, 1]
    return p, n, t, idx


def cube(size, centre):
    """Axis-aligned cube, 24 vertices, each face mapping the whole texture."""
    h = size / 2
    cx, cy, cz = centre
    faces = [  # normal, u axis, v axis (v points down the texture)
        ((1, 0, 0), (0, 0, -1), (0, -1, 0)), ((-1, 0, 0), (0, 0, 1), (0, -1, 0)),
        ((0, 1, 0), (1, 0, 0), (0, 0, 1)), ((0, -1, 0), (1, 0, 0), (0, 0, -1)),
        ((0, 0, 1), (1, 0, 0), (0, -1, 0)), ((0, 0, -1), (-1, 0, 0), (0, -1, 0)),
    ]
    p, n, t, idx = [], [], [], []
    for nrm, u, v in faces:
        base = len(p)
        for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
            p.append(tuple(c + h * (nrm[i] + su * u[i] + sv * v[i])
                           for i, c in enumerate((cx, cy, cz))))
            n.append(nrm)
            t.append(((su + 1) / 2, (sv + 1) / 2))
        # u x v = -normal for these frames, so (0, 2, 1) is counter-clockwise seen from outside.
        idx += [base, base + 2, base + 1, base, base + 3, base + 2]
    return p, n, t, idx


def uv_sphere(radius, centre, segments=48, rings=24):
    p, n, t, idx = [], [], [], []
    for r in range(rings + 1):
        theta = math.pi * r / rings
        for s in range(segments + 1):
            phi = 2 * math.pi * s / segments
            d = (math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi))
            p.append(tuple(centre[i] + radius * d[i] for i in range(3)))
            n.append(d)
            t.append((s / segments, r / rings))
    for r in range(rings):
        for s in range(segments):
            a = r * (segments + 1) + s
            b = a + segments + 1
            idx += [a, b, a + 1, a + 1, b, b + 1]
    return p, n, t, idx

def quad_xy(centre, half_w, half_h):
    """A rectangle in the plane z = centre z facing +z, the whole texture mapped on it."""
    cx, cy, cz = centre
    p = [(cx - half_w, cy + half_h, cz), (cx + half_w, cy + half_h, cz),
         (cx + half_w, cy - half_h, cz), (cx - half_w, cy - half_h, cz)]
    n = [(0, 0, 1)] * 4
    t = [(0, 0), (1, 0), (1, 1), (0, 1)]
    return p, n, t, [0, 3, 2, 0, 2, 1]


def fence_texture(size=128, bars=6):
    """Diagonal bars, opaque, with fully transparent gaps: alpha-tested edges that MSAA leaves
    aliased (the test happens once per pixel) and post-processing AA smooths."""
    period = size // bars

    def fn(x, y):
        on = ((x + y) % period) < period // 2
        return (0.95, 0.85, 0.3, 1.0 if on else 0.0)
    return image(size, size, fn)

# --------------------------------------------------------------------------------------------
# glTF 2.0 writer: one .bin, external PNG textures, one node per mesh.


class Gltf:
    def __init__(self):
        self.doc = {"asset": {"version": "2.0", "generator": "moire tools/make_scenes.py"},
                    "scene": 0, "scenes": [{"nodes": []}], "nodes": [], "meshes": [],
                    "materials": [], "textures": [], "images": [], "samplers": [],
                    "accessors": [], "bufferViews": [], "buffers": []}
        self.bin = bytearray()
        self.files = {}

    def _view(self, data, target):
        while len(self.bin) % 4:
            self.bin.append(0)
        self.doc["bufferViews"].append({"buffer": 0, "byteOffset": len(self.bin),
                                        "byteLength": len(data), "target": target})
        self.bin += data
        return len(self.doc["bufferViews"]) - 1

    def _accessor(self, values, kind, comps, ctype=5126, target=34962, bounds=False):
        fmt = "<" + ("f" if ctype == 5126 else "I") * comps
        data = b"".join(struct.pack(fmt, *(v if comps > 1 else (v,))) for v in values)
        acc = {"bufferView": self._view(data, target), "componentType": ctype,
               "count": len(values), "type": kind}
        if bounds:
            acc["min"] = [min(v[i] for v in values) for i in range(comps)]
            acc["max"] = [max(v[i] for v in values) for i in range(comps)]
        self.doc["accessors"].append(acc)
        return len(self.doc["accessors"]) - 1

    def sampler(self, mag=9729, min_=9987, wrap=10497):
        self.doc["samplers"].append({"magFilter": mag, "minFilter": min_, "wrapS": wrap,
                                     "wrapT": wrap})
        return len(self.doc["samplers"]) - 1

    def texture(self, name, png, sampler):
        self.files[name] = png
        self.doc["images"].append({"uri": name})
        self.doc["textures"].append({"source": len(self.doc["images"]) - 1, "sampler": sampler})
        return len(self.doc["textures"]) - 1

    def material(self, name, texture=None, factor=(1, 1, 1, 1), mask_cutoff=None):
        m = {"name": name, "pbrMetallicRoughness": {"baseColorFactor": list(factor),
                                                    "metallicFactor": 0.0}}
        if texture is not None:
            m["pbrMetallicRoughness"]["baseColorTexture"] = {"index": texture}
        if mask_cutoff is not None:  # alpha-tested and visible from both sides
            m["alphaMode"] = "MASK"
            m["alphaCutoff"] = mask_cutoff
            m["doubleSided"] = True
        self.doc["materials"].append(m)
        return len(self.doc["materials"]) - 1

    def mesh(self, name, geom, material, rotation_y_deg=0.0):
        p, n, t, idx = geom
        prim = {"attributes": {"POSITION": self._accessor(p, "VEC3", 3, bounds=True),
                               "NORMAL": self._accessor(n, "VEC3", 3),
                               "TEXCOORD_0": self._accessor(t, "VEC2", 2)},
                "indices": self._accessor(idx, "SCALAR", 1, ctype=5125, target=34963),
                "material": material}
        self.doc["meshes"].append({"name": name, "primitives": [prim]})
        node = {"name": name, "mesh": len(self.doc["meshes"]) - 1}
        if rotation_y_deg:
            a = math.radians(rotation_y_deg) / 2
            node["rotation"] = [0.0, math.sin(a), 0.0, math.cos(a)]
        self.doc["nodes"].append(node)
        self.doc["scenes"][0]["nodes"].append(len(self.doc["nodes"]) - 1)

    def write(self, folder, stem):
        os.makedirs(folder, exist_ok=True)
        self.doc["buffers"] = [{"uri": stem + ".bin", "byteLength": len(self.bin)}]
        for k in [k for k, v in self.doc.items() if v == []]:
            del self.doc[k]
        with open(os.path.join(folder, stem + ".gltf"), "w") as f:
            json.dump(self.doc, f, indent=1, sort_keys=True)
            f.write("\n")
        with open(os.path.join(folder, stem + ".bin"), "wb") as f:
            f.write(self.bin)
        for name, data in self.files.items():
            with open(os.path.join(folder, name), "wb") as f:
                f.write(data)

# --------------------------------------------------------------------------------------------
# The scenes


def default_scene(out):
    """A textured cube and a zone-plate sphere standing on a checkerboard that recedes to the
    horizon: magnification near the camera, strong minification and grazing angles far away."""
    g = Gltf()
    trilinear = g.sampler()
    checker = g.texture("checker.png", checker_texture(), trilinear)
    grid = g.texture("uv_grid.png", uv_grid_texture(), trilinear)
    zone = g.texture("zone_plate.png", zone_plate_texture(), trilinear)
    g.mesh("ground", plane(200.0, 100.0), g.material("checkerboard", checker))
    g.mesh("cube", cube(1.0, (-0.9, 0.5, 0.0)), g.material("uv grid", grid), rotation_y_deg=30.0)
    g.mesh("sphere", uv_sphere(0.6, (0.9, 0.6, 0.2)), g.material("zone plate", zone))
    g.write(os.path.join(out, "default"), "default")
    scene = {
        "gltf": "default/default.gltf",
        "image": {"width": 960, "height": 540},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 1.1, 4.2], "target": [0.0, 0.55, 0.0], "fov": 45},
        "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.3},
        "render": {"aa": {"samples": 1}},
    }
    with open(os.path.join(out, "default.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def checker_floor_scene(out):
    """The grazing checkerboard of `moire texture-quality`: a floor of 8x8-check tiles
    seen from 0.3 units above it, so one image holds magnification at the bottom, minification
    towards the horizon and anisotropy ratios up to 16 and beyond; unlit, so the pixels are the
    filtered texture."""
    g = Gltf()
    trilinear = g.sampler()
    checker = g.texture("checker.png", checker_texture(), trilinear)
    g.mesh("floor", plane(60.0, 60.0), g.material("checkerboard", checker))
    g.write(os.path.join(out, "checker_floor"), "checker_floor")
    scene = {
        "gltf": "checker_floor/checker_floor.gltf",
        "image": {"width": 320, "height": 180},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 0.3, 2.0], "target": [0.0, 0.0, -6.0], "fov": 50},
        "light": {"enabled": False},
    }
    with open(os.path.join(out, "checker_floor.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def mip_filters_scene(out):
    """The mip filters' scene (render.texture.mip_generation / mip_filter): the checker
    floor's view of a 250x250 zone plate, a non-power-of-two size whose chain has odd levels
    (125 -> 62, 31 -> 15, ...) where the blit chain resamples bilinearly and the compute box
    takes 3 taps, and whose rings reach the Nyquist frequency at the edge, where the box filter
    aliases into moire rings in level 1 and Lanczos-3 does not."""
    g = Gltf()
    trilinear = g.sampler()
    zone = g.texture("zone_plate_250.png", zone_plate_texture(250), trilinear)
    g.mesh("floor", plane(60.0, 30.0), g.material("zone plate", zone))
    g.write(os.path.join(out, "mip_filters"), "mip_filters")
    scene = {
        "gltf": "mip_filters/mip_filters.gltf",
        "image": {"width": 320, "height": 180},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 0.3, 2.0], "target": [0.0, 0.0, -6.0], "fov": 50},
        "light": {"enabled": False},
    }
    with open(os.path.join(out, "mip_filters.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def affine_quad_scene(out):
    """The affine-interpolation demo (render.texture.interpolation): one large
    checkerboard quad (two triangles) seen at a steep angle, wholly in front of the near plane.
    The scene file sets `affine`, where the texture bends along the diagonal shared by the two
    triangles; `--set render.texture.interpolation=perspective` shows the correct image."""
    g = Gltf()
    trilinear = g.sampler()
    checker = g.texture("checker.png", checker_texture(), trilinear)
    g.mesh("wall", quad_xy((0.0, 0.0, 0.0), 2.0, 1.0), g.material("checkerboard", checker),
           rotation_y_deg=65.0)
    g.write(os.path.join(out, "affine_quad"), "affine_quad")
    scene = {
        "gltf": "affine_quad/affine_quad.gltf",
        "image": {"width": 320, "height": 240},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 0.0, 3.5], "target": [0.0, 0.0, 0.0], "fov": 50},
        "light": {"enabled": False},
        "render": {"texture": {"interpolation": "affine"}},
    }
    with open(os.path.join(out, "affine_quad.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def post_aa_scene(out, stem, sphere_segments, sphere_rings):
    """The default scene's objects plus an alpha-tested fence in front: where post-processing AA
    (render.post) is measured. The heavy variant only tessellates the sphere finer (ten times the
    triangles of the whole scene) so its cost can be compared at the same image size."""
    g = Gltf()
    trilinear = g.sampler()
    checker = g.texture("checker.png", checker_texture(), trilinear)
    grid = g.texture("uv_grid.png", uv_grid_texture(), trilinear)
    zone = g.texture("zone_plate.png", zone_plate_texture(), trilinear)
    fence = g.texture("fence.png", fence_texture(), trilinear)
    g.mesh("ground", plane(200.0, 100.0), g.material("checkerboard", checker))
    g.mesh("cube", cube(1.0, (-0.9, 0.5, 0.0)), g.material("uv grid", grid), rotation_y_deg=30.0)
    g.mesh("sphere", uv_sphere(0.6, (0.9, 0.6, 0.2), sphere_segments, sphere_rings),
           g.material("zone plate", zone))
    g.mesh("fence", quad_xy((0.0, 0.45, 1.2), 0.45, 0.3), g.material("fence", fence,
                                                                     mask_cutoff=0.5))
    g.write(os.path.join(out, stem), stem)
    scene = {
        "gltf": stem + "/" + stem + ".gltf",
        "image": {"width": 960, "height": 540},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 1.1, 4.2], "target": [0.0, 0.55, 0.0], "fov": 45},
        "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.3},
        "render": {"post": {"method": "fxaa"}},
    }
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


# Geometry-AA scenes (docs/techniques/msaa-and-sample-patterns.md): white unlit shapes on black
# under an orthographic camera with one world unit per pixel (world (x, y) = framebuffer
# (x - W/2, H/2 - y)), so every edge sits at an exact, chosen sub-pixel position. Every vertex lies
# inside the image or on its border: a device may clip primitives that reach outside the viewport
# in float, which moves an edge by up to half a snapping step (measured on lavapipe: a sample
# 1/2048 px from an edge that continued past the border fell on the other side).
AA_W, AA_H = 128, 64


def aa_shapes(tris):
    """tris: triangles as three framebuffer (x, y) points each -> (p, n, t, idx)."""
    p, n, t, idx = [], [], [], []
    for tri in tris:
        for x, y in tri:
            p.append((x - AA_W / 2, AA_H / 2 - y, 0.0))
            n.append((0, 0, 1))
            t.append((0, 0))
        idx += [len(p) - 3, len(p) - 2, len(p) - 1]
    return p, n, t, idx


def aa_quad(a, b, c, d):
    return [(a, b, c), (a, c, d)]


def aa_edge_tris(case):
    if case == "near_horizontal":
        # y = 20.25 + x / 32: it crosses the ordered 2x2 grid's rows (y = k + 1/4, k + 3/4) at
        # integer x, so no pixel splits a row: the grid shows one intermediate grey only, while
        # RGSS (four rows) shows three. Samples stay >= 2/256 px off the edge.
        return aa_quad((0, 20.25), (128, 24.25), (128, 64), (0, 64))
    if case == "near_vertical":
        # The same edge transposed: x = 60.25 + y / 32.
        return aa_quad((60.25, 0), (62.25, 64), (0, 64), (0, 0))
    if case == "diagonal45":
        # y = x - 32 + 3/8: a 45-degree edge, where every pattern's samples sort along it.
        return aa_quad((0, 0), (31.625, 0), (95.625, 64), (0, 64))
    if case == "thin":
        tris = []
        # Slivers 1/8 .. 1 px wide at their base, long, at several angles, and 1/2 px wires.
        for i, w in enumerate((0.125, 0.25, 0.5, 1.0)):
            x = 8 + 16 * i
            tris.append(((x, 4), (x + w, 4), (x + 10, 60)))
        for i, (dx, dy) in enumerate(((60, 3), (60, 12), (50, 30), (20, 50))):
            x0, y0 = 68.0, 4.0 + 14 * i if i < 3 else 4.0
            x1, y1 = x0 + dx, y0 + dy
            ln = math.hypot(dx, dy)
            ox, oy = -dy / ln * 0.25, dx / ln * 0.25  # half of a 1/2 px width, normal to the wire
            tris += aa_quad((x0 - ox, y0 - oy), (x1 - ox, y1 - oy), (x1 + ox, y1 + oy),
                            (x0 + ox, y0 + oy))
        return tris
    if case == "wheel":
        # 48 spokes meeting at one point (a Siemens star): the spokes get thinner than a pixel
        # towards the centre, where every method breaks down.
        cx, cy, r, k = 64.25, 32.25, 30.0, 48
        tris = []
        for i in range(0, k, 2):
            a0, a1 = 2 * math.pi * i / k, 2 * math.pi * (i + 1) / k
            tris.append(((cx, cy), (cx + r * math.cos(a0), cy + r * math.sin(a0)),
                         (cx + r * math.cos(a1), cy + r * math.sin(a1))))
        return tris
    raise ValueError(case)


AA_CASES = ("near_horizontal", "near_vertical", "diagonal45", "thin", "wheel")


def aa_edge_scene(out, case):
    """One of the course's geometry-AA cases as scenes/aa_<case>.json."""
    stem = "aa_" + case
    g = Gltf()
    g.mesh(case, aa_shapes(aa_edge_tris(case)), g.material("white"))
    g.doc["materials"][0]["doubleSided"] = True  # the winding of the shapes does not matter
    g.doc["cameras"] = [{"type": "orthographic", "orthographic": {
        "xmag": AA_W / 2, "ymag": AA_H / 2, "znear": 1.0, "zfar": 100.0}}]
    g.doc["nodes"].append({"name": "camera", "camera": 0, "translation": [0.0, 0.0, 10.0]})
    g.doc["scenes"][0]["nodes"].append(len(g.doc["nodes"]) - 1)
    g.write(os.path.join(out, stem), stem)
    scene = {
        "gltf": stem + "/" + stem + ".gltf",
        "image": {"width": AA_W, "height": AA_H},
        "background": [0.0, 0.0, 0.0, 1.0],
        "light": {"enabled": False},
    }
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def tree_texture(size=256):
    """A cut-out tree (alpha-tested geometry): trunk, branches 2 .. 6 texels wide and a
    canopy of discs, alpha 1 inside and 0 outside, so every silhouette edge is an alpha-test
    edge. Made here, no third-party content."""
    def seg_dist(px, py, ax, ay, bx, by):
        vx, vy = bx - ax, by - ay
        t = max(0.0, min(1.0, ((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy)))
        return math.hypot(px - ax - t * vx, py - ay - t * vy)
    c = size / 256.0
    trunk = (128 * c, 250 * c, 128 * c, 120 * c, 7 * c)
    branches = [(128, 170, 60, 110, 3), (128, 150, 200, 95, 3), (128, 130, 90, 60, 2.5),
                (128, 125, 170, 50, 2.5), (100, 128, 40, 140, 1.5), (150, 140, 220, 150, 1.5),
                (128, 120, 128, 30, 2)]
    discs = [(60, 100, 26), (200, 88, 28), (95, 55, 24), (165, 45, 25), (128, 28, 20),
             (128, 90, 30), (38, 138, 12), (222, 148, 12)]

    def fn(x, y):
        px, py = x + 0.5, y + 0.5
        ax, ay, bx, by, w = trunk
        if seg_dist(px, py, ax, ay, bx, by) <= w * (1.0 + (py - 120 * c) / (260 * c)):
            return (0.35, 0.22, 0.1, 1.0)
        for ax, ay, bx, by, w in branches:
            if seg_dist(px, py, ax * c, ay * c, bx * c, by * c) <= w * c:
                return (0.35, 0.22, 0.1, 1.0)
        for dx, dy, r in discs:
            d = math.hypot(px - dx * c, py - dy * c)
            # Ragged canopy: the radius wobbles with the angle, and holes let the sky through.
            a = math.atan2(py - dy * c, px - dx * c)
            if d <= r * c * (0.85 + 0.15 * math.sin(7 * a + dx)) and (x * 7 + y * 13) % 23 > 2:
                g = 0.3 + 0.4 * ((x * 3 + y * 5) % 7) / 7.0
                return (0.1, g, 0.08, 1.0)
        return (0.0, 0.0, 0.0, 0.0)
    return image(size, size, fn)


def foliage_scene(out):
    """scenes/aa_foliage.json: one MASK quad with the cut-out tree, seen head-on by an
    orthographic camera; the texture is minified about 2x, so the thin branches and the canopy's
    holes are sub-pixel alpha-test edges: alpha test vs alpha to coverage vs sample shading vs
    FSAA (docs/techniques/alpha-to-coverage.md)."""
    stem = "aa_foliage"
    g = Gltf()
    tex = g.texture(stem + "_tree.png", tree_texture(), g.sampler())
    g.mesh("tree", quad_xy((0.0, 0.0, 0.0), 60.0, 60.0), g.material("tree", tex, mask_cutoff=0.5))
    g.doc["cameras"] = [{"type": "orthographic", "orthographic": {
        "xmag": 64.0, "ymag": 64.0, "znear": 1.0, "zfar": 100.0}}]
    g.doc["nodes"].append({"name": "camera", "camera": 0, "translation": [0.0, 0.0, 10.0]})
    g.doc["scenes"][0]["nodes"].append(len(g.doc["nodes"]) - 1)
    g.write(os.path.join(out, stem), stem)
    scene = {
        "gltf": stem + "/" + stem + ".gltf",
        "image": {"width": 128, "height": 128},
        "background": [0.55, 0.7, 0.9, 1.0],
        "light": {"enabled": False},
    }
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")



# --------------------------------------------------------------------------------------------
# Environment mapping: one analytic environment written in all four
# parameterizations, and reflective spheres in it. The inverse maps (texel centre -> direction)
# follow docs/techniques/environment-maps.md (src/ref/envmap.cpp latlongDir, sphereDir, cubeDir,
# paraboloidDir), so the four files show the same surroundings.


def env_colour(d):
    """Linear RGB of the environment in unit direction d (+y up): a sky from a warm horizon to a
    blue zenith, a checkered ground plane at y = -1 fading into the horizon haze, and four soft
    coloured markers on the horizon at +x (red), +z (green), -x (blue) and -z (yellow), so the
    orientation of every map and reflection can be read off."""
    x, y, z = d
    horizon, zenith, haze = (0.85, 0.75, 0.6), (0.15, 0.3, 0.8), (0.6, 0.58, 0.55)
    if y >= 0:
        k = math.sqrt(y)
        c = [horizon[i] + (zenith[i] - horizon[i]) * k for i in range(3)]
    else:
        px, pz = x / -y, z / -y
        dark = (math.floor(px) + math.floor(pz)) % 2 == 0
        g = (0.12, 0.1, 0.08) if dark else (0.55, 0.5, 0.42)
        f = math.exp(4.0 * y)  # 1 at the horizon, towards 0 below
        c = [g[i] + (haze[i] - g[i]) * f for i in range(3)]
    for axis, col in (((1, 0, 0), (1.0, 0.1, 0.05)), ((0, 0, 1), (0.1, 0.9, 0.1)),
                      ((-1, 0, 0), (0.1, 0.2, 1.0)), ((0, 0, -1), (1.0, 0.85, 0.05))):
        cosang = x * axis[0] + y * axis[1] + z * axis[2]
        w = math.exp((cosang - 1.0) / 0.01)  # about 8 degrees wide
        c = [c[i] + (col[i] - c[i]) * w for i in range(3)]
    return c


def _norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def latlong_dir(u, v):
    phi, theta = (0.5 - u) * 2 * math.pi, (0.5 - v) * math.pi
    return (math.sin(phi) * math.cos(theta), math.sin(theta), math.cos(phi) * math.cos(theta))


def sphere_dir(u, v):
    """Default frame: the viewer along +z, up +y; outside the disk the rim's limit (-z)."""
    mx, my = 2 * u - 1, 1 - 2 * v
    r2 = mx * mx + my * my
    mz = 0.0
    if r2 > 1:
        mx, my = mx / math.sqrt(r2), my / math.sqrt(r2)
    else:
        mz = math.sqrt(1 - r2)
    return _norm((2 * mz * mx, 2 * mz * my, 2 * mz * mz - 1))


def cube_dir(face, s, t):
    sc, tc = 2 * s - 1, 2 * t - 1
    return _norm([(1, -tc, -sc), (-1, -tc, sc), (sc, 1, tc), (sc, -1, -tc), (sc, -tc, 1),
                  (-sc, -tc, -1)][face])


def paraboloid_dir(side, u, v):
    px = 1 - 2 * u if side == 0 else 2 * u - 1
    py = 1 - 2 * v
    r2 = px * px + py * py
    z = (1 - r2) / (1 + r2)
    return (2 * px / (1 + r2), 2 * py / (1 + r2), z if side == 0 else -z)


def env_image(width, height, dir_fn):
    """dir_fn(x, y) -> unit direction of texel (x, y)'s centre, or None (an unused cell)."""
    def fn(x, y):
        d = dir_fn(x, y)
        if d is None:
            return (0.0, 0.0, 0.0, 1.0)
        r, g, b = env_colour(d)
        return (r, g, b, 1.0)
    return image(width, height, fn)


def env_maps(n=64):
    """The environment as lat-long (4n x 2n), sphere (4n square), cube (a 4n x 3n horizontal
    cross of n x n faces: row 1 -X +Z +X -Z, +Y above +Z, -Y below, as src/io/envmap_io reads
    it) and dual paraboloid (4n x 2n: front left, back right)."""
    w, h = 4 * n, 2 * n
    latlong = env_image(w, h, lambda x, y: latlong_dir((x + 0.5) / w, (y + 0.5) / h))
    sphere = env_image(w, w, lambda x, y: sphere_dir((x + 0.5) / w, (y + 0.5) / w))
    cells = {(0, 1): 1, (1, 1): 4, (2, 1): 0, (3, 1): 5, (1, 0): 2, (1, 2): 3}

    def cross(x, y):
        face = cells.get((x // n, y // n))
        if face is None:
            return None
        return cube_dir(face, (x % n + 0.5) / n, (y % n + 0.5) / n)
    cube = env_image(4 * n, 3 * n, cross)
    half = 2 * n
    para = env_image(w, h, lambda x, y: paraboloid_dir(
        x // half, (x % half + 0.5) / half, (y + 0.5) / h))
    return {"latlong": latlong, "sphere": sphere, "cube": cube, "paraboloid": para}


ENV_FILES = {"latlong": "env_latlong.png", "sphere": "env_sphere.png",
             "cube": "env_cube_cross.png", "paraboloid": "env_paraboloid.png"}


def envmap_scenes(out):
    """scenes/envmap_<type>.json: a mirror-like sphere (reflection factor 0.9 over a gold base
    colour) in the procedural environment, the map drawn as the background, one scene per map
    type plus the cube map through the manual face lookup; scenes/envmap_rough.json: three
    spheres of roughness 0, 0.3 and 0.6 in the lat-long map (docs/techniques/environment-maps.md).
    The maps are small PNGs (sRGB 8-bit) made here, so the scenes need no assets."""
    folder = os.path.join(out, "envmap")
    os.makedirs(folder, exist_ok=True)
    for kind, png in env_maps().items():
        with open(os.path.join(folder, ENV_FILES[kind]), "wb") as f:
            f.write(png)

    def reflective(g, name, factor, roughness):
        m = g.material(name, factor=(0.9, 0.7, 0.35, 1.0))
        g.doc["materials"][m]["extras"] = {"moire": {"reflection": {
            "factor": factor, "roughness": roughness}}}
        return m
    g = Gltf()
    g.mesh("sphere", uv_sphere(1.0, (0.0, 0.0, 0.0), 96, 48), reflective(g, "mirror", 0.9, 0.0))
    g.write(folder, "sphere")
    g = Gltf()
    for i, rough in enumerate((0.0, 0.3, 0.6)):
        g.mesh("sphere %d" % i, uv_sphere(0.8, (-1.8 + 1.8 * i, 0.0, 0.0), 96, 48),
               reflective(g, "rough %.1f" % rough, 1.0, rough))
    g.write(folder, "rough")

    def scene(stem, gltf, kind, extra=None, camera=None, size=(320, 240)):
        env = {"map": "envmap/" + ENV_FILES[kind], "type": kind, "background": True}
        env.update(extra or {})
        doc = {
            "gltf": "envmap/" + gltf,
            "image": {"width": size[0], "height": size[1]},
            "camera": camera or {"position": [0.0, 0.5, 3.4], "target": [0.0, 0.0, 0.0],
                                 "fov": 45},
            "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.3},
            "render": {"environment": env},
        }
        with open(os.path.join(out, stem + ".json"), "w") as f:
            json.dump(doc, f, indent=2)
            f.write("\n")
    for kind in ("latlong", "sphere", "cube", "paraboloid"):
        scene("envmap_" + kind, "sphere.gltf", kind)
    scene("envmap_cube_faces", "sphere.gltf", "cube", {"cube_lookup": "faces"})
    scene("envmap_rough", "rough.gltf", "latlong",
          camera={"position": [0.0, 0.4, 4.6], "target": [0.0, 0.0, 0.0], "fov": 45},
          size=(384, 160))
# --------------------------------------------------------------------------------------------
# Light maps: boxes on a floor with a second, non-overlapping UV set (TEXCOORD_1) for
# the light maps that `moire bake lightmap` computes (tools/bake_lightmaps.sh writes the .exr
# files next to the glTF; they are committed, not generated here).

LIGHTMAP_BOXES = [  # (size x, y, z), centre of the bottom face
    ((0.8, 0.8, 0.8), (-0.55, 0.0, -0.15)),
    ((0.5, 0.5, 0.5), (0.55, 0.0, 0.45)),
    ((0.4, 1.2, 0.4), (0.45, 0.0, -0.7)),
]


def lightmap_box_faces(size, base):
    """The five faces of a box standing on y = 0 (no bottom face: it touches the floor), as
    (corners counter-clockwise seen from outside, normal, width, height)."""
    sx, sy, sz = size
    cx, cy, cz = base
    x0, x1, y0, y1, z0, z1 = cx - sx / 2, cx + sx / 2, cy, cy + sy, cz - sz / 2, cz + sz / 2
    return [
        ([(x0, y1, z1), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1)], (0, 0, 1), sx, sy),
        ([(x1, y1, z0), (x1, y0, z0), (x0, y0, z0), (x0, y1, z0)], (0, 0, -1), sx, sy),
        ([(x1, y1, z1), (x1, y0, z1), (x1, y0, z0), (x1, y1, z0)], (1, 0, 0), sz, sy),
        ([(x0, y1, z0), (x0, y0, z0), (x0, y0, z1), (x0, y1, z1)], (-1, 0, 0), sz, sy),
        ([(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)], (0, 1, 0), sx, sz),
    ]


def lightmap_mesh(g, name, p, n, t0, t1, idx, material):
    """A mesh with TEXCOORD_0 and TEXCOORD_1 (Gltf.mesh writes TEXCOORD_0 only)."""
    prim = {"attributes": {"POSITION": g._accessor(p, "VEC3", 3, bounds=True),
                           "NORMAL": g._accessor(n, "VEC3", 3),
                           "TEXCOORD_0": g._accessor(t0, "VEC2", 2),
                           "TEXCOORD_1": g._accessor(t1, "VEC2", 2)},
            "indices": g._accessor(idx, "SCALAR", 1, ctype=5125, target=34963),
            "material": material}
    g.doc["meshes"].append({"name": name, "primitives": [prim]})
    g.doc["nodes"].append({"name": name, "mesh": len(g.doc["meshes"]) - 1})
    g.doc["scenes"][0]["nodes"].append(len(g.doc["nodes"]) - 1)


def lightmap_scene(out):
    """Three boxes on a floor, each material with its own light map over TEXCOORD_1: the floor's
    chart fills the unit square, the boxes' 15 faces sit in the cells of a 4 x 4 atlas at one
    common scale, 0.03 (4 texels at 128) away from the cell borders so the bake's dilation
    never reaches a neighbour."""
    g = Gltf()
    floor = g.material("floor", factor=(0.8, 0.8, 0.78, 1))
    boxes = g.material("boxes", factor=(0.85, 0.55, 0.35, 1))
    for m, stem in ((floor, "floor"), (boxes, "boxes")):
        g.doc["materials"][m]["extras"] = {"moire": {"lightmap": {
            "image": stem + "_ao.exr", "texcoord": 1, "mode": "multiply"}}}
    half, margin = 1.5, 0.03
    p = [(-half, 0, -half), (half, 0, -half), (half, 0, half), (-half, 0, half)]
    t0 = [(0, 0), (1, 0), (1, 1), (0, 1)]
    t1 = [(margin + (1 - 2 * margin) * (x + half) / (2 * half),
           margin + (1 - 2 * margin) * (z + half) / (2 * half)) for x, _, z in p]
    lightmap_mesh(g, "floor", p, [(0, 1, 0)] * 4, t0, t1, [0, 3, 2, 0, 2, 1], floor)
    faces = [f for size, base in LIGHTMAP_BOXES for f in lightmap_box_faces(size, base)]
    cell = 0.25
    scale = (cell - 2 * margin) / max(max(w, h) for _, _, w, h in faces)
    p, n, t0, t1, idx = [], [], [], [], []
    for k, (corners, nrm, w, h) in enumerate(faces):
        ox, oy = (k % 4) * cell + margin, (k // 4) * cell + margin
        b = len(p)
        # Corners run top-left, bottom-left, bottom-right, top-right seen from outside.
        for (cx, cy), c in zip(((0, 0), (0, 1), (1, 1), (1, 0)), corners):
            p.append(c)
            n.append(nrm)
            t0.append((cx, cy))
            t1.append((round(ox + cx * w * scale, 6), round(oy + cy * h * scale, 6)))
        idx += [b, b + 1, b + 2, b, b + 2, b + 3]
    lightmap_mesh(g, "boxes", p, n, t0, t1, idx, boxes)
    g.write(os.path.join(out, "lightmap"), "lightmap")
    base = {
        "gltf": "lightmap/lightmap.gltf",
        "image": {"width": 320, "height": 240},
        "background": [0.55, 0.7, 0.9, 1.0],
        "camera": {"position": [2.6, 2.1, 3.3], "target": [0.0, 0.35, 0.0], "fov": 40},
        "light": {"direction": [-0.5, -1.0, -0.3], "ambient": 0.3},
    }
    variants = {
        # The light maps as the glTF sets them (mode multiply: baked AO is the whole lighting).
        "lightmap": {},
        # The same scene lit dynamically (ambient + Lambert), the light maps switched off.
        "lightmap_off": {"materials": {"*": {"lightmap": {"enabled": False}}}},
        # The light maps alone on white surfaces (mode only), to look at a bake.
        "lightmap_only": {"materials": {m: {"lightmap": {
            "image": "lightmap/" + m + "_ao.exr", "texcoord": 1, "mode": "only"}}
            for m in ("floor", "boxes")}},
        # Diffuse irradiance from the procedural environment of the envmap scenes
        # (scenes/envmap/env_latlong.png: sky, checker ground, four coloured lights) baked into
        # *_env.exr, brightened by 1.5.
        "lightmap_env": {
            "render": {"environment": {"map": "envmap/env_latlong.png", "type": "latlong"}},
            "materials": {m: {"lightmap": {"image": "lightmap/" + m + "_env.exr", "texcoord": 1,
                                           "intensity": 1.5}} for m in ("floor", "boxes")}},
    }
    for stem, extra in variants.items():
        scene = dict(base, **extra)
        with open(os.path.join(out, stem + ".json"), "w") as f:
            json.dump(scene, f, indent=2)
            f.write("\n")
# Environment mapping: the room of `moire envmap error-study`.


def room_wall_texture(base, accent, size=64, cells=4):
    """A two-colour checker in the wall's own colours with a white bar near the top edge, so
    every wall (and its orientation) is recognisable in a reflection."""
    cell = size // cells

    def fn(x, y):
        if y < size // 16:
            return (0.9, 0.9, 0.9, 1.0)
        c = base if ((x // cell) + (y // cell)) % 2 == 0 else accent
        return (c[0], c[1], c[2], 1.0)
    return image(size, size, fn)


def room_wall(half, axis, sign, uv_repeat):
    """The wall of the box [-half, half] at half[axis] * sign, facing into the room
    (counter-clockwise seen from inside), the texture's v running down the wall (or towards
    -z on the floor and ceiling)."""
    nrm = [0.0, 0.0, 0.0]
    nrm[axis] = -float(sign)  # inward
    if axis == 1:
        u, v = (1.0, 0.0, 0.0), (0.0, 0.0, float(sign))
    else:
        # u to the right seen from inside (looking along -nrm: right = (-nrm) x up = up x nrm),
        # v down.
        up = (0.0, 1.0, 0.0)
        u = (up[1] * nrm[2] - up[2] * nrm[1], up[2] * nrm[0] - up[0] * nrm[2],
             up[0] * nrm[1] - up[1] * nrm[0])
        v = (0.0, -1.0, 0.0)
    centre = [0.0, 0.0, 0.0]
    centre[axis] = half[axis] * sign
    p, n, t = [], [], []
    for su, sv in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
        p.append(tuple(centre[i] + su * u[i] * half[i] + sv * v[i] * half[i] for i in range(3)))
        n.append(tuple(nrm))
        t.append(((su + 1) / 2 * uv_repeat, (sv + 1) / 2 * uv_repeat))
    # Pick the winding that is counter-clockwise seen from inside: (p1 - p0) x (p2 - p0) must
    # point along the inward normal.
    e1 = [p[1][i] - p[0][i] for i in range(3)]
    e2 = [p[2][i] - p[0][i] for i in range(3)]
    cr = (e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
          e1[0] * e2[1] - e1[1] * e2[0])
    if sum(cr[i] * nrm[i] for i in range(3)) > 0:
        idx = [0, 1, 2, 0, 2, 3]
    else:
        idx = [0, 2, 1, 0, 3, 2]
    return p, n, t, idx


def env_room_scene(out):
    """A closed box room (6 x 4 x 6), each wall its own colours, and a mirror ball of radius 1
    at its centre (node "mirror_ball", reflection factor 1 in extras.moire): the scene of
    `moire envmap error-study`, which scales the ball, and of the probe / ray-traced reflection
    pictures. Lit by the default light with some ambient so the walls keep their texture."""
    g = Gltf()
    trilinear = g.sampler()
    half = (3.0, 2.0, 3.0)
    walls = [  # name, axis, sign, base colour, accent colour (linear)
        ("wall_px", 0, 1, (0.70, 0.12, 0.10), (0.35, 0.05, 0.04)),
        ("wall_nx", 0, -1, (0.10, 0.45, 0.12), (0.04, 0.20, 0.05)),
        ("ceiling", 1, 1, (0.75, 0.75, 0.70), (0.45, 0.45, 0.40)),
        ("floor", 1, -1, (0.55, 0.35, 0.15), (0.20, 0.12, 0.05)),
        ("wall_pz", 2, 1, (0.12, 0.20, 0.65), (0.05, 0.08, 0.30)),
        ("wall_nz", 2, -1, (0.70, 0.60, 0.10), (0.35, 0.28, 0.04)),
    ]
    for name, axis, sign, base, accent in walls:
        tex = g.texture(name + ".png", room_wall_texture(base, accent), trilinear)
        g.mesh(name, room_wall(half, axis, sign, 2.0), g.material(name, tex))
    ball = g.material("mirror", factor=(0.5, 0.5, 0.5, 1.0))
    g.doc["materials"][ball]["extras"] = {"moire": {"reflection": {"factor": 1.0}}}
    g.mesh("mirror_ball", uv_sphere(1.0, (0.0, 0.0, 0.0), 64, 32), ball)
    g.write(os.path.join(out, "env_room"), "env_room")
    scene = {
        "gltf": "env_room/env_room.gltf",
        "image": {"width": 256, "height": 192},
        "background": [0.0, 0.0, 0.0, 1.0],
        "camera": {"position": [0.6, 0.5, 2.8], "target": [0.0, 0.0, 0.0], "fov": 60},
        "light": {"direction": [-0.3, -1.0, -0.4], "ambient": 0.6, "intensity": 0.6},
        "render": {"aa": {"samples": 1}, "environment": {"source": "probe"}},
    }
    with open(os.path.join(out, "env_room.json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


# --------------------------------------------------------------------------------------------
# Special texture maps (docs/techniques/special-maps.md): every material carries
# its `special` block in extras.moire (the scene file can replace it with materials.<name>.special).


def height_field(half, n, fn, grad):
    """An n x n grid over x, z in [-half, half], y = fn(x, z), normals from the gradient grad(x, z)
    = (dy/dx, dy/dz); counter-clockwise seen from above."""
    p, nr, t, idx = [], [], [], []
    for j in range(n + 1):
        for i in range(n + 1):
            x = -half + 2 * half * i / n
            z = -half + 2 * half * j / n
            gx, gz = grad(x, z)
            ln = math.sqrt(gx * gx + 1 + gz * gz)
            p.append((x, fn(x, z), z))
            nr.append((-gx / ln, 1 / ln, -gz / ln))
            t.append((i / n, j / n))
    for j in range(n):
        for i in range(n):
            a = j * (n + 1) + i
            b = a + n + 1
            idx += [a, b, b + 1, a, b + 1, a + 1]
    return p, nr, t, idx


def hills(x, z):
    return 0.35 * math.exp(-((x - 0.3) ** 2 + (z + 0.2) ** 2) / 0.35) + \
        0.2 * math.exp(-((x + 0.5) ** 2 + (z - 0.4) ** 2) / 0.2)


def hills_grad(x, z):
    e1 = 0.35 * math.exp(-((x - 0.3) ** 2 + (z + 0.2) ** 2) / 0.35)
    e2 = 0.2 * math.exp(-((x + 0.5) ** 2 + (z - 0.4) ** 2) / 0.2)
    return (e1 * -2 * (x - 0.3) / 0.35 + e2 * -2 * (x + 0.5) / 0.2,
            e1 * -2 * (z + 0.2) / 0.35 + e2 * -2 * (z - 0.4) / 0.2)


def special_material(g, name, special, factor=(1, 1, 1, 1)):
    m = g.material(name, factor=factor)
    g.doc["materials"][m]["extras"] = {"moire": {"special": special}}
    return m


def write_scene(out, stem, scene):
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


# --------------------------------------------------------------------------------------------
# Projection mappings and the distortion heat map (docs/techniques/projection-mappings.md).
# Each mesh's TEXCOORD_0 is the scene's mapping sampled at the vertices, so the heat-map scenes
# (render.debug) measure the very mapping the mapping scenes compute per fragment.


def torus(big_r=1.0, small_r=0.4, segments=48, rings=24):
    """A torus about z (the hole faces +z); TEXCOORD_0 = the planar mapping along z over its
    bounding box: (0.5 + x / 2.8, 0.5 - y / 2.8)."""
    p, n, t, idx = [], [], [], []
    size = 2 * (big_r + small_r)
    for i in range(rings + 1):
        a = 2 * math.pi * i / rings  # around the tube
        for j in range(segments + 1):
            b = 2 * math.pi * j / segments  # around z
            nrm = (math.cos(a) * math.cos(b), math.cos(a) * math.sin(b), math.sin(a))
            pos = ((big_r + small_r * math.cos(a)) * math.cos(b),
                   (big_r + small_r * math.cos(a)) * math.sin(b), small_r * math.sin(a))
            p.append(pos)
            n.append(nrm)
            t.append((0.5 + pos[0] / size, 0.5 - pos[1] / size))
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            idx += [a, a + 1, b, a + 1, b + 1, b]
    return p, n, t, idx


def capped_cylinder(radius=0.6, half_h=0.8, segments=48):
    """A cylinder about y with flat caps; TEXCOORD_0 = the cylinder mapping (u from the angle,
    v from the height, the seam at -x): on the caps every ring of the texture collapses."""
    p, n, t, idx = [], [], [], []

    def cyl_uv(x, y, z):
        return (math.atan2(-z, x) / (2 * math.pi) + 0.5, 0.5 - y / (2 * half_h))
    for k, y in enumerate((half_h, -half_h)):
        for j in range(segments + 1):
            b = 2 * math.pi * j / segments - math.pi  # start at the seam
            x, z = radius * math.cos(b), -radius * math.sin(b)
            p.append((x, y, z))
            n.append((math.cos(b), 0.0, -math.sin(b)))
            t.append((j / segments, float(k)))
    for j in range(segments):
        a, b = j, j + segments + 1
        idx += [a, b, a + 1, a + 1, b, b + 1]
    for y, ny in ((half_h, 1.0), (-half_h, -1.0)):
        centre = len(p)
        p.append((0.0, y, 0.0))
        n.append((0.0, ny, 0.0))
        t.append((0.5, 0.5 - y / (2 * half_h)))
        for j in range(segments + 1):
            b = 2 * math.pi * j / segments - math.pi
            x, z = radius * math.cos(b), -radius * math.sin(b)
            p.append((x, y, z))
            n.append((0.0, ny, 0.0))
            t.append(cyl_uv(x, y, z) if j < segments else (1.0, t[-1][1]))
        for j in range(segments):
            a = centre + 1 + j
            idx += [centre, a, a + 1] if ny > 0 else [centre, a + 1, a]
    return p, n, t, idx


def mapping_scene(out, stem, meshes, camera, materials, image=(256, 256)):
    """scenes/<stem>.json: textured meshes whose materials get a `mapping` block from the scene
    file's `materials` (meshes: (name, geometry, "checker" | "grid"); the material is the mesh's
    name)."""
    g = Gltf()
    trilinear = g.sampler()
    texs = {"checker": g.texture("checker.png", checker_texture(), trilinear),
            "grid": g.texture("uv_grid.png", uv_grid_texture(), trilinear)}
    for name, geom, tex in meshes:
        g.mesh(name, geom, g.material(name, texs[tex]))
    g.write(os.path.join(out, stem), stem)
    scene = {
        "gltf": stem + "/" + stem + ".gltf",
        "image": {"width": image[0], "height": image[1]},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": camera,
        "light": {"direction": [-0.4, -1.0, -0.6], "ambient": 0.35},
        "materials": materials,
    }
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def heat_scene(out, stem, gltf, metric, camera):
    """render.debug on an existing model (the param meshes or a mapping scene's)."""
    scene = {
        "gltf": gltf,
        "image": {"width": 256, "height": 256},
        "background": [0.0, 0.0, 0.0, 1.0],
        "camera": camera,
        "render": {"debug": metric},
    }
    with open(os.path.join(out, stem + ".json"), "w") as f:
        json.dump(scene, f, indent=2)
        f.write("\n")


def mapping_scenes(out):
    # Planar along z onto a torus: exact on the faces towards +z, stretched on the walls.
    mapping_scene(out, "mapping_planar",
                  [("torus", torus(), "grid")],
                  {"position": [2.2, 1.6, 3.0], "target": [0.0, 0.0, 0.0], "fov": 40},
                  {"torus": {"mapping": {"type": "planar"}}})
    # Cylinder about y, the seam (-x) towards the camera; the caps show the rings collapse.
    mapping_scene(out, "mapping_cylinder",
                  [("cylinder", capped_cylinder(), "checker")],
                  {"position": [-2.4, 1.5, 1.2], "target": [0.0, 0.0, 0.0], "fov": 40},
                  {"cylinder": {"mapping": {"type": "cylinder", "repeat": [3, 1]}}})
    # Sphere (latitude-longitude), the seam and the north pole in view.
    mapping_scene(out, "mapping_sphere",
                  [("sphere", uv_sphere(1.0, (0.0, 0.0, 0.0), 48, 24), "grid")],
                  {"position": [-2.7, 1.6, 0.5], "target": [0.0, 0.0, 0.0], "fov": 40},
                  {"sphere": {"mapping": {"type": "sphere", "repeat": [2, 1]}}})
    # Box mapping on a cube (each face the whole texture) and on a sphere (the faces meet on
    # the lines where the normal's major axis changes).
    mapping_scene(out, "mapping_cube",
                  [("cube", cube(1.2, (-0.8, 0.0, 0.0)), "grid"),
                   ("ball", uv_sphere(0.6, (0.8, 0.0, 0.0), 48, 24), "grid")],
                  {"position": [0.8, 1.8, 3.4], "target": [0.0, 0.0, 0.0], "fov": 40},
                  {"*": {"mapping": {"type": "cube"}}}, image=(384, 256))
    # A slide projector from the upper left over a floor, a box and a ball.
    mapping_scene(out, "mapping_projective",
                  [("floor", plane(2.0, 1.0), "grid"), ("box", cube(0.8, (-0.5, 0.4, 0.0)), "grid"),
                   ("ball", uv_sphere(0.4, (0.6, 0.4, 0.4), 48, 24), "grid")],
                  {"position": [0.0, 2.2, 3.6], "target": [0.0, 0.3, 0.0], "fov": 45},
                  {"*": {"mapping": {"type": "projective", "projector": {
                      "position": [-1.5, 3.0, 1.5], "target": [0.0, 0.0, 0.0], "fov": 35,
                      "aspect": 1.0}}}}, image=(320, 256))
    # The heat maps: the lat-long sphere and the planar bump of tools/make_param_meshes.py (whose
    # numbers `moire param stats` prints). (A planar projection of a closed surface such as the
    # torus folds: half its triangles are flipped, magenta, so the bump shows the stretch.)
    # Poles on z (tools/make_param_meshes.py): the north pole's fan near the top, the equator
    # across the middle.
    side = {"position": [2.4, -1.8, 1.5], "target": [0.0, 0.0, 0.0], "up": [0, 0, 1], "fov": 40}
    heat_scene(out, "distortion_sphere_angle", "param/sphere.gltf", "distortion_angle", side)
    heat_scene(out, "distortion_sphere_area", "param/sphere.gltf", "distortion_area", side)
    heat_scene(out, "distortion_bump_angle", "param/bumpy_patch.gltf", "distortion_angle",
               {"position": [0.0, -2.2, 1.8], "target": [0.0, 0.0, 0.2], "up": [0, 0, 1],
                "fov": 40})
    heat_scene(out, "distortion_bump_stretch", "param/bumpy_patch.gltf", "stretch_linf",
               {"position": [0.0, -2.2, 1.8], "target": [0.0, 0.0, 0.2], "up": [0, 0, 1],
                "fov": 40})


def special_scenes(out):
    """scenes/special_1d.json: isophotes, toon shading and contour lines (1D textures) on three
    spheres and a hill; scenes/special_wood.json: a cube and a sphere cut from the 3D wood volume;
    scenes/special_classification.json: the same coarse hill coloured by pre-classification (left)
    and post-classification (right) of its height."""
    g = Gltf()
    g.mesh("isophote sphere", uv_sphere(0.5, (-1.15, 0.5, 0.0)), special_material(
        g, "isophotes", {"mode": "isophote", "stripes": 12, "line_width": 0.3,
                         "color_b": [0.9, 0.9, 0.85]}))
    g.mesh("toon sphere", uv_sphere(0.5, (0.0, 0.5, 0.0)), special_material(
        g, "toon", {"mode": "toon", "steps": 3, "color_a": [0.08, 0.05, 0.1],
                    "color_b": [1.0, 1.0, 1.0]}, factor=(0.9, 0.35, 0.2, 1)))
    g.mesh("contour sphere", uv_sphere(0.5, (1.15, 0.5, 0.0)), special_material(
        g, "contour", {"mode": "contour", "spacing": 0.1, "line_width": 0.2,
                       "axis": [0.3, 1.0, 0.2], "color_b": [0.55, 0.8, 0.5]}))
    g.write(os.path.join(out, "special_1d"), "special_1d")
    write_scene(out, "special_1d", {
        "gltf": "special_1d/special_1d.gltf",
        "image": {"width": 480, "height": 200},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 0.9, 2.7], "target": [0.0, 0.5, 0.0], "fov": 40},
        "light": {"direction": [-0.5, -0.7, -0.6], "ambient": 0.25},
    })

    g = Gltf()
    wood = {"mode": "wood", "size": 64, "rings": 7, "noise": 0.4, "noise_scale": 3,
            "color_a": [0.32, 0.16, 0.06], "color_b": [0.85, 0.62, 0.36],
            "box_min": [-0.5, -0.5, -0.5], "box_max": [0.5, 0.5, 0.5]}
    g.mesh("wood cube", cube(1.0, (0.0, 0.0, 0.0)), special_material(g, "wood cube", wood),
           rotation_y_deg=30.0)
    ball = dict(wood, box_min=[-0.6, -0.6, -0.6], box_max=[0.6, 0.6, 0.6], wood_axis="z")
    g.mesh("wood sphere", uv_sphere(0.6, (0.0, 0.0, 0.0)), special_material(g, "wood sphere", ball))
    g.doc["nodes"][0]["translation"] = [-0.8, 0.5, 0.0]
    g.doc["nodes"][1]["translation"] = [0.85, 0.6, 0.0]
    g.write(os.path.join(out, "special_wood"), "special_wood")
    write_scene(out, "special_wood", {
        "gltf": "special_wood/special_wood.gltf",
        "image": {"width": 400, "height": 240},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 1.6, 3.4], "target": [0.0, 0.5, 0.0], "fov": 40},
        "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.3},
    })

    g = Gltf()
    tf = {"scalar": "height", "range": [0.0, 0.4], "stripes": 8, "line_width": 0.2,
          "color_a": [0.1, 0.2, 0.8], "color_b": [0.95, 0.85, 0.2], "line_color": [0.0, 0.0, 0.0]}
    coarse = height_field(1.0, 12, hills, hills_grad)
    g.mesh("pre", coarse, special_material(g, "pre", dict(tf, mode="pre_classification")))
    g.mesh("post", coarse, special_material(g, "post", dict(tf, mode="post_classification")))
    g.doc["nodes"][0]["translation"] = [-1.1, 0.0, 0.0]
    g.doc["nodes"][1]["translation"] = [1.1, 0.0, 0.0]
    g.write(os.path.join(out, "special_classification"), "special_classification")
    write_scene(out, "special_classification", {
        "gltf": "special_classification/special_classification.gltf",
        "image": {"width": 480, "height": 220},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 2.4, 2.6], "target": [0.0, 0.0, 0.1], "fov": 45},
        "light": {"direction": [-0.3, -1.0, -0.4], "ambient": 0.35},
    })


def pbr_scene(out):
    """scenes/pbr_materials.json (docs/techniques/pbr-materials.md): render.shading = pbr on two
    rows of spheres, dielectric above and metal below, roughness 0.2 .. 1.0 left to right, and a
    third row that emits: a factor only, an emissive texture (a linear ramp, sRGB-stored) at
    strength 2, and emission on a lit rough dielectric."""
    g = Gltf()
    for row, metallic in enumerate((0.0, 1.0)):
        for col in range(5):
            m = g.material("m%d r%d" % (metallic, col), factor=(0.95, 0.6, 0.25, 1))
            pbr = g.doc["materials"][m]["pbrMetallicRoughness"]
            pbr["metallicFactor"] = metallic
            pbr["roughnessFactor"] = 0.2 * (col + 1)
            g.mesh("sphere %d %d" % (row, col),
                   uv_sphere(0.45, (-2.0 + 1.0 * col, 1.1 - 1.0 * row, 0.0)), m)
    ramp = g.texture("emissive_ramp.png",
                     image(64, 8, lambda x, y: (x / 63, 0.6 * x / 63, 0.2, 1)), g.sampler())
    glow = [
        ("emissive factor", None, [0.2, 0.8, 0.3], 1.0, (0.0, 0.0, 0.0, 1)),
        ("emissive texture", ramp, [1.0, 1.0, 1.0], 2.0, (0.0, 0.0, 0.0, 1)),
        ("emissive lit", None, [0.3, 0.1, 0.0], 1.0, (0.5, 0.5, 0.6, 1)),
    ]
    for i, (name, tex, factor, strength, base) in enumerate(glow):
        m = g.material(name, factor=base)
        g.doc["materials"][m]["emissiveFactor"] = factor
        if tex is not None:
            g.doc["materials"][m]["emissiveTexture"] = {"index": tex}
        if strength != 1.0:
            g.doc["materials"][m]["extensions"] = {
                "KHR_materials_emissive_strength": {"emissiveStrength": strength}}
            g.doc["extensionsUsed"] = ["KHR_materials_emissive_strength"]
        g.doc["materials"][m]["pbrMetallicRoughness"]["roughnessFactor"] = 0.6
        g.mesh(name, uv_sphere(0.45, (-1.0 + 1.0 * i, -0.9, 0.0)), m)
    g.write(os.path.join(out, "pbr_materials"), "pbr_materials")
    write_scene(out, "pbr_materials", {
        "gltf": "pbr_materials/pbr_materials.gltf",
        "image": {"width": 480, "height": 320},
        "background": [0.08, 0.09, 0.12, 1.0],
        "camera": {"position": [0.0, 0.1, 6.0], "target": [0.0, 0.1, 0.0], "fov": 40},
        "light": {"direction": [-0.5, -0.6, -0.6], "intensity": 2.0, "ambient": 0.1},
        "render": {"shading": "pbr"},
    })


# --------------------------------------------------------------------------------------------
# Procedural textures (docs/techniques/procedural-textures.md): one glTF, a floor whose material
# carries a `procedural` block in extras.moire and a plain cube standing on it (geometric edges
# without texture detail); one scene file per pattern replaces the floor's block
# (materials.floor.procedural), all point-sampled: `moire procedural-quality` switches the filter.

PROCEDURAL_PATTERNS = {
    "checker": {"pattern": "checker", "scale": 8, "color_a": [0.8, 0.8, 0.8],
                "color_b": [0.04, 0.04, 0.04]},
    "stripes": {"pattern": "stripes", "scale": 8, "duty": 0.3, "color_a": [0.85, 0.75, 0.2],
                "color_b": [0.05, 0.08, 0.2]},
    "noise": {"pattern": "noise", "scale": 4, "octaves": 7, "gain": 0.6,
              "color_a": [0.05, 0.2, 0.05], "color_b": [0.95, 0.9, 0.7]},
}


def procedural_scenes(out):
    """scenes/procedural_<pattern>.json: the grazing floor of checker_floor (0.3 units above it)
    with a procedural pattern over its texture coordinate, and a plain grey cube on it."""
    g = Gltf()
    m = g.material("floor")
    g.doc["materials"][m]["extras"] = {"moire": {"procedural": PROCEDURAL_PATTERNS["checker"]}}
    g.mesh("floor", plane(60.0, 60.0), m)
    g.mesh("cube", cube(0.5, (0.45, 0.25, -1.2)), g.material("cube", factor=(0.6, 0.6, 0.65, 1)),
           rotation_y_deg=30.0)
    g.write(os.path.join(out, "procedural"), "procedural")
    for name, block in PROCEDURAL_PATTERNS.items():
        write_scene(out, "procedural_" + name, {
            "gltf": "procedural/procedural.gltf",
            "image": {"width": 320, "height": 180},
            "background": [0.30, 0.45, 0.70, 1.0],
            "camera": {"position": [0.0, 0.3, 2.0], "target": [0.0, 0.0, -6.0], "fov": 50},
            "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.4},
            "materials": {"floor": {"procedural": block}},
        })


def taa_scenes(out):
    """Temporal AA's moving-camera scenes (docs/techniques/taa.md), on glTFs of other scenes:
    scenes/taa_floor.json, the textured grazing floor of checker_floor with the camera sliding
    sideways (parallax: near texels move several pixels a frame, far ones a fraction); and
    scenes/taa_cube.json, the procedural floor and cube orbited slowly (the cube's silhouette
    disoccludes floor every frame)."""
    write_scene(out, "taa_floor", {
        "gltf": "checker_floor/checker_floor.gltf",
        "image": {"width": 160, "height": 90},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [0.0, 0.3, 2.0], "target": [0.0, 0.0, -6.0], "fov": 50},
        "light": {"enabled": False},
        "render": {
            "post": {"method": "taa"},
            "camera_path": {"type": "dolly", "from": [-0.2, 0.3, 2.0], "to": [0.2, 0.3, 2.0],
                            "target": [0.0, 0.0, -6.0], "frames": 16},
        },
    })
    write_scene(out, "taa_cube", {
        "gltf": "procedural/procedural.gltf",
        "image": {"width": 160, "height": 90},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"fov": 50},
        "light": {"direction": [-0.5, -1.0, -0.6], "ambient": 0.4},
        "materials": {"floor": {"procedural": PROCEDURAL_PATTERNS["checker"]}},
        "render": {
            "post": {"method": "taa"},
            "camera_path": {"type": "orbit", "center": [0.45, 0.25, -1.2], "radius": 2.0,
                            "height": 0.6, "start_degrees": 20.0, "degrees_per_frame": 1.5},
        },
    })


# --------------------------------------------------------------------------------------------
# Relief mapping (docs/techniques/relief-mapping.md): a floor of raised tiles seen at a grazing
# angle and a cube whose faces carry the same relief with silhouettes (each face maps [0, 1]^2),
# the height map and its colours generated here. The relief's shader-made detail -- the tiles'
# steps, their self-shadows, the cube's relief silhouettes -- is what MSAA does not sample.

def tile_height(x, y, size, tiles):
    """Raised tiles: 1 inside, a bevel to 0 over 0.2 of the tile, 0 (the grout) between."""
    cell = size / tiles
    fx, fy = (x % cell) / (cell - 1), (y % cell) / (cell - 1)
    d = 2 * max(abs(fx - 0.5), abs(fy - 0.5))
    return 1.0 if d < 0.7 else (0.9 - d) / 0.2 if d < 0.9 else 0.0


def relief_height_png(size=128, tiles=4):
    """The height map, stored linearly in red (read through a UNORM twin)."""
    px = bytearray()
    for y in range(size):
        for x in range(size):
            v = int(round(tile_height(x, y, size, tiles) * 255))
            px += bytes((v, v, v, 255))
    return png_bytes(size, size, bytes(px))


def relief_colour_png(size=128, tiles=4):
    """Each tile its own warm stone tone, the grout dark."""
    cell = size // tiles

    def fn(x, y):
        if tile_height(x, y, size, tiles) < 0.5:
            return (0.08, 0.07, 0.06, 1.0)
        i = (x // cell) + tiles * (y // cell)
        k = 0.55 + 0.35 * ((i * 37) % 11) / 10.0
        return (0.75 * k, 0.55 * k, 0.4 * k, 1.0)
    return image(size, size, fn)


def relief_scene(out):
    relief_variant(out, "relief", True)
    relief_variant(out, "relief_plain", False)


def relief_variant(out, name, textured):
    """scenes/relief.json: the relief floor (16 x 16 tiles over [0, 1]^2, mapped once so that the
    silhouette discard applies at its edges) and a relief cube (4 x 4 tiles a face) with
    silhouettes. scenes/relief_plain.json: the same without colour textures (a plain stone
    colour), so that its error is the relief's alone, without the colour texture's filtering."""
    g = Gltf()
    s = g.sampler()
    colour = g.texture("relief_colour.png", relief_colour_png(256, 16), s) if textured else None
    height = g.texture("relief_height.png", relief_height_png(256, 16), s)
    block = {"height_texture": height, "method": "relief", "scale": 0.02, "linear_steps": 32,
             "binary_steps": 6, "shadow": True, "silhouette": True}
    stone = (1, 1, 1, 1) if textured else (0.6, 0.45, 0.33, 1)
    m = g.material("floor", colour, factor=stone)
    g.doc["materials"][m]["extras"] = {"moire": {"relief": block}}
    g.mesh("floor", plane(1.5, 1.0), m)
    cube_colour = g.texture("relief_cube_colour.png", relief_colour_png(), s) if textured else None
    cube_height = g.texture("relief_cube_height.png", relief_height_png(), s)
    c = g.material("cube", cube_colour, factor=stone)
    g.doc["materials"][c]["extras"] = {"moire": {"relief": dict(block, height_texture=cube_height,
                                                                 scale=0.08)}}
    g.mesh("cube", cube(0.6, (0.35, 0.3, -0.3)), c, rotation_y_deg=30.0)
    g.write(os.path.join(out, name), name)
    write_scene(out, name, {
        "gltf": name + "/" + name + ".gltf",
        "image": {"width": 320, "height": 180},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [-0.2, 0.45, 2.1], "target": [0.1, 0.0, -1.0], "fov": 45},
        "light": {"direction": [-0.8, -0.5, -0.4], "ambient": 0.3},
        "materials": {"floor": {"relief": block}},
    })


# --------------------------------------------------------------------------------------------
# Normal mapping (docs/techniques/pbr-materials.md "Normal mapping").


def normal_map_png(size=128, tiles=4, strength=6.0):
    """The relief tiles' height field as a glTF tangent-space normal map (glTF 2.0 3.9.3: linear
    RGB = (n + 1) / 2, +X along u, +Y up the image, i.e. towards -v), from central differences of
    tile_height in texels (periodic), `strength` the height's scale in texel units."""
    px = bytearray()
    for y in range(size):
        for x in range(size):
            du = (tile_height((x + 1) % size, y, size, tiles) -
                  tile_height((x - 1) % size, y, size, tiles)) * 0.5 * strength
            dv = (tile_height(x, (y + 1) % size, size, tiles) -
                  tile_height(x, (y - 1) % size, size, tiles)) * 0.5 * strength
            # The surface z = h(u, v): normal (-dh/du, -dh/dv, 1) in (u, v, z); +Y is -v.
            nx, ny, nz = _norm((-du, dv, 1.0))
            px += bytes((int(round((nx + 1) * 127.5)), int(round((ny + 1) * 127.5)),
                         int(round((nz + 1) * 127.5)), 255))
    return png_bytes(size, size, bytes(px))


def normal_map_scene(out):
    """scenes/normal_map.json: the relief scene's tiles as a normal map instead of a height
    field -- a floor (16 x 16 tiles) and a sphere (8 x 4 tiles around it), both without TANGENT
    (the loader generates them), a rough stone dielectric, render.shading = pbr under a low light;
    compare with --set render.normal_maps=false."""
    g = Gltf()
    s = g.sampler()
    floor_map = g.texture("normal_floor.png", normal_map_png(256, 16), s)
    sphere_map = g.texture("normal_sphere.png", normal_map_png(256, 8), s)
    stone = (0.6, 0.45, 0.33, 1)
    for name, tex, geom in (("floor", floor_map, plane(1.5, 1.0)),
                            ("sphere", sphere_map, uv_sphere(0.35, (0.25, 0.35, -0.2)))):
        m = g.material(name, None, factor=stone)
        g.doc["materials"][m]["normalTexture"] = {"index": tex}
        g.doc["materials"][m]["pbrMetallicRoughness"]["metallicFactor"] = 0.0
        g.doc["materials"][m]["pbrMetallicRoughness"]["roughnessFactor"] = 0.6
        g.mesh(name, geom, m)
    g.write(os.path.join(out, "normal_map"), "normal_map")
    write_scene(out, "normal_map", {
        "gltf": "normal_map/normal_map.gltf",
        "image": {"width": 320, "height": 180},
        "background": [0.30, 0.45, 0.70, 1.0],
        "camera": {"position": [-0.2, 0.6, 2.0], "target": [0.1, 0.05, -0.6], "fov": 45},
        "light": {"direction": [-0.8, -0.5, -0.4], "ambient": 0.3},
        "render": {"shading": "pbr"},
    })


def generate(out):
    foliage_scene(out)
    default_scene(out)
    for case in AA_CASES:
        aa_edge_scene(out, case)
    post_aa_scene(out, "post_aa", 48, 24)
    post_aa_scene(out, "post_aa_heavy", 216, 108)
    checker_floor_scene(out)
    mip_filters_scene(out)
    affine_quad_scene(out)
    envmap_scenes(out)
    lightmap_scene(out)
    env_room_scene(out)
    mapping_scenes(out)
    special_scenes(out)
    pbr_scene(out)
    procedural_scenes(out)
    taa_scenes(out)
    relief_scene(out)
    normal_map_scene(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default=os.path.join(os.path.dirname(__file__), "..", "scenes"))
    ap.add_argument("--check", action="store_true",
                    help="regenerate into a temporary folder and compare with --out")
    args = ap.parse_args()
    if not args.check:
        generate(args.out)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        generate(tmp)
        bad = []
        for root, _, files in os.walk(tmp):
            for name in files:
                rel = os.path.relpath(os.path.join(root, name), tmp)
                committed = os.path.join(args.out, rel)
                if not os.path.exists(committed) or not filecmp.cmp(
                        os.path.join(root, name), committed, shallow=False):
                    bad.append(rel)
        if bad:
            print("scenes differ from tools/make_scenes.py output: " + ", ".join(sorted(bad)))
            return 1
        print("scenes match tools/make_scenes.py")
        return 0


if __name__ == "__main__":
    sys.exit(main())
