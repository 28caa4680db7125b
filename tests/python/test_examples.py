"""examples/python and the README's Python example run as documented (compare_weightings on a
small grid: two runs), the examples by the command their usage gives: build/python/python,
the launcher of the interpreter the module is built for, without PYTHONPATH."""
import os
import re
import subprocess

from conftest import BUILD_DIR, SOURCE_DIR

EXAMPLES = SOURCE_DIR / "examples" / "python"
LAUNCHER = BUILD_DIR / "python" / "python"


def run_example(name, *args):
    usage = (EXAMPLES / name).read_text().split('"""', 2)[1]
    assert f"build/python/python examples/python/{name}" in usage  # the command the example documents
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # the launcher sets it
    return subprocess.run([str(LAUNCHER), str(EXAMPLES / name), *args], capture_output=True, text=True, env=env,
                          cwd=SOURCE_DIR, timeout=300)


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


def test_readme_python_example_runs_as_documented():
    readme = (SOURCE_DIR / "README.md").read_text()
    block = readme.split("## Python", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    scope = {}
    cwd = os.getcwd()
    os.chdir(SOURCE_DIR)  # the example's paths are relative to the repository root
    try:
        exec(compile(block, "README.md", "exec"), scope)
    finally:
        os.chdir(cwd)
    assert abs(scope["X_BT"][:3, 3] - [0.515, 0, 0.712]).max() < 1e-12
    assert scope["r"].status == "solved" and scope["r"].objective == 1.25 and scope["r"].iterations == 0
    assert list(scope["r"].x) == [0.5, 0.5] and list(scope["r"].y_eq) == [-1.5]
    assert abs(scope["Q"] - [0.951, 0.310, 0, 0]).max() < 1e-3
    assert scope["run"].summary["success"] and len(scope["run"].log["Fz"]) == scope["run"].summary["samples"]
