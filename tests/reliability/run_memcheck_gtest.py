#!/usr/bin/env python3
"""Runs the image-decoding tests of the fuzz findings (docs/TESTING.md, "Fuzzing") under
valgrind's memcheck and requires no memcheck error. Those tests decode the inputs from memory,
the way glTF textures are decoded; a read outside the input buffer inside OpenImageIO (which is
not instrumented, so the release build's tests alone cannot see one) shows as "Invalid read" here.
Before the fix, IoImage.FuzzFindingsFromMemoryReadNoByteOutsideTheInput failed this with an
invalid read of OIIO's IOMemReader one byte before the buffer. `--asan`: the binary is built with
AddressSanitizer, which intercepts the memcpy itself and cannot run under valgrind: the tests run
directly. Valgrind missing: exit 77 (skip) locally, 1 under CI.

usage: run_memcheck_gtest.py GTEST_BINARY GTEST_FILTER [--asan]
"""
import os
import shutil
import subprocess
import sys


def main():
    binary, gfilter = sys.argv[1], sys.argv[2]
    asan = "--asan" in sys.argv[3:]
    if not asan and not shutil.which("valgrind"):
        print("valgrind is not installed (tools/dev setup installs it)")
        return 1 if os.environ.get("CI", "") not in ("", "0", "false") else 77
    cmd = ([] if asan else ["valgrind", "--error-exitcode=99", "-q"]) + [
        binary, "--gtest_filter=" + gfilter]
    p = subprocess.run(cmd, capture_output=True, timeout=500, stdin=subprocess.DEVNULL)
    out = p.stdout.decode(errors="replace") + p.stderr.decode(errors="replace")
    ran = "[  PASSED  ]" in out
    bad = p.returncode != 0 or not ran or "Invalid read" in out or "AddressSanitizer" in out
    print(out[-4000:] if bad else out[-600:])
    print("%s: exit %d" % ("FAIL" if bad else "ok", p.returncode))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
