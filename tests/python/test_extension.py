"""quatasc.load_extension: the toy extension of the registry-extension test (a backend, a
weighting, a criterion and an output mode, tests/benchmarks/toy_extension.cpp, built with
quatasc_add_extension) loaded into the Python module is found by every name list, option check,
task file and message of the module, and one run and one sweep with all four toys insert.
docs/extending.md#extensions."""
import os
import subprocess
import sys

import pytest

import quatasc
from conftest import BUILD_DIR, TASK

TOYS = os.environ.get("QUATASC_TOY_EXTENSION", str(BUILD_DIR / "tests" / "benchmarks" / "quatasc_toy_extension.so"))
OWN_COPY = TOYS.replace("quatasc_toy_extension.so", "quatasc_toy_extension_own_copy.so")


@pytest.fixture(scope="module")
def toys():
    return quatasc.load_extension(TOYS)


def toy_task(tmp_path, text=None):
    """The shipped task with all four toys (as the C++ test's toy_task_text), written beside
    nothing: its robot and scene paths made absolute."""
    t = TASK.read_text()
    for old, new in [
            ("  weighting:\n    diagonal: [10, 10, 10, 1, 1, 1]",
             "  weighting: toy_wrist\n  redundancy: [{criterion: toy_centre, weight: 0.001}]"),
            ("solver: active_set", "solver: toy_qp"),
            ("z: {mode: position, position: 0.015}", "z: {mode: toy_spring, spring_rest: 0.015, gain: 2.0}"),
            ("            - reached: {output: z, tolerance: 0.0005}\n", ""),
            ("urdf: ../robots/irb140.urdf", f"urdf: {TASK.parent.parent / 'robots' / 'irb140.urdf'}"),
            ("scene: ../scenes/estop.yaml", f"scene: {TASK.parent.parent / 'scenes' / 'estop.yaml'}")]:
        assert old in t, f"the shipped task no longer has: {old}"
        t = t.replace(old, new, 1)
    path = tmp_path / "toy.yaml"
    path.write_text(t if text is None else text(t))
    return str(path)


def test_a_fresh_interpreter_has_no_toys():
    # The toys come from the extension only: without it, none of them is known.
    names = subprocess.run([sys.executable, "-c", "import quatasc; print(quatasc.qp.backend_names(), "
                            "quatasc.controller.weighting_names(), quatasc.controller.criterion_names(), "
                            "quatasc.controller.output_mode_names())"],
                           check=True, capture_output=True, text=True).stdout
    assert "active_set" in names and "toy_" not in names


def test_loading_registers_the_four_toys(toys):
    assert toys == {"path": os.path.realpath(TOYS), "backends": ["toy_qp", "toy_eq_qp"], "weightings": ["toy_wrist"],
                    "criteria": ["toy_centre"], "output_modes": ["toy_spring"]}
    assert quatasc.load_extension(TOYS) == toys  # a second load registers nothing more
    assert quatasc.loaded_extensions() == [os.path.realpath(TOYS)]
    assert quatasc.qp.backend_names()[-2:] == ["toy_qp", "toy_eq_qp"]
    assert quatasc.controller.weighting_names()[-1] == "toy_wrist"
    assert quatasc.controller.criterion_names()[-1] == "toy_centre"
    assert quatasc.controller.output_mode_names()[-1] == "toy_spring"
    # Capabilities are the backend's own (active_set's and pinv's, renamed).
    assert quatasc.qp.capabilities("toy_qp") == quatasc.qp.capabilities("active_set")
    assert not quatasc.qp.capabilities("toy_eq_qp")["inequalities"]


def test_the_toy_backend_solves(toys):
    # min 1/2 |x|^2 s.t. x0 + x1 = 1, x1 <= 0.2: x = (0.8, 0.2).
    r = quatasc.qp.solve(H=[[1.0, 0.0], [0.0, 1.0]], g=[0.0, 0.0], A_eq=[[1.0, 1.0]], b_eq=[1.0],
                         l=[-10.0, -10.0], u=[10.0, 0.2], solver="toy_qp")
    assert r.x == pytest.approx([0.8, 0.2], abs=1e-9)


def test_the_sweep_takes_and_lists_them(toys):
    s = quatasc.study.Sweep.standard()
    assert "toy_qp" in s.solvers and {"toy_wrist", "toy_centre"} <= set(s.resolutions)
    s.solvers = ["toy_qp"]
    s.resolutions = ["toy_wrist", "toy_centre"]
    s.validate()
    s.resolutions = ["toy_elbow"]
    with pytest.raises(ValueError, match=r"^resolutions: unknown value 'toy_elbow'; valid values are \[.*velocity, "
                                         r"toy_wrist, joint_limits.*, toy_centre\]$"):
        s.validate()
    s.resolutions = ["paper"]
    s.solvers = ["toy_simplex"]
    with pytest.raises(ValueError, match=r"^solvers: unknown value 'toy_simplex'; valid values are \[.*toy_qp, "
                                         r"toy_eq_qp\]"):
        s.validate()


def test_task_files_and_their_messages_name_them(toys, tmp_path):
    with pytest.raises(ValueError, match=r"toy\.yaml:\d+: .*mode toy_spring takes \[spring_rest\]"):
        quatasc.assembly.run(task=toy_task(tmp_path, lambda t: t.replace("spring_rest: 0.015", "position: 0.015")))
    with pytest.raises(ValueError, match=r"toy\.yaml:\d+: .*toy_hover.*toy_spring"):
        quatasc.assembly.run(task=toy_task(tmp_path, lambda t: t.replace("mode: toy_spring", "mode: toy_hover")))
    with pytest.raises(ValueError, match=r"toy\.yaml:\d+: .*toy_edge.*toy_centre"):
        quatasc.assembly.run(task=toy_task(tmp_path, lambda t: t.replace("criterion: toy_centre", "criterion: toy_edge")))
    with pytest.raises(ValueError, match=r"toy\.yaml:\d+: .*toy_elbow.*toy_wrist"):
        quatasc.assembly.run(task=toy_task(tmp_path, lambda t: t.replace("weighting: toy_wrist", "weighting: toy_elbow")))
    with pytest.raises(ValueError, match=r"unknown solver 'toy_simplex'; valid solvers are \[.*toy_qp"):
        quatasc.assembly.run(task=toy_task(tmp_path), solver="toy_simplex")


def test_a_run_with_all_four_toys_inserts(toys, tmp_path):
    s = quatasc.assembly.run(task=toy_task(tmp_path), out_dir=str(tmp_path / "run"), write_plots=False).summary
    assert (s["solver"], s["weighting"]) == ("toy_qp", "toy_wrist")
    assert s["success"], s["reason"]
    assert s["qp_not_solved"] == 0
    assert s["insertion_depth_mm"] == pytest.approx(s["full_depth_mm"])
    assert 5.0 < s["peak_force_N"] < 30.0  # it pressed the button in


def test_a_sweep_of_the_toys_runs_in_this_process(toys, tmp_path):
    s = quatasc.study.Sweep.standard()
    s.task_file = toy_task(tmp_path)
    s.solvers = ["toy_qp"]
    s.resolutions = ["toy_wrist", "toy_centre"]
    s.representations = ["quaternion"]
    s.seeds = 1
    s.first_seed = 1001
    r = quatasc.study.run(s)
    assert [(run.solver, run.resolution) for run in r.runs] == [("toy_qp", "toy_wrist"), ("toy_qp", "toy_centre")]
    assert all(run.success for run in r.runs), [run.reason for run in r.runs]
    assert all(run.metric("peak_force_N") > 5.0 for run in r.runs)


def test_what_is_no_extension_is_refused():
    with pytest.raises(ValueError, match=r"^extension /no/such\.so: no such file$"):
        quatasc.load_extension("/no/such.so")
    # A shared library without QUATASC_EXTENSION: the module itself.
    with pytest.raises(ValueError, match=r"_quatasc.*: not a quatasc extension"):
        quatasc.load_extension(quatasc._quatasc.__file__)
    # The toys linked against their own copy of quatasc's libraries register where no one reads.
    names = quatasc.qp.backend_names()
    with pytest.raises(ValueError, match=r"registered nothing into this program's registries; .*quatasc_add_extension"):
        quatasc.load_extension(OWN_COPY)
    assert quatasc.qp.backend_names() == names
