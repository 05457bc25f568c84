#!/usr/bin/env python3
"""Vulkan fault injection through the `moire` binary (docs/TESTING.md).

MOIRE_FAULT=<kind>@<N> makes the N-th checked Vulkan call (or, for `timeout`, the N-th fence wait)
fail with that result without calling Vulkan. This script first runs the render once with
MOIRE_FAULT=count to learn how many injection points it passes, then injects `kind` at every
STRIDE-th point (offset OFFSET) and requires, for each run, with validation on:
  - exit status 2, not a signal;
  - exactly one "moire: error:" line, saying what happened in words (`expect` below);
  - no validation message at all ("moire: vulkan ..."): nothing destroyed while in use, nothing
    leaked at device destruction (the teardown check would also turn that into exit status 3);
  - no output image and no temporary file.
Then MOIRE_FAULT=leak must fail the process (exit 3) with the teardown message: proof that a
leaked Vulkan object fails a test.

usage: run_faults.py MOIRE SCENE KIND [--stride S] [--offset O]   (KIND: device_lost, oom,
       host_oom, timeout, leak)
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

EXPECT = {
    "device_lost": "device was lost",
    "oom": "out of GPU memory",
    "host_oom": "out of host memory",
    "timeout": "did not finish within",
}


SYNC = {"VK_LAYER_ENABLES": "VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT"}


def run(moire, scene, work, fault, extra_env=None, extra_args=()):
    env = dict(os.environ, MOIRE_VALIDATION="1", MOIRE_FAULT=fault, **(extra_env or {}))
    out = os.path.join(work, "out.png")
    args = list(extra_args) if "--size" in extra_args else ["--size", "16x16", *extra_args]
    p = subprocess.run([moire, "render", scene, "-o", out, *args],
                       cwd=work, env=env,
                       stdin=subprocess.DEVNULL, capture_output=True, timeout=120)
    return p.returncode, p.stderr.decode(errors="replace"), sorted(os.listdir(work))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("moire")
    ap.add_argument("scene")
    ap.add_argument("kind", choices=sorted(EXPECT) + ["leak", "sync_hazard", "real_timeout"])
    ap.add_argument("--stride", type=int, default=1)
    ap.add_argument("--offset", type=int, default=1)
    a = ap.parse_args()
    scene = os.path.abspath(a.scene)
    with tempfile.TemporaryDirectory(prefix="moire-fault-") as work:
        if a.kind == "leak":
            rc, err, files = run(a.moire, scene, work, "leak")
            ok = rc == 3 and "while destroying the device" in err and "VkBuffer" in err
            print("leak: exit %d, %s" % (rc, "reported" if ok else "NOT reported:\n" + err))
            return 0 if ok else 1
        if a.kind == "real_timeout":
            # A real time-out, not an injected one: 1 microsecond for a 512x512 render. Whether
            # the GPU finishes within the grace period (a clean throw) or not (the process ends
            # at once), the result must be the same: exit 2, one message, nothing left.
            ok = True
            for i in range(3):
                rc, err, files = run(a.moire, scene, work, "", None,
                                     ("--size", "512x512", "--timeout", "0.000001"))
                lines = [l for l in err.splitlines() if l.startswith("moire: error:")]
                good = (rc == 2 and len(lines) == 1 and "did not finish within" in lines[0] and
                        "moire: vulkan" not in err and not files)
                print("real time-out %d: exit %d, %s" % (i, rc, "clean" if good else
                                                         "NOT clean:\n" + err + str(files)))
                ok = ok and good
                for f in files:
                    os.remove(os.path.join(work, f))
            return 0 if ok else 1
        if a.kind == "sync_hazard":
            # With synchronization validation on, the clean render has no message and the
            # render whose barriers wait for nothing has a SYNC-HAZARD one.
            rc0, err0, _ = run(a.moire, scene, work, "", SYNC)
            os.remove(os.path.join(work, "out.png"))
            rc1, err1, _ = run(a.moire, scene, work, "sync_hazard", SYNC)
            clean = rc0 == 0 and "moire: vulkan" not in err0
            caught = "SYNC-HAZARD" in err1
            print("sync validation: clean render %s, hazard %s" %
                  ("has no message" if clean else "HAS MESSAGES:\n" + err0,
                   "reported" if caught else "NOT reported:\n" + err1))
            return 0 if clean and caught else 1
        rc, err, files = run(a.moire, scene, work, "count")
        m = re.search(r"fault points: (\d+) checked calls, (\d+) fence waits", err)
        if rc != 0 or not m:
            print("the render without a fault failed (exit %d):\n%s" % (rc, err))
            return 1
        os.remove(os.path.join(work, "out.png"))
        points = int(m.group(2) if a.kind == "timeout" else m.group(1))
        failed = tried = 0
        for n in range(a.offset, points + 1, a.stride):
            tried += 1
            rc, err, files = run(a.moire, scene, work, "%s@%d" % (a.kind, n))
            lines = [l for l in err.splitlines() if l.startswith("moire: error:")]
            problems = []
            if rc != 2:
                problems.append("exit %d" % rc)
            if len(lines) != 1:
                problems.append("%d error lines" % len(lines))
            elif EXPECT[a.kind] not in lines[0]:
                problems.append("message lacks %r" % EXPECT[a.kind])
            for mark in ("moire: vulkan", "internal error", "AddressSanitizer", "runtime error:"):
                if mark in err:
                    problems.append("stderr has %r" % mark)
            if files:
                problems.append("files left: %s" % files)
                for f in files:
                    os.remove(os.path.join(work, f))
            if problems:
                failed += 1
                print("FAIL %s@%d: %s\n  %s" % (a.kind, n, "; ".join(problems),
                                                err.strip().replace("\n", "\n  ")))
        print("%s: %d of %d injection points (every %d of %d) reported cleanly" %
              (a.kind, tried - failed, tried, a.stride, points))
        return 1 if failed or tried == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
