#!/usr/bin/env python3
"""Viewer soak (docs/TESTING.md): `moire view` for N frames under X while a script keeps changing
settings that rebuild pipelines, render targets, post-pass images, the swapchain and the shaders.

The viewer writes a status file after every frame (frame number, resident memory from
/proc/self/statm, device memory live through gpu::allocateMemoryTracked); this script drives it
through its command file and reads the status back. One cycle of commands goes through every
step below and ends in the state it started from. The first --warmup-cycles cycles are the
warm-up, run with one frame per step: the shader reload at the end of each cycle drops every
pipeline, and lavapipe's LLVM compiles of the ~10 pipelines the next cycle rebuilds leave the
heap growing for about 8 cycles before it stays at its working size (docs/TESTING.md has the
curve; without the reload step it is flat after one cycle). The baseline is the status at the end
of the first cycle after the warm-up (run as the measured ones are: two frames are in flight, and
each frame slot keeps the targets of what it last rendered); then cycles run with --step-frames frames per step until --frames frames have
been drawn after the baseline. Every measured cycle must end with exactly the baseline's device
memory (bytes and number of allocations), and resident memory at the last frame may exceed the
baseline by less than --max-rss-growth-mb (5 MB: the issue's bound). Exit 0 when both hold, 1
otherwise; the result is printed as JSON. A frame takes the viewer's full path every time:
`continuous on` renders the scene each frame, uploads it and composites it with the panel (presented from the renderer's
device image).

usage: run_viewer_soak.py MOIRE SCENE [--frames N] [--size WxH] [--window WxH]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

# One cycle. Each entry is a list of viewer commands sent together; "touch-shader" is done by
# this script (a comment appended to a shader of the viewer's private shader folder, which
# makes it recompile every shader and swap the renderer's and the composite pass's pipelines).
# Sizes are relative to the scene's image size (W, H) and the window (WW, WH).
def cycle(w, h, ww, wh):
    return [
        ["set render.aa.samples=4"],  # 4x MSAA: new colour/depth targets, resolve, pipelines
        ["set render.aa.sample_shading=true"],  # another pipeline variant
        ["set render.aa.sample_shading=false", "set render.aa.samples=1"],
        ["set render.aa.method=fsaa", "set render.aa.fsaa_factor=2"],  # 2x the target size
        ["set render.aa.method=msaa"],
        ["set render.post.method=smaa"],  # SMAA's edge / weight images and pipelines
        ["set render.post.method=fxaa"],
        ["set render.post.method=none"],
        ["set render.texture.mip_generation=compute"],  # mip compute pipeline, re-uploads
        ["set render.texture.mip_generation=blit"],
        ["set render.texture.filter_impl=shader"],  # shader-side filter pipeline variant
        ["set render.texture.filter_impl=hardware"],
        ["set image.width=%d" % (w + 24), "set image.height=%d" % (h + 16)],  # targets resized
        ["set image.width=%d" % w, "set image.height=%d" % h],
        ["setb background=[0,0,1,1]", "view wipe"],  # set B rendered too, second upload slot
        ["view heat"],
        ["view a"],
        ["lens on", "cursor %d %d" % (ww - w // 2, wh // 2)],
        ["lens off"],
        ["resize %d %d" % (ww + 40, wh + 30)],  # swapchain rebuilt
        ["resize %d %d" % (ww, wh)],
        ["present-mode immediate"],  # swapchain rebuilt with another mode
        ["vsync off"],  # back to the --no-vsync mode
        ["touch-shader"],
    ]


def read_status(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("moire")
    ap.add_argument("scene")
    ap.add_argument("--shaders", required=True, help="the shaders/ folder to copy")
    ap.add_argument("--frames", type=int, default=1000)
    ap.add_argument("--size", default="96x64", help="the scene's image size")
    ap.add_argument("--window", default="560x300")
    ap.add_argument("--max-rss-growth-mb", type=float, default=5.0)
    ap.add_argument("--step-frames", type=int, default=4,
                    help="frames drawn after a step's commands were taken before the next step")
    ap.add_argument("--warmup-cycles", type=int, default=8)
    ap.add_argument("--timeout", type=float, default=300.0)
    ap.add_argument("--no-shader-reload", action="store_true",
                    help="leave out the touch-shader step (docs/TESTING.md: what it costs)")
    a = ap.parse_args()
    if not os.environ.get("DISPLAY"):
        print("no DISPLAY: run under tools/dev test (it starts Xvfb) or xvfb-run", file=sys.stderr)
        return 1
    a.moire, a.scene, a.shaders = (os.path.abspath(p) for p in (a.moire, a.scene, a.shaders))
    w, h = (int(v) for v in a.size.split("x"))
    ww, wh = (int(v) for v in a.window.split("x"))

    work = tempfile.mkdtemp(prefix="moire-viewer-soak-")
    shaders = os.path.join(work, "shaders")
    shutil.copytree(a.shaders, shaders)
    status = os.path.join(work, "status.json")
    commands = os.path.join(work, "commands.txt")
    env = dict(os.environ)
    # As Soak.Gpu1000Renders: the validation layer keeps its own per-object state, which would be
    # measured as the viewer's memory; the viewer tests run the same paths with validation on.
    env["MOIRE_VALIDATION"] = "0"
    args = [a.moire, "view", a.scene, "--set", "image.width=%d" % w, "--set",
            "image.height=%d" % h, "--window", a.window, "--no-vsync", "--status", status,
            "--commands", commands, "--shader-dir", shaders, "--timeout", str(a.timeout)]
    start = time.monotonic()
    log = open(os.path.join(work, "viewer.log"), "w+")
    proc = subprocess.Popen(args, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT)

    def fail(why):
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        log.seek(0)
        sys.stderr.write(log.read()[-4000:])
        print("viewer soak FAILED: " + why, file=sys.stderr)
        return 1

    def wait_status(pred, seconds=60.0):
        until = time.monotonic() + seconds
        while time.monotonic() < until:
            s = read_status(status)
            if s is not None and pred(s):
                return s
            if proc.poll() is not None:
                return None
            time.sleep(0.005)
        return None

    def send(lines):
        tmp = commands + ".tmp"
        with open(tmp, "w") as f:
            f.write("\n".join(lines) + "\n")
        os.rename(tmp, commands)
        until = time.monotonic() + 60.0
        while os.path.exists(commands):
            if time.monotonic() > until or proc.poll() is not None:
                return False
            time.sleep(0.002)
        return True

    generation = 0

    def step(cmds, frames):
        nonlocal generation
        if cmds == ["touch-shader"]:
            with open(os.path.join(shaders, "mesh.frag"), "a") as f:
                f.write("// soak %d\n" % generation)
            generation += 1
            s = wait_status(lambda s: s["shader_generation"] >= generation)
            if s is None:
                return None
        elif not send(cmds):
            return None
        taken = read_status(status)
        f0 = taken["frame"] if taken else 0
        return wait_status(lambda s: s["frame"] >= f0 + frames)

    s = wait_status(lambda s: s["frame"] >= 1, 120.0)
    if s is None:
        return fail("the viewer drew no frame")
    if not send(["continuous on"]):
        return fail("the viewer did not take the first command")
    steps = cycle(w, h, ww, wh)
    if a.no_shader_reload:
        steps = [c for c in steps if c != ["touch-shader"]]
    samples = []  # (frame, rss, device bytes, device allocations) at every cycle's end
    baseline = None
    cycles = 0
    while True:
        warm = cycles < a.warmup_cycles
        for cmds in steps:
            s = step(cmds, 1 if warm else a.step_frames)
            if s is None:
                return fail("step %s: the viewer stopped answering" % cmds)
            for key in ("render_error", "settings_error", "shader_error"):
                if s[key]:
                    return fail("step %s: %s %s" % (cmds, key, s[key]))
        cycles += 1
        point = {"cycle": cycles, "frame": s["frame"], "rss_bytes": s["rss_bytes"],
                 "device_memory_bytes": s["device_memory_bytes"],
                 "device_allocations": s["device_allocations"], "warmup": warm}
        samples.append(point)
        # The baseline is the end of the first cycle run as the measured ones are (step_frames
        # frames a step): the renderer keeps two frames in flight, each slot holding the targets
        # of the settings it last rendered, so after one-frame warm-up steps the two slots hold
        # two different steps' targets, and after longer steps both hold the last step's.
        if cycles == a.warmup_cycles + 1:
            baseline = point
            warmup_wall = time.monotonic() - start
        if baseline is not None and s["frame"] >= baseline["frame"] + a.frames:
            break
    if not send(["quit"]):
        return fail("quit not taken")
    try:
        rc = proc.wait(timeout=60)
    except subprocess.TimeoutExpired:
        return fail("the viewer did not exit after quit")
    wall = time.monotonic() - start
    end = samples[-1]
    measured = [p for p in samples if p["cycle"] >= baseline["cycle"]]
    growth_mb = (end["rss_bytes"] - baseline["rss_bytes"]) / float(1 << 20)
    dev_ok = all(p["device_memory_bytes"] == baseline["device_memory_bytes"] and
                 p["device_allocations"] == baseline["device_allocations"] for p in measured)
    ok = rc == 0 and dev_ok and growth_mb < a.max_rss_growth_mb
    print(json.dumps({
        "frames_measured": end["frame"] - baseline["frame"], "frames_total": end["frame"],
        "warmup_cycles": a.warmup_cycles, "cycles": cycles, "steps_per_cycle": len(steps),
        "size": a.size, "window": a.window, "wall_s": round(wall, 1),
        "warmup_wall_s": round(warmup_wall, 1), "exit": rc,
        "rss_baseline_bytes": baseline["rss_bytes"], "rss_end_bytes": end["rss_bytes"],
        "rss_growth_mb": round(growth_mb, 3), "max_rss_growth_mb": a.max_rss_growth_mb,
        "rss_peak_measured_bytes": max(p["rss_bytes"] for p in measured),
        "device_memory_constant": dev_ok, "samples": samples, "pass": ok}, indent=1))
    if not ok:
        return fail("growth %.3f MB (limit %g), device memory constant: %s, exit %d" %
                    (growth_mb, a.max_rss_growth_mb, dev_ok, rc))
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
