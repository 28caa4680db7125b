"""examples/python run as documented (compare_weightings on a small grid: two runs)."""
import os
import re
import subprocess
import sys

from conftest import SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"


def run_example(name, *args):
    return subprocess.run([sys.executable, str(EXAMPLES / name), *args], capture_output=True, text=True,
                          env=dict(os.environ), timeout=300)


def test_control_loop_reaches_its_target():
    r = run_example("control_loop.py")
    assert r.returncode == 0, r.stdout + r.stderr
    error_mm = float(re.search(r"final error ([0-9.]+) mm", r.stdout).group(1))
    assert error_mm < 0.1
    assert "fallback" not in r.stdout


def test_control_loop_reports_failure_when_too_short():
    r = run_example("control_loop.py", "0.2")  # 0.2 s: still millimetres away
    assert r.returncode == 1, r.stdout + r.stderr


def test_compare_weightings():
    r = run_example("compare_weightings.py", "1", "identity,paper")
    assert r.returncode == 0, r.stdout + r.stderr
    rows = {line.split()[0]: line.split() for line in r.stdout.splitlines()[1:3]}
    assert set(rows) == {"identity", "paper"}
    for row in rows.values():
        assert re.fullmatch(r"[01]/1", row[1]) and float(row[2]) > 0  # inserted k/1, wrist motion
    assert "paper - identity: motion_wrist_rad" in r.stdout
