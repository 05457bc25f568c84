#!/usr/bin/env python3
"""OpenImageIO 2.4 reads past the end of a malformed embedded ICC profile (docs/TESTING.md). moire
drops PNG iCCP chunks and JPEG APP2 ICC segments before OIIO sees any image, from memory or from a
file. This runs the commands that read images by path (`moire compare`, `moire envmap convert`)
on the inputs that trigger the over-read (tests/data/fuzz/oiio_icc_overflow.png and .jpg, and
oiio_icc_after_sos.jpg, a profile between a progressive JPEG's scans) under valgrind's memcheck, which reports the invalid read in a release build (it does for the
moire of before the fix and for `oiiotool --info` on either file), and requires no memcheck error
and no signal. Two runs (valgrind makes a run ~10-15 s on 2 cores): `compare PNG JPG` reads both
by path (and then reports their different sizes, exit 2), and `compare` of the progressive JPEG
with itself (exit 0); `moire envmap convert` and
`moire post` read through the same function (io readImageLinear). `--envmap` adds a run of
`envmap convert JPG`. Valgrind missing: exit 77 (skip) locally, 1 under CI. `--asan`: the binary
is built with AddressSanitizer, which cannot run under valgrind, so the commands run directly and
any signal or ASan report fails. That is the weaker check: the system's OpenImageIO is not
instrumented, so ASan does not see its reads; the valgrind run of the release build (the CI
preset) is the one that catches the over-read.

usage: run_no_overread.py MOIRE FUZZ_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile


def main():
    moire, fuzz = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    asan = "--asan" in sys.argv[3:]
    if not asan and not shutil.which("valgrind"):
        print("valgrind is not installed (tools/dev setup installs it)")
        return 1 if os.environ.get("CI", "") not in ("", "0", "false") else 77
    work = tempfile.mkdtemp(prefix="moire-overread-")
    failed = 0
    try:
        png = os.path.join(fuzz, "oiio_icc_overflow.png")
        jpg = os.path.join(fuzz, "oiio_icc_overflow.jpg")
        runs = [(["compare", png, jpg], (2,))]  # 1x1 vs 8x8: both read, then refused
        # A progressive JPEG with the profile between its scans (the fuzzer's later finding); it
        # decodes, so comparing it with itself passes. Before the fix: a segfault in release.
        sos = os.path.join(fuzz, "oiio_icc_after_sos.jpg")
        runs.append((["compare", sos, sos], (0,)))
        if "--envmap" in sys.argv[3:]:
            runs.append((["envmap", "convert", jpg, "--to", "latlong", "--size", "8", "--backend",
                          "cpu", "-o", os.path.join(work, "out.exr")], (0,)))
        for args, codes in runs:
            cmd = ([moire] if asan else ["valgrind", "--error-exitcode=99", "-q", moire]) + args
            p = subprocess.run(cmd, cwd=work, capture_output=True, timeout=300,
                               stdin=subprocess.DEVNULL)
            err = p.stderr.decode(errors="replace")
            # Any memcheck report fails (exit 99), the over-read shows as "Invalid read".
            bad = p.returncode not in codes or "Invalid read" in err or "AddressSanitizer" in err
            print("%s moire %s: exit %d%s" % ("FAIL" if bad else "ok", " ".join(args[:2]),
                                             p.returncode, "" if not bad else "\n" + err[-3000:]))
            failed += bad
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
