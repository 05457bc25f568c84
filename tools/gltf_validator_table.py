#!/usr/bin/env python3
"""Writes docs/TESTING.md's table of moire's outcomes on the Khronos glTF-Validator corpus.

Runs every asset of ../shared/assets/gltf-validator through `moire render` with
tests/reliability/run_gltf_validator.py (the ctest Corpus.GltfValidator), then counts, per
validator error code (the reports' messages with severity 0), how many assets carrying that code
moire rendered silently, rendered with a warning or note, or refused. An asset with several
codes counts once under each. The first row is the assets the validator accepts (numErrors 0).
The table replaces the lines between the two markers in docs/TESTING.md; --print only prints it.

usage: tools/gltf_validator_table.py [--moire build/release/moire]
                                     [--corpus ../shared/assets/gltf-validator] [--print]
                                     [--from-json FILE]
--from-json: the outcomes a run of `run_gltf_validator.py ... --json FILE` wrote, instead of
running the corpus again.
"""
import json
import argparse
import collections
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, os.path.join(ROOT, "tests", "reliability"))
import run_gltf_validator  # noqa: E402

BEGIN = "<!-- gltf-validator-table: begin (tools/gltf_validator_table.py writes this) -->"
END = "<!-- gltf-validator-table: end -->"


def table(results):
    rows = collections.OrderedDict()
    rows["(valid: numErrors 0)"] = collections.Counter()
    per_code = collections.defaultdict(collections.Counter)
    for r in results:
        if r["valid"]:
            rows["(valid: numErrors 0)"][r["outcome"]] += 1
        for c in r["codes"]:
            per_code[c][r["outcome"]] += 1
    for c in sorted(per_code, key=lambda c: (-sum(per_code[c].values()), c)):
        rows[c] = per_code[c]
    total = collections.Counter(r["outcome"] for r in results)
    lines = ["| validator error code | assets | rendered, no message | rendered with warning/note "
             "| refused |",
             "|---|---|---|---|---|"]
    for name, n in rows.items():
        extra = " (failed: %d)" % n["failed"] if n["failed"] else ""
        lines.append("| %s | %d | %d | %d | %d%s |" % (
            name if name.startswith("(") else "`%s`" % name, sum(n.values()), n["rendered"],
            n["warning"], n["refused"], extra))
    lines.append("| **all %d assets** | %d | %d | %d | %d |" % (
        len(results), len(results), total["rendered"], total["warning"], total["refused"]))
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--moire", default=os.path.join(ROOT, "build", "release", "moire"))
    ap.add_argument("--corpus", default=os.path.join(os.path.dirname(ROOT), "shared", "assets",
                                                     "gltf-validator"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--print", action="store_true")
    ap.add_argument("--from-json")
    args = ap.parse_args()
    if args.from_json:
        with open(args.from_json) as f:
            results = json.load(f)
    else:
        results = run_gltf_validator.run_all(os.path.abspath(args.moire),
                                             os.path.abspath(args.corpus), args.jobs, 120)
    text = table(results)
    if args.print:
        print(text)
        return 0
    doc = os.path.join(ROOT, "docs", "TESTING.md")
    with open(doc) as f:
        old = f.read()
    if BEGIN not in old or END not in old:
        print("docs/TESTING.md lacks the markers %r ... %r" % (BEGIN, END), file=sys.stderr)
        return 1
    head, rest = old.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    with open(doc, "w") as f:
        f.write(head + BEGIN + "\n" + text + "\n" + END + tail)
    print("docs/TESTING.md: table of %d assets written" % len(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
