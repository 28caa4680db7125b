#!/usr/bin/env python3
"""Runs every code block of one Markdown page as the page's convention says (the convention:
docs/testing.md#doc-blocks):

- ```sh       runs with bash -e -o pipefail in a scratch copy of the repository (every top-level entry
              a symlink to the source tree, build/ a symlink to the build tree), so that a command
              that writes results/ does not write into the source tree;
- ```python   runs as its own script with build/python/python (the launcher that sets PYTHONPATH; in a
              build that has none yet, the scratch copy gets a two-line one that does the same);
- ```text     right after a sh or python block: that block's expected output (below);
- ```cpp, ```cmake, ```yaml with <!-- doc-test: in=PATH -->: every non-blank line of the block is a
              line of PATH, in order (PATH is a test source the suite compiles and runs, or a file
              the suite reads), so that the page cannot show code the tests do not run;
- ```yaml with <!-- doc-test: file=PATH -->: written to PATH in the scratch copy (a file the next
              commands use);
- any block with <!-- doc-test: skip reason="..." -->: not run; the reason is required.

A block of any other kind, or one without the comment its kind needs, fails the page.

Expected output: each line of the text block must match one line of the output, in order (the
output may have more lines). "…" in an expected line matches any text. Every other number must
equal the printed one within the tolerance: relative 1e-9 unless the text block's comment says
<!-- doc-test: tolerance=0.05 --> (relative), and always within one unit of the expected number's
last digit.

Usage: run_doc_blocks.py PAGE.md --source-dir DIR --build-dir DIR --python PYTHON
Exit status 0 when every block ran as documented, 1 otherwise (each failure named by page and line).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

FENCE = re.compile(r"^```(\S*)\s*$")
DIRECTIVE = re.compile(r"^<!--\s*doc-test:(.*?)-->\s*$")
ATTRIBUTE = re.compile(r'(\w+)(?:=("([^"]*)"|\S+))?')
NUMBER = re.compile(r"[-+−]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")


class Block:
    def __init__(self, lang, line, text, attrs):
        self.lang, self.line, self.text, self.attrs = lang, line, text, attrs


def parse_attributes(text):
    attrs = {}
    for m in ATTRIBUTE.finditer(text):
        attrs[m.group(1)] = m.group(3) if m.group(3) is not None else (m.group(2) or "")
    return attrs


def read_blocks(page):
    blocks, lines = [], page.read_text(encoding="utf-8").splitlines()
    i, pending = 0, None
    while i < len(lines):
        d = DIRECTIVE.match(lines[i])
        if d:
            pending = parse_attributes(d.group(1))
            i += 1
            continue
        f = FENCE.match(lines[i])
        if f and f.group(1) != "":
            start, body = i + 1, []
            i += 1
            while i < len(lines) and lines[i].strip() != "```":
                body.append(lines[i])
                i += 1
            blocks.append(Block(f.group(1), start, "\n".join(body) + "\n", pending or {}))
            pending = None
        elif f:
            raise SystemExit(f"{page}:{i + 1}: a code block without a language (write ```sh, ```text, ...)")
        elif lines[i].strip():
            pending = None  # a directive applies to the block right after it
        i += 1
    return blocks


def to_number(token):
    return float(token.replace("−", "-"))


def line_matches(expected, actual, tolerance):
    """Whether one printed line matches one expected line ("…" any text, numbers within tolerance)."""
    pattern, numbers, pos = "", [], 0
    for m in re.finditer(r"…|\.\.\.|" + NUMBER.pattern, expected):
        pattern += re.escape(expected[pos:m.start()])
        if m.group(0) in ("…", "..."):
            pattern += ".*?"
        else:
            pattern += "(" + NUMBER.pattern + ")"
            numbers.append(m.group(0))
        pos = m.end()
    pattern += re.escape(expected[pos:])
    m = re.fullmatch(r"\s*" + pattern.strip() + r"\s*", actual)
    if not m:
        return False
    for want, got in zip(numbers, m.groups()):
        w, g = to_number(want), to_number(got)
        digits = want.split("e")[0].split("E")[0]
        last_digit = 10.0**-(len(digits.split(".")[1])) if "." in digits else 1.0
        if abs(w - g) > max(tolerance * abs(w), last_digit * 1.0000001):
            return False
    return True


def compare_output(expected, output, tolerance):
    """None when every expected line matches an output line in order, else the first that does not."""
    out_lines = output.splitlines()
    j = 0
    for want in expected.splitlines():
        if not want.strip():
            continue
        while j < len(out_lines) and not line_matches(want, out_lines[j], tolerance):
            j += 1
        if j == len(out_lines):
            return want
        j += 1
    return None


def scratch_copy(source, build, python):
    root = Path(tempfile.mkdtemp(prefix="quatasc-doc-"))
    for entry in source.iterdir():
        if entry.name not in ("build", ".git"):
            (root / entry.name).symlink_to(entry)
    launcher = build / "python" / "python"
    if launcher.exists() or not (build / "python").is_dir():
        (root / "build").symlink_to(build)
        return root
    # A build without the launcher build/python/python (the build writes it with configure_file):
    # the same in the scratch copy, the build's interpreter with PYTHONPATH set.
    (root / "build").mkdir()
    for entry in build.iterdir():
        if entry.name != "python":
            (root / "build" / entry.name).symlink_to(entry)
    (root / "build" / "python").mkdir()
    for entry in (build / "python").iterdir():
        (root / "build" / "python" / entry.name).symlink_to(entry)
    shim = root / "build" / "python" / "python"
    shim.write_text(f'#!/bin/sh\nPYTHONPATH="{build / "python"}${{PYTHONPATH:+:$PYTHONPATH}}" exec {python} "$@"\n')
    shim.chmod(0o755)
    return root


def python_command(root):
    return [str(root / "build" / "python" / "python")], dict(os.environ)


def run_block(block, root, python, timeout):
    if block.lang == "sh":
        cmd, env = ["bash", "-e", "-o", "pipefail", "-c", block.text], dict(os.environ)
    else:
        interpreter, env = python_command(root)
        cmd = interpreter + ["-c", block.text]
    env.pop("QUATASC_DATA_DIR", None)
    return subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, timeout=timeout)


def contains_in_order(block_text, path):
    """None when every non-blank line of the block is a line of path, in order; else the first missing."""
    have = [line.strip() for line in path.read_text(encoding="utf-8").splitlines()]
    j = 0
    for want in block_text.splitlines():
        if not want.strip():
            continue
        while j < len(have) and have[j] != want.strip():
            j += 1
        if j == len(have):
            return want
        j += 1
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("--source-dir", required=True)
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--python", default=sys.executable)
    ap.add_argument("--timeout", type=float, default=240)
    args = ap.parse_args()
    page, source, build = Path(args.page), Path(args.source_dir).resolve(), Path(args.build_dir).resolve()
    name = page.name
    blocks = read_blocks(page)
    root = scratch_copy(source, build, args.python)
    failures, ran, skipped, checked = [], 0, 0, 0
    last_output = None  # (block, completed process) of the last run block, for the text block after it
    for block in blocks:
        where = f"{name}:{block.line}"
        if "skip" in block.attrs:
            if not block.attrs.get("reason"):
                failures.append(f'{where}: skip needs a reason="..."')
            skipped += 1
            last_output = None
            continue
        if block.lang in ("sh", "python"):
            try:
                r = run_block(block, root, args.python, args.timeout)
            except subprocess.TimeoutExpired:
                failures.append(f"{where}: timed out after {args.timeout} s")
                last_output = None
                continue
            ran += 1
            want_rc = int(block.attrs.get("exit", "0"))
            if r.returncode != want_rc:
                failures.append(f"{where}: exit status {r.returncode} (expected {want_rc})\n"
                                f"--- stdout\n{r.stdout[-3000:]}\n--- stderr\n{r.stderr[-3000:]}")
            last_output = r
        elif block.lang == "text":
            if last_output is None:
                failures.append(f"{where}: a text block must follow a run block (its expected output) "
                                "or say <!-- doc-test: skip reason=\"...\" -->")
                continue
            tolerance = float(block.attrs.get("tolerance", "1e-9"))
            missing = compare_output(block.text, last_output.stdout + last_output.stderr, tolerance)
            if missing is not None:
                failures.append(f"{where}: expected line not printed (in order, tolerance {tolerance}):\n  "
                                f"{missing}\n--- the output\n{(last_output.stdout + last_output.stderr)[-4000:]}")
            checked += 1
            last_output = None
        elif "in" in block.attrs:
            path = source / block.attrs["in"]
            if not path.is_file():
                failures.append(f"{where}: in={block.attrs['in']}: no such file")
            else:
                missing = contains_in_order(block.text, path)
                if missing is not None:
                    failures.append(f"{where}: this line is not in {block.attrs['in']} (in order): {missing.strip()}")
            checked += 1
            last_output = None
        elif "file" in block.attrs:
            target = root / block.attrs["file"]
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(block.text, encoding="utf-8")
            checked += 1
            last_output = None
        else:
            failures.append(f"{where}: a ```{block.lang} block needs <!-- doc-test: in=PATH --> (or file=, or "
                            "skip reason=...)")
    print(f"{name}: {len(blocks)} blocks: {ran} run, {checked} compared or checked, {skipped} not run "
          f"(scratch {root})")
    for f in failures:
        print("FAIL " + f)
    if not failures:
        shutil.rmtree(root, ignore_errors=True)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
