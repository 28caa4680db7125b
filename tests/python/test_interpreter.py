"""The module under the interpreter it was built for and under others: build/python/python
(the launcher CMake writes) runs the built-for interpreter with the build's package on
PYTHONPATH, and `import quatasc` under an interpreter that cannot run it (another Python
version, no numpy: pyenv or conda first in PATH) fails with a message naming the right one."""
import os
import pathlib
import shutil
import subprocess
import sys

import pytest

from conftest import BUILD_DIR

LAUNCHER = BUILD_DIR / "python" / "python"
BUILT_FOR = sys.executable  # ctest runs these tests with the interpreter the module is built for


def clean_env(**extra):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env.update(extra)
    return env


def test_launcher_runs_the_built_interpreter_with_the_build_package(tmp_path):
    assert os.access(LAUNCHER, os.X_OK), f"{LAUNCHER} is missing or not executable"
    script = tmp_path / "a script with spaces.py"
    script.write_text("import sys, numpy, quatasc\n"
                      "print(sys.executable)\nprint(quatasc.__file__)\nprint(sys.argv[1:])\n"
                      "print([p for p in sys.path if 'elsewhere' in p])\n")
    r = subprocess.run([str(LAUNCHER), str(script), "an argument", "two"], capture_output=True, text=True,
                       cwd=tmp_path, env=clean_env(PYTHONPATH=str(tmp_path / "elsewhere")), timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    executable, package, argv, elsewhere = r.stdout.splitlines()
    assert os.path.realpath(executable) == os.path.realpath(BUILT_FOR)
    assert pathlib.Path(package).resolve() == (BUILD_DIR / "python" / "quatasc" / "__init__.py").resolve()
    assert argv == "['an argument', 'two']"
    assert elsewhere == f"[{str(tmp_path / 'elsewhere')!r}]"  # a PYTHONPATH given is kept, after the build's


def test_import_without_numpy_names_the_interpreter_it_is_built_for(tmp_path):
    # An interpreter without numpy, as pyenv's or conda's python3 without it: a stand-in
    # numpy that cannot be imported comes first on the path.
    (tmp_path / "numpy").mkdir()
    (tmp_path / "numpy" / "__init__.py").write_text("raise ModuleNotFoundError(\"No module named 'numpy'\")\n")
    r = subprocess.run([BUILT_FOR, "-c", "import quatasc"], capture_output=True, text=True, cwd=tmp_path,
                       env=clean_env(PYTHONPATH=f"{tmp_path}{os.pathsep}{BUILD_DIR / 'python'}"), timeout=120)
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: quatasc: numpy cannot be imported (No module named 'numpy')"), r.stderr
    assert f"the module is built for {BUILT_FOR} (Python {sys.version_info[0]}.{sys.version_info[1]}, with numpy)" \
        in last, last
    assert f"run it with {BUILT_FOR} (from the build tree: {LAUNCHER}, which sets PYTHONPATH)" in last, last


def test_the_python3_first_in_path_imports_it_or_names_the_right_interpreter():
    other = shutil.which("python3")
    if other is None:
        pytest.skip("no python3 in PATH")
    probe = subprocess.run([other, "-c", "import sys; print(sys.executable)"], capture_output=True, text=True,
                           env=clean_env(), timeout=60)
    if probe.returncode != 0 or os.path.realpath(probe.stdout.strip()) == os.path.realpath(BUILT_FOR):
        pytest.skip(f"python3 in PATH ({other}) is the interpreter the module is built for")
    has_numpy = subprocess.run([other, "-c", "import numpy"], capture_output=True, env=clean_env(),
                               timeout=60).returncode == 0
    r = subprocess.run([other, "-c", "import quatasc; print(quatasc.__version__)"], capture_output=True, text=True,
                       env=clean_env(PYTHONPATH=str(BUILD_DIR / "python")), timeout=120)
    same_version = subprocess.run([other, "-c", f"import sys; sys.exit(sys.version_info[:2] != {sys.version_info[:2]})"],
                                  env=clean_env(), timeout=60).returncode == 0
    if has_numpy and same_version:
        assert r.returncode == 0, r.stderr  # it can run the module, and does
        return
    assert r.returncode != 0
    last = r.stderr.strip().splitlines()[-1]
    assert last.startswith("ImportError: quatasc: "), r.stderr
    assert f"the module is built for {BUILT_FOR}" in last and f"run it with {BUILT_FOR}" in last, last
