#!/usr/bin/env python3
"""Checks that the docs match the tree (stdlib only; run by ctest as Docs.TechniqueIndexMatchesTheTree).

1. The technique index (docs/techniques/README.md, the table between the technique-index markers):
   every backticked path in it exists; every shader under shaders/ is named in some row's GLSL
   column, every tests/parity/*_test.cpp in some row's parity column, and every page of
   docs/techniques/ in some row's doc-page column.
2. Every relative link in README.md and docs/**/*.md resolves to a file, and a #anchor to a heading
   of that file (GitHub's heading slugs).

  tools/check_docs.py [--root DIR]     exit 1 and one line per problem when the docs are stale
  tools/check_docs.py --self-test      shows the checks fail on stale input (exit 0 when they do)
"""
import argparse
import pathlib
import re
import sys
import tempfile

INDEX = "docs/techniques/README.md"
BEGIN, END = "<!-- technique-index: begin -->", "<!-- technique-index: end -->"
COLUMNS = ["technique", "GLSL file(s)", "C++ twin", "parity test file(s)", "doc page"]
SHADER_SUFFIXES = {".vert", ".frag", ".comp", ".glsl", ".h"}
PATH_RE = re.compile(r"`([A-Za-z0-9_./-]+/[A-Za-z0-9_.-]+\.[A-Za-z0-9]+)`")
FENCE_RE = re.compile(r"```.*?```", re.S)
LINK_RE = re.compile(r"\]\(([^)\s]+)\)")


def parse_index(text):
    """The index rows as lists of five cells; raises ValueError on a malformed table."""
    if BEGIN not in text or END not in text:
        raise ValueError("%s lacks the markers %r ... %r" % (INDEX, BEGIN, END))
    body = text.split(BEGIN, 1)[1].split(END, 1)[0].strip().splitlines()
    header = [c.strip() for c in body[0].strip().strip("|").split("|")]
    if header != COLUMNS:
        raise ValueError("%s: header %r, expected %r" % (INDEX, header, COLUMNS))
    rows = []
    for line in body[2:]:
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != len(COLUMNS):
            raise ValueError("%s: row %r has %d cells, expected %d" % (INDEX, line, len(cells), 5))
        rows.append(cells)
    return rows


def index_problems(root, text):
    try:
        rows = parse_index(text)
    except ValueError as e:
        return [str(e)]
    problems = []
    named = [set() for _ in COLUMNS]
    for cells in rows:
        for i, cell in enumerate(cells[1:4], start=1):
            paths = PATH_RE.findall(cell)
            if not paths and not cell.startswith("—"):
                problems.append("%s: %r: column %r names no file and is not '—'" %
                                (INDEX, cells[0], COLUMNS[i]))
            for p in paths:
                named[i].add(p)
                if not (root / p).is_file():
                    problems.append("%s: %r names %s, which does not exist" % (INDEX, cells[0], p))
        pages = re.findall(r"\]\(([^)#]+\.md)\)", cells[4])
        if not pages:
            problems.append("%s: %r has no doc page link" % (INDEX, cells[0]))
        named[4].update(pages)
    shaders = sorted(str(p.relative_to(root)) for p in (root / "shaders").rglob("*")
                     if p.suffix in SHADER_SUFFIXES)
    for s in shaders:
        if s not in named[1]:
            problems.append("%s: shader %s is in no row's GLSL column" % (INDEX, s))
    for t in sorted((root / "tests/parity").glob("*_test.cpp")):
        rel = str(t.relative_to(root))
        if rel not in named[3]:
            problems.append("%s: %s is in no row's parity column" % (INDEX, rel))
    for page in sorted((root / "docs/techniques").glob("*.md")):
        if page.name != "README.md" and page.name not in named[4]:
            problems.append("%s: page %s has no row" % (INDEX, page.name))
    return problems


def slug(heading):
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def link_problems(root, files):
    problems = []
    for f in files:
        text = FENCE_RE.sub("", f.read_text(encoding="utf-8"))
        for link in LINK_RE.findall(text):
            if re.match(r"[a-z]+:", link):
                continue  # http:, https:, mailto:
            path, _, anchor = link.partition("#")
            target = (f.parent / path) if path else f
            where = f.relative_to(root)
            if not target.exists():
                problems.append("%s: link %s: no such file" % (where, link))
            elif anchor and target.suffix == ".md":
                target_text = FENCE_RE.sub("", target.read_text(encoding="utf-8"))
                heads = {slug(h) for h in re.findall(r"^#+ (.*)$", target_text, re.M)}
                if anchor not in heads:
                    problems.append("%s: link %s: no such heading" % (where, link))
    return problems


def doc_files(root):
    return [root / "README.md"] + sorted((root / "docs").rglob("*.md"))


def check(root):
    text = (root / INDEX).read_text(encoding="utf-8")
    return index_problems(root, text) + link_problems(root, doc_files(root))


def self_test(root):
    """Each stale variant of the real index must be caught, and the real one must pass."""
    text = (root / INDEX).read_text(encoding="utf-8")
    rows = [l for l in text.split(BEGIN, 1)[1].split(END, 1)[0].splitlines()
            if l.startswith("| ") and "`" in l]
    smaa = next(l for l in rows if "smaa_edges.comp" in l)
    variants = {
        "a row dropped (its shaders and tests unlisted)": text.replace(smaa + "\n", ""),
        "a file that does not exist": text.replace("`src/ref/smaa.cpp`", "`src/ref/smaa_gone.cpp`"),
        "a parity test unlisted": text.replace("`tests/parity/csaa_test.cpp`", "`tests/core/core_test.cpp`"),
        "a shader unlisted": text.replace("`shaders/include/mip.h`", "`src/ref/mip.cpp`"),
        "a page without a row": text.replace("[light-maps](light-maps.md)", "light maps"),
        "a malformed row": text.replace(smaa, smaa + " extra |"),
    }
    failed = False
    for name, variant in variants.items():
        if variant == text:
            print("self-test: variant %r did not change the index" % name)
            failed = True
        elif not index_problems(root, variant):
            print("self-test: %s was not caught" % name)
            failed = True
    if index_problems(root, text):
        print("self-test: the real index does not pass")
        failed = True
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        (tmp / "a.md").write_text("# A heading\n")
        page = tmp / "b.md"
        page.write_text("[ok](a.md#a-heading) [x](nowhere.md) [y](a.md#no-such-heading)\n")
        if len(link_problems(tmp, [page])) != 2:
            print("self-test: a missing file or a missing heading was not caught")
            failed = True
    print("self-test: %s" % ("FAILED" if failed else "every stale variant caught"))
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=str(pathlib.Path(__file__).resolve().parent.parent))
    ap.add_argument("--self-test", action="store_true")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    if args.self_test:
        return self_test(root)
    problems = check(root)
    for p in problems:
        print(p)
    print("docs: %d problem(s)" % len(problems))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
