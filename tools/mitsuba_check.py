#!/usr/bin/env python3
"""External check of the CPU reference's ground truth (docs/techniques/ground-truth.md).

Mitsuba 3 (PyPI mitsuba==3.9.1, variant scalar_rgb) renders the shipped grazing checker floor
(scenes/checker_floor.json, unlit, black background): the floor as an area emitter whose radiance
is the sRGB-decoded texture with bilinear lookups (REPEAT), a box pixel filter and stratified
samples, twice with two seeds (their difference estimates its own noise). moire renders the same
view with render.texture.filter = ground_truth on the CPU and writes its per-pixel standard error
(render --truth-error). The script prints a markdown table per band of rows: the RMS difference
against Mitsuba next to the noise both estimates claim, and the PSNR of moire's filters against
Mitsuba over the floor.

Dev-time only (not CI): creates a venv at $MOIRE_MITSUBA_VENV (default /tmp/moire-mitsuba-venv)
and installs Mitsuba there on first use.

  tools/mitsuba_check.py [--moire build/release/moire] [--spp 1024] [--size 480x270]
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = Path(os.environ.get("MOIRE_MITSUBA_VENV", "/tmp/moire-mitsuba-venv"))
MITSUBA = "mitsuba==3.9.1"


def ensure_mitsuba():
    """Re-runs this script under the venv's Python when mitsuba is not importable here."""
    try:
        import mitsuba  # noqa: F401
        return
    except ImportError:
        pass
    py = VENV / "bin" / "python"
    if not py.exists():
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        subprocess.run([str(py), "-m", "pip", "install", "-q", MITSUBA, "numpy"], check=True)
    os.execv(str(py), [str(py), __file__] + sys.argv[1:])


def floor_mesh(gltf_path, out_obj):
    """The glTF floor as an OBJ with the glTF's own texture coordinates (loaded unflipped)."""
    g = json.loads(Path(gltf_path).read_text())
    buf = (Path(gltf_path).parent / g["buffers"][0]["uri"]).read_bytes()
    prim = g["meshes"][0]["primitives"][0]

    def read(acc_index):
        acc = g["accessors"][acc_index]
        view = g["bufferViews"][acc["bufferView"]]
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3}[acc["type"]]
        fmt = {5126: "f", 5125: "I", 5123: "H"}[acc["componentType"]]
        off = view.get("byteOffset", 0) + acc.get("byteOffset", 0)
        vals = struct.unpack_from("<" + fmt * (n * acc["count"]), buf, off)
        return [vals[i * n:(i + 1) * n] for i in range(acc["count"])]

    pos, nrm = read(prim["attributes"]["POSITION"]), read(prim["attributes"]["NORMAL"])
    uv, idx = read(prim["attributes"]["TEXCOORD_0"]), [i[0] for i in read(prim["indices"])]
    lines = [f"v {p[0]!r} {p[1]!r} {p[2]!r}" for p in pos]
    lines += [f"vt {t[0]!r} {t[1]!r}" for t in uv]
    lines += [f"vn {n[0]!r} {n[1]!r} {n[2]!r}" for n in nrm]
    for i in range(0, len(idx), 3):
        a, b, c = (k + 1 for k in idx[i:i + 3])
        lines.append(f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}")
    Path(out_obj).write_text("\n".join(lines) + "\n")
    return Path(gltf_path).parent / g["images"][0]["uri"]


def render_mitsuba(mi, scene_json, obj, texture, width, height, spp, seed):
    cam = scene_json["camera"]
    scene = mi.load_dict({
        "type": "scene",
        # max_depth 1: only what the camera sees directly (the emitting floor), no bounce.
        "integrator": {"type": "path", "max_depth": 1},
        "sensor": {
            "type": "perspective", "fov": cam["fov"], "fov_axis": "y",
            "near_clip": 0.01, "far_clip": 1000.0,
            "to_world": mi.ScalarTransform4f().look_at(
                origin=cam["position"], target=cam["target"], up=[0, 1, 0]),
            "film": {"type": "hdrfilm", "width": width, "height": height,
                     "rfilter": {"type": "box"}, "pixel_format": "rgba",
                     "component_format": "float32"},
            "sampler": {"type": "stratified", "sample_count": spp, "seed": seed},
        },
        "floor": {
            "type": "obj", "filename": str(obj), "flip_tex_coords": False,
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.0}},
            "emitter": {"type": "area", "radiance": {
                "type": "bitmap", "filename": str(texture), "filter_type": "bilinear",
                "wrap_mode": "repeat", "raw": False}},
        },
    })
    import numpy as np
    return np.array(mi.render(scene, spp=spp, seed=seed), dtype=np.float64)


def run_moire(moire, scene, size, sets, out, truth_error=None, backend="cpu"):
    cmd = [str(moire), "render", str(scene), "--backend", backend, "--size", size, "-o", str(out),
           "--set", "background=[0,0,0,1]"]
    for s in sets:
        cmd += ["--set", s]
    if truth_error:
        cmd += ["--truth-error", str(truth_error)]
    r = subprocess.run(cmd, check=True, capture_output=True, text=True)
    return r.stderr.strip()


def main():
    ensure_mitsuba()
    import mitsuba as mi
    import numpy as np
    mi.set_variant("scalar_rgb")
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--moire", default=str(ROOT / "build/release/moire"))
    ap.add_argument("--scene", default=str(ROOT / "scenes/checker_floor.json"))
    ap.add_argument("--size", default="480x270")
    ap.add_argument("--spp", type=int, default=1024, help="Mitsuba samples per pixel (a square)")
    ap.add_argument("--bands", type=int, default=8)
    ap.add_argument("--save", help="Write the images (moire, its SE, both Mitsuba seeds) to this .npz")
    a = ap.parse_args()
    width, height = (int(v) for v in a.size.split("x"))
    scene_json = json.loads(Path(a.scene).read_text())
    tmp = Path(tempfile.mkdtemp(prefix="moire-mitsuba-"))
    obj = tmp / "floor.obj"
    texture = floor_mesh(Path(a.scene).parent / scene_json["gltf"], obj)

    t0 = time.time()
    gt_note = run_moire(a.moire, a.scene, a.size, ["render.texture.filter=ground_truth"],
                        tmp / "gt.exr", tmp / "se.exr")
    t_gt = time.time() - t0
    gt = np.array(mi.Bitmap(str(tmp / "gt.exr")), dtype=np.float64)[:, :, :3]
    se = np.array(mi.Bitmap(str(tmp / "se.exr")), dtype=np.float64)[:, :, 0]
    # The filters on the GPU path (lavapipe), as `moire texture-quality` measures them.
    filters = {
        "shader anisotropic, N <= 16 (GPU)": ["render.texture.filter_impl=shader",
                                              "render.texture.filter=anisotropic",
                                              "render.texture.max_anisotropy=16"],
        "hardware anisotropic 16x (GPU)": ["render.texture.max_anisotropy=16"],
        "hardware trilinear (GPU)": [],
    }
    imgs = {}
    for name, sets in filters.items():
        run_moire(a.moire, a.scene, a.size, sets, tmp / "f.exr", backend="gpu")
        imgs[name] = np.array(mi.Bitmap(str(tmp / "f.exr")), dtype=np.float64)[:, :, :3]

    t0 = time.time()
    m = [render_mitsuba(mi, scene_json, obj, texture, width, height, a.spp, s) for s in (1, 2)]
    t_mi = (time.time() - t0) / 2
    if a.save:
        np.savez_compressed(a.save, moire=gt, se=se, mitsuba1=m[0], mitsuba2=m[1])
    ref = 0.5 * (m[0][:, :, :3] + m[1][:, :, :3])
    coverage = np.minimum(m[0][:, :, 3], m[1][:, :, 3])
    # The Mitsuba mean's noise per pixel: each seed's error has variance d^2 / 2 in expectation,
    # the mean of two a quarter of d^2.
    noise2 = (0.5 * (m[0][:, :, :3] - m[1][:, :, :3])) ** 2
    full = (coverage > 0.999) & (se >= 0)
    rows = np.where(full.any(axis=1))[0]
    # One sub-pixel offset between the two images (a geometric difference, e.g. where the edges
    # fall: float32 transforms, the 1/256 px vertex grid), fitted by least squares below the far
    # band: diff ~ dx * dI/dx + dy * dI/dy. Two parameters over ~60000 pixels; noise does not
    # correlate with the gradient, so the fit takes out only a shift.
    gy, gx = np.gradient(ref, axis=(0, 1))
    fit = full.copy()
    fit[:rows[0] + (rows[-1] - rows[0]) // 8] = False
    shift = np.linalg.lstsq(np.stack([gx[fit].ravel(), gy[fit].ravel()], 1),
                            (gt - ref)[fit].ravel(), rcond=None)[0]
    shifted = gt - shift[0] * gx - shift[1] * gy
    partial = (coverage > 0.001) & ~full
    print(f"moire: {gt_note}")
    print(f"moire ground truth {t_gt:.1f} s; Mitsuba 3.9.1 scalar_rgb {a.spp} spp stratified, "
          f"{t_mi:.1f} s a seed; {width}x{height}; floor pixels {int(full.sum())} "
          f"(rows {rows[0]}-{rows[-1]}), partly covered {int(partial.sum())} (left out)\n")
    print("| rows | pixels | RMS diff moire - Mitsuba | mean diff (signed) | Mitsuba noise (RMS) "
          "| moire SE (RMS) | expected RMS | diff / expected | the same, one shift removed "
          "| worst diff |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    edges = np.linspace(rows[0], rows[-1] + 1, a.bands + 1).round().astype(int)
    for b in range(a.bands):
        sel = full.copy()
        sel[:edges[b]] = False
        sel[edges[b + 1]:] = False
        d2 = ((gt - ref) ** 2)[sel].mean()  # over pixels and RGB
        n2 = noise2[sel].mean()
        s2 = (se[sel] ** 2).mean()  # the worst channel's SE: an upper bound per channel
        exp = np.sqrt(n2 + s2)
        worst = np.abs(gt - ref)[sel].max()
        bias = (gt - ref)[sel].mean()
        d2s = ((shifted - ref) ** 2)[sel].mean()
        print(f"| {edges[b]}-{edges[b + 1] - 1} | {int(sel.sum())} | {np.sqrt(d2):.2e} | "
              f"{bias:+.1e} | {np.sqrt(n2):.2e} | {np.sqrt(s2):.2e} | {exp:.2e} | "
              f"{np.sqrt(d2) / exp:.2f} | {np.sqrt(d2s) / exp:.2f} | {worst:.2e} |")
    print(f"\nThe shift removed: ({shift[0]:+.1e}, {shift[1]:+.1e}) px (x right, y down), "
          "moire's image against Mitsuba's.")

    def psnr(img):
        mse = ((img - ref) ** 2)[full].mean()
        return 10 * np.log10(1.0 / mse)
    print("\nPSNR over the floor against Mitsuba (dB; the Mitsuba mean's own noise: "
          f"{psnr(ref + np.sqrt(noise2)):.1f} dB):\n")
    print("| image | PSNR vs Mitsuba (dB) |\n|---|---|")
    print(f"| moire ground truth | {psnr(gt):.2f} |")
    for name, img in imgs.items():
        print(f"| {name} | {psnr(img):.2f} |")


if __name__ == "__main__":
    main()
