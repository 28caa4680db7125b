#!/usr/bin/env python3
"""Every section a comment or a page cites exists (docs/testing.md#cross-references).

The one citation form, in code comments, CMake files, data files and pages alike:

    docs/<page>.md              a page
    docs/<page>.md#<anchor>     a section: a heading of that page written `## Title {#anchor}`

Inside docs/*.md a link is `[text](<page>.md)` or `[text](#anchor)` (Doxygen resolves an anchor
across the site; anchors are unique across pages). Obsolete forms fail: a DESIGN section number (there is no
DESIGN document: the design is docs/architecture.md) and a README section named in quotes that is
not a README heading.

Usage: check_cross_references.py --root DIR [--generated-dir DIR]
       check_cross_references.py --root FIXTURE --expect-broken "FILE:LINE: REFERENCE" ...
Exit 0 when every reference resolves (or, with --expect-broken, when exactly those are broken).
"""
import argparse
import re
import sys
from pathlib import Path

SCANNED_DIRS = ("include", "src", "tests", "benchmarks", "solvers", "cmake", "data", "examples", ".ci", "docs")
SCANNED_SUFFIXES = {".hpp", ".cpp", ".h", ".cc", ".py", ".in", ".cmake", ".txt", ".md", ".yaml", ".yml", ".sh", ""}
SKIPPED_PARTS = {"fixtures", "corpus", "node_modules"}
HEADING_ANCHOR = re.compile(r"^#{1,6}\s.*\{#([A-Za-z0-9_-]+)\}\s*$")
PAGE_CITATION = re.compile(r"docs/([A-Za-z0-9_]+)\.md(?:#([A-Za-z0-9_-]+))?")
MD_LINK = re.compile(r"\]\(([^)\s]+)\)")
DESIGN_CITATION = re.compile(r"DESIGN(?:'s)?\s*§")
README_SECTION = re.compile(r"README(?:\.md)?(?:'s|,|:)?\s*(?:section\s*)?\"([A-Z][^\"]*)\"")
INLINE_CODE = re.compile(r"`+[^`]*`+")


def anchors_of(page):
    anchors = set()
    for line in page.read_text(encoding="utf-8").splitlines():
        m = HEADING_ANCHOR.match(line)
        if m:
            anchors.add(m.group(1))
    first = page.read_text(encoding="utf-8").split("\n", 1)[0]
    m = re.search(r"\{#([A-Za-z0-9_-]+)\}", first)
    if m:
        anchors.add(m.group(1))
    return anchors


def scanned_files(root):
    files = [root / "README.md", root / "CMakeLists.txt", root / "CHANGELOG.md"]
    for d in SCANNED_DIRS:
        base = root / d
        if not base.is_dir():
            continue
        for f in sorted(base.rglob("*")):
            rel = f.relative_to(root)
            if rel.as_posix().startswith("tests/docs/"):
                continue  # this checker, its fixtures and the page runner quote the forms they look for
            if f.is_file() and f.suffix in SCANNED_SUFFIXES and not SKIPPED_PARTS & set(rel.parts):
                files.append(f)
    return [f for f in files if f.is_file()]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--generated-dir", action="append", default=[])
    ap.add_argument("--expect-broken", action="append", default=[])
    args = ap.parse_args()
    root = Path(args.root).resolve()

    pages = {}  # page name -> its anchors
    all_anchors = {}
    duplicate = []
    page_files = sorted((root / "docs").glob("*.md")) + [p for d in args.generated_dir for p in Path(d).glob("*.md")]
    for page in page_files:
        anchors = anchors_of(page)
        pages[page.stem] = anchors
        for a in anchors:
            if a in all_anchors:
                duplicate.append(f"{page.name}: #{a} — anchor also in {all_anchors[a]}")
            all_anchors[a] = page.name
    readme = root / "README.md"
    readme_headings = set()
    if readme.is_file():
        for line in readme.read_text(encoding="utf-8").splitlines():
            if line.startswith("#"):
                readme_headings.add(re.sub(r"\s*\{#.*\}\s*$", "", line.lstrip("#").strip()))

    broken, count = list(duplicate), 0
    for f in scanned_files(root):
        rel = f.relative_to(root).as_posix()
        historical = rel == "CHANGELOG.md" or rel.startswith("data/reference/")
        is_page = f.suffix == ".md" and (rel.startswith("docs/") or rel == "README.md")
        try:
            text = f.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            for m in PAGE_CITATION.finditer(line):
                count += 1
                page, anchor = m.group(1), m.group(2)
                if page not in pages:
                    broken.append(f"{rel}:{n}: {m.group(0)} — no page docs/{page}.md")
                elif anchor and anchor not in pages[page]:
                    broken.append(f"{rel}:{n}: {m.group(0)} — no heading {{#{anchor}}} in docs/{page}.md")
            if historical:
                continue  # the measurement log and the study folders quote the README of their day verbatim
            for m in DESIGN_CITATION.finditer(line):
                broken.append(f"{rel}:{n}: {m.group(0)} — no DESIGN document: cite docs/architecture.md#...")
            for m in README_SECTION.finditer(line):
                count += 1
                if m.group(1) not in readme_headings:
                    broken.append(f'{rel}:{n}: README "{m.group(1)}" — not a README heading; cite docs/<page>.md#...')
            if is_page and rel.startswith("docs/"):
                for m in MD_LINK.finditer(INLINE_CODE.sub("", line)):
                    target = m.group(1)
                    if re.match(r"^[a-z]+:", target) or target.startswith("@ref"):
                        continue
                    count += 1
                    path, _, anchor = target.partition("#")
                    if not path:
                        if anchor not in all_anchors:
                            broken.append(f"{rel}:{n}: (#{anchor}) — no heading with that anchor in docs/")
                        continue
                    resolved = (f.parent / path).resolve()
                    if not resolved.exists():
                        broken.append(f"{rel}:{n}: ({target}) — no such file")
                    elif anchor and resolved.suffix == ".md" and anchor not in anchors_of(resolved):
                        broken.append(f"{rel}:{n}: ({target}) — no heading {{#{anchor}}} there")

    if args.expect_broken:
        got = sorted(b.split(" — ")[0] for b in broken)
        want = sorted(args.expect_broken)
        print("broken references found:\n  " + "\n  ".join(broken))
        if got != want:
            print(f"FAIL: expected exactly {want}, found {got}")
            return 1
        print(f"the checker finds the {len(want)} planted broken reference(s)")
        return 0
    print(f"{count} references checked in {len(scanned_files(root))} files, {len(pages)} pages")
    for b in broken:
        print("BROKEN " + b)
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
