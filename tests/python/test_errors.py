"""Bad files raise ValueError with the C++ message (file, line, field): every broken task
file of tests/assembly/bad_tasks gives the line `quatasc-bench run` prints; broken URDFs and
wrong shapes name the file or the argument."""
import subprocess

import numpy as np
import pytest

import quatasc
from conftest import IRB140, SOURCE_DIR, program

BAD_TASKS = sorted((SOURCE_DIR / "tests" / "assembly" / "bad_tasks").glob("*.yaml"))


def test_there_are_bad_task_files():
    assert len(BAD_TASKS) >= 30


@pytest.mark.parametrize("path", BAD_TASKS, ids=lambda p: p.stem)
def test_bad_task_file_message_is_the_programs(path):
    cli = subprocess.run([program("quatasc-bench"), "run", "--task", str(path), "--quiet", "--out", "/nonexistent"],
                         capture_output=True, text=True)
    assert cli.returncode == 1
    expected = cli.stderr.strip().removeprefix("quatasc-bench run: ")
    assert expected.startswith(str(path))  # names the file (and line where the format has one)
    with pytest.raises(ValueError) as error:
        quatasc.assembly.run(task=str(path))
    assert str(error.value) == expected
    with pytest.raises(ValueError) as error:
        quatasc.controller.Controller(str(path))
    assert str(error.value).startswith(str(path))


def test_missing_task_file():
    with pytest.raises(ValueError, match="no_such_task.yaml"):
        quatasc.controller.Controller("no_such_task.yaml")


def test_bad_urdf(tmp_path):
    with pytest.raises(ValueError, match="missing.urdf"):
        quatasc.robot.load_urdf(str(tmp_path / "missing.urdf"), "base_link", "tool0")
    with pytest.raises(ValueError, match=r"irb140.urdf.*no_such_link"):
        quatasc.robot.load_urdf(str(IRB140), "base_link", "no_such_link")
    text = IRB140.read_text().replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>', 1)
    broken = tmp_path / "zero_axis.urdf"
    broken.write_text(text)
    with pytest.raises(ValueError, match=rf"^{broken}:\d+: .*joint_1"):
        quatasc.robot.load_urdf(str(broken), "base_link", "tool0")
    with pytest.raises(ValueError, match="<string>"):
        quatasc.robot.load_urdf_string("<robot", "a", "b")


@pytest.mark.parametrize("function", ["forward_kinematics", "jacobian", "inertia_matrix", "link_poses"])
def test_robot_shapes(irb140, function):
    f = getattr(quatasc.robot, function)
    with pytest.raises(ValueError, match=r"^q: expected shape \(6,\), got \(7,\)$"):
        f(irb140, np.zeros(7))
    with pytest.raises(ValueError, match=r"^q: expected shape \(6,\), got \(2, 3\)$"):
        f(irb140, np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"^q: expected a float64 array, got str$"):
        f(irb140, "zero")
    f(irb140, [0, 0, 0, 0, 0, 0])  # a list of ints converts
