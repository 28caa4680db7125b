"""Shared fixtures of the Python module's tests.

ctest sets the environment (tests/python/CMakeLists.txt); run by hand from the repository
root with `build/python/python -m pytest tests/python` (the launcher: the interpreter the
module is built for, with build/python on PYTHONPATH; the build dir defaults to build/;
QUATASC_SHARED_DIR, when set, names a folder whose data/maros_meszaros_pd/ test_qp.py reads
instead of the repository's copy)."""
import os
import pathlib

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("QUATASC_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
BUILD_DIR = pathlib.Path(os.environ.get("QUATASC_BUILD_DIR", SOURCE_DIR / "build"))
SHARED_DIR = pathlib.Path(os.environ["QUATASC_SHARED_DIR"]) if os.environ.get("QUATASC_SHARED_DIR") else None
IRB140 = SOURCE_DIR / "data" / "robots" / "irb140.urdf"
SEVEN_DOF = SOURCE_DIR / "tests" / "robot" / "data" / "seven_dof.urdf"
TASK = SOURCE_DIR / "data" / "tasks" / "estop_insertion.yaml"


def program(name):
    """Path of a built program of benchmarks/ (or of this folder's reference tool)."""
    if name == "quatasc-python-kinematics-reference" and "QUATASC_KINEMATICS_REFERENCE" in os.environ:
        return os.environ["QUATASC_KINEMATICS_REFERENCE"]
    for sub in ("benchmarks", "tests/python"):
        path = BUILD_DIR / sub / name
        if path.exists():
            return str(path)
    raise FileNotFoundError(f"{name} not built in {BUILD_DIR}")


@pytest.fixture(scope="session")
def irb140():
    import quatasc

    return quatasc.robot.load_urdf(str(IRB140), "base_link", "tool0")


@pytest.fixture(scope="session")
def seven_dof():
    import quatasc

    return quatasc.robot.load_urdf(str(SEVEN_DOF), "world", "tip")
