#!/usr/bin/env python3
"""Same inputs, same bytes (docs/TESTING.md): renders SCENE RUNS times in separate processes on one
path and requires every output file to be byte-identical to the first. EXR output (32-bit float) so
that a difference in the last bit of any channel shows, not only one that survives 8-bit sRGB.
Validation is off here (it is on in every other device test): it only slows each start-up.

usage: run_determinism.py MOIRE SCENE BACKEND [--threads N] [--runs 10] [--size 48x32]
"""
import argparse
import hashlib
import os
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("moire")
    ap.add_argument("scene")
    ap.add_argument("backend", choices=["gpu", "cpu"])
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--size", default="48x32")
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    digests = []
    with tempfile.TemporaryDirectory(prefix="moire-det-") as work:
        for i in range(a.runs):
            out = os.path.join(work, "run%02d.exr" % i)
            cmd = [a.moire, "render", os.path.abspath(a.scene), "-o", out, "--backend", a.backend,
                   "--size", a.size]
            if a.threads is not None:
                cmd += ["--threads", str(a.threads)]
            for s in a.set:
                cmd += ["--set", s]
            p = subprocess.run(cmd, capture_output=True, env=dict(os.environ, MOIRE_VALIDATION="0"),
                               timeout=120)
            if p.returncode != 0:
                print("run %d failed (exit %d): %s" % (i, p.returncode, p.stderr.decode()))
                return 1
            with open(out, "rb") as f:
                digests.append(hashlib.sha256(f.read()).hexdigest())
    distinct = sorted(set(digests))
    label = a.backend + ("" if a.threads is None else " --threads %d" % a.threads)
    print("%s: %d runs, %d distinct output(s): %s" % (label, a.runs, len(distinct),
                                                      ", ".join(d[:16] for d in distinct)))
    return 0 if len(distinct) == 1 else 1


if __name__ == "__main__":
    sys.exit(main())
