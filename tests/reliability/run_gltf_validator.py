#!/usr/bin/env python3
"""Renders every asset of the Khronos glTF-Validator's test corpus through the `moire` binary.

The corpus (../shared/assets/gltf-validator, see its README.md) holds 372 assets, each `X.gltf` or
`X.glb` with the validator's report `X.gltf.report.json` / `X.glb.report.json` beside it. The
expected outcome comes from the validator's report, never from moire: an asset with
`issues.numErrors == 0` is valid glTF 2.0 and must render. For each asset this runs
`moire render ASSET -o OUT.png --backend cpu --size 32x32` (no shell) and requires

  - no signal and no time-out (a crash or a hang), exit status 0 or 2;
  - exit 2 (refused): exactly one stderr line, starting "moire: error: " and naming the asset,
    and no output file (no image, no temporary);
  - exit 0 (rendered): the PNG exists, and every stderr line is a "moire: warning: " or
    "moire: note: " line (nothing from tinygltf or a decoder), at most one of each text;
  - numErrors == 0: exit 0, unless the asset is in EXCEPTIONS (a required extension moire does
    not implement, with the reason); an exception that renders is reported too, so the list
    cannot go stale.

Why a process per asset and not one in-process gtest: the contract is about the binary (exit
status, the one stderr line, no file left behind), and a crash in one asset must be reported as
that asset's failure, not end the run. The CPU backend at 32x32 makes a run about 0.2 s; two
workers keep the whole corpus near a minute on 2 cores.

Without the corpus the test exits 77 (skip), or 1 when CI is set (tests/support/test_env.hpp's
rule for assets). `--json FILE` writes each asset's outcome for tools/gltf_validator_table.py.

usage: run_gltf_validator.py MOIRE_BINARY CORPUS_DIR (or $MOIRE_ASSETS/gltf-validator) [--jobs N] [--timeout S] [--only SUBSTR]
                             [--json FILE] [--asan]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

# Valid assets moire may refuse, each with its reason: only a required extension moire does not
# implement qualifies (glTF 2.0 3.12: a client MUST NOT load an asset whose extensionsRequired
# it does not support). Empty: every valid asset of the corpus renders.
EXCEPTIONS = {}

SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "UndefinedBehavior")


def in_ci():
    return os.environ.get("CI", "") not in ("", "0", "false")


def assets(corpus):
    """(asset path, report) for every asset with a report, sorted by path."""
    out = []
    for root, _, files in os.walk(corpus):
        for f in files:
            if not f.endswith(".report.json"):
                continue
            asset = os.path.join(root, f[: -len(".report.json")])
            if os.path.isfile(asset):
                with open(os.path.join(root, f)) as r:
                    out.append((asset, json.load(r)))
    return sorted(out, key=lambda a: a[0])


def error_codes(report):
    return sorted({m["code"] for m in report["issues"]["messages"] if m["severity"] == 0})


def run_asset(moire, asset, report, corpus, timeout, asan=False):
    """Returns a dict: rel, outcome (rendered / warning / refused / failed), problems, stderr."""
    rel = os.path.relpath(asset, corpus)
    valid = report["issues"]["numErrors"] == 0
    res = {"rel": rel, "valid": valid, "codes": error_codes(report), "problems": []}
    with tempfile.TemporaryDirectory(prefix="moire-gltfv-") as work:
        out = os.path.join(work, "out.png")
        cmd = [moire, "render", asset, "-o", out, "--backend", "cpu", "--size", "32x32",
               "--threads", "1"]
        env = dict(os.environ)
        env.pop("MOIRE_VALIDATION", None)
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, errors="replace",
                               timeout=timeout, env=env, cwd=work)
        except subprocess.TimeoutExpired:
            res["outcome"] = "failed"
            res["problems"].append("no result within %d s (a hang?)" % timeout)
            return res
        lines = [l for l in p.stderr.splitlines() if l.strip()]
        if asan:
            # StderrCapture (src/io/image_io.cpp) is off in sanitized builds so that a report
            # from inside a decoder is not lost: libpng's own lines then reach stderr.
            lines = [l for l in lines if l.startswith("moire: ")]
        res["stderr"] = lines
        left = sorted(os.listdir(work))
        if p.returncode < 0:
            res["problems"].append("killed by signal %d" % -p.returncode)
        elif any(m in p.stderr for m in SANITIZER_MARKS) or "internal error" in p.stderr:
            res["problems"].append("sanitizer report or internal error")
        if p.returncode == 2:
            res["outcome"] = "refused"
            if len(lines) != 1 or not lines[0].startswith("moire: error: " + asset + ": "):
                res["problems"].append("refused with %d stderr lines (want one "
                                       "'moire: error: ASSET: ...' line)" % len(lines))
            if left:
                res["problems"].append("refused but left files: %s" % ", ".join(left))
        elif p.returncode == 0:
            res["outcome"] = "warning" if lines else "rendered"
            foreign = [l for l in lines
                       if not l.startswith(("moire: warning: ", "moire: note: "))]
            if foreign:
                res["problems"].append("stderr lines that are not moire's: %r" % foreign[:3])
            if len(set(lines)) != len(lines):
                res["problems"].append("the same message more than once")
            if left != ["out.png"]:
                res["problems"].append("rendered, but the folder holds %s" % left)
        else:
            res["outcome"] = "failed"
            res["problems"].append("exit status %d (want 0 or 2)" % p.returncode)
        if valid and res["outcome"] != "rendered" and res["outcome"] != "warning":
            if rel not in EXCEPTIONS:
                res["problems"].append("valid asset (numErrors 0) not rendered: %s"
                                       % (lines[0] if lines else "no message"))
        elif valid and rel in EXCEPTIONS:
            res["problems"].append("listed in EXCEPTIONS (%s) but renders" % EXCEPTIONS[rel])
    return res


def run_all(moire, corpus, jobs, timeout, only=None, asan=False):
    todo = [(a, r) for a, r in assets(corpus) if not only or only in a]
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futs = [pool.submit(run_asset, moire, a, r, corpus, timeout, asan) for a, r in todo]
        return [f.result() for f in futs]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("moire")
    ap.add_argument("corpus")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--timeout", type=int, default=120)
    ap.add_argument("--only")
    ap.add_argument("--json")
    ap.add_argument("--asan", action="store_true",
                    help="the binary is sanitized: decoders' own stderr lines are not counted")
    # CMake passes the release build's empty $<$<BOOL:${MOIRE_SANITIZE}>:--asan> as "".
    args = ap.parse_args([a for a in sys.argv[1:] if a])
    env_assets = os.environ.get("MOIRE_ASSETS", "")
    if env_assets and os.path.isdir(env_assets):
        args.corpus = os.path.join(env_assets, "gltf-validator")
    if not os.path.isdir(args.corpus):
        print("glTF-Validator corpus not found: %s (add ../shared or set MOIRE_ASSETS)"
              % args.corpus)
        return 1 if in_ci() else 77
    results = run_all(os.path.abspath(args.moire), os.path.abspath(args.corpus), args.jobs,
                      args.timeout, args.only, args.asan)
    if not results:
        print("no assets with reports under %s" % args.corpus)
        return 1
    failed = [r for r in results if r["problems"]]
    for r in failed:
        print("FAIL %s: %s" % (r["rel"], "; ".join(r["problems"])))
        for l in r.get("stderr", [])[:4]:
            print("    | " + l)
    valid = [r for r in results if r["valid"]]
    count = lambda rs, o: sum(1 for r in rs if r["outcome"] == o)
    print("%d assets: %d rendered, %d rendered with a warning or note, %d refused, %d failed"
          % (len(results), count(results, "rendered"), count(results, "warning"),
             count(results, "refused"), count(results, "failed")))
    print("valid (numErrors 0): %d of %d render" % (
        count(valid, "rendered") + count(valid, "warning"), len(valid)))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
