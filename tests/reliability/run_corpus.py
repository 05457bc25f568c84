#!/usr/bin/env python3
"""Runs every case of tests/data/bad/manifest.json through the `moire` binary (docs/TESTING.md).

For each case: copy its folder into a scratch folder, make the symbolic links and the shader copy
the manifest asks for, run `moire ARGS` there (no shell: arguments are passed as they are, so a
name like "$(touch PWNED)" stays a name) and require
  - exit status 2, not a signal (a crash, or an ASan/UBSan abort under the asan preset);
  - exactly one line starting with "moire: error:", containing every `expect` string (the file
    and the field or offset), and no "internal error" or sanitizer report anywhere in stderr;
  - no file in the scratch folder that was not there before (no output image, no temporary),
    apart from the shader cache folder the shader cases point XDG_CACHE_HOME at.
Prints one line per failing case and a summary; exits 1 when any case fails.

With --envmap-convert, the image cases (given to `moire compare` in the manifest) are given to
`moire envmap convert` instead, with the same requirements: the environment-map reader opens
files by path too, and must go through the same hardened decoder.

usage: run_corpus.py MOIRE_BINARY CORPUS_DIR SHADER_DIR [--only NAME ...] [--keep DIR]
                     [--envmap-convert]
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile

SANITIZER_MARKS = ("AddressSanitizer", "LeakSanitizer", "runtime error:", "UndefinedBehavior")


def prepare(case, corpus, shaders, work):
    """Returns the 1-based line of the last shader insertion (for "{line}" in expectations)."""
    line = 0
    src = os.path.join(corpus, case["name"])
    shutil.copytree(src, work, symlinks=True, dirs_exist_ok=True)
    for link, target in case.get("symlinks", {}).items():
        p = os.path.join(work, link)
        os.makedirs(os.path.dirname(p), exist_ok=True)
        os.symlink(target, p)
    edits = case.get("shader_edits", [])
    if edits:
        dst = os.path.join(work, "shaders")
        shutil.copytree(shaders, dst)
        for e in edits:
            p = os.path.join(dst, e["file"])
            if "write" in e:
                os.makedirs(os.path.dirname(p), exist_ok=True)
                with open(p, "w") as f:
                    f.write(e["write"])
                continue
            with open(p) as f:
                text = f.read()
            at = text.find(e["before"])
            if at < 0:
                raise RuntimeError("shader edit: %r not found in %s" % (e["before"], e["file"]))
            line = text.count("\n", 0, at) + 1
            with open(p, "w") as f:
                f.write(text[:at] + e["insert"] + text[at:])
    return line


def snapshot(work):
    out = set()
    for root, dirs, files in os.walk(work):
        rel = os.path.relpath(root, work)
        if rel == "cache" or rel.startswith("cache" + os.sep):
            continue
        for f in files:
            out.add(os.path.normpath(os.path.join(rel, f)))
    return out


def run_case(moire, case, corpus, shaders, scratch):
    work = os.path.join(scratch, case["name"])
    line = prepare(case, corpus, shaders, work)
    before = snapshot(work)
    env = dict(os.environ)
    env["MOIRE_VALIDATION"] = "1"
    for k, v in case.get("env", {}).items():
        # Relative folders in the manifest are relative to the case's scratch folder.
        env[k] = v if os.path.isabs(v) else os.path.join(work, v)
    p = subprocess.run([moire] + case["args"], cwd=work, env=env, stdin=subprocess.DEVNULL,
                       capture_output=True, timeout=120)
    err = p.stderr.decode(errors="replace")
    problems = []
    if p.returncode < 0:
        problems.append("killed by signal %d" % -p.returncode)
    elif p.returncode != 2:
        problems.append("exit status %d, expected 2" % p.returncode)
    lines = [l for l in err.splitlines() if l.startswith("moire: error:")]
    if len(lines) != 1:
        problems.append("%d 'moire: error:' lines, expected 1" % len(lines))
    first = lines[0] if lines else ""
    for want in case["expect"]:
        want = want.replace("{line}", str(line))
        if want not in first:
            problems.append("error line lacks %r" % want)
    for mark in SANITIZER_MARKS + ("internal error", "moire: vulkan"):
        if mark in err:
            problems.append("stderr contains %r" % mark)
    left = sorted(snapshot(work) - before)
    if left:
        problems.append("files left behind: %s" % ", ".join(left))
    return problems, err


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("moire")
    ap.add_argument("corpus")
    ap.add_argument("shaders")
    ap.add_argument("--only", nargs="*", default=None)
    ap.add_argument("--keep", help="scratch folder to keep (default: a temporary one)")
    ap.add_argument("--verbose", action="store_true", help="print every case's error line")
    ap.add_argument("--envmap-convert", action="store_true",
                    help="the image cases' files through `moire envmap convert` instead")
    a = ap.parse_args()
    with open(os.path.join(a.corpus, "manifest.json")) as f:
        cases = json.load(f)["cases"]
    if a.envmap_convert:
        # The bad file is the first argument of `compare BAD GOOD`; the output would be written
        # only after a successful read, so "no file left behind" checks the atomic write too.
        cases = [dict(c, args=["envmap", "convert", c["args"][1], "--to", "latlong", "--backend",
                               "cpu", "-o", "out.exr"])
                 for c in cases if c["category"] == "image" and c["args"][0] == "compare"]
    if a.only:
        cases = [c for c in cases if c["name"] in a.only]
    scratch = a.keep or tempfile.mkdtemp(prefix="moire-bad-")
    if a.keep and os.path.isdir(scratch):
        shutil.rmtree(scratch)
    os.makedirs(scratch, exist_ok=True)
    failed = 0
    try:
        for c in cases:
            problems, err = run_case(a.moire, c, a.corpus, a.shaders, scratch)
            if a.verbose:
                first = next((l for l in err.splitlines() if l.startswith("moire: error:")), "")
                print("%-40s %s" % (c["name"], first))
            if problems:
                failed += 1
                print("FAIL %s (%s): %s\n  stderr: %s" %
                      (c["name"], c["note"], "; ".join(problems), err.strip().replace("\n", "\n  ")))
    finally:
        if not a.keep:
            shutil.rmtree(scratch, ignore_errors=True)
    print("%d of %d malformed inputs handled as required" % (len(cases) - failed, len(cases)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
